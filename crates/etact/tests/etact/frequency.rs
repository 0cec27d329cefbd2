//! The small-signal frequency response: the closed form against the finite volumes
//! (which converge to it at second order in the cell size), the DC limit against the
//! steady state, and the transfer against the time domain.

use etact::actuator::{Complex, FrequencyResponse, SineSchedule, ThermalModel, ThermalTransfer};
use etact::{AnalyticModel, Design, FvOptions, FvSolver, Medium, Params, Schedule, Shape};

fn log_frequencies(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 10f64.powf(6.0 * i as f64 / (n - 1) as f64))
        .collect()
}

fn fv(d: &Design, cells: usize) -> FvSolver {
    let o = FvOptions {
        cells_per_beam: cells,
        ..FvOptions::default()
    };
    FvSolver::new(d, &o).unwrap()
}

/// The heating scale of U = U0(1 + ε·sin ωt) until `end`:
/// s = 1 + ε²/2 + 2ε·sin ωt − (ε²/2)·cos 2ωt.
fn small_sine(eps: f64, omega: f64, end: f64) -> Schedule {
    Schedule::Sine(SineSchedule {
        a0: 1.0 + 0.5 * eps * eps,
        a1: 2.0 * eps,
        a2: -0.5 * eps * eps,
        omega,
        end,
    })
}

/// The worst deviation of the beam-mean rise under U0(1 + ε·sin 2πft) from the steady
/// state plus the transfer at f and 2f, relative to the first harmonic's amplitude, over
/// `n` samples a twentieth of a period apart from `t0` (from rest).
fn sine_deviation(
    model: &dyn ThermalModel,
    steady: f64,
    eps: f64,
    f: f64,
    t0: f64,
    n: usize,
) -> f64 {
    let om = 2.0 * std::f64::consts::PI * f;
    let times: Vec<f64> = (0..n).map(|i| t0 + i as f64 / (20.0 * f)).collect();
    let sine = small_sine(eps, om, *times.last().unwrap());
    let got = model.samples(&sine, &times).unwrap().samples;
    let tr: Vec<ThermalTransfer> = model.transfer(&[f, 2.0 * f]).unwrap();
    let (h1, h2) = (tr[0].beam_mean_rise, tr[1].beam_mean_rise);
    let amplitude = 2.0 * eps * h1.abs();
    let mut worst = 0.0f64;
    for (t, s) in times.iter().zip(&got) {
        let e1 = Complex::new((om * t).cos(), (om * t).sin());
        let e2 = e1 * e1;
        // Im(h1·e^{jωt}) for sin ωt, Re(h2·e^{j2ωt}) for cos 2ωt.
        let want = (1.0 + 0.5 * eps * eps) * steady + 2.0 * eps * (h1 * e1).im
            - 0.5 * eps * eps * (h2 * e2).re;
        worst = worst.max((s.beam_mean_rise - want).abs() / amplitude);
    }
    worst
}

/// The outputs compared: the beam mean, the shuttle centre and the displacement (the
/// largest rise is taken at the closed form's scanned maximum and at the FV's hottest
/// cell, half a cell off the centre on the half grid: not the same point).
const COMPARED: [usize; 3] = [0, 1, 4];

/// Over 1 Hz…1 MHz the finite volumes converge to the closed form at second order:
/// each halving of the cells divides their difference by 4 (3.5–4.5 accepted; measured
/// 3.9–4.1) at every frequency, in magnitude. On the default grid (180 cells per beam)
/// the beam-mean magnitude is within 1e-4 of the closed form up to 100 kHz (9.3e-5
/// there; 2.6e-4 at 1 MHz, where the anchors' boundary layer is 5 µm thin), the phase
/// within 1e-3 rad, and the cut-offs of the three outputs within 1e-4 (measured
/// ≤ 1.7e-5) on all four Table 2 cases.
#[test]
fn finite_volumes_converge_to_the_closed_form() {
    let f = log_frequencies(7);
    for (shape, medium) in [(Shape::V, Medium::Vacuum), (Shape::Z, Medium::Air)] {
        let d = Design::new(&Params::paper_case(shape, medium)).unwrap();
        let a = FrequencyResponse::compute(&AnalyticModel::new(&d).unwrap(), &f).unwrap();
        let runs: Vec<FrequencyResponse> = [180, 360, 720]
            .iter()
            .map(|&n| FrequencyResponse::compute(&fv(&d, n), &f).unwrap())
            .collect();
        for k in COMPARED {
            let (name, oa) = &a.outputs[k];
            for (i, fi) in f.iter().enumerate() {
                let e: Vec<f64> = runs
                    .iter()
                    .map(|r| {
                        (r.outputs[k].1.magnitude[i] - oa.magnitude[i]).abs() / oa.magnitude[i]
                    })
                    .collect();
                if e[2] < 1e-9 {
                    continue; // at round-off and the series' tolerance
                }
                for w in e.windows(2) {
                    let ratio = w[0] / w[1];
                    assert!(
                        (3.5..4.5).contains(&ratio),
                        "{shape:?} {medium:?} {name} at {fi} Hz: {e:?}"
                    );
                }
            }
        }
    }
    for shape in [Shape::V, Shape::Z] {
        for medium in [Medium::Vacuum, Medium::Air] {
            let d = Design::new(&Params::paper_case(shape, medium)).unwrap();
            let f = log_frequencies(21);
            let a = FrequencyResponse::compute(&AnalyticModel::new(&d).unwrap(), &f).unwrap();
            let v = FrequencyResponse::compute(&fv(&d, 180), &f).unwrap();
            let (ma, mv) = (&a.outputs[0].1, &v.outputs[0].1);
            for (i, &fi) in f.iter().enumerate() {
                if fi <= 1e5 {
                    let m = (ma.magnitude[i] - mv.magnitude[i]).abs() / ma.magnitude[i];
                    assert!(m < 1e-4, "{shape:?} {medium:?} {fi} Hz: {m:e}");
                }
                let p = (ma.phase_deg[i] - mv.phase_deg[i]).abs().to_radians();
                assert!(p < 1e-3, "{shape:?} {medium:?} {fi} Hz: phase {p:e}");
            }
            for k in COMPARED {
                let (ca, cv) = (a.cutoff_hz[k].1.unwrap(), v.cutoff_hz[k].1.unwrap());
                assert!(
                    (ca - cv).abs() < 1e-4 * ca,
                    "{shape:?} {medium:?} {k}: {ca} {cv}"
                );
            }
        }
    }
}

/// At DC the response per volt is the derivative of the steady response, 2x/U0 for
/// constant properties (x ∝ U²).
#[test]
fn dc_limit_is_the_steady_sensitivity() {
    let d = Design::new(&Params::paper_case(Shape::V, Medium::Vacuum)).unwrap();
    let a = AnalyticModel::new(&d).unwrap();
    let s = a.summary(5).unwrap();
    let r = FrequencyResponse::compute(&a, &[1.0]).unwrap();
    let u0 = d.params.drive.voltage;
    for (k, x) in [
        (0, s.steady.beam_mean_rise_k),
        (1, s.steady.shuttle_mid_rise_k),
        (4, s.displacement_m),
    ] {
        let dc = r.outputs[k].1.dc;
        assert!(
            (dc - 2.0 * x / u0).abs() < 1e-12 * dc,
            "{k}: {dc} vs {}",
            2.0 * x / u0
        );
    }
    // The V's hottest point is the shuttle centre (the scan's middle point): the largest
    // rise's transfer is the centre's, evaluated by another route (the modes at x), to
    // round-off, at every frequency.
    let f = log_frequencies(7);
    let r7 = FrequencyResponse::compute(&a, &f).unwrap();
    for (fi, (m, c)) in f.iter().zip(
        r7.outputs[2]
            .1
            .magnitude
            .iter()
            .zip(&r7.outputs[1].1.magnitude),
    ) {
        assert!((m - c).abs() <= 1e-9 * c, "{fi} Hz: {m} vs {c}");
    }
    // The resistance of a constant-property model does not respond.
    assert_eq!(r.outputs[3].1.dc, 0.0);
    assert!(r.cutoff_hz[3].1.is_none());
}

/// The response to U = U0(1 + ε·sin ωt), s = 1 + ε²/2 + 2ε·sin ωt − (ε²/2)·cos 2ωt,
/// integrated in the time domain from rest for 40 τ1 (the transient is then e^{−40}
/// of the steady rise), equals the steady state plus the transfer at ω and 2ω: exactly
/// for constant properties, whatever ε. Closed form (its sinusoidal drive integrated in
/// closed form per mode, over the same modes): to round-off, 1e-12 of the amplitude
/// (measured ≤ 3.4e-14); finite volumes (CVODE at rtol = atol = 1e-8) against their
/// own frequency-domain solve: within 5e-6 of the amplitude, CVODE's global error over
/// 40 ms of forced oscillation, about 20 of its tolerances on the peak rise (measured
/// 7.6e-8 at 10 Hz, 7.4e-7 at 170 Hz, 1.03e-6 at 2 kHz).
#[test]
fn the_transfer_is_the_time_domain_response() {
    let d = Design::new(&Params::paper_case(Shape::V, Medium::Vacuum)).unwrap();
    let eps = 0.1;
    let models: Vec<(Box<dyn ThermalModel>, f64)> = vec![
        (Box::new(AnalyticModel::new(&d).unwrap()), 1e-12),
        (
            Box::new(
                FvSolver::new(
                    &d,
                    &FvOptions {
                        cells_per_beam: 60,
                        rtol: 1e-8,
                        atol: 1e-8,
                        ..FvOptions::default()
                    },
                )
                .unwrap(),
            ),
            5e-6,
        ),
    ];
    for (model, tol) in &models {
        let steady = model.steady_sample().unwrap().beam_mean_rise;
        for f in [10.0, 170.0, 2000.0] {
            let worst = sine_deviation(model.as_ref(), steady, eps, f, 0.04, 41);
            assert!(worst < *tol, "{} at {f} Hz: {worst:e}", model.solver_name());
        }
    }
}

/// With the silicon laws the finite volumes' transfer is that of the system linearised
/// about the DC steady state: a sine of relative amplitude ε about U0 (Table 2 V in air,
/// 300 Hz), integrated by CVODE with the laws from rest for 30 ms (over 100 time
/// constants), follows the transfer to O(ε), the next order of the expansion: the worst
/// difference over a period, relative to the amplitude, halves with ε (measured ratio
/// 1.99993; 1.9–2.1 accepted) and is below ε (measured 0.51ε).
#[test]
fn with_laws_the_transfer_is_the_linearised_response() {
    let mut p = Params::paper_case(Shape::V, Medium::Air);
    p.material.temperature_dependence = Some(etact::actuator::TemperatureDependence {
        preset: Some(etact::actuator::Preset::SingleCrystalSilicon),
        ..Default::default()
    });
    let d = Design::new(&p).unwrap();
    let o = FvOptions {
        cells_per_beam: 40,
        rtol: 1e-10,
        atol: 1e-10,
        ..FvOptions::default()
    };
    let model = FvSolver::new(&d, &o).unwrap();
    let steady = model.steady_sample().unwrap().beam_mean_rise;
    let f = 300.0;
    let om = 2.0 * std::f64::consts::PI * f;
    let h1 = model.transfer(&[f]).unwrap()[0].beam_mean_rise;
    let t0 = 0.03;
    let times: Vec<f64> = (0..21).map(|i| t0 + i as f64 / (20.0 * f)).collect();
    let worst = |eps: f64| {
        let sine = small_sine(eps, om, *times.last().unwrap());
        let got = model.samples(&sine, &times).unwrap().samples;
        let amplitude = 2.0 * eps * h1.abs();
        times
            .iter()
            .zip(&got)
            .map(|(t, s)| {
                let e1 = Complex::new((om * t).cos(), (om * t).sin());
                let want = steady + 2.0 * eps * (h1 * e1).im;
                (s.beam_mean_rise - want).abs() / amplitude
            })
            .fold(0.0f64, f64::max)
    };
    let (a, b) = (worst(2e-3), worst(1e-3));
    assert!(b < 1e-3, "{b}");
    assert!((1.9..2.1).contains(&(a / b)), "{a} {b}");
}

/// The sweeps' cut-off: at a vanishing drive the laws' linearisation is the
/// constant-property system at ambient (the FV cut-off with the silicon laws at 1 mV
/// equals the constant-property one to 1e-6: the laws' corrections are first order in
/// the rise, here 1e-5 K), and at 5 V the hot state's is lower (32.6 Hz against
/// 170.8 Hz: hot silicon conducts less).
#[test]
fn the_cutoff_with_laws_tends_to_the_constant_property_one() {
    let cut = |volts: f64, laws: bool| {
        let mut p = Params::paper_case(Shape::V, Medium::Vacuum);
        p.drive.voltage = volts;
        if laws {
            p.material.temperature_dependence = Some(etact::actuator::TemperatureDependence {
                preset: Some(etact::actuator::Preset::SingleCrystalSilicon),
                ..Default::default()
            });
        }
        let d = Design::new(&p).unwrap();
        etact::actuator::stroke_cutoff(&fv(&d, 60)).unwrap().0
    };
    let (small, constant) = (cut(1e-3, true), cut(1e-3, false));
    assert!(
        (small - constant).abs() < 1e-6 * constant,
        "{small} vs {constant}"
    );
    // Without laws the transfer scales with U², its shape does not: the same cut-off to
    // the bisection's 1e-12 (and round-off).
    let five = cut(5.0, false);
    assert!(
        (five - constant).abs() < 1e-10 * constant,
        "{five} vs {constant}"
    );
    let hot = cut(5.0, true);
    assert!(hot < 0.25 * constant, "{hot} vs {constant}");
}

/// The single-mode limit: a V whose shuttle (3 mm wide, 200 µm along the chain: short
/// enough to be isothermal, 200 times the beams' heat capacity) heats as one lumped
/// mass through its beams, so that its first mode carries the shuttle-centre response
/// to within 0.1 % (the share −c1·X1(centre)/ŵ(centre) of the step series, which sums
/// to 1 at t = 0; measured 1.00032); its −3 dB cut-off is then the first mode's corner
/// μ1/2π, within 0.1 % (measured 6e-8: the other modes' residue adds in phase with the
/// first's real part, shifting the corner only at second order). (A long shuttle is
/// not lumped: at 1 mm × 1 mm its own diffusion leaves a share of 1.002.)
#[test]
fn a_first_mode_response_has_its_cutoff_at_the_first_rate() {
    let mut p = Params::paper_case(Shape::V, Medium::Vacuum);
    p.geometry.shuttle_width = 3e-3;
    p.geometry.shuttle_length = 200e-6;
    let d = Design::new(&p).unwrap();
    let a = AnalyticModel::new(&d).unwrap();
    let centre = a.steady_sample().unwrap().shuttle_mid_rise;
    let share = -a.coefficients(1)[0] * a.modes(1)[0].beta / centre;
    assert!((share - 1.0).abs() < 1e-3, "first-mode share {share}");
    let rate = a.chain_decay_rates(1)[0];
    let corner = rate / (2.0 * std::f64::consts::PI);
    let r = FrequencyResponse::compute(&a, &[corner]).unwrap();
    let fc = r.cutoff_hz[1].1.unwrap();
    assert!(
        (fc / corner - 1.0).abs() < 1e-3,
        "cut-off {fc} Hz vs μ1/2π = {corner} Hz (share {share})"
    );
    // And the phase there is that of one pole, −45°, but for the residue's share at
    // first order (measured −45.018°: 3.2e-4 rad for a residue of 3.2e-4).
    let p1 = r.phase_at_cutoff_deg[1].1.unwrap();
    assert!(
        (p1 + 45.0).to_radians().abs() < 2.0 * (share - 1.0).abs(),
        "phase at the cut-off {p1}° (share {share})"
    );
}

/// A pure AC drive U0·cos ωt heats with (U0²/2)(1 + cos 2ωt): integrated in closed
/// form in the time domain from rest for over 40 τ1, the beam mean is the mean ŵ/2 plus
/// Re(H_ac·e^{j2ωt}) with H_ac the response's 2f amplitude and phase, to round-off
/// (1e-10 of the amplitude; the closed form's series meet 1e-9 K of a 100 K rise), and
/// the AC cut-off is half the small-signal one (the heating is at twice the drive's
/// frequency).
#[test]
fn a_pure_ac_drive_responds_at_twice_its_frequency() {
    use etact::actuator::{FrequencyDrive, Mechanics};
    let d = Design::new(&Params::paper_case(Shape::V, Medium::Vacuum)).unwrap();
    let a = AnalyticModel::new(&d).unwrap();
    let mech = Mechanics::closed_form(&d);
    let f = [20.0, 85.0, 400.0];
    let ac = FrequencyResponse::compute_with(&a, &mech, &f, FrequencyDrive::Ac).unwrap();
    let ss = FrequencyResponse::compute(&a, &f).unwrap();
    let (fc_ac, fc_ss) = (ac.cutoff_hz[0].1.unwrap(), ss.cutoff_hz[0].1.unwrap());
    assert!(
        (fc_ac * 2.0 / fc_ss - 1.0).abs() < 1e-11,
        "{fc_ac} vs {fc_ss}"
    );
    let steady = a.steady_sample().unwrap().beam_mean_rise;
    let o = &ac.outputs[0].1;
    assert!((o.dc - 0.5 * steady).abs() < 1e-12 * steady);
    for (i, &fi) in f.iter().enumerate() {
        let om = 2.0 * std::f64::consts::PI * fi;
        let t0 = 0.04;
        let times: Vec<f64> = (0..41).map(|k| t0 + k as f64 / (40.0 * fi)).collect();
        let sine = Schedule::Sine(SineSchedule {
            a0: 0.5,
            a1: 0.0,
            a2: 0.5,
            omega: om,
            end: *times.last().unwrap(),
        });
        let got = a.samples(&sine, &times).unwrap().samples;
        let phase = o.phase_deg[i].to_radians();
        let mut worst = 0.0f64;
        for (t, s) in times.iter().zip(&got) {
            let want = 0.5 * steady + o.magnitude[i] * (2.0 * om * t + phase).cos();
            worst = worst.max((s.beam_mean_rise - want).abs() / o.magnitude[i]);
        }
        assert!(worst < 1e-10, "{fi} Hz: {worst:e}");
    }
}

/// Below, at and above the cut-off (0.1, 0.5, 1, 2 and 10 f_c of the beam mean), on
/// the four Table 2 cases: a sine of 10 % about U0 integrated in the time domain to its
/// periodic state gives the transfer's amplitude and phase. The waveform's worst
/// deviation from the prediction, relative to the amplitude, bounds both the relative
/// error of the amplitude and the phase error in radians. Closed form: 1e-10 (its
/// series meet 1e-9 K of a rise of order 100 K; measured ≤ 2.6e-11); finite volumes at
/// rtol = atol = 1e-8 on 60 cells against their own frequency-domain solve: 5e-6 of the
/// amplitude, CVODE's global error over the forced oscillation (at 10 f_c the
/// amplitude is a fifth of that at f_c and the error, set by the peak rise, is
/// relatively larger; measured ≤ 1.7e-6).
#[test]
fn the_transfer_is_the_time_domain_response_around_the_cutoff() {
    let eps = 0.1;
    for (shape, medium) in [
        (Shape::V, Medium::Vacuum),
        (Shape::V, Medium::Air),
        (Shape::Z, Medium::Vacuum),
        (Shape::Z, Medium::Air),
    ] {
        let d = Design::new(&Params::paper_case(shape, medium)).unwrap();
        let closed = AnalyticModel::new(&d).unwrap();
        let fc = FrequencyResponse::compute(&closed, &[1.0])
            .unwrap()
            .cutoff_hz[0]
            .1
            .unwrap();
        // From rest for 40 τ1: the transient is then e^{−40} of the steady rise.
        let t0 = 40.0 / closed.chain_decay_rates(1)[0];
        let models: Vec<(Box<dyn ThermalModel>, f64)> = vec![
            (Box::new(AnalyticModel::new(&d).unwrap()), 1e-10),
            (
                Box::new(
                    FvSolver::new(
                        &d,
                        &FvOptions {
                            cells_per_beam: 60,
                            rtol: 1e-8,
                            atol: 1e-8,
                            ..FvOptions::default()
                        },
                    )
                    .unwrap(),
                ),
                5e-6,
            ),
        ];
        for (model, tol) in &models {
            let steady = model.steady_sample().unwrap().beam_mean_rise;
            for m in [0.1, 0.5, 1.0, 2.0, 10.0] {
                let f = m * fc;
                let worst = sine_deviation(model.as_ref(), steady, eps, f, t0, 21);
                assert!(
                    worst < *tol,
                    "{shape:?} {medium:?} {} at {f} Hz: {worst:e}",
                    model.solver_name()
                );
            }
        }
    }
}

/// With the frame's inertia the displacement's transfer tends to the quasi-static one
/// (the linear frame's static displacement, which equals the closed form's for the V)
/// far below the first natural frequency, peaks near it by about its quality factor
/// over the thermal roll-off there, and turns its phase by −180° across it.
#[test]
fn the_frame_inertia_shows_the_resonance() {
    use etact::actuator::{FrequencyDrive, Mechanics};
    use etact::frame::FrameDynamics;
    let d = Design::new(&Params::paper_case(Shape::V, Medium::Vacuum)).unwrap();
    let a = AnalyticModel::new(&d).unwrap();
    let dynamics = FrameDynamics::new(&d, &etact::FrameOptions::default()).unwrap();
    let f1 = dynamics.natural_frequencies()[0];
    let q = dynamics.quality_factors()[0];
    let freqs = [1.0, 100.0, 0.5 * f1, f1, 2.0 * f1];
    let dy = FrequencyResponse::compute_with(&a, &dynamics, &freqs, FrequencyDrive::SmallSignal)
        .unwrap();
    let qs = FrequencyResponse::compute_with(
        &a,
        &Mechanics::closed_form(&d),
        &freqs,
        FrequencyDrive::SmallSignal,
    )
    .unwrap();
    let (y, ys) = (&dy.outputs[4].1, &qs.outputs[4].1);
    // The static limit: the frame's and the closed form's DC displacement agree to
    // round-off (the frame's elements are exact for Euler–Bernoulli beams; measured
    // 1e-14, the bound the frame's conditioning allows is 16ε × its stiffness contrast
    // of about 1e8, 4e-7).
    assert!((y.dc / ys.dc - 1.0).abs() < 1e-10, "{} vs {}", y.dc, ys.dc);
    // Far below f1 the inertia is (f/f1)² of the response.
    for (f, (m, ms)) in freqs
        .iter()
        .zip(y.magnitude.iter().zip(&ys.magnitude))
        .take(2)
    {
        let r = m / ms;
        let bound = 2.0 * (f / f1).powi(2) + 1e-9;
        assert!((r - 1.0).abs() < bound, "{f} Hz: {r}");
    }
    // At f1 the dynamic amplification is Q times the first mode's share of the static
    // tip displacement (measured 0.997 Q; the other modes add off resonance).
    let amp = y.magnitude[3] / ys.magnitude[3];
    assert!(amp > 0.95 * q && amp < q, "amplification {amp} vs Q {q}");
    // Phase: −90° relative to the quasi-static one at f1, −180° above it.
    let lag = |i: usize| y.phase_deg[i] - ys.phase_deg[i];
    assert!((lag(3) + 90.0).abs() < 1.0, "lag at f1 {}", lag(3));
    assert!((lag(4) + 180.0).abs() < 5.0, "lag at 2 f1 {}", lag(4));
}
