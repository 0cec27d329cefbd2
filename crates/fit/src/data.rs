//! Measured data: CSV files with named columns in SI units, checked on reading.

use std::path::Path;

use etact::actuator::{FREQUENCY_OUTPUTS, FrequencyDrive, Shown};

use crate::FitError;

/// The outputs a transient can be fitted on: the columns of `etact simulate`.
pub const TRANSIENT_COLUMNS: [&str; 9] = [
    "displacement_m",
    "force_N",
    "beam_mean_rise_K",
    "shuttle_mid_rise_K",
    "max_rise_K",
    "beam_mean_temperature_K",
    "shuttle_mid_temperature_K",
    "max_temperature_K",
    "resistance_ohm",
];

/// The outputs of a quasi-static curve beside [`TRANSIENT_COLUMNS`] (less the time):
/// the Joule power and the other electrical quantity of the drive.
pub const QUASI_STATIC_EXTRA: [&str; 3] = ["power_W", "current_A", "voltage_V"];

/// The columns of a frequency response: |H| in the output's unit per drive unit, and
/// arg H in degrees.
pub const FREQUENCY_COLUMNS: [&str; 2] = ["magnitude", "phase_deg"];

/// Columns that are read past: the phase label of `etact simulate`'s rows.
const IGNORED: [&str; 1] = ["phase"];

/// Prefix of a column of per-row standard uncertainties.
pub const SIGMA_PREFIX: &str = "sigma_";

/// Largest data file read \[bytes\].
const MAX_BYTES: u64 = 64 << 20;

/// What the drive axis of a quasi-static curve is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DriveAxis {
    /// `voltage_V`: each row a voltage drive.
    Voltage,
    /// `current_A`: each row a current drive.
    Current,
}

impl DriveAxis {
    /// The column and the key of the parameter file.
    pub fn column(self) -> &'static str {
        match self {
            Self::Voltage => "voltage_V",
            Self::Current => "current_A",
        }
    }

    /// The key of the parameter file the axis sets.
    pub fn key(self) -> &'static str {
        match self {
            Self::Voltage => "drive.voltage",
            Self::Current => "drive.current",
        }
    }
}

/// The kind of a data set, from its axis column.
#[derive(Debug, Clone, PartialEq)]
pub enum DataKind {
    /// `time_s`: the response to the design's own drive.
    Transient,
    /// `voltage_V` or `current_A`: the steady state at each drive.
    QuasiStatic(DriveAxis),
    /// `frequency_Hz`: the frequency response of `output` (one of
    /// [`FREQUENCY_OUTPUTS`]) under `drive`.
    Frequency {
        /// The output whose response the magnitude and phase are.
        output: String,
        /// Small signal about the design's drive, or pure AC.
        drive: FrequencyDrive,
    },
}

impl DataKind {
    /// The axis column.
    pub fn axis(&self) -> &'static str {
        match self {
            Self::Transient => "time_s",
            Self::QuasiStatic(a) => a.column(),
            Self::Frequency { .. } => "frequency_Hz",
        }
    }

    /// A short description, for reports.
    pub fn describe(&self) -> String {
        match self {
            Self::Transient => "transient under the design's drive".into(),
            Self::QuasiStatic(a) => format!("quasi-static curve against {}", a.column()),
            Self::Frequency { output, drive } => format!(
                "frequency response of {output} ({})",
                match drive {
                    FrequencyDrive::SmallSignal => "small signal",
                    FrequencyDrive::Ac => "pure AC",
                }
            ),
        }
    }

    fn columns(&self) -> Vec<&'static str> {
        match self {
            Self::Transient => TRANSIENT_COLUMNS.to_vec(),
            Self::QuasiStatic(a) => TRANSIENT_COLUMNS
                .iter()
                .chain(&QUASI_STATIC_EXTRA)
                .copied()
                .filter(|c| *c != a.column())
                .collect(),
            Self::Frequency { .. } => FREQUENCY_COLUMNS.to_vec(),
        }
    }
}

/// One measured output: its values and, if given, their standard uncertainties.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The column name (an output name in SI units, e.g. `displacement_m`).
    pub name: String,
    /// One value per row.
    pub values: Vec<f64>,
    /// `sigma_<name>`: one standard uncertainty per row, in the column's unit.
    pub sigma: Option<Vec<f64>>,
}

/// One data set: an axis and the outputs measured along it. Built checked by
/// [`Dataset::new`], [`Dataset::from_csv_str`] or [`Dataset::read`].
#[derive(Debug, Clone, PartialEq)]
pub struct Dataset {
    label: String,
    kind: DataKind,
    axis: Vec<f64>,
    series: Vec<Series>,
}

/// How files are read: what a frequency response's magnitude and phase are of.
#[derive(Debug, Clone, PartialEq)]
pub struct DataOptions {
    /// The output of a frequency response (default `displacement_m`).
    pub frequency_output: String,
    /// Its drive (default small signal).
    pub frequency_drive: FrequencyDrive,
}

impl Default for DataOptions {
    fn default() -> Self {
        Self {
            frequency_output: "displacement_m".into(),
            frequency_drive: FrequencyDrive::SmallSignal,
        }
    }
}

impl Dataset {
    /// A checked data set named `label` (a file name, for messages): the axis must be
    /// finite and, for times and frequencies, strictly increasing (times ≥ 0,
    /// frequencies and drives > 0); every series as long as the axis, finite, with
    /// positive finite uncertainties; at least one series, no name twice.
    pub fn new(
        label: impl Into<String>,
        kind: DataKind,
        axis: Vec<f64>,
        series: Vec<Series>,
    ) -> Result<Self, FitError> {
        let label = label.into();
        let bad = |m: String| FitError::input(format!("{label}: {m}"));
        if let DataKind::Frequency { output, .. } = &kind {
            if !FREQUENCY_OUTPUTS.contains(&output.as_str()) {
                return Err(bad(format!(
                    "the frequency response's output `{output}` is not one of {}",
                    FREQUENCY_OUTPUTS.join(", ")
                )));
            }
        }
        let name = kind.axis();
        if axis.is_empty() {
            return Err(bad("no data rows".into()));
        }
        for (i, &x) in axis.iter().enumerate() {
            let row = i + 1;
            if !x.is_finite() {
                return Err(bad(format!(
                    "{name} in row {row} is {x}, not a finite number"
                )));
            }
            let ok = match kind {
                DataKind::Transient => x >= 0.0,
                _ => x > 0.0,
            };
            if !ok {
                let need = if kind == DataKind::Transient {
                    "≥ 0"
                } else {
                    "> 0"
                };
                return Err(bad(format!(
                    "{name} in row {row} is {}: valid range is {need}",
                    Shown(x)
                )));
            }
        }
        if !matches!(kind, DataKind::QuasiStatic(_)) {
            if let Some(i) = (1..axis.len()).find(|&i| axis[i] <= axis[i - 1]) {
                let what = if axis[i] == axis[i - 1] {
                    "repeats"
                } else {
                    "is below"
                };
                return Err(bad(format!(
                    "{name} must increase strictly: {} in row {} {what} {} in row {}",
                    Shown(axis[i]),
                    i + 1,
                    Shown(axis[i - 1]),
                    i
                )));
            }
        }
        if series.is_empty() {
            return Err(bad(format!(
                "no output to fit against {name}: give one or more of {}",
                kind.columns().join(", ")
            )));
        }
        let valid = kind.columns();
        for (j, s) in series.iter().enumerate() {
            if !valid.contains(&s.name.as_str()) {
                return Err(bad(format!(
                    "unknown column `{}` for a {}: valid are {}, each with an optional {SIGMA_PREFIX}<column>",
                    s.name,
                    kind.describe(),
                    valid.join(", ")
                )));
            }
            if series[..j].iter().any(|o| o.name == s.name) {
                return Err(bad(format!("column `{}` appears twice", s.name)));
            }
            check_values(&s.name, &s.values, axis.len(), false).map_err(&bad)?;
            if let Some(sig) = &s.sigma {
                check_values(&format!("{SIGMA_PREFIX}{}", s.name), sig, axis.len(), true)
                    .map_err(&bad)?;
            }
        }
        Ok(Self {
            label,
            kind,
            axis,
            series,
        })
    }

    /// Reads a CSV text: a header of column names, then rows of numbers (blank lines
    /// and lines starting with `#` are skipped). The axis column decides the kind:
    /// `time_s`, `voltage_V` (or `current_A`), or `frequency_Hz`.
    pub fn from_csv_str(
        label: impl Into<String>,
        text: &str,
        options: &DataOptions,
    ) -> Result<Self, FitError> {
        let label = label.into();
        let bad = |m: String| FitError::input(format!("{label}: {m}"));
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
        let (_, header) = lines.next().ok_or_else(|| bad("empty file".into()))?;
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut cols: Vec<Vec<f64>> = vec![Vec::new(); names.len()];
        for (n, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(bad(format!(
                    "line {} has {} fields, the header {}",
                    n + 1,
                    fields.len(),
                    names.len()
                )));
            }
            for (j, f) in fields.iter().enumerate() {
                if IGNORED.contains(&names[j]) {
                    continue;
                }
                let v: f64 = f.parse().map_err(|_| {
                    bad(format!(
                        "line {} column {}: `{f}` is not a number",
                        n + 1,
                        names[j]
                    ))
                })?;
                if !v.is_finite() {
                    return Err(bad(format!(
                        "line {} column {}: {f} is not a finite number",
                        n + 1,
                        names[j]
                    )));
                }
                cols[j].push(v);
            }
        }
        let find = |c: &str| names.iter().position(|n| *n == c);
        let kind = if find("time_s").is_some() {
            DataKind::Transient
        } else if find("frequency_Hz").is_some() {
            DataKind::Frequency {
                output: options.frequency_output.clone(),
                drive: options.frequency_drive,
            }
        } else if find("voltage_V").is_some() {
            DataKind::QuasiStatic(DriveAxis::Voltage)
        } else if find("current_A").is_some() {
            DataKind::QuasiStatic(DriveAxis::Current)
        } else {
            return Err(bad(format!(
                "no axis column: the header ({}) needs time_s (a transient), voltage_V or current_A (a quasi-static curve) or frequency_Hz (a frequency response)",
                names.join(",")
            )));
        };
        let axis_at = find(kind.axis()).expect("found above");
        let mut series = Vec::new();
        for (j, name) in names.iter().enumerate() {
            if j == axis_at || IGNORED.contains(name) || name.starts_with(SIGMA_PREFIX) {
                continue;
            }
            let sigma = find(&format!("{SIGMA_PREFIX}{name}")).map(|k| cols[k].clone());
            series.push(Series {
                name: (*name).to_string(),
                values: cols[j].clone(),
                sigma,
            });
        }
        for name in names.iter().filter(|n| n.starts_with(SIGMA_PREFIX)) {
            let of = &name[SIGMA_PREFIX.len()..];
            if find(of).is_none() {
                return Err(bad(format!("column `{name}` has no column `{of}`")));
            }
        }
        Self::new(label, kind, cols[axis_at].clone(), series)
    }

    /// Reads a CSV file (see [`Dataset::from_csv_str`]).
    pub fn read(path: &Path, options: &DataOptions) -> Result<Self, FitError> {
        let label = path.display().to_string();
        let size = std::fs::metadata(path)
            .map_err(|e| FitError::input(format!("{label}: {e}")))?
            .len();
        if size > MAX_BYTES {
            return Err(FitError::input(format!(
                "{label}: {size} bytes, more than the {MAX_BYTES} a data file may have"
            )));
        }
        let text =
            std::fs::read_to_string(path).map_err(|e| FitError::input(format!("{label}: {e}")))?;
        Self::from_csv_str(label, &text, options)
    }

    /// The name given (a file name).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The kind.
    pub fn kind(&self) -> &DataKind {
        &self.kind
    }

    /// The axis values.
    pub fn axis(&self) -> &[f64] {
        &self.axis
    }

    /// The measured outputs.
    pub fn series(&self) -> &[Series] {
        &self.series
    }

    /// The number of values fitted.
    pub fn points(&self) -> usize {
        self.axis.len() * self.series.len()
    }
}

/// Root mean square of `v`.
pub(crate) fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

fn check_values(name: &str, v: &[f64], n: usize, positive: bool) -> Result<(), String> {
    if v.len() != n {
        return Err(format!(
            "column `{name}` has {} values, the axis {n}",
            v.len()
        ));
    }
    for (i, &x) in v.iter().enumerate() {
        if !x.is_finite() || (positive && x <= 0.0) {
            let need = if positive {
                "a finite number > 0"
            } else {
                "a finite number"
            };
            return Err(format!(
                "column `{name}` in row {} is {}: it must be {need}",
                i + 1,
                Shown(x)
            ));
        }
    }
    Ok(())
}
