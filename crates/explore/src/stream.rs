//! A sweep streamed to its file in bounded memory, atomically and resumably.
//!
//! The designs (of the sweep, or of one shard) are evaluated in segments of
//! [`SEGMENT_DESIGNS`], each on all threads of the current rayon pool and written, in
//! design order, as one Parquet file into a directory beside the target,
//! `.<name>.partial/`: written under a temporary name and renamed when complete, so a
//! segment file is whole or absent. The directory's `state.json` records the spec's hash,
//! the shard and the segment size; each segment records its counts (designs, errors,
//! feasible, the least violating) and the running checksum of the rows so far. When every
//! segment is done the target is written from the segments (Pareto flags from a streamed
//! non-dominated front, a part's record of its rows), under a temporary name beside it,
//! and renamed into place; then the directory goes. An interrupted sweep (killed, out of
//! time on a cluster node) leaves no file at the target's name, and a rerun with `resume`
//! continues after its last complete segment: the target is byte for byte that of an
//! uninterrupted run. Memory is that of one segment, whatever the number of designs.

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::ExploreError;
use crate::plan::Plan;
use crate::sweep::{
    FileFormat, Fnv64, META_KEY, PartRecord, Shard, checksum_rows, filter_feasible, insert_pareto,
};
use crate::table::{ColumnData, ParquetSink, Table};

/// Designs per segment: the unit of writing and of resuming (a Parquet row group of the
/// target).
pub const SEGMENT_DESIGNS: usize = 16_384;

/// The key of a segment's record in its Parquet metadata.
const SEGMENT_KEY: &str = "etact-segment";

/// How a sweep is written to its file.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FileOptions {
    /// One shard of the designs (a part for merge), or all of them.
    pub shard: Option<Shard>,
    /// Continue an interrupted sweep of the same spec and shard into this file (and
    /// start afresh if there is none).
    pub resume: bool,
    /// Replace an existing file, and discard an interrupted sweep that is not resumed.
    pub overwrite: bool,
}

/// What a streamed sweep did.
#[derive(Debug, Clone)]
pub struct FileSummary {
    /// Designs of the sweep (or shard), all evaluated now or before an interruption.
    pub evaluated: usize,
    /// Of them, those taken from the interrupted run.
    pub resumed: usize,
    /// Designs with an error.
    pub errors: usize,
    /// Designs meeting every constraint.
    pub feasible: usize,
    /// Rows written (fewer than the designs with the filter).
    pub rows: usize,
    /// Wall-clock time of the evaluation, segments included, in this run.
    pub compute: Duration,
    /// Wall-clock time of the whole run, the final file included.
    pub elapsed: Duration,
    /// Index, violation and description of the least violating design, when none is
    /// feasible.
    pub least_violating: Option<(usize, f64, String)>,
}

impl FileSummary {
    /// The error of a sweep where no design meets the constraints.
    pub fn infeasible(&self) -> Option<ExploreError> {
        let (index, _, detail) = self.least_violating.clone()?;
        Some(ExploreError::Infeasible {
            designs: self.evaluated,
            index,
            detail,
        })
    }
}

/// What `state.json` of an interrupted sweep records: a resumed run must match it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct State {
    version: u32,
    spec_hash: String,
    designs: usize,
    shard: Option<Shard>,
    segment_designs: usize,
    filter: bool,
    pareto: Vec<(String, bool)>,
}

/// What a segment records of itself.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct SegmentRecord {
    evaluated: usize,
    errors: usize,
    feasible: usize,
    rows: usize,
    /// The least violating design: index, violation (as the bits of an f64: infinite
    /// for an error), description.
    least: Option<(usize, u64, String)>,
    /// The checksum of the rows of this and every earlier segment.
    checksum: Fnv64,
}

/// The directory of an interrupted sweep of `path`.
pub fn partial_dir(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map_or_else(|| "sweep".into(), |n| n.to_string_lossy().into_owned());
    path.with_file_name(format!(".{name}.partial"))
}

fn segment_path(dir: &Path, k: usize) -> PathBuf {
    dir.join(format!("segment-{k:08}.parquet"))
}

/// Writes `bytes` to `path` under a temporary name beside it, then renames.
fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ExploreError> {
    let tmp = path.with_extension("tmp");
    std::fs::write(&tmp, bytes).map_err(|e| ExploreError::io(&tmp, e))?;
    std::fs::rename(&tmp, path).map_err(|e| ExploreError::io(path, e))
}

/// Whether process `pid` runs (Linux: its /proc entry).
fn alive(pid: u32) -> bool {
    Path::new(&format!("/proc/{pid}")).exists()
}

/// Removes the temporary outputs (`.<stem>.tmp-<pid>.<ext>`) that runs killed while
/// writing `path` left beside it, those whose process is gone.
fn remove_dead_temporaries(path: &Path) {
    let stem = path
        .file_stem()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let prefix = format!(".{stem}.tmp-");
    let ext = path
        .extension()
        .map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let pid = name
            .strip_prefix(&prefix)
            .and_then(|r| r.strip_suffix(&ext))
            .and_then(|p| p.parse::<u32>().ok());
        if let Some(pid) = pid {
            if pid != std::process::id() && !alive(pid) {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
}

/// Takes the directory's lock for this process: refuses when another live process holds
/// it (two sweeps into one file), takes over a dead one's.
fn lock(dir: &Path, target: &Path) -> Result<(), ExploreError> {
    let lock = dir.join("lock");
    if let Ok(text) = std::fs::read_to_string(&lock) {
        if let Ok(pid) = text.trim().parse::<u32>() {
            if pid != std::process::id() && alive(pid) {
                return Err(ExploreError::spec(format!(
                    "{}: another sweep (process {pid}) is writing this file",
                    target.display()
                )));
            }
        }
    }
    write_atomic(&lock, std::process::id().to_string().as_bytes())
}

/// How many segments of an interrupted sweep are complete (from the first, in order),
/// with their records.
fn completed(dir: &Path, segments: usize) -> Result<Vec<SegmentRecord>, ExploreError> {
    let mut done = Vec::new();
    for k in 0..segments {
        let p = segment_path(dir, k);
        if !p.is_file() {
            break;
        }
        match read_segment_record(&p) {
            Ok(r) => done.push(r),
            // A segment that cannot be read is recomputed, as are those after it.
            Err(_) => break,
        }
    }
    Ok(done)
}

fn read_segment_record(p: &Path) -> Result<SegmentRecord, ExploreError> {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let f = std::fs::File::open(p).map_err(|e| ExploreError::io(p, e))?;
    let r = SerializedFileReader::new(f)?;
    let kv = r.metadata().file_metadata().key_value_metadata();
    let json = kv
        .and_then(|v| v.iter().find(|k| k.key == SEGMENT_KEY))
        .and_then(|k| k.value.clone())
        .ok_or_else(|| ExploreError::Merge(format!("{}: no segment record", p.display())))?;
    serde_json::from_str(&json)
        .map_err(|e| ExploreError::Merge(format!("{}: bad segment record: {e}", p.display())))
}

/// The non-dominated set of the feasible rows, streamed: a candidate dominated by a
/// member of the front so far is not on the final front; one that is not removes the
/// members it dominates. The same set as [`crate::pareto::non_dominated`] over all rows
/// (equal points do not dominate each other and are all kept), in memory of the front's
/// size.
#[derive(Debug, Default)]
struct Front {
    members: Vec<(i64, Vec<f64>)>,
}

impl Front {
    fn offer(&mut self, design: i64, p: Vec<f64>) {
        let dominates = |q: &[f64], p: &[f64]| {
            q.iter().zip(p).all(|(a, b)| a >= b) && q.iter().zip(p).any(|(a, b)| a > b)
        };
        if self.members.iter().any(|(_, q)| dominates(q, &p)) {
            return;
        }
        self.members.retain(|(_, q)| !dominates(&p, q));
        self.members.push((design, p));
    }

    fn designs(&self) -> std::collections::HashSet<i64> {
        self.members.iter().map(|(d, _)| *d).collect()
    }
}

/// The cost of a sweep measured on a few of its designs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Designs evaluated for it.
    pub sampled: usize,
    /// Mean wall-clock time of one design on one thread \[s\].
    pub seconds_per_design: f64,
    /// Mean length of a row of the CSV output \[B\].
    pub bytes_per_row: f64,
}

impl Plan {
    /// The cost of the sweep (or shard) of `count` designs, from up to 8 of them spread
    /// over it, evaluated one after the other (fewer if they take over 2 s in all).
    pub fn estimate(&self, shard: Option<Shard>, count: usize) -> Estimate {
        let (offset, stride, _) = Shard::geometry(shard, self.design_count());
        let want = count.min(8);
        let t0 = Instant::now();
        let mut indices = Vec::new();
        let mut rows = Vec::new();
        for k in 0..want {
            let j = k * count / want.max(1);
            let i = offset + stride * j;
            rows.push(self.row(i));
            indices.push(i);
            if t0.elapsed().as_secs_f64() > 2.0 {
                break;
            }
        }
        let secs = t0.elapsed().as_secs_f64();
        let t = self.columns_of(&indices, &rows).table;
        let mut line = String::new();
        let mut bytes = 0usize;
        for r in 0..t.rows() {
            line.clear();
            t.csv_row(r, &mut line);
            bytes += line.len();
        }
        let n = rows.len().max(1) as f64;
        Estimate {
            sampled: rows.len(),
            seconds_per_design: secs / n,
            bytes_per_row: bytes as f64 / n,
        }
    }

    /// Runs the sweep (or one shard of it) on the current rayon pool into `path` (`.csv`
    /// or `.parquet`), streamed in segments (see the module notes); `progress` is told
    /// of designs done, in batches.
    pub fn run_to_file(
        &self,
        path: &Path,
        options: FileOptions,
        progress: Option<&(dyn Fn(u64) + Sync)>,
    ) -> Result<FileSummary, ExploreError> {
        let start = Instant::now();
        let format = FileFormat::of(path)?;
        let shard = options.shard;
        let meta = self.meta(shard);
        let (offset, stride, count) = Shard::geometry(shard, self.design_count());
        let segments = count.div_ceil(SEGMENT_DESIGNS).max(1);
        let state = State {
            version: 1,
            spec_hash: meta.spec_hash.clone(),
            designs: meta.designs,
            shard,
            segment_designs: SEGMENT_DESIGNS,
            filter: meta.filter,
            pareto: meta.pareto.clone(),
        };
        let dir = partial_dir(path);
        remove_dead_temporaries(path);
        let mut records = open_partial(path, &dir, &state, options, segments)?;
        let resumed_segments = records.len();
        let resumed = (resumed_segments * SEGMENT_DESIGNS).min(count);
        if let Some(p) = progress {
            p(resumed as u64);
        }
        let mut compute = Duration::ZERO;
        let written = self.evaluate_segments(
            &dir,
            (offset, stride, count),
            resumed_segments..segments,
            records.last().map_or_else(Fnv64::default, |r| r.checksum),
            shard,
            progress,
            &mut compute,
        )?;
        records.extend(written);
        let checksum = records.last().map_or_else(Fnv64::default, |r| r.checksum);
        let (errors, feasible, rows, least) = totals(&records);
        // The Pareto front, streamed over the segments.
        let front = if shard.is_none() && !meta.pareto.is_empty() {
            Some(pareto_front(&dir, segments, &meta.pareto)?)
        } else {
            None
        };
        // The target, from the segments.
        let mut meta = meta;
        if shard.is_some() {
            meta.part = Some(PartRecord::of(shard, meta.designs, rows, checksum));
        }
        let tmp = crate::sweep::temporary_beside(path);
        let written = write_from_segments(&dir, segments, &tmp, format, &mut meta, front.as_ref());
        if let Err(e) = written {
            let _ = std::fs::remove_file(&tmp);
            return Err(e);
        }
        std::fs::rename(&tmp, path).map_err(|e| ExploreError::io(path, e))?;
        std::fs::remove_dir_all(&dir).map_err(|e| ExploreError::io(&dir, e))?;
        Ok(FileSummary {
            evaluated: count,
            resumed,
            errors,
            feasible,
            rows,
            compute,
            elapsed: start.elapsed(),
            least_violating: (feasible == 0 && count > 0).then_some(least).flatten(),
        })
    }

    /// Evaluates the segments `range` (each on the pool) and stores each (tabulated,
    /// checked and written by a thread of their own while the pool evaluates the next,
    /// at most one waiting); `checksum` is that of the rows before them. Returns their
    /// records; adds the evaluation's wall-clock time to `compute`.
    #[allow(clippy::too_many_arguments)] // one argument per part of the run's state
    fn evaluate_segments(
        &self,
        dir: &Path,
        (offset, stride, count): (usize, usize, usize),
        range: std::ops::Range<usize>,
        checksum: Fnv64,
        shard: Option<Shard>,
        progress: Option<&(dyn Fn(u64) + Sync)>,
        compute: &mut Duration,
    ) -> Result<Vec<SegmentRecord>, ExploreError> {
        // The segments still to do: evaluated on the pool, written by a thread of their
        // own while the next is evaluated (at most one waiting).
        let mut checksum = checksum;
        let (tx, rx) =
            std::sync::mpsc::sync_channel::<(usize, Vec<usize>, Vec<crate::sweep::Row>)>(1);
        std::thread::scope(|scope| -> Result<Vec<SegmentRecord>, ExploreError> {
            let checksum = &mut checksum;
            // Tabulated, checked and written by a thread of their own while the pool
            // evaluates the next segment.
            let writer = scope.spawn(move || -> Result<Vec<SegmentRecord>, ExploreError> {
                let mut out = Vec::new();
                for (k, indices, rows) in rx {
                    let t = self.columns_of(&indices, &rows);
                    drop(rows);
                    let table = if self.filter {
                        filter_feasible(&t.table)
                    } else {
                        t.table
                    };
                    // A part's checksum of its rows (a whole sweep's file has none).
                    if shard.is_some() {
                        *checksum = checksum_rows(&table, *checksum);
                    }
                    let record = SegmentRecord {
                        evaluated: indices.len(),
                        errors: t.errors,
                        feasible: t.feasible,
                        rows: table.rows(),
                        least: t.least.map(|(i, v, d)| (i, v.to_bits(), d)),
                        checksum: *checksum,
                    };
                    let json = serde_json::to_string(&record).expect("record serialises");
                    let p = segment_path(dir, k);
                    let tmp = p.with_extension("tmp");
                    let mut sink = ParquetSink::create(
                        &tmp,
                        &table.schema(),
                        &[(SEGMENT_KEY.to_string(), json)],
                    )?;
                    sink.write_range(&table, 0, table.rows())?;
                    sink.close()?;
                    std::fs::rename(&tmp, &p).map_err(|e| ExploreError::io(&p, e))?;
                    out.push(record);
                }
                Ok(out)
            });
            for k in range {
                let t0 = Instant::now();
                let js = k * SEGMENT_DESIGNS..((k + 1) * SEGMENT_DESIGNS).min(count);
                let indices: Vec<usize> = js.map(|j| offset + stride * j).collect();
                let rows = self.rows(&indices, progress);
                *compute += t0.elapsed();
                if tx.send((k, indices, rows)).is_err() {
                    // The writer stopped on an error: it says which.
                    break;
                }
            }
            drop(tx);
            writer.join().expect("the segment writer does not panic")
        })
    }
}

/// Opens the directory of the segments: continues an interrupted sweep (`resume`, its
/// state matching), discards it (`overwrite`), refuses it otherwise, or creates it.
/// Returns the records of the segments already done.
fn open_partial(
    path: &Path,
    dir: &Path,
    state: &State,
    options: FileOptions,
    segments: usize,
) -> Result<Vec<SegmentRecord>, ExploreError> {
    let mut records = Vec::new();
    if dir.exists() {
        let found: Option<State> = std::fs::read_to_string(dir.join("state.json"))
            .ok()
            .and_then(|t| serde_json::from_str(&t).ok());
        if options.resume {
            lock(dir, path)?;
            if found.as_ref() != Some(state) {
                return Err(ExploreError::spec(format!(
                    "{}: the interrupted sweep in {} is of another spec or shard, or unreadable: it cannot be continued by this one (discard it to start afresh)",
                    path.display(),
                    dir.display()
                )));
            }
            records = completed(dir, segments)?;
        } else if options.overwrite {
            lock(dir, path)?;
            std::fs::remove_dir_all(dir).map_err(|e| ExploreError::io(dir, e))?;
        } else {
            let done = completed(dir, segments)?.len();
            return Err(ExploreError::spec(format!(
                "{}: an interrupted sweep of this file is in {} ({done} of {segments} segments of {SEGMENT_DESIGNS} designs done): resume it, or discard it to start afresh",
                path.display(),
                dir.display()
            )));
        }
    }
    if !dir.exists() {
        std::fs::create_dir(dir).map_err(|e| ExploreError::io(dir, e))?;
        lock(dir, path)?;
        let json = serde_json::to_string_pretty(&state).expect("state serialises");
        write_atomic(&dir.join("state.json"), json.as_bytes())?;
    }
    Ok(records)
}

/// The totals of the segments' records: errors, feasible designs, rows, and the least
/// violating design.
fn totals(records: &[SegmentRecord]) -> (usize, usize, usize, Option<(usize, f64, String)>) {
    let mut errors = 0;
    let mut feasible = 0;
    let mut rows = 0;
    let mut least: Option<(usize, f64, String)> = None;
    for r in records {
        errors += r.errors;
        feasible += r.feasible;
        rows += r.rows;
        if let Some((i, bits, d)) = &r.least {
            let v = f64::from_bits(*bits);
            if least.as_ref().is_none_or(|l| v < l.1) {
                least = Some((*i, v, d.clone()));
            }
        }
    }
    (errors, feasible, rows, least)
}

/// The designs on the Pareto front of the objectives (`true` = maximise), streamed over
/// the segments.
fn pareto_front(
    dir: &Path,
    segments: usize,
    objectives: &[(String, bool)],
) -> Result<std::collections::HashSet<i64>, ExploreError> {
    let mut front = Front::default();
    for k in 0..segments {
        let (_, t) = read_segment(&segment_path(dir, k))?;
        let ids = design_ids(&t)?;
        let feas = t.flags("feasible").expect("a feasible column");
        let cols: Vec<&[f64]> = objectives
            .iter()
            .map(|(n, _)| t.numbers(n).expect("objectives are numeric"))
            .collect();
        for r in 0..t.rows() {
            if !feas[r] {
                continue;
            }
            let p: Vec<f64> = cols
                .iter()
                .zip(objectives)
                .map(|(c, (_, max))| if *max { c[r] } else { -c[r] })
                .collect();
            if p.iter().all(|x| !x.is_nan()) {
                front.offer(ids[r], p);
            }
        }
    }
    Ok(front.designs())
}

fn read_segment(p: &Path) -> Result<(Vec<(String, String)>, Table), ExploreError> {
    Table::read_parquet(p)
}

fn design_ids(t: &Table) -> Result<Vec<i64>, ExploreError> {
    match t.column("design") {
        Some(ColumnData::Integer(v)) => Ok(v.iter().map(|x| x.unwrap_or(-1)).collect()),
        _ => Err(ExploreError::Merge(
            "a segment without a design column".into(),
        )),
    }
}

/// Writes the target (under its temporary name) from the segments: CSV or Parquet, one
/// row group per segment, with the Pareto flags of `front`'s designs.
fn write_from_segments(
    dir: &Path,
    segments: usize,
    tmp: &Path,
    format: FileFormat,
    meta: &mut crate::sweep::Meta,
    front: Option<&std::collections::HashSet<i64>>,
) -> Result<(), ExploreError> {
    let flagged = |mut t: Table| -> Result<Table, ExploreError> {
        if let Some(front) = front {
            let ids = design_ids(&t)?;
            insert_pareto(&mut t, ids.iter().map(|d| front.contains(d)).collect());
        }
        Ok(t)
    };
    let (_, first) = read_segment(&segment_path(dir, 0))?;
    let first = flagged(first)?;
    if meta.shard.is_some() {
        meta.columns = first.schema();
    }
    let json = serde_json::to_string(&*meta).expect("metadata serialises");
    match format {
        FileFormat::Csv => {
            let f = std::fs::File::create(tmp).map_err(|e| ExploreError::io(tmp, e))?;
            let mut w = std::io::BufWriter::new(f);
            let io = |e| ExploreError::io(tmp, e);
            let comment = meta.shard.is_some().then(|| format!("{META_KEY} {json}"));
            first
                .write_csv_header(&mut w, comment.as_deref())
                .map_err(io)?;
            first.write_csv_rows(&mut w).map_err(io)?;
            // Read and rendered on all threads, a window of segments at a time (their
            // bytes in memory), written in order.
            let window = rayon::current_num_threads().clamp(1, 8);
            let mut k = 1;
            while k < segments {
                let end = (k + window).min(segments);
                let chunks: Vec<Vec<u8>> = (k..end)
                    .into_par_iter()
                    .map(|s| -> Result<Vec<u8>, ExploreError> {
                        let (_, t) = read_segment(&segment_path(dir, s))?;
                        let mut bytes = Vec::new();
                        flagged(t)?
                            .write_csv_rows(&mut bytes)
                            .map_err(|e| ExploreError::io(tmp, e))?;
                        Ok(bytes)
                    })
                    .collect::<Result<_, _>>()?;
                for c in chunks {
                    std::io::Write::write_all(&mut w, &c).map_err(io)?;
                }
                k = end;
            }
            std::io::Write::flush(&mut w).map_err(io)?;
        }
        FileFormat::Parquet => {
            let mut sink =
                ParquetSink::create(tmp, &first.schema(), &[(META_KEY.to_string(), json)])?;
            sink.write_range(&first, 0, first.rows())?;
            // Read on all threads a window at a time, encoded in order.
            let window = rayon::current_num_threads().clamp(1, 8);
            let mut k = 1;
            while k < segments {
                let end = (k + window).min(segments);
                let tables: Vec<Table> = (k..end)
                    .into_par_iter()
                    .map(|s| flagged(read_segment(&segment_path(dir, s))?.1))
                    .collect::<Result<_, _>>()?;
                for t in tables {
                    sink.write_range(&t, 0, t.rows())?;
                }
                k = end;
            }
            sink.close()?;
        }
    }
    Ok(())
}
