//! `etact-validation --out DIR [--reduced] [--force]`: writes the validation report.
//!
//! Exit codes: 0 every criterion holds; 1 a criterion fails (the report is still
//! written); 2 bad arguments or an existing non-empty output directory without
//! `--force`; 3 the report could not be produced.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use etact_validation::{Resolution, ValidationError, ValidationOptions, run};

/// Writes the validation report of the etact models (the paper's Figs. 5, 6, 9, 10 and
/// Table 5) into a directory: index.html, report.md, SVG figures and CSV curves.
#[derive(Debug, Parser)]
#[command(name = "etact-validation", version)]
struct Cli {
    /// Report directory (created if absent; must be empty unless --force).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Coarser sampling of the curves (same grid and criteria), for quick checks.
    #[arg(long)]
    reduced: bool,
    /// Write into an existing non-empty directory.
    #[arg(long)]
    force: bool,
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
    let options = ValidationOptions {
        out_dir: cli.out,
        resolution: if cli.reduced {
            Resolution::Reduced
        } else {
            Resolution::Full
        },
        force: cli.force,
    };
    match run(&options) {
        Ok(outcome) => {
            for c in &outcome.criteria {
                println!(
                    "{:4}  {}: {:.3e} {} (limit {})",
                    if c.passed { "ok" } else { "FAIL" },
                    c.name,
                    c.measured,
                    c.unit,
                    c.limit_text
                );
            }
            for s in &outcome.statements {
                println!(
                    "{:4}  paper: {} — {}",
                    if s.reproduced { "yes" } else { "no" },
                    s.claim,
                    s.detail
                );
            }
            println!(
                "report written to {} in {:.2} s",
                outcome.out_dir.join("index.html").display(),
                outcome.elapsed.as_secs_f64()
            );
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
        Err(
            e @ (ValidationError::OutDirNotEmpty { .. } | ValidationError::NotADirectory { .. }),
        ) => {
            eprintln!("etact-validation: {e}");
            ExitCode::from(2)
        }
        Err(e) => {
            eprintln!("etact-validation: {e}");
            ExitCode::from(3)
        }
    }
}
