//! The report of a fit: the data against the fitted model, the residuals, the fitted
//! parameters with their uncertainty and correlations, and how the search went.
//!
//! [`fit_report`] writes one self-contained directory the way the design report does:
//! `index.html` (inline CSS and SVG, no script, no network), `report.md`, per data
//! series one figure of the data against the fit and one of the residuals (each an SVG
//! with the CSV of its curves beside it), and `fitted-params.json`, the base design
//! with the fitted values.

use std::path::PathBuf;

use etact_fit::{DatasetFit, FitResult, SeriesFit, Uncertainties};
use plotters::style::RGBColor;

use crate::design_report::numbers::sig;
use crate::doc::{Block, Document};
use crate::error::ValidationError;
use crate::output::{Csv, OutDir};
use crate::plot::{BLUE, Chart, Legend, RED, Series, Stroke, write_figure};

/// Title of the page.
const TITLE: &str = "etact fit report";

/// Size of every figure \[px\].
const FIGURE: (u32, u32) = (720, 440);

/// Dark grey: the model at the start values and the zero line of the residuals.
const GREY: RGBColor = RGBColor(90, 90, 90);

/// Where the fit report goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FitReportOptions {
    /// Report directory, created if absent.
    pub out_dir: PathBuf,
    /// Write into an existing non-empty directory (files of the same name are replaced);
    /// without it such a directory is refused with [`ValidationError::OutDirNotEmpty`].
    pub force: bool,
}

impl FitReportOptions {
    /// The report into `out_dir`, refusing a non-empty directory.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            force: false,
        }
    }
}

/// What a fit report wrote.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FitReportOutcome {
    /// The report directory.
    pub out_dir: PathBuf,
    /// Files written, in order (`index.html` last).
    pub files: Vec<PathBuf>,
}

/// Writes the report of `result` into `options.out_dir`.
///
/// Refuses an existing non-empty directory unless `options.force`, a path that is a
/// file, and a directory that cannot be written. Every file is written under a
/// temporary name and renamed into place; `index.html` comes last.
pub fn fit_report(
    result: &FitResult,
    options: &FitReportOptions,
) -> Result<FitReportOutcome, ValidationError> {
    let mut out = OutDir::prepare(&options.out_dir, options.force)?;
    let mut doc = Document {
        title: TITLE.into(),
        ..Document::default()
    };
    introduction(&mut doc, result);
    doc.heading(1, "Warnings");
    if result.warnings.is_empty() {
        doc.para("None.");
    } else {
        doc.list(result.warnings.clone());
    }
    statistics(&mut doc, result);
    parameters(&mut doc, result);
    correlation(&mut doc, result);
    doc.heading(1, "Data against the fit");
    for (i, d) in result.datasets.iter().enumerate() {
        doc.heading(2, format!("Data set {}: {} ({})", i + 1, d.label, d.kind));
        for s in &d.series {
            let stem = format!("{}_{}", i + 1, file_part(&s.name));
            doc.push(fit_figure(&mut out, d, s, &stem)?);
            doc.push(residual_figure(&mut out, d, s, &stem)?);
        }
    }
    starts(&mut doc, result);
    let params = serde_json::to_string_pretty(&result.params)
        .expect("the parameters serialise as JSON")
        + "\n";
    out.write("fitted-params.json", params.as_bytes())?;
    files(&mut doc);
    out.write("report.md", doc.markdown().as_bytes())?;
    out.write("index.html", doc.html().as_bytes())?;
    out.commit()?;
    Ok(FitReportOutcome {
        out_dir: options.out_dir.clone(),
        files: out.written().to_vec(),
    })
}

/// What was fitted, on which data, and how to read the page.
fn introduction(doc: &mut Document, r: &FitResult) {
    let keys: Vec<String> = r
        .parameters
        .iter()
        .map(|p| format!("`{}`", p.key))
        .collect();
    let data: Vec<String> = r
        .datasets
        .iter()
        .map(|d| format!("{} ({}, {} rows)", d.label, d.kind, d.axis.len()))
        .collect();
    doc.para(format!(
        "A weighted least-squares fit (Levenberg–Marquardt from {} start(s)) of {} to {}. \
         {} In the figures the data are markers, the fitted model a solid line and the model \
         at the start values of the base design a dashed line; the residuals are data − \
         model, with the stated uncertainties ±σ as dashed lines where given. Every figure is \
         an SVG file in this directory with the CSV of its curves beside it (SI units); \
         fitted-params.json is the base design with the fitted values.",
        r.starts.len(),
        keys.join(", "),
        data.join("; "),
        if r.converged {
            "The best start converged."
        } else {
            "The best start did not converge: the values are where the search stopped."
        }
    ));
}

/// χ²/dof, residual RMS, counts and how the uncertainties were obtained, then the
/// residual RMS of each series.
fn statistics(doc: &mut Document, r: &FitResult) {
    doc.heading(1, "Fit statistics");
    let uncertainties = match r.uncertainties {
        Uncertainties::Stated => {
            "stated (sigma_ columns): covariance (JᵀJ)⁻¹ of the weighted residuals"
        }
        Uncertainties::Estimated => "estimated from the residuals: covariance scaled by χ²/dof",
    };
    let rows = [
        ("χ²/dof", sig(r.chi2_per_dof, 5)),
        ("weighted residual RMS √(χ²/points)", sig(r.residual_rms, 5)),
        ("points", r.points.to_string()),
        ("degrees of freedom", r.dof.to_string()),
        ("converged", yes_no(r.converged).into()),
        ("uncertainties", uncertainties.into()),
        ("model evaluations", r.evaluations.to_string()),
    ];
    doc.table(
        &["quantity", "value"],
        rows.into_iter().map(|(q, v)| vec![q.into(), v]).collect(),
    );
    let rows = r
        .datasets
        .iter()
        .flat_map(|d| {
            d.series.iter().map(|s| {
                vec![
                    d.label.clone(),
                    s.name.clone(),
                    s.data.len().to_string(),
                    format!("{} {}", sig(s.residual_rms, 4), unit_of(&s.name)),
                    yes_no(s.sigma.is_some()).into(),
                ]
            })
        })
        .collect();
    let header = cols("data set|series|points|RMS of data − model|σ stated");
    doc.table(&header, rows);
}

/// The fitted keys: value, standard error, 95 % interval, start, bounds and scale.
fn parameters(doc: &mut Document, r: &FitResult) {
    doc.heading(1, "Parameters");
    doc.para(
        "The 95 % interval is Student's t on the residuals' degrees of freedom, symmetric in \
         the search scale (in ln of the value for a log-scaled key). A key without a standard \
         error is not identifiable from the data.",
    );
    let rows = r
        .parameters
        .iter()
        .map(|p| {
            vec![
                p.key.clone(),
                sig(p.value, 6),
                p.std_error
                    .map_or_else(|| "not identifiable".into(), |e| sig(e, 3)),
                p.ci95.map_or_else(
                    || "—".into(),
                    |[lo, hi]| format!("[{}, {}]", sig(lo, 5), sig(hi, 5)),
                ),
                sig(p.start, 6),
                format!("[{}, {}]", sig(p.bounds[0], 4), sig(p.bounds[1], 4)),
                format!("{:?}", p.scale).to_lowercase(),
            ]
        })
        .collect();
    let header = cols("key|value|std error|95 % interval|start|bounds|scale");
    doc.table(&header, rows);
}

/// The correlation matrix of the fitted keys.
fn correlation(doc: &mut Document, r: &FitResult) {
    doc.heading(1, "Correlation matrix");
    doc.para(format!(
        "Correlations of the fitted keys at the optimum; pairs beyond ±{} are not separately \
         identifiable.",
        etact_fit::CORRELATION_LIMIT
    ));
    let keys: Vec<String> = r.parameters.iter().map(|p| p.key.clone()).collect();
    let header = std::iter::once(String::new()).chain(keys.clone()).collect();
    let rows = (keys.into_iter().zip(&r.correlation))
        .map(|(k, row)| std::iter::once(k).chain(row.iter().map(|c| format!("{c:+.4}"))))
        .map(Iterator::collect)
        .collect();
    doc.push(Block::Table { header, rows });
}

/// Every start's outcome, the one of lowest χ² marked.
fn starts(doc: &mut Document, r: &FitResult) {
    doc.heading(1, "Starts");
    doc.para(
        "Each start in the order searched: the base design's values first, then Sobol points \
         within the bounds; values in the order of the parameter table.",
    );
    let best = r
        .starts
        .iter()
        .enumerate()
        .filter(|(_, s)| s.chi2.is_finite())
        .min_by(|a, b| a.1.chi2.total_cmp(&b.1.chi2))
        .map(|(i, _)| i);
    let list = |v: &[f64]| v.iter().map(|&x| sig(x, 6)).collect::<Vec<_>>().join("; ");
    let rows = r
        .starts
        .iter()
        .enumerate()
        .map(|(i, s)| {
            vec![
                (i + 1).to_string(),
                list(&s.start),
                list(&s.end),
                sig(s.chi2, 5),
                yes_no(s.converged).into(),
                s.termination.clone(),
                s.evaluations.to_string(),
                if best == Some(i) { "lowest χ²" } else { "" }.into(),
            ]
        })
        .collect();
    let header = cols("start|start values|end values|χ²|converged|termination|evaluations|");
    doc.table(&header, rows);
}

/// The list of files.
fn files(doc: &mut Document) {
    doc.heading(1, "Files");
    doc.list(vec![
        "index.html (this page) and report.md (the same as Markdown)".into(),
        "fitted-params.json: the base design with the fitted values".into(),
        "fit_N_COLUMN.svg, .csv (N: the data set's number): data, σ, start and fitted model".into(),
        "residuals_N_COLUMN.svg, .csv: data − fitted model, with σ (SI units)".into(),
    ]);
}

/// The figure of one series: data as markers, the fitted model solid, the model at the
/// start values dashed.
fn fit_figure(
    out: &mut OutDir,
    d: &DatasetFit,
    s: &SeriesFit,
    stem: &str,
) -> Result<Block, ValidationError> {
    let (sx, x_label) = x_axis(d);
    let all = s.data.iter().chain(&s.model).chain(&s.model_start).copied();
    let (sy, y_label) = axis(&quantity(&s.name), unit_of(&s.name), all);
    let pts = |v: &[f64]| xy(&d.axis, (sx, sy), v.iter().copied());
    let start = pts(&s.model_start);
    let chart = Chart {
        file: format!("fit_{stem}.svg"),
        title: format!("{}: data against the fit", s.name),
        x_label,
        y_label,
        series: vec![
            Series::new("data", pts(&s.data), BLUE, Stroke::Markers),
            Series::new("model at the start values", start, GREY, Stroke::Dashed),
            Series::new("fitted model", pts(&s.model), RED, Stroke::Solid),
        ],
        legend: Legend::AboveRight,
    };
    let mut csv = Csv::default()
        .column(d.axis_name, d.axis.clone())
        .column(&s.name, s.data.clone());
    if let Some(sigma) = &s.sigma {
        csv = csv.column(&sigma_name(&s.name), sigma.clone());
    }
    let csv = csv
        .column(&format!("{}_model_start", s.name), s.model_start.clone())
        .column(&format!("{}_model", s.name), s.model.clone());
    write_figure(
        out,
        &chart,
        FIGURE,
        &csv,
        format!(
            "{} of {} against {}: data (markers), fitted model (solid), model at the start \
             values (dashed).",
            s.name, d.label, d.axis_name
        ),
    )
}

/// The residuals of one series, data − model (a phase wrapped to ±180°), with ±σ where
/// stated.
fn residual_figure(
    out: &mut OutDir,
    d: &DatasetFit,
    s: &SeriesFit,
    stem: &str,
) -> Result<Block, ValidationError> {
    let period = if s.name == "phase_deg" { 360.0 } else { 0.0 };
    let residual: Vec<f64> = s
        .data
        .iter()
        .zip(&s.model)
        .map(|(y, m)| (y - m) - period * ((y - m) / 360.0).round())
        .collect();
    let (sx, x_label) = x_axis(d);
    let sigma = s.sigma.iter().flatten().copied();
    let (sy, y_label) = axis(
        "data − model",
        unit_of(&s.name),
        residual.iter().copied().chain(sigma),
    );
    let dots = xy(&d.axis, (sx, sy), residual.iter().copied());
    let zero = dots.iter().map(|&(x, _)| (x, 0.0)).collect();
    let mut series = vec![
        Series::new("", zero, GREY, Stroke::Solid),
        Series::new("data − model", dots, BLUE, Stroke::Markers),
    ];
    let mut csv = Csv::default()
        .column(d.axis_name, d.axis.clone())
        .column(&format!("{}_residual", s.name), residual.clone());
    if let Some(sigma) = &s.sigma {
        let band = |label, sign: f64| {
            let line = xy(&d.axis, (sx, sy), sigma.iter().map(|v| sign * v));
            Series::new(label, line, RED, Stroke::Dashed)
        };
        series.extend([band("±σ (stated)", 1.0), band("", -1.0)]);
        csv = csv.column(&sigma_name(&s.name), sigma.clone());
    }
    let chart = Chart {
        file: format!("residuals_{stem}.svg"),
        title: format!("{}: residuals", s.name),
        x_label,
        y_label,
        series,
        legend: Legend::AboveRight,
    };
    write_figure(
        out,
        &chart,
        FIGURE,
        &csv,
        format!(
            "Residuals of {} of {}: data − fitted model (RMS {} {}), ±σ dashed where stated.",
            s.name,
            d.label,
            sig(s.residual_rms, 4),
            unit_of(&s.name),
        ),
    )
}

/// The unit of a column name's last part (`time_s` → `s`), `""` if it has none.
fn unit_of(column: &str) -> &str {
    match column.rsplit_once('_').map(|(_, u)| u) {
        Some(u @ ("s" | "m" | "N" | "K" | "W" | "A" | "V" | "Hz")) => u,
        Some("ohm") => "Ω",
        Some("deg") => "°",
        _ => "",
    }
}

/// The quantity of a column name: `beam_mean_rise_K` → `beam mean rise`.
fn quantity(column: &str) -> String {
    let split = column
        .rsplit_once('_')
        .filter(|_| !unit_of(column).is_empty());
    split.map_or(column, |(q, _)| q).replace('_', " ")
}

/// How an axis of `quantity` in `unit` shows `values` (plotters prints at most five
/// decimals): the factor from SI that brings the largest magnitude to 1–1000, and the
/// label with the unit so prefixed, e.g. `time [ms]`, `displacement [µm]`, `magnitude
/// [×1e-6]`.
fn axis(quantity: &str, unit: &str, values: impl Iterator<Item = f64>) -> (f64, String) {
    const PREFIXES: [&str; 9] = ["f", "p", "n", "µ", "m", "", "k", "M", "G"];
    let max = values
        .filter(|v| v.is_finite())
        .fold(0.0, |m: f64, v| m.max(v.abs()));
    let e = (max > 0.0).then(|| 3 * (max.log10() / 3.0).floor() as i32);
    let e = e.unwrap_or(0);
    let prefix = usize::try_from(e / 3 + 5)
        .ok()
        .and_then(|i| PREFIXES.get(i));
    let unit = match (unit, prefix) {
        ("", _) if e == 0 => String::new(),
        ("", _) => format!(" [×1e{e}]"),
        (u, Some(p)) => format!(" [{p}{u}]"),
        (u, None) => format!(" [1e{e} {u}]"),
    };
    (10f64.powi(-e), format!("{quantity}{unit}"))
}

/// The axis of the data set's abscissa.
fn x_axis(d: &DatasetFit) -> (f64, String) {
    let column = d.axis_name;
    axis(&quantity(column), unit_of(column), d.axis.iter().copied())
}

/// A column name as part of a file name: ASCII letters, digits, `-` and `_`.
fn file_part(name: &str) -> String {
    name.replace(
        |c: char| !(c.is_ascii_alphanumeric() || c == '-' || c == '_'),
        "-",
    )
}

/// The points of `y` against `x`, each scaled by its axis' factor.
fn xy(x: &[f64], (sx, sy): (f64, f64), y: impl Iterator<Item = f64>) -> Vec<(f64, f64)> {
    x.iter().zip(y).map(|(x, y)| (x * sx, y * sy)).collect()
}

/// The column of the stated uncertainties of `column`.
fn sigma_name(column: &str) -> String {
    format!("{}{column}", etact_fit::SIGMA_PREFIX)
}

/// The header of a table from its cells separated by `|`.
fn cols(header: &str) -> Vec<&str> {
    header.split('|').collect()
}

/// `yes` or `no`, as the page colours them.
fn yes_no(b: bool) -> &'static str {
    if b { "yes" } else { "no" }
}

#[cfg(test)]
mod tests {
    use super::{axis, file_part, quantity, sig, unit_of};

    #[test]
    fn labels_numbers_and_file_names() {
        let label =
            |column: &str, v: f64| axis(&quantity(column), unit_of(column), [v].into_iter());
        assert_eq!(label("time_s", 2.0), (1.0, "time [s]".into()));
        assert_eq!(label("time_s", 8e-3), (1e3, "time [ms]".into()));
        let (scale, text) = label("displacement_m", -2e-6);
        assert_eq!((scale, text.as_str()), (1e6, "displacement [µm]"));
        assert_eq!(label("beam_mean_rise_K", 30.0).1, "beam mean rise [K]");
        assert_eq!(label("resistance_ohm", 1500.0).1, "resistance [kΩ]");
        assert_eq!(label("magnitude", 2e-6).1, "magnitude [×1e-6]");
        assert_eq!(label("magnitude", 0.0).1, "magnitude");
        assert_eq!(label("displacement_m", 1e-22).1, "displacement [1e-24 m]");
        assert_eq!(sig(171.6, 6), "171.600");
        assert_eq!(sig(2.3071e-6, 3), "2.31e-6");
        assert_eq!(sig(50.0, 4), "50");
        assert_eq!(file_part("a b/c_d"), "a-b-c_d");
    }
}
