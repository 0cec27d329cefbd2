//! `etact.fit`: fitting a design's keys to measured data (etact-fit), in memory.

use std::path::PathBuf;

use etact::actuator::FrequencyDrive;
use etact_fit::{
    DataOptions, Dataset, FitError, FitOptions, FitResult, Free, MAX_STARTS, ModelSpec,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyString, PyTuple};

use crate::ComputationError;
use crate::convert::to_py;
use crate::design::{PyDesign, serialised};
use crate::settings::{SolverKw, count};

/// An input error (the command's exit code 2) as `ValueError`, a failed computation as
/// `etact.ComputationError`, with the library's message.
fn fit_err(e: FitError) -> PyErr {
    if e.is_input() {
        PyValueError::new_err(e.to_string())
    } else {
        ComputationError::new_err(e.to_string())
    }
}

/// Where one data set comes from.
enum Source {
    /// A CSV file.
    Path(PathBuf),
    /// CSV text (a DataFrame written by the Python side) and its name for messages.
    Text { label: String, text: String },
}

impl Source {
    /// `(label, text)` is CSV text; a `str` or `os.PathLike` is the path of a CSV file.
    fn from_py(i: usize, obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(t) = obj.cast::<PyTuple>() {
            if t.len() == 2 {
                if let (Ok(label), Ok(text)) = (
                    t.get_item(0)?.extract::<String>(),
                    t.get_item(1)?.extract::<String>(),
                ) {
                    return Ok(Self::Text { label, text });
                }
            }
        } else if obj.is_instance_of::<PyString>() || obj.hasattr("__fspath__")? {
            return Ok(Self::Path(obj.extract::<PathBuf>()?));
        }
        let type_name = obj
            .get_type()
            .name()
            .map_or_else(|_| "?".to_string(), |n| n.to_string());
        Err(PyValueError::new_err(format!(
            "data[{i}]: a value of type `{type_name}` is not a data set (give a pandas DataFrame or the path of a CSV file)"
        )))
    }

    fn read(&self, options: &DataOptions) -> Result<Dataset, FitError> {
        match self {
            Self::Path(p) => Dataset::read(p, options),
            Self::Text { label, text } => Dataset::from_csv_str(label.clone(), text, options),
        }
    }
}

/// Fits the `free` keys of `design` to `data` through etact-fit, with the GIL released:
/// the dict of `FitResult::to_json()` (the JSON of `etact fit --format json`) and
/// `params`, the fitted parameters in the layout of the parameter file.
///
/// data: a list of data sets, each the path of a CSV file or a tuple (label, CSV text).
/// free: a list of (key, None or (lo, hi)).
#[pyfunction]
#[pyo3(signature = (design, data, free, solver="analytic", mechanics="linear", *, starts=4, frequency_output="displacement_m", frequency_drive="small-signal", shuttle_expansion=false, tolerance=None, cells_per_beam=None, rtol=None, atol=None, integrator=None, constant_properties=false))]
#[allow(clippy::too_many_arguments)]
pub fn fit_result<'py>(
    py: Python<'py>,
    design: PyRef<'py, PyDesign>,
    data: Vec<Bound<'py, PyAny>>,
    free: Vec<(String, Option<(f64, f64)>)>,
    solver: &str,
    mechanics: &str,
    starts: i64,
    frequency_output: &str,
    frequency_drive: &str,
    shuttle_expansion: bool,
    tolerance: Option<f64>,
    cells_per_beam: Option<i64>,
    rtol: Option<f64>,
    atol: Option<f64>,
    integrator: Option<String>,
    constant_properties: bool,
) -> PyResult<Bound<'py, PyAny>> {
    let base = design.design();
    let settings = SolverKw {
        solver: solver.to_string(),
        tolerance,
        cells_per_beam,
        rtol,
        atol,
        integrator,
        constant_properties,
    }
    .for_design(base)?;
    let (choice, frame) = crate::settings::mechanics(mechanics, shuttle_expansion)?;
    let starts = count("starts", starts, 1, MAX_STARTS as i64)?;
    let frequency_drive = match frequency_drive {
        "small-signal" => FrequencyDrive::SmallSignal,
        "ac" => FrequencyDrive::Ac,
        other => {
            return Err(PyValueError::new_err(format!(
                "frequency_drive = {other:?} is not one of \"small-signal\", \"ac\""
            )));
        }
    };
    let data_options = DataOptions {
        frequency_output: frequency_output.to_string(),
        frequency_drive,
    };
    let sources = data
        .iter()
        .enumerate()
        .map(|(i, d)| Source::from_py(i, d))
        .collect::<PyResult<Vec<_>>>()?;
    let params = base.params.clone();
    let result = py
        .detach(|| -> Result<FitResult, FitError> {
            let datasets = sources
                .iter()
                .map(|s| s.read(&data_options))
                .collect::<Result<Vec<_>, _>>()?;
            let free = free
                .iter()
                .map(|(k, b)| Free::new(k, *b, &params))
                .collect::<Result<Vec<_>, _>>()?;
            let spec = ModelSpec {
                base: params.clone(),
                solver: settings,
                mechanics: choice,
                frame,
            };
            let options = FitOptions {
                starts,
                ..FitOptions::default()
            };
            etact_fit::fit(&spec, &free, &datasets, &options)
        })
        .map_err(fit_err)?;
    let out = to_py(py, &result.to_json())?;
    out.set_item("params", serialised(py, &result.params)?)?;
    Ok(out)
}
