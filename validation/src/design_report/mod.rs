//! The report of one design, any design: the same kind of page as the validation
//! report, for the user's own actuator.
//!
//! [`design_report`] writes one self-contained directory: `index.html` (inline CSS and
//! SVG, no script, no network), `report.md`, every figure as an SVG with the CSV of its
//! curves beside it, `numbers.csv` with every number of the page's tables (SI units,
//! full precision) and `params.json`, the parameters as used. The page holds
//!
//! - the design summary: inputs, derived quantities, the steady state, rise time and
//!   time constants by both thermal solvers, the closed-form mechanics and the buckling
//!   ratios, and the warnings;
//! - the transient under the design's own drive (by default heating for t_h, then
//!   cooling for t_c): beam-mean and shuttle-centre rise and displacement, analytical
//!   dashed and finite volumes solid, with their largest differences;
//! - the temperature profile along the actuator at a few times and at the steady state;
//! - the mechanics: displacement over the drive by the closed form, the linear frame
//!   and the co-rotational frame, with their steady displacement, blocked force,
//!   stiffness, axial force and buckling ratios (shuttle free and blocked);
//! - a pulse train at a chosen period or at the maximum operating frequency, by both
//!   solvers, with the periodic steady state they reach.
//!
//! A design with temperature-dependent laws (`material.temperature_dependence`) is
//! reported with the finite volumes following the laws and, beside them, the closed
//! form with constant properties at their ambient values: their difference is then the
//! effect of the laws, shown as such, not a disagreement of two solvers.

mod curves;
mod mechanics;
pub(crate) mod numbers;
mod profile;
mod pulses;
mod summary;
mod transient;

use std::path::PathBuf;
use std::time::{Duration, Instant};

use etact::{
    Design, DesignSummary, FrameOptions, FvOptions, SolverChoice, SolverSettings, ThermalModel,
    Waveform,
};

use crate::doc::Document;
use crate::error::{InCase, ValidationError};
use crate::output::OutDir;
use crate::{Progress, Silent};

use numbers::Numbers;

/// The default largest residual displacement of the maximum operating frequency, as a
/// fraction of the stroke.
pub const DEFAULT_RESIDUAL: f64 = 0.05;

/// What the design report computes and where it goes.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignReportOptions {
    /// Report directory, created if absent.
    pub out_dir: PathBuf,
    /// Write into an existing non-empty directory (files of the same name are replaced);
    /// without it such a directory is refused with [`ValidationError::OutDirNotEmpty`].
    pub force: bool,
    /// Grid and tolerances of the finite volumes, the second thermal solver.
    pub fv: FvOptions,
    /// Period T \[s\] of the pulse train; `None`: the period of the maximum operating
    /// frequency (the residual displacement of the periodic state at `residual` × the
    /// stroke at duty `duty`).
    pub period: Option<f64>,
    /// Duty cycle D of the pulse train, in (0, 1).
    pub duty: f64,
    /// Largest residual displacement of the maximum operating frequency, as a fraction of
    /// the stroke, in (0, D).
    pub residual: f64,
    /// Options of the frame models (elements, the shuttle's expansion, Newton).
    pub frame: FrameOptions,
}

impl DesignReportOptions {
    /// The report into `out_dir` with the default grid, the pulse train at the maximum
    /// operating frequency for a 5 % residual at duty 0.5, refusing a non-empty
    /// directory.
    pub fn new(out_dir: impl Into<PathBuf>) -> Self {
        Self {
            out_dir: out_dir.into(),
            force: false,
            fv: FvOptions::default(),
            period: None,
            duty: 0.5,
            residual: DEFAULT_RESIDUAL,
            frame: FrameOptions::default(),
        }
    }
}

/// What a design report found and wrote.
#[derive(Debug, Clone)]
pub struct DesignReportOutcome {
    /// The report directory.
    pub out_dir: PathBuf,
    /// Files written, in order (`index.html` last).
    pub files: Vec<PathBuf>,
    /// The design summary by the closed form with the closed-form mechanics: the same
    /// numbers as `etact summary` prints for the design.
    pub summary: DesignSummary,
    /// The same by the finite volumes.
    pub fv_summary: DesignSummary,
    /// Period of the pulse train \[s\].
    pub period_s: f64,
    /// The maximum operating frequency by the closed form \[Hz\].
    pub max_frequency_hz: f64,
    /// Everything the page warns about: the summary's warnings (validity, buckling,
    /// plausibility) and the report's own (solvers that disagree, a period too short to
    /// return to rest, a frame solution that failed).
    pub warnings: Vec<String>,
    /// Wall-clock time of the run.
    pub elapsed: Duration,
}

/// Writes the report of `design` into `options.out_dir`.
///
/// Refuses an existing non-empty directory unless `options.force`. Every file is
/// written under a temporary name and renamed into place; `index.html` comes last.
pub fn design_report(
    design: &Design,
    options: &DesignReportOptions,
) -> Result<DesignReportOutcome, ValidationError> {
    design_report_with_progress(design, options, &mut Silent)
}

/// [`design_report`], telling `progress` which section it computes.
pub fn design_report_with_progress(
    design: &Design,
    options: &DesignReportOptions,
    progress: &mut dyn Progress,
) -> Result<DesignReportOutcome, ValidationError> {
    let start = Instant::now();
    // Everything the caller can get wrong is checked before the directory is touched.
    check(options)?;
    let cx = Context::new(design, options)?;
    let out = OutDir::prepare(&options.out_dir, options.force)?;
    let mut page = Page {
        out,
        doc: Document::default(),
        numbers: Numbers::default(),
        warnings: Vec::new(),
    };
    progress.section("design summary", 1);
    let summaries = summary::build(&cx, &mut page)?;
    progress.step();
    progress.section("transient by both solvers", 1);
    transient::build(&cx, &summaries, &mut page)?;
    progress.step();
    progress.section("temperature profiles", 1);
    profile::build(&cx, &mut page)?;
    progress.step();
    let models = mechanics::MODELS;
    progress.section("mechanics: closed form, frame, nonlinear", models);
    mechanics::build(&cx, &summaries, &mut page, progress)?;
    progress.section("pulse train and periodic state", 1);
    let pulse = pulses::build(&cx, &summaries, &mut page)?;
    progress.step();
    let params = serde_json::to_string_pretty(&design.params)
        .expect("the parameters serialise as JSON")
        + "\n";
    page.out.write("params.json", params.as_bytes())?;
    page.out
        .write("numbers.csv", page.numbers.csv().as_bytes())?;
    let mut warnings = summaries.analytic.warnings.clone();
    if cx.laws {
        // The laws' own warnings (a temperature outside a law's valid range) are the
        // finite volumes'.
        for w in &summaries.fv.warnings {
            if !warnings.contains(w) {
                warnings.push(format!("finite volumes with the laws: {w}"));
            }
        }
    }
    warnings.append(&mut page.warnings);
    let elapsed = start.elapsed();
    let doc = assemble(&cx, page.doc, &warnings, elapsed);
    page.out.write("report.md", doc.markdown().as_bytes())?;
    page.out.write("index.html", doc.html().as_bytes())?;
    page.out.commit()?;
    Ok(DesignReportOutcome {
        out_dir: options.out_dir.clone(),
        files: page.out.written().to_vec(),
        summary: summaries.analytic,
        fv_summary: summaries.fv,
        period_s: pulse.period_s,
        max_frequency_hz: pulse.max_frequency_hz,
        warnings,
        elapsed,
    })
}

/// Checks the options that no model checks before the work starts.
fn check(options: &DesignReportOptions) -> Result<(), ValidationError> {
    let bad = |field: &'static str, value: f64, range: String| ValidationError::Params {
        case: "design report options".into(),
        source: etact::ParamError::OutOfRange {
            field,
            value,
            range,
        },
    };
    let d = options.duty;
    if !(d.is_finite() && d > 0.0 && d < 1.0) {
        return Err(bad("duty", d, "(0, 1)".into()));
    }
    let r = options.residual;
    if !(r.is_finite() && r > 0.0 && r < d) {
        return Err(bad("residual", r, format!("(0, duty = {d})")));
    }
    if let Some(t) = options.period {
        if !(t.is_finite() && t > 0.0) {
            return Err(bad("period", t, "(0, ∞) s".into()));
        }
    }
    options
        .frame
        .validate()
        .map_err(etact::ModelError::from)
        .in_case("design report, frame options")
}

/// The design, its two thermal models and how times are shown.
struct Context<'a> {
    design: &'a Design,
    options: &'a DesignReportOptions,
    analytic: Box<dyn ThermalModel>,
    fv: Box<dyn ThermalModel>,
    /// The design has temperature-dependent laws: the finite volumes follow them, the
    /// closed form is evaluated with constant properties at their ambient values.
    laws: bool,
}

/// What the page says of the two solvers of a design with laws.
const LAWS_NOTE: &str = "This design has temperature-dependent laws (material.temperature_dependence): \
     the finite volumes follow them; the closed form is evaluated with constant properties at \
     their ambient values. The difference between the two is the effect of the laws — how far \
     the constant-property model is from the device — not a numerical error (the two solvers \
     agree with each other on the same constant-property design; report the design without \
     the laws to see it).";

/// Case names of the two models in errors.
const ANALYTIC: &str = "design report, analytical model";
const FV: &str = "design report, finite volumes";

impl<'a> Context<'a> {
    fn new(design: &'a Design, options: &'a DesignReportOptions) -> Result<Self, ValidationError> {
        let laws = design.params.material.temperature_dependence.is_some();
        let analytic = SolverSettings {
            constant_properties: laws,
            ..SolverSettings::of(SolverChoice::Analytic)
        }
        .model(design)
        .in_case(ANALYTIC)?;
        let fv = SolverSettings {
            solver: SolverChoice::Fv,
            fv: options.fv.clone(),
            ..SolverSettings::default()
        }
        .model(design)
        .in_case(FV)?;
        Ok(Self {
            design,
            options,
            analytic,
            fv,
            laws,
        })
    }

    /// The note on the two solvers of a design with laws, `None` without laws.
    fn laws_note(&self) -> Option<&'static str> {
        self.laws.then_some(LAWS_NOTE)
    }

    /// The heating and cooling times of a step drive, `None` for another waveform.
    fn step_times(&self) -> Option<(f64, f64)> {
        let d = &self.design.params.drive;
        matches!(d.waveform, None | Some(Waveform::Step))
            .then_some((d.heating_time, d.cooling_time))
    }

    /// The drive in words.
    fn drive_text(&self) -> String {
        let d = &self.design.params.drive;
        match &d.waveform {
            None | Some(Waveform::Step) => format!(
                "U = {} V switched on at t = 0 for t_h = {} ms, then off for t_c = {} ms",
                d.voltage,
                d.heating_time * 1e3,
                d.cooling_time * 1e3
            ),
            Some(Waveform::PulseTrain {
                amplitude,
                period,
                duty,
                cycles,
            }) => format!(
                "drive.waveform: {cycles} pulses of {amplitude} V, period {} ms, duty {duty}",
                period * 1e3
            ),
            Some(Waveform::Piecewise { points, end }) => format!(
                "drive.waveform: piecewise-constant voltage, {} steps until {} ms",
                points.len(),
                end * 1e3
            ),
            Some(Waveform::Sine {
                amplitude,
                frequency,
                offset,
                duration,
            }) => format!(
                "drive.waveform: {offset} V + {amplitude} V·sin(2π·{frequency} Hz·t) for {} ms",
                duration * 1e3
            ),
        }
    }
}

/// The two design summaries.
pub(super) struct Summaries {
    analytic: DesignSummary,
    fv: DesignSummary,
}

/// The page being written: its files, its body, its numbers and its warnings.
struct Page {
    out: OutDir,
    doc: Document,
    numbers: Numbers,
    warnings: Vec<String>,
}

/// How a time axis is labelled: its scale from seconds and unit.
#[derive(Debug, Clone, Copy)]
struct TimeAxis {
    scale: f64,
    unit: &'static str,
}

impl TimeAxis {
    /// The unit that shows times up to `end` \[s\] as numbers of a few digits.
    fn for_span(end: f64) -> Self {
        if end < 2e-3 {
            Self {
                scale: 1e6,
                unit: "µs",
            }
        } else if end < 2.0 {
            Self {
                scale: 1e3,
                unit: "ms",
            }
        } else {
            Self {
                scale: 1.0,
                unit: "s",
            }
        }
    }

    /// `t` in this unit, with its unit.
    fn show(self, t: f64) -> String {
        format!("{} {}", numbers::sig(t * self.scale, 4), self.unit)
    }
}

/// The page: title, introduction, warnings, then the sections.
fn assemble(cx: &Context, body: Document, warnings: &[String], elapsed: Duration) -> Document {
    let p = &cx.design.params;
    let g = &p.geometry;
    let mut doc = Document {
        title: format!(
            "etact design report — {}-shaped actuator, {} beam pairs, {}, U = {} V",
            g.shape.name(),
            g.beam_pairs,
            p.environment.medium.name(),
            p.drive.voltage
        ),
        blocks: Vec::new(),
    };
    doc.para(format!(
        "The {}-shaped electrothermal actuator of params.json ({} beam pairs, in {}, ambient \
         {} K; {}), computed by the two independent thermal solvers of etact: the closed-form \
         Fourier series (analytical, dashed in the figures) and finite volumes integrated by \
         SUNDIALS CVODE ({} cells per beam, rtol = {:e}, atol = {:e} K; solid). Every figure is \
         an SVG file in this directory with the CSV of its curves beside it; every number of the \
         tables is in numbers.csv under a stable key (SI units: m, s, K, N, V, W). Computed in \
         {:.2} s. Regenerate with `etact report --params params.json --out DIR`.{}",
        g.shape.name(),
        g.beam_pairs,
        p.environment.medium.name(),
        p.environment.ambient_temperature,
        cx.drive_text(),
        cx.options.fv.cells_per_beam,
        cx.options.fv.rtol,
        cx.options.fv.atol,
        elapsed.as_secs_f64(),
        cx.laws_note().map(|n| format!(" {n}")).unwrap_or_default()
    ));
    doc.heading(1, "Warnings");
    if warnings.is_empty() {
        doc.para(if cx.laws {
            "None: the design is within the model's range of validity and the laws' valid ranges, and the beams are below their buckling loads."
        } else {
            "None: the design is within the model's range of validity, the beams are below their buckling loads, and the two solvers agree."
        });
    } else {
        doc.list(warnings.to_vec());
    }
    doc.blocks.extend(body.blocks);
    doc.heading(1, "Files");
    doc.list(vec![
        "index.html (this page) and report.md (the same as Markdown)".into(),
        "params.json: the parameters as used, with every --set applied".into(),
        "numbers.csv: every number of the tables, key,unit,analytic,fv".into(),
        "transient_rise, transient_displacement, profile, mechanics, pulse_train_rise, \
         pulse_train_displacement (.svg and .csv); pulse_train_cycles.csv"
            .into(),
    ]);
    doc
}
