//! `etact frequency-response`: the small-signal transfer function (Bode plot) about the
//! DC operating point.

use std::io::Write;

use clap::{Args, ValueEnum};
use etact::actuator::{FrequencyDrive, FrequencyResponse};

use crate::args::{
    Format, FormatArgs, InputArgs, MechanicsArg, MechanicsArgs, SolverArgs, positive,
};
use crate::failure::Failure;

/// Small-signal frequency response about the DC drive: magnitude (per V or A, and in dB
/// relative to DC) and phase of the beam-mean, shuttle-centre and largest rise, the
/// resistance and the displacement, with each output's −3 dB cut-off. The closed form
/// sums its modes exactly; the finite volumes solve the semi-discrete system in the
/// frequency domain, with the temperature-dependent laws linearised about the DC steady
/// state. `--mechanics frame` adds the frame's inertia and damping (the resonance);
/// `--drive ac` gives the response to a pure AC drive, at twice its frequency.
#[derive(Debug, Args)]
pub struct FrequencyResponseArgs {
    #[command(flatten)]
    input: InputArgs,
    #[command(flatten)]
    solver: SolverArgs,
    #[command(flatten)]
    format: FormatArgs,
    #[command(flatten)]
    mechanics: MechanicsArgs,
    /// The drive: a small sinusoid about the DC drive.voltage (or drive.current), or a
    /// pure AC drive of that amplitude and no DC, whose heating and response are at
    /// twice its frequency (constant properties only).
    #[arg(long, value_enum, default_value_t = DriveArg::SmallSignal)]
    drive: DriveArg,
    /// Lowest frequency [Hz] of a log-spaced sweep.
    #[arg(long, value_name = "F1", default_value_t = 1.0, allow_negative_numbers = true,
          value_parser = positive)]
    from: f64,
    /// Highest frequency [Hz] of a log-spaced sweep.
    #[arg(long, value_name = "F2", default_value_t = 1e6, allow_negative_numbers = true,
          value_parser = positive)]
    to: f64,
    /// Number of log-spaced frequencies, from --from to --to.
    #[arg(long, value_name = "N", default_value_t = 61,
          value_parser = clap::value_parser!(u32).range(2..=1_000_000))]
    points: u32,
    /// The frequencies [Hz] instead of a log-spaced sweep.
    #[arg(long, value_delimiter = ',', value_name = "F1,F2,...", allow_negative_numbers = true,
          value_parser = positive, conflicts_with_all = ["from", "to", "points"])]
    frequencies: Option<Vec<f64>>,
}

/// The drives of a frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DriveArg {
    /// U0 + u·cos 2πft, u small: magnitudes per V (or A) of u.
    SmallSignal,
    /// U0·cos 2πft: the response at 2f, in the output's unit at U0.
    Ac,
}

/// Runs the command.
pub fn run(a: &FrequencyResponseArgs, out: &mut impl Write) -> Result<(), Failure> {
    let format = a.format.resolve(
        "frequency-response",
        Format::Text,
        &[Format::Text, Format::Csv, Format::Json],
    )?;
    let frequencies = match &a.frequencies {
        Some(f) => f.clone(),
        None => {
            if a.from >= a.to {
                return Err(Failure::input(format!(
                    "--from = {} Hz is out of range: valid range is (0, --to = {} Hz)",
                    a.from, a.to
                )));
            }
            let n = a.points as usize;
            let (l0, l1) = (a.from.log10(), a.to.log10());
            (0..n)
                .map(|i| 10f64.powf(l0 + (l1 - l0) * i as f64 / (n - 1) as f64))
                .collect()
        }
    };
    let design = a.input.design()?;
    let model = a.solver.model(&design)?;
    let drive = match a.drive {
        DriveArg::SmallSignal => FrequencyDrive::SmallSignal,
        DriveArg::Ac => FrequencyDrive::Ac,
    };
    let frame = match a.mechanics.mechanics {
        MechanicsArg::Linear => {
            a.mechanics.check()?;
            None
        }
        MechanicsArg::Frame => {
            if a.mechanics.shuttle_expansion {
                return Err(Failure::input(
                    "--shuttle-expansion is not available in the frequency response (it has no oscillating shuttle-mean rise)",
                ));
            }
            Some(a.mechanics.frame_options())
        }
        MechanicsArg::Nonlinear => {
            return Err(Failure::input(
                "--mechanics nonlinear has no small-signal response: use linear (quasi-static closed form) or frame (with inertia and damping)",
            ));
        }
    };
    let (r, resonance) =
        etact::frequency_response(model.as_ref(), frame.as_ref(), &frequencies, drive)?;
    match format {
        Format::Json => json(out, &r)?,
        Format::Csv => csv(out, &r)?,
        _ => text(out, &r, resonance)?,
    }
    Ok(())
}

fn json(out: &mut impl Write, r: &FrequencyResponse) -> std::io::Result<()> {
    crate::output::json_line(out, &r.to_json())
}

fn csv(out: &mut impl Write, r: &FrequencyResponse) -> std::io::Result<()> {
    let ac = r.drive == FrequencyDrive::Ac;
    let mut header = vec!["frequency_Hz".to_string()];
    if ac {
        header.push("response_frequency_Hz".into());
    }
    for (name, _) in &r.outputs {
        for part in ["magnitude", "magnitude_dB", "phase_deg"] {
            header.push(format!("{name}.{part}"));
        }
    }
    writeln!(out, "{}", header.join(","))?;
    for (i, f) in r.frequency_hz.iter().enumerate() {
        let mut row = vec![format!("{f:e}")];
        if ac {
            row.push(format!("{:e}", r.response_frequency_hz[i]));
        }
        for (_, o) in &r.outputs {
            row.push(format!("{:e}", o.magnitude[i]));
            row.push(format!("{:e}", o.magnitude_db[i]));
            row.push(format!("{:e}", o.phase_deg[i]));
        }
        writeln!(out, "{}", row.join(","))?;
    }
    Ok(())
}

fn text(
    out: &mut impl Write,
    r: &FrequencyResponse,
    resonance: Option<(f64, f64)>,
) -> std::io::Result<()> {
    let u = r.drive_unit;
    writeln!(out, "{}", r.explanation())?;
    if let Some((f1, q)) = resonance {
        writeln!(
            out,
            "frame inertia and damping: first natural frequency {f1:.6e} Hz, quality factor {q:.4e}"
        )?;
    }
    let per = match r.drive {
        FrequencyDrive::SmallSignal => format!("per {u}"),
        FrequencyDrive::Ac => "mean".to_string(),
    };
    for ((name, o), ((_, c), (_, p))) in r
        .outputs
        .iter()
        .zip(r.cutoff_hz.iter().zip(&r.phase_at_cutoff_deg))
    {
        match (c, p) {
            (Some(c), Some(p)) => writeln!(
                out,
                "  {name:<20} DC {:.6e} {per}, −3 dB cut-off {c:.6e} Hz (phase {p:.3}°)",
                o.dc
            )?,
            _ => writeln!(
                out,
                "  {name:<20} no DC response (constant with constant properties)"
            )?,
        }
    }
    write!(out, "{:>14}", "f [Hz]")?;
    for (name, _) in &r.outputs {
        write!(out, " {:>24}", format!("{name} dB/deg"))?;
    }
    writeln!(out)?;
    for (i, f) in r.frequency_hz.iter().enumerate() {
        write!(out, "{f:>14.6e}")?;
        for (_, o) in &r.outputs {
            write!(out, " {:>12.4} {:>11.3}", o.magnitude_db[i], o.phase_deg[i])?;
        }
        writeln!(out)?;
    }
    Ok(())
}
