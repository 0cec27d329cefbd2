//! The fit report of a small real fit: files written, `index.html` last, one figure per
//! series and its residuals, the fitted design read back, overwrite refused.

use std::fs;

use etact::{Params, SolverChoice, SolverSettings};
use etact_fit::{DataKind, Dataset, FitOptions, FitResult, Free, ModelSpec, Series, fit};
use etact_validation::{FitReportOptions, ValidationError, fit_report};

use crate::validation::common::scratch;

const KEY: &str = "material.thermal_conductivity";
const TRUTH: f64 = 171.6;

/// The closed form on the Table 2 V fitted to its own transient at a 10 % higher
/// conductivity.
fn small_fit() -> FitResult {
    let mut truth = Params::paper_v();
    truth.material.thermal_conductivity = TRUTH;
    let n = 40;
    let times: Vec<f64> = (1..=n).map(|i| f64::from(i) * 2e-4).collect();
    let series = |values: Vec<f64>, sigma| Series {
        name: "displacement_m".into(),
        values,
        sigma,
    };
    let truth_spec = ModelSpec::new(truth, SolverSettings::of(SolverChoice::Analytic));
    let probe = Dataset::new(
        "x",
        DataKind::Transient,
        times.clone(),
        vec![series(vec![0.0; 40], None)],
    )
    .unwrap();
    let y = truth_spec
        .predict(&[], &[], &[probe])
        .unwrap()
        .remove(0)
        .remove(0);
    let data = Dataset::new(
        "step.csv",
        DataKind::Transient,
        times,
        vec![series(y, Some(vec![1e-9; 40]))],
    )
    .unwrap();
    let base = Params::paper_v();
    let free = [Free::new(KEY, Some((50.0, 400.0)), &base).unwrap()];
    let spec = ModelSpec::new(base, SolverSettings::of(SolverChoice::Analytic));
    let result = fit(&spec, &free, &[data], &FitOptions::default()).unwrap();
    assert!(result.converged);
    result
}

#[test]
fn fit_report_writes_the_page_and_refuses_to_overwrite() {
    let result = small_fit();
    let dir = scratch("fit-report");
    let outcome = fit_report(&result, &FitReportOptions::new(&dir)).expect("the report");
    assert_eq!(outcome.out_dir, dir);

    let index = dir.join("index.html");
    assert!(index.is_file());
    assert_eq!(outcome.files.last(), Some(&index), "{:?}", outcome.files);
    for f in &outcome.files {
        assert!(f.is_file(), "{} listed but absent", f.display());
    }
    let html = fs::read_to_string(&index).unwrap();
    assert!(html.contains("etact fit report"));
    assert!(html.contains(KEY));
    assert!(!html.contains("<script"));
    let series: usize = result.datasets.iter().map(|d| d.series.len()).sum();
    assert_eq!(series, 1);
    assert_eq!(html.matches("<svg").count(), 2 * series);
    // Axis labels carry the columns' units, prefixed to the data's magnitude (times up
    // to 8 ms, displacements of µm; the residuals' axis is set by σ = 1 nm).
    for label in ["time [ms]", "displacement [µm]", "data − model [nm]"] {
        assert!(html.contains(label), "no axis label {label}");
    }
    let svgs = outcome
        .files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "svg"))
        .count();
    assert_eq!(svgs, 2 * series);
    for f in outcome
        .files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "svg"))
    {
        assert!(
            f.with_extension("csv").is_file(),
            "no CSV beside {}",
            f.display()
        );
    }

    let md = fs::read_to_string(dir.join("report.md")).unwrap();
    assert!(md.starts_with("# etact fit report"));
    assert!(md.contains(KEY));
    let json = fs::read_to_string(dir.join("fitted-params.json")).unwrap();
    let params = Params::from_json_str(&json).expect("fitted-params.json reads back");
    let k = params.material.thermal_conductivity;
    assert!((k - TRUTH).abs() < 1e-6 * TRUTH, "{k}");
    assert_eq!(k, result.parameters[0].value);

    let again = fit_report(&result, &FitReportOptions::new(&dir));
    assert!(
        matches!(again, Err(ValidationError::OutDirNotEmpty { .. })),
        "{again:?}"
    );
    let forced = FitReportOptions {
        force: true,
        ..FitReportOptions::new(&dir)
    };
    fit_report(&result, &forced).expect("with force the report is rewritten");
}
