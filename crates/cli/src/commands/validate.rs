//! `etact validate`: the validation report.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use etact_validation::{Progress, Resolution, StudyScope, ValidationOptions};
use indicatif::ProgressBar;

use crate::failure::Failure;
use crate::progress;

/// Write the validation report (the paper's Figs. 5, 6, 9, 10 and Table 5, analytical
/// against finite volumes, pulse trains, mechanics, the work-precision study) into a
/// directory.
///
/// Exit status 0 when every cross-check of the software holds and the report was
/// written, 1 when one fails (or, with --strict, when a claim of the paper is not
/// reproduced), 2 on bad input.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Report directory (created if absent; must be empty unless --force).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// A fast look: coarser curves (same grid and checks) and the quick work-precision
    /// study (seconds instead of about a minute).
    #[arg(long)]
    quick: bool,
    /// Leave the work-precision study out.
    #[arg(long)]
    no_study: bool,
    /// Write into an existing non-empty directory.
    #[arg(long)]
    force: bool,
    /// Fail (exit 1) also when a claim of the paper is not reproduced.
    #[arg(long)]
    strict: bool,
    /// Cells per beam of the finite volumes in the cross-checks (default: the solver's
    /// default, for which the limits are stated). A coarse grid makes the checks fail:
    /// a way to see that they can.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(2..=100_000))]
    fv_cells_per_beam: Option<u64>,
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
pub fn run(a: &ValidateArgs, out: &mut impl Write) -> Result<(), Failure> {
    let mut options = ValidationOptions::new(&a.out);
    options.force = a.force;
    if a.quick {
        options.resolution = Resolution::Reduced;
        options.study = StudyScope::Quick;
    }
    if a.no_study {
        options.study = StudyScope::Skip;
    }
    if let Some(n) = a.fv_cells_per_beam {
        options.fv.cells_per_beam = n as usize;
    }
    let mut bar = Bar(progress::bar(1, "validate"));
    let outcome = etact_validation::run_with_progress(&options, &mut bar).map_err(|e| {
        if matches!(e, etact_validation::ValidationError::OutDirNotEmpty { .. }) {
            Failure::input(format!("{e} (--force overwrites)"))
        } else if e.is_usage() {
            Failure::input(e)
        } else {
            Failure::failed(e)
        }
    });
    bar.0.finish_and_clear();
    let outcome = outcome?;
    outcome.print(out)?;
    let failed = outcome.failures().count();
    let not_reproduced = outcome.disagreements().count();
    if failed > 0 {
        return Err(Failure::failed(format!(
            "{failed} cross-checks of the software failed (see the report)"
        )));
    }
    if a.strict && not_reproduced > 0 {
        return Err(Failure::failed(format!(
            "--strict: {not_reproduced} claims of the paper are not reproduced (see the report's findings)"
        )));
    }
    Ok(())
}
