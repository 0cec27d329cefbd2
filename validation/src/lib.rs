//! Validation report of the etact models against the paper's figures.
//!
//! [`run`] writes one self-contained report directory: `index.html` (inline CSS and
//! SVG, no script, no network), `report.md`, every figure as an SVG drawn with plotters
//! and every curve as a CSV beside its figure. It reproduces
//!
//! - Fig. 5: the analytical series against the finite-volume solution (CVODE) for the
//!   V and Z actuators of Table 2 in vacuum and in air, heating 0–8 ms then cooling
//!   8–16 ms, with the maximum and RMS differences;
//! - Fig. 6: steady displacement, blocked force and beam-mean rise against voltage;
//! - the appendix's line-shaped beam against V and Z of the same beam length and
//!   cross-section, heating and cooling, vacuum and air;
//! - Sect. 4, Figs. 7–8: the comparison benchmark of a U-shaped (hot/cold-arm)
//!   actuator with the V and Z of the same span, thin-beam section and voltage — the
//!   mid-point temperatures, the displacements by both solvers, the U's overshoot and
//!   its cause, and the sweep of each topology's free dimension;
//! - Figs. 9–10: rise time against beam length and against b/h0 at constant area;
//! - Table 5 for the V and Z designs, vacuum and air: the sign of d(response
//!   rate)/d(parameter) by central differences and over ±20 % steps, with the rate over
//!   0.5×–2× of each parameter plotted behind each sign, beside the paper's signs;
//! - periodic driving: a 20-cycle pulse train by both solvers, the accumulation of heat
//!   cycle by cycle towards the periodic steady state (computed directly by both), and
//!   the maximum operating frequency against beam length for V and Z, vacuum and air.
//!
//! - the work-precision study of the finite volumes (error against the closed form vs
//!   time, for grids × CVODE tolerances, the exact semi-discrete path and Richardson
//!   extrapolation), in full or quick form.
//!
//! Two kinds of result come back in [`ReportOutcome`]. The **criteria** are checks of
//! the software itself — the two independent solvers agree within stated limits on the
//! Fig. 5 cycle and on a pulse train; [`ReportOutcome::passed`] is false if one fails.
//! The **findings** are the paper's printed claims (the signs of Table 5, the
//! statements of Figs. 9–10) with whether the model reproduces them and why: a
//! disagreement with the paper is a result, not a failure of the software. A failed
//! criterion is not an error either: the report is still written.
//!
//! ```no_run
//! use etact_validation::{ValidationOptions, run};
//!
//! let options = ValidationOptions::new("validation-report");
//! let outcome = run(&options)?;
//! for c in &outcome.criteria {
//!     println!("{}: {} ({:e} vs limit {:e})", c.name, c.passed, c.measured, c.limit);
//! }
//! for f in outcome.disagreements() {
//!     println!("not reproduced: {} — {}", f.claim, f.detail);
//! }
//! std::process::exit(if outcome.passed() { 0 } else { 1 });
//! # Ok::<(), etact_validation::ValidationError>(())
//! ```

mod bode;
mod cases;
mod design_report;
mod doc;
mod error;
mod fig5;
mod fig6;
mod fig8;
mod fit_report;
mod laws;
mod line;
mod mechanics;
mod mechanics_sweep;
mod output;
mod pareto;
mod plot;
mod pulses;
mod report;
mod shape_factor;
mod study;
mod sweeps;
mod table5;

use std::path::PathBuf;
use std::time::Duration;

use etact_fv::FvOptions;

pub use design_report::{
    DEFAULT_RESIDUAL, DesignReportOptions, DesignReportOutcome, design_report,
    design_report_with_progress,
};
pub use error::ValidationError;
pub use fit_report::{FitReportOptions, FitReportOutcome, fit_report};
pub use report::{run, run_with_progress};

/// How finely the curves are sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Resolution {
    /// The report's resolution: 1601 samples of the Fig. 5 cycle (10 µs apart), dense
    /// sweeps for Figs. 6, 9 and 10.
    #[default]
    Full,
    /// A quick run for tests: 161 samples of the cycle (100 µs apart), a few points per
    /// sweep. The FV grid and the criteria are the same as for `Full`.
    Reduced,
}

/// How much of the work-precision study the report runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum StudyScope {
    /// The whole study (about a minute): 22–720 cells per beam × rtol 1e-3…1e-10, graded
    /// grids, the exact path, Richardson pairs, 1601 output times.
    #[default]
    Full,
    /// A small set of grids and tolerances on 161 output times (seconds).
    Quick,
    /// No study.
    Skip,
}

/// What to produce and where.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationOptions {
    /// Report directory, created if absent.
    pub out_dir: PathBuf,
    /// Sampling of the curves.
    pub resolution: Resolution,
    /// Write into an existing non-empty directory (files of the same name are replaced);
    /// without it such a directory is refused with [`ValidationError::OutDirNotEmpty`].
    pub force: bool,
    /// How much of the work-precision study to run.
    pub study: StudyScope,
    /// Grid and tolerances of the finite volumes in the cross-checks against the closed
    /// form (Fig. 5 and the pulse train); the default grid is what the criteria are
    /// stated for. A coarser grid makes them fail, which is how the harness is tested.
    pub fv: FvOptions,
}

impl ValidationOptions {
    /// The full report into `out_dir`, refusing a non-empty directory.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            resolution: Resolution::Full,
            force: false,
            study: StudyScope::Full,
            fv: FvOptions::default(),
        }
    }
}

/// Observes a report run: the sections it computes, in order, and their steps.
pub trait Progress {
    /// A section starts, with `steps` units of work.
    fn section(&mut self, name: &str, steps: u64);
    /// One unit of work of the current section is done.
    fn step(&mut self);
}

/// A [`Progress`] that ignores everything.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {
    fn section(&mut self, _name: &str, _steps: u64) {}
    fn step(&mut self) {}
}

/// One pass criterion with the number obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct Criterion {
    /// What is compared, e.g. `"Fig. 5a, V shape, vacuum: max |ΔT_analytic − ΔT_FV| …"`.
    pub name: String,
    /// The measured value, in `unit`.
    pub measured: f64,
    /// The limit, in `unit`.
    pub limit: f64,
    /// The comparison with the limit as printed, e.g. `"< 0.05 K"` or `"= 0"`.
    pub limit_text: String,
    /// Unit of `measured` and `limit` (`""` for a ratio or a count).
    pub unit: String,
    /// Whether the criterion holds.
    pub passed: bool,
}

/// A claim printed in the paper checked against the model: a finding, not a pass
/// criterion of the software.
#[derive(Debug, Clone, PartialEq)]
pub struct Finding {
    /// Where the paper makes it, e.g. `"Table 5"` or `"Fig. 9"`.
    pub source: String,
    /// The paper's claim.
    pub claim: String,
    /// Whether the model reproduces it.
    pub reproduced: bool,
    /// The numbers behind the verdict.
    pub detail: String,
}

/// Result of a report run.
#[derive(Debug, Clone)]
pub struct ReportOutcome {
    /// The report directory.
    pub out_dir: PathBuf,
    /// Files written, in order.
    pub files: Vec<PathBuf>,
    /// Every cross-check of the software with its number.
    pub criteria: Vec<Criterion>,
    /// The paper's claims (Table 5, Figs. 9–10) and whether the model reproduces them.
    pub findings: Vec<Finding>,
    /// Wall-clock time of the run.
    pub elapsed: Duration,
}

impl ReportOutcome {
    /// Whether every cross-check of the software holds (the paper's claims aside).
    pub fn passed(&self) -> bool {
        self.criteria.iter().all(|c| c.passed)
    }

    /// The paper's claims the model does not reproduce.
    pub fn disagreements(&self) -> impl Iterator<Item = &Finding> {
        self.findings.iter().filter(|f| !f.reproduced)
    }

    /// The criteria that fail.
    pub fn failures(&self) -> impl Iterator<Item = &Criterion> {
        self.criteria.iter().filter(|c| !c.passed)
    }
}

impl ReportOutcome {
    /// Prints one line per criterion and per finding, and where the report went.
    pub fn print(&self, out: &mut impl std::io::Write) -> std::io::Result<()> {
        for c in &self.criteria {
            writeln!(
                out,
                "{:4}  {}: {:.3e} {} (limit {})",
                if c.passed { "ok" } else { "FAIL" },
                c.name,
                c.measured,
                c.unit,
                c.limit_text
            )?;
        }
        for f in &self.findings {
            writeln!(
                out,
                "{}  paper, {}: {} — {}",
                if f.reproduced {
                    "reproduced    "
                } else {
                    "not reproduced"
                },
                f.source,
                f.claim,
                f.detail
            )?;
        }
        writeln!(
            out,
            "report written to {} in {:.2} s",
            self.out_dir.join("index.html").display(),
            self.elapsed.as_secs_f64()
        )
    }
}

impl ValidationError {
    /// Whether the error is the caller's (an output directory that cannot be used), as
    /// opposed to a failure while producing the report.
    pub fn is_usage(&self) -> bool {
        matches!(
            self,
            ValidationError::OutDirNotEmpty { .. }
                | ValidationError::NotADirectory { .. }
                | ValidationError::OutDirUnusable { .. }
        )
    }
}
