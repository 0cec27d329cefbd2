//! The command: output keys, defaults, and bad input (one-line error, exit code 2).

use etact_reference::V_VACUUM_BEAM_MEAN_RISE_K;

use super::common::{data, etact, json};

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
    let mean = v["steady"]["beam_mean_rise_K"].as_f64().unwrap();
    assert!((mean - V_VACUUM_BEAM_MEAN_RISE_K).abs() < 0.01, "{mean}");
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
        "time_s,phase,beam_mean_rise_K,shuttle_mid_rise_K,max_rise_K,beam_mean_temperature_K,shuttle_mid_temperature_K,max_temperature_K,displacement_m,force_N,resistance_ohm"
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
        "beam_mean_temperature_K",
        "shuttle_mid_temperature_K",
        "max_temperature_K",
        "displacement_m",
        "force_N",
        "resistance_ohm",
    ] {
        assert_eq!(v[key].as_array().map(Vec::len), Some(3), "{key}");
    }
    // Constant properties: the ambient resistance at every time.
    let r0 = json(&etact(&["summary", "--json"]))["resistance_ohm"].clone();
    assert!(
        v["resistance_ohm"]
            .as_array()
            .unwrap()
            .iter()
            .all(|r| *r == r0)
    );
    // Absolute temperatures are the ambient (300.15 K) plus the rises.
    for i in 0..3 {
        let rise = v["max_rise_K"][i].as_f64().unwrap();
        let t = v["max_temperature_K"][i].as_f64().unwrap();
        assert!((t - (300.15 + rise)).abs() < 1e-9, "{t} vs {rise}");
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
    // At the anchor: zero rise, the ambient temperature.
    assert_eq!(rows[0], "0e0,0e0,3.0015e2");
}

pub(crate) fn assert_bad(args: &[&str], needles: &[&str]) {
    let out = etact(args);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.starts_with("etact: error:"), "{args:?}: `{err}`");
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
        &["geometry.beam_width = -1 is", "valid range"],
    );
    assert_bad(
        &["summary", "--set", "geometry.colour=red"],
        &["unknown field", "colour"],
    );
    assert_bad(&["summary", "--set", "nonsense"], &["KEY=VALUE"]);
    assert_bad(
        &["summary", "--solver", "fv", "--cells-per-beam", "0"],
        &["--cells-per-beam", "2..=1000000"],
    );
    assert_bad(&["summary", "--solver", "fv", "--rtol", "-1"], &["rtol"]);
    assert_bad(&["summary", "--tolerance", "0"], &["tolerance"]);
    assert_bad(&["simulate", "--times", "0,-1"], &["--times", "≥ 0"]);
    assert_bad(&["simulate", "--times", "0.002,0.001"], &["non-decreasing"]);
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
    assert_bad(&["cycles", "--period", "0"], &["--period", "> 0"]);
    assert_bad(
        &["cycles", "--period", "1e-3", "--duty", "1.5"],
        &["--duty", "(0, 1)"],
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

/// The same option means the same on every command: `--format json` (and its alias
/// `--json`) everywhere, `--mechanics` wherever displacement or force is reported.
#[test]
fn options_are_consistent_across_commands() {
    let commands: [&[&str]; 5] = [
        &["summary"],
        &["simulate", "--samples", "5"],
        &["cycles", "--period", "2e-3", "--cycles", "2"],
        &["max-frequency", "--residual", "0.05"],
        &["profile", "--time", "1e-3", "--points", "5"],
    ];
    for c in commands {
        let a = json(&etact(&[c, &["--format", "json"]].concat()));
        let b = json(&etact(&[c, &["--json"]].concat()));
        assert_eq!(a, b, "{c:?}");
        if c[0] != "profile" {
            let frame = json(&etact(&[c, &["--json", "--mechanics", "frame"]].concat()));
            assert!(frame.is_object(), "{c:?}");
        }
    }
    // Linear frame and closed form agree (exact in linear theory), on every command.
    let a = json(&etact(&["summary", "--json"]));
    let b = json(&etact(&["summary", "--json", "--mechanics", "frame"]));
    let (ya, yb) = (
        a["displacement_m"].as_f64().unwrap(),
        b["displacement_m"].as_f64().unwrap(),
    );
    assert!((ya - yb).abs() < 1e-8 * ya, "{ya} vs {yb}");
    let a = json(&etact(&["simulate", "--samples", "9", "--json"]));
    let b = json(&etact(&[
        "simulate",
        "--samples",
        "9",
        "--json",
        "--mechanics",
        "frame",
    ]));
    for i in 1..9 {
        let (ya, yb) = (
            a["displacement_m"][i].as_f64().unwrap(),
            b["displacement_m"][i].as_f64().unwrap(),
        );
        assert!((ya - yb).abs() < 1e-8 * ya.abs(), "{i}: {ya} vs {yb}");
    }
    // The nonlinear frame lowers the stroke of the V beam (22 % in vacuum).
    let n = json(&etact(&[
        "simulate",
        "--samples",
        "9",
        "--json",
        "--mechanics",
        "nonlinear",
    ]));
    let (ya, yn) = (
        a["displacement_m"][4].as_f64().unwrap(),
        n["displacement_m"][4].as_f64().unwrap(),
    );
    assert!(yn < 0.9 * ya, "{yn} vs {ya}");
    // A format a command does not offer is refused.
    assert_bad(
        &["summary", "--format", "csv"],
        &["--format csv", "summary"],
    );
    assert_bad(&["summary", "--json", "--format", "text"], &["--format"]);
}

/// Output times of --samples are exact decimals i·dt, and the sample at the end of the
/// heating step is labelled heating (the switch instant belongs to the interval it ends).
#[test]
fn sample_times_are_exact_decimals() {
    let out = etact(&["simulate", "--samples", "1601"]);
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert!(rows[798].starts_with("7.98e-3,heating,"), "{}", rows[798]);
    assert!(rows[800].starts_with("8e-3,heating,"), "{}", rows[800]);
    assert!(rows[801].starts_with("8.01e-3,cooling,"), "{}", rows[801]);
    assert!(rows[1600].starts_with("1.6e-2,cooling,"), "{}", rows[1600]);
}

/// Valid but implausible input is accepted with a warning on standard error.
#[test]
fn plausibility_warnings() {
    let out = etact(&["summary", "--set", "environment.ambient_temperature=27"]);
    assert!(out.status.success());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("ambient_temperature = 27 K is below 150 K"),
        "{err}"
    );
    let out = etact(&["summary", "--set", "geometry.z_shuttle_segment=88e-6"]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("z_shuttle_segment is ignored"), "{err}");
    let out = etact(&["summary", "--set", "drive.load_force=1e-3"]);
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("exceeds the blocked force"), "{err}");
}

/// An output directory that cannot be used is bad input (exit 2).
#[test]
fn unusable_output_directory_exits_2() {
    let file = std::env::temp_dir().join(format!("etact-cli-file-{}", std::process::id()));
    std::fs::write(&file, "not a directory").unwrap();
    assert_bad(
        &["validate", "--quick", "--out", file.to_str().unwrap()],
        &["not a directory"],
    );
    std::fs::remove_file(&file).unwrap();
}

/// `etact validate`: exit 0 when only claims of the paper disagree (a finding, not a
/// failure), 1 when a cross-check of the software fails (a grid too coarse for the
/// limits), 1 with --strict on a paper disagreement.
#[test]
fn validate_exit_status() {
    let dir = std::env::temp_dir().join(format!("etact-cli-validate-{}", std::process::id()));
    let run = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec![
            "validate",
            "--quick",
            "--no-study",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend_from_slice(extra);
        let r = etact(&args);
        (r, out)
    };
    let (ok, out) = run("ok", &[]);
    let text = String::from_utf8_lossy(&ok.stdout);
    assert_eq!(
        ok.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(text.contains("not reproduced"), "{text}");
    assert!(out.join("index.html").is_file());
    let (strict, _) = run("strict", &["--strict"]);
    assert_eq!(strict.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&strict.stderr).contains("--strict"));
    let (coarse, out) = run("coarse", &["--fv-cells-per-beam", "4"]);
    assert_eq!(coarse.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&coarse.stderr).contains("cross-checks of the software failed")
    );
    // The report is still written.
    assert!(out.join("index.html").is_file());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `frequency-response --drive ac`: the response at twice the drive's frequency, said
/// so in every format, and a cut-off half the small-signal one; `--mechanics frame`
/// names the first natural frequency and keeps the thermal cut-off.
#[test]
fn frequency_response_ac_drive_and_frame() {
    let run = |extra: &[&str]| {
        let mut all = vec![
            "frequency-response",
            "--frequencies",
            "10,100",
            "--format",
            "json",
        ];
        all.extend(extra);
        json(&etact(&all))
    };
    let (ss, ac) = (run(&[]), run(&["--drive", "ac"]));
    assert_eq!(ac["drive"], "ac");
    assert_eq!(ss["drive"], "small-signal");
    assert_eq!(
        ac["response_frequency_Hz"],
        serde_json::json!([20.0, 200.0])
    );
    assert!(ac["explanation"].as_str().unwrap().contains("2f"));
    let c = |v: &serde_json::Value| v["cutoff_Hz"]["displacement_m"].as_f64().unwrap();
    assert!((2.0 * c(&ac) / c(&ss) - 1.0).abs() < 1e-11);
    let out = etact(&[
        "frequency-response",
        "--drive",
        "ac",
        "--frequencies",
        "10",
        "--format",
        "csv",
    ]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.starts_with("frequency_Hz,response_frequency_Hz,"),
        "{text}"
    );
    let out = etact(&[
        "frequency-response",
        "--mechanics",
        "frame",
        "--frequencies",
        "10",
    ]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("first natural frequency 1.1107"), "{text}");
    let fr = run(&["--mechanics", "frame"]);
    assert!(
        (c(&fr) / c(&ss) - 1.0).abs() < 1e-4,
        "{} vs {}",
        c(&fr),
        c(&ss)
    );
}

/// `frequency-response`: the JSON of the issue (frequency_Hz, one object per output
/// with magnitude, magnitude_dB and phase_deg, cutoff_Hz keyed by output), the
/// closed form's cut-off equal to the finite volumes' to 1e-4, and bad input exit 2.
#[test]
fn frequency_response_json_and_bad_input() {
    let run = |solver: &str| {
        json(&etact(&[
            "frequency-response",
            "--solver",
            solver,
            "--frequencies",
            "1,100,1e4",
            "--format",
            "json",
        ]))
    };
    let (a, v) = (run("analytic"), run("fv"));
    assert_eq!(a["frequency_Hz"].as_array().unwrap().len(), 3);
    for name in [
        "beam_mean_rise_K",
        "shuttle_mid_rise_K",
        "max_rise_K",
        "resistance_ohm",
        "displacement_m",
    ] {
        for part in ["magnitude", "magnitude_dB", "phase_deg"] {
            assert_eq!(
                a[name][part].as_array().map(Vec::len),
                Some(3),
                "{name}.{part}"
            );
        }
        assert!(a["cutoff_Hz"].get(name).is_some(), "{name}");
    }
    let (ca, cv) = (
        a["cutoff_Hz"]["beam_mean_rise_K"].as_f64().unwrap(),
        v["cutoff_Hz"]["beam_mean_rise_K"].as_f64().unwrap(),
    );
    assert!((ca - cv).abs() < 1e-4 * ca, "{ca} vs {cv}");
    // The paper's V in vacuum: the beam-mean cut-off is 170.80 Hz.
    assert!((ca - 170.80).abs() < 0.01, "{ca}");
    assert!(a["cutoff_Hz"]["resistance_ohm"].is_null());
    for (args, needle) in [
        (vec!["--from", "10", "--to", "1"], "--from"),
        (vec!["--frequencies", "-1"], "-1"),
        (vec!["--frequencies", "nan"], "nan"),
        (vec!["--set", "drive.voltage=0"], "drive.voltage"),
        (vec!["--mechanics", "nonlinear"], "nonlinear"),
        (
            vec!["--mechanics", "frame", "--shuttle-expansion"],
            "--shuttle-expansion",
        ),
        (
            vec![
                "--drive",
                "ac",
                "--solver",
                "fv",
                "--set",
                "material.temperature_dependence.preset=single-crystal-silicon",
            ],
            "pure AC",
        ),
    ] {
        let mut all = vec!["frequency-response"];
        all.extend(args);
        let out = etact(&all);
        assert_eq!(out.status.code(), Some(2), "{all:?}");
        let err = String::from_utf8(out.stderr).unwrap();
        assert!(
            err.contains(needle) && err.lines().count() <= 3,
            "{all:?}: {err}"
        );
    }
}
