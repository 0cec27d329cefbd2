//! The solver: grid, both time integrations and the reduction to the shared outputs.

use std::sync::OnceLock;

use etact_actuator::{Design, Phase, Profile, ThermalSample};
use serde::Serialize;

use crate::cvode::{Integrator, Settings, SolverStats};
use crate::error::FvError;
use crate::exact::Modes;
use crate::grid::{Reduced, System};
use crate::options::FvOptions;

/// Finite-volume model of one design: the grid, the semi-discrete system
/// `C·θ' = −K·θ + s` and its two time integrations (CVODE, and exact by modes).
#[derive(Debug)]
pub struct FvSolver {
    options: FvOptions,
    sys: System,
    heating_time: f64,
    modes: OnceLock<Result<Modes, FvError>>,
}

/// The steady state of the semi-discrete system under the voltage, θ = K⁻¹·s.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyState {
    /// Reduced outputs; `time` is +∞ and `phase` heating.
    pub sample: ThermalSample,
    /// The field over the whole actuator.
    pub profile: Profile,
}

/// Power balance of the whole actuator at one time \[W\]:
/// `joule_power = storage_rate + anchor_flux + substrate_loss` (Σs = Σ C·θ' + G_L·θ_1 +
/// G_R·θ_N + Σ E·θ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyBudget {
    /// Time \[s\].
    pub time: f64,
    /// Joule power Σ s_i \[W\] (U²/R while heating, 0 after).
    pub joule_power: f64,
    /// Rate of change of the stored heat Σ C_i·θ'_i \[W\].
    pub storage_rate: f64,
    /// Heat flowing out through both anchors \[W\].
    pub anchor_flux: f64,
    /// Heat lost to the substrate Σ ε0·A_i·w_i·θ_i \[W\].
    pub substrate_loss: f64,
}

impl EnergyBudget {
    /// Joule power minus the three sinks \[W\]: zero up to round-off.
    pub fn residual(&self) -> f64 {
        self.joule_power - self.storage_rate - self.anchor_flux - self.substrate_loss
    }
}

impl FvSolver {
    /// Builds the grid and the semi-discrete system of `design`.
    pub fn new(design: &Design, options: &FvOptions) -> Result<Self, FvError> {
        options.validate()?;
        let sys = System::new(
            design,
            options.cells_per_beam,
            options.grading,
            options.symmetry,
        );
        Ok(Self {
            options: options.clone(),
            sys,
            heating_time: design.params.drive.heating_time,
            modes: OnceLock::new(),
        })
    }

    /// The options this solver was built with.
    pub fn options(&self) -> &FvOptions {
        &self.options
    }

    /// Number of unknowns of the integrated system (half the cells with `symmetry`).
    pub fn unknowns(&self) -> usize {
        self.sys.len()
    }

    /// Number of cells in the whole shuttle n_s (even, ≥ 2).
    pub fn shuttle_cells(&self) -> usize {
        self.sys.n_shuttle
    }

    /// Heating time t_h \[s\]: the voltage is on for 0 ≤ t ≤ t_h.
    pub fn heating_time(&self) -> f64 {
        self.heating_time
    }

    fn modes(&self) -> Result<&Modes, FvError> {
        self.modes
            .get_or_init(|| Modes::new(&self.sys, self.heating_time))
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Decay rates λ_n \[1/s\] of the semi-discrete system, ascending (the symmetric modes
    /// only, with `symmetry`).
    pub fn decay_rates(&self) -> Result<Vec<f64>, FvError> {
        Ok(self.modes()?.eigenvalues().to_vec())
    }

    fn sample(&self, t: f64, theta: &[f64]) -> ThermalSample {
        let Reduced {
            beam_mean,
            shuttle_mid,
            max,
            segment_rise,
        } = self.sys.reduce(theta);
        ThermalSample {
            time: t,
            phase: Phase::at(t, self.heating_time),
            beam_mean_rise: beam_mean,
            shuttle_mid_rise: shuttle_mid,
            max_rise: max,
            segment_rise,
        }
    }

    fn profile_of(&self, t: f64, theta: &[f64]) -> Profile {
        let (x_m, rise_k) = self.sys.full_profile(theta);
        Profile {
            time_s: t,
            x_m,
            rise_k,
        }
    }

    /// Integrates with CVODE and hands the field at each time to `visit`.
    fn run_cvode(
        &self,
        times: &[f64],
        mut visit: impl FnMut(f64, &[f64]),
    ) -> Result<SolverStats, FvError> {
        check_times(times)?;
        let o = &self.options;
        let mut integ = Integrator::new(
            self.sys.rate_coefficients(),
            Settings {
                rtol: o.rtol,
                atol: o.atol,
                max_steps: o.max_steps,
                max_order: o.max_order,
                initial_step: o.initial_step,
            },
        )?;
        let th = self.heating_time;
        let t_last = times.last().copied().unwrap_or(0.0);
        if t_last > 0.0 {
            integ.set_stop_time(t_last.min(th))?;
        }
        let mut now = 0.0;
        let mut cooling = false;
        for &t in times {
            if t > th && !cooling {
                if now < th {
                    now = integ.advance(th)?;
                }
                integ.reinit(th, 0.0)?;
                integ.set_stop_time(t_last)?;
                cooling = true;
            }
            if t > now {
                now = integ.advance(t)?;
            }
            visit(t, integ.state());
        }
        integ.stats()
    }

    /// Evaluates the exact semi-discrete solution at each time into `visit`.
    fn run_exact(&self, times: &[f64], mut visit: impl FnMut(f64, &[f64])) -> Result<(), FvError> {
        check_times(times)?;
        let modes = self.modes()?;
        let mut theta = vec![0.0; self.sys.len()];
        for &t in times {
            modes.field(t, &mut theta);
            visit(t, &theta);
        }
        Ok(())
    }

    /// The outputs at `times` \[s\] (from the start of heating, non-decreasing, ≥ 0),
    /// integrated by CVODE (BDF, Newton, band solver, analytic Jacobian) with the
    /// options' rtol and atol \[K\], stopping exactly at the switch t_h and restarting
    /// there. Also returns CVODE's counters.
    pub fn solve_cvode(&self, times: &[f64]) -> Result<(Vec<ThermalSample>, SolverStats), FvError> {
        let mut out = Vec::with_capacity(times.len());
        let stats = self.run_cvode(times, |t, th| out.push(self.sample(t, th)))?;
        Ok((out, stats))
    }

    /// The fields over the whole actuator at `times` \[s\], integrated by CVODE.
    pub fn profiles_cvode(&self, times: &[f64]) -> Result<(Vec<Profile>, SolverStats), FvError> {
        let mut out = Vec::with_capacity(times.len());
        let stats = self.run_cvode(times, |t, th| out.push(self.profile_of(t, th)))?;
        Ok((out, stats))
    }

    /// The outputs at `times` \[s\] from the exact-in-time solution of the semi-discrete
    /// system (no time-integration error).
    pub fn solve_exact(&self, times: &[f64]) -> Result<Vec<ThermalSample>, FvError> {
        let mut out = Vec::with_capacity(times.len());
        self.run_exact(times, |t, th| out.push(self.sample(t, th)))?;
        Ok(out)
    }

    /// The fields over the whole actuator at `times` \[s\], exact in time.
    pub fn profiles_exact(&self, times: &[f64]) -> Result<Vec<Profile>, FvError> {
        let mut out = Vec::with_capacity(times.len());
        self.run_exact(times, |t, th| out.push(self.profile_of(t, th)))?;
        Ok(out)
    }

    /// The field over the whole actuator at time `t` \[s\], exact in time: positions are
    /// the left anchor, the cell centres and the right anchor.
    pub fn profile(&self, t: f64) -> Result<Profile, FvError> {
        Ok(self.profiles_exact(&[t])?.remove(0))
    }

    /// The steady state under the voltage, θ = K⁻¹·s, by a direct tridiagonal solve.
    pub fn steady_state(&self) -> SteadyState {
        let theta = self.sys.steady();
        let mut sample = self.sample(f64::INFINITY, &theta);
        sample.phase = Phase::Heating;
        SteadyState {
            sample,
            profile: self.profile_of(f64::INFINITY, &theta),
        }
    }

    /// The power balance of the exact semi-discrete solution at time `t` \[s\], θ' taken
    /// from the modal form.
    pub fn energy_budget(&self, t: f64) -> Result<EnergyBudget, FvError> {
        check_times(&[t])?;
        let modes = self.modes()?;
        let n = self.sys.len();
        let mut theta = vec![0.0; n];
        let mut rate = vec![0.0; n];
        modes.field(t, &mut theta);
        modes.rate(t, &mut rate);
        let s = &self.sys;
        let f = s.mirror_factor();
        let on = if t <= self.heating_time { 1.0 } else { 0.0 };
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        Ok(EnergyBudget {
            time: t,
            joule_power: f * on * s.source.iter().sum::<f64>(),
            storage_rate: f * dot(&s.cap, &rate),
            anchor_flux: f * s.g_left * theta[0] + s.g_right * theta[n - 1],
            substrate_loss: f * dot(&s.loss, &theta),
        })
    }
}

fn check_times(times: &[f64]) -> Result<(), FvError> {
    let mut prev = 0.0;
    for (index, &t) in times.iter().enumerate() {
        let why = if !t.is_finite() {
            "times must be finite"
        } else if t < 0.0 {
            "times must be ≥ 0 (measured from the start of heating)"
        } else if t < prev {
            "times must be non-decreasing"
        } else {
            prev = t;
            continue;
        };
        return Err(FvError::InvalidTime {
            index,
            value: t,
            why,
        });
    }
    Ok(())
}
