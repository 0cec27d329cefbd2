//! The command: output keys, defaults, and bad input (one-line error, exit code 2).

use std::process::{Command, Output};

fn etact(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_etact"))
        .args(args)
        .output()
        .expect("run etact")
}

fn data(name: &str) -> String {
    format!("{}/../../data/{name}", env!("CARGO_MANIFEST_DIR"))
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON output")
}

#[test]
fn summary_json_has_the_documented_keys() {
    let v = json(&etact(&["summary", "--json"]));
    for key in [
        "resistance_ohm",
        "power_W",
        "area_ratio_H",
        "eigenvalues_per_m",
        "time_constants_s",
        "rise_time_s",
        "displacement_m",
        "blocked_force_N",
        "stiffness_N_per_m",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["beam_mean_rise_K", "shuttle_mid_rise_K", "max_rise_K"] {
        assert!(v["steady"][key].is_f64(), "missing steady.{key}");
    }
    let ev = v["eigenvalues_per_m"].as_array().unwrap();
    assert!(ev.len() >= 10);
    assert!((v["steady"]["beam_mean_rise_K"].as_f64().unwrap() - 260.37).abs() < 0.01);
}

#[test]
fn default_design_is_the_v_data_file() {
    let a = json(&etact(&["summary", "--json"]));
    let b = json(&etact(&[
        "summary",
        "--json",
        "--params",
        &data("paper-table2-v.json"),
    ]));
    assert_eq!(a, b);
}

#[test]
fn set_overrides_a_key() {
    let a = json(&etact(&[
        "summary",
        "--json",
        "--set",
        "geometry.beam_width=4e-6",
    ]));
    let h = a["area_ratio_H"].as_f64().unwrap();
    assert!((h - 7.5).abs() < 1e-12, "{h}");
}

#[test]
fn simulate_csv_and_json() {
    let out = etact(&["simulate", "--samples", "5"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,phase,beam_mean_rise_K,shuttle_mid_rise_K,max_rise_K,displacement_m,force_N"
    );
    assert_eq!(lines.count(), 5);
    let v = json(&etact(&[
        "simulate",
        "--times",
        "0,0.001,0.009",
        "--format",
        "json",
    ]));
    for key in [
        "time_s",
        "phase",
        "beam_mean_rise_K",
        "shuttle_mid_rise_K",
        "max_rise_K",
        "displacement_m",
        "force_N",
    ] {
        assert_eq!(v[key].as_array().map(Vec::len), Some(3), "{key}");
    }
    assert_eq!(v["phase"][2], "cooling");
}

#[test]
fn fv_solver_reports_stats_and_agrees() {
    let a = json(&etact(&[
        "simulate",
        "--times",
        "0.002,0.01",
        "--format",
        "json",
    ]));
    let f = json(&etact(&[
        "simulate",
        "--times",
        "0.002,0.01",
        "--format",
        "json",
        "--solver",
        "fv",
    ]));
    assert!(f["solver_stats"]["steps"].as_u64().unwrap() > 0);
    for i in 0..2 {
        let da = a["shuttle_mid_rise_K"][i].as_f64().unwrap();
        let df = f["shuttle_mid_rise_K"][i].as_f64().unwrap();
        // Default grid: the FV spatial error is ~1e-3 K here.
        assert!((da - df).abs() < 0.05, "{da} vs {df}");
    }
}

#[test]
fn profile_spans_the_actuator() {
    let out = etact(&["profile", "--time", "0.004", "--points", "11"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 11);
    assert!(rows[0].ends_with(",0e0"), "{}", rows[0]);
}

fn assert_bad(args: &[&str], needles: &[&str]) {
    let out = etact(args);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8(out.stderr).unwrap();
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{err}` lacks `{n}`");
    }
    assert!(out.stdout.is_empty(), "{args:?} wrote to stdout");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn bad_input_is_a_one_line_error_with_exit_code_2() {
    assert_bad(
        &["summary", "--params", "/nonexistent.json"],
        &["cannot read parameter file"],
    );
    assert_bad(
        &["summary", "--set", "geometry.beam_width=-1"],
        &["geometry.beam_width", "-1e0", "valid range"],
    );
    assert_bad(
        &["summary", "--set", "geometry.colour=red"],
        &["unknown field", "colour"],
    );
    assert_bad(&["summary", "--set", "nonsense"], &["KEY=VALUE"]);
    assert_bad(
        &["summary", "--solver", "fv", "--cells-per-beam", "0"],
        &["cells_per_beam", "valid range"],
    );
    assert_bad(&["summary", "--solver", "fv", "--rtol", "-1"], &["rtol"]);
    assert_bad(&["summary", "--tolerance", "0"], &["tolerance"]);
    assert_bad(
        &["simulate", "--times", "0,-1"],
        &["--times", "valid range"],
    );
    assert_bad(&["simulate", "--samples", "1"], &["--samples"]);
    assert_bad(&["simulate", "--samples", "100000000000"], &["--samples"]);
    assert_bad(&["profile", "--time", "nan"], &["--time"]);
    assert_bad(&["summary", "--rtol", "1e-6"], &["--solver fv only"]);
    // The FV eigenvalues need the exact path, whose dense eigenvectors are refused
    // beyond 2 GiB before anything is allocated.
    assert_bad(
        &["summary", "--solver", "fv", "--cells-per-beam", "20000"],
        &["exceeds the limit"],
    );
    assert_bad(&["frobnicate"], &["unrecognized subcommand"]);
    let dir = std::env::temp_dir().join(format!("etact-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\n \"geometry\": {,\n}").unwrap();
    assert_bad(
        &["summary", "--params", bad.to_str().unwrap()],
        &["line 2", "column"],
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn cycles_and_max_frequency_json() {
    let v = json(&etact(&[
        "cycles", "--period", "2e-3", "--duty", "0.5", "--json",
    ]));
    let cycles = v["cycles"].as_array().unwrap();
    assert!(!cycles.is_empty());
    for key in [
        "index",
        "peak_beam_mean_rise_K",
        "residual_beam_mean_rise_K",
        "peak_displacement_m",
        "residual_displacement_m",
    ] {
        assert!(cycles[0].get(key).is_some(), "cycles[0].{key}");
        if key != "index" {
            assert!(v["periodic"][key].is_f64(), "periodic.{key}");
        }
    }
    // Heat accumulates towards the periodic state.
    let first = cycles[0]["residual_beam_mean_rise_K"].as_f64().unwrap();
    let pss = v["periodic"]["residual_beam_mean_rise_K"].as_f64().unwrap();
    assert!(first < pss);
    let f = json(&etact(&["max-frequency", "--residual", "0.05", "--json"]));
    let hz = f["max_frequency_Hz"].as_f64().unwrap();
    assert!(hz > 10.0 && hz < 1e4, "{hz}");
    assert_eq!(f["duty"], 0.5);
    assert_eq!(f["residual"], 0.05);
    // At that frequency the periodic residual is the target fraction of the stroke.
    let c = json(&etact(&[
        "cycles",
        "--period",
        &format!("{}", 1.0 / hz),
        "--json",
        "--cycles",
        "1",
    ]));
    let res = c["periodic"]["residual_displacement_m"].as_f64().unwrap();
    let stroke = f["stroke_m"].as_f64().unwrap();
    assert!((res / stroke - 0.05).abs() < 1e-6, "{}", res / stroke);
}

#[test]
fn bad_pulse_settings_exit_2() {
    assert_bad(&["cycles", "--period", "0"], &["--period", "valid range"]);
    assert_bad(
        &["cycles", "--period", "1e-3", "--duty", "1.5"],
        &["--duty", "(0, 1]"],
    );
    assert_bad(
        &["max-frequency", "--residual", "0.7"],
        &["--residual", "duty"],
    );
    assert_bad(
        &["max-frequency", "--residual", "0.1", "--duty", "1"],
        &["--duty", "(0, 1)"],
    );
    assert_bad(
        &[
            "simulate",
            "--set",
            r#"drive.waveform={"type":"pulse_train","amplitude":5,"period":1e-3,"duty":0.5,"cycles":0}"#,
        ],
        &["drive.waveform.cycles"],
    );
}
