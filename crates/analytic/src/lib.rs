//! Closed-form (Fourier series) transient solution of V- and Z-shaped electrothermal
//! microactuators, after the paper's eqs. (1)–(41) with the corrections of its checked
//! derivation: eigenvalues from the factored eq. (19) through a Prüfer angle (no root
//! missed), eigenfunctions normalised without dividing by sin(λLb), coefficients as the
//! H-weighted projection of the initial condition (eq. 24) in closed form, and the
//! heating–cooling cycle as `step(t) − step(t − t_h)`.
//!
//! ```
//! use etact_actuator::{Design, Params};
//! use etact_analytic::AnalyticModel;
//!
//! let design = Design::new(&Params::paper_v())?;
//! let mut model = AnalyticModel::new(&design).unwrap();
//! // Steady mean beam rise of the paper's V case in vacuum, ≈ 260.4 K.
//! assert!((model.steady().beam_mean_rise() - 260.4).abs() < 0.1);
//! // Beam-mean rise 1 ms into heating and 1 ms into cooling.
//! let s = model.samples(&[1e-3, 9e-3]).unwrap();
//! assert!(s[0].beam_mean_rise > s[1].beam_mean_rise);
//! # Ok::<(), etact_actuator::ParamError>(())
//! ```

mod error;
mod model;
mod modes;
mod special;
mod steady;

pub use error::AnalyticError;
pub use model::{AnalyticModel, AnalyticOptions, MAX_MODES, PeriodicState};
pub use modes::{Mode, ModeGeometry, prufer_phase};
pub use steady::SteadyState;
