//! `etact-work-precision --out DIR [--quick]`: runs the work-precision study of the
//! finite-volume solver on the Fig. 5 cycle and writes `work-precision.csv`, `.md` and
//! `.svg` into DIR (intended: `report/work-precision/`, beside the validation report).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use etact_actuator::{Medium, Shape};
use etact_benches::{FIG5_SAMPLES, Method, Plan, fig5_problem, headlines, run_study, write_report};

/// Work-precision study of the finite-volume solver against the closed form.
#[derive(Debug, Parser)]
#[command(name = "etact-work-precision", version)]
struct Cli {
    /// Output directory (created if needed; existing study files are overwritten).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Small grid set (22, 45, 90 cells/beam; rtol 1e-3, 1e-6, 1e-9), each run timed
    /// once and 161 output times: for tests, not for timing.
    #[arg(long)]
    quick: bool,
    /// Paper shape.
    #[arg(long, default_value = "v", value_parser = ["v", "z"])]
    shape: String,
    /// Medium.
    #[arg(long, default_value = "vacuum", value_parser = ["vacuum", "air"])]
    medium: String,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("etact-work-precision: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> anyhow::Result<()> {
    let shape = if cli.shape == "z" { Shape::Z } else { Shape::V };
    let medium = if cli.medium == "air" {
        Medium::Air
    } else {
        Medium::Vacuum
    };
    let (plan, samples) = if cli.quick {
        (Plan::quick(), 161)
    } else {
        (Plan::full(), FIG5_SAMPLES)
    };
    let (problem, expected) = fig5_problem(shape, medium, samples)?;
    let study = run_study(&plan, &problem, &expected, |r| {
        eprintln!(
            "{:<24} {:>5} unknowns {:>6} steps {:>10.3} ms  error {:.2e} K (space {:.2e}, time {:.2e})",
            r.config.label(),
            r.unknowns,
            r.steps.map_or("-".to_string(), |n| n.to_string()),
            r.median_s * 1e3,
            r.total.max(),
            r.spatial.max(),
            if r.config.method == Method::Exact {
                0.0
            } else {
                r.time.max()
            },
        );
    })?;
    for path in write_report(&study, &cli.out)? {
        println!("{}", path.display());
    }
    print!("{}", headlines(&study));
    Ok(())
}
