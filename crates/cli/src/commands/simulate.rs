//! `etact simulate`: the time response to the drive, streamed row by row.

use std::io::Write;

use clap::Args;
use etact::{TrajectoryRow, run_with_mechanics, uniform_times};

use crate::args::{
    Format, FormatArgs, InputArgs, MAX_POINTS, MechanicsArgs, SolverArgs, non_negative,
};
use crate::failure::Failure;
use crate::{output, progress};

/// Time response to the drive: by default heating for drive.heating_time, then cooling
/// for drive.cooling_time; any drive.waveform (pulse_train, piecewise, sine) otherwise.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    input: InputArgs,
    #[command(flatten)]
    solver: SolverArgs,
    #[command(flatten)]
    mechanics: MechanicsArgs,
    #[command(flatten)]
    format: FormatArgs,
    /// Output times [s] from the start of the drive, comma separated, non-decreasing
    /// (overrides --samples).
    #[arg(long, value_delimiter = ',', value_name = "T1,T2,...", allow_negative_numbers = true,
          value_parser = non_negative, num_args = 1..)]
    times: Option<Vec<f64>>,
    /// Number of equally spaced output times over the whole drive, i·dt with
    /// dt = (end of the drive)/(N − 1).
    #[arg(long, default_value_t = 801, value_name = "N",
          value_parser = clap::value_parser!(u64).range(2..=MAX_POINTS as u64))]
    samples: u64,
}

/// Runs the command. CSV, JSON Lines and text rows are written as they are computed (and
/// flushed on SIGINT); JSON's columns are spooled to files as the rows come and joined at
/// the end, so no command holds the trajectory.
pub fn run(a: &SimulateArgs, out: &mut impl Write) -> Result<(), Failure> {
    let format = a.format.resolve(
        "simulate",
        Format::Csv,
        &[Format::Csv, Format::Jsonl, Format::Json, Format::Text],
    )?;
    let design = a.input.design()?;
    let schedule = design.params.drive.schedule();
    let times = match &a.times {
        Some(t) => {
            if t.len() > MAX_POINTS {
                return Err(Failure::input(format!(
                    "--times has {} values: valid range is 1..={MAX_POINTS}",
                    t.len()
                )));
            }
            if let Some(w) = t.windows(2).find(|w| w[1] < w[0]) {
                return Err(Failure::input(format!(
                    "--times must be non-decreasing: {} follows {}",
                    etact::actuator::Shown(w[1]),
                    etact::actuator::Shown(w[0])
                )));
            }
            t.clone()
        }
        None => uniform_times(schedule.end(), a.samples as usize),
    };
    let settings = a.solver.settings()?;
    let model = settings.model(&design)?;
    let mechanics = a.mechanics.model(&design)?;
    progress::announce(
        etact::estimated_duration(&settings, &design, &schedule, times.len())
            + write_time(format, times.len()),
        "this simulation",
    );
    let bar = progress::bar(times.len(), "simulate");
    let ambient = design.params.environment.ambient_temperature;
    let mut peak = 0.0f64;
    let mut rows = 0usize;
    // JSON: each column spooled to a file of its own as the rows come, then joined.
    let mut spool = if format == Format::Json {
        Some(output::ColumnSpool::new(
            TrajectoryRow::CSV_HEADER.split(','),
        )?)
    } else {
        None
    };
    let _interrupt = crate::interrupt::Guard::install();
    let stats = run_with_mechanics(
        model.as_ref(),
        mechanics.as_ref(),
        &schedule,
        &times,
        &mut |s, r| {
            let row = TrajectoryRow::new(&s.sample, &r, ambient);
            peak = peak.max(row.temperatures.max_rise_k);
            // The header with the first row: a drive refused before it prints nothing.
            if rows == 0 && format == Format::Csv {
                writeln!(out, "{}", TrajectoryRow::CSV_HEADER)?;
            }
            match format {
                Format::Csv => row.write_csv(&mut *out)?,
                Format::Jsonl => output::json_line(out, &row)?,
                Format::Text => output::trajectory_text(out, &row, rows == 0)?,
                Format::Json => {}
            }
            if let Some(sp) = spool.as_mut() {
                sp.push(&row)?;
            }
            rows += 1;
            bar.inc(1);
            if crate::interrupt::requested() {
                out.flush()?;
                return Err(etact::actuator::ModelError::input(format!(
                    "interrupted after {rows} of {} rows: those are written",
                    times.len()
                )));
            }
            Ok(())
        },
    );
    bar.finish_and_clear();
    let stats = match stats {
        Err(e) if crate::interrupt::requested() => {
            return Err(Failure {
                code: 130,
                ..Failure::input(e)
            });
        }
        r => r?,
    };
    let mut warnings = etact::actuator::validity_warnings(&design, peak);
    if settings.constant_properties {
        warnings.extend(etact::constant_properties_warning(&design));
    }
    warnings.extend(etact::actuator::plausibility_warnings(&design));
    warnings.extend(etact::actuator::undersampling_warning(
        &design.params.drive,
        &times,
    ));
    super::warn(&warnings);
    if let Some(sp) = spool {
        let mut extra = vec![(
            "warnings".to_string(),
            serde_json::to_value(&warnings).map_err(std::io::Error::other)?,
        )];
        if let Some(st) = stats {
            extra.push((
                "solver_stats".to_string(),
                serde_json::to_value(st).map_err(std::io::Error::other)?,
            ));
        }
        sp.finish(out, extra)?;
    }
    Ok(())
}

/// About how long writing `rows` rows in `format` takes: measured per row on a million
/// rows of the closed form (1.4 s CSV, 1.9 s JSON lines and text, 5.2 s JSON, which holds
/// the table and writes it by columns), less the 0.3 µs of the computation.
fn write_time(format: Format, rows: usize) -> std::time::Duration {
    let per_row = match format {
        Format::Csv => 1.1e-6,
        Format::Json => 4.9e-6,
        _ => 1.6e-6,
    };
    std::time::Duration::from_secs_f64(per_row * rows as f64)
}
