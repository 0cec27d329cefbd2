//! The report directory: refusal to overwrite, atomic file writes, CSV tables.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::ValidationError;

/// The report directory being written. Every file goes first into a staging directory
/// beside the target (`.<name>.partial-<pid>`), so that an interrupted run leaves the
/// target as it was; [`OutDir::commit`] then moves the files into the target, each by an
/// atomic rename, `index.html` last, so that the page a reader opens is never one of an
/// older run beside newer figures.
#[derive(Debug)]
pub(crate) struct OutDir {
    /// Where the files are staged.
    root: PathBuf,
    /// The report's directory.
    target: PathBuf,
    written: Vec<PathBuf>,
    committed: bool,
}

impl OutDir {
    /// Checks the target: an existing non-empty directory is refused unless `force` is
    /// set, a file or a path under a file is refused, and a directory that cannot be
    /// created or written (permissions) is refused, all before any computation.
    pub(crate) fn prepare(root: &Path, force: bool) -> Result<Self, ValidationError> {
        let unusable = |source: std::io::Error| ValidationError::OutDirUnusable {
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
                let mut entries = fs::read_dir(root).map_err(unusable)?;
                if entries.next().is_some() && !force {
                    return Err(ValidationError::OutDirNotEmpty {
                        path: root.to_path_buf(),
                    });
                }
            }
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
                fs::create_dir_all(root).map_err(unusable)?;
            }
            Err(e) => return Err(unusable(e)),
        }
        let name = root
            .file_name()
            .map_or_else(|| "report".into(), |n| n.to_string_lossy().into_owned());
        let parent = root.parent().filter(|p| !p.as_os_str().is_empty());
        let staging = parent
            .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
            .join(format!(".{name}.partial-{}", std::process::id()));
        // Staging left by a run that was killed (its process gone) is removed.
        let prefix = format!(".{name}.partial-");
        let here = parent.map_or_else(|| PathBuf::from("."), Path::to_path_buf);
        if let Ok(entries) = fs::read_dir(&here) {
            for e in entries.flatten() {
                let n = e.file_name().to_string_lossy().into_owned();
                if let Some(pid) = n.strip_prefix(&prefix).and_then(|p| p.parse::<u32>().ok()) {
                    if pid == std::process::id() || !Path::new(&format!("/proc/{pid}")).exists() {
                        let _ = fs::remove_dir_all(e.path());
                    }
                }
            }
        }
        fs::create_dir(&staging).map_err(unusable)?;
        // The target itself must take files (the commit renames into it).
        let probe = root.join(format!(".etact-write-check-{}", std::process::id()));
        fs::write(&probe, b"").map_err(unusable)?;
        let _ = fs::remove_file(&probe);
        Ok(Self {
            root: staging,
            target: root.to_path_buf(),
            written: Vec::new(),
            committed: false,
        })
    }

    /// The staging directory, for writers that make their own files (the study).
    pub(crate) fn staging(&self) -> &Path {
        &self.root
    }

    /// Moves the staged files into the target, `index.html` last, and removes the
    /// staging directory.
    pub(crate) fn commit(&mut self) -> Result<(), ValidationError> {
        let io = |action, p: &Path, source| ValidationError::Io {
            action,
            path: p.to_path_buf(),
            source,
        };
        fn move_tree(
            from: &Path,
            to: &Path,
            io: &dyn Fn(&'static str, &Path, std::io::Error) -> ValidationError,
        ) -> Result<(), ValidationError> {
            let mut entries: Vec<PathBuf> = fs::read_dir(from)
                .map_err(|e| io("reading", from, e))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .collect();
            // The page last: whoever opens it sees the figures it names.
            entries.sort_by_key(|p| {
                let n = p.file_name().map(|n| n.to_string_lossy().into_owned());
                (n.as_deref() == Some("index.html"), n)
            });
            for p in entries {
                let dest = to.join(p.file_name().expect("a directory entry has a name"));
                if p.is_dir() {
                    fs::create_dir_all(&dest).map_err(|e| io("creating", &dest, e))?;
                    move_tree(&p, &dest, io)?;
                } else {
                    fs::rename(&p, &dest).map_err(|e| io("renaming into place", &dest, e))?;
                }
            }
            Ok(())
        }
        move_tree(&self.root, &self.target, &io)?;
        let _ = fs::remove_dir_all(&self.root);
        self.committed = true;
        Ok(())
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
        self.written.push(self.target.join(name));
        Ok(())
    }

    /// The files written so far, in order (their paths in the target).
    pub(crate) fn written(&self) -> &[PathBuf] {
        &self.written
    }
}

impl Drop for OutDir {
    /// A report that failed leaves the target as it was.
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.root);
        }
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
