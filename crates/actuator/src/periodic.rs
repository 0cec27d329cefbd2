//! Periodic operation: the per-cycle table of a pulse train and the highest pulse
//! frequency at which the actuator still returns close enough to rest.

use serde::Serialize;

use crate::mechanics::Mechanics;
use crate::response::ThermalSample;

/// Peak and residual of one cycle (or of the periodic steady state).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CycleRow {
    /// Beam-mean rise at the end of the on-time \[K\].
    #[serde(rename = "peak_beam_mean_rise_K")]
    pub peak_beam_mean_rise_k: f64,
    /// Beam-mean rise at the end of the period \[K\].
    #[serde(rename = "residual_beam_mean_rise_K")]
    pub residual_beam_mean_rise_k: f64,
    /// Shuttle displacement at the end of the on-time \[m\].
    pub peak_displacement_m: f64,
    /// Shuttle displacement at the end of the period \[m\].
    pub residual_displacement_m: f64,
}

impl CycleRow {
    /// The row of a peak and a residual sample.
    pub fn new(peak: &ThermalSample, residual: &ThermalSample, mech: &Mechanics) -> Self {
        Self {
            peak_beam_mean_rise_k: peak.beam_mean_rise,
            residual_beam_mean_rise_k: residual.beam_mean_rise,
            peak_displacement_m: mech.displacement(&peak.segment_rise),
            residual_displacement_m: mech.displacement(&residual.segment_rise),
        }
    }
}

/// Sample times of `cycles` pulse periods: the end of the on-time and the end of the
/// period of each, in order.
pub fn cycle_times(period: f64, duty: f64, cycles: usize) -> Vec<f64> {
    (0..cycles)
        .flat_map(|j| {
            // The same expressions as the switching times of `Schedule::pulse_train`.
            let t0 = j as f64 * period;
            [t0 + duty * period, (j + 1) as f64 * period]
        })
        .collect()
}

/// Highest pulse frequency \[Hz\] at which `residual_fraction(period)` (the periodic
/// residual displacement over the stroke) stays at or below `target`, by bisection on
/// log f. The fraction rises monotonically from 0 (slow pulses cool fully) towards the
/// duty (fast pulses average the heating), so it must be given `target` < that limit.
/// `time_scale` \[s\] (e.g. the first time constant) sets the initial bracket. Returns
/// `None` when no frequency up to 1e12·(1/time_scale) exceeds the target.
pub fn max_frequency<E>(
    time_scale: f64,
    target: f64,
    mut residual_fraction: impl FnMut(f64) -> Result<f64, E>,
) -> Result<Option<f64>, E> {
    let mut f_lo = 1e-3 / time_scale;
    while residual_fraction(1.0 / f_lo)? > target {
        f_lo *= 1e-3;
        if f_lo < 1e-30 / time_scale {
            return Ok(Some(0.0));
        }
    }
    let mut f_hi = 1.0 / time_scale;
    while residual_fraction(1.0 / f_hi)? <= target {
        f_hi *= 10.0;
        if f_hi > 1e12 / time_scale {
            return Ok(None);
        }
    }
    for _ in 0..200 {
        let mid = (f_lo * f_hi).sqrt();
        if residual_fraction(1.0 / mid)? <= target {
            f_lo = mid;
        } else {
            f_hi = mid;
        }
        if f_hi / f_lo - 1.0 < 1e-12 {
            break;
        }
    }
    Ok(Some(f_lo))
}
