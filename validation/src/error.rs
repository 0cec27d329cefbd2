//! Errors of the validation harness.

use std::path::PathBuf;

use etact_actuator::{ModelError, ParamError};

/// Why the report could not be produced. A failed pass criterion is not an error: it is
/// reported in [`crate::ReportOutcome`].
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ValidationError {
    /// The output directory exists, is not empty, and overwriting was not allowed
    /// ([`ValidationOptions::force`](crate::ValidationOptions::force) unset).
    #[error(
        "output directory {} exists and is not empty, and overwriting it was not allowed",
        path.display()
    )]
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
    /// The output directory cannot be created or written (a parent that is a file, no
    /// permission).
    #[error("output directory {}: {source}", path.display())]
    OutDirUnusable {
        /// The path given.
        path: PathBuf,
        /// The cause.
        #[source]
        source: std::io::Error,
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
        source: ParamError,
    },
    /// A thermal or mechanics model (closed form, finite volumes, frame) refused a
    /// request or failed.
    #[error("{case}: {source}")]
    Model {
        /// The case and the model, e.g. `"Fig. 5, V shape, vacuum, finite volumes"`.
        case: String,
        /// The underlying error.
        #[source]
        source: ModelError,
    },
    /// A cross-section shape-factor solve failed.
    #[error("{case}: {source}")]
    Section {
        /// The case, e.g. `"shape factor, shielding"`.
        case: String,
        /// The underlying error.
        #[source]
        source: etact_section::SectionError,
    },
    /// A figure could not be drawn.
    #[error("drawing {figure}: {message}")]
    Plot {
        /// The figure's file name.
        figure: String,
        /// What plotters reported.
        message: String,
    },
    /// The work-precision study failed.
    #[error("work-precision study: {source}")]
    Study {
        /// The underlying error.
        #[source]
        source: etact_benches::StudyError,
    },
}

/// Attaches the case to the error of a model.
pub(crate) trait InCase<T> {
    /// The result, its error as [`ValidationError::Model`] of `case`.
    fn in_case(self, case: &str) -> Result<T, ValidationError>;
}

impl<T, E: Into<ModelError>> InCase<T> for Result<T, E> {
    fn in_case(self, case: &str) -> Result<T, ValidationError> {
        self.map_err(|e| ValidationError::Model {
            case: case.to_string(),
            source: e.into(),
        })
    }
}
