//! Argument groups shared by the commands, and their conversion to library settings.

use std::path::PathBuf;

use clap::{Args, ValueEnum};
use etact::{
    AnalyticOptions, Design, FrameOptions, FvOptions, Integrator, LinearSolver, MechanicsChoice,
    MechanicsModel, PAPER_TABLE2_V_JSON, Params, SolverChoice, SolverSettings, ThermalModel,
};

use crate::failure::Failure;

/// Largest number of output times or positions accepted.
pub const MAX_POINTS: usize = 10_000_000;

/// A finite number > 0.
pub fn positive(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 {
        Ok(v)
    } else {
        Err("must be a finite number > 0".into())
    }
}

/// A finite number ≥ 0.
pub fn non_negative(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v >= 0.0 {
        Ok(v)
    } else {
        Err("must be a finite number ≥ 0".into())
    }
}

/// A number in the open interval (0, 1).
pub fn open_unit(s: &str) -> Result<f64, String> {
    let v = number(s)?;
    if v > 0.0 && v < 1.0 {
        Ok(v)
    } else {
        Err("must be a number in (0, 1)".into())
    }
}

fn number(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err("must be finite".into()),
        Err(_) => Err("must be a number, e.g. 2e-3".into()),
    }
}

/// The design to compute.
#[derive(Debug, Args)]
pub struct InputArgs {
    /// Parameter file (JSON, SI units). Default: the paper's Table 2 V case in vacuum
    /// (data/paper-table2-v.json).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Override one dotted key of the parameters, e.g. geometry.beam_width=4e-6
    /// (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

impl InputArgs {
    /// The validated design.
    pub fn design(&self) -> Result<Design, Failure> {
        let text = match &self.params {
            Some(path) => etact::actuator::read_input(path).map_err(|e| {
                Failure::input(format!(
                    "cannot read parameter file {}: {e}",
                    path.display()
                ))
            })?,
            None => PAPER_TABLE2_V_JSON.to_string(),
        };
        let overrides: Vec<&str> = self.set.iter().map(String::as_str).collect();
        let params = Params::from_json_str_with(&text, &overrides).map_err(Failure::input)?;
        Design::new(&params).map_err(Failure::input)
    }
}

/// The thermal solvers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum SolverArg {
    /// Closed-form Fourier series.
    Analytic,
    /// Finite volumes integrated with SUNDIALS CVODE.
    Fv,
}

/// Time integration of the finite volumes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum IntegratorArg {
    /// SUNDIALS CVODE (BDF, band solver, analytic Jacobian).
    Cvode,
    /// Exact in time, by the eigen-decomposition of the semi-discrete system.
    Exact,
}

/// Which thermal solver, with its settings.
#[derive(Debug, Args)]
pub struct SolverArgs {
    /// Thermal solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Analytic)]
    pub solver: SolverArg,
    /// Analytic: absolute tolerance of the series truncation [K].
    #[arg(long, value_name = "K", value_parser = positive, allow_negative_numbers = true,
          help = format!("Analytic: absolute tolerance of the series truncation [K] [default: {:e}]", AnalyticOptions::default().tolerance))]
    pub tolerance: Option<f64>,
    /// FV: cells per beam.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(2..=1_000_000),
          help = format!("FV: cells per beam [default: {}, beam-mean error below 0.01 K on the paper's cases]", FvOptions::default().cells_per_beam))]
    pub cells_per_beam: Option<u64>,
    /// FV: relative tolerance of CVODE.
    #[arg(long, value_name = "R", value_parser = positive, allow_negative_numbers = true,
          help = format!("FV: relative tolerance of CVODE [default: {:e}]", FvOptions::default().rtol))]
    pub rtol: Option<f64>,
    /// FV: absolute tolerance of CVODE [K].
    #[arg(long, value_name = "A", value_parser = positive, allow_negative_numbers = true,
          help = format!("FV: absolute tolerance of CVODE [K] [default: {:e}]", FvOptions::default().atol))]
    pub atol: Option<f64>,
    /// FV: time integration.
    #[arg(
        long,
        value_enum,
        value_name = "I",
        help = "FV: time integration, cvode or exact (eigen-decomposition, no time error) [default: cvode]"
    )]
    pub integrator: Option<IntegratorArg>,
    /// Analytic: evaluate the closed form at the ambient values of the laws of
    /// material.temperature_dependence (with a warning) instead of refusing the design.
    #[arg(long)]
    pub constant_properties: bool,
    /// FV: CVODE's linear solver.
    #[arg(
        long,
        value_enum,
        value_name = "S",
        help = "FV: CVODE's linear solver, tridiagonal (Thomas with the current γ) or band (SUNDIALS' band LU) [default: tridiagonal]"
    )]
    pub linear_solver: Option<LinearSolverArg>,
}

/// CVODE's linear solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LinearSolverArg {
    /// Thomas algorithm with CVODE's current γ (no Jacobian evaluations, no setups).
    Tridiagonal,
    /// SUNDIALS' band matrix and band LU with the analytic Jacobian.
    Band,
}

impl SolverArgs {
    /// The library settings these arguments select.
    pub fn settings(&self) -> Result<SolverSettings, Failure> {
        let mut s = SolverSettings::default();
        if let Some(t) = self.tolerance {
            s.analytic.tolerance = t;
        }
        match self.solver {
            SolverArg::Analytic => {
                if self.cells_per_beam.is_some()
                    || self.rtol.is_some()
                    || self.atol.is_some()
                    || self.integrator.is_some()
                    || self.linear_solver.is_some()
                {
                    return Err(Failure::input(
                        "--cells-per-beam, --rtol, --atol, --integrator and --linear-solver apply to --solver fv only",
                    ));
                }
                s.solver = SolverChoice::Analytic;
                s.constant_properties = self.constant_properties;
            }
            SolverArg::Fv => {
                if self.constant_properties {
                    return Err(Failure::input(
                        "--constant-properties applies to --solver analytic only (the finite volumes follow material.temperature_dependence)",
                    ));
                }
                s.solver = SolverChoice::Fv;
                if let Some(n) = self.cells_per_beam {
                    s.fv.cells_per_beam = n as usize;
                }
                if let Some(r) = self.rtol {
                    s.fv.rtol = r;
                }
                if let Some(a) = self.atol {
                    s.fv.atol = a;
                }
                if let Some(l) = self.linear_solver {
                    s.fv.linear_solver = match l {
                        LinearSolverArg::Tridiagonal => LinearSolver::Tridiagonal,
                        LinearSolverArg::Band => LinearSolver::Band,
                    };
                }
                if let Some(i) = self.integrator {
                    s.fv.integrator = match i {
                        IntegratorArg::Cvode => Integrator::Cvode,
                        IntegratorArg::Exact => Integrator::Exact,
                    };
                }
            }
        }
        Ok(s)
    }

    /// The thermal model of `design`.
    pub fn model(&self, design: &Design) -> Result<Box<dyn ThermalModel>, Failure> {
        Ok(self.settings()?.model(design)?)
    }
}

/// The mechanics models.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MechanicsArg {
    /// Closed form of eqs. (42)–(43) (Castigliano), linear.
    Linear,
    /// 2-D Euler–Bernoulli frame, linear.
    Frame,
    /// 2-D frame, geometrically nonlinear (co-rotational).
    Nonlinear,
}

/// Which mechanics turns temperatures into displacement and force.
#[derive(Debug, Args)]
pub struct MechanicsArgs {
    /// Mechanics behind displacement and force: the closed form, the linear frame
    /// model, or the geometrically nonlinear frame.
    #[arg(long, value_enum, default_value_t = MechanicsArg::Linear)]
    pub mechanics: MechanicsArg,
    /// Frame models: impose the shuttle's own thermal expansion at the beam ends.
    #[arg(long)]
    pub shuttle_expansion: bool,
}

impl MechanicsArgs {
    /// The chosen mechanics.
    pub fn choice(&self) -> MechanicsChoice {
        match self.mechanics {
            MechanicsArg::Linear => MechanicsChoice::Linear,
            MechanicsArg::Frame => MechanicsChoice::Frame,
            MechanicsArg::Nonlinear => MechanicsChoice::Nonlinear,
        }
    }

    /// Options of the frame model.
    pub fn frame_options(&self) -> FrameOptions {
        FrameOptions {
            shuttle_expansion: self.shuttle_expansion,
            ..FrameOptions::default()
        }
    }

    /// Checks that the options go together.
    pub fn check(&self) -> Result<(), Failure> {
        if self.shuttle_expansion && self.mechanics == MechanicsArg::Linear {
            return Err(Failure::input(
                "--shuttle-expansion needs --mechanics frame or nonlinear",
            ));
        }
        Ok(())
    }

    /// The mechanics model of `design`.
    pub fn model(&self, design: &Design) -> Result<Box<dyn MechanicsModel>, Failure> {
        self.check()?;
        Ok(self.choice().model(design, &self.frame_options())?)
    }
}

/// Output formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// An aligned table for reading.
    Text,
    /// Comma-separated values with a header row.
    Csv,
    /// One JSON document.
    Json,
    /// JSON Lines: one object per row, written as computed.
    Jsonl,
}

impl Format {
    fn name(self) -> &'static str {
        match self {
            Format::Text => "text",
            Format::Csv => "csv",
            Format::Json => "json",
            Format::Jsonl => "jsonl",
        }
    }
}

/// How the results are printed.
#[derive(Debug, Args)]
pub struct FormatArgs {
    /// Output format (the default depends on the command).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Same as --format json.
    #[arg(long, conflicts_with = "format")]
    pub json: bool,
}

impl FormatArgs {
    /// The chosen format, `default` if none, checked against those `command` offers.
    pub fn resolve(
        &self,
        command: &str,
        default: Format,
        offered: &[Format],
    ) -> Result<Format, Failure> {
        let f = if self.json {
            Format::Json
        } else {
            self.format.unwrap_or(default)
        };
        if offered.contains(&f) {
            Ok(f)
        } else {
            let names: Vec<&str> = offered.iter().map(|f| f.name()).collect();
            Err(Failure::input(format!(
                "--format {} is not offered by {command}: use one of {}",
                f.name(),
                names.join(", ")
            )))
        }
    }
}

/// A pulse train at drive.voltage.
#[derive(Debug, Args)]
pub struct DutyArgs {
    /// Duty cycle D: the on-time over the period, in (0, 1).
    #[arg(long, value_name = "D", default_value_t = 0.5, value_parser = open_unit)]
    pub duty: f64,
}
