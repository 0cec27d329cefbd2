//! Errors of the validation harness.

use std::path::PathBuf;

/// Why the report could not be produced. A failed pass criterion is not an error: it is
/// reported in [`crate::ReportOutcome`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ValidationError {
    /// The output directory exists, is not empty, and overwriting was not allowed.
    #[error("output directory {} exists and is not empty; pass --force to overwrite", path.display())]
    OutDirNotEmpty {
        /// The directory given.
        path: PathBuf,
    },
    /// The output path exists and is not a directory.
    #[error("output path {} exists and is not a directory", path.display())]
    NotADirectory {
        /// The path given.
        path: PathBuf,
    },
    /// A file-system operation failed.
    #[error("{action} {}: {source}", path.display())]
    Io {
        /// What was being done, e.g. `"writing"`.
        action: &'static str,
        /// The path concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A parameter set of a case or a sweep is invalid.
    #[error("parameters of {case}: {source}")]
    Params {
        /// The case, e.g. `"Fig. 9, Lb = 100 µm"`.
        case: String,
        /// The underlying error.
        #[source]
        source: etact_actuator::ParamError,
    },
    /// The analytical model failed.
    #[error("analytical model, {case}: {source}")]
    Analytic {
        /// The case.
        case: String,
        /// The underlying error.
        #[source]
        source: etact_analytic::AnalyticError,
    },
    /// The finite-volume solver failed.
    #[error("finite-volume solver, {case}: {source}")]
    Fv {
        /// The case.
        case: String,
        /// The underlying error.
        #[source]
        source: etact_fv::FvError,
    },
    /// The frame model failed.
    #[error("frame model, {case}: {message}")]
    Frame {
        /// The case.
        case: String,
        /// What the frame model reported.
        message: String,
    },
    /// A figure could not be drawn.
    #[error("drawing {figure}: {message}")]
    Plot {
        /// The figure's file name.
        figure: String,
        /// What plotters reported.
        message: String,
    },
}
