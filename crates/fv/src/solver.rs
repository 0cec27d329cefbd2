//! The solver: grid, both time integrations and the reduction to the shared outputs.

use std::sync::OnceLock;

use etact_actuator::{Design, Phase, Profile, Samples, Schedule, SolverStats, ThermalSample};
use serde::Serialize;

use crate::cvode::{Cvode, NlRuntime, Settings, Source};
use crate::error::FvError;
use crate::exact::Modes;
use crate::grid::{Reduced, System};
use crate::nonlinear::{BranchEnd, NewtonFailure, Nonlinear};
use crate::options::{FvOptions, Integrator};
use crate::plan::Plan;

/// Finite-volume model of one design: the grid, the semi-discrete system
/// `C·θ' = −K·θ + s(t)·s` and its two time integrations (CVODE, and exact by modes).
///
/// It answers the questions of [`ThermalModel`](etact_actuator::ThermalModel), whose
/// `run` integrates with the options' [`Integrator`]; [`solve`](Self::solve) and
/// [`profiles`](Self::profiles) name the integrator explicitly. The heating scale
/// s(t) = (U(t)/U_ref)² comes from a [`Schedule`] (the design's own is
/// [`schedule`](Self::schedule)). Output times may lie beyond the schedule's end: a
/// piecewise schedule then holds its last scale (0 after the cooling of a step or a
/// pulse train), a sinusoid keeps oscillating.
#[derive(Debug)]
pub struct FvSolver {
    pub(crate) design: Design,
    options: FvOptions,
    pub(crate) sys: System,
    schedule: Schedule,
    modes: OnceLock<Result<Modes, FvError>>,
    /// With `material.temperature_dependence`: the nonlinear system.
    pub(crate) nl: Option<Nonlinear>,
    /// Whether CVODE's Newton matrices keep the rank-one term of voltage drive.
    rank_one: bool,
    /// Where the steady branch under current drive ends (its fold, or the melting
    /// point), computed once.
    fold: OnceLock<BranchEnd>,
    /// The steady state at the reference drive (nonlinear system), computed once.
    nl_steady: OnceLock<Result<Vec<f64>, FvError>>,
    /// The linear system of the frequency response, built once.
    pub(crate) linearised: OnceLock<Result<crate::frequency::Linearised, FvError>>,
    /// Peak of the constant-property steady rise at the reference drive \[K\], the
    /// scale of CVODE's absolute tolerance (see [`FvSolver::absolute_tolerance`]).
    reference_rise: f64,
}

/// The semi-discrete system θ' = J·θ + s(t)·b of a finite-volume grid: J = −C⁻¹K by
/// its three diagonals (row i: `sub[i]` on θ_{i−1}, `diag[i]` on θ_i, `sup[i]` on
/// θ_{i+1}), b = C⁻¹·s the Joule source at the reference voltage, s(t) the schedule's
/// heating scale.
#[derive(Debug, Clone, PartialEq)]
pub struct SemiDiscrete {
    /// J_{i,i−1} \[1/s\] (`sub[0]` unused).
    pub sub: Vec<f64>,
    /// J_{i,i} \[1/s\].
    pub diag: Vec<f64>,
    /// J_{i,i+1} \[1/s\] (the last unused).
    pub sup: Vec<f64>,
    /// b_i \[K/s\].
    pub source: Vec<f64>,
}

/// The nonlinear semi-discrete system of a grid with temperature-dependent laws, for
/// integrators outside this crate: `C_i·c(θ_i)·θ_i' = −(K0·φ(θ))_i − E_i·a(θ_i)·θ_i +
/// s(t)·g(θ)·S_i·f(θ_i)` (see the crate's nonlinear module: K0 from `face`, `g_left`,
/// `g_right`; g = (ΣS/ΣS·f)² under voltage drive, 1 under current drive; the factors of
/// the laws with the coefficients below, `air_conductivity_exponent` 0 where the loss
/// does not go through the air).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NonlinearSemiDiscrete {
    /// Face conductances G0_{i+½} \[W/K\] (N − 1).
    pub face: Vec<f64>,
    /// Conductance to the left anchor \[W/K\].
    pub g_left: f64,
    /// Conductance to the right anchor \[W/K\] (0 on the half grid).
    pub g_right: f64,
    /// Substrate loss per kelvin E_i \[W/K\].
    pub loss: Vec<f64>,
    /// Capacities C_i \[J/K\].
    pub cap: Vec<f64>,
    /// Joule sources at the reference drive S_i \[W\].
    pub source: Vec<f64>,
    /// Ambient temperature T0 \[K\].
    pub t0: f64,
    /// ξ \[1/K\].
    pub resistivity_tcr: f64,
    /// ξ2 \[1/K²\].
    pub resistivity_tcr2: f64,
    /// n of k = k0·(T/T0)^(−n).
    pub conductivity_exponent: f64,
    /// c of Cp = Cp0·(T/T0)^c.
    pub specific_heat_exponent: f64,
    /// p of ka = ka0·(T_film/T0)^p (0 where the loss does not follow the air).
    pub air_conductivity_exponent: f64,
    /// Voltage drive (else current drive).
    pub voltage_drive: bool,
}

/// Power balance of the whole actuator at one time \[W\]:
/// `joule_power = storage_rate + anchor_flux + substrate_loss` (Σs = Σ C·θ' + G_L·θ_1 +
/// G_R·θ_N + Σ E·θ).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyBudget {
    /// Time \[s\].
    pub time: f64,
    /// Joule power s(t)·Σ s_i \[W\] (U(t)²/R).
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

/// The steady rise \[K\] at and above which CVODE's absolute tolerance is the
/// options' `atol`; below, it scales with the rise.
pub const REFERENCE_RISE_K: f64 = 1.0;

impl FvSolver {
    /// Builds the grid and the semi-discrete system of `design`.
    pub fn new(design: &Design, options: &FvOptions) -> Result<Self, FvError> {
        options.validate()?;
        options.validate_grid(design)?;
        let sys = System::new(
            design,
            &options.cell_counts(design),
            options.grading,
            options.symmetry,
        );
        let nl = design.params.laws().map(|laws| {
            Nonlinear::new(
                &sys,
                laws,
                design.params.drive.current.is_none(),
                design
                    .params
                    .environment
                    .heat_transfer_coefficient
                    .is_none(),
            )
        });
        let reference_rise = sys.steady().iter().fold(0.0f64, |m, t| m.max(t.abs()));
        Ok(Self {
            nl,
            reference_rise,
            rank_one: true,
            fold: OnceLock::new(),
            nl_steady: OnceLock::new(),
            linearised: OnceLock::new(),
            options: options.clone(),
            sys,
            design: design.clone(),
            schedule: design.params.drive.schedule(),
            modes: OnceLock::new(),
        })
    }

    /// The options this solver was built with.
    pub fn options(&self) -> &FvOptions {
        &self.options
    }

    /// CVODE's absolute tolerance \[K\] for a drive whose heating scale reaches
    /// `max_scale`: the options' `atol` where the constant-property steady peak at that
    /// drive is at least 1 K, and `atol` times that peak/(1 K) below, so that a small
    /// drive is resolved to the same relative accuracy as a 1 K one (with the absolute
    /// 1e-6 K, a 1e-6 V drive — a rise of 1e-11 K — was all below the tolerance and its
    /// rise time came out 9.6 ms instead of 2.04 ms).
    pub fn absolute_tolerance(&self, max_scale: f64) -> f64 {
        let rise = self.reference_rise * max_scale.abs();
        self.options.atol * (rise / REFERENCE_RISE_K).clamp(1e-300, 1.0)
    }

    /// Number of unknowns of the integrated system (half the cells with `symmetry`).
    pub fn unknowns(&self) -> usize {
        self.sys.len()
    }

    /// Number of cells in the whole shuttle n_s (even, ≥ 2): of the chain segment that
    /// holds the centre output.
    pub fn shuttle_cells(&self) -> usize {
        self.sys.cells_of(self.design.chain.centre_segment())
    }

    /// The first `n` eigenvalues of the semi-discrete pencil K·φ = μ·C·φ \[1/s\]
    /// (decay rates, ascending; the symmetric modes only on the half grid), by
    /// bisection on the Sturm count: the number of eigenvalues below σ is the number of
    /// negative pivots of the LDLᵀ factors of K − σC (Sylvester's law of inertia, C
    /// diagonal positive), computed in the differential form
    /// `t_i = E_i − σC_i + G_{i−½}·t_{i−1}/(t_{i−1} + G_{i−½})`, `d_i = t_i + G_{i+½}`,
    /// which never subtracts the large conductances from one another. Unlike the dense
    /// eigendecomposition of the exact path, whose absolute error ε·μ_max swamps the slow
    /// modes of grids whose cells differ in size by many orders of magnitude, it gives
    /// every eigenvalue to about 1e-13 relative, in O(N) per count.
    pub fn decay_rates_by_bisection(&self, n: usize) -> Vec<f64> {
        let s = &self.sys;
        let len = s.len();
        let g = |i: usize| -> f64 {
            // Conductance of face i − ½ (i = 0: the left anchor; i = N: the right one).
            if i == 0 {
                s.g_left
            } else if i == len {
                s.g_right
            } else {
                s.face[i - 1]
            }
        };
        let count = |sigma: f64| -> usize {
            let mut negative = 0;
            let (mut t, mut d) = (1.0f64, 1.0f64);
            for i in 0..len {
                let gw = g(i);
                let carry = if i == 0 { gw } else { gw * t / d };
                t = s.loss[i] - sigma * s.cap[i] + carry;
                d = t + g(i + 1);
                if d == 0.0 {
                    d = -f64::MIN_POSITIVE;
                }
                if d < 0.0 {
                    negative += 1;
                }
            }
            negative
        };
        // Gershgorin bound of C⁻¹K.
        let kd = s.k_diag();
        let upper = (0..len)
            .map(|i| (kd[i] + g(i) + g(i + 1)) / s.cap[i])
            .fold(0.0f64, f64::max);
        let n = n.min(len);
        let mut out = Vec::with_capacity(n);
        let mut lo = 0.0;
        for k in 0..n {
            // The (k+1)-th eigenvalue: the smallest σ with count(σ) > k.
            let mut hi = if lo > 0.0 {
                2.0 * lo
            } else {
                upper * 1e-300_f64.max(f64::EPSILON)
            };
            while count(hi) <= k && hi < upper {
                hi = (hi * 2.0).min(upper);
            }
            let mut a = lo;
            for _ in 0..2000 {
                let mid = if a > 0.0 && hi > 4.0 * a {
                    (a * hi).sqrt()
                } else {
                    0.5 * (a + hi)
                };
                if count(mid) > k {
                    hi = mid;
                } else {
                    a = mid;
                }
                if hi - a <= 4.0 * f64::EPSILON * hi {
                    break;
                }
            }
            out.push(0.5 * (a + hi));
            lo = a;
        }
        out
    }

    /// Number of cells of each segment of the chain, from the left anchor.
    pub fn segment_cells(&self) -> Vec<usize> {
        (0..self.design.chain.len())
            .map(|j| self.sys.cells_of(j))
            .collect()
    }

    /// The semi-discrete system this solver integrates, θ' = J·θ + s(t)·b with J
    /// tridiagonal, for integrators outside this crate (e.g. a peer in the benches).
    pub fn semi_discrete(&self) -> SemiDiscrete {
        let c = self.sys.rate_coefficients();
        SemiDiscrete {
            sub: c.sub,
            diag: c.diag,
            sup: c.sup,
            source: c.src,
        }
    }

    /// The nonlinear semi-discrete system this solver integrates with laws (`None`
    /// without them), for integrators outside this crate.
    pub fn nonlinear_semi_discrete(&self) -> Option<NonlinearSemiDiscrete> {
        let nl = self.nl.as_ref()?;
        let l = &nl.laws;
        Some(NonlinearSemiDiscrete {
            face: self.sys.face.clone(),
            g_left: self.sys.g_left,
            g_right: self.sys.g_right,
            loss: self.sys.loss.clone(),
            cap: self.sys.cap.clone(),
            source: self.sys.source.clone(),
            t0: l.t0,
            resistivity_tcr: l.resistivity_tcr,
            resistivity_tcr2: l.resistivity_tcr2,
            conductivity_exponent: l.conductivity_exponent,
            specific_heat_exponent: l.specific_heat_exponent,
            air_conductivity_exponent: if nl.air() {
                l.air_conductivity_exponent
            } else {
                0.0
            },
            voltage_drive: nl.voltage,
        })
    }

    /// The reduced outputs of a field θ over the unknowns at time `t` (what every
    /// integration of this solver reports).
    pub fn reduce(&self, t: f64, phase: Phase, theta: &[f64]) -> ThermalSample {
        self.sample(t, phase, theta)
    }

    /// The design's heating schedule, `drive.schedule()`.
    pub fn schedule(&self) -> &Schedule {
        &self.schedule
    }

    pub(crate) fn modes(&self) -> Result<&Modes, FvError> {
        self.modes
            .get_or_init(|| Modes::new(&self.sys))
            .as_ref()
            .map_err(Clone::clone)
    }

    pub(crate) fn sample(&self, t: f64, phase: Phase, theta: &[f64]) -> ThermalSample {
        let Reduced {
            beam_mean,
            shuttle_mid,
            max,
            mut segment_rise,
        } = self.sys.reduce(theta);
        if let Some(nl) = &self.nl {
            if nl.laws.expansion != etact_actuator::ExpansionLaw::Constant {
                // The mechanics take the segment means of the thermal strain ∫α dT over
                // α0 (the mean of α(T)·ΔT, not α·mean ΔT).
                let strain = nl.expansion_rise(theta);
                segment_rise = self.sys.reduce(&strain).segment_rise;
            }
        }
        let resistance_ohm = match &self.nl {
            Some(nl) => self.design.resistance * nl.resistance_factor(theta),
            None => self.design.resistance,
        };
        ThermalSample {
            time: t,
            phase,
            beam_mean_rise: beam_mean,
            shuttle_mid_rise: shuttle_mid,
            max_rise: max,
            segment_rise,
            resistance_ohm,
        }
    }

    pub(crate) fn profile_of(&self, t: f64, theta: &[f64]) -> Profile {
        let (x_m, rise_k) = self.sys.full_profile(theta);
        Profile {
            time_s: t,
            x_m,
            rise_k,
        }
    }

    /// CVODE set up at t = 0, θ = 0 with the heating scale `first`, for a drive whose
    /// scale reaches `max_scale` (the options' tolerances, the absolute one from
    /// [`absolute_tolerance`](Self::absolute_tolerance)).
    pub(crate) fn cvode(&self, max_scale: f64, first: Source) -> Result<Cvode, FvError> {
        let o = &self.options;
        Cvode::with_system(
            self.sys.rate_coefficients(),
            self.nl.as_ref().map(|sys| NlRuntime {
                sys: sys.clone(),
                rank_one: self.rank_one,
            }),
            Settings {
                rtol: o.rtol,
                atol: self.absolute_tolerance(max_scale),
                max_steps: o.max_steps,
                max_order: o.max_order,
                initial_step: o.initial_step,
                linear_solver: o.linear_solver,
            },
            first,
        )
    }

    /// Integrates with CVODE under `schedule` and hands the field at each time to
    /// `visit`. A piecewise schedule is integrated interval by interval: CVODE stops
    /// exactly at each switch (CVodeSetStopTime) and restarts there with the new
    /// constant source (CVodeReInit); a sinusoid is one integration with the source
    /// evaluated in the right-hand side, resolved by step-size control alone.
    fn run_cvode<E: From<FvError>>(
        &self,
        schedule: &Schedule,
        times: &[f64],
        mut visit: impl FnMut(f64, &[f64]) -> Result<(), E>,
    ) -> Result<SolverStats, E> {
        check_times(times)?;
        let plan = Plan::new(schedule)?;
        let first = match &plan {
            Plan::Piecewise { scale, .. } => Source::Constant(scale[0]),
            Plan::Sine(s) => Source::Sine(*s),
        };
        if let Some(nl) = &self.nl {
            if !nl.voltage {
                self.check_runaway(plan.max_scale())?;
            }
        }
        let mut integ = self.cvode(plan.max_scale(), first)?;
        let t_last = times.last().copied().unwrap_or(0.0);
        let none: &[f64] = &[];
        let (starts, scale) = match &plan {
            Plan::Piecewise { starts, scale } => (starts.as_slice(), scale.as_slice()),
            Plan::Sine(_) => (none, none),
        };
        // End of the current constant interval k (∞ for the last and for a sinusoid).
        let mut k = 0;
        let end_of = |k: usize| starts.get(k + 1).copied().unwrap_or(f64::INFINITY);
        let mut end = end_of(k);
        if t_last > 0.0 {
            integ.set_stop_time(t_last.min(end))?;
        }
        let mut now = 0.0;
        for &t in times {
            while t > end {
                if now < end {
                    integ.advance(end)?;
                }
                k += 1;
                integ.reinit(end, Source::Constant(scale[k]))?;
                now = end;
                end = end_of(k);
                integ.set_stop_time(t_last.min(end))?;
            }
            // CVODE refuses an output time within round-off of where it stands (a
            // sample a few ulps after a switch); the state there is the answer.
            if t - now > 4.0 * f64::EPSILON * t.abs().max(now.abs()) {
                now = integ.advance(t)?;
            }
            visit(t, integ.state())?;
        }
        Ok(integ.stats()?)
    }

    /// Evaluates the exact semi-discrete solution under `schedule` at each time into
    /// `visit`, carrying the modal state from switch to switch.
    fn run_exact<E: From<FvError>>(
        &self,
        schedule: &Schedule,
        times: &[f64],
        mut visit: impl FnMut(f64, &[f64]) -> Result<(), E>,
    ) -> Result<(), E> {
        check_times(times)?;
        if self.nl.is_some() {
            return Err(FvError::NotWithLaws {
                what: "the exact-in-time integrator",
                why: "it solves the constant-property system by its modes; use the CVODE integrator",
            }
            .into());
        }
        let plan = Plan::new(schedule)?;
        let modes = self.modes()?;
        let mut walker = modes.walker(&plan);
        let mut theta = vec![0.0; self.sys.len()];
        for &t in times {
            walker.field(t, &mut theta);
            visit(t, &theta)?;
        }
        Ok(())
    }

    /// Visits the field at each of `times` \[s\] (from the start of the drive, ≥ 0,
    /// non-decreasing) under `schedule`, integrated by `integrator`; returns CVODE's
    /// counters (`None` for the exact path).
    pub(crate) fn integrate<E: From<FvError>>(
        &self,
        integrator: Integrator,
        schedule: &Schedule,
        times: &[f64],
        visit: impl FnMut(f64, &[f64]) -> Result<(), E>,
    ) -> Result<Option<SolverStats>, E> {
        match integrator {
            Integrator::Cvode => self.run_cvode(schedule, times, visit).map(Some),
            Integrator::Exact => self.run_exact(schedule, times, visit).map(|()| None),
        }
    }

    /// The outputs at `times` \[s\] (from the start of the drive, ≥ 0, non-decreasing)
    /// under `schedule`, integrated by `integrator`: CVODE (BDF, Newton, band solver,
    /// analytic Jacobian, the options' rtol and the atol of [`absolute_tolerance`](Self::absolute_tolerance)) stops exactly at every
    /// switching time of a piecewise schedule and restarts there, and follows a
    /// sinusoid by step-size control; the exact path updates each mode exponentially
    /// from switch to switch (a sinusoid in closed form per mode). The phase of each
    /// sample is `schedule.phase(t)`.
    pub fn solve(
        &self,
        integrator: Integrator,
        schedule: &Schedule,
        times: &[f64],
    ) -> Result<Samples, FvError> {
        let mut samples = Vec::with_capacity(times.len());
        let stats = self.integrate(integrator, schedule, times, |t, th| {
            samples.push(self.sample(t, schedule.phase(t), th));
            Ok::<(), FvError>(())
        })?;
        Ok(Samples { samples, stats })
    }

    /// The fields over the whole actuator (anchors and cell centres) at `times` \[s\]
    /// under `schedule`, integrated by `integrator`, with CVODE's counters.
    pub fn profiles(
        &self,
        integrator: Integrator,
        schedule: &Schedule,
        times: &[f64],
    ) -> Result<(Vec<Profile>, Option<SolverStats>), FvError> {
        let mut out = Vec::with_capacity(times.len());
        let stats = self.integrate(integrator, schedule, times, |t, th| {
            out.push(self.profile_of(t, th));
            Ok::<(), FvError>(())
        })?;
        Ok((out, stats))
    }

    /// The fields of the periodic steady state of a pulse train at the reference voltage
    /// (`drive.voltage` for D·T of every period T), directly from the discrete modes:
    /// the modal state at the start of a period is the sum of the geometric series of
    /// the contributions of all earlier cycles,
    /// `y_n = a_n·(1 − e^{−λ_n DT})·e^{−λ_n (1−D)T}/(1 − e^{−λ_n T})`.
    /// Returns (peak, residual).
    pub(crate) fn periodic_thetas(
        &self,
        period: f64,
        duty: f64,
    ) -> Result<(Vec<f64>, Vec<f64>), FvError> {
        let modes = self.modes()?;
        let n = self.sys.len();
        let (mut peak, mut residual) = (vec![0.0; n], vec![0.0; n]);
        modes.periodic(period, duty, &mut peak, &mut residual);
        Ok((peak, residual))
    }

    /// The power balance of the exact semi-discrete solution under `schedule` at time
    /// `t` \[s\]; at a switching time, the interval that ends there (θ' and the Joule
    /// power are left limits).
    pub fn energy_budget(&self, schedule: &Schedule, t: f64) -> Result<EnergyBudget, FvError> {
        check_times(&[t])?;
        let plan = Plan::new(schedule)?;
        let modes = self.modes()?;
        let mut walker = modes.walker(&plan);
        let n = self.sys.len();
        let mut theta = vec![0.0; n];
        let mut rate = vec![0.0; n];
        walker.field(t, &mut theta);
        walker.rate(t, &mut rate);
        let on = walker.scale(t);
        let s = &self.sys;
        let f = s.mirror_factor();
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

impl FvSolver {
    /// The power balance of the steady state θ = K⁻¹·s (the direct tridiagonal solve,
    /// no modes): the stored heat no longer changes, so the Joule power equals the
    /// anchor flux plus the substrate loss up to round-off (`time` +∞).
    pub fn steady_energy_budget(&self) -> EnergyBudget {
        let s = &self.sys;
        let theta = s.steady();
        let n = theta.len();
        let f = s.mirror_factor();
        EnergyBudget {
            time: f64::INFINITY,
            joule_power: f * s.source.iter().sum::<f64>(),
            storage_rate: 0.0,
            anchor_flux: f * s.g_left * theta[0] + s.g_right * theta[n - 1],
            substrate_loss: f * s.loss.iter().zip(&theta).map(|(e, t)| e * t).sum::<f64>(),
        }
    }
}

impl FvSolver {
    /// The temperature-dependent laws this solver follows, if any.
    pub fn laws(&self) -> Option<&etact_actuator::Laws> {
        self.nl.as_ref().map(|n| &n.laws)
    }

    /// The same solver with CVODE's Newton matrices keeping (`true`, the default) or
    /// dropping the rank-one term of R(θ) under voltage drive (the tridiagonal part
    /// alone: a modified Newton whose convergence rate, not its answer, changes).
    pub fn with_rank_one(mut self, rank_one: bool) -> Self {
        self.rank_one = rank_one;
        self
    }

    /// The same solver with the added θ-independent heat input `extra` (W per unknown
    /// cell at time t, added into the slice) in its CVODE integrations: the source of a
    /// manufactured solution. Only with temperature-dependent laws (`None` otherwise).
    pub fn with_extra_source(mut self, extra: crate::ExtraSource) -> Option<Self> {
        self.nl.as_mut()?.extra = Some(extra);
        Some(self)
    }

    /// The fields over the unknowns at `times` under `schedule`, integrated by
    /// `integrator`, with CVODE's counters (for balances and peers: see
    /// [`flows`](Self::flows)).
    pub fn unknown_fields(
        &self,
        integrator: Integrator,
        schedule: &Schedule,
        times: &[f64],
    ) -> Result<(Vec<Vec<f64>>, Option<SolverStats>), FvError> {
        let mut out = Vec::with_capacity(times.len());
        let stats = self.integrate(integrator, schedule, times, |_, th| {
            out.push(th.to_vec());
            Ok::<(), FvError>(())
        })?;
        Ok((out, stats))
    }

    /// Cell centres and widths of the unknowns \[m\] (the left half on the half grid).
    pub fn cells(&self) -> (&[f64], &[f64]) {
        (&self.sys.centre, &self.sys.width)
    }

    /// The steady field at the reference drive: K⁻¹·s for constant properties; with
    /// laws, Newton on the discrete system P(θ) = 0 (Jacobian tridiagonal plus the
    /// rank-one term of R(θ), solved exactly), continued in the drive when needed.
    pub fn steady_theta(&self) -> Result<Vec<f64>, FvError> {
        match &self.nl {
            None => Ok(self.sys.steady()),
            Some(_) => self
                .nl_steady
                .get_or_init(|| {
                    if let Some(nl) = &self.nl {
                        if !nl.voltage {
                            self.check_runaway(1.0)?;
                        }
                    }
                    self.steady_at(1.0)
                })
                .clone(),
        }
    }

    /// The steady field at heating scale `scale` (the drive's square relative to the
    /// reference) with the laws, by Newton with continuation.
    pub fn steady_at(&self, scale: f64) -> Result<Vec<f64>, FvError> {
        let linear = self.sys.steady();
        let Some(nl) = &self.nl else {
            return Ok(linear.iter().map(|t| t * scale).collect());
        };
        nl.steady(scale, &linear)
            .map_err(|e| FvError::NoSteadyState {
                drive: self.drive_text(scale),
                why: match e.why {
                    NewtonFailure::Unphysical => {
                        "the iterates left the range from 0 K to the melting point of silicon, or made the resistivity negative"
                    }
                    NewtonFailure::NoConvergence => "no convergence",
                },
                reached: (e.reached > 0.0).then(|| (self.drive_text(e.reached), e.peak)),
                melts: e.why == NewtonFailure::Unphysical,
                melting_current: self.melting_current(),
            })
    }

    /// Newton on the steady equations from `guess` at `scale`, without continuation: the
    /// field, or `None` if it does not converge to a physical state.
    pub fn steady_newton(&self, scale: f64, guess: &[f64]) -> Option<Vec<f64>> {
        self.nl.as_ref()?.newton(scale, guess).ok()
    }

    fn drive_text(&self, scale: f64) -> String {
        let d = &self.design;
        match d.params.drive.current {
            Some(i) => format!("{:e} A", i * scale.sqrt()),
            None => format!("{} V", d.voltage * scale.sqrt()),
        }
    }

    /// Under current drive with laws: the thermal-runaway current I_c \[A\], the fold of
    /// the steady branch (`None` when the steady rise grows with the current up to the
    /// melting point, or under voltage drive, or without laws), and the field there.
    pub fn runaway(&self) -> Option<(f64, &[f64])> {
        match self.branch_end()? {
            BranchEnd::Fold { sigma, field } => {
                Some((self.design.current * sigma.sqrt(), field.as_slice()))
            }
            _ => None,
        }
    }

    /// Under current drive with laws, when the steady branch has no fold below the
    /// melting point: the current \[A\] at which its hottest cell reaches the melting
    /// point (the strongest current with a steady state); `None` otherwise.
    pub fn melting_current(&self) -> Option<f64> {
        match self.branch_end()? {
            BranchEnd::Melts { sigma } => Some(self.design.current * sigma.sqrt()),
            _ => None,
        }
    }

    /// The end of the steady branch under current drive with laws, followed once.
    fn branch_end(&self) -> Option<&BranchEnd> {
        let nl = self.nl.as_ref()?;
        if nl.voltage {
            return None;
        }
        Some(self.fold.get_or_init(|| {
            let linear = self.sys.steady();
            let m = (0..linear.len())
                .max_by(|&a, &b| linear[a].total_cmp(&linear[b]))
                .unwrap_or(0);
            nl.fold(m, &linear)
        }))
    }

    /// Refuses a current drive whose largest heating scale passes the fold.
    pub(crate) fn check_runaway(&self, max_scale: f64) -> Result<(), FvError> {
        if let Some((critical, _)) = self.runaway() {
            let current = self.design.current * max_scale.sqrt();
            if current > critical {
                return Err(FvError::ThermalRunaway { current, critical });
            }
        }
        Ok(())
    }

    /// Power flows of the whole actuator in the field θ at heating scale `scale`
    /// (Joule, through the anchors, to the substrate) \[W\], and the heat stored above
    /// ambient \[J\], with the laws (constant properties without).
    pub fn flows(&self, scale: f64, theta: &[f64]) -> (f64, f64, f64, f64) {
        let f = self.sys.mirror_factor();
        match &self.nl {
            Some(nl) => {
                let (j, a, l) = nl.flows(scale, theta);
                // On the half grid g_right = 0: the right anchor is the left's mirror.
                (f * j, f * a, f * l, f * nl.stored_heat(theta))
            }
            None => {
                let s = &self.sys;
                let n = theta.len();
                let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
                (
                    f * scale * s.source.iter().sum::<f64>(),
                    f * s.g_left * theta[0] + s.g_right * theta[n - 1],
                    f * dot(&s.loss, theta),
                    f * dot(&s.cap, theta),
                )
            }
        }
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
