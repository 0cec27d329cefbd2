//! Speed of the closed-form model: the summary of one design (eigenvalues,
//! coefficients, steady state, rise time) and simulated curves of 10³ and 10⁵ points
//! (every output column, mechanics included).
//!
//! The summaries: the paper's V and Z on the fast path (the half problem, the default),
//! the same through the general route (the whole chain), the line beam, and the
//! asymmetric four-segment chain of `etact-reference` in vacuum (one loss: the λ route)
//! and in air (a loss per segment: the μ route).
//!
//! Targets: summary under 100 µs (the asymmetric chain too); a 10⁵-point curve under
//! 50 ms.
//!
//! `frequency_response`: the small-signal transfer at 1000 log-spaced frequencies
//! (1 Hz–1 MHz) of the Table 2 V in vacuum, by the closed form (target < 5 ms) and by the
//! finite volumes on the default grid (target < 50 ms), the model built beforehand; and
//! the sweeps' displacement cut-off of one design by the closed form.

// criterion_group! generates public functions without documentation.
#![allow(missing_docs)]

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use etact_actuator::{Design, Medium};
use etact_actuator::{Mechanics, ThermalModel, Trajectory};
use etact_analytic::{AnalyticModel, AnalyticOptions, SeriesRoute};
use etact_reference::{LINE_VACUUM, V_VACUUM, Z_AIR, asymmetric_chain, fig5_times};

fn summary(c: &mut Criterion) {
    let mut g = c.benchmark_group("analytic_summary");
    for case in [V_VACUUM, Z_AIR] {
        let design = case.design();
        g.bench_function(format!("{:?}_{:?}", case.shape, case.medium), |b| {
            b.iter(|| {
                let m = AnalyticModel::new(black_box(&design)).unwrap();
                black_box(m.summary(10).unwrap())
            });
        });
    }
    g.finish();
}

fn chain_summary(c: &mut Criterion) {
    let mut g = c.benchmark_group("analytic_summary_chain");
    let general = AnalyticOptions {
        route: SeriesRoute::Chain,
        ..AnalyticOptions::default()
    };
    let cases: [(&str, Design, AnalyticOptions); 5] = [
        ("V_Vacuum_general", V_VACUUM.design(), general),
        ("Z_Air_general", Z_AIR.design(), general),
        (
            "line_Vacuum",
            LINE_VACUUM.design(),
            AnalyticOptions::default(),
        ),
        (
            "asymmetric4_Vacuum",
            asymmetric_chain(Medium::Vacuum),
            AnalyticOptions::default(),
        ),
        (
            "asymmetric4_Air_per_segment",
            asymmetric_chain(Medium::Air),
            AnalyticOptions::default(),
        ),
    ];
    for (name, design, options) in cases {
        g.bench_function(name, |b| {
            b.iter(|| {
                let m = AnalyticModel::with_options(black_box(&design), options).unwrap();
                black_box(m.summary(10).unwrap())
            });
        });
    }
    g.finish();
}

fn curve(c: &mut Criterion) {
    let mut g = c.benchmark_group("analytic_curve");
    g.sample_size(20);
    let design = V_VACUUM.design();
    let mech = Mechanics::closed_form(&design);
    let ambient = design.params.environment.ambient_temperature;
    for n in [1_000usize, 100_000] {
        let times = fig5_times(n);
        g.bench_function(format!("simulate_{n}_points"), |b| {
            b.iter(|| {
                let m = AnalyticModel::new(&design).unwrap();
                let s = m.transient(black_box(&times)).unwrap().samples;
                black_box(Trajectory::from_samples(&s, &mech, ambient))
            });
        });
    }
    g.finish();
}

fn frequency_response(c: &mut Criterion) {
    use criterion::BatchSize;
    let design = V_VACUUM.design();
    let f: Vec<f64> = (0..1000)
        .map(|i| 10f64.powf(6.0 * i as f64 / 999.0))
        .collect();
    let mut g = c.benchmark_group("frequency_response");
    // A fresh model per iteration (built untimed): what is kept per model (the closed
    // form's location of the largest rise, the finite volumes' linear system) is timed
    // once per call, as a first call pays it.
    g.bench_function("analytic_1000", |b| {
        b.iter_batched(
            || AnalyticModel::new(&design).unwrap(),
            |a| black_box(a.transfer(black_box(&f)).unwrap()),
            BatchSize::SmallInput,
        );
    });
    g.bench_function("fv_1000", |b| {
        b.iter_batched(
            || etact_fv::FvSolver::new(&design, &etact_fv::FvOptions::default()).unwrap(),
            |v| black_box(v.transfer(black_box(&f)).unwrap()),
            BatchSize::SmallInput,
        );
    });
    // The sweeps' cutoff_frequency_Hz and phase_at_cutoff_deg of one design, the model
    // built untimed.
    g.bench_function("stroke_cutoff_analytic", |b| {
        b.iter_batched(
            || AnalyticModel::new(&design).unwrap(),
            |a| black_box(etact_actuator::stroke_cutoff(&a).unwrap()),
            BatchSize::SmallInput,
        );
    });
    g.finish();
}

criterion_group!(benches, summary, chain_summary, curve, frequency_response);
criterion_main!(benches);
