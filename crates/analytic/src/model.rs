//! The closed-form transient solution: steady state plus the Fourier series of the
//! symmetric modes, for a heating step and the cooling that follows it.
//!
//! For a heating step from ambient the rise is
//!
//! ```text
//! S(x, τ) = ŵ(x) + Σ_n c_n X_n(x) e^{−μ_n τ},   μ_n = ε + k̂λ_n²,
//! c_n = −⟨ŵ, X_n⟩_ω / ⟨X_n, X_n⟩_ω = −∫ Q X_n dx / ((λ_n² + r²)·⟨X_n, X_n⟩_ω)
//! ```
//!
//! (eq. 24, the H-weighted projection of the initial condition; the second form follows
//! from the self-adjointness of the operator, with Q = ω·q/k the weighted source, and is
//! exact for vacuum and air alike). The model is linear, so a heating pulse of length
//! t_h followed by cooling is `S(t) − S(t − t_h)` (replacing the paper's eq. 36, which
//! holds only once heating has reached steady state).
//!
//! The series is truncated per time from a rigorous bound on its tail, so every output
//! is within the stated tolerance of the converged series: `|c_n X_n(x)| ≤ B/λ_n³` for
//! every x and `λ_n > (n−1)π/(Lb + a)`.

use std::cell::Cell;
use std::f64::consts::PI;

use etact_actuator::{
    Design, MAX_SEGMENTS, Mechanics, Phase, Profile, Schedule, SteadySummary, Summary,
    ThermalSample,
};

use crate::error::AnalyticError;
use crate::modes::{Mode, ModeGeometry};
use crate::steady::SteadyState;

/// Settings of the series solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalyticOptions {
    /// Absolute tolerance on every temperature output \[K\]: the bound on the truncated
    /// tail of each series. Default 1e-6 K.
    pub tolerance: f64,
    /// Largest number of modes the series may use, at most [`MAX_MODES`]. Default
    /// 200 000.
    pub max_modes: usize,
}

impl Default for AnalyticOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_modes: 200_000,
        }
    }
}

impl AnalyticOptions {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), AnalyticError> {
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return Err(AnalyticError::InvalidOption {
                field: "tolerance",
                value: self.tolerance,
                range: "(0, ∞) K",
            });
        }
        if !(MIN_MODES..=MAX_MODES).contains(&self.max_modes) {
            return Err(AnalyticError::InvalidOption {
                field: "max_modes",
                value: self.max_modes as f64,
                range: "an integer in [10, 2000000]",
            });
        }
        Ok(())
    }
}

/// Largest `max_modes` accepted: each mode keeps its coefficients and its values at the
/// nodes that locate the maximum (about 700 bytes), so the cap bounds the series'
/// memory to about 1.5 GB.
pub const MAX_MODES: usize = 2_000_000;

/// Fewest modes ever computed (the summary reports at least this many).
const MIN_MODES: usize = 10;
/// Intervals of the node grid used to locate the maximum rise: on a beam and on half
/// the shuttle.
const BEAM_NODES: usize = 48;
const SHUTTLE_NODES: usize = 16;

/// A mode with everything the outputs need, premultiplied by its coefficient c_n.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Term {
    mode: Mode,
    /// Decay rate μ_n = ε + k̂λ_n² [1/s].
    mu: f64,
    /// Coefficient c_n of the heating step [K].
    coef: f64,
    /// c_n × mean of X_n over a beam [K].
    beam_mean: f64,
    /// c_n × X_n at the shuttle centre [K].
    centre: f64,
    /// c_n × mean of X_n over each beam segment [K].
    segments: [f64; MAX_SEGMENTS],
}

/// Rigorous bound on the tail of the series beyond N terms.
#[derive(Debug, Clone, Copy, PartialEq)]
struct TailBound {
    /// 4 q_b/k + 2 H q_s/k R_max, times R_max [K/m²].
    numerator: f64,
    lb: f64,
    a: f64,
    h_rmin2: f64,
    len: f64,
    diffusivity: f64,
    loss_rate: f64,
}

impl TailBound {
    fn new(design: &Design) -> Self {
        let h = design.area_ratio;
        let k = design.conductivity();
        let r_max = 1.0f64.max(1.0 / h);
        let r_min = 1.0f64.min(1.0 / h);
        let qb_k = design.q_beam / k;
        let qs_k = design.q_shuttle / k;
        let lb = design.beam_length;
        let a = 0.5 * design.shuttle_length;
        Self {
            numerator: (4.0 * qb_k + 2.0 * h * qs_k * r_max) * r_max,
            lb,
            a,
            h_rmin2: h * r_min * r_min,
            len: lb + a,
            diffusivity: design.diffusivity,
            loss_rate: design.loss_rate,
        }
    }

    /// Bound on Σ_{n>N} |c_n X_n(x)| e^{−μ_n τ} at τ = 0, and the decay rate of the
    /// bound's first omitted term.
    fn at(&self, n: usize) -> (f64, f64) {
        let nf = n as f64;
        let lam = nf * PI / self.len;
        let d = self.lb - 0.5 / lam + self.h_rmin2 * (self.a - 0.5 / lam).max(0.0);
        if d <= 0.0 {
            return (f64::INFINITY, 0.0);
        }
        let scale = (self.len / PI).powi(3);
        let sum = 1.0 / (nf * nf * nf) + 0.5 / (nf * nf);
        (
            self.numerator / d * scale * sum,
            self.loss_rate + self.diffusivity * lam * lam,
        )
    }

    /// Smallest delay τ at which N terms meet the tolerance.
    fn threshold(&self, n: usize, tol: f64) -> f64 {
        let (b, rate) = self.at(n);
        if b <= tol {
            0.0
        } else if rate <= 0.0 || !b.is_finite() {
            f64::INFINITY
        } else {
            (b / tol).ln() / rate
        }
    }
}

/// The closed-form model of one design.
#[derive(Debug, Clone)]
pub struct AnalyticModel {
    design: Design,
    mechanics: Mechanics,
    steady: SteadyState,
    geom: ModeGeometry,
    options: AnalyticOptions,
    tail: TailBound,
    terms: Vec<Term>,
    /// thresholds[i]: smallest delay at which the first i+1 terms suffice.
    thresholds: Vec<f64>,
    steady_segments: [f64; MAX_SEGMENTS],
    steady_mean: f64,
    steady_centre: f64,
    /// Largest tail bound of any output so far, where `max_modes` capped the series [K].
    truncation_excess: Cell<f64>,
}

/// Periodic steady state of a pulse train.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PeriodicState {
    /// State at the end of the on-time (time = D·T).
    pub peak: ThermalSample,
    /// State at the end of the period, just before the next pulse (time = T).
    pub residual: ThermalSample,
}

/// Output of a step response at one delay: rises of the reduced quantities.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Reduced {
    mean: f64,
    centre: f64,
    segments: [f64; MAX_SEGMENTS],
}

impl AnalyticModel {
    /// Builds the model with default options.
    pub fn new(design: &Design) -> Result<Self, AnalyticError> {
        Self::with_options(design, AnalyticOptions::default())
    }

    /// Builds the model.
    pub fn with_options(design: &Design, options: AnalyticOptions) -> Result<Self, AnalyticError> {
        options.validate()?;
        let steady = SteadyState::new(design);
        let geom = ModeGeometry {
            lb: design.beam_length,
            a: 0.5 * design.shuttle_length,
            h: design.area_ratio,
        };
        let mut steady_segments = [0.0; MAX_SEGMENTS];
        for (i, seg) in design.segments.iter().enumerate() {
            steady_segments[i] = steady.beam_interval_mean(seg.start, seg.end);
        }
        let mut model = Self {
            mechanics: Mechanics::closed_form(design),
            steady_mean: steady.beam_mean_rise(),
            steady_centre: steady.shuttle_mid_rise(),
            steady,
            geom,
            options,
            tail: TailBound::new(design),
            terms: Vec::new(),
            thresholds: Vec::new(),
            steady_segments,
            design: design.clone(),
            truncation_excess: Cell::new(0.0),
        };
        model.extend_to(MIN_MODES);
        Ok(model)
    }

    /// The design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The closed-form mechanics used for displacement and force.
    pub fn mechanics(&self) -> &Mechanics {
        &self.mechanics
    }

    /// The exact steady state of heating.
    pub fn steady(&self) -> &SteadyState {
        &self.steady
    }

    /// The eigenproblem's geometry.
    pub fn mode_geometry(&self) -> &ModeGeometry {
        &self.geom
    }

    /// Options in force.
    pub fn options(&self) -> &AnalyticOptions {
        &self.options
    }

    /// Largest tail bound \[K\] of any output computed so far where the series was cut at
    /// `max_modes` before reaching the tolerance; 0 when every output met the tolerance.
    pub fn truncation_excess(&self) -> f64 {
        self.truncation_excess.get()
    }

    /// Number of modes computed so far.
    pub fn mode_count(&self) -> usize {
        self.terms.len()
    }

    /// Eigenvalues λ_n of the first `n` excited (symmetric) modes [1/m], ascending.
    pub fn eigenvalues(&mut self, n: usize) -> Vec<f64> {
        self.extend_to(n);
        self.terms[..n].iter().map(|t| t.mode.lambda).collect()
    }

    /// Time constants 1/(ε + k̂λ_n²) of the first `n` excited modes \[s\].
    pub fn time_constants(&mut self, n: usize) -> Vec<f64> {
        self.extend_to(n);
        self.terms[..n].iter().map(|t| 1.0 / t.mu).collect()
    }

    /// Coefficients c_n of the heating step's series for the first `n` modes \[K\].
    pub fn coefficients(&mut self, n: usize) -> Vec<f64> {
        self.extend_to(n);
        self.terms[..n].iter().map(|t| t.coef).collect()
    }

    /// The first `n` symmetric modes.
    pub fn modes(&mut self, n: usize) -> Vec<Mode> {
        self.extend_to(n);
        self.terms[..n].iter().map(|t| t.mode).collect()
    }

    fn extend_to(&mut self, n: usize) {
        let n = n.min(self.options.max_modes.max(MIN_MODES));
        let d = &self.design;
        let k = d.conductivity();
        let qb_k = d.q_beam / k;
        let qs_k = d.q_shuttle / k;
        let h = d.area_ratio;
        let r2 = d.r * d.r;
        let lb = d.beam_length;
        let a = self.geom.a;
        while self.terms.len() < n {
            let idx = self.terms.len() + 1;
            let mode = Mode::symmetric(&self.geom, idx);
            let lam = mode.lambda;
            let source =
                2.0 * qb_k * mode.beam_integral(0.0, lb) + h * qs_k * mode.shuttle_integral(a);
            let coef = -source / ((lam * lam + r2) * mode.norm);
            let mut segments = [0.0; MAX_SEGMENTS];
            for (i, seg) in d.segments.iter().enumerate() {
                segments[i] = coef * mode.beam_integral(seg.start, seg.end) / seg.length();
            }
            self.terms.push(Term {
                mode,
                mu: d.loss_rate + d.diffusivity * lam * lam,
                coef,
                beam_mean: coef * mode.beam_integral(0.0, lb) / lb,
                centre: coef * mode.beta,
                segments,
            });
            self.thresholds
                .push(self.tail.threshold(idx, 0.5 * self.options.tolerance));
        }
    }

    /// Number of terms that bring the tail below half the tolerance at delay τ > 0,
    /// extending the computed modes if needed (capped at `max_modes`).
    fn terms_for(&mut self, tau: f64) -> usize {
        self.ensure_for(tau, 0.5 * self.options.tolerance);
        self.count_for(tau)
    }

    /// Terms needed at delay τ among those computed (no extension).
    fn count_for(&self, tau: f64) -> usize {
        // thresholds is non-increasing: the first index whose threshold ≤ τ.
        let i = self.thresholds.partition_point(|&t| t > tau);
        (i + 1).min(self.terms.len())
    }

    /// Extends the modes (geometrically, capped at `max_modes`) until their tail at delay
    /// τ is below `tol`.
    fn ensure_for(&mut self, tau: f64, tol: f64) {
        let mut want = self.terms.len();
        while want < self.options.max_modes && self.tail.threshold(want, tol) > tau {
            want = (want * 2).min(self.options.max_modes);
        }
        self.extend_to(want);
    }

    fn thresholds_for(&self, tol: f64) -> Vec<f64> {
        (1..=self.terms.len())
            .map(|n| self.tail.threshold(n, tol))
            .collect()
    }

    /// Streams the modal weights of every requested time, in ascending time order:
    /// `visit(index, steady_weight, weights)` with the rise
    /// `u = steady_weight·ŵ + Σ_n weights[n]·c_n·X_n`.
    ///
    /// Piecewise-constant heating: u = Σ_j Δs_j·S(t − t_j) over the switches before t, so
    /// `weights[n] = Σ_j Δs_j e^{−μ_n(t − t_j)}`, kept as a state updated by one
    /// exponential per mode at each switch (never re-summed from t = 0); a switch exactly
    /// at t contributes S(0) = 0. Its tail is bounded by Σ_j |Δs_j| times the step's tail
    /// at the delay since the last switch.
    ///
    /// Sinusoid: with b_n = a_n + c_n s(t), `b_n' = −μ_n b_n + c_n s'(t)`, integrated in
    /// closed form for the harmonics of s; u = s(t)·ŵ + Σ b_n X_n.
    fn stream_weights(
        &mut self,
        schedule: &Schedule,
        times: &[f64],
        mut visit: impl FnMut(&Self, usize, f64, &[f64]),
    ) -> Result<(), AnalyticError> {
        for &t in times {
            if !(t.is_finite() && t >= 0.0) {
                return Err(AnalyticError::InvalidTime { time: t });
            }
        }
        let mut order: Vec<usize> = (0..times.len()).collect();
        order.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
        let tol = self.options.tolerance;
        let mut w = Vec::new();
        match schedule {
            Schedule::Piecewise(p) => {
                let mut sw_t = Vec::with_capacity(p.times.len());
                let mut sw_ds = Vec::with_capacity(p.times.len());
                let mut prev = 0.0;
                for (&t, &sc) in p.times.iter().zip(&p.scale) {
                    if sc != prev {
                        sw_t.push(t);
                        sw_ds.push(sc - prev);
                        prev = sc;
                    }
                }
                let variation: f64 = sw_ds.iter().map(|d| d.abs()).sum();
                let tol_eff = 0.5 * tol / variation.max(1.0);
                // A switch less than tau_eps before t is taken as not yet made: the rise
                // rate of a step never exceeds q_max/(ρCp) (its time derivative solves the
                // heat equation from that initial value), so this changes the result by
                // at most a quarter of the tolerance, and spares the series the
                // near-zero delays that rounding of times would otherwise create.
                let d = &self.design;
                let rate_max = d.q_beam.max(d.q_shuttle) / d.heat_capacity;
                let tau_eps = 0.25 * tol / (variation.max(1.0) * rate_max);
                let shortest = times
                    .iter()
                    .filter_map(|&t| {
                        let k = sw_t.partition_point(|&ts| ts < t - tau_eps);
                        (k > 0).then(|| t - sw_t[k - 1])
                    })
                    .filter(|&tau| tau > 0.0)
                    .fold(f64::INFINITY, f64::min);
                if shortest.is_finite() {
                    self.ensure_for(shortest, tol_eff);
                }
                let table = self.thresholds_for(tol_eff);
                let modes = self.terms.len();
                let mut state = vec![0.0; modes];
                let (mut k, mut t_prev, mut steady) = (0usize, 0.0, 0.0);
                for &i in &order {
                    let t = times[i];
                    while k < sw_t.len() && sw_t[k] < t - tau_eps {
                        if k > 0 {
                            let dt = sw_t[k] - t_prev;
                            for (v, term) in state.iter_mut().zip(&self.terms) {
                                *v *= (-term.mu * dt).exp();
                            }
                        }
                        for v in state.iter_mut() {
                            *v += sw_ds[k];
                        }
                        steady += sw_ds[k];
                        t_prev = sw_t[k];
                        k += 1;
                    }
                    w.clear();
                    if k > 0 {
                        let tau = t - t_prev;
                        let n = (table.partition_point(|&th| th > tau) + 1).min(modes);
                        self.note_bound(n, tau, variation, tol_eff);
                        w.extend(
                            self.terms[..n]
                                .iter()
                                .zip(&state)
                                .map(|(term, v)| v * (-term.mu * tau).exp()),
                        );
                    }
                    visit(self, i, steady, &w);
                }
            }
            Schedule::Sine(sine) => {
                let s0 = sine.scale(0.0);
                // Quasi-static part: |c_n X_n|·|s'|/μ_n ≤ (B/λ_n³)·S'/(k̂λ_n²), summed
                // over n > N below a quarter of the tolerance.
                let qs = |model: &Self, n: usize| {
                    let (b, _) = model.tail.at(n);
                    let lam = n as f64 * PI / model.tail.len;
                    b * sine.max_rate() / (model.design.diffusivity * lam * lam)
                };
                let mut n_qs = MIN_MODES;
                while n_qs < self.options.max_modes && qs(self, n_qs) > 0.25 * tol {
                    n_qs = (n_qs * 2).min(self.options.max_modes);
                }
                self.extend_to(n_qs);
                let tol_eff = 0.25 * tol / s0.abs().max(1e-300);
                let shortest = times
                    .iter()
                    .copied()
                    .filter(|&t| t > 0.0)
                    .fold(f64::INFINITY, f64::min);
                if shortest.is_finite() && s0 != 0.0 {
                    self.ensure_for(shortest, tol_eff);
                }
                let table = self.thresholds_for(tol_eff);
                let modes = self.terms.len();
                let (om, a1, a2) = (sine.omega, sine.a1, sine.a2);
                for &i in &order {
                    let t = times[i];
                    w.clear();
                    if t > 0.0 {
                        let n_tr = if s0 == 0.0 {
                            0
                        } else {
                            (table.partition_point(|&th| th > t) + 1).min(modes)
                        };
                        let n = n_tr.max(n_qs.min(modes));
                        w.extend(self.terms[..n].iter().map(|term| {
                            let mu = term.mu;
                            let e = (-mu * t).exp();
                            let cos_int = |nu: f64| {
                                (mu * (nu * t).cos() + nu * (nu * t).sin() - mu * e)
                                    / (mu * mu + nu * nu)
                            };
                            let sin_int = |nu: f64| {
                                (mu * (nu * t).sin() - nu * (nu * t).cos() + nu * e)
                                    / (mu * mu + nu * nu)
                            };
                            s0 * e + a1 * om * cos_int(om) - 2.0 * a2 * om * sin_int(2.0 * om)
                        }));
                        visit(self, i, sine.scale(t), &w);
                    } else {
                        visit(self, i, 0.0, &w);
                    }
                }
            }
        }
        Ok(())
    }

    /// Records where the series, cut at n terms (by `max_modes`), leaves a tail above
    /// `tol` at delay τ; `factor` scales the bound to the output (e.g. the number of
    /// superposed steps).
    fn note_bound(&self, n: usize, tau: f64, factor: f64, tol: f64) {
        let (b, rate) = self.tail.at(n);
        let bound = b * (-rate * tau).exp();
        if bound > tol {
            let excess = factor * bound;
            let cell = &self.truncation_excess;
            cell.set(cell.get().max(excess));
        }
    }

    fn reduced(&self, steady_weight: f64, w: &[f64]) -> Reduced {
        let mut out = Reduced {
            mean: steady_weight * self.steady_mean,
            centre: steady_weight * self.steady_centre,
            segments: self.steady_segments.map(|s| steady_weight * s),
        };
        for (term, &wi) in self.terms.iter().zip(w) {
            out.mean += wi * term.beam_mean;
            out.centre += wi * term.centre;
            for (o, s) in out.segments.iter_mut().zip(term.segments) {
                *o += wi * s;
            }
        }
        out
    }

    /// Rise on the half domain at position p (0 ≤ p ≤ Lb + a, p from the left anchor)
    /// for the given weights.
    fn half_field(&self, steady_weight: f64, w: &[f64], p: f64) -> f64 {
        let lb = self.geom.lb;
        if p <= lb {
            let mut u = steady_weight * self.steady.beam_rise(p);
            for (term, &wi) in self.terms.iter().zip(w) {
                u += wi * term.coef * term.mode.beam_value(p);
            }
            u
        } else {
            let y = p - lb - self.geom.a;
            let mut u = steady_weight * self.steady.shuttle_rise(y);
            for (term, &wi) in self.terms.iter().zip(w) {
                u += wi * term.coef * term.mode.shuttle_value(y);
            }
            u
        }
    }

    /// The heating step's series at position x (0 ≤ x ≤ 2Lb + Ls) and delay τ ≥ 0,
    /// truncated to its first `terms` modes: `ŵ(x) + Σ_{n ≤ terms} c_n X_n(x) e^{−μ_n τ}`
    /// \[K\]. At τ = 0 it must tend to the initial rise, 0, as `terms` grows.
    pub fn step_series(&mut self, x: f64, tau: f64, terms: usize) -> f64 {
        self.extend_to(terms);
        let total = self.design.total_length;
        let half = self.geom.lb + self.geom.a;
        let p = if x <= half {
            x.max(0.0)
        } else {
            (total - x).max(0.0)
        };
        let w: Vec<f64> = self.terms[..terms.min(self.terms.len())]
            .iter()
            .map(|t| (-t.mu * tau).exp())
            .collect();
        self.half_field(1.0, &w, p)
    }

    /// Beam-mean rise of the heating step at delay τ \[K\] (no cooling).
    pub fn heating_beam_mean(&mut self, tau: f64) -> f64 {
        if tau <= 0.0 {
            return 0.0;
        }
        let n = self.terms_for(tau);
        self.note_bound(n, tau, 1.0, 0.5 * self.options.tolerance);
        self.steady_mean
            + self.terms[..n]
                .iter()
                .map(|t| t.beam_mean * (-t.mu * tau).exp())
                .sum::<f64>()
    }

    /// Thermal samples at the given times \[s\] from the start of the drive, for the
    /// design's own drive (`drive.waveform`; by default heating for
    /// `drive.heating_time`, then cooling).
    pub fn samples(&mut self, times: &[f64]) -> Result<Vec<ThermalSample>, AnalyticError> {
        let schedule = self.design.params.drive.schedule();
        self.samples_with(&schedule, times)
    }

    /// Thermal samples at the given times \[s\] for any heating schedule (relative to
    /// the design's heating at `drive.voltage`).
    pub fn samples_with(
        &mut self,
        schedule: &Schedule,
        times: &[f64],
    ) -> Result<Vec<ThermalSample>, AnalyticError> {
        let mut out = vec![None; times.len()];
        let mut nodes: Option<NodeTable> = None;
        let mut field = Vec::new();
        self.stream_weights(schedule, times, |model, i, sw, w| {
            let table = nodes.get_or_insert_with(|| NodeTable::new(model));
            table.ensure(model, w.len());
            let red = model.reduced(sw, w);
            let max_rise = table.max_rise(model, sw, w, &mut field);
            let t = times[i];
            out[i] = Some(ThermalSample {
                time: t,
                phase: schedule.phase(t),
                beam_mean_rise: red.mean,
                shuttle_mid_rise: red.centre,
                max_rise,
                segment_rise: red.segments,
            });
        })?;
        Ok(out
            .into_iter()
            .map(|s| s.expect("every time visited"))
            .collect())
    }

    /// The rise along the whole actuator at time t \[s\] of the design's drive, at
    /// `points` equally spaced positions from anchor to anchor.
    pub fn profile(&mut self, t: f64, points: usize) -> Result<Profile, AnalyticError> {
        let schedule = self.design.params.drive.schedule();
        let total = self.design.total_length;
        let half = self.geom.lb + self.geom.a;
        let x_m = etact_actuator::uniform_times(total, points.max(2));
        let mut rise_k = Vec::new();
        self.stream_weights(&schedule, &[t], |model, _, sw, w| {
            rise_k = x_m
                .iter()
                .map(|&x| {
                    let p = if x <= half { x } else { total - x };
                    model.half_field(sw, w, p)
                })
                .collect();
        })?;
        Ok(Profile {
            time_s: t,
            x_m,
            rise_k,
        })
    }

    /// Periodic steady state of a pulse train at `drive.voltage` with the given period T
    /// \[s\] and duty D ∈ (0, 1], directly (a geometric series per mode): the state at
    /// the end of the on-time (peak) and at the end of the period (residual).
    ///
    /// ```text
    /// peak:     weight_n = e^{−μDT}·(1 − e^{−μ(1−D)T})/(1 − e^{−μT}),  steady weight 1
    /// residual: weight_n = −e^{−μ(1−D)T}·(1 − e^{−μDT})/(1 − e^{−μT}), steady weight 0
    /// ```
    pub fn periodic(&mut self, period: f64, duty: f64) -> Result<PeriodicState, AnalyticError> {
        if !(period.is_finite() && period > 0.0) {
            return Err(AnalyticError::InvalidOption {
                field: "period",
                value: period,
                range: "(0, ∞) s",
            });
        }
        if !(duty.is_finite() && duty > 0.0 && duty <= 1.0) {
            return Err(AnalyticError::InvalidOption {
                field: "duty",
                value: duty,
                range: "(0, 1]",
            });
        }
        let (on, off) = (duty * period, (1.0 - duty) * period);
        // Both weights are at most twice the step's factor at delay `on` or `off` once
        // μT > ln 2, which holds beyond the first few modes; a quarter of the
        // tolerance per series covers the factor 2.
        let tol = 0.25 * self.options.tolerance;
        let shortest = if off > 0.0 { on.min(off) } else { on };
        self.ensure_for(shortest, tol);
        let table = self.thresholds_for(tol);
        let n = (table.partition_point(|&th| th > shortest) + 1).min(self.terms.len());
        let peak_w: Vec<f64> = self.terms[..n]
            .iter()
            .map(|t| (-t.mu * on).exp() * (-t.mu * off).exp_m1() / (-t.mu * period).exp_m1())
            .collect();
        let residual_w: Vec<f64> = self.terms[..n]
            .iter()
            .map(|t| -(-t.mu * off).exp() * (-t.mu * on).exp_m1() / (-t.mu * period).exp_m1())
            .collect();
        let mut nodes = NodeTable::new(self);
        nodes.ensure(self, n);
        let mut field = Vec::new();
        let mut make = |sw: f64, w: &[f64], time: f64, phase: Phase| {
            let red = self.reduced(sw, w);
            ThermalSample {
                time,
                phase,
                beam_mean_rise: red.mean,
                shuttle_mid_rise: red.centre,
                max_rise: nodes.max_rise(self, sw, w, &mut field),
                segment_rise: red.segments,
            }
        };
        let peak = make(1.0, &peak_w, on, Phase::Heating);
        let residual = if off > 0.0 {
            make(0.0, &residual_w, period, Phase::Cooling)
        } else {
            peak
        };
        Ok(PeriodicState { peak, residual })
    }

    /// Largest steady rise anywhere along the actuator \[K\].
    pub fn steady_max_rise(&self) -> f64 {
        let nodes = NodeTable::new(self);
        let mut field = Vec::new();
        nodes.max_rise(self, 1.0, &[], &mut field)
    }

    /// Rise time of the beam-mean rise on heating, 10 % to 90 % of its steady value \[s\].
    pub fn rise_time(&mut self) -> f64 {
        self.heating_crossing(0.9) - self.heating_crossing(0.1)
    }

    /// Time at which the heating beam-mean rise reaches `fraction` of its steady value.
    /// The response is monotone (its time derivative solves the same heat equation with
    /// a non-negative initial value), so the crossing is unique.
    pub fn heating_crossing(&mut self, fraction: f64) -> f64 {
        let target = fraction * self.steady_mean;
        let tau1 = 1.0 / self.terms[0].mu;
        let mut hi = tau1;
        while self.heating_beam_mean(hi) < target {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        // Bisection on a log scale until the bracket is tight, then on a linear scale.
        for _ in 0..200 {
            let mid = if lo == 0.0 {
                0.25 * hi
            } else if hi > 2.0 * lo {
                (lo * hi).sqrt()
            } else {
                0.5 * (lo + hi)
            };
            if self.heating_beam_mean(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        0.5 * (lo + hi)
    }

    /// The design summary: steady state, excited eigenvalues and time constants, rise
    /// time, mechanics.
    pub fn summary(&mut self, modes: usize) -> Summary {
        let steady_max = self.steady_max_rise();
        let eigenvalues = self.eigenvalues(modes);
        let time_constants = self.time_constants(modes);
        let rise_time = self.rise_time();
        let d = &self.design;
        Summary {
            resistance_ohm: d.resistance,
            power_w: d.power,
            area_ratio_h: d.area_ratio,
            beam_length_m: d.beam_length,
            loss_coefficient_w_per_m3k: d.loss_coefficient,
            shape_factor: d.shape_factor,
            steady: SteadySummary {
                beam_mean_rise_k: self.steady_mean,
                shuttle_mid_rise_k: self.steady_centre,
                max_rise_k: steady_max,
            },
            eigenvalues_per_m: eigenvalues,
            time_constants_s: time_constants,
            rise_time_s: rise_time,
            displacement_m: self.mechanics.displacement(&self.steady_segments),
            blocked_force_n: self.mechanics.blocked_force(&self.steady_segments),
            force_n: self.mechanics.force(&self.steady_segments),
            stiffness_n_per_m: self.mechanics.stiffness,
        }
    }

    /// Mean steady rise of each beam segment \[K\].
    pub fn steady_segment_rise(&self) -> [f64; MAX_SEGMENTS] {
        self.steady_segments
    }
}

/// Eigenfunction values at a fixed grid of the half domain, used to locate the maximum
/// rise quickly: the field at the nodes is a matrix–vector product, refined by a
/// parabola through the best node and its neighbours on the same segment, evaluated
/// exactly at the vertex.
struct NodeTable {
    /// Node positions from the left anchor on the half domain.
    pos: Vec<f64>,
    /// Index of the interface node.
    interface: usize,
    steady: Vec<f64>,
    /// values[n * nodes + j] = c_n X_n(pos_j).
    values: Vec<f64>,
    modes: usize,
}

impl NodeTable {
    fn new(model: &AnalyticModel) -> Self {
        let lb = model.geom.lb;
        let a = model.geom.a;
        let mut pos: Vec<f64> = (0..=BEAM_NODES)
            .map(|j| lb * j as f64 / BEAM_NODES as f64)
            .collect();
        let interface = BEAM_NODES;
        pos.extend((1..=SHUTTLE_NODES).map(|j| lb + a * j as f64 / SHUTTLE_NODES as f64));
        let steady = pos.iter().map(|&p| model.steady.rise(p)).collect();
        Self {
            pos,
            interface,
            steady,
            values: Vec::new(),
            modes: 0,
        }
    }

    /// Extends the table to the first `n` modes (only those any weight vector uses, not
    /// every mode computed so far).
    fn ensure(&mut self, model: &AnalyticModel, n: usize) {
        let n = n.min(model.terms.len());
        if n <= self.modes {
            return;
        }
        let (lb, a) = (model.geom.lb, model.geom.a);
        let nodes = self.pos.len();
        self.values.reserve((n - self.modes) * nodes);
        for term in &model.terms[self.modes..n] {
            self.values.extend(self.pos.iter().map(|&p| {
                let x = if p <= lb {
                    term.mode.beam_value(p)
                } else {
                    term.mode.shuttle_value(p - lb - a)
                };
                term.coef * x
            }));
        }
        self.modes = n;
    }

    fn max_rise(&self, model: &AnalyticModel, sw: f64, w: &[f64], field: &mut Vec<f64>) -> f64 {
        let nodes = self.pos.len();
        field.clear();
        field.extend(self.steady.iter().map(|s| sw * s));
        let used = w.len().min(self.modes);
        for (n, &wn) in w[..used].iter().enumerate() {
            let row = &self.values[n * nodes..(n + 1) * nodes];
            for (f, v) in field.iter_mut().zip(row) {
                *f += wn * v;
            }
        }
        if w.len() > used {
            // Weights beyond the table (never the case after `samples` extended it).
            for (f, &p) in field.iter_mut().zip(&self.pos) {
                *f = model.half_field(sw, w, p);
            }
        }
        let (jbest, &best) = field
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .expect("node table is not empty");
        let mut result = best;
        // Parabolic refinement on each side of the best node within its segment.
        let last = nodes - 1;
        let mut try_vertex = |j0: usize, j1: usize, j2: usize| {
            let (x0, x1, x2) = (self.pos[j0], self.pos[j1], self.pos[j2]);
            let (f0, f1, f2) = (field[j0], field[j1], field[j2]);
            let d01 = (f1 - f0) / (x1 - x0);
            let d12 = (f2 - f1) / (x2 - x1);
            let curv = (d12 - d01) / (x2 - x0);
            if curv < 0.0 {
                let xv = 0.5 * (x0 + x1) - d01 / (2.0 * curv);
                let xv = xv.clamp(x0, x2);
                let u = model.half_field(sw, w, xv);
                if u > result {
                    result = u;
                }
            }
        };
        let seg_lo = if jbest <= self.interface {
            0
        } else {
            self.interface
        };
        let seg_hi = if jbest < self.interface {
            self.interface
        } else {
            last
        };
        if jbest > seg_lo && jbest < seg_hi {
            try_vertex(jbest - 1, jbest, jbest + 1);
        } else if jbest == self.interface {
            try_vertex(jbest - 2, jbest - 1, jbest);
            try_vertex(jbest, jbest + 1, jbest + 2);
        }
        // At the shuttle centre (the last node) the field is stationary by symmetry, so
        // the node value is the local maximum itself.
        result
    }
}
