//! Formatting of the results: text tables, CSV and JSON.

use std::io::{self, Write};

use etact::actuator::Shown;
use etact::{
    CycleTable, Design, DesignSummary, MaxFrequency, Profile, ResidualMeasure, TrajectoryRow,
};
use serde::Serialize;

/// Writes `value` as pretty JSON (keys in alphabetical order) and a newline.
pub fn json_pretty(out: &mut impl Write, value: &impl Serialize) -> io::Result<()> {
    let v = serde_json::to_value(value).map_err(io::Error::other)?;
    writeln!(out, "{}", serde_json::to_string_pretty(&v)?)
}

/// Writes `value` as one line of JSON (keys in alphabetical order).
pub fn json_line(out: &mut impl Write, value: &impl Serialize) -> io::Result<()> {
    let v = serde_json::to_value(value).map_err(io::Error::other)?;
    writeln!(out, "{}", serde_json::to_string(&v)?)
}

/// The heading line of a design: shape, beam pairs, medium, voltage.
pub fn design_line(design: &Design) -> String {
    let p = &design.params;
    let beams = match p.geometry.shape {
        etact::Shape::Line => format!("{} beams in parallel", p.geometry.beam_pairs),
        etact::Shape::U => format!(
            "hot arm {} × {} µm, cold arm {} × {} µm, flexure {} × {} µm",
            Shown(p.geometry.hot_arm_length * 1e6),
            Shown(p.geometry.hot_arm_width * 1e6),
            Shown(p.geometry.cold_arm_length * 1e6),
            Shown(p.geometry.cold_arm_width * 1e6),
            Shown(p.geometry.flexure_length * 1e6),
            Shown(p.geometry.flexure_width * 1e6)
        ),
        _ => format!("{} beam pairs", p.geometry.beam_pairs),
    };
    let drive = match p.drive.current {
        Some(i) => format!("I = {} A (U = {:.4} V)", Shown(i), design.voltage),
        None => format!("U = {} V", Shown(p.drive.voltage)),
    };
    let shape = match p.geometry.shape {
        etact::Shape::Line => "line-shaped".to_string(),
        etact::Shape::U => "U-shaped (hot/cold-arm)".to_string(),
        s => format!("{}-shaped", s.name()),
    };
    format!(
        "{shape} actuator, {beams}, in {}, {drive}, ambient {} K",
        p.environment.medium.name(),
        p.environment.ambient_temperature
    )
}

/// The summary as a table.
pub fn summary_text(out: &mut impl Write, design: &Design, d: &DesignSummary) -> io::Result<()> {
    let s = &d.summary;
    writeln!(out, "{}", design_line(design))?;
    let u = design.params.geometry.shape == etact::Shape::U;
    let mut row =
        |name: &str, value: String, unit: &str| writeln!(out, "  {name:<36} {value:>14} {unit}");
    row(
        if u {
            "hot arm length Lh"
        } else {
            "beam length Lb"
        },
        format!("{:.3}", s.beam_length_m * 1e6),
        "µm",
    )?;
    row(
        if u {
            "width ratio wc/wh"
        } else {
            "area ratio H"
        },
        format!("{:.4}", s.area_ratio_h),
        "",
    )?;
    row("resistance", format!("{:.3}", s.resistance_ohm), "Ω")?;
    row("power", format!("{:.4}", s.power_w * 1e3), "mW")?;
    row(
        "substrate loss ε0",
        format!("{:.4e}", s.loss_coefficient_w_per_m3k),
        "W/(m³·K)",
    )?;
    if design.params.environment.uses_cross_section() {
        row(
            "shape factor S (cross-section)",
            format!("{:.4}", s.shape_factor),
            "",
        )?;
        if let Some(per) = &s.segment_shape_factors {
            let list: Vec<String> = per.iter().map(|v| format!("{v:.4}")).collect();
            row("  S per segment", list.join(" | "), "")?;
        }
    }
    let st = &s.steady;
    row(
        if u {
            "steady hot-arm mean rise (temperature)"
        } else {
            "steady beam-mean rise (temperature)"
        },
        format!("{:.3}", st.beam_mean_rise_k),
        &format!("K ({:.2} K)", st.beam_mean_temperature_k),
    )?;
    row(
        if design.params.geometry.shape == etact::Shape::Line {
            "steady centre rise"
        } else if u {
            "steady cold-arm middle rise"
        } else {
            "steady shuttle-centre rise"
        },
        format!("{:.3}", st.shuttle_mid_rise_k),
        &format!("K ({:.2} K)", st.shuttle_mid_temperature_k),
    )?;
    row(
        "steady maximum rise",
        format!("{:.3}", st.max_rise_k),
        &format!("K ({:.2} K)", st.max_temperature_k),
    )?;
    row(
        "rise time (10-90 %, beam mean)",
        format!("{:.4}", s.rise_time_s * 1e3),
        "ms",
    )?;
    if let Some(e) = s.steady_electrical {
        row(
            "steady resistance (laws)",
            format!("{:.4}", e.resistance_ohm),
            &format!("Ω ({:.4} Ω at ambient)", s.resistance_ohm),
        )?;
        row(
            "steady voltage, current",
            format!("{:.5} V, {:.5}", e.voltage_v, e.current_a * 1e3),
            "mA",
        )?;
        row(
            "steady Joule power (laws)",
            format!("{:.5}", e.power_w * 1e3),
            &format!("mW ({:.5} mW at ambient)", s.power_w * 1e3),
        )?;
    }
    if let Some(i) = s.runaway_current_a {
        row(
            "thermal-runaway current (fold)",
            format!("{:.6}", i * 1e3),
            "mA",
        )?;
    }
    if let Some(i) = s.melting_current_a {
        row(
            "no runaway fold; melting at",
            format!("{:.6}", i * 1e3),
            "mA (the steady branch reaches the melting point unfolded)",
        )?;
    }
    if let Some(tau) = s.time_constants_s.first() {
        row("first time constant", format!("{:.4}", tau * 1e3), "ms")?;
    }
    row(
        &format!("steady displacement ({})", d.mechanics.name()),
        format!("{:.4}", s.displacement_m * 1e6),
        "µm",
    )?;
    row(
        "blocked force",
        format!("{:.4}", s.blocked_force_n * 1e6),
        "µN",
    )?;
    row(
        "output stiffness",
        format!("{:.4}", s.stiffness_n_per_m),
        "N/m",
    )?;
    row(
        if u {
            "axial force in the hot arm (compr.)"
        } else {
            "axial force in a beam (compression)"
        },
        format!("{:.4e}", d.axial_force_n),
        "N",
    )?;
    row(
        "Euler ratio, frame buckling ratio",
        format!("{:.4}, {:.4}", d.buckling_ratio, d.frame_buckling_ratio),
        "",
    )?;
    row(
        "frame buckling ratio, blocked",
        format!("{:.4}", d.blocked_frame_buckling_ratio),
        "",
    )?;
    row(
        "equilibrium free, blocked",
        format!("{}, {}", d.branch.name(), d.blocked_branch.name()),
        "",
    )?;
    if let Some(p) = d.buckling_load_n {
        row(
            "load that alone buckles the actuator",
            format!("{:.4}", p * 1e6),
            "µN",
        )?;
    }
    let freqs: Vec<String> = d
        .natural_frequencies_hz
        .iter()
        .map(|f| format!("{:.2}", f * 1e-3))
        .collect();
    row("natural frequencies", freqs.join(", "), "kHz")?;
    row(
        "quality factor (first mode)",
        format!("{:.4e}", d.quality_factor),
        "",
    )?;
    row(
        "rise time / first natural period",
        format!("{:.1}", d.rise_time_periods),
        "",
    )?;
    row(
        "quasi-static error (onset ringing)",
        format!("{:.3}", 100.0 * d.quasi_static_error),
        "% of the stroke",
    )?;
    writeln!(
        out,
        "  excited modes:       λ [1/m]        time constant [µs]"
    )?;
    for (i, (l, t)) in s
        .eigenvalues_per_m
        .iter()
        .zip(&s.time_constants_s)
        .enumerate()
    {
        writeln!(out, "  {:>4} {:>20.3} {:>20.4}", i + 1, l, t * 1e6)?;
    }
    if let Some(st) = &s.solver_stats {
        writeln!(
            out,
            "  CVODE (rise time): {} steps, {} RHS evaluations, {} Jacobian evaluations, {} error-test failures",
            st.steps, st.rhs_evals, st.jac_evals, st.error_test_failures
        )?;
    }
    Ok(())
}

/// The column headers of the text table of a trajectory, with units.
const TRAJECTORY_TEXT_HEADER: [&str; 8] = [
    "time [ms]",
    "phase",
    "beam mean [K]",
    "shuttle mid [K]",
    "max T [K]",
    "y [µm]",
    "F [µN]",
    "R [Ω]",
];

/// One row of the text table of a trajectory (the header with `header`).
pub fn trajectory_text(out: &mut impl Write, r: &TrajectoryRow, header: bool) -> io::Result<()> {
    if header {
        let h = TRAJECTORY_TEXT_HEADER;
        writeln!(
            out,
            "{:>12} {:>8} {:>14} {:>15} {:>11} {:>11} {:>11} {:>11}",
            h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7]
        )?;
    }
    writeln!(
        out,
        "{:>12.6} {:>8} {:>14.4} {:>15.4} {:>11.3} {:>11.5} {:>11.4} {:>11.3}",
        r.time_s * 1e3,
        r.phase.name(),
        r.temperatures.beam_mean_rise_k,
        r.temperatures.shuttle_mid_rise_k,
        r.temperatures.max_temperature_k,
        r.displacement_m * 1e6,
        r.force_n * 1e6,
        r.resistance_ohm
    )
}

/// The cycle table as text.
pub fn cycles_text(out: &mut impl Write, t: &CycleTable) -> io::Result<()> {
    writeln!(
        out,
        "pulse train: period {} s, duty {}; beam-mean rise [K], displacement [µm]",
        etact::actuator::Shown(t.period_s),
        t.duty
    )?;
    writeln!(
        out,
        "{:>7} {:>12} {:>12} {:>12} {:>12}",
        "cycle", "peak rise", "residual", "peak y", "residual y"
    )?;
    let line = |out: &mut dyn Write, name: String, r: &etact::CycleRow| {
        writeln!(
            out,
            "{:>7} {:>12.4} {:>12.4} {:>12.5} {:>12.5}",
            name,
            r.peak_beam_mean_rise_k,
            r.residual_beam_mean_rise_k,
            r.peak_displacement_m * 1e6,
            r.residual_displacement_m * 1e6
        )
    };
    for c in &t.cycles {
        line(out, c.index.to_string(), &c.row)?;
    }
    line(out, "PSS".into(), &t.periodic)?;
    writeln!(
        out,
        "static offset in periodic steady state: {:.5} µm{}",
        t.static_offset_m * 1e6,
        if t.settled {
            ""
        } else {
            " (not settled within --cycles)"
        }
    )
}

/// The cycle table as CSV: one row per cycle, then the periodic state as cycle "pss".
pub fn cycles_csv(out: &mut impl Write, t: &CycleTable) -> io::Result<()> {
    writeln!(
        out,
        "cycle,peak_beam_mean_rise_K,residual_beam_mean_rise_K,peak_beam_mean_temperature_K,residual_beam_mean_temperature_K,peak_displacement_m,residual_displacement_m"
    )?;
    let rows = t
        .cycles
        .iter()
        .map(|c| (c.index.to_string(), &c.row))
        .chain(std::iter::once(("pss".to_string(), &t.periodic)));
    for (name, r) in rows {
        writeln!(
            out,
            "{name},{:e},{:e},{:e},{:e},{:e},{:e}",
            r.peak_beam_mean_rise_k,
            r.residual_beam_mean_rise_k,
            r.peak_beam_mean_temperature_k,
            r.residual_beam_mean_temperature_k,
            r.peak_displacement_m,
            r.residual_displacement_m
        )?;
    }
    Ok(())
}

/// The cycle table as JSON: the rows with their 1-based index, the periodic state,
/// whether it settled, the static offset.
pub fn cycles_json(out: &mut impl Write, t: &CycleTable) -> io::Result<()> {
    json_pretty(out, t)
}

/// The maximum frequency as a sentence.
pub fn max_frequency_text(out: &mut impl Write, f: &MaxFrequency) -> io::Result<()> {
    match f.measure {
        ResidualMeasure::Displacement => writeln!(
            out,
            "maximum pulse frequency {:.6e} Hz (period {:.6e} s) at duty {}: residual displacement ≤ {} of the stroke {:.5} µm",
            f.frequency_hz,
            1.0 / f.frequency_hz,
            f.duty,
            f.residual,
            f.stroke_m * 1e6
        ),
        ResidualMeasure::BeamMeanRise => writeln!(
            out,
            "maximum pulse frequency {:.6e} Hz (period {:.6e} s) at duty {}: residual beam-mean rise ≤ {} of its steady value (a line beam has no lateral stroke; its elongation and axial force follow the beam-mean rise)",
            f.frequency_hz,
            1.0 / f.frequency_hz,
            f.duty,
            f.residual,
        ),
    }
}

/// The maximum frequency as a one-row CSV.
pub fn max_frequency_csv(out: &mut impl Write, f: &MaxFrequency) -> io::Result<()> {
    writeln!(out, "max_frequency_Hz,duty,residual,stroke_m,measure")?;
    writeln!(
        out,
        "{:e},{:e},{:e},{:e},{}",
        f.frequency_hz,
        f.duty,
        f.residual,
        f.stroke_m,
        match f.measure {
            ResidualMeasure::Displacement => "displacement",
            ResidualMeasure::BeamMeanRise => "beam_mean_rise",
        }
    )
}

/// A profile with its absolute temperatures, as `profile --format json` prints it.
#[derive(Serialize)]
pub struct ProfileOutput<'a> {
    /// Time, positions and rises.
    #[serde(flatten)]
    pub profile: &'a Profile,
    /// Ambient + rise at each position \[K\].
    #[serde(rename = "temperature_K")]
    pub temperature_k: Vec<f64>,
}

/// The columns of `simulate --format json`, spooled to temporary files (one a column) as
/// the rows come, and joined at the end into the document the whole table would give:
/// one JSON object, keys in sorted order, each column an array — without holding the
/// trajectory.
pub struct ColumnSpool {
    dir: std::path::PathBuf,
    names: Vec<String>,
    files: Vec<io::BufWriter<std::fs::File>>,
    lengths: Vec<usize>,
}

impl ColumnSpool {
    /// A spool of the columns `names`.
    pub fn new<'a>(names: impl Iterator<Item = &'a str>) -> io::Result<Self> {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let dir =
            std::env::temp_dir().join(format!("etact-simulate-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let names: Vec<String> = names.map(str::to_string).collect();
        let files = (0..names.len())
            .map(|i| std::fs::File::create(dir.join(format!("{i}.json"))).map(io::BufWriter::new))
            .collect::<io::Result<_>>()?;
        Ok(Self {
            lengths: vec![0; names.len()],
            dir,
            names,
            files,
        })
    }

    /// Appends one row's values to the columns.
    pub fn push(&mut self, row: &impl Serialize) -> io::Result<()> {
        let serde_json::Value::Object(m) = serde_json::to_value(row).map_err(io::Error::other)?
        else {
            return Err(io::Error::other("a row serialises as an object"));
        };
        for ((name, f), n) in self
            .names
            .iter()
            .zip(&mut self.files)
            .zip(&mut self.lengths)
        {
            if let Some(v) = m.get(name) {
                if *n > 0 {
                    f.write_all(b",")?;
                }
                serde_json::to_writer(&mut *f, v).map_err(io::Error::other)?;
                *n += 1;
            }
        }
        Ok(())
    }

    /// Writes the document: the columns and `extra` entries, keys sorted, on one line.
    pub fn finish(
        mut self,
        out: &mut impl Write,
        extra: Vec<(String, serde_json::Value)>,
    ) -> io::Result<()> {
        enum Entry {
            Column(usize),
            Value(serde_json::Value),
        }
        let mut entries: Vec<(String, Entry)> = self
            .names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), Entry::Column(i)))
            .chain(extra.into_iter().map(|(k, v)| (k, Entry::Value(v))))
            .collect();
        entries.sort_by(|a, b| a.0.cmp(&b.0));
        for f in &mut self.files {
            f.flush()?;
        }
        out.write_all(b"{")?;
        for (k, (name, e)) in entries.iter().enumerate() {
            if k > 0 {
                out.write_all(b",")?;
            }
            serde_json::to_writer(&mut *out, name).map_err(io::Error::other)?;
            out.write_all(b":")?;
            match e {
                Entry::Column(i) => {
                    out.write_all(b"[")?;
                    let mut f = std::fs::File::open(self.dir.join(format!("{i}.json")))?;
                    io::copy(&mut f, out)?;
                    out.write_all(b"]")?;
                }
                Entry::Value(v) => {
                    serde_json::to_writer(&mut *out, v).map_err(io::Error::other)?;
                }
            }
        }
        out.write_all(b"}\n")
    }
}

impl Drop for ColumnSpool {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The profile as JSON: time, positions, rises and temperatures.
pub fn profile_json(out: &mut impl Write, p: &Profile, ambient: f64) -> io::Result<()> {
    let temperature_k = p.rise_k.iter().map(|u| ambient + u).collect();
    json_line(
        out,
        &ProfileOutput {
            profile: p,
            temperature_k,
        },
    )
}

/// The profile as a table.
pub fn profile_text(out: &mut impl Write, p: &Profile, ambient: f64) -> io::Result<()> {
    writeln!(
        out,
        "rise along the actuator at t = {} s",
        etact::actuator::Shown(p.time_s)
    )?;
    writeln!(
        out,
        "{:>12} {:>12} {:>14}",
        "x [µm]", "rise [K]", "temperature [K]"
    )?;
    for (x, u) in p.x_m.iter().zip(&p.rise_k) {
        writeln!(out, "{:>12.4} {:>12.4} {:>14.3}", x * 1e6, u, ambient + u)?;
    }
    Ok(())
}
