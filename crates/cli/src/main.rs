//! `etact`: transient temperature, displacement and force of V- and Z-shaped
//! electrothermal microactuators, from the closed-form model or the finite-volume
//! simulation.

// Doc comments here are the command's help text, with units in brackets (`[s]`), not
// rustdoc links.
#![allow(rustdoc::broken_intra_doc_links)]

use std::fmt::Display;
use std::io::{self, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use etact_actuator::{
    CycleRow, Design, Mechanics, PAPER_TABLE2_V_JSON, Params, Profile, Schedule, Summary,
    ThermalSample, Trajectory, cycle_times, max_frequency, uniform_times, validity_warnings,
};
use etact_analytic::{AnalyticModel, AnalyticOptions};
use etact_frame::{FrameMechanics, FrameOptions, FrameSummary, frame_summary};
use etact_fv::{FvError, FvOptions, FvSolver, SolverStats};
use etact_validation::ValidateArgs;
use serde_json::json;

/// Largest number of output samples accepted (each row is ~100 bytes of output).
const MAX_SAMPLES: usize = 10_000_000;
/// Largest number of profile points accepted.
const MAX_POINTS: usize = 10_000_000;

#[derive(Parser)]
#[command(
    name = "etact",
    version,
    about = "Dynamics of V- and Z-shaped electrothermal microactuators",
    long_about = "Dynamics of V- and Z-shaped electrothermal microactuators: temperature, \
shuttle displacement and force over a heating step and the cooling that follows, from the \
closed-form Fourier-series model (default) or an independent finite-volume simulation \
integrated with SUNDIALS CVODE.\n\nParameters are a JSON file in SI units (see \
data/paper-table2-v.json); without --params the paper's Table 2 V-shaped case in vacuum is \
used. Exit codes: 0 success, 1 solver failure, 2 bad input."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Steady state, eigenvalues, time constants, rise time and mechanics of one design.
    Summary {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        solver: SolverArgs,
        /// Print one JSON object instead of a table.
        #[arg(long)]
        json: bool,
        /// Number of excited modes to report (eigenvalues, time constants).
        #[arg(long, default_value_t = 10, value_name = "N")]
        modes: usize,
        /// Which mechanics gives displacement_m, blocked_force_N and stiffness_N_per_m:
        /// the closed form, the linear frame model, or the geometrically nonlinear frame.
        #[arg(long, value_enum, default_value_t = MechanicsModel::Linear)]
        mechanics: MechanicsModel,
        /// Frame models: impose the shuttle's own thermal expansion at the beam ends.
        #[arg(long)]
        shuttle_expansion: bool,
    },
    /// Time response to the drive: by default heating for drive.heating_time, then cooling
    /// for drive.cooling_time; any drive.waveform (pulse train, piecewise, sine) otherwise.
    Simulate {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        solver: SolverArgs,
        /// Output times [s] from the start of heating, comma separated (overrides --samples).
        #[arg(
            long,
            value_delimiter = ',',
            value_name = "T1,T2,...",
            allow_negative_numbers = true
        )]
        times: Option<Vec<f64>>,
        /// Number of equally spaced output times over the whole cycle.
        #[arg(long, default_value_t = 801, value_name = "N")]
        samples: usize,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Csv)]
        format: Format,
    },
    /// Pulse-train operation: per-cycle peak and residual beam-mean rise and displacement
    /// until the periodic steady state, and the static offset that remains.
    Cycles {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        solver: SolverArgs,
        /// Pulse period T [s] (pulses at drive.voltage).
        #[arg(long, value_name = "T", allow_negative_numbers = true)]
        period: f64,
        /// Duty cycle D in (0, 1].
        #[arg(
            long,
            default_value_t = 0.5,
            value_name = "D",
            allow_negative_numbers = true
        )]
        duty: f64,
        /// Largest number of cycles to simulate.
        #[arg(long, default_value_t = 1000, value_name = "N")]
        cycles: usize,
        /// Stop once peak and residual beam-mean rise are within this fraction of the
        /// periodic peak from their periodic values.
        #[arg(
            long,
            default_value_t = 1e-3,
            value_name = "F",
            allow_negative_numbers = true
        )]
        settle: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Highest pulse frequency at which the residual displacement at the end of each
    /// cooling, in periodic steady state, stays below a fraction of the stroke.
    MaxFrequency {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        solver: SolverArgs,
        /// Largest acceptable residual displacement, as a fraction of the stroke (the
        /// steady displacement of a long step at the same voltage), in (0, D).
        #[arg(long, value_name = "F", allow_negative_numbers = true)]
        residual: f64,
        /// Duty cycle D in (0, 1).
        #[arg(
            long,
            default_value_t = 0.5,
            value_name = "D",
            allow_negative_numbers = true
        )]
        duty: f64,
        /// Print JSON instead of a line of text.
        #[arg(long)]
        json: bool,
    },
    /// Write the validation report (the paper's Figs. 5, 6, 9, 10 and Table 5, analytical
    /// against finite volumes) into a directory; exit code 1 if a pass criterion fails.
    Validate {
        #[command(flatten)]
        args: ValidateArgs,
    },
    /// Temperature rise along the whole actuator at one time.
    Profile {
        #[command(flatten)]
        input: Input,
        #[command(flatten)]
        solver: SolverArgs,
        /// Time [s] from the start of heating.
        #[arg(long, value_name = "T", allow_negative_numbers = true)]
        time: f64,
        /// Number of equally spaced positions (analytic solver; the FV solver reports its
        /// cell centres).
        #[arg(long, default_value_t = 401, value_name = "N")]
        points: usize,
        /// Output format.
        #[arg(long, value_enum, default_value_t = Format::Csv)]
        format: Format,
    },
}

#[derive(Args)]
struct Input {
    /// Parameter file (JSON, SI units). Default: the paper's Table 2 V case in vacuum.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Override one dotted key of the parameters, e.g. geometry.beam_width=4e-6
    /// (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
}

#[derive(Args)]
struct SolverArgs {
    /// Thermal solver.
    #[arg(long, value_enum, default_value_t = Solver::Analytic)]
    solver: Solver,
    /// Analytic: absolute tolerance of the series truncation [K].
    #[arg(
        long,
        default_value_t = AnalyticOptions::default().tolerance,
        value_name = "K",
        allow_negative_numbers = true
    )]
    tolerance: f64,
    /// FV: cells per beam (default: beam-mean error below 0.01 K on the paper's cases).
    #[arg(long, value_name = "N")]
    cells_per_beam: Option<usize>,
    /// FV: relative tolerance of CVODE.
    #[arg(long, value_name = "R", allow_negative_numbers = true)]
    rtol: Option<f64>,
    /// FV: absolute tolerance of CVODE [K].
    #[arg(long, value_name = "A", allow_negative_numbers = true)]
    atol: Option<f64>,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Solver {
    /// Closed-form Fourier series.
    Analytic,
    /// Finite volumes integrated with CVODE.
    Fv,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MechanicsModel {
    /// Closed form of eqs. (42)–(43) (Castigliano), linear.
    Linear,
    /// 2-D Euler–Bernoulli frame, linear.
    Frame,
    /// 2-D frame, geometrically nonlinear (co-rotational).
    Nonlinear,
}

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Format {
    Csv,
    Json,
}

/// A failure with its exit code: 2 for bad input, 1 for a solver or output failure.
struct Failure {
    code: u8,
    message: String,
}

fn input_error(e: impl Display) -> Failure {
    Failure {
        code: 2,
        message: e.to_string(),
    }
}

/// FV errors: settings, times, drives and sizes the solver refuses are bad input (2);
/// a failure while solving is 1.
fn fv_error(e: FvError) -> Failure {
    match e {
        FvError::InvalidOption { .. }
        | FvError::InvalidTime { .. }
        | FvError::InvalidSchedule { .. }
        | FvError::InvalidPulseTrain { .. }
        | FvError::TooLarge { .. } => input_error(e),
        e => solver_error(e),
    }
}

fn solver_error(e: impl Display) -> Failure {
    Failure {
        code: 1,
        message: e.to_string(),
    }
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("etact: error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}

fn load_design(input: &Input) -> Result<Design, Failure> {
    let text = match &input.params {
        Some(path) => std::fs::read_to_string(path).map_err(|e| {
            input_error(format!(
                "cannot read parameter file {}: {e}",
                path.display()
            ))
        })?,
        None => PAPER_TABLE2_V_JSON.to_string(),
    };
    let overrides: Vec<&str> = input.set.iter().map(String::as_str).collect();
    let params = Params::from_json_str_with(&text, &overrides).map_err(input_error)?;
    Design::new(&params).map_err(input_error)
}

/// The thermal solver chosen on the command line.
enum Thermal {
    Analytic(Box<AnalyticModel>),
    Fv(Box<FvSolver>),
}

impl Thermal {
    fn new(design: &Design, args: &SolverArgs) -> Result<Self, Failure> {
        match args.solver {
            Solver::Analytic => {
                if args.cells_per_beam.is_some() || args.rtol.is_some() || args.atol.is_some() {
                    return Err(input_error(
                        "--cells-per-beam, --rtol and --atol apply to --solver fv only",
                    ));
                }
                let opts = AnalyticOptions {
                    tolerance: args.tolerance,
                    ..Default::default()
                };
                Ok(Self::Analytic(Box::new(
                    AnalyticModel::with_options(design, opts).map_err(input_error)?,
                )))
            }
            Solver::Fv => {
                let mut opts = FvOptions::default();
                if let Some(n) = args.cells_per_beam {
                    opts.cells_per_beam = n;
                }
                if let Some(r) = args.rtol {
                    opts.rtol = r;
                }
                if let Some(a) = args.atol {
                    opts.atol = a;
                }
                Ok(Self::Fv(Box::new(
                    FvSolver::new(design, &opts).map_err(fv_error)?,
                )))
            }
        }
    }

    fn samples_with(
        &mut self,
        schedule: &Schedule,
        times: &[f64],
    ) -> Result<(Vec<ThermalSample>, Option<SolverStats>), Failure> {
        match self {
            Self::Analytic(m) => Ok((m.samples_with(schedule, times).map_err(input_error)?, None)),
            Self::Fv(s) => {
                let (samples, stats) = s.solve_cvode_schedule(schedule, times).map_err(fv_error)?;
                Ok((samples, Some(stats)))
            }
        }
    }

    /// Periodic steady state of a pulse train: (peak, residual).
    fn periodic(
        &mut self,
        period: f64,
        duty: f64,
    ) -> Result<(ThermalSample, ThermalSample), Failure> {
        match self {
            Self::Analytic(m) => {
                let p = m.periodic(period, duty).map_err(input_error)?;
                Ok((p.peak, p.residual))
            }
            Self::Fv(s) => {
                let p = s.periodic(period, duty).map_err(fv_error)?;
                Ok((p.peak, p.residual))
            }
        }
    }

    /// Steady state and first time constant [s].
    fn steady_and_time_scale(&mut self) -> Result<(ThermalSample, f64), Failure> {
        match self {
            Self::Analytic(m) => {
                let tau = m.time_constants(1)[0];
                let w = m.steady();
                let sample = ThermalSample {
                    time: f64::INFINITY,
                    phase: etact_actuator::Phase::Heating,
                    beam_mean_rise: w.beam_mean_rise(),
                    shuttle_mid_rise: w.shuttle_mid_rise(),
                    max_rise: w.shuttle_mid_rise(),
                    segment_rise: m.steady_segment_rise(),
                };
                Ok((sample, tau))
            }
            Self::Fv(s) => {
                let rates = s.decay_rates().map_err(fv_error)?;
                Ok((s.steady_state().sample, 1.0 / rates[0]))
            }
        }
    }

    fn samples(
        &mut self,
        times: &[f64],
    ) -> Result<(Vec<ThermalSample>, Option<SolverStats>), Failure> {
        match self {
            Self::Analytic(m) => Ok((m.samples(times).map_err(input_error)?, None)),
            Self::Fv(s) => {
                let (samples, stats) = s.solve_cvode(times).map_err(fv_error)?;
                Ok((samples, Some(stats)))
            }
        }
    }
}

fn check_pulse(period: f64, duty: f64, open_duty: bool) -> Result<(), Failure> {
    if !(period.is_finite() && period > 0.0) {
        return Err(input_error(format!(
            "--period = {period:e} is out of range: valid range is (0, ∞) s"
        )));
    }
    let ok = duty.is_finite() && duty > 0.0 && (duty < 1.0 || (!open_duty && duty == 1.0));
    if !ok {
        let range = if open_duty { "(0, 1)" } else { "(0, 1]" };
        return Err(input_error(format!(
            "--duty = {duty} is out of range: valid range is {range}"
        )));
    }
    Ok(())
}

fn check_time(field: &str, t: f64) -> Result<(), Failure> {
    if t.is_finite() && t >= 0.0 {
        Ok(())
    } else {
        Err(input_error(format!(
            "{field} = {t:e} is out of range: valid range is [0, ∞) s"
        )))
    }
}

fn run(cli: Cli) -> Result<(), Failure> {
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    match cli.command {
        Command::Summary {
            input,
            solver,
            json,
            modes,
            mechanics,
            shuttle_expansion,
        } => {
            if !(1..=10_000).contains(&modes) {
                return Err(input_error(format!(
                    "--modes = {modes} is out of range: valid range is 1..=10000"
                )));
            }
            let design = load_design(&input)?;
            let mut thermal = Thermal::new(&design, &solver)?;
            let (mut summary, stats) = summarise(&design, &mut thermal, modes)?;
            let frame = frame_mechanics(&design, &mut thermal, mechanics, shuttle_expansion)?;
            if mechanics != MechanicsModel::Linear {
                summary.displacement_m = frame.displacement_m;
                summary.blocked_force_n = frame.blocked_force_n;
                summary.stiffness_n_per_m = frame.stiffness_n_per_m;
                summary.force_n = frame.blocked_force_n - design.params.drive.load_force;
            }
            let mut warnings = validity_warnings(&design, summary.steady.max_rise_k);
            if frame.buckling_ratio > 1.0 {
                warnings.push(format!(
                    "axial force {:.3e} N in each beam is {:.2} times the Euler load of a straight clamped–guided column; the frame's own buckling eigenvalue puts it at {:.2} of the critical load{}",
                    frame.axial_force_n,
                    frame.buckling_ratio,
                    frame.frame_buckling_ratio,
                    if frame.frame_buckling_ratio >= 1.0 {
                        ": the beams buckle and linear theory does not hold"
                    } else {
                        " (the beam's shape restrains its sway), so it does not buckle, but the axial force is large enough to matter: compare --mechanics nonlinear"
                    }
                ));
            }
            for w in &warnings {
                eprintln!("etact: warning: {w}");
            }
            if json {
                let mut value = serde_json::to_value(&summary).map_err(solver_error)?;
                value["solver"] = json!(match solver.solver {
                    Solver::Analytic => "analytic",
                    Solver::Fv => "fv",
                });
                if let Some(s) = stats {
                    value["solver_stats"] = serde_json::to_value(s).map_err(solver_error)?;
                }
                value["mechanics"] = json!(match mechanics {
                    MechanicsModel::Linear => "linear",
                    MechanicsModel::Frame => "frame",
                    MechanicsModel::Nonlinear => "nonlinear",
                });
                value["axial_force_N"] = json!(frame.axial_force_n);
                value["buckling_ratio"] = json!(frame.buckling_ratio);
                value["frame_buckling_ratio"] = json!(frame.frame_buckling_ratio);
                value["warnings"] = json!(warnings);
                writeln!(
                    out,
                    "{}",
                    serde_json::to_string_pretty(&value).map_err(solver_error)?
                )
                .map_err(solver_error)?;
            } else {
                print_summary(&mut out, &design, &summary, stats.as_ref()).map_err(solver_error)?;
                writeln!(
                    out,
                    "  {:<34} {:>14.4e} N (Euler ratio {:.4}, frame buckling ratio {:.4})",
                    "axial force in a beam (compression)",
                    frame.axial_force_n,
                    frame.buckling_ratio,
                    frame.frame_buckling_ratio
                )
                .map_err(solver_error)?;
            }
        }
        Command::Simulate {
            input,
            solver,
            times,
            samples,
            format,
        } => {
            let design = load_design(&input)?;
            let d = &design.params.drive;
            let times = match times {
                Some(t) => {
                    if t.is_empty() || t.len() > MAX_SAMPLES {
                        return Err(input_error(format!(
                            "--times has {} values: valid range is 1..={MAX_SAMPLES}",
                            t.len()
                        )));
                    }
                    for &x in &t {
                        check_time("--times", x)?;
                    }
                    t
                }
                None => {
                    if !(2..=MAX_SAMPLES).contains(&samples) {
                        return Err(input_error(format!(
                            "--samples = {samples} is out of range: valid range is 2..={MAX_SAMPLES}"
                        )));
                    }
                    uniform_times(d.schedule().end(), samples)
                }
            };
            let mut thermal = Thermal::new(&design, &solver)?;
            let (samples, stats) = thermal.samples(&times)?;
            let traj = Trajectory::from_samples(&samples, &Mechanics::closed_form(&design));
            let peak = traj.max_rise_k.iter().copied().fold(0.0, f64::max);
            let warnings = validity_warnings(&design, peak);
            for w in &warnings {
                eprintln!("etact: warning: {w}");
            }
            match format {
                Format::Csv => traj.write_csv(&mut out).map_err(solver_error)?,
                Format::Json => {
                    let mut value = serde_json::to_value(&traj).map_err(solver_error)?;
                    if let Some(s) = stats {
                        value["solver_stats"] = serde_json::to_value(s).map_err(solver_error)?;
                    }
                    value["warnings"] = json!(warnings);
                    writeln!(
                        out,
                        "{}",
                        serde_json::to_string(&value).map_err(solver_error)?
                    )
                    .map_err(solver_error)?;
                }
            }
        }
        Command::Cycles {
            input,
            solver,
            period,
            duty,
            cycles,
            settle,
            json,
        } => {
            check_pulse(period, duty, false)?;
            if !(1..=100_000).contains(&cycles) {
                return Err(input_error(format!(
                    "--cycles = {cycles} is out of range: valid range is 1..=100000"
                )));
            }
            if !(settle.is_finite() && settle > 0.0 && settle < 1.0) {
                return Err(input_error(format!(
                    "--settle = {settle:e} is out of range: valid range is (0, 1)"
                )));
            }
            let design = load_design(&input)?;
            let mech = Mechanics::closed_form(&design);
            let mut thermal = Thermal::new(&design, &solver)?;
            let (pss_peak, pss_res) = thermal.periodic(period, duty)?;
            let periodic = CycleRow::new(&pss_peak, &pss_res, &mech);
            let schedule = Schedule::pulse_train(period, duty, cycles as u32);
            let (samples, _) =
                thermal.samples_with(&schedule, &cycle_times(period, duty, cycles))?;
            let scale = periodic.peak_beam_mean_rise_k.abs().max(f64::MIN_POSITIVE);
            let mut rows = Vec::new();
            for (j, pair) in samples.chunks(2).enumerate() {
                let row = CycleRow::new(&pair[0], &pair[1], &mech);
                rows.push((j + 1, row));
                let close = (row.peak_beam_mean_rise_k - periodic.peak_beam_mean_rise_k).abs()
                    <= settle * scale
                    && (row.residual_beam_mean_rise_k - periodic.residual_beam_mean_rise_k).abs()
                        <= settle * scale;
                if close {
                    break;
                }
            }
            let settled = rows.len() < cycles
                || rows.last().is_some_and(|(_, r)| {
                    (r.residual_beam_mean_rise_k - periodic.residual_beam_mean_rise_k).abs()
                        <= settle * scale
                });
            if json {
                let list: Vec<_> = rows
                    .iter()
                    .map(|(i, r)| {
                        let mut v = serde_json::to_value(r).expect("plain numbers");
                        v["index"] = json!(i);
                        v
                    })
                    .collect();
                let value = json!({
                    "period_s": period,
                    "duty": duty,
                    "cycles": list,
                    "periodic": periodic,
                    "settled": settled,
                    "static_offset_m": periodic.residual_displacement_m,
                });
                writeln!(
                    out,
                    "{}",
                    serde_json::to_string_pretty(&value).map_err(solver_error)?
                )
                .map_err(solver_error)?;
            } else {
                writeln!(
                    out,
                    "pulse train: period {:.4e} s, duty {duty}; beam-mean rise [K], displacement [µm]",
                    period
                )
                .map_err(solver_error)?;
                writeln!(
                    out,
                    "{:>7} {:>12} {:>12} {:>12} {:>12}",
                    "cycle", "peak rise", "residual", "peak y", "residual y"
                )
                .map_err(solver_error)?;
                let line = |out: &mut dyn Write, name: String, r: &CycleRow| {
                    writeln!(
                        out,
                        "{:>7} {:>12.4} {:>12.4} {:>12.5} {:>12.5}",
                        name,
                        r.peak_beam_mean_rise_k,
                        r.residual_beam_mean_rise_k,
                        r.peak_displacement_m * 1e6,
                        r.residual_displacement_m * 1e6
                    )
                };
                for (i, r) in &rows {
                    line(&mut out, i.to_string(), r).map_err(solver_error)?;
                }
                line(&mut out, "PSS".into(), &periodic).map_err(solver_error)?;
                writeln!(
                    out,
                    "static offset in periodic steady state: {:.5} µm{}",
                    periodic.residual_displacement_m * 1e6,
                    if settled {
                        ""
                    } else {
                        " (not settled within --cycles)"
                    }
                )
                .map_err(solver_error)?;
            }
        }
        Command::MaxFrequency {
            input,
            solver,
            residual,
            duty,
            json,
        } => {
            check_pulse(1.0, duty, true)?;
            if !(residual.is_finite() && residual > 0.0 && residual < duty) {
                return Err(input_error(format!(
                    "--residual = {residual:e} is out of range: valid range is (0, duty = {duty}) (fast pulses leave a residual of about the duty times the stroke)"
                )));
            }
            let design = load_design(&input)?;
            let mech = Mechanics::closed_form(&design);
            let mut thermal = Thermal::new(&design, &solver)?;
            let (steady, tau1) = thermal.steady_and_time_scale()?;
            let stroke = mech.free_displacement(&steady.segment_rise);
            let f = max_frequency(tau1, residual, |period| {
                let (_, res) = thermal.periodic(period, duty)?;
                Ok::<f64, Failure>(mech.free_displacement(&res.segment_rise) / stroke)
            })?;
            let f = f.ok_or_else(|| {
                solver_error("no frequency found where the residual exceeds the target")
            })?;
            if json {
                writeln!(
                    out,
                    "{}",
                    json!({"max_frequency_Hz": f, "duty": duty, "residual": residual, "stroke_m": stroke})
                )
                .map_err(solver_error)?;
            } else {
                writeln!(
                    out,
                    "maximum pulse frequency {:.6e} Hz (period {:.6e} s) at duty {duty}: residual displacement ≤ {residual} of the stroke {:.5} µm",
                    f,
                    1.0 / f,
                    stroke * 1e6
                )
                .map_err(solver_error)?;
            }
        }
        Command::Validate { args } => {
            let outcome = etact_validation::run(&args.options()).map_err(|e| {
                if e.is_usage() {
                    input_error(e)
                } else {
                    solver_error(e)
                }
            })?;
            outcome.print(&mut out).map_err(solver_error)?;
            if !outcome.passed() {
                out.flush().map_err(solver_error)?;
                return Err(solver_error(format!(
                    "{} validation criteria failed (see the report)",
                    outcome.failures().count()
                )));
            }
        }
        Command::Profile {
            input,
            solver,
            time,
            points,
            format,
        } => {
            check_time("--time", time)?;
            if !(2..=MAX_POINTS).contains(&points) {
                return Err(input_error(format!(
                    "--points = {points} is out of range: valid range is 2..={MAX_POINTS}"
                )));
            }
            let design = load_design(&input)?;
            let profile: Profile = match Thermal::new(&design, &solver)? {
                Thermal::Analytic(mut m) => m.profile(time, points).map_err(input_error)?,
                Thermal::Fv(s) => s.profile(time).map_err(fv_error)?,
            };
            match format {
                Format::Csv => profile.write_csv(&mut out).map_err(solver_error)?,
                Format::Json => writeln!(
                    out,
                    "{}",
                    serde_json::to_string(&profile).map_err(solver_error)?
                )
                .map_err(solver_error)?,
            }
        }
    }
    out.flush().map_err(solver_error)
}

/// The summary from either solver.
fn summarise(
    design: &Design,
    thermal: &mut Thermal,
    modes: usize,
) -> Result<(Summary, Option<SolverStats>), Failure> {
    match thermal {
        Thermal::Analytic(m) => Ok((m.summary(modes), None)),
        Thermal::Fv(s) => {
            let mech = Mechanics::closed_form(design);
            let steady = s.steady_state().sample;
            let rates = s.decay_rates().map_err(fv_error)?;
            let n = modes.min(rates.len());
            let eigen: Vec<f64> = rates[..n]
                .iter()
                .map(|mu| ((mu - design.loss_rate).max(0.0) / design.diffusivity).sqrt())
                .collect();
            let (rise_time, stats) = fv_rise_time(s, steady.beam_mean_rise)?;
            Ok((
                Summary {
                    resistance_ohm: design.resistance,
                    power_w: design.power,
                    area_ratio_h: design.area_ratio,
                    beam_length_m: design.beam_length,
                    loss_coefficient_w_per_m3k: design.loss_coefficient,
                    shape_factor: design.shape_factor,
                    steady: etact_actuator::SteadySummary {
                        beam_mean_rise_k: steady.beam_mean_rise,
                        shuttle_mid_rise_k: steady.shuttle_mid_rise,
                        max_rise_k: steady.max_rise,
                    },
                    eigenvalues_per_m: eigen,
                    time_constants_s: rates[..n].iter().map(|mu| 1.0 / mu).collect(),
                    rise_time_s: rise_time,
                    displacement_m: mech.displacement(&steady.segment_rise),
                    blocked_force_n: mech.blocked_force(&steady.segment_rise),
                    force_n: mech.force(&steady.segment_rise),
                    stiffness_n_per_m: mech.stiffness,
                },
                Some(stats),
            ))
        }
    }
}

/// Frame mechanics of the steady state: the beam's rise along its arc and the shuttle's
/// mean rise from the chosen thermal solver. `Linear` still runs the linear frame, for
/// the axial force and the buckling ratio.
fn frame_mechanics(
    design: &Design,
    thermal: &mut Thermal,
    model: MechanicsModel,
    shuttle_expansion: bool,
) -> Result<FrameSummary, Failure> {
    let options = FrameOptions {
        shuttle_expansion,
        ..Default::default()
    };
    let which = match model {
        MechanicsModel::Nonlinear => FrameMechanics::Nonlinear,
        _ => FrameMechanics::Frame,
    };
    let (lb, ls) = (design.beam_length, design.shuttle_length);
    let result = match thermal {
        Thermal::Analytic(m) => {
            let w = m.steady();
            frame_summary(
                design,
                |s| w.beam_rise(s),
                w.shuttle_mean_rise(),
                which,
                &options,
            )
        }
        Thermal::Fv(s) => {
            let p = s.steady_state().profile;
            let at = |x: f64| {
                let i = p
                    .x_m
                    .partition_point(|&xi| xi < x)
                    .clamp(1, p.x_m.len() - 1);
                let (x0, x1) = (p.x_m[i - 1], p.x_m[i]);
                let f = ((x - x0) / (x1 - x0)).clamp(0.0, 1.0);
                p.rise_k[i - 1] + f * (p.rise_k[i] - p.rise_k[i - 1])
            };
            let shuttle: Vec<f64> = (0..200)
                .map(|j| at(lb + ls * (j as f64 + 0.5) / 200.0))
                .collect();
            let mean = shuttle.iter().sum::<f64>() / shuttle.len() as f64;
            frame_summary(design, at, mean, which, &options)
        }
    };
    result.map_err(solver_error)
}

/// Rise time (10 %–90 % of the steady beam-mean rise) of the FV simulation: CVODE on a
/// dense time grid over the heating, then linear interpolation of the crossings.
fn fv_rise_time(s: &FvSolver, steady_mean: f64) -> Result<(f64, SolverStats), Failure> {
    let th = s.heating_time();
    let times = uniform_times(th, 4001);
    let (samples, stats) = s.solve_cvode(&times).map_err(fv_error)?;
    let crossing = |level: f64| -> Result<f64, Failure> {
        let target = level * steady_mean;
        for w in samples.windows(2) {
            let (a, b) = (w[0].beam_mean_rise, w[1].beam_mean_rise);
            if a < target && b >= target {
                return Ok(w[0].time + (target - a) / (b - a) * (w[1].time - w[0].time));
            }
        }
        Err(solver_error(format!(
            "the beam-mean rise does not reach {:.0} % of its steady value within the heating time {th:e} s",
            100.0 * level
        )))
    };
    Ok((crossing(0.9)? - crossing(0.1)?, stats))
}

fn print_summary(
    out: &mut impl Write,
    design: &Design,
    s: &Summary,
    stats: Option<&SolverStats>,
) -> io::Result<()> {
    let p = &design.params;
    writeln!(
        out,
        "{:?}-shaped actuator, {} beam pairs, in {:?}, U = {} V",
        p.geometry.shape, p.geometry.beam_pairs, p.environment.medium, p.drive.voltage
    )?;
    let row = |out: &mut dyn Write, name: &str, value: String, unit: &str| {
        writeln!(out, "  {name:<34} {value:>14} {unit}")
    };
    row(
        out,
        "beam length Lb",
        format!("{:.3}", s.beam_length_m * 1e6),
        "µm",
    )?;
    row(out, "area ratio H", format!("{:.4}", s.area_ratio_h), "")?;
    row(out, "resistance", format!("{:.3}", s.resistance_ohm), "Ω")?;
    row(out, "power", format!("{:.4}", s.power_w * 1e3), "mW")?;
    row(
        out,
        "substrate loss ε0",
        format!("{:.4e}", s.loss_coefficient_w_per_m3k),
        "W/(m³·K)",
    )?;
    row(
        out,
        "steady beam-mean rise",
        format!("{:.3}", s.steady.beam_mean_rise_k),
        "K",
    )?;
    row(
        out,
        "steady shuttle-centre rise",
        format!("{:.3}", s.steady.shuttle_mid_rise_k),
        "K",
    )?;
    row(
        out,
        "steady maximum rise",
        format!("{:.3}", s.steady.max_rise_k),
        "K",
    )?;
    row(
        out,
        "rise time (10-90 %, beam mean)",
        format!("{:.4}", s.rise_time_s * 1e3),
        "ms",
    )?;
    row(
        out,
        "first time constant",
        format!("{:.4}", s.time_constants_s[0] * 1e3),
        "ms",
    )?;
    row(
        out,
        "steady displacement",
        format!("{:.4}", s.displacement_m * 1e6),
        "µm",
    )?;
    row(
        out,
        "blocked force",
        format!("{:.4}", s.blocked_force_n * 1e6),
        "µN",
    )?;
    row(
        out,
        "output stiffness",
        format!("{:.4}", s.stiffness_n_per_m),
        "N/m",
    )?;
    writeln!(
        out,
        "  excited modes:       λ [1/m]        time constant [µs]"
    )?;
    for (i, (l, t)) in s
        .eigenvalues_per_m
        .iter()
        .zip(&s.time_constants_s)
        .enumerate()
    {
        writeln!(out, "  {:>4} {:>20.3} {:>20.4}", i + 1, l, t * 1e6)?;
    }
    if let Some(st) = stats {
        writeln!(
            out,
            "  CVODE: {} steps, {} RHS evaluations, {} Jacobian evaluations, {} error-test failures",
            st.steps, st.rhs_evals, st.jac_evals, st.error_test_failures
        )?;
    }
    Ok(())
}
