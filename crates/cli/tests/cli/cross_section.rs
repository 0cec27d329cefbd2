//! `environment.shape_factor = "cross-section"` on the command line: summary, a sweep
//! over the pitch and the pressure equal to summary, bad values exit 2 with one line.

use super::common::{data, etact, json};

const AIR: &str = "environment.medium=air";
const CS: &str = "environment.shape_factor=cross-section";

fn assert_exit_2(args: &[&str], needle: &str) {
    let out = etact(args);
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.starts_with("etact: error:"), "{args:?}: `{err}`");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{args:?}: `{err}` lacks `{needle}`");
}

#[test]
fn summary_reports_the_cross_section_shape_factor() {
    let s = json(&etact(&[
        "summary",
        "--json",
        "--set",
        AIR,
        "--set",
        CS,
        "--set",
        "environment.rarefaction=none",
    ]));
    let sf = s["shape_factor"].as_f64().unwrap();
    // The default grids' discretisation error: within 3.4e-4 of the reference.
    assert!((sf - 5.2534).abs() < 4e-4 * 5.2534, "{sf}");
    // The Table 2 V in air with it: the issue's numbers (beam-mean rise 89.8 K, τ1 0.201
    // ms, rise time 0.306 ms, stroke 1.39 µm).
    let mean = s["steady"]["beam_mean_rise_K"].as_f64().unwrap();
    assert!((mean - 89.8).abs() < 0.1, "{mean}");
    let tau = s["time_constants_s"][0].as_f64().unwrap();
    assert!((tau - 0.201e-3).abs() < 1e-6, "{tau}");
    assert!(s.get("segment_shape_factors").is_none());
    // Per segment: listed, the shuttle's own.
    let s = json(&etact(&[
        "summary",
        "--json",
        "--set",
        AIR,
        "--set",
        CS,
        "--set",
        "environment.loss_model=per-segment",
    ]));
    let per = s["segment_shape_factors"].as_array().unwrap();
    assert_eq!(per.len(), 3);
    assert!(per[1].as_f64().unwrap() < per[0].as_f64().unwrap());
    // The text names it.
    let out = etact(&["summary", "--set", AIR, "--set", CS]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("shape factor S (cross-section)"), "{text}");
    // Absent, nothing changes: the paper's S and no new line.
    let out = etact(&["summary", "--set", AIR]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains("cross-section"), "{text}");
}

#[test]
fn bad_cross_section_values_exit_2() {
    for (set, needle) in [
        ("geometry.beam_pitch=1e-6", "geometry.beam_pitch"),
        ("geometry.beam_pitch=0", "geometry.beam_pitch"),
        ("environment.pressure=0", "environment.pressure"),
        ("environment.pressure=-1", "environment.pressure"),
        (
            "environment.accommodation_coefficient=2",
            "environment.accommodation_coefficient",
        ),
        ("environment.rarefaction=slip", "environment.rarefaction"),
        ("geometry.air_gap=0", "geometry.air_gap"),
    ] {
        assert_exit_2(
            &["summary", "--set", AIR, "--set", CS, "--set", set],
            needle,
        );
    }
}

#[test]
fn a_sweep_over_pitch_and_pressure_equals_summary() {
    let dir = std::env::temp_dir().join(format!("etact-cs-sweep-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("s.json");
    std::fs::write(
        &spec,
        format!(
            r#"{{ "base": "{}",
                 "vary": {{ "geometry.beam_pitch": {{ "values": [4e-6, 10e-6, 40e-6] }},
                            "environment.pressure": {{ "values": [1e4, 101325] }},
                            "environment.medium": {{ "values": ["air"] }},
                            "environment.shape_factor": {{ "values": ["cross-section"] }} }},
                 "sampling": "grid",
                 "outputs": ["shape_factor", "rise_time_s"] }}"#,
            data("paper-table2-v.json")
        ),
    )
    .unwrap();
    let csv = dir.join("s.csv");
    let out = etact(&[
        "sweep",
        "--force",
        "--spec",
        spec.to_str().unwrap(),
        "--out",
        csv.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |n: &str| header.iter().position(|h| *h == n).unwrap();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 6);
    for r in &rows {
        let s = json(&etact(&[
            "summary",
            "--json",
            "--set",
            AIR,
            "--set",
            CS,
            "--set",
            &format!("geometry.beam_pitch={}", r[col("geometry.beam_pitch")]),
            "--set",
            &format!("environment.pressure={}", r[col("environment.pressure")]),
        ]));
        let got: f64 = r[col("shape_factor")].parse().unwrap();
        assert_eq!(got.to_bits(), s["shape_factor"].as_f64().unwrap().to_bits());
    }
    // A closer pitch and a lower pressure lose less.
    let sf = |pitch: &str, p: &str| -> f64 {
        rows.iter()
            .find(|r| {
                r[col("geometry.beam_pitch")].parse::<f64>().unwrap()
                    == pitch.parse::<f64>().unwrap()
                    && r[col("environment.pressure")].parse::<f64>().unwrap()
                        == p.parse::<f64>().unwrap()
            })
            .unwrap()[col("shape_factor")]
        .parse()
        .unwrap()
    };
    assert!(sf("4e-6", "101325") < sf("10e-6", "101325"));
    assert!(sf("10e-6", "101325") < sf("40e-6", "101325"));
    assert!(sf("10e-6", "1e4") < sf("10e-6", "101325"));
    let _ = std::fs::remove_dir_all(&dir);
}
