//! The closed form's small-signal transfer: each mode of the heating step filtered.
//!
//! The step response is S(x,t) = ŵ(x) + Σ c_n X_n(x) e^{−μ_n t}; the response to the
//! heating scale s(t) = e^{jωt} is ∫ s'(τ) S(t − τ) dτ = e^{jωt}·[ŵ + Σ c_n X_n·w_n] with
//! w_n = jω/(μ_n + jω): the steady weight 1 and modal weights w_n, split into the real
//! weights ω²/(μ_n² + ω²) (with the steady shape) and the imaginary ωμ_n/(μ_n² + ω²).
//! Since |w_n| ≤ ω/μ_n, the tail beyond N modes is the quasi-static tail of a sinusoid of
//! rate ω, Σ_{n>N} |c_n X_n|·ω/μ_n, cut where its bound is below a quarter of the
//! tolerance.

use etact_actuator::{Complex, MAX_SEGMENTS, ThermalTransfer};

use crate::error::AnalyticError;
use crate::model::AnalyticModel;
use crate::options::MIN_MODES;

/// Points of the scan for the location of the largest steady rise.
const MAX_SCAN: usize = 2001;

impl AnalyticModel {
    /// The transfer per unit of heating scale at each of `frequencies` \[Hz\] (finite,
    /// ≥ 0; see the module notes).
    pub fn transfer_at(&self, frequencies: &[f64]) -> Result<Vec<ThermalTransfer>, AnalyticError> {
        for &f in frequencies {
            if !(f.is_finite() && f >= 0.0) {
                return Err(AnalyticError::InvalidFrequency { frequency: f });
            }
        }
        let tol = self.tolerance();
        // The modes each frequency needs (the tail bound grows with ω).
        let modes = |f: f64| {
            let om = 2.0 * std::f64::consts::PI * f;
            let mut n = MIN_MODES;
            while n < self.options.max_modes
                && self.tail.quasi_static(n, om, self.design.diffusivity) > 0.25 * tol
            {
                n = (n * 2).min(self.options.max_modes);
            }
            n
        };
        let top = frequencies.iter().copied().fold(0.0f64, f64::max);
        let table = self.modes_to(modes(top));
        let x_max = *self
            .steady_max_x
            .get_or_init(|| self.steady_max_position(&table));
        let (steady_max, at_max) = self.values_at(&table, x_max);
        let dot = |w: &[f64]| w.iter().zip(&at_max).map(|(a, b)| a * b).sum::<f64>();
        let mut re = Vec::with_capacity(table.terms.len());
        let mut im = Vec::with_capacity(table.terms.len());
        Ok(frequencies
            .iter()
            .map(|&f| {
                let om = 2.0 * std::f64::consts::PI * f;
                re.clear();
                im.clear();
                for term in table.terms.iter().take(modes(f)) {
                    let mu = term.mu;
                    // ω²/(μ² + ω²) and ωμ/(μ² + ω²), without overflow.
                    let r = if om == 0.0 { 0.0 } else { mu / om };
                    let d = 1.0 + r * r;
                    if om == 0.0 {
                        re.push(0.0);
                        im.push(0.0);
                    } else {
                        re.push(1.0 / d);
                        im.push(r / d);
                    }
                }
                let a = self.reduced(&table, 1.0, &re);
                let b = self.reduced(&table, 0.0, &im);
                let c = |x: f64, y: f64| Complex::new(x, y);
                let mut segment_rise = [Complex::default(); MAX_SEGMENTS];
                for (s, (x, y)) in segment_rise
                    .iter_mut()
                    .zip(a.segments.iter().zip(&b.segments))
                {
                    *s = c(*x, *y);
                }
                ThermalTransfer {
                    frequency_hz: f,
                    beam_mean_rise: c(a.mean, b.mean),
                    shuttle_mid_rise: c(a.centre, b.centre),
                    max_rise: c(steady_max + dot(&re), dot(&im)),
                    segment_rise,
                    resistance: Complex::default(),
                }
            })
            .collect())
    }

    /// Where the steady rise is largest, by a scan of the actuator.
    fn steady_max_position(&self, table: &crate::table::ModeTable) -> f64 {
        let total = self.design.total_length;
        let mut best = (f64::NEG_INFINITY, 0.0);
        for i in 0..MAX_SCAN {
            let x = total * i as f64 / (MAX_SCAN - 1) as f64;
            let u = self.rise_at(table, 1.0, &[], x);
            if u > best.0 {
                best = (u, x);
            }
        }
        best.1
    }
}
