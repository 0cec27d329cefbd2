//! The harness at reduced resolution: criteria evaluated, files written, CSVs valid,
//! overwrite refused with an error a library user can act on.

use std::fs;
use std::path::Path;
use std::sync::OnceLock;

use etact_validation::{
    ReportOutcome, Resolution, StudyScope, ValidationError, ValidationOptions, run,
};

use super::common::scratch;

/// One reduced run shared by the tests that only read its output.
fn reduced() -> &'static ReportOutcome {
    static OUTCOME: OnceLock<ReportOutcome> = OnceLock::new();
    OUTCOME.get_or_init(|| {
        run(&ValidationOptions {
            resolution: Resolution::Reduced,
            study: StudyScope::Quick,
            ..ValidationOptions::new(scratch("reduced"))
        })
        .expect("the report is produced")
    })
}

#[test]
fn fig5_criteria_are_evaluated_and_pass() {
    let out = reduced();
    let fig5: Vec<_> = out
        .criteria
        .iter()
        .filter(|c| c.name.starts_with("Fig. 5"))
        .collect();
    // 4 panels × 2 media.
    assert_eq!(fig5.len(), 8);
    for c in &fig5 {
        assert!(c.measured.is_finite() && c.measured >= 0.0, "{c:?}");
        assert_eq!(c.passed, c.measured < c.limit, "{c:?}");
        assert!(c.passed, "{}: {:e} ≥ {:e}", c.name, c.measured, c.limit);
    }
    // The temperature limit is 0.05 K, the displacement limit 0.1 % of steady.
    assert!(fig5.iter().any(|c| c.limit == 0.05 && c.unit == "K"));
    assert!(fig5.iter().any(|c| c.limit == 1e-3 && c.unit.is_empty()));
}

#[test]
fn pulse_train_criteria_are_evaluated_and_pass() {
    let out = reduced();
    let pulses: Vec<_> = out
        .criteria
        .iter()
        .filter(|c| c.name.starts_with("Pulse train"))
        .collect();
    // Temperature and displacement, V in vacuum and in air; the Fig. 5 limits.
    assert_eq!(pulses.len(), 4);
    for c in &pulses {
        assert!(c.measured.is_finite() && c.measured >= 0.0, "{c:?}");
        assert!(c.passed, "{}: {:e} ≥ {:e}", c.name, c.measured, c.limit);
        assert!(c.limit == 0.05 || c.limit == 1e-3, "{c:?}");
    }
}

#[test]
fn table5_findings_match_the_table() {
    let out = reduced();
    let t5: Vec<_> = out
        .findings
        .iter()
        .filter(|f| f.source == "Table 5")
        .collect();
    let md = fs::read_to_string(out.out_dir.join("report.md")).unwrap();
    let table: Vec<&str> = md
        .lines()
        .filter(|l| l.starts_with("| V |") || l.starts_with("| Z |"))
        .filter(|l| l.ends_with("| agree |") || l.ends_with("| disagree |"))
        .collect();
    let disagree_rows: Vec<&str> = table
        .iter()
        .copied()
        .filter(|l| l.ends_with("| disagree |"))
        .collect();
    // 28 rows: 7 parameters × 2 media × the V and Z designs, one finding each.
    assert_eq!(table.len(), 28);
    assert_eq!(t5.len(), table.len());
    let not_reproduced: Vec<_> = t5.iter().filter(|f| !f.reproduced).collect();
    assert_eq!(not_reproduced.len(), disagree_rows.len());
    // The model's known disagreement with the paper: h0 in air, for both designs, where
    // the printed shape factor makes ε0 fall with h0 faster than the smaller H speeds the
    // response. Any other disagreement, or this one disappearing, must be looked at.
    assert_eq!(disagree_rows.len(), 2, "{disagree_rows:#?}");
    for (row, shape) in disagree_rows.iter().zip(["V", "Z"]) {
        assert!(row.starts_with(&format!("| {shape} | air | h0 |")), "{row}");
    }
    for f in &not_reproduced {
        assert!(
            f.claim.contains("d(h0)") && f.claim.contains("air"),
            "{f:?}"
        );
    }
    // A disagreement with the paper is a finding, not a failure of the software.
    assert!(out.passed());
}

#[test]
fn figure_claims_are_findings() {
    let out = reduced();
    let figs: Vec<_> = out
        .findings
        .iter()
        .filter(|f| f.source.starts_with("Fig."))
        .collect();
    // Figs. 9–10 (four) and Fig. 8 (four).
    assert_eq!(figs.len(), 8);
    for f in &figs {
        assert!(!f.detail.is_empty());
    }
}

/// A finite-volume grid too coarse for the stated limits makes the cross-checks fail:
/// they can fail, and the report is still written.
#[test]
fn a_coarse_grid_fails_the_cross_checks() {
    let mut options = ValidationOptions {
        resolution: Resolution::Reduced,
        study: StudyScope::Skip,
        ..ValidationOptions::new(scratch("coarse"))
    };
    options.fv.cells_per_beam = 4;
    let out = run(&options).unwrap();
    assert!(!out.passed());
    assert!(out.failures().any(|c| c.name.starts_with("Fig. 5")));
    assert!(out.out_dir.join("index.html").is_file());
}

/// The quick work-precision study is run into the report directory and embedded.
#[test]
fn the_work_precision_study_is_in_the_report() {
    let out = reduced();
    for name in [
        "work-precision.csv",
        "work-precision.md",
        "work-precision.svg",
    ] {
        let path = out.out_dir.join("work-precision").join(name);
        assert!(out.files.contains(&path), "{} not listed", path.display());
        assert!(fs::metadata(&path).unwrap().len() > 0);
    }
    let html = fs::read_to_string(out.out_dir.join("index.html")).unwrap();
    assert!(html.contains("Work-precision study"));
}

fn check_csv(path: &Path) {
    let text = fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    assert!(header.len() >= 2, "{}", path.display());
    let mut rows = 0;
    for line in lines {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells.len(), header.len(), "{}: {line}", path.display());
        for c in cells {
            let v: f64 = c
                .parse()
                .unwrap_or_else(|_| panic!("{}: `{c}`", path.display()));
            assert!(v.is_finite(), "{}: {c}", path.display());
        }
        rows += 1;
    }
    assert!(rows >= 2, "{}", path.display());
}

#[test]
fn files_exist_and_csvs_parse() {
    let out = reduced();
    let dir = &out.out_dir;
    for name in [
        "index.html",
        "report.md",
        "fig5a.svg",
        "fig5b.svg",
        "fig5c.svg",
        "fig5d.svg",
        "fig6a.svg",
        "fig6b.svg",
        "fig6c.svg",
        "line_vs_vz_vacuum.svg",
        "line_vs_vz_air.svg",
        "fig9.svg",
        "fig10.svg",
        "pulse_a.svg",
        "pulse_b.svg",
        "accumulation.svg",
        "max_frequency.svg",
        "table5_lb.svg",
        "table5_b.svg",
        "table5_h0.svg",
        "table5_m.svg",
        "table5_h1.svg",
        "table5_ls.svg",
        "table5_ha.svg",
        "table5_zoom.svg",
        "mechanics_stroke.svg",
        "mechanics_blocked_force.svg",
        "fig8a.svg",
        "fig8b.svg",
        "fig8c_vacuum.svg",
        "fig8c_air.svg",
        "fig8c_normalised_vacuum.svg",
        "fig8c_normalised_air.svg",
        "fig8d_cycle.svg",
        "fig8d_onset.svg",
        "pareto.svg",
        "laws_error.svg",
        "laws_map.svg",
        "bode_magnitude.svg",
        "bode_phase.svg",
        "bode_laws.svg",
    ] {
        let p = dir.join(name);
        assert!(p.is_file(), "{} missing", p.display());
        assert!(
            fs::metadata(&p).unwrap().len() > 500,
            "{} too small",
            p.display()
        );
        if name.ends_with(".svg") {
            let csv = p.with_extension("csv");
            assert!(csv.is_file(), "{} missing", csv.display());
            let svg = fs::read_to_string(&p).unwrap();
            assert!(svg.trim_start().starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
        }
    }
    let mut csvs = 0;
    for entry in fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        let name = p.file_name().unwrap().to_string_lossy().to_string();
        assert!(!name.starts_with('.'), "temporary file left behind: {name}");
        if name.ends_with(".csv") {
            check_csv(&p);
            csvs += 1;
        }
    }
    // Ten for the paper's figures, five for periodic driving (max_frequency_fv.csv too),
    // eight for Table 5 (one per parameter and the rows near the design), five for the
    // mechanics past buckling and inertia (four figures and quasi_static_criterion.csv),
    // one for the Pareto front of the design exploration, two for the line beam against
    // V and Z, six for Fig. 8a–c, three for the comparison benchmark's sweep and two for
    // the temperature-dependent laws against the closed form, two for the shape factor
    // from the cross-section (shielding and the map over b/h0), three for the Bode
    // plots.
    assert_eq!(csvs, 47);
    // Every file reported as written exists.
    for f in &out.files {
        assert!(f.is_file(), "{}", f.display());
    }
    // The Fig. 5 CSVs hold the whole 16 ms cycle.
    let text = fs::read_to_string(dir.join("fig5a.csv")).unwrap();
    let last: f64 = text
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((last - 16e-3).abs() < 1e-12);
}

/// The frequency response: the closed form's and the finite volumes' displacement
/// transfers agree, cut-offs to 1e-4, magnitudes to 1e-4 up to 100 kHz and phases to
/// 1e-3 rad up to 1 MHz, on the four Table 2 cases (12 criteria).
#[test]
fn bode_checks_pass() {
    let out = reduced();
    let bode: Vec<_> = out
        .criteria
        .iter()
        .filter(|c| c.name.starts_with("Bode"))
        .collect();
    assert_eq!(bode.len(), 12);
    for c in &bode {
        assert!(c.passed && c.measured < c.limit, "{c:?}");
    }
    let md = fs::read_to_string(out.out_dir.join("report.md")).unwrap();
    assert!(md.contains("negative electrothermal feedback"));
}

/// Sect. 4: the benchmark's cross-checks (the Fig. 5 limits on every curve of U, V and
/// Z, vacuum and air) pass, and its three claims are findings.
#[test]
fn comparison_benchmark_checks_and_findings() {
    let out = reduced();
    let fig8: Vec<_> = out
        .criteria
        .iter()
        .filter(|c| c.name.starts_with("Fig. 8"))
        .collect();
    assert_eq!(fig8.len(), 12);
    for c in &fig8 {
        assert!(c.passed && c.measured < c.limit, "{c:?}");
    }
    let claims: Vec<_> = out
        .findings
        .iter()
        .filter(|f| f.source.starts_with("Fig. 8"))
        .collect();
    assert_eq!(claims.len(), 4);
    // Overshoot, stroke and the heating/cooling order are reproduced; the force claim
    // is not in air (the U out-forces the Z there), a finding with its numbers.
    for f in &claims {
        assert_eq!(f.reproduced, !f.claim.contains("force"), "{f:?}");
        assert!(!f.detail.is_empty());
    }
    let md = fs::read_to_string(out.out_dir.join("report.md")).unwrap();
    assert!(md.contains("The U's overshoot") && md.contains("benchmark's sweep"));
}

#[test]
fn html_is_self_contained() {
    let out = reduced();
    let html = fs::read_to_string(out.out_dir.join("index.html")).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>"));
    assert!(html.contains("<meta charset=\"utf-8\">"));
    // 13 figures, 8 of Table 5, the work-precision diagram, the 4 of the mechanics
    // past buckling and inertia, the Pareto front, the two of the line beam, the six of
    // Fig. 8a–c, the two of the temperature-dependent laws and the two of the shape
    // factor from the cross-section, and the three Bode plots.
    assert_eq!(html.matches("<svg").count(), 42, "every figure inlined");
    assert!(!html.contains("<script"), "no script");
    assert!(
        !html.contains("http://")
            || html.matches("http://").count()
                == html.matches("xmlns=\"http://www.w3.org/2000/svg\"").count(),
        "no network references other than the SVG namespace"
    );
    assert!(!html.contains("https://"));
    assert!(html.contains("Cross-checks of the software"));
    assert!(html.contains("Findings: the paper"));
}

#[test]
fn existing_out_dir_is_refused_without_force() {
    let dir = scratch("refuse");
    fs::create_dir_all(&dir).unwrap();
    fs::write(dir.join("keep.txt"), "user data").unwrap();
    let options = ValidationOptions {
        resolution: Resolution::Reduced,
        study: StudyScope::Skip,
        ..ValidationOptions::new(dir.clone())
    };
    let err = run(&options).unwrap_err();
    assert!(
        matches!(err, ValidationError::OutDirNotEmpty { .. }),
        "{err}"
    );
    assert!(err.is_usage());
    // The message speaks to a library user, not of command-line flags.
    let message = err.to_string();
    assert!(
        message.contains("not allowed") && !message.contains("--"),
        "{message}"
    );
    // Nothing was written.
    assert_eq!(fs::read_dir(&dir).unwrap().count(), 1);
    // With force the report is written beside the existing file.
    let out = run(&ValidationOptions {
        force: true,
        ..options
    })
    .unwrap();
    assert!(out.out_dir.join("index.html").is_file());
    assert_eq!(
        fs::read_to_string(dir.join("keep.txt")).unwrap(),
        "user data"
    );
    // An empty existing directory is fine without force.
    let empty = scratch("empty");
    fs::create_dir_all(&empty).unwrap();
    run(&ValidationOptions {
        resolution: Resolution::Reduced,
        study: StudyScope::Skip,
        ..ValidationOptions::new(empty)
    })
    .unwrap();
}

#[test]
fn out_path_that_is_a_file_is_refused() {
    let dir = scratch("file");
    fs::create_dir_all(&dir).unwrap();
    let file = dir.join("report");
    fs::write(&file, "x").unwrap();
    let err = run(&ValidationOptions {
        resolution: Resolution::Reduced,
        force: true,
        ..ValidationOptions::new(file)
    })
    .unwrap_err();
    assert!(
        matches!(err, ValidationError::NotADirectory { .. }),
        "{err}"
    );
    assert!(err.is_usage());
}
