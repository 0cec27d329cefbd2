//! `etact report`: the report page of one design.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use etact::FvOptions;
use etact_validation::{DesignReportOptions, Progress, ValidationError};
use indicatif::ProgressBar;

use crate::args::{InputArgs, open_unit, positive};
use crate::failure::Failure;
use crate::progress;

/// Write the report page of one design into a directory: the heating/cooling transient
/// by both solvers, temperature profiles, the mechanics (closed form, frame, nonlinear,
/// with the buckling ratios), a pulse train with its periodic steady state, the
/// warnings, and every number in a table with its CSV.
///
/// The page (index.html) is self-contained and offline: inline SVG and CSS, no script.
#[derive(Debug, Args)]
pub struct ReportArgs {
    #[command(flatten)]
    input: InputArgs,
    /// Report directory (created if absent; must be empty unless --force).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Write into an existing non-empty directory.
    #[arg(long)]
    force: bool,
    /// Pulse period T [s] of the pulse train (default: the period of the maximum
    /// operating frequency for the --residual at the --duty).
    #[arg(long, value_name = "T", allow_negative_numbers = true, value_parser = positive)]
    period: Option<f64>,
    /// Duty cycle D of the pulse train: the on-time over the period, in (0, 1).
    #[arg(long, value_name = "D", default_value_t = 0.5, value_parser = open_unit)]
    duty: f64,
    /// Largest residual displacement of the maximum operating frequency, as a fraction
    /// of the stroke, in (0, D).
    #[arg(long, value_name = "F", default_value_t = etact_validation::DEFAULT_RESIDUAL,
          allow_negative_numbers = true, value_parser = open_unit)]
    residual: f64,
    /// FV: cells per beam.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(2..=1_000_000),
          help = format!("FV: cells per beam [default: {}]", FvOptions::default().cells_per_beam))]
    cells_per_beam: Option<u64>,
    /// FV: relative tolerance of CVODE.
    #[arg(long, value_name = "R", value_parser = positive, allow_negative_numbers = true,
          help = format!("FV: relative tolerance of CVODE [default: {:e}]", FvOptions::default().rtol))]
    rtol: Option<f64>,
    /// FV: absolute tolerance of CVODE [K].
    #[arg(long, value_name = "A", value_parser = positive, allow_negative_numbers = true,
          help = format!("FV: absolute tolerance of CVODE [K] [default: {:e}]", FvOptions::default().atol))]
    atol: Option<f64>,
    /// Frame models: impose the shuttle's own thermal expansion at the beam ends.
    #[arg(long)]
    shuttle_expansion: bool,
}

/// The report's sections on a progress bar.
struct Bar(ProgressBar);

impl Progress for Bar {
    fn section(&mut self, name: &str, steps: u64) {
        self.0.set_message(name.to_string());
        self.0.set_length(steps);
        self.0.set_position(0);
    }

    fn step(&mut self) {
        self.0.inc(1);
    }
}

/// Runs the command.
pub fn run(a: &ReportArgs, out: &mut impl Write) -> Result<(), Failure> {
    if a.residual >= a.duty {
        return Err(Failure::input(format!(
            "--residual = {} is out of range: valid range is (0, duty = {})",
            a.residual, a.duty
        )));
    }
    let design = a.input.design()?;
    let mut options = DesignReportOptions::new(&a.out);
    options.force = a.force;
    options.period = a.period;
    options.duty = a.duty;
    options.residual = a.residual;
    options.frame.shuttle_expansion = a.shuttle_expansion;
    if let Some(n) = a.cells_per_beam {
        options.fv.cells_per_beam = n as usize;
    }
    if let Some(r) = a.rtol {
        options.fv.rtol = r;
    }
    if let Some(t) = a.atol {
        options.fv.atol = t;
    }
    let mut bar = Bar(progress::bar(1, "report"));
    let outcome = etact_validation::design_report_with_progress(&design, &options, &mut bar);
    bar.0.finish_and_clear();
    let outcome = outcome.map_err(failure)?;
    super::warn(&outcome.warnings);
    writeln!(
        out,
        "report written to {} in {:.2} s (pulse train at T = {:.4e} s; maximum operating frequency {:.4e} Hz; {} warnings)",
        outcome.out_dir.join("index.html").display(),
        outcome.elapsed.as_secs_f64(),
        outcome.period_s,
        outcome.max_frequency_hz,
        outcome.warnings.len()
    )?;
    Ok(())
}

/// Exit 2 for what the caller can fix (the output directory, the options, a request a
/// model refuses), 1 for a failed computation or a failed write.
pub(crate) fn failure(e: ValidationError) -> Failure {
    match &e {
        ValidationError::OutDirNotEmpty { .. } => {
            Failure::input(format!("{e} (--force overwrites)"))
        }
        _ if e.is_usage() => Failure::input(e),
        ValidationError::Params { .. } => Failure::input(e),
        ValidationError::Model { source, .. } if source.is_input() => Failure::input(e),
        _ => Failure::failed(e),
    }
}
