//! The closed-form transient solution: steady state plus the Fourier series of the
//! excited modes, for a heating step and the cooling that follows it. The modes are those
//! of the paper's half problem (V and Z with one substrate loss: the symmetric modes of
//! eq. (19), the fast path) or of the whole chain ([`crate::spectrum`]: any chain, and V
//! and Z on request through [`SeriesRoute::Chain`]).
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
//! every x and `λ_n > (n−1)π/(Lb + a)` on the half problem; on a chain the bound of
//! [`crate::tail`]'s `ChainTail` (the same form, with the area jumps and the losses).

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, PoisonError, RwLock};

use etact_actuator::{Design, MAX_SEGMENTS, Mechanics, Phase, Schedule, ThermalSample};

use crate::error::AnalyticError;
use crate::modes::{Mode, ModeGeometry};
use crate::options::{AnalyticOptions, MIN_MODES, SeriesRoute};
use crate::spectrum::ChainData;
use crate::steady::SteadyState;
use crate::table::{ModeTable, NodeTable, Term};
use crate::tail::{ChainTail, Tail, TailBound};

/// How the model solves the eigenproblem.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Route {
    /// The paper's half problem (beam, half shuttle) with its factored eq. (19): the
    /// fast path of V and Z with one substrate loss.
    Half,
    /// The whole chain, segment by segment (any chain; V and Z on request).
    Chain(Box<ChainData>),
}

/// The closed-form model of one design. Evaluation takes `&self`; the modes computed
/// so far are kept in a table shared between threads (extended under a lock, read
/// without one), so one model can serve the threads of a sweep.
#[derive(Debug)]
pub struct AnalyticModel {
    pub(crate) design: Design,
    pub(crate) mechanics: Mechanics,
    pub(crate) steady: SteadyState,
    pub(crate) geom: ModeGeometry,
    pub(crate) route: Route,
    pub(crate) options: AnalyticOptions,
    /// The tolerance the series meet \[K\]: the options' for a design whose steady rise
    /// is 1 K or more, scaled with the rise below (see [`AnalyticModel::tolerance`]).
    tolerance: f64,
    pub(crate) tail: Tail,
    table: RwLock<Arc<ModeTable>>,
    pub(crate) steady_segments: [f64; MAX_SEGMENTS],
    pub(crate) steady_mean: f64,
    pub(crate) steady_centre: f64,
    pub(crate) steady_max: f64,
    /// Largest tail bound of any output so far where `max_modes` capped the series,
    /// as the bits of an f64 [K].
    truncation_excess: AtomicU64,
    /// Where the steady rise is largest \[m\] (the frequency response's point of the
    /// maximum), found once.
    pub(crate) steady_max_x: std::sync::OnceLock<f64>,
}

impl Clone for AnalyticModel {
    fn clone(&self) -> Self {
        Self {
            design: self.design.clone(),
            mechanics: self.mechanics.clone(),
            steady: self.steady.clone(),
            geom: self.geom,
            route: self.route.clone(),
            options: self.options,
            tolerance: self.tolerance,
            tail: self.tail.clone(),
            table: RwLock::new(self.current_table()),
            steady_segments: self.steady_segments,
            steady_mean: self.steady_mean,
            steady_centre: self.steady_centre,
            steady_max: self.steady_max,
            truncation_excess: AtomicU64::new(self.truncation_excess.load(Ordering::Relaxed)),
            steady_max_x: self.steady_max_x.clone(),
        }
    }
}

/// Output of a step response at one delay: rises of the reduced quantities.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Reduced {
    pub(crate) mean: f64,
    pub(crate) centre: f64,
    pub(crate) segments: [f64; MAX_SEGMENTS],
}

impl AnalyticModel {
    /// Builds the model with default options.
    pub fn new(design: &Design) -> Result<Self, AnalyticError> {
        Self::with_options(design, AnalyticOptions::default())
    }

    /// Builds the model.
    pub fn with_options(design: &Design, options: AnalyticOptions) -> Result<Self, AnalyticError> {
        options.validate()?;
        if design.params.material.temperature_dependence.is_some() {
            return Err(AnalyticError::TemperatureDependent);
        }
        let (route, steady, tail) =
            if options.route == SeriesRoute::Auto && design.is_paper_three_segment() {
                (
                    Route::Half,
                    SteadyState::half(design),
                    Tail::Half(TailBound::new(design)),
                )
            } else {
                let data = ChainData::new(design);
                let tail = Tail::Chain(ChainTail::new(&data));
                (
                    Route::Chain(Box::new(data)),
                    SteadyState::chain(design),
                    tail,
                )
            };
        let geom = ModeGeometry {
            lb: design.beam_length,
            a: 0.5 * design.shuttle_length,
            h: design.area_ratio,
        };
        let mut steady_segments = [0.0; MAX_SEGMENTS];
        for (i, seg) in design.segments.iter().enumerate() {
            steady_segments[i] = steady.beam_interval_mean(seg.start, seg.end);
        }
        let steady_mean = steady.beam_mean_rise();
        let tolerance = options.tolerance * scaled_tolerance_factor(steady_mean);
        let mut model = Self {
            mechanics: Mechanics::closed_form(design),
            steady_mean,
            steady_centre: steady.shuttle_mid_rise(),
            steady_max: 0.0,
            steady,
            geom,
            route,
            options,
            tolerance,
            tail,
            table: RwLock::new(Arc::new(ModeTable::default())),
            steady_segments,
            design: design.clone(),
            truncation_excess: AtomicU64::new(0.0f64.to_bits()),
            steady_max_x: std::sync::OnceLock::new(),
        };
        let table = model.modes_to(MIN_MODES);
        model.steady_max = NodeTable::new(&model).max_rise(&model, &table, 1.0, &[]);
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
    pub fn steady_state(&self) -> &SteadyState {
        &self.steady
    }

    /// The geometry of the paper's half problem (beam length, half shuttle, H) of the
    /// design, on which the fast path solves eq. (19).
    pub fn mode_geometry(&self) -> &ModeGeometry {
        &self.geom
    }

    /// Whether the model solves the paper's half problem (the fast path) rather than
    /// the whole chain.
    pub fn uses_half_problem(&self) -> bool {
        self.route == Route::Half
    }

    /// Options in force.
    pub fn options(&self) -> &AnalyticOptions {
        &self.options
    }

    /// The absolute tolerance the series meet \[K\]: the options' tolerance for a design
    /// whose steady beam-mean rise is at least [`TOLERANCE_REFERENCE_RISE_K`], and that
    /// tolerance times rise/(1 K) below, so that a 1e-6 V drive (a rise of 1e-11 K) is
    /// resolved to the same relative accuracy as a 1 K one (with the tolerance in
    /// kelvin, its whole series fell below 1e-6 K and its rise time was off by 0.8 %).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Largest tail bound \[K\] of any output computed so far where the series was cut at
    /// `max_modes` before reaching the tolerance; 0 when every output met the tolerance.
    pub fn truncation_excess(&self) -> f64 {
        f64::from_bits(self.truncation_excess.load(Ordering::Relaxed))
    }

    /// Number of modes computed so far.
    pub fn mode_count(&self) -> usize {
        self.current_table().terms.len()
    }

    /// Coefficients c_n of the heating step's series for the first `n` modes \[K\].
    pub fn coefficients(&self, n: usize) -> Vec<f64> {
        let t = self.modes_to(n);
        t.terms[..n.min(t.terms.len())]
            .iter()
            .map(|t| t.coef)
            .collect()
    }

    /// Decay rates μ_n = ε + k̂λ_n² \[1/s\] of the first `n` eigenvalues of the whole
    /// chain, both families (on a mirror-symmetric chain the even ones are the
    /// antisymmetric modes the Joule load does not excite), ascending: the chain's
    /// spectrum by its Prüfer angle, whatever route the series takes.
    pub fn chain_decay_rates(&self, n: usize) -> Vec<f64> {
        let data = match &self.route {
            Route::Chain(c) => std::borrow::Cow::Borrowed(&**c),
            Route::Half => std::borrow::Cow::Owned(ChainData::new(&self.design)),
        };
        let mut prev = (0.0, 0.0);
        (1..=n)
            .map(|k| {
                prev = data.eigenvalue(k, prev);
                prev.1
            })
            .collect()
    }

    /// The first `n` excited modes (on the fast path the symmetric modes of eq. (19);
    /// on a chain, `beta` is X at the centre output and `norm` 1: unit weighted norm).
    pub fn modes(&self, n: usize) -> Vec<Mode> {
        let t = self.modes_to(n);
        t.terms[..n.min(t.terms.len())]
            .iter()
            .map(|t| t.mode)
            .collect()
    }

    pub(crate) fn current_table(&self) -> Arc<ModeTable> {
        Arc::clone(&self.table.read().unwrap_or_else(PoisonError::into_inner))
    }

    /// The table with at least the first `n` modes (capped at `max_modes`).
    pub(crate) fn modes_to(&self, n: usize) -> Arc<ModeTable> {
        let n = n.min(self.options.max_modes.max(MIN_MODES));
        {
            let table = self.table.read().unwrap_or_else(PoisonError::into_inner);
            if table.terms.len() >= n {
                return Arc::clone(&table);
            }
        }
        let mut guard = self.table.write().unwrap_or_else(PoisonError::into_inner);
        if guard.terms.len() < n {
            // Copies the table only if an evaluation still holds the old one.
            self.extend(Arc::make_mut(&mut guard), n);
        }
        Arc::clone(&guard)
    }

    fn extend(&self, table: &mut ModeTable, n: usize) {
        if let Route::Chain(c) = &self.route {
            self.extend_chain(c, table, n);
            return;
        }
        let d = &self.design;
        let k = d.conductivity();
        let qb_k = d.q_beam / k;
        let qs_k = d.q_shuttle / k;
        let h = d.area_ratio;
        let r2 = d.r * d.r;
        let lb = d.beam_length;
        let a = self.geom.a;
        table.terms.reserve(n - table.terms.len());
        while table.terms.len() < n {
            let idx = table.terms.len() + 1;
            let mode = Mode::symmetric(&self.geom, idx);
            let lam = mode.lambda;
            let source =
                2.0 * qb_k * mode.beam_integral(0.0, lb) + h * qs_k * mode.shuttle_integral(a);
            let coef = -source / ((lam * lam + r2) * mode.norm);
            let mut segments = [0.0; MAX_SEGMENTS];
            for (i, seg) in d.segments.iter().enumerate() {
                segments[i] = coef * mode.beam_integral(seg.start, seg.end) / seg.length();
            }
            table.terms.push(Term {
                mode,
                mu: d.loss_rate + d.diffusivity * lam * lam,
                coef,
                beam_mean: coef * mode.beam_integral(0.0, lb) / lb,
                centre: coef * mode.beta,
                shuttle_mean: coef * mode.shuttle_integral(a) / (2.0 * a),
                segments,
            });
            table
                .thresholds
                .push(self.tail.threshold(idx, 0.5 * self.tolerance));
        }
    }

    /// The chain's modes: eigenvalue by the Prüfer angle of the whole chain, the
    /// eigenfunction as the null vector of the joint conditions (unit weighted norm), the
    /// coefficient c_n = −Σ_i (q_i/k)(A_i/A_0)∫_i X_n / (μ_n/k̂) (one loss: λ_n² + r²).
    fn extend_chain(&self, c: &ChainData, table: &mut ModeTable, n: usize) {
        let d = &self.design;
        let stride = c.segments();
        table.terms.reserve(n - table.terms.len());
        while table.terms.len() < n {
            let idx = table.terms.len() + 1;
            let prev = table
                .terms
                .last()
                .map_or((0.0, 0.0), |t| (t.mode.lambda, t.mu));
            let (lam, mu) = c.eigenvalue(c.mode_index(idx), prev);
            let pieces = c.eigenfunction(mu);
            let source: f64 = (0..stride)
                .map(|i| c.q_k[i] * c.area[i] * pieces[i].integral())
                .sum();
            let (coef, mu) = if c.uniform {
                (
                    -source / (lam * lam + c.r2),
                    d.loss_rate + d.diffusivity * lam * lam,
                )
            } else {
                (-source / (mu / c.diffusivity), mu)
            };
            let mean_over = |a: f64, b: f64| {
                if b > a {
                    c.interval_integral(&pieces, a, b) / (b - a)
                } else {
                    c.value(&pieces, a)
                }
            };
            let mut segments = [0.0; MAX_SEGMENTS];
            for (o, &(a, b)) in segments.iter_mut().zip(&c.mech) {
                *o = coef * mean_over(a, b);
            }
            let beam: f64 = c.beam.iter().map(|&i| pieces[i].integral()).sum();
            let cs = c.centre_segment;
            let beta = c.value(&pieces, c.centre);
            table.terms.push(Term {
                mode: Mode {
                    lambda: lam,
                    beta,
                    norm: 1.0,
                },
                mu,
                coef,
                beam_mean: coef * beam / c.beam_length,
                centre: coef * beta,
                shuttle_mean: coef * pieces[cs].integral() / c.len[cs],
                segments,
            });
            table
                .pieces
                .extend(pieces.iter().map(|p| p.with(coef * p.a, coef * p.b)));
            table
                .thresholds
                .push(self.tail.threshold(idx, 0.5 * self.tolerance));
        }
    }

    /// The table extended (geometrically, capped at `max_modes`) until its tail at delay
    /// τ is below `tol`.
    pub(crate) fn modes_for(&self, tau: f64, tol: f64) -> Arc<ModeTable> {
        let table = self.current_table();
        let mut want = table.terms.len();
        // The table keeps the thresholds of its own tolerance (half the options').
        let own = tol == 0.5 * self.tolerance;
        let threshold = |n: usize| {
            if own && n >= 1 && n <= table.thresholds.len() {
                table.thresholds[n - 1]
            } else {
                self.tail.threshold(n, tol)
            }
        };
        while want < self.options.max_modes && threshold(want) > tau {
            want = (want * 2).min(self.options.max_modes);
        }
        if want <= table.terms.len() {
            return table;
        }
        self.modes_to(want)
    }

    /// About how many modes the evaluation of `schedule` carries through its switches
    /// and evaluates at each output, without computing them: for a piecewise drive,
    /// those whose tail bound at the shortest interval between switches exceeds the
    /// tolerance shared among the switches; for a sinusoid, those of its quasi-static
    /// part; capped at `max_modes`. For an up-front estimate of the run time.
    pub fn modes_needed(&self, schedule: &Schedule) -> usize {
        let tol = self.tolerance;
        let mut n = MIN_MODES;
        let max = self.options.max_modes;
        match schedule {
            Schedule::Piecewise(p) => {
                let mut prev = 0.0;
                let mut variation = 0.0;
                for &sc in &p.scale {
                    variation += (sc - prev).abs();
                    prev = sc;
                }
                let shortest = p
                    .times
                    .windows(2)
                    .map(|w| w[1] - w[0])
                    .chain(std::iter::once(
                        p.end - p.times.last().copied().unwrap_or(0.0),
                    ))
                    .filter(|&d| d > 0.0)
                    .fold(f64::INFINITY, f64::min);
                if !shortest.is_finite() {
                    return n;
                }
                let tol_eff = 0.5 * tol / variation.max(1.0);
                while n < max && self.tail.threshold(n, tol_eff) > shortest {
                    n = (n * 2).min(max);
                }
            }
            Schedule::Sine(sine) => {
                let d = self.design.diffusivity;
                while n < max && self.tail.quasi_static(n, sine.max_rate(), d) > 0.25 * tol {
                    n = (n * 2).min(max);
                }
            }
        }
        n
    }

    /// Thresholds of the computed modes of `table` for the tolerance `tol`.
    pub(crate) fn thresholds_for(&self, table: &ModeTable, tol: f64) -> Vec<f64> {
        (1..=table.terms.len())
            .map(|n| self.tail.threshold(n, tol))
            .collect()
    }

    /// Records where the series, cut at n terms (by `max_modes`), leaves a tail above
    /// `tol` at delay τ; `factor` scales the bound to the output (e.g. the number of
    /// superposed steps).
    pub(crate) fn note_bound(&self, n: usize, tau: f64, factor: f64, tol: f64) {
        let (b, rate) = self.tail.at(n);
        let bound = b * (-rate * tau).exp();
        if bound > tol {
            let excess = factor * bound;
            let _ =
                self.truncation_excess
                    .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |old| {
                        (excess > f64::from_bits(old)).then_some(excess.to_bits())
                    });
        }
    }

    pub(crate) fn reduced(&self, table: &ModeTable, steady_weight: f64, w: &[f64]) -> Reduced {
        let mut out = Reduced {
            mean: steady_weight * self.steady_mean,
            centre: steady_weight * self.steady_centre,
            segments: self.steady_segments.map(|s| steady_weight * s),
        };
        for (term, &wi) in table.terms.iter().zip(w) {
            out.mean += wi * term.beam_mean;
            out.centre += wi * term.centre;
            for (o, s) in out.segments.iter_mut().zip(term.segments) {
                *o += wi * s;
            }
        }
        out
    }

    /// The reduced sample for the steady weight `sw` and modal weights `w`.
    pub(crate) fn sample(
        &self,
        table: &ModeTable,
        nodes: &mut NodeTable,
        time: f64,
        phase: Phase,
        sw: f64,
        w: &[f64],
    ) -> ThermalSample {
        nodes.ensure(self, table, w.len());
        let red = self.reduced(table, sw, w);
        ThermalSample {
            time,
            phase,
            beam_mean_rise: red.mean,
            shuttle_mid_rise: red.centre,
            max_rise: nodes.max_rise(self, table, sw, w),
            segment_rise: red.segments,
            resistance_ohm: self.design.resistance,
        }
    }

    /// Rise on the half domain at position p (0 ≤ p ≤ Lb + a, p from the left anchor)
    /// for the given weights.
    pub(crate) fn half_field(
        &self,
        table: &ModeTable,
        steady_weight: f64,
        w: &[f64],
        p: f64,
    ) -> f64 {
        let lb = self.geom.lb;
        if p <= lb {
            let mut u = steady_weight * self.steady.beam_rise(p);
            for (term, &wi) in table.terms.iter().zip(w) {
                u += wi * term.coef * term.mode.beam_value(p);
            }
            u
        } else {
            let y = p - lb - self.geom.a;
            let mut u = steady_weight * self.steady.shuttle_rise(y);
            for (term, &wi) in table.terms.iter().zip(w) {
                u += wi * term.coef * term.mode.shuttle_value(y);
            }
            u
        }
    }

    /// The chain's rise at x along the whole current path for the given weights.
    fn chain_field(&self, c: &ChainData, table: &ModeTable, sw: f64, w: &[f64], x: f64) -> f64 {
        let (i, s) = c.locate(x);
        let stride = c.segments();
        let mut u = sw * self.steady.rise(x);
        for (t, &wi) in w.iter().enumerate() {
            u += wi * table.pieces[t * stride + i].value(s);
        }
        u
    }

    /// The rise at a node position of the [`NodeTable`]: on the half domain (the half
    /// problem) or along the whole chain.
    pub(crate) fn node_field(&self, table: &ModeTable, sw: f64, w: &[f64], p: f64) -> f64 {
        match &self.route {
            Route::Half => self.half_field(table, sw, w, p),
            Route::Chain(c) => self.chain_field(c, table, sw, w, p),
        }
    }

    /// The rise at x along the whole current path for the given weights.
    pub(crate) fn rise_at(&self, table: &ModeTable, sw: f64, w: &[f64], x: f64) -> f64 {
        match &self.route {
            Route::Half => self.half_field(table, sw, w, self.fold(x)),
            Route::Chain(c) => self.chain_field(c, table, sw, w, x),
        }
    }

    /// The steady rise ŵ(x) and each term's c_n·X_n(x) at x along the whole current path
    /// (so that the rise for any weights is ŵ·sw + Σ w_n·v_n without evaluating the modes
    /// again).
    pub(crate) fn values_at(&self, table: &ModeTable, x: f64) -> (f64, Vec<f64>) {
        match &self.route {
            Route::Half => {
                let p = self.fold(x);
                let lb = self.geom.lb;
                if p <= lb {
                    let v = table.terms.iter().map(|t| t.coef * t.mode.beam_value(p));
                    (self.steady.beam_rise(p), v.collect())
                } else {
                    let y = p - lb - self.geom.a;
                    let v = table.terms.iter().map(|t| t.coef * t.mode.shuttle_value(y));
                    (self.steady.shuttle_rise(y), v.collect())
                }
            }
            Route::Chain(c) => {
                let (i, s) = c.locate(x);
                let stride = c.segments();
                let v = (0..table.terms.len()).map(|t| table.pieces[t * stride + i].value(s));
                (self.steady.rise(x), v.collect())
            }
        }
    }

    /// Position on the half domain of x along the whole actuator (mirror symmetry).
    pub(crate) fn fold(&self, x: f64) -> f64 {
        let total = self.design.total_length;
        let half = self.geom.lb + self.geom.a;
        if x <= half {
            x.max(0.0)
        } else {
            (total - x).max(0.0)
        }
    }

    /// The heating step's series at position x (0 ≤ x ≤ 2Lb + Ls) and delay τ ≥ 0,
    /// truncated to its first `terms` modes: `ŵ(x) + Σ_{n ≤ terms} c_n X_n(x) e^{−μ_n τ}`
    /// \[K\]. At τ = 0 it must tend to the initial rise, 0, as `terms` grows.
    pub fn step_series(&self, x: f64, tau: f64, terms: usize) -> f64 {
        let table = self.modes_to(terms);
        let w: Vec<f64> = table.terms[..terms.min(table.terms.len())]
            .iter()
            .map(|t| (-t.mu * tau).exp())
            .collect();
        self.rise_at(&table, 1.0, &w, x)
    }

    /// Beam-mean rise of the heating step at delay τ \[K\] (no cooling).
    pub fn heating_beam_mean(&self, tau: f64) -> f64 {
        self.heating_beam_mean_and_rate(tau).0
    }

    /// Beam-mean rise of the heating step at delay τ \[K\] and its time derivative
    /// \[K/s\], from the same truncated series.
    fn heating_beam_mean_and_rate(&self, tau: f64) -> (f64, f64) {
        if tau <= 0.0 {
            return (0.0, f64::INFINITY);
        }
        let tol = 0.5 * self.tolerance;
        let table = self.modes_for(tau, tol);
        let n = table.count_for(tau);
        self.note_bound(n, tau, 1.0, tol);
        let (mut sum, mut rate) = (0.0, 0.0);
        for t in &table.terms[..n] {
            let e = t.beam_mean * (-t.mu * tau).exp();
            sum += e;
            rate -= t.mu * e;
        }
        (self.steady_mean + sum, rate)
    }

    /// Time at which the heating beam-mean rise reaches `fraction` of its steady value.
    /// The response is monotone (its time derivative solves the same heat equation with
    /// a non-negative initial value), so the crossing is unique. Newton's method on the
    /// series and its derivative, kept inside a bracket that shrinks at every step (a
    /// step that would leave it, or that the truncation's jumps of at most the
    /// tolerance make useless, is a bisection instead, on a log scale while the
    /// bracket spans more than a factor 2).
    pub fn heating_crossing(&self, fraction: f64) -> f64 {
        let target = fraction * self.steady_mean;
        let tau1 = 1.0 / self.current_table().terms[0].mu;
        let mut hi = tau1;
        while self.heating_beam_mean(hi) < target {
            hi *= 2.0;
        }
        let mut lo = 0.0;
        let mut x = 0.5 * hi;
        for _ in 0..200 {
            let (f, rate) = self.heating_beam_mean_and_rate(x);
            if f < target {
                lo = x;
            } else {
                hi = x;
            }
            let newton = x - (f - target) / rate;
            if rate > 0.0 && newton > lo && newton < hi {
                if (newton - x).abs() <= 1e-14 * x {
                    return newton;
                }
                x = newton;
            } else {
                x = if lo == 0.0 {
                    0.25 * hi
                } else if hi > 2.0 * lo {
                    (lo * hi).sqrt()
                } else {
                    0.5 * (lo + hi)
                };
            }
            if hi - lo <= 1e-12 * hi {
                break;
            }
        }
        0.5 * (lo + hi)
    }
}

/// The steady rise \[K\] at and above which the series tolerance is the options'
/// absolute one; below, it scales with the rise.
pub const TOLERANCE_REFERENCE_RISE_K: f64 = 1.0;

/// The factor on the options' tolerance for a design of steady beam-mean rise `rise`
/// \[K\]: min(1, rise/1 K), never below 1e-300 (a design without drive).
pub(crate) fn scaled_tolerance_factor(rise: f64) -> f64 {
    (rise.abs() / TOLERANCE_REFERENCE_RISE_K).clamp(1e-300, 1.0)
}
