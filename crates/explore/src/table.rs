//! The result table, column by column, and its files: CSV and Parquet.
//!
//! Numbers are written in their shortest round-trip form (`{:e}`), so reading a file
//! back gives the same doubles; a missing number (a design with an error) is an empty
//! CSV field and a Parquet null.

use std::fs::File;
use std::io::{self, BufRead, BufReader, BufWriter, Write};
use std::path::Path;
use std::sync::Arc;

use parquet::basic::{ConvertedType, Repetition, Type as PhysicalType};
use parquet::column::reader::ColumnReader;
use parquet::column::writer::ColumnWriter;
use parquet::data_type::ByteArray;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::types::Type;
use serde::{Deserialize, Serialize};

use crate::error::ExploreError;

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// Numbers; NaN where a design has no value.
    Number(Vec<f64>),
    /// Whole numbers (the design index, counts).
    Integer(Vec<Option<i64>>),
    /// Flags (`feasible`, `pareto`).
    Flag(Vec<bool>),
    /// Text (`error`, enum values, `warnings`).
    Text(Vec<Option<String>>),
}

impl ColumnData {
    /// Number of rows.
    pub fn len(&self) -> usize {
        match self {
            Self::Number(v) => v.len(),
            Self::Integer(v) => v.len(),
            Self::Flag(v) => v.len(),
            Self::Text(v) => v.len(),
        }
    }

    /// Whether the column has no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn kind(&self) -> Kind {
        match self {
            Self::Number(_) => Kind::Number,
            Self::Integer(_) => Kind::Integer,
            Self::Flag(_) => Kind::Flag,
            Self::Text(_) => Kind::Text,
        }
    }

    fn empty(kind: Kind) -> Self {
        match kind {
            Kind::Number => Self::Number(Vec::new()),
            Kind::Integer => Self::Integer(Vec::new()),
            Kind::Flag => Self::Flag(Vec::new()),
            Kind::Text => Self::Text(Vec::new()),
        }
    }

    /// The rows `idx`, in that order.
    fn take(&self, idx: &[usize]) -> Self {
        match self {
            Self::Number(v) => Self::Number(idx.iter().map(|&i| v[i]).collect()),
            Self::Integer(v) => Self::Integer(idx.iter().map(|&i| v[i]).collect()),
            Self::Flag(v) => Self::Flag(idx.iter().map(|&i| v[i]).collect()),
            Self::Text(v) => Self::Text(idx.iter().map(|&i| v[i].clone()).collect()),
        }
    }

    fn extend(&mut self, other: &Self) {
        match (self, other) {
            (Self::Number(a), Self::Number(b)) => a.extend_from_slice(b),
            (Self::Integer(a), Self::Integer(b)) => a.extend_from_slice(b),
            (Self::Flag(a), Self::Flag(b)) => a.extend_from_slice(b),
            (Self::Text(a), Self::Text(b)) => a.extend_from_slice(b),
            _ => unreachable!("columns of the same kind"),
        }
    }
}

/// Column types, as recorded in a part's metadata.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum Kind {
    Number,
    Integer,
    Flag,
    Text,
}

/// One named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The name: a varied key, an output, or `design`, `feasible`, `pareto`, `error`.
    pub name: String,
    /// The values.
    pub data: ColumnData,
}

/// A table of equally long columns: one row per design.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    /// The columns, in order.
    pub columns: Vec<Column>,
}

impl Table {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |c| c.data.len())
    }

    /// The column named `name`.
    pub fn column(&self, name: &str) -> Option<&ColumnData> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| &c.data)
    }

    /// The numbers of column `name` (`None` if absent or not numeric).
    pub fn numbers(&self, name: &str) -> Option<&[f64]> {
        match self.column(name)? {
            ColumnData::Number(v) => Some(v),
            _ => None,
        }
    }

    /// The texts of column `name` (`None` in a cell without one).
    pub fn texts(&self, name: &str) -> Option<&[Option<String>]> {
        match self.column(name)? {
            ColumnData::Text(v) => Some(v),
            _ => None,
        }
    }

    /// The flags of column `name`.
    pub fn flags(&self, name: &str) -> Option<&[bool]> {
        match self.column(name)? {
            ColumnData::Flag(v) => Some(v),
            _ => None,
        }
    }

    /// The rows `idx`, in that order.
    pub(crate) fn take(&self, idx: &[usize]) -> Self {
        Self {
            columns: self
                .columns
                .iter()
                .map(|c| Column {
                    name: c.name.clone(),
                    data: c.data.take(idx),
                })
                .collect(),
        }
    }

    pub(crate) fn schema(&self) -> Vec<(String, Kind)> {
        self.columns
            .iter()
            .map(|c| (c.name.clone(), c.data.kind()))
            .collect()
    }

    pub(crate) fn empty(schema: &[(String, Kind)]) -> Self {
        Self {
            columns: schema
                .iter()
                .map(|(n, k)| Column {
                    name: n.clone(),
                    data: ColumnData::empty(*k),
                })
                .collect(),
        }
    }

    pub(crate) fn append(&mut self, other: &Table) {
        for (a, b) in self.columns.iter_mut().zip(&other.columns) {
            a.data.extend(&b.data);
        }
    }

    /// Writes the table as CSV with a header row; `comment`, if any, is a first line
    /// starting with `#` (parts of a sharded sweep carry their metadata there).
    pub fn write_csv(&self, mut w: impl Write, comment: Option<&str>) -> io::Result<()> {
        self.write_csv_header(&mut w, comment)?;
        self.write_csv_rows(w)
    }

    /// The CSV comment line (if any) and the header row.
    pub(crate) fn write_csv_header(
        &self,
        mut w: impl Write,
        comment: Option<&str>,
    ) -> io::Result<()> {
        if let Some(c) = comment {
            writeln!(w, "# {c}")?;
        }
        let names: Vec<String> = self.columns.iter().map(|c| quote(&c.name)).collect();
        writeln!(w, "{}", names.join(","))
    }

    /// The CSV rows, without a header.
    pub(crate) fn write_csv_rows(&self, mut w: impl Write) -> io::Result<()> {
        let mut line = String::new();
        for r in 0..self.rows() {
            line.clear();
            self.csv_row(r, &mut line);
            w.write_all(line.as_bytes())?;
        }
        Ok(())
    }

    /// Row `r` as one CSV line, with its line break (the canonical text of a row: what
    /// a part's checksum covers, whatever its format).
    pub(crate) fn csv_row(&self, r: usize, line: &mut String) {
        use std::fmt::Write as _;
        for (j, c) in self.columns.iter().enumerate() {
            if j > 0 {
                line.push(',');
            }
            match &c.data {
                ColumnData::Number(v) if v[r].is_nan() => {}
                ColumnData::Number(v) => {
                    let _ = write!(line, "{:e}", v[r]);
                }
                ColumnData::Integer(v) => {
                    if let Some(x) = v[r] {
                        let _ = write!(line, "{x}");
                    }
                }
                ColumnData::Flag(v) => line.push_str(if v[r] { "true" } else { "false" }),
                ColumnData::Text(v) => {
                    if let Some(s) = &v[r] {
                        line.push_str(&quote(s));
                    }
                }
            }
        }
        line.push('\n');
    }

    /// Reads a CSV written by [`Table::write_csv`], with the column kinds given; returns
    /// the first-line comment (without `# `) if there is one.
    pub(crate) fn read_csv(
        path: &Path,
        mut kinds: impl FnMut(&str, Option<&str>) -> Result<Vec<(String, Kind)>, ExploreError>,
    ) -> Result<(Option<String>, Table), ExploreError> {
        let io = |e| ExploreError::io(path, e);
        let f = File::open(path).map_err(io)?;
        let mut lines = BufReader::new(f).lines();
        let mut first = lines
            .next()
            .transpose()
            .map_err(io)?
            .ok_or_else(|| ExploreError::Merge(format!("{}: empty file", path.display())))?;
        let mut comment = None;
        if let Some(c) = first.strip_prefix("# ") {
            comment = Some(c.to_string());
            first =
                lines.next().transpose().map_err(io)?.ok_or_else(|| {
                    ExploreError::Merge(format!("{}: no header row", path.display()))
                })?;
        }
        let schema = kinds(&first, comment.as_deref())?;
        let mut table = Table::empty(&schema);
        for (n, line) in lines.enumerate() {
            let line = line.map_err(io)?;
            let fields = split_csv(&line);
            let bad = |what: &str| {
                ExploreError::Merge(format!("{}, row {}: {what}", path.display(), n + 1))
            };
            if fields.len() != schema.len() {
                return Err(bad(&format!(
                    "{} fields, the header has {}",
                    fields.len(),
                    schema.len()
                )));
            }
            for (c, f) in table.columns.iter_mut().zip(fields) {
                match &mut c.data {
                    ColumnData::Number(v) => v.push(if f.is_empty() {
                        f64::NAN
                    } else {
                        f.parse()
                            .map_err(|_| bad(&format!("`{f}` is not a number")))?
                    }),
                    ColumnData::Integer(v) => v.push(if f.is_empty() {
                        None
                    } else {
                        Some(
                            f.parse()
                                .map_err(|_| bad(&format!("`{f}` is not an integer")))?,
                        )
                    }),
                    ColumnData::Flag(v) => v.push(match f.as_str() {
                        "true" => true,
                        "false" => false,
                        _ => return Err(bad(&format!("`{f}` is not true or false"))),
                    }),
                    ColumnData::Text(v) => v.push((!f.is_empty()).then_some(f)),
                }
            }
        }
        Ok((comment, table))
    }

    /// Writes the table as Parquet (uncompressed, dictionary-encoded where it helps),
    /// with `metadata` as key–value pairs of the file, in row groups of 2²⁰ rows.
    pub fn write_parquet(
        &self,
        path: &Path,
        metadata: &[(String, String)],
    ) -> Result<(), ExploreError> {
        let mut w = ParquetSink::create(path, &self.schema(), metadata)?;
        let rows = self.rows();
        let chunk = 1 << 20;
        let mut start = 0;
        loop {
            let end = (start + chunk).min(rows);
            w.write_range(self, start, end)?;
            if end >= rows {
                break;
            }
            start = end;
        }
        w.close()
    }

    /// Reads a Parquet file written by [`Table::write_parquet`] and its key–value
    /// metadata.
    pub fn read_parquet(path: &Path) -> Result<(Vec<(String, String)>, Table), ExploreError> {
        let file = File::open(path).map_err(|e| ExploreError::io(path, e))?;
        let reader = SerializedFileReader::new(file)?;
        let meta = reader.metadata();
        let kv = meta
            .file_metadata()
            .key_value_metadata()
            .map(|v| {
                v.iter()
                    .map(|kv| (kv.key.clone(), kv.value.clone().unwrap_or_default()))
                    .collect()
            })
            .unwrap_or_default();
        let schema = meta.file_metadata().schema_descr();
        let mut table = Table::default();
        for col in schema.columns() {
            let data = match col.physical_type() {
                PhysicalType::DOUBLE => ColumnData::Number(Vec::new()),
                PhysicalType::INT64 => ColumnData::Integer(Vec::new()),
                PhysicalType::BOOLEAN => ColumnData::Flag(Vec::new()),
                PhysicalType::BYTE_ARRAY => ColumnData::Text(Vec::new()),
                t => {
                    return Err(ExploreError::Merge(format!(
                        "{}: column {} has the unexpected type {t}",
                        path.display(),
                        col.name()
                    )));
                }
            };
            table.columns.push(Column {
                name: col.name().to_string(),
                data,
            });
        }
        for g in 0..meta.num_row_groups() {
            let rg = reader.get_row_group(g)?;
            let n = rg.metadata().num_rows() as usize;
            for (i, c) in table.columns.iter_mut().enumerate() {
                read_column(rg.get_column_reader(i)?, &mut c.data, n)?;
            }
        }
        Ok((kv, table))
    }
}

/// A Parquet file written row group by row group: what a streamed sweep writes.
pub(crate) struct ParquetSink {
    writer: SerializedFileWriter<BufWriter<File>>,
    path: std::path::PathBuf,
}

impl ParquetSink {
    /// Creates the file with the columns of `schema` and the key–value `metadata`.
    pub(crate) fn create(
        path: &Path,
        schema: &[(String, Kind)],
        metadata: &[(String, String)],
    ) -> Result<Self, ExploreError> {
        let fields: Vec<Arc<Type>> = schema
            .iter()
            .map(|(name, kind)| {
                let (physical, converted, rep) = match kind {
                    Kind::Number => (
                        PhysicalType::DOUBLE,
                        ConvertedType::NONE,
                        Repetition::OPTIONAL,
                    ),
                    Kind::Integer => (
                        PhysicalType::INT64,
                        ConvertedType::INT_64,
                        Repetition::OPTIONAL,
                    ),
                    Kind::Flag => (
                        PhysicalType::BOOLEAN,
                        ConvertedType::NONE,
                        Repetition::REQUIRED,
                    ),
                    Kind::Text => (
                        PhysicalType::BYTE_ARRAY,
                        ConvertedType::UTF8,
                        Repetition::OPTIONAL,
                    ),
                };
                Type::primitive_type_builder(name, physical)
                    .with_converted_type(converted)
                    .with_repetition(rep)
                    .build()
                    .map(Arc::new)
            })
            .collect::<Result<_, _>>()?;
        let schema = Arc::new(
            Type::group_type_builder("etact_sweep")
                .with_fields(fields)
                .build()?,
        );
        let kv = metadata
            .iter()
            .map(|(k, v)| KeyValue::new(k.clone(), v.clone()))
            .collect();
        let props = Arc::new(
            WriterProperties::builder()
                .set_key_value_metadata(Some(kv))
                // No min/max statistics: the footer, which lists every row group and
                // is held until the file closes, then stays small (the warnings'
                // texts would otherwise sit in it twice per group).
                .set_statistics_enabled(parquet::file::properties::EnabledStatistics::None)
                .set_offset_index_disabled(true)
                .build(),
        );
        let file = File::create(path).map_err(|e| ExploreError::io(path, e))?;
        let writer = SerializedFileWriter::new(BufWriter::new(file), schema, props)?;
        Ok(Self {
            writer,
            path: path.to_path_buf(),
        })
    }

    /// Rows `start..end` of `t` as one row group (columns in the file's order).
    pub(crate) fn write_range(
        &mut self,
        t: &Table,
        start: usize,
        end: usize,
    ) -> Result<(), ExploreError> {
        let mut rg = self.writer.next_row_group()?;
        let mut columns = t.columns.iter();
        while let Some(mut cw) = rg.next_column()? {
            let c = columns.next().expect("one writer per column");
            write_column(cw.untyped(), &c.data, start, end)?;
            cw.close()?;
        }
        rg.close()?;
        Ok(())
    }

    /// Writes the footer and flushes the file.
    pub(crate) fn close(self) -> Result<(), ExploreError> {
        let path = self.path.clone();
        let mut inner = self.writer.into_inner()?;
        inner.flush().map_err(|e| ExploreError::io(&path, e))
    }
}

fn write_column(
    w: &mut ColumnWriter<'_>,
    data: &ColumnData,
    start: usize,
    end: usize,
) -> Result<(), ExploreError> {
    match (w, data) {
        (ColumnWriter::DoubleColumnWriter(w), ColumnData::Number(v)) => {
            let v = &v[start..end];
            let defs: Vec<i16> = v.iter().map(|x| i16::from(!x.is_nan())).collect();
            let vals: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
            w.write_batch(&vals, Some(&defs), None)?;
        }
        (ColumnWriter::Int64ColumnWriter(w), ColumnData::Integer(v)) => {
            let v = &v[start..end];
            let defs: Vec<i16> = v.iter().map(|x| i16::from(x.is_some())).collect();
            let vals: Vec<i64> = v.iter().flatten().copied().collect();
            w.write_batch(&vals, Some(&defs), None)?;
        }
        (ColumnWriter::BoolColumnWriter(w), ColumnData::Flag(v)) => {
            w.write_batch(&v[start..end], None, None)?;
        }
        (ColumnWriter::ByteArrayColumnWriter(w), ColumnData::Text(v)) => {
            let v = &v[start..end];
            let defs: Vec<i16> = v.iter().map(|x| i16::from(x.is_some())).collect();
            let vals: Vec<ByteArray> = v
                .iter()
                .flatten()
                .map(|s| ByteArray::from(s.as_str()))
                .collect();
            w.write_batch(&vals, Some(&defs), None)?;
        }
        _ => unreachable!("the schema follows the columns"),
    }
    Ok(())
}

fn read_column(r: ColumnReader, data: &mut ColumnData, n: usize) -> Result<(), ExploreError> {
    let mut defs = Vec::new();
    match (r, data) {
        (ColumnReader::DoubleColumnReader(mut r), ColumnData::Number(out)) => {
            let mut vals = Vec::new();
            r.read_records(n, Some(&mut defs), None, &mut vals)?;
            let mut it = vals.into_iter();
            out.extend(defs.iter().map(|&d| {
                if d > 0 {
                    it.next().unwrap_or(f64::NAN)
                } else {
                    f64::NAN
                }
            }));
        }
        (ColumnReader::Int64ColumnReader(mut r), ColumnData::Integer(out)) => {
            let mut vals = Vec::new();
            r.read_records(n, Some(&mut defs), None, &mut vals)?;
            let mut it = vals.into_iter();
            out.extend(defs.iter().map(|&d| if d > 0 { it.next() } else { None }));
        }
        (ColumnReader::BoolColumnReader(mut r), ColumnData::Flag(out)) => {
            let mut vals = Vec::new();
            r.read_records(n, None, None, &mut vals)?;
            out.extend(vals);
        }
        (ColumnReader::ByteArrayColumnReader(mut r), ColumnData::Text(out)) => {
            let mut vals = Vec::new();
            r.read_records(n, Some(&mut defs), None, &mut vals)?;
            let mut it = vals.into_iter();
            for &d in &defs {
                out.push(if d > 0 {
                    it.next()
                        .map(|b| String::from_utf8_lossy(b.data()).into_owned())
                } else {
                    None
                });
            }
        }
        _ => {
            return Err(ExploreError::Merge(
                "a Parquet column has an unexpected type".into(),
            ));
        }
    }
    Ok(())
}

/// A CSV field, quoted when it holds a comma, a quote, a line break or surrounding
/// spaces.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) || s.trim() != s {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Splits one CSV line written by [`Table::write_csv`].
pub(crate) fn split_csv(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut chars = line.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', false) if cur.is_empty() => quoted = true,
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', true) => quoted = false,
            (',', false) => out.push(std::mem::take(&mut cur)),
            (c, _) => cur.push(c),
        }
    }
    out.push(cur);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        Table {
            columns: vec![
                Column {
                    name: "design".into(),
                    data: ColumnData::Integer(vec![Some(0), Some(1), Some(2)]),
                },
                Column {
                    name: "x".into(),
                    data: ColumnData::Number(vec![1.1e-4, f64::NAN, 0.1 + 0.2]),
                },
                Column {
                    name: "ok".into(),
                    data: ColumnData::Flag(vec![true, false, true]),
                },
                Column {
                    name: "error".into(),
                    data: ColumnData::Text(vec![
                        None,
                        Some("a, \"quoted\" message".into()),
                        Some(" x".into()),
                    ]),
                },
            ],
        }
    }

    #[test]
    fn csv_round_trip() {
        let t = sample();
        let dir = std::env::temp_dir().join(format!("etact-explore-csv-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let mut buf = Vec::new();
        t.write_csv(&mut buf, Some("meta")).unwrap();
        std::fs::write(&path, &buf).unwrap();
        let schema = t.schema();
        let (comment, back) = Table::read_csv(&path, |_, _| Ok(schema.clone())).unwrap();
        assert_eq!(comment.as_deref(), Some("meta"));
        let mut again = Vec::new();
        back.write_csv(&mut again, Some("meta")).unwrap();
        assert_eq!(buf, again);
        assert_eq!(back.numbers("x").unwrap()[2], 0.1 + 0.2);
    }

    #[test]
    fn parquet_round_trip() {
        let t = sample();
        let dir = std::env::temp_dir().join(format!("etact-explore-pq-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.parquet");
        let meta = vec![("k".to_string(), "v".to_string())];
        t.write_parquet(&path, &meta).unwrap();
        let (kv, back) = Table::read_parquet(&path).unwrap();
        assert_eq!(kv, meta);
        assert_eq!(back.rows(), 3);
        let x = back.numbers("x").unwrap();
        assert!(x[1].is_nan() && x[0] == 1.1e-4);
        assert_eq!(back.column("error"), t.column("error"));
        assert_eq!(back.column("design"), t.column("design"));
    }
}
