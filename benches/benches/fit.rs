//! Speed of a fit: three keys to a 1000-point transient of the displacement, by the
//! closed form (constant properties) and by the finite volumes with the single-crystal
//! silicon laws, one start each, from the same offset start.
//!
//! Targets (issue 28): < 1 s with the closed form, < 60 s with the FV and laws.

// criterion_group! generates public functions without documentation.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use etact::actuator::laws::{Preset, TemperatureDependence};
use etact::{Medium, Params, SolverChoice, SolverSettings};
use etact_fit::{DataKind, Dataset, FitOptions, Free, ModelSpec, Series, fit};

/// The Table 2 V in air, with the laws or without.
fn design(laws: bool) -> Params {
    let mut p = Params::paper_v();
    p.environment.medium = Medium::Air;
    if laws {
        p.material.temperature_dependence = Some(TemperatureDependence {
            preset: Some(Preset::SingleCrystalSilicon),
            ..TemperatureDependence::default()
        });
    }
    p
}

/// A noise-free 1000-point transient of the displacement of `truth`, 1 nm uncertainty.
fn data(truth: &ModelSpec) -> Dataset {
    let times: Vec<f64> = (1..=1000).map(|i| f64::from(i) * 16e-6).collect();
    let series = |values| Series {
        name: "displacement_m".into(),
        values,
        sigma: Some(vec![1e-9; 1000]),
    };
    let probe = Dataset::new(
        "p",
        DataKind::Transient,
        times.clone(),
        vec![series(vec![0.0; 1000])],
    )
    .unwrap();
    let y = truth
        .predict(&[], &[], &[probe])
        .unwrap()
        .remove(0)
        .remove(0);
    Dataset::new("step", DataKind::Transient, times, vec![series(y)]).unwrap()
}

fn case(laws: bool) -> (ModelSpec, Vec<Free>, Dataset) {
    let solver = SolverSettings::of(if laws {
        SolverChoice::Fv
    } else {
        SolverChoice::Analytic
    });
    let truth = design(laws);
    let d = data(&ModelSpec::new(truth.clone(), solver.clone()));
    let mut base = truth;
    base.material.thermal_conductivity *= 1.2;
    base.material.resistivity *= 0.8;
    base.geometry.air_gap *= 1.3;
    let keys = [
        "material.thermal_conductivity",
        "material.resistivity",
        "geometry.air_gap",
    ];
    let free = keys
        .iter()
        .map(|k| Free::new(k, None, &base).unwrap())
        .collect();
    (ModelSpec::new(base, solver), free, d)
}

fn fits(c: &mut Criterion) {
    let options = FitOptions {
        starts: 1,
        ..FitOptions::default()
    };
    let mut g = c.benchmark_group("fit_3_keys_1000_points");
    g.sample_size(10);
    for (name, laws) in [("closed_form", false), ("fv_silicon_laws", true)] {
        let (spec, free, d) = case(laws);
        let data = [d];
        g.bench_function(name, |b| {
            b.iter(|| {
                let r = fit(&spec, &free, &data, &options).unwrap();
                assert!(r.converged);
                black_box(r.parameters[0].value)
            });
        });
    }
    g.finish();
}

criterion_group!(benches, fits);
criterion_main!(benches);
