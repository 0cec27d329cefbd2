//! The report directory: refusal to overwrite, atomic file writes, CSV tables.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::ValidationError;

/// The report directory being written. Every file is written under a temporary name in
/// the same directory, flushed to disk, then renamed, so a reader never sees a
/// half-written file.
#[derive(Debug)]
pub(crate) struct OutDir {
    root: PathBuf,
    written: Vec<PathBuf>,
}

impl OutDir {
    /// Creates the directory (and its parents) if needed. An existing non-empty directory
    /// is refused unless `force` is set.
    pub(crate) fn prepare(root: &Path, force: bool) -> Result<Self, ValidationError> {
        let io = |action, source| ValidationError::Io {
            action,
            path: root.to_path_buf(),
            source,
        };
        match fs::metadata(root) {
            Ok(meta) if !meta.is_dir() => {
                return Err(ValidationError::NotADirectory {
                    path: root.to_path_buf(),
                });
            }
            Ok(_) => {
                let mut entries = fs::read_dir(root).map_err(|e| io("reading", e))?;
                if entries.next().is_some() && !force {
                    return Err(ValidationError::OutDirNotEmpty {
                        path: root.to_path_buf(),
                    });
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                fs::create_dir_all(root).map_err(|e| io("creating", e))?;
            }
            Err(e) => return Err(io("inspecting", e)),
        }
        Ok(Self {
            root: root.to_path_buf(),
            written: Vec::new(),
        })
    }

    /// Writes `name` (a plain file name) atomically.
    pub(crate) fn write(&mut self, name: &str, contents: &[u8]) -> Result<(), ValidationError> {
        let path = self.root.join(name);
        let tmp = self
            .root
            .join(format!(".{name}.tmp-{}", std::process::id()));
        let io = |action, p: &Path, source| ValidationError::Io {
            action,
            path: p.to_path_buf(),
            source,
        };
        {
            let mut f = fs::File::create(&tmp).map_err(|e| io("creating", &tmp, e))?;
            f.write_all(contents).map_err(|e| io("writing", &tmp, e))?;
            f.sync_all().map_err(|e| io("flushing", &tmp, e))?;
        }
        if let Err(e) = fs::rename(&tmp, &path) {
            let _ = fs::remove_file(&tmp);
            return Err(io("renaming into place", &path, e));
        }
        self.written.push(path);
        Ok(())
    }

    /// The files written so far, in order.
    pub(crate) fn written(&self) -> &[PathBuf] {
        &self.written
    }
}

/// A table of named numeric columns of equal length, written as CSV.
#[derive(Debug, Clone, Default)]
pub(crate) struct Csv {
    header: Vec<String>,
    columns: Vec<Vec<f64>>,
}

impl Csv {
    /// Adds a column; names carry the unit, e.g. `time_s`.
    pub(crate) fn column(mut self, name: &str, values: Vec<f64>) -> Self {
        debug_assert!(self.columns.first().is_none_or(|c| c.len() == values.len()));
        self.header.push(name.to_string());
        self.columns.push(values);
        self
    }

    /// The CSV text: a header row, then one row per sample, full precision.
    pub(crate) fn render(&self) -> String {
        let mut s = self.header.join(",");
        s.push('\n');
        let rows = self.columns.first().map_or(0, Vec::len);
        for i in 0..rows {
            let row: Vec<String> = self.columns.iter().map(|c| format!("{:e}", c[i])).collect();
            s.push_str(&row.join(","));
            s.push('\n');
        }
        s
    }
}
