//! The fit against data of known parameters: recovery with honest intervals, a pair
//! the data cannot separate, and bad input.

use std::time::Instant;

use etact::actuator::laws::{Preset, TemperatureDependence};
use etact::{Medium, Params, SolverChoice, SolverSettings};
use etact_fit::{
    DataKind, Dataset, DriveAxis, FitOptions, Free, ModelSpec, Series, Uncertainties, fit,
};
use rayon::prelude::*;

/// SplitMix64 and Box–Muller: Gaussian noise, reproducible from its seed.
struct Noise(u64);

impl Noise {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    fn gauss(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

/// The Table 2 V in air with the single-crystal silicon laws.
fn silicon_v_in_air() -> Params {
    let mut p = Params::paper_v();
    p.environment.medium = Medium::Air;
    p.material.temperature_dependence = Some(TemperatureDependence {
        preset: Some(Preset::SingleCrystalSilicon),
        ..TemperatureDependence::default()
    });
    p
}

const TCR: &str = "material.temperature_dependence.resistivity_tcr";
const GAP: &str = "geometry.air_gap";
const EXPONENT: &str = "material.temperature_dependence.conductivity_exponent";

/// The true values of the three fitted keys (the preset's ξ and n, the paper's gap).
const TRUTH: [f64; 3] = [1.0e-3, 2e-6, 1.3];

/// Standard uncertainty of the displacement data \[m\]: 0.2 % of the 5 V stroke (a
/// vibrometer's or a stroboscopic video's resolution).
const SIGMA_Y: f64 = 5e-9;

/// The two noise-free data sets of the truth by the FV: the step transient of the
/// displacement (5 V for 8 ms, then 8 ms off, 200 times) and the voltage–displacement
/// curve (0.5–8 V, 16 points).
fn clean_data(spec: &ModelSpec) -> Vec<Dataset> {
    let times: Vec<f64> = (1..=200).map(|i| f64::from(i) * 16e-3 / 200.0).collect();
    let volts: Vec<f64> = (1..=16).map(|i| 0.5 * f64::from(i)).collect();
    let probe = |kind, axis: Vec<f64>| {
        let n = axis.len();
        Dataset::new(
            "probe",
            kind,
            axis,
            vec![Series {
                name: "displacement_m".into(),
                values: vec![0.0; n],
                sigma: Some(vec![SIGMA_Y; n]),
            }],
        )
        .unwrap()
    };
    let probes = [
        probe(DataKind::Transient, times),
        probe(DataKind::QuasiStatic(DriveAxis::Voltage), volts),
    ];
    let y = spec.predict(&[], &[], &probes).unwrap();
    probes
        .iter()
        .zip(y)
        .map(|(p, mut y)| {
            Dataset::new(
                "data",
                p.kind().clone(),
                p.axis().to_vec(),
                vec![Series {
                    name: "displacement_m".into(),
                    values: y.remove(0),
                    sigma: Some(vec![SIGMA_Y; p.axis().len()]),
                }],
            )
            .unwrap()
        })
        .collect()
}

fn with_noise(clean: &[Dataset], seed: u64) -> Vec<Dataset> {
    let mut noise = Noise(seed);
    clean
        .iter()
        .map(|d| {
            let s = &d.series()[0];
            let values = s
                .values
                .iter()
                .map(|y| y + SIGMA_Y * noise.gauss())
                .collect();
            Dataset::new(
                d.label(),
                d.kind().clone(),
                d.axis().to_vec(),
                vec![Series {
                    values,
                    ..s.clone()
                }],
            )
            .unwrap()
        })
        .collect()
}

/// The base of the fits: the truth with every fitted key off (ξ +50 %, gap +50 %,
/// n −20 %), and the keys free within a box around the truth.
fn problem() -> (ModelSpec, Vec<Free>) {
    let mut base = silicon_v_in_air();
    let td = base.material.temperature_dependence.as_mut().unwrap();
    td.resistivity_tcr = Some(1.5e-3);
    td.conductivity_exponent = Some(1.04);
    base.geometry.air_gap = 3e-6;
    let free = vec![
        Free::new(TCR, Some((2e-4, 3e-3)), &base).unwrap(),
        Free::new(GAP, Some((0.5e-6, 8e-6)), &base).unwrap(),
        Free::new(EXPONENT, Some((0.3, 2.5)), &base).unwrap(),
    ];
    (
        ModelSpec::new(base, SolverSettings::of(SolverChoice::Fv)),
        free,
    )
}

#[test]
fn fv_recovery_has_honest_intervals() {
    let truth = ModelSpec::new(silicon_v_in_air(), SolverSettings::of(SolverChoice::Fv));
    let clean = clean_data(&truth);
    let (spec, free) = problem();
    let options = FitOptions {
        starts: 1,
        ..FitOptions::default()
    };
    let t0 = Instant::now();
    let results: Vec<_> = (0..50u64)
        .into_par_iter()
        .map(|seed| fit(&spec, &free, &with_noise(&clean, 1000 + seed), &options).unwrap())
        .collect();
    let elapsed = t0.elapsed().as_secs_f64();
    let mut inside = [0usize; 3];
    for r in &results {
        assert!(r.converged, "{:?}", r.starts);
        assert_eq!(r.uncertainties, Uncertainties::Stated);
        for (k, p) in r.parameters.iter().enumerate() {
            let [lo, hi] = p.ci95.expect("identifiable");
            if (lo..=hi).contains(&TRUTH[k]) {
                inside[k] += 1;
            }
        }
    }
    let r = &results[0];
    println!(
        "50 fits in {elapsed:.1} s ({:.2} s a fit on this pool); first: {:?} se {:?} chi2/dof {:.3} evals {}; correlation {:?}; coverage {inside:?}",
        elapsed / 50.0 * rayon::current_num_threads() as f64,
        r.parameters.iter().map(|p| p.value).collect::<Vec<_>>(),
        r.parameters.iter().map(|p| p.std_error).collect::<Vec<_>>(),
        r.chi2_per_dof,
        r.evaluations,
        r.correlation
    );
    // The scatter of the fitted values over the seeds is what the standard errors say
    // (50 seeds estimate a standard deviation to ±10 %: a ±30 % band is 3σ).
    for (k, f) in free.iter().enumerate() {
        let v: Vec<f64> = results.iter().map(|r| r.parameters[k].value).collect();
        let mean = v.iter().sum::<f64>() / 50.0;
        let sd = (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 49.0).sqrt();
        let se = results
            .iter()
            .map(|r| r.parameters[k].std_error.unwrap())
            .sum::<f64>()
            / 50.0;
        println!(
            "{}: mean {mean:.6e} (truth {:.6e}), scatter {sd:.3e}, mean se {se:.3e}",
            f.key, TRUTH[k]
        );
        assert!(
            (0.7..=1.3).contains(&(sd / se)),
            "{}: scatter {sd:e} against se {se:e}",
            f.key
        );
        // No bias beyond the mean's own uncertainty (3 se/√50).
        assert!(
            (mean - TRUTH[k]).abs() < 3.0 * se / 50f64.sqrt(),
            "{}: mean {mean:e} vs {:e}",
            f.key,
            TRUTH[k]
        );
    }
    for (k, &n) in inside.iter().enumerate() {
        assert!(
            (43..=50).contains(&n),
            "{}: truth inside the 95 % interval in {n} of 50",
            free[k].key
        );
    }
}

#[test]
fn every_start_in_the_box_converges_to_one_optimum() {
    let truth = ModelSpec::new(silicon_v_in_air(), SolverSettings::of(SolverChoice::Fv));
    let data = with_noise(&clean_data(&truth), 7);
    let (spec, free) = problem();
    let options = FitOptions {
        starts: 8,
        ..FitOptions::default()
    };
    let r = fit(&spec, &free, &data, &options).unwrap();
    assert_eq!(r.starts.len(), 8);
    for (i, s) in r.starts.iter().enumerate() {
        assert!(s.converged, "start {i}: {s:?}");
        // The same minimum: χ² within 1e-6 of the best's, every value within 5 % of its
        // standard error. (Not tighter: CVODE's rtol 1e-6 makes χ² noisy at the 1e-4
        // level, and along the near-collinear ξ–n direction that moves the optimum by
        // about 2 % of a standard error, measured.)
        assert!(
            (s.chi2
                - r.starts
                    .iter()
                    .map(|s| s.chi2)
                    .fold(f64::INFINITY, f64::min))
            .abs()
                < 1e-6 * s.chi2,
            "start {i}: {s:?}"
        );
        for (k, p) in r.parameters.iter().enumerate() {
            let se = p.std_error.unwrap();
            assert!(
                (s.end[k] - p.value).abs() < 0.05 * se,
                "start {i} key {}: {} vs {} (se {se})",
                p.key,
                s.end[k],
                p.value
            );
        }
    }
    // The starts are spread over the box, not all at the base's values.
    let spread = r
        .starts
        .iter()
        .map(|s| s.start[1])
        .fold(f64::NEG_INFINITY, f64::max)
        / r.starts
            .iter()
            .map(|s| s.start[1])
            .fold(f64::INFINITY, f64::min);
    assert!(spread > 4.0, "the gap's starts span a factor {spread}");
    // ξ and n are nearly collinear in these data: flagged, yet each is determined.
    assert!(r.correlation[0][2] > 0.99, "{:?}", r.correlation);
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains(TCR) && w.contains(EXPONENT)),
        "{:?}",
        r.warnings
    );
}

/// The Table 2 V in vacuum, closed form: a displacement transient at `times`.
fn closed_form_data(truth: &Params, times: Vec<f64>, sigma: f64) -> Dataset {
    let spec = ModelSpec::new(truth.clone(), SolverSettings::of(SolverChoice::Analytic));
    let n = times.len();
    let series = |values| Series {
        name: "displacement_m".into(),
        values,
        sigma: Some(vec![sigma; n]),
    };
    let probe = Dataset::new(
        "p",
        DataKind::Transient,
        times.clone(),
        vec![series(vec![0.0; n])],
    )
    .unwrap();
    let y = spec
        .predict(&[], &[], &[probe])
        .unwrap()
        .remove(0)
        .remove(0);
    Dataset::new("step.csv", DataKind::Transient, times, vec![series(y)]).unwrap()
}

#[test]
fn density_and_specific_heat_are_not_separately_identifiable() {
    // Only the product ρ·Cp enters the heat equation: their columns of the Jacobian
    // (in ln of each) are equal, and the fit must say so.
    let base = Params::paper_v();
    let times: Vec<f64> = (1..=100).map(|i| f64::from(i) * 1.6e-4).collect();
    let mut truth = base.clone();
    truth.material.density *= 1.1;
    let data = closed_form_data(&truth, times, 1e-9);
    let free = [
        Free::new("material.density", None, &base).unwrap(),
        Free::new("material.specific_heat", None, &base).unwrap(),
    ];
    let spec = ModelSpec::new(base, SolverSettings::of(SolverChoice::Analytic));
    let r = fit(&spec, &free, &[data], &FitOptions::default()).unwrap();
    assert!(r.correlation[0][1] < -0.99, "{:?}", r.correlation);
    assert!(
        r.warnings.iter().any(|w| w.contains("material.density")
            && w.contains("material.specific_heat")
            && w.contains("not separately identifiable")),
        "{:?}",
        r.warnings
    );
    // The product is recovered all the same.
    let product = r.parameters[0].value * r.parameters[1].value;
    let want = truth.material.density * truth.material.specific_heat;
    assert!((product / want - 1.0).abs() < 1e-6, "{product} vs {want}");
}

#[test]
fn closed_form_recovers_three_keys_from_a_1000_point_transient() {
    // Air: the loss to the substrate separates k, ρ and the gap.
    let mut base = Params::paper_v();
    base.environment.medium = Medium::Air;
    let mut truth = base.clone();
    truth.material.thermal_conductivity = 140.0;
    truth.material.resistivity = 60e-6;
    truth.geometry.air_gap = 2.6e-6;
    let times: Vec<f64> = (1..=1000).map(|i| f64::from(i) * 16e-6).collect();
    let data = closed_form_data(&truth, times, 1e-9);
    let free = [
        Free::new("material.thermal_conductivity", None, &base).unwrap(),
        Free::new("material.resistivity", None, &base).unwrap(),
        Free::new(GAP, None, &base).unwrap(),
    ];
    let spec = ModelSpec::new(base, SolverSettings::of(SolverChoice::Analytic));
    let t0 = Instant::now();
    let r = fit(&spec, &free, &[data], &FitOptions::default()).unwrap();
    println!(
        "3 keys, 1000 points, closed form, 4 starts: {:.3} s, {} evaluations",
        t0.elapsed().as_secs_f64(),
        r.evaluations
    );
    assert!(r.converged);
    for (p, want) in r.parameters.iter().zip([140.0, 60e-6, 2.6e-6]) {
        // Noise-free data: the truth to the closed form's series tolerance.
        assert!(
            (p.value / want - 1.0).abs() < 1e-5,
            "{}: {} vs {want}",
            p.key,
            p.value
        );
    }
    assert!(r.chi2_per_dof < 1e-6, "{}", r.chi2_per_dof);
}

#[test]
fn data_in_micrometres_is_flagged_as_a_unit_slip() {
    let base = Params::paper_v();
    let times: Vec<f64> = (1..=20).map(|i| f64::from(i) * 8e-4).collect();
    let d = closed_form_data(&base, times.clone(), 1e-9);
    let micro = Dataset::new(
        "um.csv",
        DataKind::Transient,
        times,
        vec![Series {
            name: "displacement_m".into(),
            values: d.series()[0].values.iter().map(|y| y * 1e6).collect(),
            sigma: None,
        }],
    )
    .unwrap();
    let free = [Free::new("material.thermal_conductivity", None, &base).unwrap()];
    let spec = ModelSpec::new(base, SolverSettings::of(SolverChoice::Analytic));
    let r = fit(
        &spec,
        &free,
        &[micro],
        &FitOptions {
            starts: 1,
            ..FitOptions::default()
        },
    )
    .unwrap();
    assert!(
        r.warnings
            .iter()
            .any(|w| w.contains("um.csv") && w.contains("displacement_m") && w.contains("µm")),
        "{:?}",
        r.warnings
    );
}

fn csv_error(text: &str) -> String {
    let e = Dataset::from_csv_str("d.csv", text, &etact_fit::DataOptions::default()).unwrap_err();
    assert!(e.is_input(), "{e}");
    let m = e.to_string();
    assert!(!m.contains('\n') && m.starts_with("d.csv: "), "{m}");
    m
}

#[test]
fn bad_data_is_refused_with_one_line_naming_the_fault() {
    let cases: [(&str, &[&str]); 11] = [
        (
            "time_s,displacement_m\n0,0\n1e-3,1e-6\n1e-3,2e-6\n",
            &["time_s", "repeats", "row 3"],
        ),
        (
            "time_s,displacement_m\n0,0\n2e-3,1e-6\n1e-3,2e-6\n",
            &["time_s", "increase", "row 3"],
        ),
        (
            "time_s,displacement_m\n0,0\n1e-3,NaN\n",
            &["displacement_m", "not a finite number"],
        ),
        (
            "time_s,displacement_m\n0,0\n1e-3,abc\n",
            &["`abc` is not a number"],
        ),
        ("t,displacement_m\n0,0\n", &["no axis column", "time_s"]),
        ("time_s\n0\n1e-3\n", &["no output to fit", "displacement_m"]),
        (
            "time_s,displacment_m\n0,0\n",
            &["unknown column `displacment_m`", "displacement_m"],
        ),
        (
            "time_s,displacement_m,sigma_force_N\n0,0,1\n",
            &["sigma_force_N", "no column `force_N`"],
        ),
        (
            "time_s,displacement_m,sigma_displacement_m\n0,0,0\n",
            &["sigma_displacement_m", "> 0"],
        ),
        ("time_s,displacement_m\n0,0,1\n", &["line 2 has 3 fields"]),
        ("voltage_V,displacement_m\n-1,0\n", &["voltage_V", "> 0"]),
    ];
    for (text, needles) in cases {
        let m = csv_error(text);
        for n in needles {
            assert!(m.contains(n), "{text:?}: {m}");
        }
    }
    // A file of simulate's own columns reads (its phase column is passed over).
    let ok = Dataset::from_csv_str(
        "s.csv",
        "time_s,phase,displacement_m\n0,heating,0\n1e-3,heating,1e-7\n",
        &Default::default(),
    )
    .unwrap();
    assert_eq!(ok.series().len(), 1);
    // An unknown frequency-response output.
    let options = etact_fit::DataOptions {
        frequency_output: "stroke".into(),
        ..Default::default()
    };
    let e = Dataset::from_csv_str("f.csv", "frequency_Hz,magnitude\n1,1\n", &options).unwrap_err();
    assert!(e.to_string().contains("`stroke`"), "{e}");
}

#[test]
fn bad_keys_and_bounds_are_refused() {
    let base = Params::paper_v();
    type Case<'a> = (&'a str, Option<(f64, f64)>, &'a str);
    let cases: [Case; 6] = [
        (
            "material.conductivity",
            None,
            "unknown key `material.conductivity`",
        ),
        ("geometry.shape", None, "`geometry.shape` is not a number"),
        ("geometry.beam_pairs", None, "is a count"),
        ("geometry.hot_arm_width", None, "no geometry.hot_arm_width"),
        ("material.resistivity", Some((2.0, 1.0)), "LO < HI"),
        ("drive.load_force", None, "give the bounds"),
    ];
    for (key, bounds, needle) in cases {
        let e = Free::new(key, bounds, &base).unwrap_err();
        assert!(e.is_input() && e.to_string().contains(needle), "{key}: {e}");
    }
    let times: Vec<f64> = vec![1e-3];
    let d = closed_form_data(&base, times, 1e-9);
    let free = [
        Free::new("material.resistivity", None, &base).unwrap(),
        Free::new("material.thermal_conductivity", None, &base).unwrap(),
    ];
    let spec = ModelSpec::new(base, SolverSettings::of(SolverChoice::Analytic));
    let e = fit(
        &spec,
        &free,
        std::slice::from_ref(&d),
        &FitOptions::default(),
    )
    .unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("more points than keys"),
        "{e}"
    );
    let twice = [free[0].clone(), free[0].clone()];
    let e = fit(&spec, &twice, &[d], &FitOptions::default()).unwrap_err();
    assert!(e.to_string().contains("named twice"), "{e}");
}

#[test]
fn a_frequency_response_is_not_fitted_with_the_corotational_frame() {
    let base = Params::paper_v();
    let data = Dataset::from_csv_str(
        "bode.csv",
        "frequency_Hz,magnitude\n10,1e-6\n100,1e-6\n1000,5e-7\n",
        &etact_fit::DataOptions::default(),
    )
    .unwrap();
    let free = [Free::new("material.thermal_conductivity", None, &base).unwrap()];
    let mut spec = ModelSpec::new(base, SolverSettings::of(SolverChoice::Analytic));
    spec.mechanics = etact::MechanicsChoice::Nonlinear;
    let e = fit(&spec, &free, &[data], &FitOptions::default()).unwrap_err();
    assert!(
        e.is_input()
            && e.to_string().contains("bode.csv")
            && e.to_string().contains("no small-signal response"),
        "{e}"
    );
}
