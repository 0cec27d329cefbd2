//! `etact fit`: effective parameters of a design from measurements, with their
//! uncertainty.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use etact::Params;
use etact::actuator::{FrequencyDrive, Shown};
use etact_fit::{DataOptions, Dataset, FitError, FitOptions, FitResult, Free, ModelSpec};
use serde::Deserialize;

use crate::args::{Format, FormatArgs, InputArgs, MechanicsArgs, SolverArgs};
use crate::failure::Failure;

/// Fit free keys of the design to measured data by weighted least squares
/// (Levenberg–Marquardt from several starts) and report each fitted value with its
/// standard error and 95 % interval, the correlations (pairs beyond ±0.99 are flagged
/// as not separately identifiable) and χ²/dof. Data are CSV files with named columns in
/// SI units: a transient under the design's drive (time_s and any of displacement_m,
/// beam_mean_rise_K, shuttle_mid_temperature_K, resistance_ohm, …), a quasi-static
/// curve (voltage_V or current_A against displacement_m, resistance_ohm, power_W, …) or
/// a frequency response (frequency_Hz, magnitude, phase_deg), each column with an
/// optional sigma_COLUMN of per-row standard uncertainties.
#[derive(Debug, Args)]
pub struct FitArgs {
    #[command(flatten)]
    input: InputArgs,
    #[command(flatten)]
    solver: SolverArgs,
    #[command(flatten)]
    mechanics: MechanicsArgs,
    #[command(flatten)]
    format: FormatArgs,
    /// A data file (CSV; repeatable: the files are fitted jointly).
    #[arg(long, value_name = "FILE.csv")]
    data: Vec<PathBuf>,
    /// The keys to fit, comma separated, each with optional bounds KEY=LO:HI (default: a
    /// decade either side of the base design's value); positive bounds are searched in
    /// ln of the value.
    #[arg(long, value_delimiter = ',', value_name = "KEY[=LO:HI],...")]
    free: Vec<String>,
    /// A fit spec (JSON: base, set, data, free, starts) instead of --params, --set,
    /// --data and --free; relative paths are beside it.
    #[arg(long, value_name = "FILE.json", conflicts_with_all = ["data", "free", "params", "set"])]
    spec: Option<PathBuf>,
    /// Number of starts: the base design's values, then Sobol points within the bounds.
    #[arg(long, value_name = "N", default_value_t = FitOptions::default().starts as u32,
          value_parser = clap::value_parser!(u32).range(1..=etact_fit::MAX_STARTS as i64))]
    starts: u32,
    /// The output a frequency-response file's magnitude and phase are of.
    #[arg(long, value_name = "NAME", default_value = "displacement_m")]
    frequency_output: String,
    /// The drive of a frequency-response file.
    #[arg(long, value_enum, default_value_t = FrequencyDriveArg::SmallSignal)]
    frequency_drive: FrequencyDriveArg,
    /// Write the base design with the fitted values to this parameter file.
    #[arg(long, value_name = "FILE.json")]
    out_params: Option<PathBuf>,
    /// Write a report page (data against fit, residuals, parameters, correlations) into
    /// this directory.
    #[arg(long, value_name = "DIR")]
    report: Option<PathBuf>,
    /// Replace an existing --out-params file and write into a non-empty --report
    /// directory.
    #[arg(long)]
    force: bool,
}

/// The drives of a frequency-response data file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FrequencyDriveArg {
    /// A small sinusoid about the design's drive: magnitudes per V (or A).
    SmallSignal,
    /// A pure AC drive of the design's amplitude: the response at twice its frequency.
    Ac,
}

/// A fit spec file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct SpecFile {
    /// The base parameter file (default: the Table 2 V).
    #[serde(default)]
    base: Option<PathBuf>,
    /// Overrides KEY=VALUE of the base.
    #[serde(default)]
    set: Vec<String>,
    /// Data files, or objects {"file", "output", "drive"}.
    data: Vec<SpecData>,
    /// Free keys: a list of names, or an object key → [lo, hi] or null.
    free: SpecFree,
    /// Number of starts.
    #[serde(default)]
    starts: Option<u32>,
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum SpecData {
    Path(PathBuf),
    File {
        file: PathBuf,
        #[serde(default)]
        output: Option<String>,
        #[serde(default)]
        drive: Option<String>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(untagged)]
enum SpecFree {
    Keys(Vec<String>),
    Bounds(serde_json::Map<String, serde_json::Value>),
}

/// What the command fits.
struct Job {
    base: Params,
    data: Vec<Dataset>,
    free: Vec<(String, Option<(f64, f64)>)>,
    starts: usize,
}

/// Runs the command.
pub fn run(a: &FitArgs, out: &mut impl Write) -> Result<(), Failure> {
    let format = a
        .format
        .resolve("fit", Format::Text, &[Format::Text, Format::Json])?;
    let job = match &a.spec {
        Some(path) => job_from_spec(a, path)?,
        None => job_from_args(a)?,
    };
    let mut spec = ModelSpec::new(job.base.clone(), a.solver.settings()?);
    a.mechanics.check()?;
    spec.mechanics = a.mechanics.choice();
    spec.frame = a.mechanics.frame_options();
    let free = job
        .free
        .iter()
        .map(|(k, b)| Free::new(k, *b, &job.base))
        .collect::<Result<Vec<_>, _>>()
        .map_err(fit_failure)?;
    check_outputs(a)?;
    let options = FitOptions {
        starts: job.starts,
        ..FitOptions::default()
    };
    let result = etact_fit::fit(&spec, &free, &job.data, &options).map_err(fit_failure)?;
    super::warn(&result.warnings);
    match format {
        Format::Json => crate::output::json_line(out, &result.to_json())?,
        _ => text(out, &result, spec.solver.solver.name())?,
    }
    if let Some(path) = &a.out_params {
        write_params(path, &result.params)?;
    }
    if let Some(dir) = &a.report {
        let options = etact_validation::FitReportOptions {
            out_dir: dir.clone(),
            force: a.force,
        };
        etact_validation::fit_report(&result, &options).map_err(super::report::failure)?;
    }
    if !result.converged {
        let mut why: Vec<&str> = result
            .starts
            .iter()
            .map(|s| s.termination.as_str())
            .collect();
        why.dedup();
        return Err(Failure::failed(format!(
            "the fit did not converge from any of its {} starts ({}); the values printed are where the best one stopped",
            result.starts.len(),
            why.join(", ")
        )));
    }
    Ok(())
}

fn fit_failure(e: FitError) -> Failure {
    if e.is_input() {
        Failure::input(e)
    } else {
        Failure::failed(e)
    }
}

fn data_options(
    a: &FitArgs,
    output: Option<&str>,
    drive: Option<&str>,
) -> Result<DataOptions, Failure> {
    let drive = match drive {
        Some("small-signal") => FrequencyDrive::SmallSignal,
        Some("ac") => FrequencyDrive::Ac,
        Some(other) => {
            return Err(Failure::input(format!(
                "data drive `{other}`: valid are small-signal and ac"
            )));
        }
        None => match a.frequency_drive {
            FrequencyDriveArg::SmallSignal => FrequencyDrive::SmallSignal,
            FrequencyDriveArg::Ac => FrequencyDrive::Ac,
        },
    };
    Ok(DataOptions {
        frequency_output: output.unwrap_or(&a.frequency_output).to_string(),
        frequency_drive: drive,
    })
}

fn job_from_args(a: &FitArgs) -> Result<Job, Failure> {
    if a.data.is_empty() {
        return Err(Failure::input(
            "no data: give one or more --data FILE.csv (or --spec FILE.json)",
        ));
    }
    if a.free.is_empty() {
        return Err(Failure::input(
            "no free key: give --free KEY[=LO:HI],... (or --spec FILE.json)",
        ));
    }
    let base = a.input.design()?.params;
    let options = data_options(a, None, None)?;
    let data = a
        .data
        .iter()
        .map(|p| Dataset::read(p, &options))
        .collect::<Result<Vec<_>, _>>()
        .map_err(fit_failure)?;
    let free = a
        .free
        .iter()
        .map(|f| parse_free(f))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Job {
        base,
        data,
        free,
        starts: a.starts as usize,
    })
}

/// `KEY` or `KEY=LO:HI`.
fn parse_free(f: &str) -> Result<(String, Option<(f64, f64)>), Failure> {
    let Some((key, range)) = f.split_once('=') else {
        return Ok((f.trim().to_string(), None));
    };
    let bad = || {
        Failure::input(format!(
            "--free `{f}`: the bounds must be LO:HI, two numbers, e.g. {key}=1e-6:4e-6"
        ))
    };
    let (lo, hi) = range.split_once(':').ok_or_else(bad)?;
    let lo: f64 = lo.trim().parse().map_err(|_| bad())?;
    let hi: f64 = hi.trim().parse().map_err(|_| bad())?;
    Ok((key.trim().to_string(), Some((lo, hi))))
}

fn job_from_spec(a: &FitArgs, path: &Path) -> Result<Job, Failure> {
    let text = etact::actuator::read_input(path)
        .map_err(|e| Failure::input(format!("cannot read fit spec {}: {e}", path.display())))?;
    let spec: SpecFile = serde_json::from_str(&text)
        .map_err(|e| Failure::input(format!("fit spec {}: {e}", path.display())))?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let beside = |p: &Path| {
        if p.is_absolute() {
            p.to_path_buf()
        } else {
            dir.join(p)
        }
    };
    let input = InputArgs {
        params: spec.base.as_deref().map(beside),
        set: spec.set.clone(),
    };
    let base = input.design()?.params;
    let mut data = Vec::new();
    for d in &spec.data {
        let (file, output, drive) = match d {
            SpecData::Path(p) => (p, None, None),
            SpecData::File {
                file,
                output,
                drive,
            } => (file, output.as_deref(), drive.as_deref()),
        };
        let options = data_options(a, output, drive)?;
        data.push(Dataset::read(&beside(file), &options).map_err(fit_failure)?);
    }
    let free = match &spec.free {
        SpecFree::Keys(k) => k.iter().map(|k| (k.clone(), None)).collect(),
        SpecFree::Bounds(m) => m
            .iter()
            .map(|(k, v)| {
                let b = match v {
                    serde_json::Value::Null => None,
                    serde_json::Value::Array(x) if x.len() == 2 => {
                        match (x[0].as_f64(), x[1].as_f64()) {
                            (Some(lo), Some(hi)) => Some((lo, hi)),
                            _ => None,
                        }
                    }
                    _ => {
                        return Err(Failure::input(format!(
                            "fit spec {}: free `{k}` takes [lo, hi] or null, not {v}",
                            path.display()
                        )));
                    }
                };
                Ok((k.clone(), b))
            })
            .collect::<Result<_, _>>()?,
    };
    Ok(Job {
        base,
        data,
        free,
        starts: spec.starts.map_or(a.starts as usize, |s| s as usize),
    })
}

/// Refuses outputs that exist, before the fit runs.
fn check_outputs(a: &FitArgs) -> Result<(), Failure> {
    if let Some(p) = &a.out_params {
        if p.exists() && !a.force {
            return Err(Failure::input(format!(
                "--out-params {} exists: pass --force to replace it",
                p.display()
            )));
        }
    }
    if let Some(d) = &a.report {
        let non_empty = d.read_dir().is_ok_and(|mut e| e.next().is_some());
        if non_empty && !a.force {
            return Err(Failure::input(format!(
                "--report {} is a non-empty directory: pass --force to write into it",
                d.display()
            )));
        }
    }
    Ok(())
}

/// Writes the fitted parameter file under a temporary name, then renames it.
fn write_params(path: &Path, p: &Params) -> Result<(), Failure> {
    let text = serde_json::to_string_pretty(p).map_err(std::io::Error::other)?;
    let tmp = path.with_extension(format!("tmp-{}", std::process::id()));
    std::fs::write(&tmp, text + "\n")
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            Failure::input(format!("cannot write --out-params {}: {e}", path.display()))
        })
}

fn text(out: &mut impl Write, r: &FitResult, solver: &str) -> std::io::Result<()> {
    writeln!(
        out,
        "fit of {} key(s) to {} points in {} data set(s), {solver} solver, {} start(s): {}",
        r.parameters.len(),
        r.points,
        r.datasets.len(),
        r.starts.len(),
        if r.converged {
            "converged"
        } else {
            "NOT converged"
        }
    )?;
    writeln!(
        out,
        "χ²/dof = {:.6} ({} dof, uncertainties {}), weighted residual RMS {:.6}, {} model evaluations",
        r.chi2_per_dof,
        r.dof,
        match r.uncertainties {
            etact_fit::Uncertainties::Stated => "stated",
            etact_fit::Uncertainties::Estimated => "estimated from the residuals",
        },
        r.residual_rms,
        r.evaluations
    )?;
    let width = r.parameters.iter().map(|p| p.key.len()).max().unwrap_or(3);
    writeln!(
        out,
        "  {:<width$}  {:>14}  {:>12}  {:>31}",
        "key", "value", "std error", "95 % interval"
    )?;
    for p in &r.parameters {
        let se = p
            .std_error
            .map_or("not identified".into(), |s| format!("{s:.4e}"));
        let ci = p
            .ci95
            .map_or("—".into(), |[lo, hi]| format!("[{lo:.6e}, {hi:.6e}]"));
        writeln!(
            out,
            "  {:<width$}  {:>14.8e}  {se:>12}  {ci:>31}",
            p.key, p.value
        )?;
    }
    writeln!(out, "correlation:")?;
    for (p, row) in r.parameters.iter().zip(&r.correlation) {
        let cells: Vec<String> = row.iter().map(|c| format!("{c:+.4}")).collect();
        writeln!(out, "  {:<width$}  {}", p.key, cells.join("  "))?;
    }
    for d in &r.datasets {
        for s in &d.series {
            writeln!(
                out,
                "  {} {}: residual RMS {} (data RMS {})",
                d.label,
                s.name,
                Shown(s.residual_rms),
                Shown(s.data_rms())
            )?;
        }
    }
    Ok(())
}
