//! `etact-fv-cycle-stats`: the Fig. 5 cycle (8 ms heating + 8 ms cooling, 1001 uniform
//! output times) of the paper's Table 2 V case through `FvSolver::solve_cvode`,
//! printing CVODE's counters and the median wall time of repeated runs in the same
//! one-line `key=value` format as the bare C driver `benches/bare-cvode/bare_cvode.c`,
//! so that `benches/bare-cvode/run.sh` can put both side by side.
//!
//! - `etact-fv-cycle-stats design --medium vacuum|air` prints the design quantities
//!   the C driver assembles its grid from (shortest round-trip decimals, so the C side
//!   reads the same doubles).
//! - `etact-fv-cycle-stats run --medium M --grid full|half --rtol R --atol A --runs N`
//!   times N calls of `solve_cvode` (each builds, runs and frees its CVODE integrator
//!   and reduces all 1001 outputs; the grid is assembled once, outside the timing).

use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand, ValueEnum};
use etact_actuator::{Design, Medium, Params, uniform_times};
use etact_fv::{FvOptions, FvSolver};

/// Cells per beam of the Fig. 5 bench (420 unknowns on the full grid).
const CELLS: usize = 180;
/// Output times over the 16 ms cycle, as in the `fv_cycle` bench.
const OUTPUTS: usize = 1001;
/// End of the cycle \[s\].
const T_END: f64 = 16e-3;

/// Fig. 5 cycle statistics of the Rust CVODE wrapper.
#[derive(Debug, Parser)]
#[command(name = "etact-fv-cycle-stats", version)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum MediumArg {
    Vacuum,
    Air,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Grid {
    /// 2·180 beam cells + 60 shuttle cells = 420 unknowns.
    Full,
    /// The left half with the symmetry face at the shuttle centre (210 unknowns).
    Half,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Prints the design quantities of the V case, one `name value` per line.
    Design {
        #[arg(long, value_enum, default_value = "vacuum")]
        medium: MediumArg,
    },
    /// Times the cycle and prints one `key=value` line.
    Run {
        #[arg(long, value_enum, default_value = "vacuum")]
        medium: MediumArg,
        #[arg(long, value_enum, default_value = "full")]
        grid: Grid,
        #[arg(long, default_value_t = 1e-6)]
        rtol: f64,
        /// Absolute tolerance \[K\].
        #[arg(long, default_value_t = 1e-6)]
        atol: f64,
        /// Number of timed runs (the median is reported).
        #[arg(long, default_value_t = 9)]
        runs: usize,
    },
}

fn design(medium: MediumArg) -> anyhow::Result<Design> {
    let mut p = Params::paper_v();
    p.environment.medium = match medium {
        MediumArg::Vacuum => Medium::Vacuum,
        MediumArg::Air => Medium::Air,
    };
    Ok(Design::new(&p)?)
}

fn medium_name(medium: MediumArg) -> &'static str {
    match medium {
        MediumArg::Vacuum => "vacuum",
        MediumArg::Air => "air",
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn run(cli: &Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Design { medium } => {
            let d = design(medium)?;
            let p = &d.params;
            println!("conductivity {:e}", d.conductivity());
            println!("beam_area_total {:e}", d.beam_pairs() * d.beam_area);
            println!("shuttle_area {:e}", d.shuttle_area);
            println!("heat_capacity {:e}", d.heat_capacity);
            println!("loss_coefficient {:e}", d.loss_coefficient);
            println!("q_beam {:e}", d.q_beam);
            println!("q_shuttle {:e}", d.q_shuttle);
            println!("beam_length {:e}", d.beam_length);
            println!("shuttle_length {:e}", d.shuttle_length);
            println!("total_length {:e}", d.total_length);
            println!("heating_time {:e}", p.drive.heating_time);
        }
        Command::Run {
            medium,
            grid,
            rtol,
            atol,
            runs,
        } => {
            let d = design(medium)?;
            let options = FvOptions {
                cells_per_beam: CELLS,
                rtol,
                atol,
                symmetry: grid == Grid::Half,
                ..FvOptions::default()
            };
            let solver = FvSolver::new(&d, &options)?;
            anyhow::ensure!(
                (d.params.drive.heating_time + d.params.drive.cooling_time - T_END).abs() < 1e-12,
                "the V case is expected to be the 8 ms + 8 ms Fig. 5 cycle"
            );
            let times = uniform_times(T_END, OUTPUTS);
            let (samples, stats) = solver.solve_cvode(&times)?;
            let mut wall = Vec::with_capacity(runs.max(1));
            for _ in 0..runs.max(1) {
                let start = Instant::now();
                let out = std::hint::black_box(solver.solve_cvode(std::hint::black_box(&times)))?;
                wall.push(start.elapsed().as_secs_f64());
                anyhow::ensure!(out.1 == stats, "CVODE counters differ between runs");
            }
            let i_h = times
                .iter()
                .rposition(|&t| t <= d.params.drive.heating_time)
                .unwrap_or(0);
            let steady = solver.steady_state().sample;
            let last = samples.last().expect("1001 outputs");
            let min = wall.iter().copied().fold(f64::INFINITY, f64::min);
            println!(
                "impl=rust medium={} grid={} n={} rtol={rtol:e} atol={atol:e} steps={} rhs={} \
                 jac={} etf={} nni={} ncf={} setups={} runs={} ms_median={:.3} ms_min={:.3} \
                 beam_h={:.9} mid_h={:.9} beam_end={:.9} mid_end={:.9} steady_beam={:.9} \
                 steady_mid={:.9}",
                medium_name(medium),
                if grid == Grid::Half { "half" } else { "full" },
                solver.unknowns(),
                stats.steps,
                stats.rhs_evals,
                stats.jac_evals,
                stats.error_test_failures,
                stats.nonlinear_iterations,
                stats.nonlinear_convergence_failures,
                stats.linear_setups,
                wall.len(),
                median(wall) * 1e3,
                min * 1e3,
                samples[i_h].beam_mean_rise,
                samples[i_h].shuttle_mid_rise,
                last.beam_mean_rise,
                last.shuttle_mid_rise,
                steady.beam_mean_rise,
                steady.shuttle_mid_rise,
            );
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("etact-fv-cycle-stats: {e:#}");
            ExitCode::FAILURE
        }
    }
}
