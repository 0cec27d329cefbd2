//! Running a sweep: every design of a plan (or of one shard of it) on all threads of the
//! current rayon pool, in deterministic order; feasibility, Pareto flags, output files.

use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::error::ExploreError;
use crate::eval::{Cell, Evaluation};
use crate::plan::{Plan, Sense, VarKind, VarValue};
use crate::table::{Column, ColumnData, Kind, Table};

/// One of N equal parts of a sweep: design i belongs to shard `i mod N + 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1-based index K.
    pub index: usize,
    /// Number of shards N.
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` (1 ≤ K ≤ N).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| format!("`{text}`: expected K/N, e.g. 2/4"))?;
        let k: usize = k
            .trim()
            .parse()
            .map_err(|_| format!("`{text}`: K is not a number"))?;
        let n: usize = n
            .trim()
            .parse()
            .map_err(|_| format!("`{text}`: N is not a number"))?;
        if k == 0 || k > n {
            return Err(format!("`{text}`: need 1 ≤ K ≤ N"));
        }
        Ok(Self { index: k, count: n })
    }

    /// From a Slurm job array: `SLURM_ARRAY_TASK_ID` (0-based, or the array's own
    /// numbering starting at `SLURM_ARRAY_TASK_MIN`) and `SLURM_ARRAY_TASK_COUNT`.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Self, String> {
        let get = |name: &str| -> Result<usize, String> {
            let v = var(name)
                .ok_or_else(|| format!("{name} is not set (not in a Slurm job array?)"))?;
            v.trim()
                .parse()
                .map_err(|_| format!("{name} = `{v}` is not a number"))
        };
        let id = get("SLURM_ARRAY_TASK_ID")?;
        let count = get("SLURM_ARRAY_TASK_COUNT")?;
        let min = var("SLURM_ARRAY_TASK_MIN")
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or(0usize);
        let k = id
            .checked_sub(min)
            .filter(|k| *k < count)
            .ok_or_else(|| {
                format!("SLURM_ARRAY_TASK_ID = {id} is outside the array (min {min}, count {count}): use --array=0-{}", count.saturating_sub(1))
            })?;
        Ok(Self {
            index: k + 1,
            count,
        })
    }

    fn contains(self, design: usize) -> bool {
        design % self.count == self.index - 1
    }

    /// Its designs among `designs`: design j of the shard is `offset + stride·j`, for
    /// j < count; the whole sweep when `shard` is `None`.
    pub fn geometry(shard: Option<Self>, designs: usize) -> (usize, usize, usize) {
        match shard {
            None => (0, 1, designs),
            Some(s) => (
                s.index - 1,
                s.count,
                (designs + s.count - s.index) / s.count,
            ),
        }
    }

    /// How many of `designs` are in this shard.
    pub fn len_of(self, designs: usize) -> usize {
        Self::geometry(Some(self), designs).2
    }
}

/// The metadata a part of a sharded sweep carries (CSV: its first line; Parquet: the
/// file's key–value metadata), and the final file too, without the shard.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Meta {
    pub(crate) spec_hash: String,
    pub(crate) designs: usize,
    pub(crate) filter: bool,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(crate) pareto: Vec<(String, bool)>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) shard: Option<Shard>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub(crate) columns: Vec<(String, Kind)>,
    /// A part's own record, which merge checks.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(crate) part: Option<PartRecord>,
}

/// What a part of a sharded sweep records of its rows: the designs of its shard (their
/// count and the first and last), the rows written (fewer with the filter), and the
/// FNV-1a 64 checksum of the rows' canonical CSV text.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct PartRecord {
    pub(crate) evaluated: usize,
    pub(crate) first_design: Option<usize>,
    pub(crate) last_design: Option<usize>,
    pub(crate) rows: usize,
    pub(crate) checksum: String,
}

impl PartRecord {
    /// The record of a part of `shard` of a sweep of `designs`, with `rows` rows of
    /// checksum `sum`.
    pub(crate) fn of(shard: Option<Shard>, designs: usize, rows: usize, sum: Fnv64) -> Self {
        let (offset, stride, count) = Shard::geometry(shard, designs);
        Self {
            evaluated: count,
            first_design: (count > 0).then_some(offset),
            last_design: (count > 0).then(|| offset + stride * (count - 1)),
            rows,
            checksum: sum.hex(),
        }
    }
}

/// `sum` continued over a table's rows, as their canonical CSV lines: what a part's
/// checksum covers, whatever its format.
pub(crate) fn checksum_rows(t: &Table, mut sum: Fnv64) -> Fnv64 {
    let mut line = String::new();
    for r in 0..t.rows() {
        line.clear();
        t.csv_row(r, &mut line);
        sum.update(line.as_bytes());
    }
    sum
}

/// FNV-1a, 64 bits: a checksum whose value is fixed by its definition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) struct Fnv64(pub(crate) u64);

impl Default for Fnv64 {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl Fnv64 {
    pub(crate) fn update(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    pub(crate) fn hex(self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The key of the metadata in a Parquet file, and the prefix of a part's CSV comment.
pub(crate) const META_KEY: &str = "etact-sweep";

/// The result of a sweep (or of one shard of it).
#[derive(Debug, Clone)]
pub struct SweepResult {
    /// One row per design, in design order: `design`, the varied keys, the outputs,
    /// `feasible`, `pareto` (if asked for, not in a part) and `error`.
    pub table: Table,
    /// Designs evaluated.
    pub evaluated: usize,
    /// Designs with an error.
    pub errors: usize,
    /// Designs meeting every constraint.
    pub feasible: usize,
    /// Wall-clock time of the evaluation.
    pub elapsed: Duration,
    /// Index and total violation of the least violating design, when none is feasible.
    pub least_violating: Option<(usize, f64, String)>,
    pub(crate) meta: Meta,
}

/// The columns of some evaluated rows and their counts.
pub(crate) struct Tabulated {
    pub(crate) table: Table,
    pub(crate) errors: usize,
    pub(crate) feasible: usize,
    /// The least violating design: index, violation, its description.
    pub(crate) least: Option<(usize, f64, String)>,
}

/// One evaluated design.
pub(crate) struct Row {
    values: Vec<VarValue>,
    outcome: Outcome,
}

/// The outputs of one design: each value, or `None` where that output failed; the
/// steady peak temperature of the melting check; and the errors, each naming its
/// output (or the design's own error, when it could not be built).
pub(crate) struct Outcome {
    pub(crate) cells: Vec<Option<Cell>>,
    pub(crate) peak_temperature_k: Option<f64>,
    pub(crate) error: Option<String>,
}

impl Outcome {
    /// The number of an output, NaN where it failed or is text.
    pub(crate) fn number(&self, i: usize) -> f64 {
        match self.cells.get(i) {
            Some(Some(Cell::Number(x))) => *x,
            _ => f64::NAN,
        }
    }
}

impl Plan {
    /// The rows of designs `indices`, on the current rayon pool, in their order;
    /// `progress` is told of designs done in batches of 256, and of the rest at the end.
    pub(crate) fn rows(
        &self,
        indices: &[usize],
        progress: Option<&(dyn Fn(u64) + Sync)>,
    ) -> Vec<Row> {
        const BATCH: u64 = 256;
        let done = AtomicU64::new(0);
        let rows = indices
            .par_iter()
            .map(|&i| {
                let r = self.row(i);
                if let Some(p) = progress {
                    if done.fetch_add(1, Ordering::Relaxed) % BATCH == BATCH - 1 {
                        p(BATCH);
                    }
                }
                r
            })
            .collect();
        if let Some(p) = progress {
            p(done.load(Ordering::Relaxed) % BATCH);
        }
        rows
    }

    /// Evaluates one design: its variable values and its outputs.
    pub(crate) fn row(&self, index: usize) -> Row {
        let values = self.values(index);
        let outcome = self.evaluate_with(&values, &self.settings);
        Row { values, outcome }
    }

    /// The outputs of the design with these variable values, in output order, with
    /// `settings` (the plan's, or e.g. the finite volumes'). One failing output leaves
    /// the others: its error names it.
    pub(crate) fn evaluate_with(
        &self,
        values: &[VarValue],
        settings: &crate::eval::EvalSettings,
    ) -> Outcome {
        let n = self.outputs.len();
        let whole = |e: String| Outcome {
            cells: vec![None; n],
            peak_temperature_k: None,
            error: Some(e),
        };
        let design = match self.design(values) {
            Ok(d) => d,
            Err(e) => return whole(e),
        };
        let mut ev = match Evaluation::new(&design, settings) {
            Ok(ev) => ev,
            Err(e) => return whole(e.to_string()),
        };
        let mut errors = Vec::new();
        let mut cells = Vec::with_capacity(n);
        for (name, o) in &self.outputs {
            cells.push(match ev.value(o) {
                // A number that is not finite is never written as a value: the design
                // is an error row naming it.
                Ok(Cell::Number(x)) if !x.is_finite() => {
                    errors.push(format!("{name}: not a finite number ({x})"));
                    None
                }
                Ok(c) => Some(c),
                Err(e) => {
                    errors.push(format!("{name}: {e}"));
                    None
                }
            });
        }
        let peak_temperature_k = if self.melting_check {
            match ev.peak_temperature() {
                Ok(t) => Some(t),
                Err(e) => {
                    errors.push(format!("steady peak temperature (melting check): {e}"));
                    None
                }
            }
        } else {
            None
        };
        Outcome {
            cells,
            peak_temperature_k,
            error: (!errors.is_empty()).then(|| errors.join("; ")),
        }
    }

    /// [`Plan::run`] on a pool of `threads` threads (all cores when `None`).
    pub fn run_on(
        &self,
        threads: Option<usize>,
        shard: Option<Shard>,
        progress: Option<&(dyn Fn(u64) + Sync)>,
    ) -> Result<SweepResult, ExploreError> {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads.unwrap_or(0))
            .build()
            .map_err(|e| ExploreError::spec(format!("cannot start the threads: {e}")))?;
        pool.install(|| self.run(shard, progress))
    }

    /// Runs the sweep (or one shard of it) on the current rayon pool; `progress` is
    /// told of designs done, in batches.
    pub fn run(
        &self,
        shard: Option<Shard>,
        progress: Option<&(dyn Fn(u64) + Sync)>,
    ) -> Result<SweepResult, ExploreError> {
        let start = Instant::now();
        let n = self.design_count();
        let indices: Vec<usize> = match shard {
            None => (0..n).collect(),
            Some(s) => (0..n).filter(|&i| s.contains(i)).collect(),
        };
        let rows = self.rows(&indices, progress);
        let elapsed = start.elapsed();
        let mut result = self.tabulate(&indices, &rows, shard);
        result.elapsed = elapsed;
        Ok(result)
    }

    /// The columns of evaluated rows (`design`, the varied keys, the outputs, `feasible`,
    /// `error`: no `pareto`, no filter), and their counts.
    pub(crate) fn columns_of(&self, indices: &[usize], rows: &[Row]) -> Tabulated {
        let mut columns = vec![Column {
            name: "design".into(),
            data: ColumnData::Integer(indices.iter().map(|&i| Some(i as i64)).collect()),
        }];
        for (j, v) in self.vars.iter().enumerate() {
            let data = match v.kind {
                VarKind::Number => ColumnData::Number(
                    rows.iter()
                        .map(|r| match &r.values[j] {
                            VarValue::Number(x) => *x,
                            VarValue::Json(_) => f64::NAN,
                        })
                        .collect(),
                ),
                VarKind::Count => ColumnData::Integer(
                    rows.iter()
                        .map(|r| match &r.values[j] {
                            VarValue::Number(x) => Some(*x as i64),
                            VarValue::Json(_) => None,
                        })
                        .collect(),
                ),
                VarKind::Text => ColumnData::Text(
                    rows.iter()
                        .map(|r| {
                            Some(match &r.values[j] {
                                VarValue::Json(serde_json::Value::String(s)) => s.clone(),
                                VarValue::Json(v) => v.to_string(),
                                VarValue::Number(x) => format!("{x:e}"),
                            })
                        })
                        .collect(),
                ),
            };
            columns.push(Column {
                name: v.key.clone(),
                data,
            });
        }
        for (j, (name, o)) in self.outputs.iter().enumerate() {
            let data = if o.is_text() {
                ColumnData::Text(
                    rows.iter()
                        .map(|r| match r.outcome.cells.get(j) {
                            Some(Some(Cell::Text(s))) => Some(s.clone()),
                            _ => None,
                        })
                        .collect(),
                )
            } else {
                ColumnData::Number(rows.iter().map(|r| r.outcome.number(j)).collect())
            };
            columns.push(Column {
                name: name.clone(),
                data,
            });
        }
        let mut feasible = Vec::with_capacity(rows.len());
        let mut least: Option<(usize, f64, String)> = None;
        for (k, r) in rows.iter().enumerate() {
            let (v, detail) = self.violation_of(&r.outcome);
            feasible.push(v == 0.0);
            if least.as_ref().is_none_or(|l| v < l.1) {
                least = Some((indices[k], v, detail));
            }
        }
        let n_feasible = feasible.iter().filter(|&&f| f).count();
        columns.push(Column {
            name: "feasible".into(),
            data: ColumnData::Flag(feasible),
        });
        let errors: Vec<Option<String>> = rows.iter().map(|r| r.outcome.error.clone()).collect();
        let n_errors = errors.iter().filter(|e| e.is_some()).count();
        columns.push(Column {
            name: "error".into(),
            data: ColumnData::Text(errors),
        });
        Tabulated {
            table: Table { columns },
            errors: n_errors,
            feasible: n_feasible,
            least,
        }
    }

    /// The metadata of a sweep's file.
    pub(crate) fn meta(&self, shard: Option<Shard>) -> Meta {
        Meta {
            spec_hash: self.hash().to_string(),
            designs: self.design_count(),
            filter: self.filter,
            pareto: self
                .pareto
                .iter()
                .map(|&(i, s)| (self.outputs[i].0.clone(), s == Sense::Maximize))
                .collect(),
            shard,
            columns: Vec::new(),
            part: None,
        }
    }

    fn tabulate(&self, indices: &[usize], rows: &[Row], shard: Option<Shard>) -> SweepResult {
        let t = self.columns_of(indices, rows);
        let mut table = t.table;
        let meta = self.meta(shard);
        if shard.is_none() {
            add_pareto(&mut table, &meta.pareto);
        }
        if self.filter {
            table = filter_feasible(&table);
        }
        SweepResult {
            table,
            evaluated: rows.len(),
            errors: t.errors,
            feasible: t.feasible,
            elapsed: Duration::ZERO,
            least_violating: (t.feasible == 0 && !rows.is_empty())
                .then_some(t.least)
                .flatten(),
            meta,
        }
    }

    /// Total relative violation of a design's constraints (infinite with an error),
    /// with the melting check (a steady peak at or past the melting point of silicon
    /// violates by its relative excess, unless the spec allows it), and a description
    /// of the violated ones.
    pub(crate) fn violation_of(&self, r: &Outcome) -> (f64, String) {
        if let Some(e) = &r.error {
            return (f64::INFINITY, format!("error: {e}"));
        }
        let mut total = 0.0;
        let mut parts = Vec::new();
        for c in &self.constraints {
            let v = r.number(c.index);
            let viol = c.violation(v);
            if viol > 0.0 {
                parts.push(format!("{} = {v:e}, needs {}", c.output, c.text()));
            }
            total += viol;
        }
        if let Some(peak) = r.peak_temperature_k {
            let melt = etact::actuator::SILICON_MELTING_POINT_K;
            if peak >= melt {
                parts.push(format!(
                    "steady peak temperature {peak:.0} K reaches the melting point of silicon ({melt} K); \"allow_melting\": true counts it feasible"
                ));
                total += (peak - melt) / melt + f64::EPSILON;
            }
        }
        (total, parts.join("; "))
    }
}

/// Keeps the feasible rows.
pub(crate) fn filter_feasible(t: &Table) -> Table {
    let keep: Vec<usize> = t
        .flags("feasible")
        .expect("a feasible column")
        .iter()
        .enumerate()
        .filter_map(|(i, &f)| f.then_some(i))
        .collect();
    t.take(&keep)
}

/// Inserts the `pareto` column before `error`: feasible rows that no other feasible row
/// dominates on the objectives (`true` = maximise).
pub(crate) fn add_pareto(t: &mut Table, objectives: &[(String, bool)]) {
    if objectives.is_empty() {
        return;
    }
    let feasible = t.flags("feasible").expect("a feasible column").to_vec();
    let cols: Vec<Vec<f64>> = objectives
        .iter()
        .map(|(name, max)| {
            t.numbers(name)
                .expect("objectives are numeric outputs")
                .iter()
                .map(|&x| if *max { x } else { -x })
                .collect()
        })
        .collect();
    let candidates: Vec<usize> = (0..t.rows())
        .filter(|&i| feasible[i] && cols.iter().all(|c| !c[i].is_nan()))
        .collect();
    let points: Vec<Vec<f64>> = candidates
        .iter()
        .map(|&i| cols.iter().map(|c| c[i]).collect())
        .collect();
    let front = crate::pareto::non_dominated(&points);
    let mut flag = vec![false; t.rows()];
    for (k, &i) in candidates.iter().enumerate() {
        flag[i] = front[k];
    }
    insert_pareto(t, flag);
}

/// Inserts the `pareto` column of these flags before `error`.
pub(crate) fn insert_pareto(t: &mut Table, flag: Vec<bool>) {
    let at = t
        .columns
        .iter()
        .position(|c| c.name == "error")
        .unwrap_or(t.columns.len());
    t.columns.insert(
        at,
        Column {
            name: "pareto".into(),
            data: ColumnData::Flag(flag),
        },
    );
}

/// A temporary name beside `path` with its extension (so that its format is known):
/// `.<stem>.tmp-<pid>.<ext>`, renamed to `path` when complete.
pub(crate) fn temporary_beside(path: &Path) -> std::path::PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(String::new, |n| n.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
    path.with_file_name(format!(".{stem}.tmp-{}{ext}", std::process::id()))
}

/// Output formats of a table, from the file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileFormat {
    /// `.csv`.
    Csv,
    /// `.parquet` (or `.pq`).
    Parquet,
}

impl FileFormat {
    /// The format of a path by its extension.
    pub fn of(path: &Path) -> Result<Self, ExploreError> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("csv") => Ok(Self::Csv),
            Some(e) if e.eq_ignore_ascii_case("parquet") || e.eq_ignore_ascii_case("pq") => {
                Ok(Self::Parquet)
            }
            _ => Err(ExploreError::spec(format!(
                "{}: the output must end in .csv or .parquet",
                path.display()
            ))),
        }
    }
}

impl SweepResult {
    /// The error of a sweep where no design meets the constraints.
    pub fn infeasible(&self) -> Option<ExploreError> {
        let (index, _, detail) = self.least_violating.clone()?;
        Some(ExploreError::Infeasible {
            designs: self.evaluated,
            index,
            detail,
        })
    }

    /// Writes the table to `path` (`.csv` or `.parquet`); a part of a sharded sweep
    /// carries its metadata so that [`crate::merge`] can check it.
    pub fn write(&self, path: &Path) -> Result<(), ExploreError> {
        write_table(&self.table, &self.meta, path)
    }
}

pub(crate) fn write_table(table: &Table, meta: &Meta, path: &Path) -> Result<(), ExploreError> {
    let mut meta = meta.clone();
    if let Some(s) = meta.shard {
        meta.columns = table.schema();
        if meta.part.is_none() {
            meta.part = Some(PartRecord::of(
                Some(s),
                meta.designs,
                table.rows(),
                checksum_rows(table, Fnv64::default()),
            ));
        }
    }
    let json = serde_json::to_string(&meta).expect("metadata serialises");
    match FileFormat::of(path)? {
        FileFormat::Csv => {
            let f = std::fs::File::create(path).map_err(|e| ExploreError::io(path, e))?;
            let mut w = std::io::BufWriter::new(f);
            let comment = meta.shard.is_some().then(|| format!("{META_KEY} {json}"));
            table
                .write_csv(&mut w, comment.as_deref())
                .and_then(|()| std::io::Write::flush(&mut w))
                .map_err(|e| ExploreError::io(path, e))
        }
        FileFormat::Parquet => write_parquet_by_segment(
            table,
            meta.designs,
            meta.shard,
            path,
            &[(META_KEY.to_string(), json)],
        ),
    }
}

/// A whole sweep's table as Parquet with the row groups a streamed sweep writes: one
/// per [`crate::stream::SEGMENT_DESIGNS`] designs of the sweep (or of the shard), empty
/// where the filter kept none.
fn write_parquet_by_segment(
    table: &Table,
    designs: usize,
    shard: Option<Shard>,
    path: &Path,
    kv: &[(String, String)],
) -> Result<(), ExploreError> {
    let seg = crate::stream::SEGMENT_DESIGNS;
    let mut sink = crate::table::ParquetSink::create(path, &table.schema(), kv)?;
    // The position of each row's design in the shard's order.
    let (offset, stride, count) = Shard::geometry(shard, designs);
    let ids: Vec<usize> = match table.column("design") {
        Some(ColumnData::Integer(v)) => v
            .iter()
            .map(|x| (x.unwrap_or(0) as usize).saturating_sub(offset) / stride)
            .collect(),
        _ => (0..table.rows()).collect(),
    };
    let segments = count.div_ceil(seg).max(1);
    let mut start = 0;
    for k in 0..segments {
        let mut end = start;
        while end < ids.len() && ids[end] / seg == k {
            end += 1;
        }
        sink.write_range(table, start, end)?;
        start = end;
    }
    sink.close()
}
