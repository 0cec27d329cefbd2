//! `etact compare`: the paper's comparison benchmark (Sect. 4, Fig. 7) of a U-shaped
//! actuator with the V and Z its rules derive from it.

use std::io::Write;

use clap::{Args, ValueEnum};
use serde::Serialize;

use etact::{
    ArmTimes, Benchmark, BenchmarkRow, Design, Medium, Overshoot, Params, SolverChoice,
    SolverSettings, U_BENCHMARK_JSON,
};

use crate::failure::Failure;
use crate::output;

/// The media to compare in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MediumArg {
    /// Vacuum and air.
    Both,
    /// Vacuum only.
    Vacuum,
    /// Air only.
    Air,
}

/// The comparison benchmark (Fig. 7): U, V and Z with the same voltage, material, gap,
/// span L0 and thin-beam cross-section; the U's overshoot and the time constants of its
/// arms; stroke, blocked force, maximum frequency and peak temperature of each topology
/// across the sweep of its free dimension (the U's cold-arm width, the V's rise, the Z's
/// step).
#[derive(Debug, Args)]
pub struct CompareArgs {
    /// U-shaped parameter file (JSON, SI units). Default: data/u-benchmark.json.
    #[arg(long, value_name = "FILE")]
    params: Option<std::path::PathBuf>,
    /// Override one dotted key of the U's parameters (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Thermal solver.
    #[arg(long, value_enum, default_value_t = crate::args::SolverArg::Analytic)]
    solver: crate::args::SolverArg,
    /// Media.
    #[arg(long, value_enum, default_value_t = MediumArg::Both)]
    medium: MediumArg,
    /// Skip the sweep of the free dimensions (the nominal designs only).
    #[arg(long)]
    no_sweep: bool,
    /// Write JSON instead of text.
    #[arg(long)]
    json: bool,
}

/// The nominal design of one topology in one medium.
#[derive(Debug, Serialize)]
struct Nominal {
    topology: &'static str,
    medium: &'static str,
    overshoot: Overshoot,
    #[serde(skip_serializing_if = "Option::is_none")]
    arms: Option<ArmTimes>,
}

#[derive(Debug, Serialize)]
struct Comparison {
    solver: &'static str,
    u: Params,
    v: Params,
    z: Params,
    nominal: Vec<Nominal>,
    sweep: Vec<BenchmarkRow>,
}

/// Runs the command.
pub fn run(a: &CompareArgs, out: &mut impl Write) -> Result<(), Failure> {
    let text = match &a.params {
        Some(path) => etact::actuator::read_input(path).map_err(|e| {
            Failure::input(format!(
                "cannot read parameter file {}: {e}",
                path.display()
            ))
        })?,
        None => U_BENCHMARK_JSON.to_string(),
    };
    let overrides: Vec<&str> = a.set.iter().map(String::as_str).collect();
    let u = Params::from_json_str_with(&text, &overrides).map_err(Failure::input)?;
    let bench = Benchmark::from_u(&u).map_err(Failure::input)?;
    let solver = match a.solver {
        crate::args::SolverArg::Analytic => SolverChoice::Analytic,
        crate::args::SolverArg::Fv => SolverChoice::Fv,
    };
    let settings = SolverSettings::of(solver);
    let media: &[Medium] = match a.medium {
        MediumArg::Both => &[Medium::Vacuum, Medium::Air],
        MediumArg::Vacuum => &[Medium::Vacuum],
        MediumArg::Air => &[Medium::Air],
    };
    let mut nominal = Vec::new();
    let mut sweep = Vec::new();
    for &medium in media {
        let b = bench.in_medium(medium);
        for (name, params) in b.all() {
            let design = Design::new(params).map_err(Failure::input)?;
            let model = settings.model(&design)?;
            let overshoot = etact::step_overshoot(model.as_ref(), 8001)?;
            let arms = if name == "U" {
                Some(etact::arm_times(model.as_ref(), 8001)?)
            } else {
                None
            };
            nominal.push(Nominal {
                topology: name,
                medium: medium.name(),
                overshoot,
                arms,
            });
        }
        if !a.no_sweep {
            sweep.extend(etact::sweep(&bench, medium, solver)?);
        }
    }
    let c = Comparison {
        solver: solver.name(),
        u: bench.u.clone(),
        v: bench.v.clone(),
        z: bench.z.clone(),
        nominal,
        sweep,
    };
    if a.json {
        output::json_pretty(out, &c)?;
    } else {
        text_out(out, &c)?;
    }
    Ok(())
}

fn text_out(out: &mut impl Write, c: &Comparison) -> std::io::Result<()> {
    let g = &c.u.geometry;
    writeln!(
        out,
        "comparison benchmark ({} solver): U hot arm {:.1} × {:.1} µm, cold arm {:.1} × {:.1} µm, flexure {:.1} × {:.1} µm; V and Z with L0 = {:.1} µm, h0 = {:.1} µm, m = 1, shuttle {:.0} × {:.0} µm, L2 = {:.1} µm; b = {:.1} µm, U = {} V",
        c.solver,
        g.hot_arm_length * 1e6,
        g.hot_arm_width * 1e6,
        g.cold_arm_length * 1e6,
        g.cold_arm_width * 1e6,
        g.flexure_length * 1e6,
        g.flexure_width * 1e6,
        c.v.geometry.half_span * 1e6,
        c.v.geometry.beam_width * 1e6,
        c.v.geometry.shuttle_width * 1e6,
        c.v.geometry.shuttle_length * 1e6,
        c.v.geometry.offset * 1e6,
        g.thickness * 1e6,
        c.u.drive.voltage
    )?;
    writeln!(
        out,
        "step response (held 8 τ1, then cooled): {:<8} {:<7} {:>12} {:>12} {:>14} {:>14} {:>14}",
        "topology",
        "medium",
        "steady [µm]",
        "peak/steady",
        "t_peak [ms]",
        "cool min [µm]",
        "t_min [ms]"
    )?;
    for n in &c.nominal {
        let o = &n.overshoot;
        writeln!(
            out,
            "  {:<8} {:<7} {:>12.5} {:>12.5} {:>14.4} {:>14.5} {:>14.4}",
            n.topology,
            n.medium,
            o.steady_m * 1e6,
            o.peak_over_steady,
            o.peak_time_s * 1e3,
            o.cooling_min_m * 1e6,
            (o.cooling_min_time_s - o.heating_time_s) * 1e3
        )?;
        if let Some(t) = &n.arms {
            writeln!(
                out,
                "           U arms: 63 % of steady mean at {:.4} ms (hot) and {:.4} ms (cold); initial rates {:.3e} and {:.3e} K/s; stroke {:.3e} and {:.3e} m/K",
                t.hot_t63_s * 1e3,
                t.cold_t63_s * 1e3,
                t.hot_initial_rate,
                t.cold_initial_rate,
                t.hot_influence_m_per_k,
                t.cold_influence_m_per_k
            )?;
        }
    }
    if !c.sweep.is_empty() {
        writeln!(
            out,
            "sweep: {:<5} {:<7} {:<24} {:>10} {:>11} {:>11} {:>12} {:>11} {:>11}",
            "",
            "medium",
            "free dimension [µm]",
            "stroke[µm]",
            "F_b [µN]",
            "K [N/m]",
            "f_max [Hz]",
            "T_peak [K]",
            "peak/steady"
        )?;
        for r in &c.sweep {
            writeln!(
                out,
                "  {:<5} {:<7} {:<24} {:>10.4} {:>11.3} {:>11.3} {:>12.4e} {:>11.1} {:>11.4}",
                r.topology,
                r.medium,
                format!(
                    "{} = {:.1}",
                    r.free_dimension.trim_start_matches("geometry."),
                    r.value_m * 1e6
                ),
                r.stroke_m * 1e6,
                r.blocked_force_n * 1e6,
                r.stiffness_n_per_m,
                r.max_frequency_hz,
                r.peak_temperature_k,
                r.peak_over_steady
            )?;
        }
    }
    Ok(())
}
