//! `etact optimize`: the best design of a spec's bounded variables for one objective
//! under its constraints, re-evaluated with the finite volumes.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use etact_explore::{Evaluated, Optimum, Plan, Purpose, VarValue};
use serde_json::{Map, Value, json};

use crate::args::{Format, FormatArgs, SolverArgs};
use crate::failure::Failure;

/// Maximise or minimise one output over the spec's varied keys (ranges are bounds;
/// `values` and whole-number keys such as geometry.beam_pairs are searched value by
/// value, never rounded), subject to its constraints.
///
/// The spec is that of `etact sweep` with "objective": {"maximize": NAME} (or
/// "minimize") and optionally "optimizer": {"global": 64, "starts": 4, "iterations":
/// 150, "seed": 1}: Sobol points, then Nelder–Mead (argmin) from the best of them on an
/// exact penalty. The best design is re-evaluated with the finite volumes and printed
/// with its constraint margins and the warnings of its summary. A design whose steady
/// peak reaches the melting point of silicon is never feasible (unless the spec has
/// "allow_melting": true). Exit status 2 when no design meets the constraints (the
/// least violating is printed), as for `etact sweep`.
#[derive(Debug, Args)]
pub struct OptimizeArgs {
    /// The spec file (JSON).
    #[arg(long, value_name = "FILE")]
    spec: PathBuf,
    /// Threads [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=4096))]
    threads: Option<u16>,
    #[command(flatten)]
    solver: SolverArgs,
    #[command(flatten)]
    format: FormatArgs,
    /// Run even when the up-front estimate is over an hour.
    #[arg(long)]
    yes: bool,
}

fn value_json(v: &VarValue) -> Value {
    match v {
        VarValue::Number(x) => json!(x),
        VarValue::Json(j) => j.clone(),
    }
}

fn evaluated_json(plan: &Plan, e: &Evaluated) -> Value {
    let values: Map<String, Value> = plan
        .variables()
        .iter()
        .zip(&e.values)
        .map(|(v, x)| (v.key.clone(), value_json(x)))
        .collect();
    let outputs: Map<String, Value> = e
        .outputs
        .iter()
        .map(|(n, x)| (n.clone(), json!(x)))
        .collect();
    let margins: Vec<Value> = e
        .margins
        .iter()
        .map(|(c, m)| json!({"constraint": c, "margin": m, "met": *m >= 0.0}))
        .collect();
    json!({
        "values": values,
        "objective": e.objective,
        "outputs": outputs,
        "constraints": margins,
        "feasible": e.feasible(),
        "error": e.error,
    })
}

fn print_evaluated(out: &mut impl Write, plan: &Plan, e: &Evaluated) -> std::io::Result<()> {
    for (v, x) in plan.variables().iter().zip(&e.values) {
        writeln!(out, "  {:<40} {}", v.key, value_json(x))?;
    }
    for (n, x) in &e.outputs {
        writeln!(out, "  {n:<40} {x:e}")?;
    }
    for (c, m) in &e.margins {
        writeln!(
            out,
            "  constraint {c:<40} margin {m:e} ({})",
            if *m >= 0.0 { "met" } else { "VIOLATED" }
        )?;
    }
    if let Some(err) = &e.error {
        writeln!(out, "  error: {err}")?;
    }
    Ok(())
}

/// Runs the command.
pub fn run(a: &OptimizeArgs, out: &mut impl Write) -> Result<(), Failure> {
    let format = a
        .format
        .resolve("optimize", Format::Text, &[Format::Text, Format::Json])?;
    let plan = super::sweep::plan(&a.spec, Purpose::Optimize, &a.solver)?;
    if let Some(note) = plan.voltage_note() {
        eprintln!("etact: note: {note}");
    }
    let threads = a.threads.map(usize::from);
    let n_threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    let (evaluations, per) = plan.optimize_estimate();
    let seconds = evaluations * per / n_threads as f64;
    let said = crate::progress::human(std::time::Duration::from_secs_f64(seconds.min(1e15)));
    eprintln!(
        "etact: estimate: at most {evaluations:.0} evaluations × {per:.3e} s on {n_threads} thread{} ≈ {said}",
        if n_threads == 1 { "" } else { "s" }
    );
    if seconds > 3600.0 && !a.yes {
        return Err(Failure::input(format!(
            "the optimisation may take about {said}: --yes runs it anyway (or lower optimizer.global, starts, iterations)"
        )));
    }
    let o: Optimum = etact_explore::with_threads(threads, || plan.optimize())??;
    // The least violating design failed: every design tried is invalid (a range wholly
    // outside a key's valid range). Its error names the field; no table of NaN.
    if let Some(e) = &o.best.error {
        return Err(Failure::input(format!(
            "every design the optimiser tried ({} evaluations) is invalid, the least violating with: {e}",
            o.evaluations
        )));
    }
    let feasible = o.best.feasible();
    match format {
        Format::Json => {
            let fv = match &o.fv {
                None => Value::Null,
                Some(Ok(e)) => evaluated_json(&plan, e),
                Some(Err(msg)) => json!({"error": msg}),
            };
            crate::output::json_pretty(
                out,
                &json!({
                    "feasible": feasible,
                    "evaluations": o.evaluations,
                    "combinations": o.combinations,
                    "best": evaluated_json(&plan, &o.best),
                    "fv": fv,
                    "warnings": o.warnings,
                }),
            )?;
        }
        _ => {
            writeln!(
                out,
                "{} after {} evaluations ({} combination{} of discrete values):",
                if feasible {
                    "best feasible design"
                } else {
                    "NO design meets the constraints; the least violating"
                },
                o.evaluations,
                o.combinations,
                if o.combinations == 1 { "" } else { "s" }
            )?;
            print_evaluated(out, &plan, &o.best)?;
            match &o.fv {
                Some(Ok(e)) => {
                    writeln!(out, "re-evaluated with the finite volumes:")?;
                    print_evaluated(out, &plan, e)?;
                }
                Some(Err(msg)) => writeln!(out, "finite volumes failed: {msg}")?,
                None => {}
            }
            if !o.warnings.is_empty() {
                writeln!(
                    out,
                    "warnings of the best design (as etact summary gives them):"
                )?;
                for w in &o.warnings {
                    writeln!(out, "  - {w}")?;
                }
            }
        }
    }
    if feasible {
        Ok(())
    } else {
        // The caller's constraints are out of reach: exit 2, as for `etact sweep`.
        Err(Failure::input(format!(
            "no design meets the constraints (least violating: total relative violation {:.3e})",
            o.best.violation
        )))
    }
}
