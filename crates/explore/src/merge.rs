//! Joining the parts of a sharded sweep into the file one process would have written.

use std::path::{Path, PathBuf};

use crate::error::ExploreError;
use crate::sweep::{FileFormat, META_KEY, Meta, add_pareto, write_table};
use crate::table::{ColumnData, Table};

/// One part as read back.
struct Part {
    path: PathBuf,
    meta: Meta,
    table: Table,
}

fn read_part(path: &Path) -> Result<Part, ExploreError> {
    let not_part = || {
        ExploreError::Merge(format!(
            "{} is not a part of a sharded sweep (written by `etact sweep --shard K/N`)",
            path.display()
        ))
    };
    let parse_meta = |json: &str| -> Result<Meta, ExploreError> {
        let m: Meta = serde_json::from_str(json).map_err(|_| not_part())?;
        if m.shard.is_none() {
            return Err(not_part());
        }
        Ok(m)
    };
    let (meta, table) = match FileFormat::of(path).map_err(|_| not_part())? {
        FileFormat::Csv => {
            let mut meta = None;
            let (_, table) = Table::read_csv(path, |header, comment| {
                let json = comment
                    .and_then(|c| c.strip_prefix(META_KEY))
                    .ok_or_else(not_part)?;
                let m = parse_meta(json.trim())?;
                let names: Vec<String> = crate::table::split_csv(header);
                let schema_names: Vec<&String> = m.columns.iter().map(|(n, _)| n).collect();
                if names.iter().collect::<Vec<_>>() != schema_names {
                    return Err(ExploreError::Merge(format!(
                        "{}: the header does not match the part's metadata",
                        path.display()
                    )));
                }
                let schema = m.columns.clone();
                meta = Some(m);
                Ok(schema)
            })?;
            (meta.expect("read with the header"), table)
        }
        FileFormat::Parquet => {
            let (kv, table) = Table::read_parquet(path).map_err(|e| match e {
                ExploreError::Parquet(e) => ExploreError::Merge(format!(
                    "{}: not a readable Parquet file ({e})",
                    path.display()
                )),
                e => e,
            })?;
            let json = kv
                .iter()
                .find(|(k, _)| k == META_KEY)
                .map(|(_, v)| v.as_str())
                .ok_or_else(not_part)?;
            (parse_meta(json)?, table)
        }
    };
    Ok(Part {
        path: path.to_path_buf(),
        meta,
        table,
    })
}

/// What a merge did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MergeSummary {
    /// Parts joined.
    pub parts: usize,
    /// Rows written.
    pub rows: usize,
    /// Designs of the whole sweep.
    pub designs: usize,
}

/// Whether two paths name one file (the second need not exist).
fn same_file(a: &Path, b: &Path) -> bool {
    let canon = |p: &Path| -> Option<PathBuf> {
        if let Ok(c) = p.canonicalize() {
            return Some(c);
        }
        let parent = match p.parent() {
            Some(d) if !d.as_os_str().is_empty() => d,
            _ => Path::new("."),
        };
        Some(parent.canonicalize().ok()?.join(p.file_name()?))
    };
    matches!((canon(a), canon(b)), (Some(x), Some(y)) if x == y)
}

/// Checks a part against its own record: the rows of its shard (all of them without the
/// filter), its design range, its row count and the checksum of its rows.
fn verify(p: &Part) -> Result<(), ExploreError> {
    let bad = |what: String| Err(ExploreError::Merge(format!("{}: {what}", p.path.display())));
    let Some(rec) = &p.meta.part else {
        return bad(
            "the part has no record of its rows (written by an older etact?): run its shard again"
                .into(),
        );
    };
    let s = p.meta.shard.expect("parts have a shard");
    let expected = s.len_of(p.meta.designs);
    if rec.evaluated != expected {
        return bad(format!(
            "records {} designs, shard {}/{} has {expected}",
            rec.evaluated, s.index, s.count
        ));
    }
    if p.table.rows() != rec.rows {
        return bad(format!(
            "{} rows, the part recorded {} when written (truncated or edited?)",
            p.table.rows(),
            rec.rows
        ));
    }
    if !p.meta.filter && rec.rows != expected {
        return bad(format!(
            "{} rows, shard {}/{} has {expected} designs (an interrupted run?)",
            rec.rows, s.index, s.count
        ));
    }
    let sum = crate::sweep::checksum_rows(&p.table, crate::sweep::Fnv64::default());
    if sum.hex() != rec.checksum {
        return bad(format!(
            "the rows' checksum is {}, the part recorded {} when written (corrupted or edited)",
            sum.hex(),
            rec.checksum
        ));
    }
    Ok(())
}

/// Checks that the parts come from one sweep: one spec, design count, filter and
/// objectives, one number of shards and the same columns.
fn same_sweep(parts: &[Part]) -> Result<(), ExploreError> {
    let first = &parts[0];
    let shard_of = |p: &Part| p.meta.shard.expect("parts have a shard");
    let n = shard_of(first).count;
    for p in &parts[1..] {
        let differ = |what: String| {
            Err(ExploreError::Merge(format!(
                "{} and {} come from different specs ({what})",
                first.path.display(),
                p.path.display(),
            )))
        };
        if p.meta.spec_hash != first.meta.spec_hash {
            return differ(format!(
                "spec hash {} vs {}",
                first.meta.spec_hash, p.meta.spec_hash
            ));
        }
        if p.meta.designs != first.meta.designs {
            return differ(format!(
                "{} vs {} designs",
                first.meta.designs, p.meta.designs
            ));
        }
        if p.meta.filter != first.meta.filter || p.meta.pareto != first.meta.pareto {
            return differ("the filter or the Pareto objectives differ".into());
        }
        if shard_of(p).count != n {
            return Err(ExploreError::Merge(format!(
                "{} is shard {}/{}, {} is of {n} shards",
                p.path.display(),
                shard_of(p).index,
                shard_of(p).count,
                first.path.display()
            )));
        }
        if p.table.schema() != first.table.schema() {
            return Err(ExploreError::Merge(format!(
                "{} and {} have different columns",
                first.path.display(),
                p.path.display()
            )));
        }
    }
    Ok(())
}

/// Joins the parts of one sharded sweep (`etact sweep --shard K/N`, CSV or Parquet)
/// into `out`, byte for byte the file a single run writes, under a temporary name
/// renamed when complete. Refuses parts of different specs, a missing or doubled
/// shard, rows outside their shard, a part whose rows differ from its record (row
/// count, checksum), and an output that is one of the parts.
pub fn merge(parts: &[PathBuf], out: &Path) -> Result<MergeSummary, ExploreError> {
    if parts.is_empty() {
        return Err(ExploreError::Merge("no parts given".into()));
    }
    if let Some(p) = parts.iter().find(|p| same_file(p, out)) {
        return Err(ExploreError::Merge(format!(
            "the output {} is one of the parts ({}): give another file",
            out.display(),
            p.display()
        )));
    }
    if let Some(p) = parts.iter().find(|p| !p.is_file()) {
        return Err(ExploreError::Merge(format!(
            "{}: no such part",
            p.display()
        )));
    }
    let parts: Vec<Part> = parts
        .iter()
        .map(|p| read_part(p))
        .collect::<Result<_, _>>()?;
    let first = &parts[0];
    let shard_of = |p: &Part| p.meta.shard.expect("parts have a shard");
    let n = shard_of(first).count;
    for p in &parts {
        verify(p)?;
    }
    same_sweep(&parts)?;
    let mut by_shard: Vec<Option<&Part>> = vec![None; n];
    for p in &parts {
        let k = shard_of(p).index;
        if let Some(other) = by_shard[k - 1] {
            return Err(ExploreError::Merge(format!(
                "shard {k}/{n} is given twice: {} and {}",
                other.path.display(),
                p.path.display()
            )));
        }
        by_shard[k - 1] = Some(p);
    }
    let missing: Vec<String> = by_shard
        .iter()
        .enumerate()
        .filter(|(_, p)| p.is_none())
        .map(|(k, _)| format!("{}/{n}", k + 1))
        .collect();
    if !missing.is_empty() {
        let shown = if missing.len() > 8 {
            format!("{}, … ({} in all)", missing[..8].join(", "), missing.len())
        } else {
            missing.join(", ")
        };
        return Err(ExploreError::Merge(format!(
            "missing shard{} {shown}",
            if missing.len() > 1 { "s" } else { "" },
        )));
    }
    let designs = first.meta.designs;
    let mut all = Table::empty(&first.table.schema());
    let mut index: Vec<usize> = Vec::new();
    for p in &parts {
        let Some(ColumnData::Integer(ids)) = p.table.column("design") else {
            return Err(ExploreError::Merge(format!(
                "{}: no design column",
                p.path.display()
            )));
        };
        let s = shard_of(p);
        for id in ids {
            let i = id
                .and_then(|i| usize::try_from(i).ok())
                .filter(|&i| i < designs && i % n == s.index - 1)
                .ok_or_else(|| {
                    ExploreError::Merge(format!(
                        "{}: design {} does not belong to shard {}/{n}",
                        p.path.display(),
                        id.map_or_else(|| "(empty)".to_string(), |i| i.to_string()),
                        s.index
                    ))
                })?;
            index.push(i);
        }
        let expected = s.len_of(designs);
        if !first.meta.filter && ids.len() != expected {
            return Err(ExploreError::Merge(format!(
                "{}: {} rows, shard {}/{n} has {expected} designs (an interrupted run?)",
                p.path.display(),
                ids.len(),
                s.index
            )));
        }
        all.append(&p.table);
    }
    let mut order: Vec<usize> = (0..index.len()).collect();
    order.sort_by_key(|&k| index[k]);
    if let Some(w) = order.windows(2).find(|w| index[w[0]] == index[w[1]]) {
        return Err(ExploreError::Merge(format!(
            "design {} appears twice",
            index[w[0]]
        )));
    }
    let mut merged = all.take(&order);
    let mut meta = first.meta.clone();
    meta.shard = None;
    meta.columns.clear();
    meta.part = None;
    add_pareto(&mut merged, &meta.pareto);
    let tmp = crate::sweep::temporary_beside(out);
    if let Err(e) = write_table(&merged, &meta, &tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, out).map_err(|e| ExploreError::io(out, e))?;
    Ok(MergeSummary {
        parts: parts.len(),
        rows: merged.rows(),
        designs,
    })
}
