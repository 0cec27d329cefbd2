//! The finite volumes' small-signal transfer: the semi-discrete system in the frequency
//! domain.
//!
//! About the DC steady state θ0 the system is θ̃' = J·θ̃ + b·s̃, with J its Jacobian (the
//! constant −C⁻¹K without laws; with the laws the tridiagonal Jacobian of θ' = P/(C·c)
//! at θ0 plus, under voltage drive, the rank-one term of R(θ)) and b = ∂θ'/∂s (P is
//! linear in the heating scale s). For s̃ = e^{jωt}: (jωI − J)·θ̂ = b, one complex
//! tridiagonal solve per frequency (Thomas), with Sherman–Morrison for the rank-one
//! term. The outputs are linear in θ̂: the beam and segment means (of the linearised
//! thermal strain α(T0 + θ0)/α0·θ̂ with an expansion law), the rise at the hottest cell
//! of θ0, and the resistance R0·ΣS_i f'(θ0_i) θ̂_i/ΣS_i.

use etact_actuator::{Complex, MAX_SEGMENTS, ThermalTransfer};

use crate::error::FvError;
use crate::nonlinear::Jacobian;
use crate::solver::FvSolver;

/// Solves (jω·I − T)·x = b for the tridiagonal T (`sub`, `diag`, `sup`) by the Thomas
/// algorithm in complex arithmetic (the matrix is diagonally dominant: −T is an
/// M-matrix, and jω only adds to the diagonal's modulus).
fn solve(omega: f64, sub: &[f64], diag: &[f64], sup: &[f64], b: &[Complex]) -> Vec<Complex> {
    let n = b.len();
    let mut c = vec![Complex::default(); n];
    let mut d = vec![Complex::default(); n];
    let a = |i: usize| Complex::new(-diag[i], omega);
    let mut den = a(0);
    c[0] = Complex::new(-sup[0], 0.0) / den;
    d[0] = b[0] / den;
    for i in 1..n {
        let l = Complex::new(-sub[i], 0.0);
        den = a(i) - l * c[i - 1];
        if i + 1 < n {
            c[i] = Complex::new(-sup[i], 0.0) / den;
        }
        d[i] = (b[i] - l * d[i - 1]) / den;
    }
    for i in (0..n.saturating_sub(1)).rev() {
        d[i] = d[i] - c[i] * d[i + 1];
    }
    d
}

/// The linear system about the DC steady state, built once per solver: the Jacobian
/// T (with its rank-one term), b = ∂θ'/∂s, the hottest cell of θ0, and each cell's
/// thermal strain per kelvin and resistance slope.
#[derive(Debug, Clone)]
pub(crate) struct Linearised {
    jac: Jacobian,
    b: Vec<Complex>,
    u: Vec<Complex>,
    hottest: usize,
    strain: Vec<f64>,
    slope: Vec<f64>,
}

impl FvSolver {
    /// The transfer per unit of heating scale at each of `frequencies` \[Hz\] (finite,
    /// ≥ 0) about the DC steady state of the design's drive (see the module notes).
    pub fn transfer_at(&self, frequencies: &[f64]) -> Result<Vec<ThermalTransfer>, FvError> {
        for (index, &f) in frequencies.iter().enumerate() {
            if !(f.is_finite() && f >= 0.0) {
                return Err(FvError::InvalidFrequency { index, value: f });
            }
        }
        let lin = self
            .linearised
            .get_or_init(|| self.linearise())
            .as_ref()
            .map_err(Clone::clone)?;
        Ok(frequencies
            .iter()
            .map(|&f| self.transfer_one(lin, f))
            .collect())
    }

    fn linearise(&self) -> Result<Linearised, FvError> {
        let n = self.sys.len();
        // The linear system about θ0: T, the rank-one u·vᵀ, b.
        let (theta0, jac, b) = match &self.nl {
            None => {
                let c = self.sys.rate_coefficients();
                let jac = Jacobian {
                    sub: c.sub,
                    diag: c.diag,
                    sup: c.sup,
                    u: Vec::new(),
                    v: Vec::new(),
                };
                (self.sys.steady(), jac, c.src)
            }
            Some(nl) => {
                let theta0 = self.steady_theta()?;
                let mut jac = Jacobian::default();
                nl.jacobian(1.0, &theta0, true, true, &mut jac);
                let (mut on, mut off) = (vec![0.0; n], vec![0.0; n]);
                nl.power(0.0, 1.0, &theta0, &mut on, true);
                nl.power(0.0, 0.0, &theta0, &mut off, true);
                let b: Vec<f64> = on.iter().zip(&off).map(|(a, z)| a - z).collect();
                (theta0, jac, b)
            }
        };
        let hottest = (0..n)
            .max_by(|&a, &b| theta0[a].total_cmp(&theta0[b]))
            .unwrap_or(0);
        // The mechanics' strain per kelvin of each cell, and the resistance's slope.
        let (strain, slope): (Vec<f64>, Vec<f64>) = match &self.nl {
            None => (vec![1.0; n], vec![0.0; n]),
            Some(nl) => {
                let r0 = self.design.resistance;
                let t0 = nl.laws.t0;
                let src_sum: f64 = nl.src.iter().sum();
                theta0
                    .iter()
                    .zip(&nl.src)
                    .map(|(&t, &s)| {
                        let h = 1e-4 * (t0 + t);
                        let e = |x: f64| nl.laws.expansion_rise(x);
                        let strain = (e(t + h) - e(t - h)) / (2.0 * h);
                        (strain, r0 * s * nl.laws.resistivity_slope(t) / src_sum)
                    })
                    .unzip()
            }
        };
        Ok(Linearised {
            b: b.iter().map(|&x| Complex::new(x, 0.0)).collect(),
            u: jac.u.iter().map(|&x| Complex::new(x, 0.0)).collect(),
            jac,
            hottest,
            strain,
            slope,
        })
    }

    fn transfer_one(&self, lin: &Linearised, f: f64) -> ThermalTransfer {
        let jac = &lin.jac;
        let om = 2.0 * std::f64::consts::PI * f;
        let mut x = solve(om, &jac.sub, &jac.diag, &jac.sup, &lin.b);
        if !lin.u.is_empty() {
            // (M − u·vᵀ)⁻¹b = y + z·(vᵀy)/(1 − vᵀz), y = M⁻¹b, z = M⁻¹u.
            let z = solve(om, &jac.sub, &jac.diag, &jac.sup, &lin.u);
            let dot = |w: &[Complex]| {
                w.iter()
                    .zip(&jac.v)
                    .fold(Complex::default(), |acc, (a, &v)| acc + a.scale(v))
            };
            let k = dot(&x) / (Complex::new(1.0, 0.0) - dot(&z));
            for (xi, zi) in x.iter_mut().zip(&z) {
                *xi = *xi + *zi * k;
            }
        }
        let (re, im): (Vec<f64>, Vec<f64>) = x.iter().map(|z| (z.re, z.im)).unzip();
        let (ra, rb) = (self.sys.reduce(&re), self.sys.reduce(&im));
        let sre: Vec<f64> = re.iter().zip(&lin.strain).map(|(a, s)| a * s).collect();
        let sim: Vec<f64> = im.iter().zip(&lin.strain).map(|(a, s)| a * s).collect();
        let (sa, sb) = (self.sys.reduce(&sre), self.sys.reduce(&sim));
        let mut segment_rise = [Complex::default(); MAX_SEGMENTS];
        for (o, (p, q)) in segment_rise
            .iter_mut()
            .zip(sa.segment_rise.iter().zip(&sb.segment_rise))
        {
            *o = Complex::new(*p, *q);
        }
        let resistance = x
            .iter()
            .zip(&lin.slope)
            .fold(Complex::default(), |acc, (z, &s)| acc + z.scale(s));
        ThermalTransfer {
            frequency_hz: f,
            beam_mean_rise: Complex::new(ra.beam_mean, rb.beam_mean),
            shuttle_mid_rise: Complex::new(ra.shuttle_mid, rb.shuttle_mid),
            max_rise: x[lin.hottest],
            segment_rise,
            resistance,
        }
    }
}
