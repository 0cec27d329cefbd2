//! Inertia, the one thing the paper's quasi-static mechanics leaves out: the consistent
//! mass matrix of the frame, the natural frequencies and mode shapes of the actuator,
//! and the dynamic response to the thermal load by modal superposition with damping.
//!
//! The model is one beam, clamped at its anchor and guided at the shuttle, carrying
//! 1/(2m) of the shuttle's mass ρ·b·h1·Ls on its tip's v (the shuttle moves along y
//! only). These are the actuator's modes in which all 2m beams move alike — the only
//! ones the symmetric Joule load excites. Modes are those of the unstressed, undeformed
//! frame (linear theory); near buckling the thermal compression lowers them.
//!
//! Element mass (local axes, ρA per unit length, no rotary inertia, as Euler–Bernoulli):
//!
//! ```text
//! axial  (u1, u2):          ρAL/6 · [2 1; 1 2]
//! bending (v1, φ1, v2, φ2): ρAL/420 · [156 22L 54 −13L; 22L 4L² 13L −3L²;
//!                                       54 13L 156 −22L; −13L −3L² −22L 4L²]
//! ```
//!
//! The dynamic response solves M·ü + C·u̇ + K·u = f(t), f the thermal load vector of the
//! field at each instant (and the shuttle-end shift as a support displacement), by
//! modal superposition: with mass-normalised modes φ_i, q̈_i + 2ζ_iω_i·q̇_i + ω_i²·q_i =
//! φ_iᵀf(t), ζ_i = 1/(2Q_i). Each modal equation is integrated exactly for a load
//! linear between output times, so the only time error is that of sampling the thermal
//! load. The structure starts at rest in equilibrium with the field of the first time.
//! [`FrameDynamics::newmark_response`] integrates the same equations directly
//! (Newmark, average acceleration), as a check.

use nalgebra::{DMatrix, DVector, Matrix2, Matrix6};
use serde::Serialize;

use etact_actuator::{
    Complex, Design, DisplacementTransfer, Mechanics, Medium, ModelError, ThermalModel,
};

use crate::error::FrameError;
use crate::model::{FrameField, FrameModel};
use crate::options::FrameOptions;

/// Dynamic viscosity of air at 20 °C, 1 atm \[Pa·s\] (the condition of the parameter
/// files' air conductivity 0.0257 W/(m·K); e.g. Incropera & DeWitt, Table A.4).
pub const AIR_VISCOSITY: f64 = 1.81e-5;
/// Density of air at 20 °C, 1 atm \[kg/m³\].
pub const AIR_DENSITY: f64 = 1.204;
/// Default quality factor in vacuum: silicon flexures in vacuum are limited by anchor
/// and thermoelastic losses to Q of order 1e4–1e5; the low end is taken (the ringing a
/// thermal step excites decays over 2Q/ω, longer than a millisecond pulse either way,
/// and its amplitude does not depend on Q).
pub const VACUUM_QUALITY_FACTOR: f64 = 1e4;

/// How the damping of each mode is set.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "model")]
pub enum Damping {
    /// The same quality factor for every mode (`environment.quality_factor`, or the
    /// vacuum default [`VACUUM_QUALITY_FACTOR`]).
    Constant {
        /// Q of every mode.
        quality_factor: f64,
    },
    /// Air: slide-film damping of the structure moving parallel to the substrate, by
    /// the Stokes-flow model of Cho, Pisano & Howe, "Viscous damping model for laterally
    /// oscillating microstructures", J. Microelectromech. Syst. 3 (1994) 81–87: per
    /// unit plan area, the film of thickness ha below gives c_u = (μ/δ)·(sinh 2β + sin
    /// 2β)/(cosh 2β − cos 2β) with β = ha/δ, δ = √(2μ/(ρ_air·ω)) (Couette μ/ha when
    /// ha ≪ δ), and the air above c_a = μ/δ. The structure has the same mass ρ·b per
    /// plan area everywhere, so the damping is mass-proportional at each frequency:
    /// Q_i = ρ·b·ω_i/(c_u + c_a). Edge and side-wall flows are neglected (Cho et al.
    /// report 10–20 % between such estimates and measured Q).
    SlideFilm {
        /// Air gap ha \[m\].
        gap: f64,
        /// Structure thickness b \[m\].
        thickness: f64,
        /// Structure density ρ \[kg/m³\].
        density: f64,
    },
}

impl Damping {
    /// The damping of a design: its `environment.quality_factor` if given, otherwise
    /// the default of its medium.
    pub fn of(design: &Design) -> Self {
        let p = &design.params;
        match (p.environment.quality_factor, p.environment.medium) {
            (Some(q), _) => Self::Constant { quality_factor: q },
            (None, Medium::Vacuum) => Self::Constant {
                quality_factor: VACUUM_QUALITY_FACTOR,
            },
            (None, Medium::Air) => Self::SlideFilm {
                gap: p.geometry.air_gap,
                thickness: p.geometry.thickness,
                density: p.material.density,
            },
        }
    }

    /// Quality factor of a mode of angular frequency ω \[rad/s\].
    pub fn quality_factor(&self, omega: f64) -> f64 {
        match *self {
            Self::Constant { quality_factor } => quality_factor,
            Self::SlideFilm {
                gap,
                thickness,
                density,
            } => {
                let delta = (2.0 * AIR_VISCOSITY / (AIR_DENSITY * omega)).sqrt();
                let b = 2.0 * gap / delta;
                // (sinh b + sin b)/(cosh b − cos b), → 2/b for small b (Couette); for
                // large b the ratio tends to 1 (divide through by cosh b).
                let under = if b < 1e-3 {
                    2.0 / b + b * b * b / 90.0
                } else if b > 40.0 {
                    1.0
                } else {
                    (b.sinh() + b.sin()) / (b.cosh() - b.cos())
                };
                let c = AIR_VISCOSITY / delta * (under + 1.0);
                density * thickness * omega / c
            }
        }
    }
}

/// One vibration mode of the actuator.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Natural frequency f = ω/(2π) \[Hz\].
    #[serde(rename = "frequency_Hz")]
    pub frequency_hz: f64,
    /// Quality factor Q of the mode.
    pub quality_factor: f64,
    /// Shape: (u, v, φ) of each node of one beam \[m, m, rad\], scaled to a largest
    /// translation of 1 (positive).
    pub shape: Vec<[f64; 3]>,
    /// Fraction of the quasi-static tip displacement under the steady-state-like
    /// uniform thermal load that this mode carries, (φ_i,tip·φ_iᵀf/ω_i²)/y_static.
    pub static_participation: f64,
}

/// Displacement of the shuttle over time, dynamic and quasi-static.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DynamicResponse {
    /// Output times \[s\].
    pub time_s: Vec<f64>,
    /// Quasi-static shuttle displacement (the linear frame, no inertia) \[m\].
    pub quasi_static_m: Vec<f64>,
    /// Dynamic shuttle displacement (with inertia and damping) \[m\].
    pub dynamic_m: Vec<f64>,
}

impl DynamicResponse {
    /// Largest |dynamic − quasi-static| \[m\].
    pub fn max_error(&self) -> f64 {
        self.dynamic_m
            .iter()
            .zip(&self.quasi_static_m)
            .fold(0.0, |m, (d, q)| m.max((d - q).abs()))
    }

    /// Largest |quasi-static| (the stroke of the run) \[m\].
    pub fn stroke(&self) -> f64 {
        self.quasi_static_m.iter().fold(0.0, |m, q| m.max(q.abs()))
    }

    /// [`Self::max_error`] over [`Self::stroke`]: the error of the quasi-static
    /// assumption.
    pub fn relative_error(&self) -> f64 {
        self.max_error() / self.stroke().max(f64::MIN_POSITIVE)
    }
}

/// The inertia of a design's frame: mass and stiffness on the free degrees of freedom,
/// the modes and their damping.
#[derive(Debug, Clone)]
pub struct FrameDynamics {
    model: FrameModel,
    /// Free dofs (guided tip), global numbering.
    free: Vec<usize>,
    /// Stiffness on the free dofs.
    stiffness: DMatrix<f64>,
    /// Stiffness coupling the free dofs to the prescribed tip u.
    stiffness_tip_u: DVector<f64>,
    /// Consistent mass on the free dofs (with the shuttle share at the tip).
    mass: DMatrix<f64>,
    /// Angular frequencies ω_i, ascending \[rad/s\].
    omega: Vec<f64>,
    /// Mass-normalised modes (columns), free dofs.
    shapes: DMatrix<f64>,
    /// Quality factor of each mode.
    quality: Vec<f64>,
    damping: Damping,
    /// Mass of one beam \[kg\].
    beam_mass: f64,
    /// Share of the shuttle's mass on one beam's tip \[kg\].
    tip_mass: f64,
}

impl FrameDynamics {
    /// The dynamics of `design` with its frame `options` and damping [`Damping::of`]
    /// the design.
    pub fn new(design: &Design, options: &FrameOptions) -> Result<Self, FrameError> {
        Self::with_damping(design, options, Damping::of(design))
    }

    /// The dynamics with a given damping.
    pub fn with_damping(
        design: &Design,
        options: &FrameOptions,
        damping: Damping,
    ) -> Result<Self, FrameError> {
        if let Damping::Constant { quality_factor } = damping {
            if !(quality_factor.is_finite() && quality_factor > 0.0) {
                return Err(FrameError::InvalidDynamics {
                    name: "quality_factor",
                    value: quality_factor,
                    range: "(0, 1e9]",
                });
            }
        }
        let model = FrameModel::new(design, options)?;
        let g = &design.params.geometry;
        let rho = design.params.material.density;
        let rho_a = rho * design.beam_area;
        let tip_mass = rho * g.thickness * g.shuttle_width * g.shuttle_length / model.beams;
        let n = model.dofs();
        let mut m_full = DMatrix::zeros(n, n);
        for (e, el) in model.elements.iter().enumerate() {
            let t = FrameModel::transform(el);
            let me = t.transpose() * element_mass(rho_a, el.length) * t;
            for i in 0..6 {
                for j in 0..6 {
                    m_full[(3 * e + i, 3 * e + j)] += me[(i, j)];
                }
            }
        }
        let tip_v = model.tip_v();
        m_full[(tip_v, tip_v)] += tip_mass;
        let k_full = model.stiffness_matrix();
        let free = model.free(false);
        let pick = |m: &DMatrix<f64>| {
            DMatrix::from_fn(free.len(), free.len(), |i, j| m[(free[i], free[j])])
        };
        let mass = pick(&m_full);
        let stiffness = pick(&k_full);
        let stiffness_tip_u = DVector::from_fn(free.len(), |i, _| k_full[(free[i], n - 3)]);
        // K·φ = ω²·M·φ, solved inverted for accuracy of the low modes: with K = L·Lᵀ,
        // (L⁻¹·M·L⁻ᵀ)·ψ = θ·ψ, θ = 1/ω², φ = L⁻ᵀ·ψ/√θ (so that φᵀMφ = 1). A dense
        // symmetric eigensolver is accurate to ε·θ_max, i.e. to ε relative for the
        // lowest modes, which matter; the formulation with M's factor would be accurate
        // to ε·ω_max², poor for the first mode of a mesh with short stiff elements
        // (the 4 µm step of the Z beam).
        let chol = stiffness.clone().cholesky().ok_or(FrameError::Singular {
            stage: "stiffness matrix (modes)",
        })?;
        let l = chol.l();
        let y = l
            .solve_lower_triangular(&mass)
            .ok_or(FrameError::Singular { stage: "modes" })?;
        let c = l
            .solve_lower_triangular(&y.transpose())
            .ok_or(FrameError::Singular { stage: "modes" })?;
        let c = 0.5 * (&c + c.transpose());
        let eig = c.symmetric_eigen();
        if eig.eigenvalues.iter().any(|&t| !(t > 0.0 && t.is_finite())) {
            return Err(FrameError::Singular { stage: "modes" });
        }
        let mut order: Vec<usize> = (0..free.len()).collect();
        // Descending θ: ascending ω.
        order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
        let psi = DMatrix::from_fn(free.len(), free.len(), |i, j| {
            eig.eigenvectors[(i, order[j])] / eig.eigenvalues[order[j]].sqrt()
        });
        let shapes = l
            .transpose()
            .solve_upper_triangular(&psi)
            .ok_or(FrameError::Singular { stage: "modes" })?;
        let omega: Vec<f64> = order
            .iter()
            .map(|&k| 1.0 / eig.eigenvalues[k].sqrt())
            .collect();
        let quality = omega.iter().map(|&w| damping.quality_factor(w)).collect();
        Ok(Self {
            beam_mass: rho_a * design.beam_length,
            model,
            free,
            stiffness,
            stiffness_tip_u,
            mass,
            omega,
            shapes,
            quality,
            damping,
            tip_mass,
        })
    }

    /// The frame model.
    pub fn model(&self) -> &FrameModel {
        &self.model
    }

    /// The damping model.
    pub fn damping(&self) -> Damping {
        self.damping
    }

    /// Mass of one beam ρ·A·Lb \[kg\].
    pub fn beam_mass(&self) -> f64 {
        self.beam_mass
    }

    /// Share of the shuttle's mass carried by one beam, ρ·b·h1·Ls/(2m) \[kg\].
    pub fn tip_mass(&self) -> f64 {
        self.tip_mass
    }

    /// Natural frequencies of all the modes of the mesh, ascending \[Hz\].
    pub fn natural_frequencies(&self) -> Vec<f64> {
        self.omega
            .iter()
            .map(|w| w / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// Quality factor of each mode, in the order of [`Self::natural_frequencies`].
    pub fn quality_factors(&self) -> &[f64] {
        &self.quality
    }

    /// The first `count` modes with their shapes and static participation.
    pub fn modes(&self, count: usize) -> Vec<Mode> {
        let n = self.model.dofs();
        let field = self.model.uniform_field(1.0, 0.0);
        let f = self.load(&field);
        let tip = self.tip_index();
        let y_static = self
            .stiffness
            .clone()
            .lu()
            .solve(&f)
            .map_or(f64::NAN, |u| u[tip]);
        (0..count.min(self.omega.len()))
            .map(|i| {
                let col = self.shapes.column(i);
                let mut full = vec![0.0; n];
                for (k, &d) in self.free.iter().enumerate() {
                    full[d] = col[k];
                }
                let (kmax, _) = full.iter().enumerate().filter(|(d, _)| d % 3 != 2).fold(
                    (0, -1.0),
                    |b, (d, v)| if v.abs() > b.1 { (d, v.abs()) } else { b },
                );
                let s = full[kmax];
                let p = col.dot(&f) / (self.omega[i] * self.omega[i]);
                Mode {
                    frequency_hz: self.omega[i] / (2.0 * std::f64::consts::PI),
                    quality_factor: self.quality[i],
                    shape: full
                        .chunks_exact(3)
                        .map(|c| [c[0] / s, c[1] / s, c[2] / s])
                        .collect(),
                    static_participation: col[tip] * p / y_static,
                }
            })
            .collect()
    }

    /// The steady harmonic shuttle displacement \[m\] under a thermal load oscillating
    /// at `frequency_hz` with the complex element rises `re` + j·`im` (a field of the
    /// small-signal response): by modal superposition over every mode of the mesh,
    /// Σ φ_i(tip)·φ_iᵀf/(ω_i² − ω² + j·ω_i·ω/Q_i). At zero frequency, the linear frame's
    /// static displacement K⁻¹f.
    pub fn harmonic_displacement(
        &self,
        re: &FrameField,
        im: &FrameField,
        frequency_hz: f64,
    ) -> Result<Complex, FrameError> {
        self.model.check_field(re)?;
        self.model.check_field(im)?;
        let om = 2.0 * std::f64::consts::PI * frequency_hz;
        let (pr, pi) = (
            self.shapes.tr_mul(&self.load(re)),
            self.shapes.tr_mul(&self.load(im)),
        );
        let tip = self.tip_index();
        let mut y = Complex::default();
        for (i, &w) in self.omega.iter().enumerate() {
            let den = Complex::new(w * w - om * om, w * om / self.quality[i]);
            y = y + Complex::new(pr[i], pi[i]).scale(self.shapes[(tip, i)]) / den;
        }
        Ok(y)
    }

    fn tip_index(&self) -> usize {
        let tip_v = self.model.tip_v();
        self.free
            .iter()
            .position(|&d| d == tip_v)
            .expect("tip v is free")
    }

    /// Effective load on the free dofs: the thermal load vector and the support
    /// displacement of the shuttle-end shift, −K_fc·u_c.
    fn load(&self, field: &FrameField) -> DVector<f64> {
        let f = self.model.thermal_vector(field);
        let shift = self.model.shuttle_end_shift(field);
        DVector::from_fn(self.free.len(), |i, _| {
            f[self.free[i]] + self.stiffness_tip_u[i] * shift
        })
    }

    fn check(&self, times: &[f64], fields: &[FrameField]) -> Result<(), FrameError> {
        if times.len() != fields.len() || times.is_empty() {
            return Err(FrameError::InvalidDynamics {
                name: "number of fields",
                value: fields.len() as f64,
                range: "one per output time, at least one",
            });
        }
        if let Some(w) = times.windows(2).find(|w| w[1] < w[0] || !w[1].is_finite()) {
            return Err(FrameError::InvalidDynamics {
                name: "time",
                value: w[1],
                range: "non-decreasing and finite",
            });
        }
        for f in fields {
            self.model.check_field(f)?;
        }
        Ok(())
    }

    /// Quasi-static tip displacements (the linear frame) for the loads.
    fn quasi_static(&self, loads: &[DVector<f64>]) -> Result<Vec<f64>, FrameError> {
        let lu = self.stiffness.clone().lu();
        let tip = self.tip_index();
        loads
            .iter()
            .map(|f| {
                lu.solve(f).map(|u| u[tip]).ok_or(FrameError::Singular {
                    stage: "quasi-static",
                })
            })
            .collect()
    }

    /// Dynamic response to the fields at `times` (the structure at rest in equilibrium
    /// with the first field) by modal superposition over every mode of the mesh, each
    /// integrated exactly for a load linear between the times. The design's load P only
    /// shifts the rest position (linear theory) and is included in both curves.
    pub fn modal_response(
        &self,
        times: &[f64],
        fields: &[FrameField],
    ) -> Result<DynamicResponse, FrameError> {
        self.check(times, fields)?;
        let loads: Vec<DVector<f64>> = fields.iter().map(|f| self.load(f)).collect();
        let quasi = self.quasi_static(&loads)?;
        let offset = self.load_offset()?;
        let tip = self.tip_index();
        let modes = self.omega.len();
        // Modal loads p_i(t_j) = φ_iᵀ·f(t_j).
        let p: Vec<DVector<f64>> = loads.iter().map(|f| self.shapes.tr_mul(f)).collect();
        let mut q: Vec<f64> = (0..modes)
            .map(|i| p[0][i] / self.omega[i].powi(2))
            .collect();
        let mut v = vec![0.0; modes];
        let mut dynamic = Vec::with_capacity(times.len());
        let tip_row: Vec<f64> = (0..modes).map(|i| self.shapes[(tip, i)]).collect();
        let y = |q: &[f64]| q.iter().zip(&tip_row).map(|(a, b)| a * b).sum::<f64>();
        dynamic.push(y(&q));
        for j in 1..times.len() {
            let dt = times[j] - times[j - 1];
            for i in 0..modes {
                if dt > 0.0 {
                    (q[i], v[i]) = step_linear_load(
                        self.omega[i],
                        0.5 / self.quality[i],
                        dt,
                        (q[i], v[i]),
                        (p[j - 1][i], p[j][i]),
                    );
                }
            }
            dynamic.push(y(&q));
        }
        Ok(DynamicResponse {
            time_s: times.to_vec(),
            quasi_static_m: quasi.iter().map(|y| y - offset).collect(),
            dynamic_m: dynamic.iter().map(|y| y - offset).collect(),
        })
    }

    /// Static tip displacement of one beam under the design's load P/(2m) along +y
    /// (subtracted: P opposes the motion).
    fn load_offset(&self) -> Result<f64, FrameError> {
        let load = self.model.design_load() / self.model.beams;
        if load == 0.0 {
            return Ok(0.0);
        }
        let mut f = DVector::zeros(self.free.len());
        let tip = self.tip_index();
        f[tip] = load;
        Ok(self.quasi_static(&[f])?[0])
    }

    /// The same equations integrated directly: Newmark's average-acceleration rule
    /// (γ = 1/2, β = 1/4, unconditionally stable, second order) with `substeps` equal
    /// steps between output times, the load linear between them, and the damping
    /// matrix of the modal damping, C = M·Φ·diag(2ζ_iω_i)·Φᵀ·M. A check of
    /// [`Self::modal_response`], not a faster way.
    pub fn newmark_response(
        &self,
        times: &[f64],
        fields: &[FrameField],
        substeps: usize,
    ) -> Result<DynamicResponse, FrameError> {
        self.check(times, fields)?;
        let substeps = substeps.max(1);
        let loads: Vec<DVector<f64>> = fields.iter().map(|f| self.load(f)).collect();
        let quasi = self.quasi_static(&loads)?;
        let offset = self.load_offset()?;
        let tip = self.tip_index();
        let mphi = &self.mass * &self.shapes;
        let damp = DMatrix::from_diagonal(&DVector::from_fn(self.omega.len(), |i, _| {
            self.omega[i] / self.quality[i]
        }));
        let c = &mphi * damp * mphi.transpose();
        let mut u = self
            .stiffness
            .clone()
            .lu()
            .solve(&loads[0])
            .ok_or(FrameError::Singular { stage: "Newmark" })?;
        let mut v = DVector::zeros(u.len());
        let mut a = DVector::zeros(u.len());
        let mut dynamic = vec![u[tip]];
        let (gamma, beta) = (0.5, 0.25);
        let mut cached: Option<(f64, nalgebra::LU<f64, nalgebra::Dyn, nalgebra::Dyn>)> = None;
        for j in 1..times.len() {
            let h = (times[j] - times[j - 1]) / substeps as f64;
            if h > 0.0 {
                if cached
                    .as_ref()
                    .is_none_or(|(hc, _)| (hc - h).abs() > 1e-12 * h)
                {
                    let keff = &self.stiffness
                        + &c * (gamma / (beta * h))
                        + &self.mass * (1.0 / (beta * h * h));
                    cached = Some((h, keff.lu()));
                }
                let lu = &cached.as_ref().expect("factorised").1;
                for k in 1..=substeps {
                    let s = k as f64 / substeps as f64;
                    let f = &loads[j - 1] * (1.0 - s) + &loads[j] * s;
                    let rhs = f
                        + &self.mass
                            * (&u * (1.0 / (beta * h * h))
                                + &v * (1.0 / (beta * h))
                                + &a * (0.5 / beta - 1.0))
                        + &c * (&u * (gamma / (beta * h))
                            + &v * (gamma / beta - 1.0)
                            + &a * (h * (0.5 * gamma / beta - 1.0)));
                    let un = lu
                        .solve(&rhs)
                        .ok_or(FrameError::Singular { stage: "Newmark" })?;
                    let an = (&un - &u) * (1.0 / (beta * h * h))
                        - &v * (1.0 / (beta * h))
                        - &a * (0.5 / beta - 1.0);
                    let vn = &v + (&a * (1.0 - gamma) + &an * gamma) * h;
                    u = un;
                    v = vn;
                    a = an;
                }
            }
            dynamic.push(u[tip]);
        }
        Ok(DynamicResponse {
            time_s: times.to_vec(),
            quasi_static_m: quasi.iter().map(|y| y - offset).collect(),
            dynamic_m: dynamic.iter().map(|y| y - offset).collect(),
        })
    }
}

/// Consistent mass of an element in local axes (u, v, φ per node).
pub(crate) fn element_mass(rho_a: f64, l: f64) -> Matrix6<f64> {
    let a = rho_a * l / 6.0;
    let b = rho_a * l / 420.0;
    let mut m = Matrix6::zeros();
    m[(0, 0)] = 2.0 * a;
    m[(0, 3)] = a;
    m[(3, 0)] = a;
    m[(3, 3)] = 2.0 * a;
    let idx = [1, 2, 4, 5];
    let bend = [
        [156.0, 22.0 * l, 54.0, -13.0 * l],
        [22.0 * l, 4.0 * l * l, 13.0 * l, -3.0 * l * l],
        [54.0, 13.0 * l, 156.0, -22.0 * l],
        [-13.0 * l, -3.0 * l * l, -22.0 * l, 4.0 * l * l],
    ];
    for (r, &i) in idx.iter().enumerate() {
        for (c, &j) in idx.iter().enumerate() {
            m[(i, j)] = b * bend[r][c];
        }
    }
    m
}

/// One step of q̈ + 2ζω·q̇ + ω²·q = p(τ), p linear from p0 to p1 over dt, exactly: the
/// particular solution (p0 + sτ)/ω² − 2ζs/ω³ (s the slope) plus the homogeneous
/// solution from the 2×2 transition matrix (closed form for ζ < 1, the matrix
/// exponential otherwise).
fn step_linear_load(
    omega: f64,
    zeta: f64,
    dt: f64,
    (q0, v0): (f64, f64),
    (p0, p1): (f64, f64),
) -> (f64, f64) {
    let w2 = omega * omega;
    let s = (p1 - p0) / dt;
    let qp0 = p0 / w2 - 2.0 * zeta * s / (w2 * omega);
    let qp1 = p1 / w2 - 2.0 * zeta * s / (w2 * omega);
    let vp = s / w2;
    let (h0, hd0) = (q0 - qp0, v0 - vp);
    let e = if zeta < 1.0 {
        let r = (1.0 - zeta * zeta).sqrt();
        let wd = omega * r;
        let (sn, cs) = (wd * dt).sin_cos();
        let decay = (-zeta * omega * dt).exp();
        let k = zeta / r;
        Matrix2::new(cs + k * sn, sn / wd, -w2 / wd * sn, cs - k * sn) * decay
    } else {
        (Matrix2::new(0.0, 1.0, -w2, -2.0 * zeta * omega) * dt).exp()
    };
    let h1 = e[(0, 0)] * h0 + e[(0, 1)] * hd0;
    let hd1 = e[(1, 0)] * h0 + e[(1, 1)] * hd0;
    (qp1 + h1, vp + hd1)
}

/// The dynamic response of a design's linear frame to the thermal transient of
/// `model` under the design's drive, sampled at `times` (which must resolve the first
/// natural period where the vibration is to be seen), beside the quasi-static one.
pub fn dynamic_response(
    model: &dyn ThermalModel,
    options: &FrameOptions,
    times: &[f64],
) -> Result<DynamicResponse, ModelError> {
    let dynamics = FrameDynamics::new(model.design(), options)?;
    let frame = dynamics.model();
    let mut fields = Vec::with_capacity(times.len());
    let schedule = model.design().params.drive.schedule();
    model.run(&schedule, times, &mut |s| {
        let f = s.field;
        fields.push(frame.field(|x| f.rise_at(x), f.shuttle_mean_rise()));
        Ok(())
    })?;
    Ok(dynamics.modal_response(times, &fields)?)
}

/// The quasi-static criterion: the error of the quasi-static displacement, as a
/// fraction of the stroke, that the onset of heating causes, T1/(2π·τ0).
///
/// At t = 0⁺ the field is zero and every beam heats at q_b/(ρ·Cp): the quasi-static
/// displacement starts as a ramp of slope ẏ0 (the closed-form mechanics of that uniform
/// rate), and an oscillator driven by a ramp lags it by the free vibration ẏ0/ω1. With
/// τ0 = y_stroke/ẏ0, the initial-slope time of the displacement, the ringing is
/// ẏ0/(ω1·y_stroke) = T1/(2π·τ0) of the stroke. Checked against the modal response of
/// the frame over the V and Z designs of the validation report: the largest error during
/// heating is 0.85–1.0 of this; over a whole cycle, where the ringing of the onset
/// outlasts the heating (vacuum), the switch-off adds its own, up to twice this. The
/// rise time, set by the slow first thermal mode, does not predict it.
///
/// `free_stroke` is the steady free displacement \[m\], `first_frequency` the first
/// natural frequency \[Hz\]. A design without a stroke (a straight line beam) has
/// nothing to ring: 0.
pub fn quasi_static_error(design: &Design, free_stroke: f64, first_frequency: f64) -> f64 {
    let rates: Vec<f64> = if design.params.geometry.shape == etact_actuator::Shape::U {
        // Each member of the U heats at its own initial rate q_i/(ρCp).
        design
            .heating
            .iter()
            .map(|q| q / design.heat_capacity)
            .collect()
    } else {
        vec![design.q_beam / design.heat_capacity; design.segments.len()]
    };
    let slope = Mechanics::closed_form(design).free_displacement(&rates);
    if slope == 0.0 || free_stroke == 0.0 {
        return 0.0;
    }
    let tau0 = free_stroke / slope;
    (1.0 / (2.0 * std::f64::consts::PI * first_frequency * tau0)).abs()
}

/// The frequency response's displacement with the frame's inertia and damping: the
/// segment rises (the linearised thermal strain of each segment, so already
/// expansion-equivalent with laws) taken uniform over each segment's elements, which
/// gives the static displacement exactly (the tip follows each straight segment's total
/// elongation) and excites the bending modes as the quasi-static load does.
impl DisplacementTransfer for FrameDynamics {
    fn displacement(
        &self,
        segment_rise: &[Complex],
        frequency_hz: f64,
    ) -> Result<Complex, ModelError> {
        if self.model.options.shuttle_expansion {
            return Err(ModelError::input(
                "the frequency response has no oscillating shuttle-mean rise: the shuttle's own expansion is not available in it",
            ));
        }
        let part = |f: fn(&Complex) -> f64| FrameField {
            element_rise: self
                .model
                .elements
                .iter()
                .map(|el| segment_rise.get(el.segment).map_or(0.0, f))
                .collect(),
            shuttle_mean_rise: 0.0,
        };
        Ok(self.harmonic_displacement(&part(|c| c.re), &part(|c| c.im), frequency_hz)?)
    }
}
