//! The frequency response: Bode plots of the displacement under a small sinusoidal drive
//! about the DC voltage, the −3 dB cut-off, the closed form against the finite volumes
//! (each in its own frequency domain), the U's zero, and the laws of single-crystal
//! silicon linearised about the DC state against the constant-property closed form.

use etact_actuator::{
    FrequencyResponse, Medium, Params, Preset, Shape, TemperatureDependence, ThermalModel,
};

use crate::Criterion;
use crate::cases;
use crate::doc::Document;
use crate::error::{InCase, ValidationError};
use crate::output::{Csv, OutDir};
use crate::plot::{BLUE, Chart, GREEN, Legend, ORANGE, RED, Series, Stroke, write_figure};

/// Log-spaced frequencies over 1 Hz…1 MHz, `per_decade` a decade.
fn frequencies(per_decade: usize) -> Vec<f64> {
    let n = 6 * per_decade + 1;
    (0..n)
        .map(|i| 10f64.powf(6.0 * i as f64 / (n - 1) as f64))
        .collect()
}

/// Index of the displacement among the outputs.
const DISPLACEMENT: usize = 4;
/// The agreement of the two solvers' cut-offs the report asks for (relative).
const CUTOFF_LIMIT: f64 = 1e-4;
/// The agreement of their magnitudes up to 100 kHz (relative); above, the anchors'
/// thermal boundary layer √(2D/ω) (5 µm at 1 MHz) spans few cells of the default grid.
const MAGNITUDE_LIMIT: f64 = 1e-4;
/// The agreement of their phases over 1 Hz…1 MHz \[rad\].
const PHASE_LIMIT: f64 = 1e-3;

/// One case's two responses.
struct Pair {
    label: String,
    analytic: FrequencyResponse,
    fv: FrequencyResponse,
    /// The first mode's corner μ1/2π \[Hz\].
    corner: f64,
}

fn pair(label: &str, params: &Params, f: &[f64]) -> Result<Pair, ValidationError> {
    let d = cases::design(label, params)?;
    let a = cases::analytic(label, &d)?;
    let v = cases::fv(label, &d)?;
    Ok(Pair {
        label: label.to_string(),
        analytic: FrequencyResponse::compute(&a, f).in_case(label)?,
        fv: FrequencyResponse::compute(&v, f).in_case(label)?,
        corner: a.chain_decay_rates(1)[0] / (2.0 * std::f64::consts::PI),
    })
}

/// Largest relative magnitude and absolute phase \[rad\] difference of output `k` over
/// the frequencies up to `f_max`.
fn differences(p: &Pair, k: usize, f_max: f64) -> (f64, f64) {
    let (a, v) = (&p.analytic.outputs[k].1, &p.fv.outputs[k].1);
    let mut worst = (0.0f64, 0.0f64);
    for (i, f) in p.analytic.frequency_hz.iter().enumerate() {
        if *f <= f_max {
            worst.0 = worst.0.max((v.magnitude[i] / a.magnitude[i] - 1.0).abs());
        }
        worst.1 = worst
            .1
            .max((v.phase_deg[i] - a.phase_deg[i]).to_radians().abs());
    }
    worst
}

/// What the table shows: the solvers' agreement and its limit, the cut-off against the
/// first corner, the U's, and the high-frequency slope.
fn discussion(doc: &mut Document, pairs: &[Pair], u: &Pair) {
    // The high-frequency slope of the V in vacuum, over the last decade.
    let v0 = &pairs[0].analytic.outputs[DISPLACEMENT].1;
    let n = v0.magnitude_db.len();
    let ratio = |p: &Pair| cutoff(&p.analytic, DISPLACEMENT) / p.corner;
    let slope = v0.magnitude_db[n - 1] - v0.magnitude_db[n - 11];
    doc.para(format!(
        "The two solvers share no code: their cut-offs agree to better than {CUTOFF_LIMIT:e} and \
         their magnitudes to {MAGNITUDE_LIMIT:e} up to 100 kHz; above, the finite volumes' \
         default grid (180 cells a beam) resolves the thermal boundary layer at the anchors, \
         √(2D/ω) = 5 µm at 1 MHz, by 3 cells, and their magnitude there is a few 1e-4 high, \
         falling fourfold with each halving of the cells. The cut-off is not the first mode's \
         corner μ1/2π (last column): the higher modes carry part of the beams' mean rise and \
         roll off later, so f_c lies above it, by {:.1} % in vacuum and {:.1} % in air for the \
         V (air's substrate loss raises its f_c from {:.0} Hz to {:.0} Hz). The U's \
         displacement is the difference of its hot and cold arms' expansions: their common \
         slow mode largely cancels in it, and its cut-off is {:.1} times its first corner. \
         At high frequency the heat stays where it is generated: the beams' mean rise, and the \
         displacement, tend to q/(jω·ρc_p), falling 20 dB a decade with phase −90° \
         ({slope:.1} dB over the last decade of the V in vacuum).",
        ratio(&pairs[0]) * 100.0 - 100.0,
        ratio(&pairs[1]) * 100.0 - 100.0,
        cutoff(&pairs[0].analytic, DISPLACEMENT),
        cutoff(&pairs[1].analytic, DISPLACEMENT),
        ratio(u),
    ));
}

/// The table's row of one case: DC sensitivity, both cut-offs and their difference, the
/// phase at the cut-off, the worst differences, and f_c/(μ1/2π).
fn table_row(p: &Pair) -> Vec<String> {
    let (fa, fv) = (
        cutoff(&p.analytic, DISPLACEMENT),
        cutoff(&p.fv, DISPLACEMENT),
    );
    let (dm, dp) = differences(p, DISPLACEMENT, 1e5);
    vec![
        p.label.clone(),
        format!("{:.4}", p.analytic.outputs[DISPLACEMENT].1.dc * 1e6),
        format!("{fa:.3}"),
        format!("{fv:.3}"),
        format!("{:.1e}", (fv / fa - 1.0).abs()),
        format!(
            "{:.2}",
            p.analytic.phase_at_cutoff_deg[DISPLACEMENT]
                .1
                .unwrap_or(f64::NAN)
        ),
        format!("{dm:.1e}"),
        format!("{dp:.1e}"),
        format!("{:.3}", fa / p.corner),
    ]
}

/// The three criteria of one case: the two solvers' cut-offs, magnitudes to 100 kHz
/// and phases to 1 MHz agree.
fn agreement(p: &Pair) -> Vec<Criterion> {
    let rel = (cutoff(&p.fv, DISPLACEMENT) / cutoff(&p.analytic, DISPLACEMENT) - 1.0).abs();
    let (dm, dp) = differences(p, DISPLACEMENT, 1e5);
    let check = |what: &str, measured: f64, limit: f64, unit: &str| Criterion {
        name: format!("Bode, {}: displacement {what}", p.label),
        measured,
        limit,
        limit_text: format!("< {limit:e}{unit}"),
        unit: unit.trim().into(),
        passed: measured < limit,
    };
    vec![
        check(
            "cut-off |f_FV − f_analytic| / f_analytic",
            rel,
            CUTOFF_LIMIT,
            "",
        ),
        check(
            "magnitude max |H_FV/H_analytic − 1|, 1 Hz–100 kHz",
            dm,
            MAGNITUDE_LIMIT,
            "",
        ),
        check("phase max |Δφ|, 1 Hz–1 MHz", dp, PHASE_LIMIT, " rad"),
    ]
}

fn cutoff(r: &FrequencyResponse, k: usize) -> f64 {
    r.cutoff_hz[k].1.unwrap_or(f64::NAN)
}

/// Builds the section and writes its SVG and CSV files; returns its criteria.
pub(crate) fn build(
    out: &mut OutDir,
    doc: &mut Document,
) -> Result<Vec<Criterion>, ValidationError> {
    let f = frequencies(10);
    let log_f: Vec<f64> = f.iter().map(|x| x.log10()).collect();
    let mut pairs = Vec::new();
    for (shape, medium) in [
        (Shape::V, Medium::Vacuum),
        (Shape::V, Medium::Air),
        (Shape::Z, Medium::Vacuum),
        (Shape::Z, Medium::Air),
    ] {
        let label = format!("{}, {}", shape.name(), medium.name());
        pairs.push(pair(&label, &Params::paper_case(shape, medium), &f)?);
    }
    let u = pair("U benchmark", &Params::u_benchmark(), &f)?;

    doc.heading(1, "Frequency response: Bode plots and the −3 dB cut-off");
    doc.para(
        "The dynamic figure of merit measured with a lock-in amplifier or a vibrometer: the \
         displacement's response to a small sinusoid about the DC drive, U = U0 + u·cos 2πft \
         (U0 = 5 V), as magnitude relative to DC and phase (etact frequency-response). The \
         closed form is exact: each mode's share of the steady response filtered by \
         jω/(μ_n + jω), no time stepping. The finite volumes solve their semi-discrete system \
         in the frequency domain, (jω − J)·θ̂ = b, one complex tridiagonal solve per \
         frequency on the default grid. The displacement follows the beams' mean rise with the \
         closed-form (quasi-static) mechanics; with the frame's inertia (--mechanics frame) the \
         first natural frequency, above 100 kHz for these designs, adds its resonance.",
    );
    let colors = [BLUE, GREEN, RED, ORANGE];
    let mut mag = Vec::new();
    let mut phase = Vec::new();
    let mut csv = Csv::default().column("frequency_Hz", f.clone());
    let mut rows = Vec::new();
    let mut criteria = Vec::new();
    let every = |v: &[f64]| -> Vec<(f64, f64)> {
        log_f
            .iter()
            .zip(v)
            .step_by(5)
            .map(|(x, y)| (*x, *y))
            .collect()
    };
    for (p, color) in pairs
        .iter()
        .chain(std::iter::once(&u))
        .zip(colors.iter().chain(&[BLUE]))
    {
        let is_u = p.label.starts_with('U');
        let (a, v) = (
            &p.analytic.outputs[DISPLACEMENT].1,
            &p.fv.outputs[DISPLACEMENT].1,
        );
        let line = |y: &[f64]| log_f.iter().zip(y).map(|(x, y)| (*x, *y)).collect();
        let stroke = if is_u { Stroke::Dashed } else { Stroke::Solid };
        mag.push(Series::new(
            format!("{}, analytical", p.label),
            line(&a.magnitude_db),
            *color,
            stroke,
        ));
        mag.push(Series::new(
            String::new(),
            every(&v.magnitude_db),
            *color,
            Stroke::Markers,
        ));
        phase.push(Series::new(
            format!("{}, analytical", p.label),
            line(&a.phase_deg),
            *color,
            stroke,
        ));
        phase.push(Series::new(
            String::new(),
            every(&v.phase_deg),
            *color,
            Stroke::Markers,
        ));
        let key = p.label.replace(", ", "_").replace(' ', "_");
        csv = csv
            .column(&format!("{key}_analytic_dB"), a.magnitude_db.clone())
            .column(&format!("{key}_fv_dB"), v.magnitude_db.clone())
            .column(&format!("{key}_analytic_phase_deg"), a.phase_deg.clone())
            .column(&format!("{key}_fv_phase_deg"), v.phase_deg.clone());
        rows.push(table_row(p));
        if !is_u {
            criteria.extend(agreement(p));
        }
    }
    let chart = |file: &str, title: &str, y: &str, series: Vec<Series>| Chart {
        file: file.into(),
        title: title.into(),
        x_label: "log10 of the frequency f [Hz]".into(),
        y_label: y.into(),
        series,
        legend: Legend::UpperRight,
    };
    doc.push(write_figure(
        out,
        &chart(
            "bode_magnitude.svg",
            "Displacement per volt about 5 V, relative to DC",
            "|H(f)|/|H(0)| [dB]",
            mag,
        ),
        (760, 480),
        &csv,
        "Bode magnitude of the displacement, Table 2 V and Z in vacuum and air (V and Z \
         nearly coincide: they share the thermal problem) and the U benchmark (dashed). \
         Lines: closed form; markers: finite volumes (every fifth frequency)."
            .into(),
    )?);
    doc.push(write_figure(
        out,
        &chart(
            "bode_phase.svg",
            "Phase of the displacement",
            "phase [°]",
            phase,
        ),
        (760, 480),
        &csv,
        "Bode phase of the same responses. The U's displacement leads at low frequency: its \
         cold arm heats more slowly than its hot arm and pulls the tip back, a zero of the \
         transfer before its poles (the overshoot of its step response)."
            .into(),
    )?);
    doc.table(
        &[
            "case",
            "DC [µm/V]",
            "f_c analytical [Hz]",
            "f_c FV [Hz]",
            "|Δf_c|/f_c",
            "phase at f_c [°]",
            "max |ΔH|/|H| to 100 kHz",
            "max |Δφ| [rad]",
            "f_c / (μ1/2π)",
        ],
        rows,
    );
    discussion(doc, &pairs, &u);
    laws(out, doc, &f, &log_f)?;
    Ok(criteria)
}

/// The Table 2 V in air with the silicon laws: the finite volumes' response linearised
/// about the DC state against the constant-property closed form.
fn laws(
    out: &mut OutDir,
    doc: &mut Document,
    f: &[f64],
    log_f: &[f64],
) -> Result<(), ValidationError> {
    let case = "V, air, silicon laws";
    let base = Params::paper_case(Shape::V, Medium::Air);
    let mut p = base.clone();
    p.material.temperature_dependence = Some(TemperatureDependence {
        preset: Some(Preset::SingleCrystalSilicon),
        ..Default::default()
    });
    let closed = cases::analytic(case, &cases::design(case, &base)?)?;
    let withlaws = cases::fv(case, &cases::design(case, &p)?)?;
    let a = FrequencyResponse::compute(&closed, f).in_case(case)?;
    let v = FrequencyResponse::compute(&withlaws, f).in_case(case)?;
    let steady = withlaws.steady_sample().in_case(case)?;
    // The same operating point under current drive: the current of the voltage drive's
    // steady state.
    let current = withlaws
        .steady_electrical()
        .in_case(case)?
        .map(|e| e.current_a)
        .ok_or_else(|| ValidationError::Model {
            case: case.into(),
            source: etact_actuator::ModelError::computation("no steady electrical state"),
        })?;
    let mut pc = p.clone();
    pc.drive.voltage = 0.0;
    pc.drive.current = Some(current);
    let by_current = cases::fv(case, &cases::design(case, &pc)?)?;
    let c = FrequencyResponse::compute(&by_current, f).in_case(case)?;
    let (ya, yv) = (&a.outputs[DISPLACEMENT].1, &v.outputs[DISPLACEMENT].1);
    let line = |y: &[f64], scale: f64| -> Vec<(f64, f64)> {
        log_f.iter().zip(y).map(|(x, y)| (*x, y * scale)).collect()
    };
    let csv = Csv::default()
        .column("frequency_Hz", f.to_vec())
        .column("constant_properties_analytic_m_per_V", ya.magnitude.clone())
        .column("silicon_laws_fv_m_per_V", yv.magnitude.clone())
        .column(
            "constant_properties_analytic_phase_deg",
            ya.phase_deg.clone(),
        )
        .column("silicon_laws_fv_phase_deg", yv.phase_deg.clone())
        .column(
            "silicon_laws_fv_resistance_ohm_per_V",
            v.outputs[3].1.magnitude.clone(),
        );
    doc.para(format!(
        "With the laws of single-crystal silicon (k ∝ T^−1.3, ρ_e, c_p and α rising with T) the \
         closed form does not apply; the finite volumes linearise the laws about the DC steady \
         state (peak rise {:.1} K) and give the small-signal response of the device as it is. \
         The Table 2 V in air: the DC sensitivity is {:.4} µm/V against {:.4} µm/V with constant \
         properties, the cut-off {:.1} Hz against {:.1} Hz; the resistance now responds too, \
         {:.3} Ω/V at DC with cut-off {:.1} Hz (the electrical signature of the thermal \
         response, readable without optics). The laws make the device faster under voltage \
         drive and slower under current drive: at the same operating point, driven by its \
         steady current {:.4} mA, the cut-off is {:.1} Hz. The resistance rises with the \
         temperature; at a fixed voltage the power U²/R then falls as the beam heats, a \
         negative electrothermal feedback that speeds the response, and at a fixed current \
         the power I²R rises, a positive one that slows it (and, driven further, runs away).",
        steady.max_rise,
        yv.dc * 1e6,
        ya.dc * 1e6,
        cutoff(&v, DISPLACEMENT),
        cutoff(&a, DISPLACEMENT),
        v.outputs[3].1.dc,
        cutoff(&v, 3),
        current * 1e3,
        cutoff(&c, DISPLACEMENT),
    ));
    let series = vec![
        Series::new(
            "constant properties, analytical",
            line(&ya.magnitude, 1e6),
            BLUE,
            Stroke::Solid,
        ),
        Series::new(
            "silicon laws, FV (linearised)",
            line(&yv.magnitude, 1e6),
            RED,
            Stroke::Dashed,
        ),
    ];
    doc.push(write_figure(
        out,
        &Chart {
            file: "bode_laws.svg".into(),
            title: "Displacement per volt about 5 V, Table 2 V in air".into(),
            x_label: "log10 of the frequency f [Hz]".into(),
            y_label: "|H(f)| [µm/V]".into(),
            series,
            legend: Legend::UpperRight,
        },
        (760, 440),
        &csv,
        "Small-signal displacement per volt with the silicon laws (finite volumes, linearised \
         about the DC state) and with constant properties (closed form)."
            .into(),
    )?);
    Ok(())
}
