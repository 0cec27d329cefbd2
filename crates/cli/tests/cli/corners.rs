//! Numbers a user sees at the corners of the input space, each against an independent
//! value (the closed form, a limit, the command's own other path).

use super::common::{etact, json};

fn rise_time(solver: &str, sets: &[String]) -> f64 {
    let mut args = vec!["summary", "--json", "--solver", solver];
    for s in sets {
        args.push("--set");
        args.push(s);
    }
    json(&etact(&args))["rise_time_s"].as_f64().unwrap()
}

/// The finite volumes' rise time is the design's, whatever the heating time and the
/// time scale: it used to be read off 4001 samples of the heating time, which
/// quantised it (a 100 s heating time gave 20 ms for a 2 ms rise; a fast design floored
/// at heating_time/5000).
#[test]
fn fv_rise_time_follows_the_closed_form_at_every_time_scale() {
    // The FV's spatial error at its default 45 cells per beam is 1e-5 of the rise time
    // (the golden Table 2 values), the crossings' interpolation 3e-6.
    let tol = 5e-5;
    for heating in ["1e-3", "8e-3", "1", "100"] {
        let sets = vec![format!("drive.heating_time={heating}")];
        let (a, f) = (rise_time("analytic", &sets), rise_time("fv", &sets));
        assert!(
            (a - f).abs() < tol * a,
            "heating {heating} s: analytic {a:e}, fv {f:e}"
        );
    }
    // τ1 from about 1 µs to 1 s: the conductivity and the density scaled by 31.6 the
    // opposite ways (τ ∝ ρCp/k), in vacuum and in air.
    for medium in ["vacuum", "air"] {
        for (k, rho) in [("4930", "73.7"), ("156", "2330"), ("4.93", "73700")] {
            let sets = vec![
                format!("environment.medium={medium}"),
                format!("material.thermal_conductivity={k}"),
                format!("material.density={rho}"),
            ];
            let (a, f) = (rise_time("analytic", &sets), rise_time("fv", &sets));
            assert!(
                (a - f).abs() < tol * a,
                "{medium}, k = {k}, ρ = {rho}: analytic {a:e}, fv {f:e}"
            );
        }
    }
}

/// A series tolerance coarser than the rises themselves is refused: `--tolerance 1e5`
/// gave a 0 K rise at 2 ms.
#[test]
fn a_series_tolerance_above_one_kelvin_exits_2() {
    for t in ["1e5", "2"] {
        let out = etact(&["simulate", "--tolerance", t, "--times", "0.002"]);
        let err = String::from_utf8(out.stderr).unwrap();
        assert_eq!(out.status.code(), Some(2), "--tolerance {t}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains("tolerance"), "{err}");
        assert!(out.stdout.is_empty(), "no output before the error");
    }
    // 1 K is the coarsest accepted, and its answer is within 1 K of the default's.
    let rise = |t: &str| {
        json(&etact(&[
            "simulate",
            "--tolerance",
            t,
            "--times",
            "0.002",
            "--json",
        ]))["beam_mean_rise_K"][0]
            .as_f64()
            .unwrap()
    };
    assert!((rise("1") - rise("1e-6")).abs() <= 1.0);
}

fn sweep(vary: &str) -> std::process::Output {
    let dir = std::env::temp_dir().join(format!(
        "etact-corners-{}-{}",
        std::process::id(),
        vary.len()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("s.json");
    std::fs::write(
        &spec,
        format!(
            r#"{{ "base": "{}", "vary": {{ {vary} }}, "outputs": ["displacement_m"] }}"#,
            super::common::data("paper-table2-v.json")
        ),
    )
    .unwrap();
    let out = dir.join("s.csv");
    let run = etact(&[
        "sweep",
        "--force",
        "--spec",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    if run.status.success() {
        let mut o = run;
        o.stdout = std::fs::read(&out).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
        return o;
    }
    let _ = std::fs::remove_dir_all(&dir);
    run
}

fn assert_spec_error(out: &std::process::Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "`{err}` lacks `{needle}`");
}

/// Whole-number keys: a log range is sampled on a log scale; more steps than whole
/// numbers, or steps that round onto each other, are refused instead of silently
/// giving fewer designs.
#[test]
fn whole_number_keys_follow_the_spec_or_are_refused() {
    let out = sweep(r#""geometry.beam_pairs": { "log_range": [1, 1000], "steps": 3 }"#);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = String::from_utf8(out.stdout).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "geometry.beam_pairs")
        .unwrap();
    let pairs: Vec<&str> = lines.map(|l| l.split(',').nth(col).unwrap()).collect();
    assert_eq!(pairs, ["1", "32", "1000"]);
    assert_spec_error(
        &sweep(r#""geometry.beam_pairs": { "range": [1, 4], "steps": 7 }"#),
        "holds only 4 whole numbers",
    );
    assert_spec_error(
        &sweep(r#""geometry.beam_pairs": { "log_range": [1, 10], "steps": 8 }"#),
        "distinct whole numbers",
    );
}

/// A key the base design's shape does not have is refused, not ignored (varying a Z's
/// L3 on a V gave identical rows).
#[test]
fn a_varied_key_the_shape_lacks_is_refused() {
    assert_spec_error(
        &sweep(r#""geometry.z_shuttle_segment": { "values": [40e-6, 80e-6] }"#),
        "geometry.z_shuttle_segment",
    );
}

/// The frame takes the thermal strain ∫α(T)dT of the expansion law: where frame and
/// closed form agree to x with a constant α they agree to x with Okada–Tokumaru (the
/// frame used to give the constant-α stroke, 6.07 µm for the Table 2 V against 8.73 µm).
#[test]
fn frame_mechanics_follow_the_expansion_law() {
    let silicon = "material.temperature_dependence.preset=\"single-crystal-silicon\"";
    let run = |params: &str, mechanics: &str, expansion: &str| -> (f64, f64) {
        let s = json(&etact(&[
            "summary",
            "--json",
            "--params",
            &super::common::data(params),
            "--solver",
            "fv",
            "--mechanics",
            mechanics,
            "--set",
            silicon,
            "--set",
            &format!("material.temperature_dependence.expansion=\"{expansion}\""),
        ]));
        (
            s["displacement_m"].as_f64().unwrap(),
            s["blocked_force_N"].as_f64().unwrap(),
        )
    };
    for params in [
        "paper-table2-v.json",
        "paper-table2-z.json",
        "u-benchmark.json",
    ] {
        let rel = |e: &str, k: usize| {
            let (l, f) = (run(params, "linear", e), run(params, "frame", e));
            let (a, b) = if k == 0 { (l.0, f.0) } else { (l.1, f.1) };
            ((b - a) / a).abs()
        };
        for k in 0..2 {
            let (x_const, x_law) = (rel("constant", k), rel("okada-tokumaru", k));
            // The agreement of the two mechanics (1e-6 to 5e-5: the frame's own mesh
            // against the closed form's segment means) is the same with the law.
            assert!(
                x_law < 1.5 * x_const + 1e-9,
                "{params} output {k}: constant α {x_const:e}, Okada–Tokumaru {x_law:e}"
            );
        }
        // And the law's stroke is the law's, not the constant α's.
        let (law, constant) = (
            run(params, "frame", "okada-tokumaru").0,
            run(params, "frame", "constant").0,
        );
        assert!(law > 1.3 * constant, "{params}: {law:e} vs {constant:e}");
    }
}

/// A line beam's sweep row equals its summary with the nonlinear mechanics: stroke and
/// force 0 (the sweep gave the post-buckled bow, 5.4 µm, and −6.5e-9 N).
#[test]
fn line_beam_sweep_rows_equal_the_summary_with_nonlinear_mechanics() {
    let line = super::common::data("line-beam.json");
    let dir = std::env::temp_dir().join(format!("etact-corners-line-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("s.json");
    std::fs::write(
        &spec,
        format!(
            r#"{{ "base": "{line}", "vary": {{ "drive.voltage": {{ "values": [2, 5] }} }},
                 "mechanics": "nonlinear",
                 "outputs": ["displacement_m", "blocked_force_N", "force_N", "stiffness_N_per_m"] }}"#
        ),
    )
    .unwrap();
    let out = dir.join("s.csv");
    let run = etact(&[
        "sweep",
        "--force",
        "--spec",
        spec.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for row in lines {
        let f: Vec<&str> = row.split(',').collect();
        let voltage = f[header.iter().position(|h| *h == "drive.voltage").unwrap()];
        let s = json(&etact(&[
            "summary",
            "--json",
            "--params",
            &line,
            "--mechanics",
            "nonlinear",
            "--set",
            &format!("drive.voltage={voltage}"),
        ]));
        for key in [
            "displacement_m",
            "blocked_force_N",
            "force_N",
            "stiffness_N_per_m",
        ] {
            let got: f64 = f[header.iter().position(|h| *h == key).unwrap()]
                .parse()
                .unwrap();
            let want = s[key].as_f64().unwrap();
            assert_eq!(
                got.to_bits(),
                want.to_bits(),
                "{key} at {voltage} V: {got:e} vs {want:e}"
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A pulse train sampled at whole periods says it aliases (a 10⁶-cycle train sampled
/// at 801 points put every sample on a period boundary without a note).
#[test]
fn aliased_samples_are_said() {
    // 1000 pulses of 2 ms sampled at 1001 points: 2 ms apart, one per period.
    let train = r#"drive.waveform={"type":"pulse_train","amplitude":5,"period":2e-3,"duty":0.5,"cycles":1000}"#;
    let out = etact(&["simulate", "--set", train, "--samples", "1001"]);
    assert!(out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("every sample falls at the same phase"),
        "{err}"
    );
    // Resolved: no such warning.
    let out = etact(&["simulate", "--set", train, "--times", "0,5e-4,1e-3,1.5e-3"]);
    assert!(!String::from_utf8_lossy(&out.stderr).contains("samples per period"));
}

/// Valid but implausible geometry warns: a V beam 1 cm wide on a 176 µm beam, a line
/// beam 1 nm long (19.6 kW), a U with a 1 m arm gap.
#[test]
fn implausible_geometry_warns() {
    let warned = |params: &str, set: &str, needle: &str| {
        let out = etact(&[
            "summary",
            "--json",
            "--params",
            &super::common::data(params),
            "--set",
            set,
        ]);
        let s = json(&out);
        let w: Vec<&str> = s["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert!(w.iter().any(|w| w.contains(needle)), "{set}: {w:?}");
    };
    warned(
        "paper-table2-v.json",
        "geometry.beam_width=1e-2",
        "not slender",
    );
    warned(
        "line-beam.json",
        "geometry.beam_length=1e-9",
        "beyond any microactuator",
    );
    warned(
        "u-benchmark.json",
        "geometry.arm_gap=1",
        "longer than the hot arm",
    );
    // The paper's designs stay silent.
    for params in [
        "paper-table2-v.json",
        "paper-table2-z.json",
        "u-benchmark.json",
    ] {
        let s = json(&etact(&[
            "summary",
            "--json",
            "--params",
            &super::common::data(params),
        ]));
        let w = s["warnings"].to_string();
        assert!(
            !w.contains("slender") && !w.contains("beyond any"),
            "{params}: {w}"
        );
    }
}

/// Runs `etact <command> --spec SPEC [extra]` on the spec text `spec` (base paths
/// absolute), with the table read back for a sweep.
fn run_spec(
    command: &str,
    name: &str,
    spec: &str,
    extra: &[&str],
) -> (std::process::Output, String) {
    let dir = std::env::temp_dir().join(format!("etact-corners-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.json");
    std::fs::write(&path, spec).unwrap();
    let table = dir.join("s.csv");
    let mut args = vec![command, "--spec", path.to_str().unwrap()];
    if command == "sweep" {
        args.extend(["--out", table.to_str().unwrap()]);
    }
    args.extend(extra);
    let run = etact(&args);
    let text = std::fs::read_to_string(&table).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    (run, text)
}

/// The cells of column `name` of a CSV table.
fn column(table: &str, name: &str) -> Vec<String> {
    let mut reader = table.lines();
    let header: Vec<&str> = reader.next().unwrap().split(',').collect();
    let j = header.iter().position(|h| *h == name).unwrap();
    // The warnings are quoted and may hold commas: split on the quotes first.
    reader
        .map(|row| {
            let mut cells = Vec::new();
            let mut cell = String::new();
            let mut quoted = false;
            for ch in row.chars() {
                match ch {
                    '"' => quoted = !quoted,
                    ',' if !quoted => cells.push(std::mem::take(&mut cell)),
                    c => cell.push(c),
                }
            }
            cells.push(cell);
            cells[j].clone()
        })
        .collect()
}

/// One failing output no longer empties the row: the rise time, which the exact-in-time
/// integrator refuses with temperature-dependent laws, fails alone and its error names
/// it; the steady outputs and the periodic state (with laws, the shooting, by CVODE
/// whatever the integrator) of the same design are written.
#[test]
fn a_failing_output_leaves_the_others() {
    let spec = format!(
        r#"{{ "base": "{}", "set": ["material.temperature_dependence.preset=single-crystal-silicon"],
             "vary": {{ "drive.voltage": {{ "values": [4, 6] }} }},
             "outputs": ["steady.beam_mean_rise_K", "rise_time_s", "periodic.stroke_m"],
             "pulse": {{ "duty": 0.5, "frequency_Hz": 100 }} }}"#,
        super::common::data("paper-table2-v.json")
    );
    let (run, table) = run_spec(
        "sweep",
        "partial",
        &spec,
        &["--solver", "fv", "--integrator", "exact"],
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let rise = column(&table, "steady.beam_mean_rise_K");
    let rise_time = column(&table, "rise_time_s");
    let stroke = column(&table, "periodic.stroke_m");
    let error = column(&table, "error");
    for i in 0..2 {
        for cell in [&rise[i], &stroke[i]] {
            let v: f64 = cell.parse().unwrap();
            assert!(v.is_finite() && v > 0.0, "row {i}: {cell}");
        }
        assert!(
            rise_time[i].is_empty() || rise_time[i] == "NaN",
            "{}",
            rise_time[i]
        );
        assert!(error[i].starts_with("rise_time_s: "), "{}", error[i]);
        assert!(
            !error[i].contains("steady.beam_mean_rise_K") && !error[i].contains("periodic"),
            "{}",
            error[i]
        );
    }
    assert_eq!(column(&table, "feasible"), ["false", "false"]);
}

/// A design past the melting point is never silently feasible: a `warnings` column is
/// written by default, and `feasible` needs a steady peak below 1687 K unless the spec
/// says `"allow_melting": true`.
#[test]
fn a_design_past_melting_is_not_feasible() {
    let spec = |extra: &str| {
        format!(
            r#"{{ "base": "{}", "vary": {{ "drive.voltage": {{ "values": [5, 20] }} }},
                 "outputs": ["displacement_m", "steady.max_temperature_K"]{extra} }}"#,
            super::common::data("paper-table2-v.json")
        )
    };
    let (run, table) = run_spec("sweep", "melt", &spec(""), &[]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let peak: Vec<f64> = column(&table, "steady.max_temperature_K")
        .iter()
        .map(|c| c.parse().unwrap())
        .collect();
    assert!(peak[0] < 1687.0 && peak[1] > 1687.0, "{peak:?}");
    assert_eq!(column(&table, "feasible"), ["true", "false"]);
    let warnings = column(&table, "warnings");
    assert!(
        warnings[1].contains("melting point of silicon"),
        "{}",
        warnings[1]
    );
    assert!(!warnings[0].contains("melting"), "{}", warnings[0]);
    let (_, allowed) = run_spec("sweep", "melt-ok", &spec(r#", "allow_melting": true"#), &[]);
    assert_eq!(column(&allowed, "feasible"), ["true", "true"]);
    let (_, quiet) = run_spec("sweep", "melt-quiet", &spec(r#", "warnings": false"#), &[]);
    assert!(!quiet.lines().next().unwrap().contains("warnings"));
}

/// The optimiser's best design stays below the melting point (a voltage range up to
/// 10 kV maximising the displacement returned 16 m at 1.57e9 K) and carries the
/// warnings its summary prints (the buckling warning was dropped).
#[test]
fn the_best_design_is_physical_and_keeps_its_warnings() {
    let spec = format!(
        r#"{{ "base": "{}", "vary": {{ "drive.voltage": {{ "range": [1, 10000] }} }},
             "outputs": ["displacement_m", "steady.max_temperature_K"],
             "objective": {{ "maximize": "displacement_m" }},
             "optimizer": {{ "global": 16, "starts": 2, "iterations": 40, "seed": 1 }} }}"#,
        super::common::data("paper-table2-v.json")
    );
    let (run, _) = run_spec("optimize", "best", &spec, &["--format", "json"]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let o = json(&run);
    assert_eq!(o["feasible"], true);
    let peak = o["best"]["outputs"]["steady.max_temperature_K"]
        .as_f64()
        .unwrap();
    assert!(peak < 1687.0 && peak > 1600.0, "{peak}");
    let w = o["warnings"].to_string();
    assert!(w.contains("buckling"), "{w}");
}

/// A line beam has no lateral stroke: its maximum frequency is measured on the
/// beam-mean rise (it returned 6.97 Hz from a fraction of a zero stroke). The
/// periodic state at that frequency, computed on its own path (a sweep's periodic
/// outputs), leaves exactly the target fraction; the finite volumes agree.
#[test]
fn line_beam_max_frequency_is_measured_on_the_rise() {
    let line = super::common::data("line-beam.json");
    let mf = |solver: &str| {
        json(&etact(&[
            "max-frequency",
            "--params",
            &line,
            "--residual",
            "0.05",
            "--solver",
            solver,
            "--format",
            "json",
        ]))
    };
    let (a, f) = (mf("analytic"), mf("fv"));
    assert_eq!(a["measure"], "beam_mean_rise");
    let (fa, ff) = (
        a["max_frequency_Hz"].as_f64().unwrap(),
        f["max_frequency_Hz"].as_f64().unwrap(),
    );
    // The FV's spatial error at 45 cells per beam is about 2e-5 of the frequency.
    assert!((fa - ff).abs() < 1e-4 * fa, "{fa} vs {ff}");
    assert!(fa > 100.0, "{fa}");
    let spec = format!(
        r#"{{ "base": "{line}", "vary": {{ "drive.voltage": {{ "values": [3] }} }},
             "outputs": ["steady.beam_mean_rise_K", "periodic.residual_beam_mean_rise_K",
                         "max_frequency_Hz"],
             "pulse": {{ "duty": 0.5, "residual": 0.05, "frequency_Hz": "max" }} }}"#
    );
    let (run, table) = run_spec("sweep", "line-mf", &spec, &[]);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let num = |name: &str| column(&table, name)[0].parse::<f64>().unwrap();
    let fraction = num("periodic.residual_beam_mean_rise_K") / num("steady.beam_mean_rise_K");
    // The bisection stops at 1e-12 of the frequency; the residual's slope there is
    // of order 1 per unit relative frequency.
    assert!((fraction - 0.05).abs() < 1e-9, "{fraction}");
}

/// Periodic operation with the laws (refused before): `cycles` integrates the train
/// cycle by cycle until it is within 2e-6 of the periodic peak (two of CVODE's relative
/// tolerances) of the shooting's periodic state — the command's own check of the one
/// against the other — and `max-frequency` finds the frequency from it, below the
/// constant-property one (the silicon laws slow the cooling: k falls and ρc rises with
/// T; measured 213.6 Hz against 262.0 Hz).
#[test]
fn periodic_operation_follows_the_laws() {
    let v = super::common::data("paper-table2-v.json");
    let silicon = "material.temperature_dependence.preset=\"single-crystal-silicon\"";
    let cycles = json(&etact(&[
        "cycles", "--params", &v, "--solver", "fv", "--set", silicon, "--period", "1e-3",
        "--settle", "2e-6", "--cycles", "200", "--format", "json",
    ]));
    assert_eq!(cycles["settled"], true, "{cycles}");
    let pss = &cycles["periodic"];
    let last = cycles["cycles"].as_array().unwrap().last().unwrap().clone();
    for key in ["peak_beam_mean_rise_K", "residual_beam_mean_rise_K"] {
        let (a, b) = (last[key].as_f64().unwrap(), pss[key].as_f64().unwrap());
        let top = pss["peak_beam_mean_rise_K"].as_f64().unwrap();
        assert!((a - b).abs() <= 2e-6 * top, "{key}: {a} vs {b}");
    }
    let frequency = |laws: bool| {
        let mut args = vec![
            "max-frequency",
            "--params",
            &v,
            "--solver",
            "fv",
            "--residual",
            "0.1",
            "--format",
            "json",
        ];
        if laws {
            args.extend(["--set", silicon]);
        }
        json(&etact(&args))["max_frequency_Hz"].as_f64().unwrap()
    };
    let (with, without) = (frequency(true), frequency(false));
    assert!(
        with.is_finite() && with > 0.0 && with < without,
        "{with} vs {without}"
    );
}

/// An output path the sweep cannot write is refused before the computation, exit 2,
/// naming the path (it used to compute the whole sweep, then fail with exit 1): a
/// missing directory, a parent that is a file, a directory as the output.
#[test]
fn an_unwritable_sweep_output_is_refused_first() {
    let spec = super::common::data("sweep-v-100k.json");
    let file = std::env::temp_dir().join(format!("etact-out-check-{}", std::process::id()));
    std::fs::write(&file, "x").unwrap();
    let under_file = file.join("x.csv");
    let dir = std::env::temp_dir().join(format!("etact-out-dir-{}.csv", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (out, needle) in [
        ("/nonexistent-etact-dir/x.csv".to_string(), "does not exist"),
        (under_file.display().to_string(), "is not a directory"),
        (dir.display().to_string(), "is a directory"),
    ] {
        let run = etact(&["sweep", "--force", "--spec", &spec, "--out", &out]);
        assert_eq!(run.status.code(), Some(2), "{out}");
        let err = String::from_utf8(run.stderr).unwrap();
        assert!(err.contains(needle) && err.contains(&out), "{out}: {err}");
        assert!(run.stdout.is_empty(), "{out}: nothing computed");
    }
    let merged = etact(&[
        "sweep",
        "merge",
        &spec,
        "--out",
        "/nonexistent-etact-dir/m.csv",
    ]);
    assert_eq!(merged.status.code(), Some(2));
    std::fs::remove_file(&file).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}
