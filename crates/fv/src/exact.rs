//! Exact-in-time solution of the semi-discrete system `C·θ' = −K·θ + s(t)·s`.
//!
//! With D = C^{-1/2} (C is diagonal), M = D·K·D is symmetric tridiagonal:
//! M = Q·Λ·Qᵀ. The mode shapes φ_n = D·q_n are C-orthonormal (φ_mᵀ·C·φ_n = δ_mn) and
//! K·φ_n = λ_n·C·φ_n. Writing θ = Σ_n y_n·φ_n, each mode is a first-order system driven
//! by the heating scale s(t):
//!
//! y_n' = λ_n·(s(t)·a_n − y_n),  a_n = φ_nᵀ·s/λ_n = φ_nᵀ·C·θ_ss,  θ_ss = K⁻¹·s,  y_n(0) = 0.
//!
//! - Piecewise-constant s = σ_k on `[t_k, t_{k+1})`: exactly
//!   `y_n(t) = σ_k·a_n + (y_n(t_k) − σ_k·a_n)·e^{−λ_n (t − t_k)}`, so
//!   `θ(t) = σ_k·θ_ss + Σ_n d_n·e^{−λ_n (t − t_k)}·φ_n` with `d_n = y_n(t_k) − σ_k·a_n`,
//!   and the modal state is carried from switch to switch by
//!   `y_n(t_{k+1}) = y_n(t_k)·e^{−λ_n τ} + σ_k·a_n·(1 − e^{−λ_n τ})` (τ = t_{k+1} − t_k),
//!   never re-summed from t = 0. For the heating step this is
//!   θ = θ_ss − Σ a_n·e^{−λ_n t}·φ_n, then Σ a_n·(1 − e^{−λ_n t_h})·e^{−λ_n (t − t_h)}·φ_n.
//! - Sinusoid s = a0 + a1·sin(ωt) + a2·cos(Ωt), Ω = 2ω: in closed form per mode,
//!   `y_n = a_n·s(t) + a_n·[−a1·ω(λ_n cos ωt + ω sin ωt)/(λ_n² + ω²)
//!   + a2·Ω(λ_n sin Ωt − Ω cos Ωt)/(λ_n² + Ω²)] + h_n·e^{−λ_n t}`, with
//!   `h_n = −a_n·(a0 + a2·λ_n²/(λ_n² + Ω²) − a1·ωλ_n/(λ_n² + ω²))` from y_n(0) = 0.
//! - Periodic steady state of a pulse train (on for D·T of each period T) per mode, the
//!   limit of the geometric series of cycles: at the end of the period
//!   `y_n = a_n·(1 − e^{−λ_n DT})·e^{−λ_n (1−D)T}/(1 − e^{−λ_n T})`, at the end of the
//!   on-time `θ = θ_ss − Σ a_n·e^{−λ_n DT}·(1 − e^{−λ_n (1−D)T})/(1 − e^{−λ_n T})·φ_n`.
//!
//! On the half grid only the modes symmetric about the shuttle centre are present — the
//! only ones the symmetric Joule load excites. In the piecewise sums, terms whose factor
//! e^{−λ_n τ} has decayed below round-off of the field are skipped (a bound on the whole
//! tail is checked), which makes late times cheap.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Col, Mat, Par};

use etact_actuator::SineSchedule;

use crate::error::FvError;
use crate::grid::System;
use crate::options::MAX_EXACT_UNKNOWNS;
use crate::plan::Plan;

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
    /// Steady amplitudes a_n = φ_nᵀs/λ_n = φ_nᵀCθ_ss \[K·√(J/K)\].
    a: Vec<f64>,
    /// max_i |φ_n,i| of each mode.
    phi_inf: Vec<f64>,
    /// Steady state θ_ss = K⁻¹s \[K\].
    steady: Vec<f64>,
    /// ‖θ_ss‖∞ \[K\].
    steady_max: f64,
}

impl Modes {
    pub fn new(sys: &System) -> Result<Self, FvError> {
        let n = sys.len();
        if n > MAX_EXACT_UNKNOWNS {
            return Err(FvError::TooLarge {
                what: "exact-in-time path (unknowns)",
                size: n as f64,
                limit: MAX_EXACT_UNKNOWNS,
                why: "its eigendecomposition stores two dense N×N matrices (16·N² bytes, \
                      2 GiB at the limit); use CVODE or fewer cells",
            });
        }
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
        let scale = steady.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let phi_inf: Vec<f64> = (0..n)
            .map(|j| {
                phi[j * n..(j + 1) * n]
                    .iter()
                    .fold(0.0_f64, |m, v| m.max(v.abs()))
            })
            .collect();
        let steady_max = scale;
        Ok(Self {
            n,
            lambda,
            phi,
            a,
            phi_inf,
            steady,
            steady_max,
        })
    }

    /// Eigenvalues λ_n \[1/s\], ascending.
    pub fn eigenvalues(&self) -> &[f64] {
        &self.lambda
    }

    /// ln of (N·max_n |d_n|·‖φ_n‖∞ / (TAIL·reference)): terms of Σ d_n e^{−λ_n τ} φ_n
    /// with λ_n·τ above it are negligible against `reference` \[K\].
    fn cut(&self, d: &[f64], reference: f64) -> f64 {
        let b = d
            .iter()
            .zip(&self.phi_inf)
            .fold(0.0_f64, |m, (a, p)| m.max((a * p).abs()));
        if b == 0.0 || reference == 0.0 {
            0.0
        } else {
            ((self.n as f64) * b / (TAIL * reference)).ln().max(0.0)
        }
    }

    /// Number of leading modes whose term can matter at delay τ \[s\].
    fn active(&self, tau: f64, cut: f64) -> usize {
        if tau <= 0.0 {
            return self.n;
        }
        let limit = cut / tau;
        self.lambda.partition_point(|&l| l <= limit)
    }

    /// Adds `Σ_n coef_n·f(n, λ_n)·φ_n` over the first `count` modes into `out`.
    fn accumulate(
        &self,
        out: &mut [f64],
        coef: &[f64],
        count: usize,
        f: impl Fn(usize, f64) -> f64,
    ) {
        let n = self.n;
        for (j, (&cj, &lj)) in coef.iter().zip(&self.lambda).enumerate().take(count) {
            let c = cj * f(j, lj);
            if c == 0.0 {
                continue;
            }
            let col = &self.phi[j * n..(j + 1) * n];
            for (o, p) in out.iter_mut().zip(col) {
                *o += c * p;
            }
        }
    }

    /// An evaluator of the field under `plan` at non-decreasing times.
    pub fn walker<'a>(&'a self, plan: &'a Plan) -> Walker<'a> {
        let reference = self.steady_max * plan.max_scale();
        let state = match plan {
            Plan::Piecewise { scale, .. } => {
                let y = vec![0.0; self.n];
                let d: Vec<f64> = self.a.iter().map(|a| -scale[0] * a).collect();
                let cut = self.cut(&d, reference);
                State::Piecewise {
                    k: 0,
                    y,
                    d,
                    cut,
                    reference,
                }
            }
            Plan::Sine(s) => State::Sine(*s),
        };
        Walker {
            modes: self,
            plan,
            state,
        }
    }

    /// The periodic steady state of a pulse train of period T and duty D at the
    /// reference voltage: the fields at the end of the on-time and at the end of the
    /// period \[K\].
    pub fn periodic(&self, period: f64, duty: f64, peak: &mut [f64], residual: &mut [f64]) {
        let on = duty * period;
        let off = period - on;
        // 1 − e^{−x} without cancellation.
        let one_minus = |x: f64| -(-x).exp_m1();
        let r: Vec<f64> = self
            .lambda
            .iter()
            .zip(&self.a)
            .map(|(&l, &a)| a * one_minus(l * on) * (-l * off).exp() / one_minus(l * period))
            .collect();
        residual.fill(0.0);
        self.accumulate(residual, &r, self.n, |_, _| 1.0);
        let p: Vec<f64> = self
            .lambda
            .iter()
            .zip(&self.a)
            .map(|(&l, &a)| -a * (-l * on).exp() * one_minus(l * off) / one_minus(l * period))
            .collect();
        peak.copy_from_slice(&self.steady);
        self.accumulate(peak, &p, self.n, |_, _| 1.0);
    }
}

/// Where a [`Walker`] is.
#[derive(Debug, Clone)]
enum State {
    Piecewise {
        /// Current interval.
        k: usize,
        /// Modal state y_n at the start of interval k.
        y: Vec<f64>,
        /// Deviation d_n = y_n − σ_k·a_n at the start of interval k.
        d: Vec<f64>,
        /// Truncation limit of interval k (see [`Modes::cut`]).
        cut: f64,
        /// Reference magnitude of the field \[K\].
        reference: f64,
    },
    Sine(SineSchedule),
}

/// Evaluates θ(t) and θ'(t) at non-decreasing times, carrying the modal state forward
/// from switch to switch. A time at a switch belongs to the interval that ends there
/// (the field is continuous; θ' is the left limit).
pub(crate) struct Walker<'a> {
    modes: &'a Modes,
    plan: &'a Plan,
    state: State,
}

impl Walker<'_> {
    /// Moves the piecewise state to the interval `(t_k, t_{k+1}]` holding `t`, and
    /// returns (σ_k, τ = t − t_k).
    fn seek(&mut self, t: f64) -> (f64, f64) {
        let m = self.modes;
        let State::Piecewise {
            k,
            y,
            d,
            cut,
            reference,
        } = &mut self.state
        else {
            unreachable!("seek on a piecewise plan only")
        };
        let Plan::Piecewise { starts, scale } = self.plan else {
            unreachable!("piecewise state with a piecewise plan")
        };
        while *k + 1 < starts.len() && starts[*k + 1] < t {
            let tau = starts[*k + 1] - starts[*k];
            let s = scale[*k];
            for ((yn, &l), &a) in y.iter_mut().zip(&m.lambda).zip(&m.a) {
                *yn = *yn * (-l * tau).exp() - s * a * (-l * tau).exp_m1();
            }
            *k += 1;
            let s = scale[*k];
            for ((dn, yn), &a) in d.iter_mut().zip(y.iter()).zip(&m.a) {
                *dn = yn - s * a;
            }
            *cut = m.cut(d, *reference);
        }
        (scale[*k], (t - starts[*k]).max(0.0))
    }

    /// Heating scale s(t) (at a switch, the interval that ends there).
    pub fn scale(&mut self, t: f64) -> f64 {
        match self.state {
            State::Piecewise { .. } => self.seek(t).0,
            State::Sine(s) => s.scale(t),
        }
    }

    /// The field θ(t) \[K\] at t ≥ 0, not before the last time asked.
    pub fn field(&mut self, t: f64, out: &mut [f64]) {
        let m = self.modes;
        if let State::Sine(s) = self.state {
            let st = s.scale(t);
            out.iter_mut().zip(&m.steady).for_each(|(o, v)| *o = st * v);
            m.accumulate(out, &m.a, m.n, |_, l| sine_mode(&s, l, t).0);
            return;
        }
        let (s, tau) = self.seek(t);
        let State::Piecewise { d, cut, .. } = &self.state else {
            unreachable!()
        };
        out.iter_mut().zip(&m.steady).for_each(|(o, v)| *o = s * v);
        let count = m.active(tau, *cut);
        m.accumulate(out, d, count, |_, l| (-l * tau).exp());
    }

    /// The rate θ'(t) \[K/s\], from the modal form (independent of the assembly of the
    /// right-hand side), summed over every mode.
    pub fn rate(&mut self, t: f64, out: &mut [f64]) {
        let m = self.modes;
        out.fill(0.0);
        if let State::Sine(s) = self.state {
            let ds = s.rate(t);
            m.accumulate(out, &m.a, m.n, |_, l| ds + sine_mode(&s, l, t).1);
            return;
        }
        let (_, tau) = self.seek(t);
        let State::Piecewise { d, .. } = &self.state else {
            unreachable!()
        };
        m.accumulate(out, d, m.n, |_, l| -l * (-l * tau).exp());
    }
}

/// Per unit a_n, the part of y_n beyond a_n·s(t) under a sinusoidal drive and its time
/// derivative: (y_n/a_n − s(t), d/dt of it) for decay rate λ \[1/s\] at time t \[s\].
fn sine_mode(s: &SineSchedule, l: f64, t: f64) -> (f64, f64) {
    let w = s.omega;
    let w2 = 2.0 * w;
    let (sn1, cs1) = (w * t).sin_cos();
    let (sn2, cs2) = (w2 * t).sin_cos();
    let q1 = l * l + w * w;
    let q2 = l * l + w2 * w2;
    let decay = (-l * t).exp();
    let h = -(s.a0 + s.a2 * l * l / q2 - s.a1 * w * l / q1);
    let osc = -s.a1 * w * (l * cs1 + w * sn1) / q1 + s.a2 * w2 * (l * sn2 - w2 * cs2) / q2;
    let dosc = -s.a1 * w * (-l * w * sn1 + w * w * cs1) / q1
        + s.a2 * w2 * (l * w2 * cs2 + w2 * w2 * sn2) / q2;
    (osc + h * decay, dosc - l * h * decay)
}
