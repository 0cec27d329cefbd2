//! The spec file: what to vary, how to sample, what to compute and what to require.

use std::fmt;
use std::path::{Path, PathBuf};

use serde::de::{MapAccess, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use serde_json::Value;

use crate::error::ExploreError;

/// A sweep or optimisation spec, as read from JSON.
///
/// ```json
/// { "base": "data/paper-table2-v.json",
///   "vary": { "geometry.half_span": { "range": [100e-6, 400e-6], "steps": 31 },
///             "drive.voltage": { "values": [2, 4, 6] } },
///   "sampling": "grid",
///   "outputs": ["steady.beam_mean_rise_K", "rise_time_s", "displacement_m", "blocked_force_N"] }
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spec {
    /// The base design: a parameter file's path (relative to the spec file's directory,
    /// or else to the current directory) or the parameters inline.
    pub base: Base,
    /// `KEY=VALUE` overrides applied to the base before anything is varied.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub set: Vec<String>,
    /// The varied keys, in order (the first varies slowest in a grid), each with its
    /// values or range.
    #[serde(default)]
    pub vary: Vary,
    /// How the designs are drawn: `"grid"` (default), `"lhs"` or `"sobol"`, or an
    /// object `{"method": …, "n": …, "seed": …}`.
    #[serde(default)]
    pub sampling: Sampling,
    /// The outputs to compute, by name (see [`crate::OUTPUT_NAMES`]).
    #[serde(default)]
    pub outputs: Vec<String>,
    /// The pulse train behind `max_frequency_Hz` and the `periodic.*` outputs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pulse: Option<PulseSpec>,
    /// Mechanics behind displacement, force and the periodic outputs: `"linear"`
    /// (default), `"frame"` or `"nonlinear"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mechanics: Option<MechanicsName>,
    /// Frame models: impose the shuttle's own thermal expansion at the beam ends.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub shuttle_expansion: bool,
    /// Requirements on outputs, e.g. `"periodic.stroke_m >= 5e-6"`.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub constraints: Vec<ConstraintSpec>,
    /// Write a `warnings` column with each design's warnings of validity and
    /// plausibility (melting, the laws' valid ranges, a rise too large for constant
    /// properties, the 1-D assumption strained, implausible geometry) from its steady
    /// state (default true). Listing `warnings` among the outputs writes the full
    /// summary's warnings instead (buckling, inertia and load too, at the cost of a
    /// summary per design).
    #[serde(default = "yes", skip_serializing_if = "is_true")]
    pub warnings: bool,
    /// Count a design whose steady peak temperature reaches the melting point of
    /// silicon (1687 K) as feasible (default false: such a design is never feasible).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub allow_melting: bool,
    /// Drop the designs that do not meet the constraints (default: keep them, with
    /// `feasible` false).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub filter: bool,
    /// Flag the Pareto-optimal feasible designs for these objectives.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pareto: Option<Objectives>,
    /// `etact optimize`: the output to maximise or minimise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub objective: Option<ObjectiveSpec>,
    /// `etact optimize`: settings of the optimiser.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub optimizer: Option<OptimizerSpec>,
}

/// The base design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Base {
    /// Path of a parameter file.
    File(PathBuf),
    /// The parameters inline.
    Inline(Value),
}

/// The varied keys in the order of the spec.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Vary(pub Vec<(String, Domain)>);

impl Serialize for Vary {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            m.serialize_entry(k, v)?;
        }
        m.end()
    }
}

impl<'de> Deserialize<'de> for Vary {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Ordered;
        impl<'de> Visitor<'de> for Ordered {
            type Value = Vary;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an object of dotted parameter keys")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Vary, A::Error> {
                let mut v: Vec<(String, Domain)> = Vec::new();
                while let Some((k, d)) = map.next_entry::<String, Domain>()? {
                    if v.iter().any(|(e, _)| *e == k) {
                        return Err(serde::de::Error::custom(format!("`{k}` is varied twice")));
                    }
                    v.push((k, d));
                }
                Ok(Vary(v))
            }
        }
        d.deserialize_map(Ordered)
    }
}

/// The values one key takes: a list, a linear range or a logarithmic range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Explicit values (numbers, or strings for keys such as `environment.medium`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub values: Option<Vec<Value>>,
    /// `[lo, hi]`, equally spaced (grid: `steps` points; random samplings: uniform).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range: Option<[f64; 2]>,
    /// `[lo, hi]`, 0 < lo, equally spaced in log (grid: `steps` points; random
    /// samplings: log-uniform).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub log_range: Option<[f64; 2]>,
    /// Points of a range in a grid (≥ 2; for a whole-number key, every integer of the
    /// range when absent).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steps: Option<usize>,
}

/// The sampling method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Every combination of the values of every key.
    #[default]
    Grid,
    /// Latin hypercube of `n` points.
    #[serde(alias = "latin_hypercube")]
    Lhs,
    /// The first `n` points of the Sobol sequence, digitally shifted by `seed`.
    Sobol,
}

/// How the designs are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Sampling {
    /// The method.
    pub method: Method,
    /// Number of designs (Latin hypercube and Sobol).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub n: Option<usize>,
    /// Seed of the random draws (Latin hypercube; Sobol's digital shift, none without).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
}

impl<'de> Deserialize<'de> for Sampling {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Full {
            method: Method,
            #[serde(default)]
            n: Option<usize>,
            #[serde(default)]
            seed: Option<u64>,
        }
        // Told apart by hand, so that the error says what is wrong (an untagged enum's
        // says only that no variant matched).
        use serde::de::Error as _;
        let v = Value::deserialize(d)?;
        match v {
            Value::String(_) => {
                let method = Method::deserialize(v).map_err(D::Error::custom)?;
                Ok(Sampling {
                    method,
                    n: None,
                    seed: None,
                })
            }
            Value::Object(_) => {
                let f = Full::deserialize(v).map_err(D::Error::custom)?;
                Ok(Sampling {
                    method: f.method,
                    n: f.n,
                    seed: f.seed,
                })
            }
            other => Err(D::Error::custom(format!(
                "expected a method name (\"grid\", \"lhs\", \"sobol\") or an object {{\"method\": …, \"n\": N, \"seed\": S}}, not {other}"
            ))),
        }
    }
}

/// The pulse train of the periodic outputs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PulseSpec {
    /// Duty cycle D in (0, 1); default 0.5.
    #[serde(default = "half")]
    pub duty: f64,
    /// `max_frequency_Hz`: the residual displacement allowed at the end of each
    /// cooling, as a fraction of the stroke, in (0, D).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub residual: Option<f64>,
    /// The operating frequency of the `periodic.*` outputs: a number \[Hz\] or `"max"`
    /// (each design's own `max_frequency_Hz`).
    #[serde(
        default,
        rename = "frequency_Hz",
        skip_serializing_if = "Option::is_none"
    )]
    pub frequency_hz: Option<Frequency>,
}

fn half() -> f64 {
    0.5
}

/// An operating frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Frequency {
    /// A fixed frequency \[Hz\].
    Fixed(f64),
    /// `"max"`: each design at its own maximum operating frequency.
    Named(MaxWord),
}

/// The word `"max"`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MaxWord {
    /// Each design's `max_frequency_Hz`.
    Max,
}

/// Mechanics names.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum MechanicsName {
    /// Closed form, linear.
    Linear,
    /// Linear frame.
    Frame,
    /// Co-rotational frame.
    Nonlinear,
}

/// A requirement on one output: `"NAME >= X"`, `"NAME <= X"`, or an object with
/// `output` and `min` and/or `max`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ConstraintSpec {
    /// `"displacement_m >= 5e-6"`.
    Text(String),
    /// `{"output": "displacement_m", "min": 5e-6}`.
    Bounds {
        /// The output.
        output: String,
        /// Lower bound.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        min: Option<f64>,
        /// Upper bound.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max: Option<f64>,
    },
}

/// Objectives of a Pareto front.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Objectives {
    /// Outputs to maximise.
    #[serde(default)]
    pub maximize: Vec<String>,
    /// Outputs to minimise.
    #[serde(default)]
    pub minimize: Vec<String>,
}

/// The objective of `etact optimize`: exactly one of the two.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveSpec {
    /// Output to maximise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub maximize: Option<String>,
    /// Output to minimise.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub minimize: Option<String>,
}

/// Settings of the optimiser.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimizerSpec {
    /// Points of the global (Sobol) stage; default 64.
    #[serde(default = "default_global")]
    pub global: usize,
    /// Local Nelder–Mead searches started from the best global points; default 4.
    #[serde(default = "default_starts")]
    pub starts: usize,
    /// Iterations of each local search; default 150.
    #[serde(default = "default_iterations")]
    pub iterations: u64,
    /// Seed of the Sobol shift; default 1.
    #[serde(default = "default_seed")]
    pub seed: u64,
}

fn default_global() -> usize {
    64
}
fn default_starts() -> usize {
    4
}
fn default_iterations() -> u64 {
    150
}
fn default_seed() -> u64 {
    1
}

impl Default for OptimizerSpec {
    fn default() -> Self {
        Self {
            global: default_global(),
            starts: default_starts(),
            iterations: default_iterations(),
            seed: default_seed(),
        }
    }
}

impl Spec {
    /// Parses a spec's JSON text.
    pub fn from_json_str(text: &str) -> Result<Self, ExploreError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            ExploreError::Syntax(if path == "." {
                inner.to_string()
            } else {
                format!("at `{path}`: {inner}")
            })
        })
    }

    /// Reads a spec file; a relative `base` path is then looked up beside it first.
    pub fn from_file(path: &Path) -> Result<(Self, PathBuf), ExploreError> {
        // An unreadable spec is the caller's to fix: an input error.
        let text = etact::actuator::read_input(path).map_err(|e| {
            ExploreError::spec(format!("cannot read spec file {}: {e}", path.display()))
        })?;
        let spec = Self::from_json_str(&text)?;
        let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
        Ok((spec, dir))
    }
}

fn yes() -> bool {
    true
}

#[allow(clippy::trivially_copy_pass_by_ref)]
fn is_true(b: &bool) -> bool {
    *b
}
