//! Design-space exploration of etact actuators: sweeps over any keys of the parameter
//! file (full grid, Latin hypercube, Sobol), outputs that hold in operation (the
//! periodic stroke at an operating frequency, the maximum operating frequency, the
//! co-rotational stroke) beside every key of `etact summary`, constraints, Pareto
//! fronts, shards for job arrays with a checked merge, and constrained optimisation.
//!
//! The core works on an in-memory [`Spec`] and returns columns ([`Table`]); the `etact`
//! binary reads the spec from a file and writes CSV or Parquet. Designs are evaluated on
//! the threads of the current rayon pool, in deterministic order. Each design computes
//! only what its outputs need, by the same library calls as `etact summary` (which is a
//! sweep of one, [`summary`]), so a row equals the summary to the last digit.
//!
//! In the linear model the voltage scales the whole thermal response: the maximum
//! operating frequency, the rise time and the time constants do not depend on
//! `drive.voltage` ([`LINEAR_VOLTAGE_NOTE`]).
//!
//! ```
//! use etact_explore::{Plan, Purpose, Spec};
//!
//! let spec = Spec::from_json_str(r#"{
//!     "base": "data/paper-table2-v.json",
//!     "vary": { "geometry.half_span": { "range": [100e-6, 400e-6], "steps": 4 },
//!               "drive.voltage": { "values": [2, 4] } },
//!     "outputs": ["steady.beam_mean_rise_K", "rise_time_s", "displacement_m"],
//!     "constraints": ["displacement_m >= 1e-6"]
//! }"#)?;
//! // A relative base is looked up beside the spec file, then in the current directory.
//! let plan = Plan::new(&spec, std::path::Path::new("../.."), Purpose::Sweep, None)?;
//! assert_eq!(plan.design_count(), 8);
//! let result = plan.run(None, None)?;
//! let y = result.table.numbers("displacement_m").unwrap();
//! assert!(y[1] > y[0]); // 4 V moves the shuttle further than 2 V
//! assert_eq!(result.table.flags("feasible").unwrap().len(), 8);
//! # Ok::<(), etact_explore::ExploreError>(())
//! ```

mod error;
mod eval;
mod keys;
mod merge;
mod optimize;
mod outputs;
mod pareto;
mod plan;
mod sample;
mod spec;
mod stream;
mod sweep;
mod table;

pub use error::ExploreError;
pub use eval::{EvalSettings, OperatingFrequency};
pub use keys::NumberKey;
pub use merge::{MergeSummary, merge};
pub use optimize::{Evaluated, Optimum};
pub use outputs::OUTPUT_NAMES;
pub use pareto::non_dominated;
pub use plan::{
    Constraint, LINEAR_CURRENT_NOTE, LINEAR_VOLTAGE_NOTE, MAX_DESIGNS, Plan, Purpose, Sense,
    VarKind, VarValue, Variable,
};
pub use sample::{SOBOL_MAX_DIMS, sobol_points};
pub use spec::{
    Base, ConstraintSpec, Domain, Frequency, MaxWord, MechanicsName, Method, ObjectiveSpec,
    Objectives, OptimizerSpec, PulseSpec, Sampling, Spec, Vary,
};
pub use stream::{Estimate, FileOptions, FileSummary, SEGMENT_DESIGNS, partial_dir};
pub use sweep::{FileFormat, Shard, SweepResult};
pub use table::{Column, ColumnData, Table};

/// The summary of one design, as `etact summary` prints it: a sweep of one design with
/// every summary output.
pub fn summary(
    design: &etact::Design,
    settings: &EvalSettings,
) -> Result<etact::DesignSummary, etact::ModelError> {
    let mut e = eval::Evaluation::new(design, settings)?;
    e.summary().cloned()
}

/// Runs `f` on a rayon pool of `threads` threads (all cores when `None`): what
/// [`Plan::run_on`] does for a sweep, for any other call (e.g. [`Plan::optimize`]).
pub fn with_threads<R: Send>(
    threads: Option<usize>,
    f: impl FnOnce() -> R + Send,
) -> Result<R, ExploreError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .build()
        .map_err(|e| ExploreError::spec(format!("cannot start the threads: {e}")))?;
    Ok(pool.install(f))
}
