//! `etact sweep`, `etact sweep merge` and `etact optimize`: rows equal `etact summary`,
//! shards merged equal one run byte for byte, bad specs exit 2, and the optimiser finds
//! the optimum of a fine grid in a small fraction of its evaluations.

use std::path::Path;

use super::common::{data, etact, json, run_ok, scratch, write};

/// The fields of one CSV line (quoted fields may hold commas; `""` is a quote).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '"' if quoted && chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// A CSV as a header and rows of fields.
fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = fields(lines.next().unwrap());
    (header, lines.map(fields).collect())
}

/// The value at a dotted key of the summary's JSON.
fn at<'a>(v: &'a serde_json::Value, key: &str) -> &'a serde_json::Value {
    key.split('.').fold(v, |v, k| match k.parse::<usize>() {
        Ok(i) => &v[i],
        Err(_) => &v[k],
    })
}

const SUMMARY_OUTPUTS: &[&str] = &[
    "resistance_ohm",
    "power_W",
    "beam_length_m",
    "steady.beam_mean_rise_K",
    "steady.max_temperature_K",
    "steady.shuttle_mid_rise_K",
    "rise_time_s",
    "displacement_m",
    "blocked_force_N",
    "force_N",
    "stiffness_N_per_m",
    "axial_force_N",
    "buckling_ratio",
    "frame_buckling_ratio",
    "blocked_frame_buckling_ratio",
    "eigenvalues_per_m.0",
    "time_constants_s.2",
];

/// 20 random V and Z designs (Latin hypercube, some invalid): every row's outputs equal
/// `etact summary --json --set …` of that design to the last digit, for the linear and
/// the nonlinear mechanics; invalid designs are rows with the error summary gives.
#[test]
fn rows_equal_summary_to_the_last_digit() {
    let dir = scratch("summary");
    for (base, mechanics) in [
        ("paper-table2-v.json", "linear"),
        ("paper-table2-z.json", "nonlinear"),
    ] {
        let outputs: Vec<String> = SUMMARY_OUTPUTS.iter().map(|s| format!("\"{s}\"")).collect();
        let spec = format!(
            r#"{{ "base": "{}",
                 "vary": {{ "geometry.half_span": {{ "range": [100e-6, 400e-6] }},
                            "geometry.beam_width": {{ "range": [1.5e-6, 4e-6] }},
                            "geometry.offset": {{ "range": [2e-6, 8e-6] }},
                            "drive.voltage": {{ "log_range": [1, 8] }},
                            "geometry.beam_pairs": {{ "range": [1, 4] }},
                            "environment.medium": {{ "values": ["vacuum", "air"] }} }},
                 "sampling": {{ "method": "lhs", "n": 10, "seed": 5 }},
                 "mechanics": "{mechanics}",
                 "outputs": [{}] }}"#,
            data(base),
            outputs.join(", ")
        );
        let spec = write(&dir, "s.json", &spec);
        let csv = dir.join("s.csv");
        run_ok(&[
            "sweep",
            "--force",
            "--spec",
            &spec,
            "--out",
            csv.to_str().unwrap(),
        ]);
        let (header, rows) = read_csv(&csv);
        assert_eq!(rows.len(), 10);
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        for row in &rows {
            let mut args: Vec<String> = vec![
                "summary".into(),
                "--json".into(),
                "--params".into(),
                data(base),
                "--mechanics".into(),
                mechanics.into(),
            ];
            for key in [
                "geometry.half_span",
                "geometry.beam_width",
                "geometry.offset",
                "drive.voltage",
                "geometry.beam_pairs",
            ] {
                args.push("--set".into());
                args.push(format!("{key}={}", row[col(key)]));
            }
            args.push("--set".into());
            args.push(format!(
                "environment.medium=\"{}\"",
                row[col("environment.medium")]
            ));
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let out = etact(&args);
            let error = &row[col("error")];
            if !error.is_empty() {
                assert_eq!(out.status.code(), Some(2), "{args:?}");
                let msg = String::from_utf8_lossy(&out.stderr);
                assert!(msg.contains(error.as_str()), "{msg} vs {error}");
                continue;
            }
            let summary = json(&out);
            for name in SUMMARY_OUTPUTS {
                let expected = at(&summary, name).as_f64().unwrap();
                let got: f64 = row[col(name)].parse().unwrap();
                assert_eq!(
                    got.to_bits(),
                    expected.to_bits(),
                    "{base} {mechanics} {name}: sweep {got:e} vs summary {expected:e}"
                );
            }
        }
        assert!(
            rows.iter().filter(|r| r[col("error")].is_empty()).count() >= 5,
            "most designs are valid"
        );
    }
}

/// 4 shards merged (CSV and Parquet, any order) equal one run byte for byte; a missing
/// shard, a doubled one and a part of another spec are errors.
#[test]
fn four_shards_merge_to_one_run() {
    let dir = scratch("shards");
    let spec = format!(
        r#"{{ "base": "{}",
             "vary": {{ "geometry.half_span": {{ "range": [100e-6, 400e-6], "steps": 13 }},
                        "drive.voltage": {{ "values": [3, 5, 7] }},
                        "geometry.offset": {{ "values": [4e-6, 300e-6] }} }},
             "outputs": ["max_frequency_Hz", "periodic.stroke_m", "rise_time_s", "steady.max_temperature_K"],
             "pulse": {{ "residual": 0.05, "frequency_Hz": "max" }},
             "constraints": ["periodic.stroke_m >= 2e-6", "steady.max_temperature_K <= 800"],
             "pareto": {{ "maximize": ["max_frequency_Hz", "periodic.stroke_m"] }} }}"#,
        data("paper-table2-v.json")
    );
    let spec = write(&dir, "s.json", &spec);
    for ext in ["csv", "parquet"] {
        let single = dir.join(format!("single.{ext}"));
        run_ok(&[
            "sweep",
            "--force",
            "--spec",
            &spec,
            "--out",
            single.to_str().unwrap(),
        ]);
        let mut parts = Vec::new();
        for k in 1..=4 {
            let p = dir.join(format!("part{k}.{ext}"));
            run_ok(&[
                "sweep",
                "--force",
                "--spec",
                &spec,
                "--out",
                p.to_str().unwrap(),
                "--shard",
                &format!("{k}/4"),
                "--threads",
                "1",
            ]);
            parts.push(p.to_str().unwrap().to_string());
        }
        let merged = dir.join(format!("merged.{ext}"));
        let mut args = vec![
            "sweep",
            "merge",
            "--force",
            "--out",
            merged.to_str().unwrap(),
        ];
        // Any order.
        args.extend([&parts[2], &parts[0], &parts[3], &parts[1]].map(String::as_str));
        run_ok(&args);
        assert_eq!(
            std::fs::read(&single).unwrap(),
            std::fs::read(&merged).unwrap(),
            "{ext}: merged shards differ from one run"
        );
        // Missing and doubled parts.
        let bad = |parts: &[&str], needle: &str| {
            let mut args = vec![
                "sweep",
                "merge",
                "--force",
                "--out",
                merged.to_str().unwrap(),
            ];
            args.extend_from_slice(parts);
            let out = etact(&args);
            let msg = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{msg}");
            assert!(msg.contains(needle), "{msg}");
        };
        bad(&[&parts[0], &parts[1], &parts[3]], "missing shard 3/4");
        bad(
            &[&parts[0], &parts[1], &parts[2], &parts[3], &parts[1]],
            "shard 2/4 is given twice",
        );
        bad(&[single.to_str().unwrap()], "is not a part");
    }
    // A part of another spec.
    let other = write(
        &dir,
        "other.json",
        &std::fs::read_to_string(&spec)
            .unwrap()
            .replace("\"steps\": 13", "\"steps\": 12"),
    );
    let p = dir.join("other.csv");
    run_ok(&[
        "sweep",
        "--force",
        "--spec",
        &other,
        "--out",
        p.to_str().unwrap(),
        "--shard",
        "4/4",
    ]);
    let mut args = vec!["sweep", "merge", "--force", "--out", "x.csv"];
    let parts: Vec<String> = (1..=3)
        .map(|k| {
            dir.join(format!("part{k}.csv"))
                .to_str()
                .unwrap()
                .to_string()
        })
        .collect();
    args.extend(parts.iter().map(String::as_str));
    args.push(p.to_str().unwrap());
    let out = etact(&args);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("different specs"));
}

/// `--shard slurm` reads the array task of Slurm's environment.
#[test]
fn shard_from_slurm_environment() {
    let dir = scratch("slurm-env");
    let spec = format!(
        r#"{{ "base": "{}", "vary": {{ "drive.voltage": {{ "values": [1, 2, 3, 4, 5] }} }},
             "outputs": ["displacement_m"] }}"#,
        data("paper-table2-v.json")
    );
    let spec = write(&dir, "s.json", &spec);
    let out = dir.join("p.csv");
    let run = std::process::Command::new(env!("CARGO_BIN_EXE_etact"))
        .args([
            "sweep",
            "--force",
            "--spec",
            &spec,
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--shard", "slurm"])
        .env("SLURM_ARRAY_TASK_ID", "1")
        .env("SLURM_ARRAY_TASK_COUNT", "2")
        .output()
        .unwrap();
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.starts_with("# etact-sweep "), "{text}");
    let designs: Vec<&str> = text.lines().skip(2).map(|l| &l[..1]).collect();
    assert_eq!(designs, ["1", "3"]);
    let missing = etact(&[
        "sweep",
        "--force",
        "--spec",
        &spec,
        "--out",
        out.to_str().unwrap(),
        "--shard",
        "slurm",
    ]);
    assert_eq!(missing.status.code(), Some(2));
}

/// Bad specs are one clear line and exit 2; an invalid design is a row, not an abort.
#[test]
fn bad_specs_exit_2() {
    let dir = scratch("bad");
    let base = data("paper-table2-v.json");
    let cases = [
        (
            r#""vary": {"geometry.half_spam": {"range": [1e-4, 2e-4], "steps": 3}}, "outputs": ["rise_time_s"]"#,
            "unknown key `geometry.half_spam`",
        ),
        (
            r#""vary": {"geometry.bogus": {"values": ["x"]}}, "outputs": ["rise_time_s"]"#,
            "unknown key `geometry.bogus`",
        ),
        (
            r#""vary": {"geometry.half_span": {"range": [2e-4, 1e-4], "steps": 3}}, "outputs": ["rise_time_s"]"#,
            "empty range",
        ),
        (
            r#""vary": {"drive.voltage": {"values": []}}, "outputs": ["rise_time_s"]"#,
            "empty `values`",
        ),
        (
            r#""vary": {"drive.voltage": {"values": [1]}}, "outputs": ["rise_tme_s"]"#,
            "unknown output `rise_tme_s`",
        ),
        (
            r#""vary": {"drive.voltage": {"values": [1]}}, "outputs": ["max_frequency_Hz"]"#,
            "needs the residual",
        ),
        (
            r#""vary": {"drive.voltage": {"values": [1, 2]}}, "outputs": ["displacement_m"], "constraints": ["displacement_m >= 1"]"#,
            "no design meets the constraints",
        ),
        (
            r#""vary": {"drive.voltage": {"values": [1]}}, "outputs": ["displacement_m"], "colour": 3"#,
            "unknown field `colour`",
        ),
    ];
    for (body, needle) in cases {
        let spec = write(&dir, "s.json", &format!(r#"{{"base": "{base}", {body}}}"#));
        let out = etact(&[
            "sweep",
            "--force",
            "--spec",
            &spec,
            "--out",
            dir.join("o.csv").to_str().unwrap(),
        ]);
        let msg = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{body}: {msg}");
        assert!(msg.contains(needle), "{body}: {msg}");
        assert_eq!(
            msg.lines()
                .filter(|l| l.starts_with("etact: error"))
                .count(),
            1,
            "{msg}"
        );
    }
    // Invalid designs (offset ≥ half span) are rows with an error.
    let spec = write(
        &dir,
        "s.json",
        &format!(
            r#"{{"base": "{base}", "vary": {{"geometry.half_span": {{"values": [3e-6, 1e-4]}}}},
                "outputs": ["rise_time_s"]}}"#
        ),
    );
    let csv = dir.join("o.csv");
    run_ok(&[
        "sweep",
        "--force",
        "--spec",
        &spec,
        "--out",
        csv.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[1].contains("geometry.offset") && lines[1].contains(",,false,"),
        "{text}"
    );
    assert!(lines[2].ends_with(",true,"), "{text}");
}

/// The optimiser on a problem whose optimum a 101 × 101 grid finds: highest maximum
/// operating frequency of the V actuator with a periodic stroke of at least 3 µm at that
/// frequency and a peak temperature of at most 702.5 K, over half span and voltage.
/// The temperature caps the voltage (in vacuum the peak rise is U²/(8kρ̂), whatever the
/// geometry); the stroke then sets the shortest beam. The optimiser's design is feasible,
/// at least as good as the grid's best, within one grid spacing of it in each variable,
/// after at most 5 % of the grid's evaluations; the FV re-evaluation agrees.
#[test]
fn optimize_finds_the_grid_optimum() {
    let dir = scratch("optimize");
    let body = format!(
        r#""base": "{}",
           "vary": {{ "geometry.half_span": {{ "range": [100e-6, 400e-6], "steps": 101 }},
                      "drive.voltage": {{ "range": [2, 8], "steps": 101 }} }},
           "outputs": ["max_frequency_Hz", "periodic.stroke_m", "steady.max_temperature_K"],
           "pulse": {{ "duty": 0.5, "residual": 0.05, "frequency_Hz": "max" }},
           "constraints": ["periodic.stroke_m >= 3e-6", "steady.max_temperature_K <= 702.5"]"#,
        data("paper-table2-v.json")
    );
    let grid = write(&dir, "grid.json", &format!("{{{body}}}"));
    let csv = dir.join("grid.csv");
    run_ok(&[
        "sweep",
        "--force",
        "--spec",
        &grid,
        "--out",
        csv.to_str().unwrap(),
    ]);
    let (header, rows) = read_csv(&csv);
    let col = |name: &str| header.iter().position(|h| h == name).unwrap();
    let f = |r: &Vec<String>, c: &str| r[col(c)].parse::<f64>().unwrap();
    let best = rows
        .iter()
        .filter(|r| r[col("feasible")] == "true")
        .max_by(|a, b| f(a, "max_frequency_Hz").total_cmp(&f(b, "max_frequency_Hz")))
        .unwrap();
    let opt = write(
        &dir,
        "opt.json",
        &format!(
            r#"{{{body}, "objective": {{"maximize": "max_frequency_Hz"}},
                "optimizer": {{"global": 32, "starts": 3, "iterations": 60}}}}"#
        ),
    );
    let out = json(&etact(&["optimize", "--spec", &opt, "--json"]));
    assert_eq!(out["feasible"], true, "{out}");
    let evaluations = out["evaluations"].as_u64().unwrap() as usize;
    assert!(
        evaluations * 20 <= rows.len(),
        "{evaluations} evaluations for a grid of {}",
        rows.len()
    );
    let b = &out["best"];
    let objective = b["objective"].as_f64().unwrap();
    assert!(
        objective >= f(best, "max_frequency_Hz"),
        "optimum {objective} below the grid's {}",
        f(best, "max_frequency_Hz")
    );
    for (key, spacing) in [("geometry.half_span", 3e-6), ("drive.voltage", 0.06)] {
        let x = b["values"][key].as_f64().unwrap();
        let g = f(best, key);
        assert!(
            (x - g).abs() <= spacing,
            "{key}: optimum {x:e}, grid {g:e}, spacing {spacing:e}"
        );
    }
    for c in b["constraints"].as_array().unwrap() {
        assert!(c["margin"].as_f64().unwrap() >= 0.0, "{c}");
    }
    // The finite volumes agree with the closed form to 0.1 % on the objective.
    let fv = out["fv"]["objective"].as_f64().unwrap();
    assert!(
        (fv - objective).abs() < 1e-3 * objective,
        "{fv} vs {objective}"
    );
}

/// With constraints nothing meets, `optimize` prints the least violating design and
/// exits 2, as `sweep` does for the same situation (out-of-reach constraints are the
/// caller's); a range of wholly invalid designs is one line naming the field, exit 2.
#[test]
fn infeasible_optimisation_exits_2() {
    let dir = scratch("infeasible");
    let spec = write(
        &dir,
        "s.json",
        &format!(
            r#"{{"base": "{}",
                "vary": {{ "geometry.half_span": {{ "range": [100e-6, 400e-6] }},
                           "geometry.beam_pairs": {{ "range": [1, 3] }} }},
                "outputs": ["rise_time_s"],
                "constraints": ["displacement_m >= 1e-3"],
                "objective": {{"minimize": "rise_time_s"}},
                "optimizer": {{"global": 8, "starts": 1, "iterations": 20}} }}"#,
            data("paper-table2-v.json")
        ),
    );
    let out = etact(&["optimize", "--spec", &spec]);
    assert_eq!(out.status.code(), Some(2));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("NO design meets the constraints; the least violating"),
        "{text}"
    );
    assert!(text.contains("VIOLATED"), "{text}");
    // Discrete values are searched one by one: three combinations.
    assert!(text.contains("3 combinations"), "{text}");
    let spec = write(
        &dir,
        "bad.json",
        &format!(
            r#"{{"base": "{}",
                "vary": {{ "drive.voltage": {{ "range": [2e4, 3e4] }} }},
                "objective": {{"maximize": "displacement_m"}} }}"#,
            data("paper-table2-v.json")
        ),
    );
    let out = etact(&["optimize", "--spec", &spec]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(out.stdout.is_empty(), "no table of NaN");
    assert!(
        err.contains("drive.voltage") && err.contains("[1e-6, 1e4] V"),
        "{err}"
    );
    assert!(!err.contains("NaN") && !err.contains("inf"), "{err}");
    assert_eq!(
        err.lines()
            .filter(|l| l.starts_with("etact: error:"))
            .count(),
        1,
        "{err}"
    );
}

/// A U sweep, a line sweep, a current sweep and a law sweep with the finite volumes:
/// every row equals `etact summary --json --set …` of its design to the last digit.
#[test]
fn shapes_currents_and_laws_equal_summary() {
    let dir = scratch("shapes");
    let outputs = [
        "resistance_ohm",
        "power_W",
        "steady.max_temperature_K",
        "displacement_m",
        "rise_time_s",
    ];
    let quoted: Vec<String> = outputs.iter().map(|s| format!("\"{s}\"")).collect();
    for (base, set, vary, solver) in [
        (
            "u-benchmark.json",
            "",
            r#""geometry.hot_arm_length": { "range": [240e-6, 300e-6] },
               "geometry.flexure_width": { "range": [1.5e-6, 3e-6] },
               "drive.voltage": { "range": [2, 6] }"#,
            "analytic",
        ),
        (
            "line-beam.json",
            "",
            r#""geometry.beam_length": { "range": [200e-6, 500e-6] },
               "drive.current": { "log_range": [1e-3, 5e-3] }"#,
            "analytic",
        ),
        (
            "paper-table2-v.json",
            "drive.voltage=3",
            r#""material.temperature_dependence.conductivity_exponent": { "range": [0, 1.5] },
               "material.temperature_dependence.resistivity_tcr": { "range": [0, 1.5e-3] }"#,
            "fv",
        ),
    ] {
        let sets = if set.is_empty() {
            String::new()
        } else {
            format!(r#""set": ["{set}"],"#)
        };
        let spec = format!(
            r#"{{ "base": "{}", {sets} "vary": {{ {vary} }},
                 "sampling": {{ "method": "lhs", "n": 4, "seed": 3 }},
                 "outputs": [{}] }}"#,
            data(base),
            quoted.join(", ")
        );
        let spec = write(&dir, "s.json", &spec);
        let csv = dir.join("s.csv");
        run_ok(&[
            "sweep",
            "--force",
            "--spec",
            &spec,
            "--solver",
            solver,
            "--out",
            csv.to_str().unwrap(),
        ]);
        let (header, rows) = read_csv(&csv);
        assert_eq!(rows.len(), 4, "{base}");
        let col = |name: &str| header.iter().position(|h| h == name).unwrap();
        let keys: Vec<&str> = header
            .iter()
            .filter(|h| h.contains('.') && !outputs.contains(&h.as_str()))
            .map(String::as_str)
            .collect();
        for row in &rows {
            assert!(
                row[col("error")].is_empty(),
                "{base}: {}",
                row[col("error")]
            );
            let mut args: Vec<String> = ["summary", "--json", "--solver", solver, "--params"]
                .map(String::from)
                .to_vec();
            args.push(data(base));
            if !set.is_empty() {
                args.extend(["--set".to_string(), set.to_string()]);
            }
            for key in &keys {
                if *key == "drive.current" {
                    args.extend(["--set".into(), "drive.voltage=null".to_string()]);
                }
                args.extend(["--set".into(), format!("{key}={}", row[col(key)])]);
            }
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let summary = json(&etact(&args));
            for name in outputs {
                let expected = at(&summary, name).as_f64().unwrap();
                let got: f64 = row[col(name)].parse().unwrap();
                assert_eq!(got.to_bits(), expected.to_bits(), "{base} {name}: {args:?}");
            }
        }
    }
}

/// A law swept with the closed form, a U key on a V, and both drives are one clear line
/// naming the key, exit 2.
#[test]
fn sweeps_the_models_cannot_answer_exit_2() {
    let dir = scratch("refused");
    for (base, vary, expected) in [
        (
            "paper-table2-v.json",
            r#""material.temperature_dependence.conductivity_exponent": { "values": [0, 1] }"#,
            "vary `material.temperature_dependence.conductivity_exponent`: the closed form assumes constant properties",
        ),
        (
            "paper-table2-v.json",
            r#""geometry.arm_gap": { "values": [2e-6] }"#,
            "vary `geometry.arm_gap`: the base design is \"V\"-shaped",
        ),
        (
            "u-benchmark.json",
            r#""geometry.beam_width": { "values": [2e-6] }"#,
            "vary `geometry.beam_width`: the base design is \"U\"-shaped",
        ),
        (
            "line-beam.json",
            r#""drive.voltage": { "values": [1] }, "drive.current": { "values": [1e-3] }"#,
            "not both",
        ),
    ] {
        let spec = format!(
            r#"{{ "base": "{}", "vary": {{ {vary} }}, "outputs": ["displacement_m"] }}"#,
            data(base)
        );
        let spec = write(&dir, "s.json", &spec);
        let csv = dir.join("r.csv");
        let out = etact(&[
            "sweep",
            "--force",
            "--spec",
            &spec,
            "--out",
            csv.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(2), "{vary}");
        let msg = String::from_utf8_lossy(&out.stderr);
        assert!(msg.contains(expected), "{msg}");
        assert_eq!(msg.trim_end().lines().count(), 1, "{msg}");
    }
}

/// `optimize` over the arms of a U: the stroke grows with the hot arm's length, so the
/// longest hot arm under the temperature bound wins, and the finite volumes agree.
#[test]
fn optimize_over_the_arms_of_a_u() {
    let dir = scratch("optimize-u");
    let spec = write(
        &dir,
        "u.json",
        &format!(
            r#"{{ "base": "{}",
                 "vary": {{ "geometry.hot_arm_length": {{ "range": [200e-6, 320e-6] }},
                           "geometry.cold_arm_width": {{ "range": [6e-6, 16e-6] }} }},
                 "outputs": ["displacement_m", "steady.max_temperature_K"],
                 "constraints": ["steady.max_temperature_K <= 700"],
                 "objective": {{ "maximize": "displacement_m" }},
                 "optimizer": {{ "global": 16, "starts": 2, "iterations": 40 }} }}"#,
            data("u-benchmark.json")
        ),
    );
    let out = json(&etact(&["optimize", "--spec", &spec, "--json"]));
    assert_eq!(out["feasible"], true, "{out}");
    let b = &out["best"];
    let length = b["values"]["geometry.hot_arm_length"].as_f64().unwrap();
    assert!(length > 0.99 * 320e-6, "hot arm {length:e}");
    let objective = b["objective"].as_f64().unwrap();
    let fv = out["fv"]["objective"].as_f64().unwrap();
    assert!(
        (fv - objective).abs() < 1e-3 * objective,
        "{fv} vs {objective}"
    );
}
