//! Exact-in-time solution of the semi-discrete system `C·θ' = −K·θ + s`.
//!
//! With D = C^{-1/2} (C is diagonal), M = D·K·D is symmetric tridiagonal:
//! M = Q·Λ·Qᵀ. The mode shapes φ_n = D·q_n are C-orthonormal (φ_mᵀ·C·φ_n = δ_mn) and
//! K·φ_n = λ_n·C·φ_n. From θ(0) = 0 under a constant source s,
//!
//! θ(t) = θ_ss − Σ_n a_n·e^{−λ_n t}·φ_n,  a_n = φ_nᵀ·s/λ_n,  θ_ss = K⁻¹·s  (0 ≤ t ≤ t_h),
//!
//! and, the model being linear, cooling is the heating step minus the same step delayed
//! by t_h: θ(t) = Σ_n a_n·(1 − e^{−λ_n t_h})·e^{−λ_n (t − t_h)}·φ_n  (t > t_h).
//!
//! On the half grid only the modes symmetric about the shuttle centre are present — the
//! only ones the symmetric Joule load excites. Terms whose factor e^{−λ_n τ} has decayed
//! below round-off of the field are skipped (a bound on the whole tail is checked), which
//! makes late times cheap.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Col, Mat, Par};

use crate::error::FvError;
use crate::grid::System;

/// Relative size, against the largest steady rise, below which the skipped tail of a
/// modal sum is guaranteed to stay.
const TAIL: f64 = 1e-17;

/// The modal decomposition of one system.
#[derive(Debug, Clone)]
pub(crate) struct Modes {
    /// Number of unknowns N.
    n: usize,
    /// Eigenvalues λ_n \[1/s\], ascending.
    lambda: Vec<f64>,
    /// Mode shapes φ_n, column-major N×N (mode n contiguous).
    phi: Vec<f64>,
    /// Heating amplitudes a_n = φ_nᵀs/λ_n = φ_nᵀCθ_ss \[K·√(J/K)\].
    a: Vec<f64>,
    /// Cooling amplitudes a_n·(1 − e^{−λ_n t_h}).
    a_cool: Vec<f64>,
    /// Steady state θ_ss = K⁻¹s \[K\].
    steady: Vec<f64>,
    /// ln of (N·max_n |a_n|·‖φ_n‖∞ / (TAIL·‖θ_ss‖∞)): terms with λ_n·τ above it are
    /// negligible, heating.
    cut_heat: f64,
    /// The same for cooling.
    cut_cool: f64,
    /// Heating time t_h \[s\].
    heating_time: f64,
}

impl Modes {
    pub fn new(sys: &System, heating_time: f64) -> Result<Self, FvError> {
        let n = sys.len();
        let kd = sys.k_diag();
        let d: Vec<f64> = sys.cap.iter().map(|c| 1.0 / c.sqrt()).collect();
        let diag = Col::<f64>::from_fn(n, |i| kd[i] * d[i] * d[i]);
        let sub = Col::<f64>::from_fn(n.saturating_sub(1), |i| -sys.face[i] * d[i] * d[i + 1]);
        let mut s = Col::<f64>::zeros(n);
        let mut u = Mat::<f64>::zeros(n, n);
        let params = Default::default();
        let req =
            evd::self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, Par::Seq, params);
        let mut mem = MemBuffer::new(req);
        let stack = MemStack::new(&mut mem);
        evd::tridiagonal_self_adjoint_evd(
            diag.as_diagonal(),
            sub.as_diagonal(),
            s.as_diagonal_mut(),
            Some(u.as_mut()),
            Par::Seq,
            stack,
            params,
        )
        .map_err(|_| FvError::Eigen { unknowns: n })?;
        let mut phi = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                phi[j * n + i] = u[(i, j)] * d[i];
            }
        }
        // The eigensolver's eigenvalues carry an absolute error of ~ε·λ_max, which is a
        // relative error of ~ε·λ_max/λ_1 ≈ 1e-11 for the slow modes that matter most.
        // The Rayleigh quotient written as a sum of positive terms,
        // λ = Σ G_{i+½}(φ_i − φ_{i+1})² + G_L·φ_1² + G_R·φ_N² + Σ E_i·φ_i² (φᵀCφ = 1),
        // is accurate to a few ulps relative for every mode.
        let lambda: Vec<f64> = (0..n)
            .map(|j| {
                let p = &phi[j * n..(j + 1) * n];
                let mut q = sys.g_left * p[0] * p[0] + sys.g_right * p[n - 1] * p[n - 1];
                for i in 0..n {
                    q += sys.loss[i] * p[i] * p[i];
                    if i + 1 < n {
                        q += sys.face[i] * (p[i] - p[i + 1]).powi(2);
                    }
                }
                let norm: f64 = p.iter().zip(&sys.cap).map(|(x, c)| c * x * x).sum();
                q / norm
            })
            .collect();
        if lambda.iter().any(|l| !(l.is_finite() && *l > 0.0)) {
            return Err(FvError::Eigen { unknowns: n });
        }
        // a_n = φ_nᵀs/λ_n = φ_nᵀ·C·θ_ss: the projection of the steady state, which needs no
        // division by λ_n and makes θ(0) = θ_ss − Σ a_n φ_n vanish to round-off.
        let steady = sys.steady();
        let c_steady: Vec<f64> = steady.iter().zip(&sys.cap).map(|(t, c)| t * c).collect();
        let a: Vec<f64> = (0..n)
            .map(|j| {
                let col = &phi[j * n..(j + 1) * n];
                col.iter().zip(&c_steady).map(|(p, s)| p * s).sum::<f64>()
            })
            .collect();
        let a_cool: Vec<f64> = (0..n)
            .map(|j| a[j] * -(-lambda[j] * heating_time).exp_m1())
            .collect();
        let scale = steady.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let phi_inf: Vec<f64> = (0..n)
            .map(|j| {
                phi[j * n..(j + 1) * n]
                    .iter()
                    .fold(0.0_f64, |m, v| m.max(v.abs()))
            })
            .collect();
        let cut = |amp: &[f64]| {
            let b = amp
                .iter()
                .zip(&phi_inf)
                .fold(0.0_f64, |m, (a, p)| m.max((a * p).abs()));
            if b == 0.0 || scale == 0.0 {
                0.0
            } else {
                ((n as f64) * b / (TAIL * scale)).ln().max(0.0)
            }
        };
        let cut_heat = cut(&a);
        let cut_cool = cut(&a_cool);
        Ok(Self {
            n,
            lambda,
            phi,
            a,
            a_cool,
            steady,
            cut_heat,
            cut_cool,
            heating_time,
        })
    }

    /// Eigenvalues λ_n \[1/s\], ascending.
    pub fn eigenvalues(&self) -> &[f64] {
        &self.lambda
    }

    /// Number of leading modes whose term can matter at delay τ \[s\].
    fn active(&self, tau: f64, cut: f64) -> usize {
        if tau <= 0.0 {
            return self.n;
        }
        let limit = cut / tau;
        self.lambda.partition_point(|&l| l <= limit)
    }

    /// Adds `Σ_n coef_n·f(λ_n)·φ_n` over the active modes into `out`.
    fn accumulate(&self, out: &mut [f64], coef: &[f64], count: usize, f: impl Fn(f64) -> f64) {
        let n = self.n;
        for (j, (&cj, &lj)) in coef.iter().zip(&self.lambda).enumerate().take(count) {
            let c = cj * f(lj);
            if c == 0.0 {
                continue;
            }
            let col = &self.phi[j * n..(j + 1) * n];
            for (o, p) in out.iter_mut().zip(col) {
                *o += c * p;
            }
        }
    }

    /// The field θ(t) \[K\] at time t ≥ 0 from the start of heating.
    pub fn field(&self, t: f64, out: &mut [f64]) {
        if t <= self.heating_time {
            out.copy_from_slice(&self.steady);
            let count = self.active(t, self.cut_heat);
            self.accumulate(out, &self.a, count, |l| -(-l * t).exp());
        } else {
            let tau = t - self.heating_time;
            out.fill(0.0);
            let count = self.active(tau, self.cut_cool);
            self.accumulate(out, &self.a_cool, count, |l| (-l * tau).exp());
        }
    }

    /// The rate θ'(t) \[K/s\], from the modal form (independent of the assembly of the
    /// right-hand side), summed over every mode. At t = t_h the heating side is taken.
    pub fn rate(&self, t: f64, out: &mut [f64]) {
        out.fill(0.0);
        if t <= self.heating_time {
            self.accumulate(out, &self.a, self.n, |l| l * (-l * t).exp());
        } else {
            let tau = t - self.heating_time;
            self.accumulate(out, &self.a_cool, self.n, |l| -l * (-l * tau).exp());
        }
    }
}
