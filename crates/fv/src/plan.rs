//! The heating schedule as both time integrations use it: checked once, with
//! consecutive intervals of equal heating merged (a pulse train of duty 1 is one
//! constant interval).

use etact_actuator::{Schedule, SineSchedule};

use crate::error::FvError;

/// A checked heating schedule s(t), relative to the design's heating at `drive.voltage`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Plan {
    /// `scale[k]` on `[starts[k], starts[k+1])`, the last held for ever; `starts[0] = 0`
    /// (a schedule that starts later gets an interval of zero heating first).
    Piecewise { starts: Vec<f64>, scale: Vec<f64> },
    /// `s(t) = a0 + a1·sin(ωt) + a2·cos(2ωt)` for all t ≥ 0.
    Sine(SineSchedule),
}

fn bad(index: usize, value: f64, why: &'static str) -> FvError {
    FvError::InvalidSchedule { index, value, why }
}

impl Plan {
    pub fn new(schedule: &Schedule) -> Result<Self, FvError> {
        match schedule {
            Schedule::Piecewise(p) => {
                if p.times.is_empty() {
                    return Err(bad(0, 0.0, "a piecewise schedule needs at least one time"));
                }
                if p.times.len() != p.scale.len() {
                    return Err(bad(
                        p.scale.len(),
                        p.times.len() as f64,
                        "a piecewise schedule needs one scale per switching time",
                    ));
                }
                let mut starts = Vec::with_capacity(p.times.len() + 1);
                let mut scale = Vec::with_capacity(p.times.len() + 1);
                let mut prev = f64::NEG_INFINITY;
                for (i, (&t, &s)) in p.times.iter().zip(&p.scale).enumerate() {
                    if !t.is_finite() || t < 0.0 {
                        return Err(bad(i, t, "switching times must be finite and ≥ 0 s"));
                    }
                    if t <= prev {
                        return Err(bad(i, t, "switching times must be strictly increasing"));
                    }
                    if !s.is_finite() {
                        return Err(bad(i, s, "heating scales must be finite"));
                    }
                    prev = t;
                    if i == 0 && t > 0.0 {
                        starts.push(0.0);
                        scale.push(0.0);
                    }
                    if scale.last() == Some(&s) {
                        continue;
                    }
                    starts.push(t);
                    scale.push(s);
                }
                Ok(Plan::Piecewise { starts, scale })
            }
            Schedule::Sine(s) => {
                for (i, v) in [s.a0, s.a1, s.a2].into_iter().enumerate() {
                    if !v.is_finite() {
                        return Err(bad(i, v, "sinusoid coefficients a0, a1, a2 must be finite"));
                    }
                }
                if !(s.omega.is_finite() && s.omega >= 0.0) {
                    return Err(bad(
                        3,
                        s.omega,
                        "the angular frequency must be finite and ≥ 0 rad/s",
                    ));
                }
                Ok(Plan::Sine(*s))
            }
        }
    }

    /// An upper bound on |s(t)|.
    pub fn max_scale(&self) -> f64 {
        match self {
            Plan::Piecewise { scale, .. } => scale.iter().fold(0.0_f64, |m, s| m.max(s.abs())),
            Plan::Sine(s) => s.a0.abs() + s.a1.abs() + s.a2.abs(),
        }
    }
}
