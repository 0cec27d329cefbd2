//! `etact.Design`: a validated parameter set and the computations on it.

use std::path::PathBuf;

use etact::{
    CycleTable, Design, Medium, ModelError, Params, Shape, Trajectory, TrajectoryRow,
    run_with_mechanics, uniform_times,
};
use numpy::{PyArray1, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde::Serialize;

use crate::convert::{to_json_text, to_py};
use crate::settings::{SolverKw, count, open_unit, positive};
use crate::{ComputationError, EtactWarning};

/// Largest number of output times or positions accepted (as by the command).
const MAX_POINTS: i64 = 10_000_000;

/// An input error (exit code 2 of the command) as `ValueError`, any other failure as
/// `etact.ComputationError`, with the command's one-line message.
pub fn model_err(e: ModelError) -> PyErr {
    if e.is_input() {
        PyValueError::new_err(e.to_string())
    } else {
        ComputationError::new_err(e.to_string())
    }
}

/// The Python form of any serialisable result (keys as in the command's JSON).
pub fn serialised<'py>(py: Python<'py>, value: &impl Serialize) -> PyResult<Bound<'py, PyAny>> {
    let v = serde_json::to_value(value)
        .map_err(|e| ComputationError::new_err(format!("cannot convert the result: {e}")))?;
    to_py(py, &v)
}

/// Emits each warning as an `etact.EtactWarning`.
fn warn_all(py: Python<'_>, warnings: &[String]) -> PyResult<()> {
    if warnings.is_empty() {
        return Ok(());
    }
    let category = py.get_type::<EtactWarning>();
    let warn = py.import("warnings")?.getattr("warn")?;
    for w in warnings {
        // stacklevel 1: the line of Python that called the method.
        let kwargs = PyDict::new(py);
        kwargs.set_item("stacklevel", 1)?;
        warn.call((w.as_str(), &category), Some(&kwargs))?;
    }
    Ok(())
}

/// A validated actuator design: geometry, material, environment and drive (SI units,
/// the layout of the parameter file), with the derived thermal problem.
///
/// Build one with `Design.from_file(path)`, `Design.from_dict(d)`, `Design.from_json(text)`
/// or `Design.paper(shape, medium)`; change keys with `with_overrides`. A design is
/// immutable; every method computes with the library behind the `etact` command, and
/// bad input raises `ValueError` with the command's message, naming the field.
///
/// >>> d = Design.paper("V", "vacuum").with_overrides({"drive.voltage": 3.0})
/// >>> round(d.summary()["steady"]["beam_mean_rise_K"], 3) > 0
/// True
#[pyclass(name = "Design", module = "etact", frozen)]
pub struct PyDesign {
    design: Design,
}

impl PyDesign {
    fn new(params: &Params) -> PyResult<Self> {
        let design = Design::new(params).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Self { design })
    }

    fn from_text(text: &str) -> PyResult<Self> {
        let params =
            Params::from_json_str(text).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Self::new(&params)
    }

    /// The validated design.
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The parameters as JSON text.
    pub fn params_json(&self) -> String {
        serde_json::to_string(&self.design.params).expect("parameters serialise")
    }

    /// The warnings of `etact simulate`, in its order.
    fn warn_if_any(
        py: Python<'_>,
        design: &Design,
        peak_rise: f64,
        constant_properties: bool,
    ) -> PyResult<()> {
        let mut w = etact::validity_warnings(design, peak_rise);
        if constant_properties {
            w.extend(etact::constant_properties_warning(design));
        }
        w.extend(etact::plausibility_warnings(design));
        warn_all(py, &w)
    }
}

/// The output times of `simulate`: a 1-D array of finite times ≥ 0, non-decreasing.
fn times_from(py: Python<'_>, obj: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
    let np = py.import("numpy")?;
    let kwargs = PyDict::new(py);
    kwargs.set_item("dtype", np.getattr("float64")?)?;
    let arr = np
        .call_method("ascontiguousarray", (obj,), Some(&kwargs))
        .map_err(|e| PyValueError::new_err(format!("times: {e}")))?;
    let arr = arr.cast::<PyArrayDyn<f64>>()?;
    if arr.ndim() != 1 {
        return Err(PyValueError::new_err(format!(
            "times must be a one-dimensional sequence of times [s], not of {} dimensions",
            arr.ndim()
        )));
    }
    let t = arr.readonly().as_slice()?.to_vec();
    if t.is_empty() || t.len() as i64 > MAX_POINTS {
        return Err(PyValueError::new_err(format!(
            "times has {} values: valid range is 1..={MAX_POINTS}",
            t.len()
        )));
    }
    let shown = etact::actuator::Shown;
    if let Some((i, v)) = t
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.is_finite() && **v >= 0.0))
    {
        return Err(PyValueError::new_err(format!(
            "times[{i}] = {} is out of range: must be a finite number ≥ 0",
            shown(*v)
        )));
    }
    if let Some(w) = t.windows(2).find(|w| w[1] < w[0]) {
        return Err(PyValueError::new_err(format!(
            "times must be non-decreasing: {} follows {}",
            shown(w[1]),
            shown(w[0])
        )));
    }
    Ok(t)
}

/// The columns of a trajectory, in the order of the command's CSV header.
fn trajectory_columns<'py>(py: Python<'py>, table: &Trajectory) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let number = |f: fn(&TrajectoryRow) -> f64| PyArray1::from_vec(py, table.column(f));
    for key in TrajectoryRow::CSV_HEADER.split(',') {
        let column = match key {
            "time_s" => number(|r| r.time_s).into_any(),
            "phase" => {
                let heating: Vec<bool> = table
                    .rows
                    .iter()
                    .map(|r| r.phase == etact::Phase::Heating)
                    .collect();
                let mask = PyArray1::from_vec(py, heating);
                py.import("numpy")?
                    .call_method1("where", (mask, "heating", "cooling"))?
            }
            "beam_mean_rise_K" => number(|r| r.temperatures.beam_mean_rise_k).into_any(),
            "shuttle_mid_rise_K" => number(|r| r.temperatures.shuttle_mid_rise_k).into_any(),
            "max_rise_K" => number(|r| r.temperatures.max_rise_k).into_any(),
            "beam_mean_temperature_K" => {
                number(|r| r.temperatures.beam_mean_temperature_k).into_any()
            }
            "shuttle_mid_temperature_K" => {
                number(|r| r.temperatures.shuttle_mid_temperature_k).into_any()
            }
            "max_temperature_K" => number(|r| r.temperatures.max_temperature_k).into_any(),
            "displacement_m" => number(|r| r.displacement_m).into_any(),
            "force_N" => number(|r| r.force_n).into_any(),
            "resistance_ohm" => number(|r| r.resistance_ohm).into_any(),
            other => {
                return Err(ComputationError::new_err(format!(
                    "the simulate column {other} is not known to this version of the Python binding"
                )));
            }
        };
        d.set_item(key, column)?;
    }
    Ok(d)
}

/// A list of JSON rows (objects with the same keys) as a dict of NumPy columns.
fn columns_of<'py>(py: Python<'py>, rows: &[serde_json::Value]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let Some(serde_json::Value::Object(first)) = rows.first() else {
        return Ok(d);
    };
    let np = py.import("numpy")?;
    for key in first.keys() {
        let values: Vec<&serde_json::Value> = rows.iter().filter_map(|r| r.get(key)).collect();
        let column = if values.iter().all(|v| v.is_i64()) {
            PyArray1::from_vec(py, values.iter().filter_map(|v| v.as_i64()).collect()).into_any()
        } else if values.iter().all(|v| v.is_number()) {
            PyArray1::from_vec(py, values.iter().filter_map(|v| v.as_f64()).collect()).into_any()
        } else {
            let list = PyList::empty(py);
            for v in values {
                list.append(to_py(py, v)?)?;
            }
            np.call_method1("asarray", (list,))?
        };
        d.set_item(key, column)?;
    }
    Ok(d)
}

#[pymethods]
impl PyDesign {
    /// Reads a parameter file (JSON, SI units), e.g. `data/paper-table2-v.json`.
    ///
    /// Raises `ValueError` with the command's message if the file cannot be read, is not
    /// JSON, has an unknown or missing key, a value of the wrong type or out of range.
    #[staticmethod]
    #[pyo3(signature = (path, /))]
    fn from_file(path: PathBuf) -> PyResult<Self> {
        let text = etact::actuator::read_input(&path).map_err(|e| {
            PyValueError::new_err(format!(
                "cannot read parameter file {}: {e}",
                path.display()
            ))
        })?;
        Self::from_text(&text)
    }

    /// A design from a dict with the layout of the parameter file:
    /// `{"geometry": {...}, "material": {...}, "environment": {...}, "drive": {...}}`.
    ///
    /// Raises `ValueError` naming the field for an unknown or missing key, a value of
    /// the wrong type or out of range.
    #[staticmethod]
    #[pyo3(signature = (params, /))]
    fn from_dict(params: &Bound<'_, PyAny>) -> PyResult<Self> {
        let text = to_json_text(params).map_err(|e| e.into_err("parameter file"))?;
        Self::from_text(&text)
    }

    /// A design from the text of a parameter file.
    #[staticmethod]
    #[pyo3(signature = (text, /))]
    fn from_json(text: &str) -> PyResult<Self> {
        Self::from_text(text)
    }

    /// One of the paper's four Fig. 5 cases: the Table 2–4 dimensions and materials,
    /// `shape` "V" or "Z", `medium` "vacuum" or "air" (the files data/paper-table2-*.json);
    /// `shape` "U", the U-shaped (hot/cold-arm) actuator of the comparison benchmark
    /// (data/u-benchmark.json), and "line", the line beam (data/line-beam.json), in
    /// `medium`.
    #[staticmethod]
    #[pyo3(signature = (shape="V", medium="vacuum"))]
    fn paper(shape: &str, medium: &str) -> PyResult<Self> {
        let shape = match shape {
            "V" | "v" => Shape::V,
            "Z" | "z" => Shape::Z,
            "U" | "u" => Shape::U,
            "line" => Shape::Line,
            other => {
                return Err(PyValueError::new_err(format!(
                    "shape = {other:?} is not one of \"V\", \"Z\", \"U\", \"line\""
                )));
            }
        };
        let medium = match medium {
            "vacuum" => Medium::Vacuum,
            "air" => Medium::Air,
            other => {
                return Err(PyValueError::new_err(format!(
                    "medium = {other:?} is not one of \"vacuum\", \"air\""
                )));
            }
        };
        Self::new(&Params::paper_case(shape, medium))
    }

    /// The same design with dotted keys set, as `etact --set KEY=VALUE` does:
    /// `d.with_overrides({"geometry.beam_width": 3e-6, "environment.medium": "air"})`.
    ///
    /// Raises `ValueError` naming the key for an unknown key, a value of the wrong type
    /// or out of range.
    #[pyo3(signature = (overrides, /))]
    fn with_overrides(&self, overrides: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut tree = serde_json::to_value(&self.design.params).expect("parameters serialise");
        for (k, v) in overrides.iter() {
            let key: String = k
                .extract()
                .map_err(|_| PyValueError::new_err(format!("override key {k} is not a string")))?;
            let value = to_json_text(&v).map_err(|mut e| {
                e.path = if e.path.is_empty() {
                    key.clone()
                } else {
                    format!("{key}.{}", e.path)
                };
                e.into_err("override")
            })?;
            etact::actuator::apply_override(&mut tree, &format!("{key}={value}"))
                .map_err(|e| PyValueError::new_err(e.to_string()))?;
        }
        let params = Params::from_value(tree).map_err(|e| PyValueError::new_err(e.to_string()))?;
        Self::new(&params)
    }

    /// The parameters as a dict with the layout of the parameter file.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        serialised(py, &self.design.params)
    }

    /// The parameters as the text of a parameter file (pretty JSON).
    fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.design.params).expect("parameters serialise")
    }

    /// Steady state, eigenvalues, time constants, rise time and mechanics: a dict with
    /// the keys of `etact summary --json` (SI units, `_K`, `_m`, `_N`, `_s` suffixes), its
    /// numbers equal to the command's.
    ///
    /// solver: "analytic" (closed form, default) or "fv" (finite volumes).
    /// mechanics: "linear" (closed form, default), "frame" or "nonlinear" (2-D frame).
    /// modes: excited modes reported (eigenvalues_per_m, time_constants_s), 1..=10000.
    /// shuttle_expansion: frame models: impose the shuttle's own expansion.
    /// tolerance: analytic: absolute tolerance of the series truncation [K].
    /// cells_per_beam, rtol, atol [K], integrator ("cvode" or "exact"): FV options.
    #[pyo3(signature = (solver="analytic", mechanics="linear", *, modes=10, shuttle_expansion=false, tolerance=None, cells_per_beam=None, rtol=None, atol=None, integrator=None, constant_properties=false))]
    #[allow(clippy::too_many_arguments)]
    fn summary<'py>(
        &self,
        py: Python<'py>,
        solver: &str,
        mechanics: &str,
        modes: i64,
        shuttle_expansion: bool,
        tolerance: Option<f64>,
        cells_per_beam: Option<i64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        integrator: Option<String>,
        constant_properties: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings = SolverKw {
            solver: solver.to_string(),
            tolerance,
            cells_per_beam,
            rtol,
            atol,
            integrator,
            constant_properties,
        }
        .for_design(&self.design)?;
        let (choice, frame) = crate::settings::mechanics(mechanics, shuttle_expansion)?;
        let modes = count("modes", modes, 1, 10_000)?;
        let mut summary = py
            .detach(|| {
                let model = settings.model(&self.design)?;
                etact::summarize(model.as_ref(), choice, &frame, modes)
            })
            .map_err(model_err)?;
        if constant_properties {
            summary
                .warnings
                .extend(etact::constant_properties_warning(&self.design));
        }
        serialised(py, &summary)
    }

    /// The time response to the drive: a dict of NumPy arrays, the columns of
    /// `etact simulate` — time_s, phase ("heating"/"cooling"), beam_mean_rise_K,
    /// shuttle_mid_rise_K, max_rise_K, beam_mean_temperature_K,
    /// shuttle_mid_temperature_K, max_temperature_K, displacement_m, force_N,
    /// resistance_ohm (the ambient resistance with constant properties, that of the
    /// field with laws).
    ///
    /// times: output times [s] from the start of the drive (1-D, ≥ 0, non-decreasing);
    /// by default `samples` equally spaced times over the whole drive (heating for
    /// drive.heating_time, then cooling for drive.cooling_time, or drive.waveform).
    /// Warnings of the command (validity, plausibility) are emitted as
    /// `etact.EtactWarning`. Other keywords as for `summary`.
    #[pyo3(signature = (times=None, samples=801, solver="analytic", mechanics="linear", *, shuttle_expansion=false, tolerance=None, cells_per_beam=None, rtol=None, atol=None, integrator=None, constant_properties=false))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        times: Option<&Bound<'py, PyAny>>,
        samples: i64,
        solver: &str,
        mechanics: &str,
        shuttle_expansion: bool,
        tolerance: Option<f64>,
        cells_per_beam: Option<i64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        integrator: Option<String>,
        constant_properties: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let settings = SolverKw {
            solver: solver.to_string(),
            tolerance,
            cells_per_beam,
            rtol,
            atol,
            integrator,
            constant_properties,
        }
        .for_design(&self.design)?;
        let (choice, frame) = crate::settings::mechanics(mechanics, shuttle_expansion)?;
        let schedule = self.design.params.drive.schedule();
        let times = match times {
            Some(t) if !t.is_none() => times_from(py, t)?,
            _ => uniform_times(schedule.end(), count("samples", samples, 2, MAX_POINTS)?),
        };
        let design = &self.design;
        let table = py
            .detach(|| -> Result<Trajectory, ModelError> {
                let model = settings.model(design)?;
                let mech = choice.model(design, &frame)?;
                let ambient = design.params.environment.ambient_temperature;
                let mut table = Trajectory {
                    rows: Vec::with_capacity(times.len()),
                };
                run_with_mechanics(
                    model.as_ref(),
                    mech.as_ref(),
                    &schedule,
                    &times,
                    &mut |s, r| {
                        table.push(&TrajectoryRow::new(&s.sample, &r, ambient));
                        Ok(())
                    },
                )?;
                Ok(table)
            })
            .map_err(model_err)?;
        let peak = table
            .rows
            .iter()
            .map(|r| r.temperatures.max_rise_k)
            .fold(0.0, f64::max);
        Self::warn_if_any(py, design, peak, constant_properties)?;
        trajectory_columns(py, &table)
    }

    /// The temperature rise along the whole actuator at time `t` [s] from the start of
    /// the drive: a dict with time_s, x_m (position along the current path, 0 at the
    /// left anchor), rise_K and temperature_K (NumPy arrays), as `etact profile --json`.
    ///
    /// points: equally spaced positions (analytic; the FV solver reports its anchors
    /// and cell centres), 2..=10000000. Other keywords as for `summary`.
    #[pyo3(signature = (t, points=401, solver="analytic", *, tolerance=None, cells_per_beam=None, rtol=None, atol=None, integrator=None, constant_properties=false))]
    #[allow(clippy::too_many_arguments)]
    fn profile<'py>(
        &self,
        py: Python<'py>,
        t: f64,
        points: i64,
        solver: &str,
        tolerance: Option<f64>,
        cells_per_beam: Option<i64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        integrator: Option<String>,
        constant_properties: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let settings = SolverKw {
            solver: solver.to_string(),
            tolerance,
            cells_per_beam,
            rtol,
            atol,
            integrator,
            constant_properties,
        }
        .for_design(&self.design)?;
        if !(t.is_finite() && t >= 0.0) {
            return Err(PyValueError::new_err(format!(
                "t = {} is out of range: must be a finite number ≥ 0",
                etact::actuator::Shown(t)
            )));
        }
        let points = count("points", points, 2, MAX_POINTS)?;
        let design = &self.design;
        let profile = py
            .detach(|| {
                let model = settings.model(design)?;
                model.profile(&design.params.drive.schedule(), t, points)
            })
            .map_err(model_err)?;
        let ambient = design.params.environment.ambient_temperature;
        let d = PyDict::new(py);
        d.set_item("time_s", profile.time_s)?;
        let temperature: Vec<f64> = profile.rise_k.iter().map(|u| ambient + u).collect();
        d.set_item("x_m", PyArray1::from_vec(py, profile.x_m))?;
        d.set_item("rise_K", PyArray1::from_vec(py, profile.rise_k))?;
        d.set_item("temperature_K", PyArray1::from_vec(py, temperature))?;
        Ok(d)
    }

    /// A pulse train at drive.voltage, cycle by cycle until its periodic steady state,
    /// as `etact cycles --json`: a dict with period_s, duty, cycles (a dict of NumPy
    /// columns: index, peak_/residual_beam_mean_rise_K, peak_/residual_displacement_m,
    /// peak_/residual_beam_mean_temperature_K), periodic (the periodic steady state, the
    /// same keys), settled and static_offset_m.
    ///
    /// period: pulse period T [s]; duty: on-time over the period, in (0, 1); cycles:
    /// largest number of cycles, 1..=100000; settle: stop once peak and residual
    /// beam-mean rise are within this fraction of the periodic peak, in (0, 1).
    #[pyo3(signature = (period, duty=0.5, cycles=1000, settle=1e-3, solver="analytic", mechanics="linear", *, shuttle_expansion=false, tolerance=None, cells_per_beam=None, rtol=None, atol=None, integrator=None, constant_properties=false))]
    #[allow(clippy::too_many_arguments)]
    fn cycles<'py>(
        &self,
        py: Python<'py>,
        period: f64,
        duty: f64,
        cycles: i64,
        settle: f64,
        solver: &str,
        mechanics: &str,
        shuttle_expansion: bool,
        tolerance: Option<f64>,
        cells_per_beam: Option<i64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        integrator: Option<String>,
        constant_properties: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings = SolverKw {
            solver: solver.to_string(),
            tolerance,
            cells_per_beam,
            rtol,
            atol,
            integrator,
            constant_properties,
        }
        .for_design(&self.design)?;
        let (choice, frame) = crate::settings::mechanics(mechanics, shuttle_expansion)?;
        let period = positive("period", period)?;
        let duty = open_unit("duty", duty)?;
        let cycles = count("cycles", cycles, 1, 100_000)? as u32;
        let settle = open_unit("settle", settle)?;
        let design = &self.design;
        let table = py
            .detach(|| {
                let model = settings.model(design)?;
                let mech = choice.model(design, &frame)?;
                CycleTable::compute(model.as_ref(), mech.as_ref(), period, duty, cycles, settle)
            })
            .map_err(model_err)?;
        let v = serde_json::to_value(&table)
            .map_err(|e| ComputationError::new_err(format!("cannot convert the result: {e}")))?;
        let out = to_py(py, &v)?;
        if let Some(serde_json::Value::Array(rows)) = v.get("cycles") {
            out.set_item("cycles", columns_of(py, rows)?)?;
        }
        Ok(out)
    }

    /// The small-signal frequency response about the DC drive at `frequencies` [Hz]
    /// (1-D, each > 0), as `etact frequency-response --format json`: a dict with
    /// frequency_Hz (NumPy), drive_unit ("V" or "A"), operating_point, one dict per
    /// output (beam_mean_rise_K, shuttle_mid_rise_K, max_rise_K, resistance_ohm,
    /// displacement_m) with magnitude (per drive unit), magnitude_dB, phase_deg (NumPy)
    /// and dc, and cutoff_Hz and phase_at_cutoff_deg keyed by output (None where an
    /// output has no DC response). solver "fv" linearises temperature-dependent laws
    /// about the DC steady state. mechanics "frame" adds the frame's inertia and
    /// damping (the resonance); drive "ac" gives the response to a pure AC drive of
    /// amplitude drive.voltage (or drive.current), at twice its frequency
    /// (response_frequency_Hz; magnitudes in the output's unit).
    #[pyo3(signature = (frequencies, solver="analytic", mechanics="linear", drive="small-signal", *, tolerance=None, cells_per_beam=None, rtol=None, atol=None, constant_properties=false))]
    #[allow(clippy::too_many_arguments)]
    fn frequency_response<'py>(
        &self,
        py: Python<'py>,
        frequencies: Vec<f64>,
        solver: &str,
        mechanics: &str,
        drive: &str,
        tolerance: Option<f64>,
        cells_per_beam: Option<i64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        constant_properties: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings = SolverKw {
            solver: solver.to_string(),
            tolerance,
            cells_per_beam,
            rtol,
            atol,
            integrator: None,
            constant_properties,
        }
        .for_design(&self.design)?;
        for &f in &frequencies {
            positive("frequencies", f)?;
        }
        let drive = match drive {
            "small-signal" => etact::actuator::FrequencyDrive::SmallSignal,
            "ac" => etact::actuator::FrequencyDrive::Ac,
            other => {
                return Err(PyValueError::new_err(format!(
                    "drive = {other:?} is not one of \"small-signal\", \"ac\""
                )));
            }
        };
        let frame = match mechanics {
            "linear" => false,
            "frame" => true,
            other => {
                return Err(PyValueError::new_err(format!(
                    "mechanics = {other:?} is not one of \"linear\", \"frame\" (the small-signal response needs linear mechanics)"
                )));
            }
        };
        let design = &self.design;
        let r = py
            .detach(|| {
                let model = settings.model(design)?;
                let options = frame.then(etact::FrameOptions::default);
                etact::frequency_response(model.as_ref(), options.as_ref(), &frequencies, drive)
                    .map(|(r, _)| r)
            })
            .map_err(model_err)?;
        let out = to_py(py, &r.to_json())?;
        out.set_item("frequency_Hz", PyArray1::from_vec(py, r.frequency_hz.clone()))?;
        out.set_item(
            "response_frequency_Hz",
            PyArray1::from_vec(py, r.response_frequency_hz.clone()),
        )?;
        for (name, o) in &r.outputs {
            let d = out.get_item(*name)?;
            d.set_item("magnitude", PyArray1::from_vec(py, o.magnitude.clone()))?;
            d.set_item("magnitude_dB", PyArray1::from_vec(py, o.magnitude_db.clone()))?;
            d.set_item("phase_deg", PyArray1::from_vec(py, o.phase_deg.clone()))?;
        }
        Ok(out)
    }

    /// The highest pulse frequency at duty `duty` at which the residual displacement at
    /// the end of each cooling, in periodic steady state, stays below `residual` × the
    /// stroke (in (0, duty)), as `etact max-frequency --json`: a dict with
    /// max_frequency_Hz, duty, residual, stroke_m and measure ("displacement", or for a
    /// line beam "beam_mean_rise": the residual over the steady beam-mean rise).
    #[pyo3(signature = (residual, duty=0.5, solver="analytic", mechanics="linear", *, shuttle_expansion=false, tolerance=None, cells_per_beam=None, rtol=None, atol=None, integrator=None, constant_properties=false))]
    #[allow(clippy::too_many_arguments)]
    fn max_frequency<'py>(
        &self,
        py: Python<'py>,
        residual: f64,
        duty: f64,
        solver: &str,
        mechanics: &str,
        shuttle_expansion: bool,
        tolerance: Option<f64>,
        cells_per_beam: Option<i64>,
        rtol: Option<f64>,
        atol: Option<f64>,
        integrator: Option<String>,
        constant_properties: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings = SolverKw {
            solver: solver.to_string(),
            tolerance,
            cells_per_beam,
            rtol,
            atol,
            integrator,
            constant_properties,
        }
        .for_design(&self.design)?;
        let (choice, frame) = crate::settings::mechanics(mechanics, shuttle_expansion)?;
        let residual = open_unit("residual", residual)?;
        let duty = open_unit("duty", duty)?;
        if residual >= duty {
            return Err(PyValueError::new_err(format!(
                "residual = {residual} is out of range: valid range is (0, duty = {duty}) (fast pulses leave a residual of about the duty times the stroke)"
            )));
        }
        let design = &self.design;
        let f = py
            .detach(|| {
                let model = settings.model(design)?;
                let mech = choice.model(design, &frame)?;
                etact::max_frequency(model.as_ref(), mech.as_ref(), residual, duty)
            })
            .map_err(model_err)?;
        serialised(py, &f)
    }

    /// Median wall-clock time [s] of `repeat` calls of the Rust `summary` (model and
    /// summary, as `Design.summary` computes them, without the Python conversion): the
    /// reference of bench_summary.py.
    #[pyo3(signature = (repeat=1000, solver="analytic", mechanics="linear"))]
    fn _rust_summary_seconds(
        &self,
        py: Python<'_>,
        repeat: i64,
        solver: &str,
        mechanics: &str,
    ) -> PyResult<f64> {
        let settings = SolverKw {
            solver: solver.to_string(),
            ..SolverKw::default()
        }
        .settings()?;
        let (choice, frame) = crate::settings::mechanics(mechanics, false)?;
        let repeat = count("repeat", repeat, 1, 10_000_000)?;
        let design = &self.design;
        py.detach(|| {
            let mut t = Vec::with_capacity(repeat);
            for _ in 0..repeat {
                let start = std::time::Instant::now();
                let model = settings.model(design)?;
                let s = etact::summarize(model.as_ref(), choice, &frame, 10)?;
                std::hint::black_box(s);
                t.push(start.elapsed().as_secs_f64());
            }
            t.sort_by(f64::total_cmp);
            Ok(t[t.len() / 2])
        })
        .map_err(model_err)
    }

    fn __repr__(&self) -> String {
        let p = &self.design.params;
        let pairs = if p.geometry.shape == Shape::U {
            String::new()
        } else {
            format!(" {} beam pairs,", p.geometry.beam_pairs)
        };
        let drive = match p.drive.current {
            Some(i) => format!("I = {i} A"),
            None => format!("U = {} V", p.drive.voltage),
        };
        format!(
            "<etact.Design: {}-shaped,{pairs} in {}, {drive}, ambient {} K>",
            p.geometry.shape.name(),
            p.environment.medium.name(),
            p.environment.ambient_temperature
        )
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<PyDesign>()
            .is_ok_and(|o| o.get().design.params == self.design.params)
    }

    /// Pickling (multiprocessing): the parameters as JSON.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (String,))> {
        let from_json = py.get_type::<PyDesign>().getattr("from_json")?;
        Ok((from_json, (self.params_json(),)))
    }
}
