//! `etact`: transient temperature, displacement and force of V- and Z-shaped
//! electrothermal microactuators, from the closed-form model or the finite-volume
//! simulation.
//!
//! The binary parses arguments and prints; every number comes from the `etact`
//! library. Exit codes: 0 success, 1 a computation or a software check failed, 2 bad
//! input (parameters, options, an output path that cannot be used).

// Doc comments here are the command's help text, with units in brackets (`[s]`), not
// rustdoc links.
#![allow(rustdoc::broken_intra_doc_links)]

mod args;
mod commands;
mod failure;
mod interrupt;
mod output;
mod progress;

use std::io::{self, Write};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

use commands::{
    compare, cycles, fit, frequency_response, max_frequency, optimize, profile, simulate, summary,
    sweep, validate,
};
use failure::Failure;

/// The exit codes, as documented in the help text and the README.
const EXIT_CODES: &str = "Exit codes: 0 success; 1 a computation or a software check \
failed; 2 bad input (parameters, options, an output path that cannot be used).";

#[derive(Parser)]
#[command(
    name = "etact",
    version,
    about = "Dynamics of V- and Z-shaped electrothermal microactuators",
    long_about = format!("Dynamics of V- and Z-shaped electrothermal microactuators: \
temperature, shuttle displacement and force over time when a voltage is switched on and off, \
from the closed-form Fourier-series model (default) or an independent finite-volume simulation \
integrated with SUNDIALS CVODE.\n\nParameters are a JSON file in SI units (see \
data/paper-table2-v.json); without --params the paper's Table 2 V-shaped case in vacuum is \
used. Temperatures are rises above the ambient (_K columns named rise) and absolute \
temperatures (named temperature).\n\n{EXIT_CODES}"),
    after_help = EXIT_CODES
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Steady state, eigenvalues, time constants, rise time and mechanics of one design.
    Summary(summary::SummaryArgs),
    /// Time response to the drive: temperatures, displacement and force over time.
    Simulate(simulate::SimulateArgs),
    /// Pulse-train operation cycle by cycle until the periodic steady state.
    Cycles(cycles::CyclesArgs),
    /// Highest pulse frequency that leaves a residual displacement below a fraction of
    /// the stroke.
    MaxFrequency(max_frequency::MaxFrequencyArgs),
    /// Small-signal frequency response (Bode plot) about the DC drive, with the −3 dB
    /// cut-off of each output.
    FrequencyResponse(frequency_response::FrequencyResponseArgs),
    /// Fit free keys of the design to measured data, with standard errors, 95 %
    /// intervals and correlations.
    Fit(fit::FitArgs),
    /// Temperature rise along the whole actuator at one time.
    Profile(profile::ProfileArgs),
    /// The comparison benchmark of a U-shaped actuator with the V and Z of the same
    /// span, thin-beam section and voltage (the paper's Fig. 7).
    Compare(compare::CompareArgs),
    /// Many designs from a spec file into CSV or Parquet (all cores, or one shard).
    Sweep(sweep::SweepArgs),
    /// Best design for one output under constraints, re-evaluated with the FV solver.
    Optimize(optimize::OptimizeArgs),
    /// Write the validation report (the paper's figures, analytical against finite
    /// volumes) into a directory.
    Validate(validate::ValidateArgs),
    /// Write the report page of one design (transient, profiles, mechanics, pulse train,
    /// warnings, every number with its CSV) into a directory.
    Report(commands::report::ReportArgs),
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) if e.use_stderr() => {
            eprint!("etact: {}", e.render());
            return ExitCode::from(2);
        }
        Err(e) => {
            let _ = e.print();
            return ExitCode::SUCCESS;
        }
    };
    let stdout = io::stdout();
    let mut out = io::BufWriter::new(stdout.lock());
    let result = match &cli.command {
        Command::Summary(a) => summary::run(a, &mut out),
        Command::Simulate(a) => simulate::run(a, &mut out),
        Command::Cycles(a) => cycles::run(a, &mut out),
        Command::MaxFrequency(a) => max_frequency::run(a, &mut out),
        Command::FrequencyResponse(a) => frequency_response::run(a, &mut out),
        Command::Fit(a) => fit::run(a, &mut out),
        Command::Profile(a) => profile::run(a, &mut out),
        Command::Compare(a) => compare::run(a, &mut out),
        Command::Sweep(a) => sweep::run(a, &mut out),
        Command::Optimize(a) => optimize::run(a, &mut out),
        Command::Validate(a) => validate::run(a, &mut out),
        Command::Report(a) => commands::report::run(a, &mut out),
    }
    .and_then(|()| out.flush().map_err(Failure::from));
    match result {
        Ok(()) => ExitCode::SUCCESS,
        // A reader that stopped reading (`| head`) is not a failure.
        Err(f) if f.closed_pipe => ExitCode::SUCCESS,
        Err(f) => {
            let _ = out.flush();
            eprintln!("etact: error: {}", f.message);
            ExitCode::from(f.code)
        }
    }
}
