//! `etact sweep`: many designs from a spec file into CSV or Parquet, on all cores, or one
//! shard of them (Slurm job arrays); `etact sweep merge` joins the shards.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};
use etact_explore::{ExploreError, Plan, Purpose, Shard, Spec, merge};

use crate::args::SolverArgs;
use crate::failure::Failure;
use crate::progress;

/// Evaluate the designs of a spec file (varied keys, sampling, outputs, constraints)
/// into a CSV or Parquet file, one row per design.
///
/// The spec (JSON): "base" (a parameter file or the parameters inline), "vary" (dotted
/// keys with "values", or "range"/"log_range" [lo, hi] with "steps"), "sampling"
/// ("grid", or {"method": "lhs"|"sobol", "n": N, "seed": S}), "outputs" (any key of
/// `etact summary --json`, e.g. steady.max_temperature_K, eigenvalues_per_m.0; plus
/// max_frequency_Hz, periodic.* at "pulse": {"frequency_Hz": F or "max", "residual": R,
/// "duty": D}, nonlinear.*), "constraints" (["periodic.stroke_m >= 5e-6", …]), "filter",
/// "pareto" ({"maximize": […], "minimize": […]}), "mechanics". See the README.
///
/// In the linear model the voltage scales the whole thermal response: the maximum
/// operating frequency and the rise time do not depend on drive.voltage.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct SweepArgs {
    #[command(subcommand)]
    command: Option<SweepCommand>,
    /// The spec file (JSON).
    #[arg(long, value_name = "FILE", required = true)]
    spec: Option<PathBuf>,
    /// Output file, .csv or .parquet.
    #[arg(long, value_name = "FILE", required = true)]
    out: Option<PathBuf>,
    /// Threads [default: all cores].
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=4096))]
    threads: Option<u16>,
    /// Evaluate one shard of the designs: K/N (design i is in shard i mod N + 1), or
    /// `slurm` for SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT. Join the parts with
    /// `etact sweep merge`.
    #[arg(long, value_name = "K/N|slurm")]
    shard: Option<String>,
    /// Continue an interrupted sweep into --out (killed, or out of time on a cluster
    /// node) after its last complete segment; start afresh if there is none. The file
    /// is then byte for byte that of an uninterrupted run.
    #[arg(long)]
    resume: bool,
    /// Overwrite an existing --out, and discard an interrupted sweep of it.
    #[arg(long)]
    force: bool,
    /// Run even when the up-front estimate is over an hour or the output would not fit
    /// on the disk.
    #[arg(long)]
    yes: bool,
    #[command(flatten)]
    solver: SolverArgs,
}

#[derive(Debug, Subcommand)]
enum SweepCommand {
    /// Join the parts of a sharded sweep into one file (the file one run writes),
    /// checking that they come from one spec and that no shard is missing or doubled.
    Merge(MergeArgs),
}

/// Arguments of `etact sweep merge`.
#[derive(Debug, Args)]
struct MergeArgs {
    /// The parts (.csv or .parquet), in any order.
    #[arg(required = true, value_name = "PARTS")]
    parts: Vec<PathBuf>,
    /// Output file, .csv or .parquet.
    #[arg(long, value_name = "FILE")]
    out: PathBuf,
    /// Overwrite an existing --out.
    #[arg(long)]
    force: bool,
}

impl From<ExploreError> for Failure {
    fn from(e: ExploreError) -> Self {
        if e.is_input() {
            Failure::input(e)
        } else {
            Failure::failed(e)
        }
    }
}

/// Reads and resolves a spec file.
pub fn plan(path: &Path, purpose: Purpose, solver: &SolverArgs) -> Result<Plan, Failure> {
    let (spec, dir) = Spec::from_file(path)?;
    Ok(Plan::new(&spec, &dir, purpose, Some(solver.settings()?))?)
}

/// Refuses an existing output without --force.
fn fresh(flag: &str, path: &Path, force: bool) -> Result<(), Failure> {
    if path.exists() && !force {
        return Err(Failure::input(format!(
            "{flag} {} exists: --force overwrites it",
            path.display()
        )));
    }
    Ok(())
}

/// Above this estimate the sweep asks for --yes \[s\].
const CONFIRM_SECONDS: f64 = 3600.0;

/// Runs the command.
pub fn run(a: &SweepArgs, out: &mut impl Write) -> Result<(), Failure> {
    if let Some(SweepCommand::Merge(m)) = &a.command {
        writable("merge --out", &m.out)?;
        fresh("merge --out", &m.out, m.force)?;
        let s = merge(&m.parts, &m.out)?;
        writeln!(
            out,
            "merged {} parts: {} rows of {} designs into {}",
            s.parts,
            s.rows,
            s.designs,
            m.out.display()
        )?;
        return Ok(());
    }
    let (Some(spec), Some(path)) = (&a.spec, &a.out) else {
        return Err(Failure::input("--spec and --out are required"));
    };
    etact_explore::FileFormat::of(path)?;
    writable("--out", path)?;
    fresh("--out", path, a.force)?;
    let partial = etact_explore::partial_dir(path);
    if partial.exists() && !a.resume && !a.force {
        return Err(Failure::input(format!(
            "--out {}: an interrupted sweep of it is in {}: --resume continues it, --force discards it",
            path.display(),
            partial.display()
        )));
    }
    let shard = match a.shard.as_deref() {
        None => None,
        Some("slurm") => {
            Some(Shard::from_slurm(|v| std::env::var(v).ok()).map_err(Failure::input)?)
        }
        Some(s) => Some(Shard::parse(s).map_err(|e| Failure::input(format!("--shard {e}")))?),
    };
    let plan = plan(spec, Purpose::Sweep, &a.solver)?;
    if let Some(note) = plan.voltage_note() {
        eprintln!("etact: note: {note}");
    }
    let to_do = Shard::geometry(shard, plan.design_count()).2;
    let threads = a.threads.map(usize::from);
    let n_threads = threads.unwrap_or_else(|| {
        std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
    });
    confirm(&plan, shard, to_do, n_threads, path, a.yes)?;
    let bar = progress::bar(to_do, "sweep");
    let tick = ticker(&bar, to_do);
    let cpu_before = cpu_seconds();
    let options = etact_explore::FileOptions {
        shard,
        resume: a.resume,
        overwrite: a.force,
    };
    let result =
        etact_explore::with_threads(threads, || plan.run_to_file(path, options, Some(&tick)))??;
    let cpu = cpu_seconds().zip(cpu_before).map(|(b, a)| b - a);
    bar.finish_and_clear();
    let total = result.elapsed.as_secs_f64();
    let secs = result.compute.as_secs_f64();
    let computed = result.evaluated - result.resumed;
    let rate = computed as f64 / secs.max(1e-9);
    // Per CPU-second: the rate per core whatever else shares the machine.
    let per_cpu = cpu.filter(|c| *c > 0.05).map_or(String::new(), |c| {
        format!(", {:.0} per CPU-second", computed as f64 / c)
    });
    writeln!(
        out,
        "{} designs{}{} in {secs:.3} s ({total:.3} s with writing): {rate:.0} designs/s on {n_threads} thread{} ({:.0} designs/s/thread{per_cpu}); {} with an error, {} feasible; wrote {} rows to {}{}",
        result.evaluated,
        shard.map_or(String::new(), |s| format!(
            " (shard {}/{} of {})",
            s.index,
            s.count,
            plan.design_count()
        )),
        if result.resumed > 0 {
            format!(" ({} resumed from the interrupted run)", result.resumed)
        } else {
            String::new()
        },
        if n_threads == 1 { "" } else { "s" },
        rate / n_threads as f64,
        result.errors,
        result.feasible,
        result.rows,
        path.display(),
        peak_memory().map_or(String::new(), |m| format!(
            "; peak memory {}",
            bytes_text(m)
        ))
    )?;
    if shard.is_none() && !plan.constraints().is_empty() {
        if let Some(e) = result.infeasible() {
            return Err(e.into());
        }
    }
    Ok(())
}

/// Prints the up-front estimate (designs × the cost measured on a few, the output's size
/// against the free disk) and refuses, without `yes`, a sweep over an hour or larger
/// than the disk.
fn confirm(
    plan: &Plan,
    shard: Option<Shard>,
    to_do: usize,
    n_threads: usize,
    path: &Path,
    yes: bool,
) -> Result<(), Failure> {
    let estimate = plan.estimate(shard, to_do);
    let seconds = estimate.seconds_per_design * to_do as f64 / n_threads as f64;
    let bytes = estimate.bytes_per_row * to_do as f64;
    let free = free_bytes(path);
    eprintln!(
        "etact: estimate: {to_do} designs × {:.3e} s (measured on {} of them) on {n_threads} thread{} ≈ {}; output about {} (CSV){}",
        estimate.seconds_per_design,
        estimate.sampled,
        if n_threads == 1 { "" } else { "s" },
        progress::human(std::time::Duration::from_secs_f64(seconds.min(1e15))),
        bytes_text(bytes),
        free.map_or(String::new(), |f| format!(", {} free", bytes_text(f)))
    );
    // The segments and the file, side by side for a moment: twice the output.
    let too_big = free.is_some_and(|f| 2.0 * bytes > f);
    if (seconds > CONFIRM_SECONDS || too_big) && !yes {
        return Err(Failure::input(format!(
            "the sweep would {}: --yes runs it anyway (or shard it: --shard K/N)",
            if too_big {
                format!(
                    "need about {} of disk for its output beside {} free",
                    bytes_text(2.0 * bytes),
                    bytes_text(free.unwrap_or(0.0))
                )
            } else {
                format!(
                    "take about {}",
                    progress::human(std::time::Duration::from_secs_f64(seconds.min(1e15)))
                )
            }
        )));
    }
    Ok(())
}

/// The progress callback: the bar, and without a terminal (a batch job's log) a line a
/// minute.
fn ticker(bar: &indicatif::ProgressBar, to_do: usize) -> impl Fn(u64) + Sync + '_ {
    let log = (bar.is_hidden()).then(|| {
        std::sync::Mutex::new((std::time::Instant::now(), std::time::Instant::now(), 0u64))
    });
    move |n: u64| {
        bar.inc(n);
        if let Some(log) = &log {
            let mut g = log
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            g.2 += n;
            if g.1.elapsed().as_secs_f64() >= 60.0 {
                g.1 = std::time::Instant::now();
                let done = g.2;
                let t = g.0.elapsed().as_secs_f64();
                let left = t / done.max(1) as f64 * to_do.saturating_sub(done as usize) as f64;
                eprintln!(
                    "etact: sweep: {done} of {to_do} designs ({:.1} %), about {} left",
                    100.0 * done as f64 / to_do.max(1) as f64,
                    progress::human(std::time::Duration::from_secs_f64(left.min(1e15)))
                );
            }
        }
    }
}

/// A size in B, kB, MB, GB.
fn bytes_text(b: f64) -> String {
    if b < 1e3 {
        format!("{b:.0} B")
    } else if b < 1e6 {
        format!("{:.1} kB", b / 1e3)
    } else if b < 1e9 {
        format!("{:.1} MB", b / 1e6)
    } else {
        format!("{:.2} GB", b / 1e9)
    }
}

/// Free space for an unprivileged user in the directory of `path` \[B\].
fn free_bytes(path: &Path) -> Option<f64> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let c = std::ffi::CString::new(dir.as_os_str().as_encoded_bytes()).ok()?;
    let mut s: libc::statvfs = unsafe { std::mem::zeroed() };
    // SAFETY: a valid C string and a zeroed statvfs the call fills.
    if unsafe { libc::statvfs(c.as_ptr(), &mut s) } != 0 {
        return None;
    }
    Some(s.f_bavail as f64 * s.f_frsize as f64)
}

/// The process's peak resident memory \[B\] (Linux: VmHWM).
fn peak_memory() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024.0)
}

/// User + system CPU time of this process so far \[s\] (Linux; `None` elsewhere), in the
/// kernel's clock ticks of 10 ms.
fn cpu_seconds() -> Option<f64> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (in parentheses, which may hold spaces).
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let ticks = f.get(11)?.parse::<f64>().ok()? + f.get(12)?.parse::<f64>().ok()?;
    Some(ticks / 100.0)
}

/// Refuses, before any computation, an output path the sweep could not write: an
/// existing directory, a missing parent directory or one that is a file, or a directory
/// where a file cannot be created (checked by creating and removing one).
fn writable(flag: &str, path: &std::path::Path) -> Result<(), Failure> {
    let shown = path.display();
    if path.is_dir() {
        return Err(Failure::input(format!(
            "{flag} {shown} is a directory: give a file name"
        )));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    if !parent.exists() {
        return Err(Failure::input(format!(
            "{flag} {shown}: the directory {} does not exist",
            parent.display()
        )));
    }
    if !parent.is_dir() {
        return Err(Failure::input(format!(
            "{flag} {shown}: {} is not a directory",
            parent.display()
        )));
    }
    let probe = parent.join(format!(".etact-write-check-{}", std::process::id()));
    match std::fs::File::create(&probe) {
        Ok(_) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(Failure::input(format!(
            "{flag} {shown}: cannot write in {}: {e}",
            parent.display()
        ))),
    }
}
