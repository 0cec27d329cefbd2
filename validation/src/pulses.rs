//! Periodic driving: a pulse train by both solvers, the accumulation of heat cycle by
//! cycle towards the periodic steady state, and the maximum operating frequency against
//! beam length.

use std::time::Instant;

use etact_actuator::{
    CycleRow, Mechanics, Medium, Params, Schedule, Shape, Trajectory, cycle_times, max_frequency,
    uniform_times,
};
use etact_analytic::AnalyticModel;
use etact_fv::{FvOptions, FvSolver};

use crate::cases::{self, medium_name, shape_name};
use crate::doc::Document;
use crate::error::ValidationError;
use crate::fig5::{DISPLACEMENT_LIMIT_REL, TEMPERATURE_LIMIT_K, verdict};
use crate::output::{Csv, OutDir};
use crate::plot::{
    BLUE, Chart, GREEN, Legend, ORANGE, RED, Series, Stroke, light, push_analytic_fv_pair,
    write_figure,
};
use crate::{Criterion, Resolution};

/// Period T of the pulse train \[s\].
pub(crate) const PERIOD: f64 = 2e-3;
/// Duty cycle D of the pulse train.
pub(crate) const DUTY: f64 = 0.5;
/// Number of pulses.
pub(crate) const CYCLES: u32 = 20;
/// Largest acceptable residual displacement at the end of each cooling, as a fraction
/// of the stroke, for the maximum operating frequency.
pub(crate) const RESIDUAL_FRACTION: f64 = 0.05;
/// Beam-length range of the maximum-frequency sweep \[m\].
const LB_RANGE: (f64, f64) = (100e-6, 400e-6);

fn analytic_err(case: &str) -> impl Fn(etact_analytic::AnalyticError) -> ValidationError + '_ {
    move |source| ValidationError::Analytic {
        case: case.to_string(),
        source,
    }
}

fn fv_err(case: &str) -> impl Fn(etact_fv::FvError) -> ValidationError + '_ {
    move |source| ValidationError::Fv {
        case: case.to_string(),
        source,
    }
}

/// Both solvers on one pulse train.
struct PulseRun {
    medium: Medium,
    analytic: Trajectory,
    fv: Trajectory,
    steady_displacement: f64,
    fv_ms: f64,
    steps: u64,
    integrations: u64,
}

/// The maximum deviations of a pulse-train run: (|ΔT| at the shuttle centre \[K\],
/// |Δy| / y_steady).
pub(crate) fn pulse_differences(a: &Trajectory, f: &Trajectory, y_steady: f64) -> (f64, f64) {
    let max = |x: &[f64], y: &[f64]| {
        x.iter()
            .zip(y)
            .fold(0.0_f64, |m, (p, q)| m.max((p - q).abs()))
    };
    (
        max(&a.shuttle_mid_rise_k, &f.shuttle_mid_rise_k),
        max(&a.displacement_m, &f.displacement_m) / y_steady.abs(),
    )
}

fn run_pulses(shape: Shape, medium: Medium, samples: usize) -> Result<PulseRun, ValidationError> {
    let case = format!(
        "pulse train, {} shape, {}",
        shape_name(shape),
        medium_name(medium)
    );
    let params = Params::paper_case(shape, medium);
    let design = cases::design(&case, &params)?;
    let schedule = Schedule::pulse_train(PERIOD, DUTY, CYCLES);
    let times = uniform_times(f64::from(CYCLES) * PERIOD, samples);
    let mechanics = Mechanics::closed_form(&design);
    let mut model = cases::model(&case, &params)?;
    let a = model
        .samples_with(&schedule, &times)
        .map_err(analytic_err(&case))?;
    let start = Instant::now();
    let solver = FvSolver::new(&design, &FvOptions::default()).map_err(fv_err(&case))?;
    let (f, stats) = solver
        .solve_cvode_schedule(&schedule, &times)
        .map_err(fv_err(&case))?;
    let fv_ms = start.elapsed().as_secs_f64() * 1e3;
    Ok(PulseRun {
        medium,
        analytic: Trajectory::from_samples(&a, &mechanics),
        fv: Trajectory::from_samples(&f, &mechanics),
        steady_displacement: mechanics.displacement(&model.steady_segment_rise()),
        fv_ms,
        steps: stats.steps,
        integrations: stats.integrations,
    })
}

/// Builds the three sections, writes their SVG and CSV files and returns the
/// pulse-train criteria.
pub(crate) fn build(
    resolution: Resolution,
    out: &mut OutDir,
    doc: &mut Document,
) -> Result<Vec<Criterion>, ValidationError> {
    let criteria = pulse_train(resolution, out, doc)?;
    accumulation(out, doc)?;
    frequency(resolution, out, doc)?;
    Ok(criteria)
}

fn pulse_train(
    resolution: Resolution,
    out: &mut OutDir,
    doc: &mut Document,
) -> Result<Vec<Criterion>, ValidationError> {
    let samples = match resolution {
        Resolution::Full => 2001,
        Resolution::Reduced => 401,
    };
    doc.heading(1, "Pulse train — analytical model against finite volumes");
    doc.para(format!(
        "The paper's Table 2 V actuator driven by {CYCLES} rectangular pulses of U = 5 V, period \
         T = {} ms, duty D = {DUTY} (on 0–1 ms of every period), in vacuum and in air. Dashed: the \
         closed-form series, each mode carried from switch to switch by its exact exponential \
         update (no re-summation from t = 0). Solid: the finite-volume solution integrated by CVODE \
         on the default grid, stopped exactly at each of the {} switches and restarted there with \
         the new source. Differences over all {samples} equally spaced samples of the {} ms; the \
         limits are those of Fig. 5.",
        PERIOD * 1e3,
        2 * CYCLES - 1,
        f64::from(CYCLES) * PERIOD * 1e3,
    ));
    let runs = [
        run_pulses(Shape::V, Medium::Vacuum, samples)?,
        run_pulses(Shape::V, Medium::Air, samples)?,
    ];
    let mut criteria = Vec::new();
    let mut rows = Vec::new();
    for run in &runs {
        let m = medium_name(run.medium);
        let (dt, dy) = pulse_differences(&run.analytic, &run.fv, run.steady_displacement);
        let (ok_t, ok_y) = (dt < TEMPERATURE_LIMIT_K, dy < DISPLACEMENT_LIMIT_REL);
        criteria.push(Criterion {
            name: format!(
                "Pulse train, V shape, {m}: max |ΔT_analytic − ΔT_FV| at the shuttle centre"
            ),
            measured: dt,
            limit: TEMPERATURE_LIMIT_K,
            limit_text: format!("< {TEMPERATURE_LIMIT_K} K"),
            unit: "K".into(),
            passed: ok_t,
        });
        criteria.push(Criterion {
            name: format!("Pulse train, V shape, {m}: max |y_analytic − y_FV| / y_steady"),
            measured: dy,
            limit: DISPLACEMENT_LIMIT_REL,
            limit_text: format!("< {DISPLACEMENT_LIMIT_REL:e} (0.1 % of y_steady)"),
            unit: "".into(),
            passed: ok_y,
        });
        rows.push(vec![
            m.to_string(),
            format!("{dt:.2e}"),
            format!("{:.2e}", dy * 100.0),
            format!("{} / {} / {:.0} ms", run.steps, run.integrations, run.fv_ms),
            verdict(ok_t && ok_y),
        ]);
    }
    for (letter, temperature) in [("a", true), ("b", false)] {
        let name = format!("pulse_{letter}");
        let time_s = runs[0].analytic.time_s.clone();
        let mut csv = Csv::default().column("time_s", time_s.clone());
        let mut series = Vec::new();
        for run in &runs {
            let m = medium_name(run.medium);
            let color = if run.medium == Medium::Vacuum {
                BLUE
            } else {
                RED
            };
            let (a, f, scale, unit) = if temperature {
                (
                    &run.analytic.shuttle_mid_rise_k,
                    &run.fv.shuttle_mid_rise_k,
                    1.0,
                    "rise_K",
                )
            } else {
                (
                    &run.analytic.displacement_m,
                    &run.fv.displacement_m,
                    1e6,
                    "displacement_m",
                )
            };
            csv = push_analytic_fv_pair(&mut series, csv, m, &time_s, (a, f), scale, unit, color);
        }
        let what = if temperature {
            "shuttle-centre temperature rise"
        } else {
            "shuttle displacement"
        };
        let chart = Chart {
            file: format!("{name}.svg"),
            title: format!(
                "Pulse train ({CYCLES} × {} ms, D = {DUTY}): {what}, V shape",
                PERIOD * 1e3
            ),
            x_label: "time t [ms]".into(),
            y_label: if temperature {
                "shuttle-centre rise ΔT [K]".into()
            } else {
                "shuttle displacement y [µm]".into()
            },
            series,
            legend: Legend::AboveRight,
        };
        doc.push(write_figure(
            out,
            &chart,
            (720, 440),
            &csv,
            format!(
                "Pulse train ({letter}). {what} of the V actuator; dashed analytical, wide solid FV (CVODE)."
            ),
        )?);
    }
    doc.table(
        &[
            "medium",
            "max |ΔT diff| [K]",
            "max |y diff| [% of steady]",
            "CVODE steps / integrations / FV time",
            "within Fig. 5 limits",
        ],
        rows,
    );
    doc.para(
        "In vacuum the slowest mode decays with τ1 ≈ 1 ms, comparable to the 1 ms off-time, so each \
         pulse starts from a warmer actuator than the last and the peaks climb over the first few \
         cycles; in air the substrate loss shortens τ1 and the actuator nearly returns to rest \
         between pulses. The two solvers share only the 1-D physics and the mechanics, so their \
         agreement over 39 switches checks the modal updates of the series and CVODE's stops and \
         restarts together.",
    );
    Ok(criteria)
}

/// Per-cycle rows and the periodic steady state of one case by the analytical model,
/// and the periodic steady state by finite volumes.
struct Accumulation {
    medium: Medium,
    rows: Vec<CycleRow>,
    periodic: CycleRow,
    fv_periodic: CycleRow,
}

fn accumulate(medium: Medium) -> Result<Accumulation, ValidationError> {
    let case = format!("accumulation, V shape, {}", medium_name(medium));
    let params = Params::paper_case(Shape::V, medium);
    let design = cases::design(&case, &params)?;
    let mech = Mechanics::closed_form(&design);
    let mut model = cases::model(&case, &params)?;
    let schedule = Schedule::pulse_train(PERIOD, DUTY, CYCLES);
    let s = model
        .samples_with(&schedule, &cycle_times(PERIOD, DUTY, CYCLES as usize))
        .map_err(analytic_err(&case))?;
    let rows = s
        .chunks(2)
        .map(|c| CycleRow::new(&c[0], &c[1], &mech))
        .collect();
    let p = model.periodic(PERIOD, DUTY).map_err(analytic_err(&case))?;
    let solver = FvSolver::new(&design, &FvOptions::default()).map_err(fv_err(&case))?;
    let q = solver.periodic(PERIOD, DUTY).map_err(fv_err(&case))?;
    Ok(Accumulation {
        medium,
        rows,
        periodic: CycleRow::new(&p.peak, &p.residual, &mech),
        fv_periodic: CycleRow::new(&q.peak, &q.residual, &mech),
    })
}

fn accumulation(out: &mut OutDir, doc: &mut Document) -> Result<(), ValidationError> {
    doc.heading(1, "Heat accumulation and the periodic steady state");
    doc.para(format!(
        "The same pulse train: the beam-mean rise at the end of each on-time (peak, circles) and \
         at the end of each period (residual, lighter circles), cycle by cycle, from the analytical model. Dashed: the periodic steady state computed \
         directly (a geometric series per mode, no cycles simulated); wide solid: the same from \
         the finite-volume modes. The distance from the periodic state shrinks by e^(−T/τ1) per \
         cycle. The residual that remains is the static offset of periodic operation at T = {} ms.",
        PERIOD * 1e3
    ));
    let cases = [accumulate(Medium::Vacuum)?, accumulate(Medium::Air)?];
    let index: Vec<f64> = (1..=CYCLES).map(f64::from).collect();
    let mut csv = Csv::default().column("cycle", index.clone());
    let mut series = Vec::new();
    let mut table = Vec::new();
    let span = (0.5, f64::from(CYCLES) + 0.5);
    for c in &cases {
        let m = medium_name(c.medium);
        let color = if c.medium == Medium::Vacuum {
            BLUE
        } else {
            RED
        };
        let peak: Vec<f64> = c.rows.iter().map(|r| r.peak_beam_mean_rise_k).collect();
        let res: Vec<f64> = c.rows.iter().map(|r| r.residual_beam_mean_rise_k).collect();
        let n = index.len();
        for (label, level, fv_level, values, tint) in [
            (
                "peak",
                c.periodic.peak_beam_mean_rise_k,
                c.fv_periodic.peak_beam_mean_rise_k,
                &peak,
                0.0,
            ),
            (
                "residual",
                c.periodic.residual_beam_mean_rise_k,
                c.fv_periodic.residual_beam_mean_rise_k,
                &res,
                0.45,
            ),
        ] {
            let col = light(color, tint);
            // One legend entry per marker series and one for each kind of level line.
            let first = c.medium == Medium::Vacuum && label == "peak";
            series.push(Series::new(
                if first { "periodic state, FV" } else { "" },
                vec![(span.0, fv_level), (span.1, fv_level)],
                light(col, 0.6),
                Stroke::Wide,
            ));
            series.push(Series::new(
                if first {
                    "periodic state, analytical"
                } else {
                    ""
                },
                vec![(span.0, level), (span.1, level)],
                col,
                Stroke::Dashed,
            ));
            series.push(Series::new(
                format!("{m}, {label} per cycle"),
                index.iter().copied().zip(values.iter().copied()).collect(),
                col,
                Stroke::Markers,
            ));
            csv = csv
                .column(&format!("{m}_{label}_beam_mean_rise_K"), values.clone())
                .column(
                    &format!("{m}_periodic_{label}_beam_mean_rise_K"),
                    vec![level; n],
                )
                .column(
                    &format!("{m}_fv_periodic_{label}_beam_mean_rise_K"),
                    vec![fv_level; n],
                );
        }
        let last = c.rows.last().expect("cycles ≥ 1");
        let within = c
            .rows
            .iter()
            .position(|r| {
                (r.peak_beam_mean_rise_k - c.periodic.peak_beam_mean_rise_k).abs()
                    <= 0.01 * c.periodic.peak_beam_mean_rise_k.abs()
            })
            .map_or("—".to_string(), |i| (i + 1).to_string());
        table.push(vec![
            m.to_string(),
            format!("{:.3}", c.rows[0].peak_beam_mean_rise_k),
            format!(
                "{:.4} / {:.4}",
                c.periodic.peak_beam_mean_rise_k, c.fv_periodic.peak_beam_mean_rise_k
            ),
            format!(
                "{:.4} / {:.4}",
                c.periodic.residual_beam_mean_rise_k, c.fv_periodic.residual_beam_mean_rise_k
            ),
            format!(
                "{:.2e}",
                (last.residual_beam_mean_rise_k - c.periodic.residual_beam_mean_rise_k).abs()
            ),
            within,
            format!("{:.4}", c.periodic.residual_displacement_m * 1e6),
        ]);
    }
    let chart = Chart {
        file: "accumulation.svg".into(),
        title: format!(
            "Accumulation: beam-mean rise per cycle, V shape, T = {} ms, D = {DUTY}",
            PERIOD * 1e3
        ),
        x_label: "cycle".into(),
        y_label: "beam-mean rise ΔT [K]".into(),
        series,
        legend: Legend::MiddleRight,
    };
    doc.push(write_figure(
        out,
        &chart,
        (720, 480),
        &csv,
        "Accumulation. Per-cycle peak and residual beam-mean rise (markers) and the \
                  periodic steady state (dashed analytical, wide solid FV)."
            .into(),
    )?);
    doc.table(
        &[
            "medium",
            "cycle 1 peak [K]",
            "periodic peak [K] analytic / FV",
            "periodic residual [K] analytic / FV",
            "cycle 20 residual − periodic [K]",
            "first cycle within 1 % of the periodic peak",
            "static offset y [µm]",
        ],
        table,
    );
    Ok(())
}

/// Sets the beam length Lb \[m\] of a Z design through its half span L0 = Lb − L2,
/// keeping the offset L2 and the ratio L3/L0 of the paper's Z beam.
fn set_z_beam_length(p: &mut Params, lb: f64) {
    let g = &mut p.geometry;
    let ratio = g.z_shuttle_segment.map_or(0.5, |l3| l3 / g.half_span);
    g.half_span = lb - g.offset;
    g.z_shuttle_segment = Some(ratio * g.half_span);
}

fn params_at(shape: Shape, medium: Medium, lb: f64) -> Params {
    let mut p = Params::paper_case(shape, medium);
    match shape {
        Shape::V => cases::set_v_beam_length(&mut p, lb),
        Shape::Z => set_z_beam_length(&mut p, lb),
    }
    p
}

/// Highest pulse frequency \[Hz\] at duty D for which the residual displacement of the
/// periodic steady state stays ≤ `RESIDUAL_FRACTION` of the stroke, by the analytical
/// periodic state.
pub(crate) fn analytic_max_frequency(model: &mut AnalyticModel) -> Result<f64, ValidationError> {
    let mech = model.mechanics().clone();
    let stroke = mech.free_displacement(&model.steady_segment_rise());
    let tau1 = model.time_constants(1)[0];
    let f = max_frequency(tau1, RESIDUAL_FRACTION, |period| {
        let p = model.periodic(period, DUTY)?;
        Ok(mech.free_displacement(&p.residual.segment_rise) / stroke)
    })
    .map_err(analytic_err("max frequency"))?;
    Ok(f.unwrap_or(f64::INFINITY))
}

/// The same by the finite-volume periodic state.
pub(crate) fn fv_max_frequency(
    solver: &FvSolver,
    mech: &Mechanics,
) -> Result<f64, ValidationError> {
    let stroke = mech.free_displacement(&solver.steady_state().sample.segment_rise);
    let tau1 = 1.0 / solver.decay_rates().map_err(fv_err("max frequency"))?[0];
    let f = max_frequency(tau1, RESIDUAL_FRACTION, |period| {
        let p = solver.periodic(period, DUTY)?;
        Ok(mech.free_displacement(&p.residual.segment_rise) / stroke)
    })
    .map_err(fv_err("max frequency"))?;
    Ok(f.unwrap_or(f64::INFINITY))
}

fn frequency(
    resolution: Resolution,
    out: &mut OutDir,
    doc: &mut Document,
) -> Result<(), ValidationError> {
    // Beam lengths of the analytical curve, and every `stride`-th of them by FV.
    let (n, stride) = match resolution {
        Resolution::Full => (16, 5),
        Resolution::Reduced => (4, 3),
    };
    let lbs: Vec<f64> = (0..n)
        .map(|k| LB_RANGE.0 + (LB_RANGE.1 - LB_RANGE.0) * k as f64 / (n - 1) as f64)
        .collect();
    let fv_index: Vec<usize> = (0..n).step_by(stride).collect();
    let fv_lbs: Vec<f64> = fv_index.iter().map(|&k| lbs[k]).collect();
    doc.heading(1, "Maximum operating frequency against beam length");
    doc.para(format!(
        "The highest pulse frequency at duty D = {DUTY} for which the actuator still returns \
         close to rest: the residual displacement at the end of each cooling, in the periodic \
         steady state, stays at or below {:.0} % of the stroke (the steady displacement of a long \
         step at the same 5 V). Computed from the analytical periodic state (geometric series per \
         mode) by bisection on log f; markers: the same criterion from the finite-volume modes on \
         the default grid. The paper's Table 2 cross-section and shuttle, the beam length varied \
         at constant offset L2 (V: L0 = √(Lb² − L2²); Z: L0 = Lb − L2, L3 = L0/2).",
        RESIDUAL_FRACTION * 100.0
    ));
    let mut csv = Csv::default().column("beam_length_m", lbs.clone());
    let mut fv_csv_cols = Vec::new();
    let mut series = Vec::new();
    let mut table = Vec::new();
    let colors = [[BLUE, GREEN], [RED, ORANGE]];
    for (mi, medium) in [Medium::Vacuum, Medium::Air].into_iter().enumerate() {
        for (si, shape) in [Shape::V, Shape::Z].into_iter().enumerate() {
            let color = colors[mi][si];
            let label = format!("{}, {}", shape_name(shape), medium_name(medium));
            let mut f = Vec::with_capacity(n);
            for &lb in &lbs {
                let case = format!("max frequency, {label}, Lb = {:.1} µm", lb * 1e6);
                let mut model = cases::model(&case, &params_at(shape, medium, lb))?;
                f.push(analytic_max_frequency(&mut model)?);
            }
            let mut fv = Vec::with_capacity(fv_lbs.len());
            for &lb in &fv_lbs {
                let case = format!("max frequency (FV), {label}, Lb = {:.1} µm", lb * 1e6);
                let p = params_at(shape, medium, lb);
                let design = cases::design(&case, &p)?;
                let solver =
                    FvSolver::new(&design, &FvOptions::default()).map_err(fv_err(&case))?;
                fv.push(fv_max_frequency(&solver, &Mechanics::closed_form(&design))?);
            }
            let worst_rel = fv_index
                .iter()
                .zip(&fv)
                .map(|(&k, &x)| ((x - f[k]) / f[k]).abs())
                .fold(0.0_f64, f64::max);
            let (f_lo, f_hi) = (f[0], f[n - 1]);
            table.push(vec![
                label.clone(),
                format!("{:.1}", f_lo),
                format!("{:.1}", f_hi),
                format!("{:.2}", (f_lo / f_hi).log(LB_RANGE.1 / LB_RANGE.0)),
                format!("{:.1e}", worst_rel * 100.0),
            ]);
            series.push(Series::new(
                format!("{label}, analytical"),
                lbs.iter().zip(&f).map(|(l, v)| (l * 1e6, *v)).collect(),
                color,
                Stroke::Solid,
            ));
            series.push(Series::new(
                format!("{label}, FV"),
                fv_lbs.iter().zip(&fv).map(|(l, v)| (l * 1e6, *v)).collect(),
                color,
                Stroke::Markers,
            ));
            let col = format!(
                "{}_{}_max_frequency_Hz",
                shape_name(shape),
                medium_name(medium)
            );
            csv = csv.column(&col, f);
            fv_csv_cols.push((format!("{col}_fv"), fv));
        }
    }
    let mut fv_csv = Csv::default().column("beam_length_m", fv_lbs.clone());
    for (name, v) in fv_csv_cols {
        fv_csv = fv_csv.column(&name, v);
    }
    let chart = Chart {
        file: "max_frequency.svg".into(),
        title: format!(
            "Maximum pulse frequency (residual ≤ {:.0} % of stroke, D = {DUTY})",
            RESIDUAL_FRACTION * 100.0
        ),
        x_label: "beam length Lb [µm]".into(),
        y_label: "maximum frequency f [Hz]".into(),
        series,
        legend: Legend::UpperRight,
    };
    out.write("max_frequency_fv.csv", fv_csv.render().as_bytes())?;
    doc.push(write_figure(
        out,
        &chart,
        (720, 480),
        &csv,
        "Maximum operating frequency. Lines analytical, markers FV (their values in \
                  max_frequency_fv.csv)."
            .into(),
    )?);
    doc.table(
        &[
            "case",
            "f at 100 µm [Hz]",
            "f at 400 µm [Hz]",
            "slope −d ln f / d ln Lb",
            "max |FV − analytical| [%]",
        ],
        table,
    );
    doc.para(
        "The slowest mode sets the limit. In vacuum its time constant grows only a little faster \
         than Lb (slope ≈ 1.2, not the 2 of a bare rod): the wide shuttle stores most of the heat \
         and the beams conduct it to the anchors, a lumped capacitance discharged through a \
         resistance ∝ Lb. V and Z beams of equal Lb share the thermal problem, and the residual \
         fraction of their displacement differs by well under 1 %, so their limits nearly \
         coincide. In air the substrate loss ε bounds the time constant by 1/ε however long the \
         beam, so the curves flatten (slope ≈ 0.4) and a 400 µm beam in air can be pulsed about \
         five times faster than in vacuum. The FV limits agree with the analytical ones to the \
         percentages of the last column (≤ 0.002 %).",
    );
    Ok(())
}
