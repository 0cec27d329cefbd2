//! `etact-validation --out DIR [--reduced] [--force]`: writes the validation report.
//!
//! Exit codes: 0 every criterion holds; 1 a criterion fails (the report is still
//! written); 2 bad arguments or an existing non-empty output directory without
//! `--force`; 3 the report could not be produced.

use std::process::ExitCode;

use clap::Parser;
use etact_validation::{ValidateArgs, run};

/// Writes the validation report of the etact models (the paper's Figs. 5, 6, 9, 10 and
/// Table 5, pulse trains, mechanics) into a directory: index.html, report.md, SVG
/// figures and CSV curves.
#[derive(Debug, Parser)]
#[command(name = "etact-validation", version)]
struct Cli {
    #[command(flatten)]
    args: ValidateArgs,
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(2)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    match run(&cli.args.options()) {
        Ok(outcome) => {
            let _ = outcome.print(&mut std::io::stdout().lock());
            if outcome.passed() {
                ExitCode::SUCCESS
            } else {
                eprintln!(
                    "etact-validation: {} criteria failed",
                    outcome.failures().count()
                );
                ExitCode::from(1)
            }
        }
        Err(e) => {
            eprintln!("etact-validation: {e}");
            ExitCode::from(if e.is_usage() { 2 } else { 3 })
        }
    }
}
