//! Fitting etact models to measurements: effective parameters with their uncertainty.
//!
//! Measured data — a transient under the design's drive, a quasi-static curve against
//! the voltage or current, a frequency response — are read from CSV files with named
//! columns in SI units ([`Dataset`]), optionally with per-row standard uncertainties
//! (`sigma_<column>`). Any continuous numeric keys of the parameter file are free
//! ([`Free`]), each within bounds. [`fit`] minimises the weighted residuals by the
//! Levenberg–Marquardt method of MINPACK (the `levenberg-marquardt` crate) from several
//! starts (the base design's values, then Sobol points within the bounds), each key
//! searched in its unit coordinate (ln of the value for positive bounds) through a
//! logistic map, so that the bounds are never left. At the best optimum the Jacobian
//! gives the covariance, the standard errors, 95 % intervals and the correlation
//! matrix; pairs correlated beyond ±0.99 are flagged as not separately identifiable.
//!
//! ```
//! use etact::{Params, SolverChoice, SolverSettings};
//! use etact_fit::{DataKind, Dataset, Free, FitOptions, ModelSpec, Series, fit};
//!
//! // "Measured": the Table 2 V in vacuum with a 10 % higher conductivity.
//! let mut truth = Params::paper_v();
//! truth.material.thermal_conductivity = 171.6;
//! let times: Vec<f64> = (1..=40).map(|i| i as f64 * 2e-4).collect();
//! let truth_spec = ModelSpec::new(truth, SolverSettings::of(SolverChoice::Analytic));
//! let probe = Dataset::new("x", DataKind::Transient, times.clone(),
//!     vec![Series { name: "displacement_m".into(), values: vec![0.0; 40], sigma: None }])?;
//! let y = truth_spec.predict(&[], &[], &[probe])?.remove(0).remove(0);
//! let data = Dataset::new("step.csv", DataKind::Transient, times,
//!     vec![Series { name: "displacement_m".into(), values: y, sigma: Some(vec![1e-9; 40]) }])?;
//!
//! let base = Params::paper_v();
//! let free = [Free::new("material.thermal_conductivity", Some((50.0, 400.0)), &base)?];
//! let spec = ModelSpec::new(base, SolverSettings::of(SolverChoice::Analytic));
//! let result = fit(&spec, &free, &[data], &FitOptions::default())?;
//! assert!(result.converged);
//! assert!((result.parameters[0].value - 171.6).abs() < 1e-6 * 171.6);
//! # Ok::<(), etact_fit::FitError>(())
//! ```

mod data;
mod error;
mod model;
mod result;
mod solve;

pub use data::{
    DataKind, DataOptions, Dataset, DriveAxis, FREQUENCY_COLUMNS, QUASI_STATIC_EXTRA, SIGMA_PREFIX,
    Series, TRANSIENT_COLUMNS,
};
pub use error::FitError;
pub use model::{Free, ModelSpec, Scale};
pub use result::{DatasetFit, FitResult, Fitted, SeriesFit, StartOutcome, Uncertainties};
pub use solve::{CORRELATION_LIMIT, FitOptions, MAX_STARTS, fit, student_t_975};
