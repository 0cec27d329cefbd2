//! etact: dynamics of electrothermal MEMS microactuators (V- and Z-shaped), in one
//! dependency.
//!
//! - the physical description — parameters in SI units, validation, the derived
//!   three-segment thermal problem, drives ([`Params`], [`Design`], [`Schedule`]);
//! - two independent thermal solvers behind one interface, [`ThermalModel`]: the
//!   closed-form Fourier series ([`AnalyticModel`]) and finite volumes integrated by
//!   SUNDIALS CVODE or exactly in time ([`FvSolver`]);
//! - mechanics behind [`MechanicsModel`]: the closed form of eqs. (42)–(43)
//!   ([`Mechanics`]), and the 2-D frame, linear or co-rotational ([`MechanicsChoice`]);
//! - generic tools over both: rise time from samples, the per-cycle table of a pulse
//!   train ([`CycleTable`]), the highest operating frequency ([`max_frequency`]), the
//!   design summary ([`summarize`]) and comparisons of runs ([`SampleDifferences`]).
//!
//! The sub-crates are re-exported whole as [`actuator`], [`analytic`], [`fv`] and
//! [`frame`].
//!
//! The basic job — load a design, run both solvers, compare:
//!
//! ```
//! use etact::{Design, Params, SampleDifferences, SolverChoice, SolverSettings, uniform_times};
//!
//! let params = Params::from_json_str(etact::PAPER_TABLE2_V_JSON)?; // Table 2, V, vacuum
//! let design = Design::new(&params)?;
//! let times = uniform_times(16e-3, 161); // 8 ms heating, 8 ms cooling
//! let analytic = SolverSettings::of(SolverChoice::Analytic).model(&design)?;
//! let fv = SolverSettings::of(SolverChoice::Fv).model(&design)?;
//! let a = analytic.transient(&times)?.samples;
//! let f = fv.transient(&times)?;
//! let diff = SampleDifferences::between(&a, &f.samples);
//! assert!(diff.shuttle_mid.max < 0.01, "{diff:?}"); // kelvin
//! println!("CVODE took {} steps", f.stats.unwrap().steps);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod benchmark;
mod cost;
mod frequency;
mod solver;
mod summary;

pub use etact_actuator as actuator;
pub use etact_analytic as analytic;
pub use etact_frame as frame;
pub use etact_fv as fv;

pub use benchmark::{
    ArmTimes, BENCHMARK_DUTY, BENCHMARK_OFFSET, BENCHMARK_RESIDUAL, BENCHMARK_SHUTTLE, Benchmark,
    BenchmarkRow, Overshoot, arm_times, displacements, evaluate, free_dimension, point_rises,
    step_overshoot, sweep,
};
pub use cost::estimated_duration;
pub use etact_actuator::{
    Chain, ChainSegment, LINE_BEAM_JSON, LossModel, U_BENCHMARK_JSON, UGeometry,
};
pub use etact_actuator::{
    CycleRow, CycleTable, Design, Difference, MaxFrequency, MechanicalResponse, Mechanics,
    MechanicsModel, Medium, ModelError, PAPER_TABLE2_V_JSON, PAPER_TABLE2_Z_JSON, ParamError,
    Params, PeriodicState, Phase, Profile, ResidualMeasure, RiseField, RiseTime, SampleDifferences,
    Samples, Schedule, Shape, Shown, Snapshot, SolverStats, Summary, ThermalModel, ThermalSample,
    Trajectory, TrajectoryRow, Waveform, cycle_times, max_frequency, plausibility_warnings,
    rise_time_from_samples, run_with_mechanics, uniform_times, validity_warnings,
};
pub use etact_analytic::{AnalyticModel, AnalyticOptions, SeriesRoute};
pub use etact_frame::{FrameOptions, FrameSummary, MechanicsChoice, UFrame};
pub use etact_fv::{FvOptions, FvSolver, Integrator, LinearSolver};
pub use frequency::{Resonance, frequency_response};
pub use solver::{SolverChoice, SolverSettings, constant_properties_warning};
pub use summary::{
    DesignSummary, QUASI_STATIC_WARNING, SUMMARY_FREQUENCIES, buckling_warning, summarize,
};

/// The examples of the README, compiled and run as doctests.
#[doc = include_str!("../../../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;
