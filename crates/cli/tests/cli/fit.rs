//! `etact fit`: recovery of a known value from the binary's own output, the files it
//! writes, the spec form and its one-line refusals.

use super::common::{etact, json, run_ok, scratch, write};

/// A step transient of the Table 2 V with k = 171.6 W/(m·K), by `etact simulate`, with
/// only the displacement and the beam-mean rise kept and 1 nm / 0.01 K uncertainties.
fn step_data(dir: &std::path::Path) -> String {
    let csv = run_ok(&[
        "simulate",
        "--set",
        "material.thermal_conductivity=171.6",
        "--samples",
        "81",
    ]);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let (t, y, b) = (
        col("time_s"),
        col("displacement_m"),
        col("beam_mean_rise_K"),
    );
    let mut text =
        "time_s,displacement_m,sigma_displacement_m,beam_mean_rise_K,sigma_beam_mean_rise_K\n"
            .to_string();
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        text += &format!("{},{},1e-9,{},1e-2\n", f[t], f[y], f[b]);
    }
    write(dir, "step.csv", &text)
}

#[test]
fn fit_recovers_the_conductivity_and_writes_its_files() {
    let dir = scratch("fit-recovery");
    let data = step_data(&dir);
    let params = dir.join("fitted.json");
    let report = dir.join("report");
    let args = [
        "fit",
        "--data",
        &data,
        "--free",
        "material.thermal_conductivity=50:400",
        "--format",
        "json",
        "--out-params",
        params.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ];
    let j = json(&etact(&args));
    let k = &j["parameters"]["material.thermal_conductivity"];
    let value = k["value"].as_f64().unwrap();
    // simulate prints 17 significant digits: the value comes back to round-off.
    assert!((value / 171.6 - 1.0).abs() < 1e-9, "{value}");
    let [lo, hi] = [
        k["ci95"][0].as_f64().unwrap(),
        k["ci95"][1].as_f64().unwrap(),
    ];
    assert!(lo < value && value < hi && k["std_error"].as_f64().unwrap() > 0.0);
    assert_eq!(j["converged"], true);
    assert_eq!(j["free"][0], "material.thermal_conductivity");
    assert_eq!(j["correlation"], serde_json::json!([[1.0]]));
    // Noise-free data against stated σ: χ²/dof far below 1.
    assert!(j["chi2_per_dof"].as_f64().unwrap() < 1e-6);
    let fitted = etact::Params::from_json_str(&std::fs::read_to_string(&params).unwrap()).unwrap();
    assert_eq!(fitted.material.thermal_conductivity, value);
    let html = std::fs::read_to_string(report.join("index.html")).unwrap();
    assert!(html.contains("material.thermal_conductivity"));
    // The files exist now: a second run is refused before it fits, unless --force.
    let again = etact(&args);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    let mut forced = args.to_vec();
    forced.push("--force");
    json(&etact(&forced));
    // The text format names the key, its interval and χ²/dof.
    let text = run_ok(&[
        "fit",
        "--data",
        &data,
        "--free",
        "material.thermal_conductivity",
    ]);
    assert!(
        text.contains("converged") && text.contains("95 % interval") && text.contains("χ²/dof"),
        "{text}"
    );
}

#[test]
fn fit_spec_file_gives_the_command_line_result() {
    let dir = scratch("fit-spec");
    let data = step_data(&dir);
    let spec = write(
        &dir,
        "fit.json",
        r#"{"data": ["step.csv"], "free": {"material.thermal_conductivity": [50, 400]}, "starts": 2}"#,
    );
    let a = json(&etact(&["fit", "--spec", &spec, "--format", "json"]));
    let b = json(&etact(&[
        "fit",
        "--data",
        &data,
        "--free",
        "material.thermal_conductivity=50:400",
        "--starts",
        "2",
        "--format",
        "json",
    ]));
    assert_eq!(a["parameters"], b["parameters"]);
}

#[test]
fn fit_refuses_bad_input_in_one_line_with_exit_2() {
    let dir = scratch("fit-bad");
    let data = step_data(&dir);
    let unsorted = write(
        &dir,
        "unsorted.csv",
        "time_s,displacement_m\n0,0\n2e-3,1e-6\n1e-3,2e-6\n",
    );
    let nan = write(&dir, "nan.csv", "time_s,displacement_m\n0,0\n1e-3,nan\n");
    let no_axis = write(&dir, "noaxis.csv", "t_ms,displacement_m\n0,0\n");
    let cases: [(&[&str], &str); 9] = [
        (&["fit", "--free", "material.resistivity"], "no data"),
        (&["fit", "--data", &data], "no free key"),
        (
            &["fit", "--data", &data, "--free", "material.conductivity"],
            "unknown key `material.conductivity`",
        ),
        (
            &["fit", "--data", &data, "--free", "geometry.shape"],
            "is not a number",
        ),
        (
            &[
                "fit",
                "--data",
                &data,
                "--free",
                "material.resistivity=1e-6",
            ],
            "LO:HI",
        ),
        (
            &[
                "fit",
                "--data",
                &data,
                "--free",
                "material.resistivity=2e-5:1e-5",
            ],
            "LO < HI",
        ),
        (
            &["fit", "--data", &unsorted, "--free", "material.resistivity"],
            "must increase strictly",
        ),
        (
            &["fit", "--data", &nan, "--free", "material.resistivity"],
            "not a finite number",
        ),
        (
            &["fit", "--data", &no_axis, "--free", "material.resistivity"],
            "no axis column",
        ),
    ];
    for (args, needle) in cases {
        let out = etact(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        let line = err
            .lines()
            .find(|l| l.starts_with("etact: error:"))
            .unwrap_or_default();
        assert!(line.contains(needle), "{args:?}: {err}");
        assert_eq!(
            err.lines()
                .filter(|l| l.starts_with("etact: error:"))
                .count(),
            1,
            "{err}"
        );
    }
}
