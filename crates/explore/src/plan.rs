//! A spec resolved and checked: the base design, the variables with their values, the
//! designs (by index), the outputs, constraints and objectives.

use std::path::Path;

use etact::{Design, MechanicsChoice, Params, SolverChoice};
use serde_json::Value;

use crate::error::ExploreError;
use crate::eval::{EvalSettings, OperatingFrequency};
use crate::keys::{self, Setter};
use crate::outputs::Output;
use crate::sample::{self, SOBOL_MAX_DIMS};
use crate::spec::{
    Base, ConstraintSpec, Domain, Frequency, MechanicsName, Method, Objectives, Spec,
};

/// Most designs a sweep may have.
pub const MAX_DESIGNS: usize = 1 << 40;

/// The value of one variable in one design.
#[derive(Debug, Clone, PartialEq)]
pub enum VarValue {
    /// A number (a whole number for a count such as `geometry.beam_pairs`).
    Number(f64),
    /// Any other JSON value (e.g. `"air"`), set through the parameter file's path.
    Json(Value),
}

impl VarValue {
    fn to_json(&self, count: bool) -> Value {
        match self {
            Self::Number(v) if count => Value::from(*v as u64),
            Self::Number(v) => Value::from(*v),
            Self::Json(v) => v.clone(),
        }
    }
}

/// What a variable holds, and so the type of its column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarKind {
    /// Numbers.
    Number,
    /// Whole numbers (`geometry.beam_pairs`).
    Count,
    /// Text (enums such as `environment.medium`; other JSON as its text).
    Text,
}

/// The values a variable takes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum VarDomain {
    /// A finite list (explicit values, a grid of a range, or every integer of a range).
    Discrete(Vec<VarValue>),
    /// A continuous range (random samplings, optimisation).
    Continuous { lo: f64, hi: f64, log: bool },
}

/// One varied key.
#[derive(Debug, Clone)]
pub struct Variable {
    /// Dotted key of the parameter file.
    pub key: String,
    /// Its column type.
    pub kind: VarKind,
    pub(crate) setter: Option<Setter>,
    pub(crate) domain: VarDomain,
}

impl Variable {
    /// The value at the unit coordinate u ∈ [0, 1).
    pub(crate) fn at(&self, u: f64) -> VarValue {
        match &self.domain {
            VarDomain::Discrete(list) => {
                let i = ((u * list.len() as f64) as usize).min(list.len() - 1);
                list[i].clone()
            }
            VarDomain::Continuous { lo, hi, log } => VarValue::Number(if *log {
                (lo.ln() + u * (hi.ln() - lo.ln())).exp().clamp(*lo, *hi)
            } else {
                (lo + u * (hi - lo)).clamp(*lo, *hi)
            }),
        }
    }
}

/// A requirement on one output.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// The output's name.
    pub output: String,
    pub(crate) index: usize,
    /// Lower bound.
    pub min: Option<f64>,
    /// Upper bound.
    pub max: Option<f64>,
}

impl Constraint {
    /// The violation of value `v`, relative to the bound (0 when met; infinite for a
    /// missing value).
    pub fn violation(&self, v: f64) -> f64 {
        if v.is_nan() {
            return f64::INFINITY;
        }
        let rel = |excess: f64, bound: f64| (excess / bound.abs().max(f64::MIN_POSITIVE)).max(0.0);
        let lo = self.min.map_or(0.0, |m| rel(m - v, m));
        let hi = self.max.map_or(0.0, |m| rel(v - m, m));
        lo + hi
    }

    /// The margin of value `v`: its distance inside the tighter bound (negative
    /// outside), in the output's unit.
    pub fn margin(&self, v: f64) -> f64 {
        let lo = self.min.map_or(f64::INFINITY, |m| v - m);
        let hi = self.max.map_or(f64::INFINITY, |m| m - v);
        lo.min(hi)
    }

    /// The constraint as text, e.g. `displacement_m >= 5e-6`.
    pub fn text(&self) -> String {
        match (self.min, self.max) {
            (Some(a), Some(b)) => format!("{a:e} <= {} <= {b:e}", self.output),
            (Some(a), None) => format!("{} >= {a:e}", self.output),
            (None, Some(b)) => format!("{} <= {b:e}", self.output),
            (None, None) => self.output.clone(),
        }
    }
}

/// Maximise or minimise.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// Larger is better.
    Maximize,
    /// Smaller is better.
    Minimize,
}

/// What a spec is resolved for: a sweep samples ranges on a grid or at random; an
/// optimisation keeps them continuous.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// `etact sweep`.
    Sweep,
    /// `etact optimize`.
    Optimize,
}

/// How the designs are indexed.
#[derive(Debug, Clone)]
enum Designs {
    /// Mixed radix over the variables' lists, the first variable slowest.
    Grid(Vec<usize>),
    /// Latin hypercube points of the unit cube, flat (point-major).
    Lhs(Vec<f64>),
    /// Sobol points, each computed from its index.
    Sobol(crate::sample::Sobol),
    /// None (an optimisation draws its own points).
    None,
}

/// A checked spec, ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    pub(crate) base: Params,
    base_tree: Value,
    pub(crate) vars: Vec<Variable>,
    designs: Designs,
    count: usize,
    pub(crate) outputs: Vec<(String, Output)>,
    pub(crate) constraints: Vec<Constraint>,
    pub(crate) pareto: Vec<(usize, Sense)>,
    pub(crate) objective: Option<(usize, Sense)>,
    pub(crate) filter: bool,
    /// Whether a design at or past the melting point is infeasible (the spec's
    /// `allow_melting` false).
    pub(crate) melting_check: bool,
    /// How each design is evaluated.
    pub settings: EvalSettings,
    pub(crate) optimizer: crate::spec::OptimizerSpec,
    hash: String,
}

/// Shortest decimal within 15 significant digits of x: grid values print as typed
/// (`1.1e-4`, not `1.1000000000000001e-4`).
fn tidy(x: f64) -> f64 {
    format!("{x:.14e}").parse().unwrap_or(x)
}

pub(crate) fn fnv(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl Plan {
    /// Resolves a spec read from `dir` (where a relative base path is looked up first),
    /// with the thermal solver `solver` (default: the closed form).
    pub fn new(
        spec: &Spec,
        dir: &Path,
        purpose: Purpose,
        solver: Option<etact::SolverSettings>,
    ) -> Result<Self, ExploreError> {
        let base_text = match &spec.base {
            Base::File(p) => {
                let beside = dir.join(p);
                let path = if p.is_relative() && beside.exists() {
                    beside
                } else {
                    p.clone()
                };
                etact::actuator::read_input(&path).map_err(|e| {
                    ExploreError::spec(format!("cannot read base design {}: {e}", path.display()))
                })?
            }
            Base::Inline(v) => v.to_string(),
        };
        let sets: Vec<&str> = spec.set.iter().map(String::as_str).collect();
        let base = Params::from_json_str_with(&base_text, &sets)?;
        let base_tree = serde_json::to_value(&base).expect("parameters serialise");

        let mut vars = Vec::new();
        for (key, domain) in &spec.vary.0 {
            vars.push(variable(
                key,
                domain,
                &base_tree,
                spec.sampling.method,
                purpose,
            )?);
        }
        check_drive_and_laws(&base, &vars, solver.as_ref())?;
        let (designs, count) = match purpose {
            Purpose::Optimize => (Designs::None, 0),
            Purpose::Sweep => designs(spec, &vars)?,
        };

        let mut outputs: Vec<(String, Output)> = Vec::new();
        // Names outside the list are looked up in the JSON of the base design's summary:
        // every key `etact summary --json` prints is an output.
        let base_summary = std::cell::OnceCell::new();
        let summary_key = |name: &str| -> Option<bool> {
            let json = base_summary.get_or_init(|| {
                let settings = EvalSettings {
                    mechanics: mechanics_of(spec),
                    ..EvalSettings::default()
                };
                Design::new(&base)
                    .ok()
                    .and_then(|d| crate::summary(&d, &settings).ok())
                    .and_then(|s| serde_json::to_value(s).ok())
            });
            let v = crate::outputs::lookup(json.as_ref()?, name)?;
            (v.is_number() || v.is_string() || v.is_boolean()).then(|| v.is_string())
        };
        let add =
            |outputs: &mut Vec<(String, Output)>, name: &str| -> Result<usize, ExploreError> {
                if let Some(i) = outputs.iter().position(|(n, _)| n == name) {
                    return Ok(i);
                }
                let o = match Output::parse(name) {
                    Ok(o) => o,
                    Err(e) => match summary_key(name) {
                        Some(text) => Output::Key {
                            name: name.into(),
                            text,
                        },
                        None => return Err(e),
                    },
                };
                outputs.push((name.to_string(), o));
                Ok(outputs.len() - 1)
            };
        for name in &spec.outputs {
            if spec.outputs.iter().filter(|n| *n == name).count() > 1 {
                return Err(ExploreError::spec(format!(
                    "output `{name}` is listed twice"
                )));
            }
            add(&mut outputs, name)?;
        }
        let mut constraints = Vec::new();
        for c in &spec.constraints {
            let (output, min, max) = parse_constraint(c)?;
            let index = add(&mut outputs, &output)?;
            if outputs[index].1.is_text() {
                return Err(ExploreError::spec(format!(
                    "constraint on `{output}`: it is text, not a number"
                )));
            }
            constraints.push(Constraint {
                output,
                index,
                min,
                max,
            });
        }
        let mut pareto = Vec::new();
        if let Some(Objectives { maximize, minimize }) = &spec.pareto {
            for (names, sense) in [(maximize, Sense::Maximize), (minimize, Sense::Minimize)] {
                for n in names {
                    pareto.push((add(&mut outputs, n)?, sense));
                }
            }
            if pareto.len() < 2 {
                return Err(ExploreError::spec(
                    "pareto needs at least two objectives (maximize and/or minimize)",
                ));
            }
        }
        let objective = match (&spec.objective, purpose) {
            (Some(o), _) => Some(match (&o.maximize, &o.minimize) {
                (Some(n), None) => (add(&mut outputs, n)?, Sense::Maximize),
                (None, Some(n)) => (add(&mut outputs, n)?, Sense::Minimize),
                _ => {
                    return Err(ExploreError::spec(
                        "objective: give exactly one of `maximize` and `minimize`",
                    ));
                }
            }),
            (None, Purpose::Optimize) => {
                return Err(ExploreError::spec(
                    "etact optimize needs an `objective`, e.g. {\"maximize\": \"max_frequency_Hz\"}",
                ));
            }
            (None, Purpose::Sweep) => None,
        };
        if outputs.is_empty() {
            return Err(ExploreError::spec(
                "no outputs: list some in `outputs`, e.g. [\"displacement_m\"]",
            ));
        }
        if let Some((i, _)) = pareto
            .iter()
            .chain(&objective)
            .find(|(i, _)| outputs[*i].1.is_text())
        {
            return Err(ExploreError::spec(format!(
                "objective `{}` is text, not a number",
                outputs[*i].0
            )));
        }

        // The default `warnings` column: validity and plausibility from the steady
        // state, unless the spec lists the summary's `warnings` or turns it off.
        if spec.warnings && !outputs.iter().any(|(n, _)| n == "warnings") {
            outputs.push(("warnings".to_string(), Output::SteadyWarnings));
        }
        let settings = settings(spec, solver, &outputs)?;
        let optimizer = spec.optimizer.unwrap_or_default();
        if optimizer.global > MAX_GLOBAL {
            return Err(ExploreError::spec(format!(
                "optimizer.global = {}: at most {MAX_GLOBAL} points (each is held with its score); a finer search is a sweep",
                optimizer.global
            )));
        }
        let mut plan = Self {
            base,
            base_tree,
            vars,
            designs,
            count,
            outputs,
            constraints,
            pareto,
            objective,
            filter: spec.filter,
            melting_check: !spec.allow_melting,
            settings,
            optimizer,
            hash: String::new(),
        };
        plan.hash = plan.compute_hash(spec);
        Ok(plan)
    }

    fn compute_hash(&self, spec: &Spec) -> String {
        let mut resolved = spec.clone();
        resolved.base = Base::Inline(self.base_tree.clone());
        resolved.set.clear();
        let text = format!(
            "etact-explore {}\n{}\n{:?}",
            env!("CARGO_PKG_VERSION"),
            serde_json::to_string(&resolved).expect("spec serialises"),
            self.settings
        );
        format!("{:016x}", fnv(text.as_bytes()))
    }

    /// Hash of everything that decides the rows (the resolved spec, the settings, the
    /// version): parts of one sweep carry the same.
    pub fn hash(&self) -> &str {
        &self.hash
    }

    /// Number of designs of the sweep.
    pub fn design_count(&self) -> usize {
        self.count
    }

    /// The varied keys.
    pub fn variables(&self) -> &[Variable] {
        &self.vars
    }

    /// The output names, in column order (the spec's, then those only constraints or
    /// objectives name).
    pub fn output_names(&self) -> Vec<&str> {
        self.outputs.iter().map(|(n, _)| n.as_str()).collect()
    }

    /// The constraints.
    pub fn constraints(&self) -> &[Constraint] {
        &self.constraints
    }

    /// Whether `drive.voltage` (or `drive.current`) is varied while an output that does
    /// not depend on it in the linear model (`max_frequency_Hz`, `rise_time_s`, time
    /// constants) is computed with linear mechanics and constant properties (the finite
    /// volumes following temperature-dependent laws are not linear in the rise).
    pub fn voltage_note(&self) -> Option<String> {
        let varies = |k: &str| self.vars.iter().any(|v| v.key == k);
        let note = if varies("drive.voltage") {
            LINEAR_VOLTAGE_NOTE
        } else if varies("drive.current") {
            LINEAR_CURRENT_NOTE
        } else {
            return None;
        };
        let frequency = self.outputs.iter().any(|(_, o)| {
            matches!(o, Output::MaxFrequency | Output::RiseTime) || o.needs_frequency()
        });
        let laws_followed = self.settings.solver.solver == SolverChoice::Fv
            && (self.base.material.temperature_dependence.is_some()
                || self
                    .vars
                    .iter()
                    .any(|v| v.key.starts_with(keys::LAW_PREFIX)));
        (frequency && self.settings.mechanics != MechanicsChoice::Nonlinear && !laws_followed)
            .then(|| note.to_string())
    }

    /// The values of the variables in design `index`.
    pub fn values(&self, index: usize) -> Vec<VarValue> {
        match &self.designs {
            Designs::Grid(radices) => {
                let mut rest = index;
                let mut idx = vec![0; radices.len()];
                for j in (0..radices.len()).rev() {
                    idx[j] = rest % radices[j];
                    rest /= radices[j];
                }
                self.vars
                    .iter()
                    .zip(idx)
                    .map(|(v, i)| match &v.domain {
                        VarDomain::Discrete(list) => list[i].clone(),
                        VarDomain::Continuous { .. } => unreachable!("grids are discrete"),
                    })
                    .collect()
            }
            Designs::Lhs(points) => {
                let k = self.vars.len();
                self.vars
                    .iter()
                    .zip(&points[index * k..(index + 1) * k])
                    .map(|(v, &u)| v.at(u))
                    .collect()
            }
            Designs::Sobol(s) => self
                .vars
                .iter()
                .zip(s.point(index))
                .map(|(v, u)| v.at(u))
                .collect(),
            Designs::None => Vec::new(),
        }
    }

    /// The parameters of a design with these variable values.
    pub fn params(&self, values: &[VarValue]) -> Result<Params, String> {
        if self.vars.iter().any(|v| v.setter.is_none()) {
            let mut tree = self.base_tree.clone();
            for (v, x) in self.vars.iter().zip(values) {
                let count = v.setter.is_some_and(Setter::is_count);
                keys::set_json(&mut tree, &v.key, &x.to_json(count))?;
            }
            return Params::from_value(tree).map_err(|e| e.to_string());
        }
        let mut p = self.base.clone();
        for (v, x) in self.vars.iter().zip(values) {
            let (Some(s), VarValue::Number(n)) = (v.setter, x) else {
                unreachable!("typed keys hold numbers");
            };
            s.set(&mut p, *n).map_err(|e| format!("{}: {e}", v.key))?;
        }
        Ok(p)
    }

    /// The design of these variable values (validated).
    pub fn design(&self, values: &[VarValue]) -> Result<Design, String> {
        let p = self.params(values)?;
        Design::new(&p).map_err(|e| e.to_string())
    }
}

/// What the commands say about a current swept in the linear model.
pub const LINEAR_CURRENT_NOTE: &str = "in the linear model the current scales the whole thermal response (rises ∝ I²), so the maximum operating frequency, the rise time and the time constants do not depend on drive.current: varying it moves only the stroke, the force and the temperatures";

/// What the docs and the commands say about voltage in the linear model.
pub const LINEAR_VOLTAGE_NOTE: &str = "in the linear model the voltage scales the whole thermal response (rises ∝ U²), so the maximum operating frequency, the rise time and the time constants do not depend on drive.voltage: varying it moves only the stroke, the force and the temperatures";

/// Most points of the optimiser's global stage.
pub const MAX_GLOBAL: usize = 1_000_000;

/// Most points of one key's range in a grid.
pub const MAX_STEPS: usize = 10_000_000;

/// Most whole numbers a count range takes without `steps`.
const MAX_WHOLE_VALUES: u64 = 100_000;

fn variable(
    key: &str,
    d: &Domain,
    base: &Value,
    method: Method,
    purpose: Purpose,
) -> Result<Variable, ExploreError> {
    let err = |m: String| ExploreError::spec(format!("vary `{key}`: {m}"));
    let shape = base
        .pointer("/geometry/shape")
        .and_then(Value::as_str)
        .unwrap_or("V");
    keys::shape_has(key, shape).map_err(err)?;
    let setter = keys::setter(key);
    let given = [d.values.is_some(), d.range.is_some(), d.log_range.is_some()];
    if given.iter().filter(|&&g| g).count() != 1 {
        return Err(err(
            "give exactly one of `values`, `range` and `log_range`".into()
        ));
    }
    let count = setter.is_some_and(Setter::is_count);
    if let Some(steps) = d.steps {
        if steps > MAX_STEPS {
            return Err(err(format!(
                "steps = {steps}: at most {MAX_STEPS} points a key (each is held in memory); for more designs sample the ranges (\"sampling\": {{\"method\": \"sobol\", \"n\": N}})"
            )));
        }
    }
    if let Some(values) = &d.values {
        if values.is_empty() {
            return Err(err("empty `values`".into()));
        }
        let numbers: Option<Vec<f64>> = values.iter().map(Value::as_f64).collect();
        let list = match (setter, numbers) {
            (Some(s), Some(nums)) => {
                if s.is_count() {
                    if let Some(x) = nums.iter().find(|x| x.fract() != 0.0 || **x < 0.0) {
                        return Err(err(format!("takes whole numbers, not {x}")));
                    }
                }
                nums.into_iter().map(VarValue::Number).collect()
            }
            (Some(_), None) => return Err(err("takes numbers".into())),
            (None, _) => {
                check_json_key(key, base, &values[0])?;
                values.iter().cloned().map(VarValue::Json).collect()
            }
        };
        let kind = match setter {
            Some(s) if s.is_count() => VarKind::Count,
            Some(_) => VarKind::Number,
            None => VarKind::Text,
        };
        return Ok(Variable {
            key: key.to_string(),
            kind,
            setter,
            domain: VarDomain::Discrete(list),
        });
    }
    let log = d.log_range.is_some();
    let [lo, hi] = d.range.or(d.log_range).expect("one of them is given");
    let Some(setter) = setter else {
        check_json_key(key, base, &Value::from(lo))?;
        return Err(err(
            "a range needs a numeric key (give `values` instead)".into()
        ));
    };
    if !(lo.is_finite() && hi.is_finite() && lo < hi) {
        return Err(err(format!(
            "empty range [{lo:e}, {hi:e}]: it needs finite lo < hi"
        )));
    }
    if log && lo <= 0.0 {
        return Err(err(format!("log_range needs 0 < lo, not {lo:e}")));
    }
    let kind = if count {
        VarKind::Count
    } else {
        VarKind::Number
    };
    let discrete = count || (purpose == Purpose::Sweep && method == Method::Grid);
    if !discrete {
        return Ok(Variable {
            key: key.to_string(),
            kind,
            setter: Some(setter),
            domain: VarDomain::Continuous { lo, hi, log },
        });
    }
    let list: Vec<f64> = if count {
        if lo.fract() != 0.0 || hi.fract() != 0.0 || lo < 0.0 {
            return Err(err(format!(
                "takes whole numbers: range [{lo}, {hi}] must have whole ends ≥ 0"
            )));
        }
        let n_all = (hi - lo) as u64 + 1;
        match d.steps {
            Some(s) if (s as u64) < n_all => {
                if s < 2 {
                    return Err(err(format!("steps = {s}: it needs at least 2")));
                }
                // Evenly spaced on the scale the spec names (log_range: geometric), then
                // rounded: steps distinct whole numbers or an error.
                let mut picked: Vec<f64> = (0..s)
                    .map(|i| {
                        let t = i as f64 / (s - 1) as f64;
                        if log {
                            (lo.ln() + (hi.ln() - lo.ln()) * t).exp().round()
                        } else {
                            (lo + (hi - lo) * t).round()
                        }
                    })
                    .collect();
                picked.dedup();
                if picked.len() < s {
                    return Err(err(format!(
                        "steps = {s}: only {} distinct whole numbers on a {} scale in [{lo}, {hi}] (give at most that many steps)",
                        picked.len(),
                        if log { "log" } else { "linear" }
                    )));
                }
                picked
            }
            Some(s) if s as u64 > n_all => {
                return Err(err(format!(
                    "steps = {s}: [{lo}, {hi}] holds only {n_all} whole numbers (give at most {n_all} steps, or none for all of them)"
                )));
            }
            _ => {
                if n_all > MAX_WHOLE_VALUES {
                    return Err(err(format!(
                        "[{lo}, {hi}] holds {n_all} whole numbers: give `steps` (at most {MAX_WHOLE_VALUES} without it)"
                    )));
                }
                (lo as u64..=hi as u64).map(|k| k as f64).collect()
            }
        }
    } else {
        let steps = match d.steps {
            Some(s) if s >= 2 => s,
            Some(s) => return Err(err(format!("steps = {s}: a range needs at least 2"))),
            None => return Err(err("a grid needs `steps` for a range".into())),
        };
        (0..steps)
            .map(|i| {
                let t = i as f64 / (steps - 1) as f64;
                let x = if log {
                    (lo.ln() + t * (hi.ln() - lo.ln())).exp()
                } else {
                    lo + t * (hi - lo)
                };
                if i == 0 {
                    lo
                } else if i == steps - 1 {
                    hi
                } else {
                    tidy(x)
                }
            })
            .collect()
    };
    Ok(Variable {
        key: key.to_string(),
        kind,
        setter: Some(setter),
        domain: VarDomain::Discrete(list.into_iter().map(VarValue::Number).collect()),
    })
}

/// Refuses a plan that varies both the voltage and the current, and one whose laws the
/// chosen solver would not follow: the closed form assumes constant properties.
fn check_drive_and_laws(
    base: &Params,
    vars: &[Variable],
    solver: Option<&etact::SolverSettings>,
) -> Result<(), ExploreError> {
    let varies = |k: &str| vars.iter().any(|v| v.key == k);
    if varies("drive.voltage") && varies("drive.current") {
        return Err(ExploreError::spec(
            "vary `drive.current`: the drive is either a voltage [V] or a current [A], so a plan varies drive.voltage or drive.current, not both",
        ));
    }
    let analytic = solver.is_none_or(|s| s.solver == etact::SolverChoice::Analytic);
    if !analytic {
        return Ok(());
    }
    let constant = solver.is_some_and(|s| s.constant_properties);
    if let Some(v) = vars.iter().find(|v| v.key.starts_with(keys::LAW_PREFIX)) {
        let why = if constant {
            "with --constant-properties the closed form ignores material.temperature_dependence, so every design would give the same numbers: sweep the laws with --solver fv"
        } else {
            "the closed form assumes constant properties: sweep the laws with --solver fv (the finite volumes follow them)"
        };
        return Err(ExploreError::spec(format!("vary `{}`: {why}", v.key)));
    }
    if base.material.temperature_dependence.is_some() && !constant {
        return Err(ExploreError::spec(
            "material.temperature_dependence: the base design has temperature-dependent laws, but the closed form assumes constant properties: use --solver fv (the finite volumes follow the laws), or --constant-properties to evaluate the closed form at the ambient values",
        ));
    }
    Ok(())
}

/// Checks that a key without a typed setter names a field of the parameter file.
fn check_json_key(key: &str, base: &Value, sample: &Value) -> Result<(), ExploreError> {
    let unknown = |why: String| ExploreError::spec(format!("unknown key `{key}`: {why}"));
    let mut tree = base.clone();
    keys::set_json(&mut tree, key, sample).map_err(unknown)?;
    match Params::from_value(tree) {
        Err(etact::ParamError::Schema { message, .. }) if message.contains("unknown field") => {
            Err(unknown(message))
        }
        _ => Ok(()),
    }
}

fn designs(spec: &Spec, vars: &[Variable]) -> Result<(Designs, usize), ExploreError> {
    let s = &spec.sampling;
    match s.method {
        Method::Grid => {
            if s.n.is_some() || s.seed.is_some() {
                return Err(ExploreError::spec(
                    "sampling: a grid takes no `n` or `seed` (its size is the product of the steps)",
                ));
            }
            let radices: Vec<usize> = vars
                .iter()
                .map(|v| match &v.domain {
                    VarDomain::Discrete(l) => l.len(),
                    VarDomain::Continuous { .. } => unreachable!("grids are discrete"),
                })
                .collect();
            let count = radices
                .iter()
                .try_fold(1usize, |a, &r| {
                    a.checked_mul(r).filter(|&c| c <= MAX_DESIGNS)
                })
                .ok_or_else(|| {
                    ExploreError::spec(format!("the grid has more than {MAX_DESIGNS} designs"))
                })?;
            Ok((Designs::Grid(radices), count))
        }
        Method::Lhs | Method::Sobol => {
            let n = match s.n {
                Some(n) if (1..=100_000_000).contains(&n) => n,
                Some(n) => {
                    return Err(ExploreError::spec(format!(
                        "sampling: n = {n} must be in [1, 1e8]"
                    )));
                }
                None => {
                    return Err(ExploreError::spec(
                        "sampling: give `n`, the number of designs",
                    ));
                }
            };
            if vars.is_empty() {
                return Err(ExploreError::spec("sampling: nothing is varied"));
            }
            let points = if s.method == Method::Lhs {
                Designs::Lhs(sample::latin_hypercube(n, vars.len(), s.seed.unwrap_or(0)))
            } else {
                if vars.len() > SOBOL_MAX_DIMS {
                    return Err(ExploreError::spec(format!(
                        "sampling: Sobol takes at most {SOBOL_MAX_DIMS} varied keys"
                    )));
                }
                Designs::Sobol(sample::Sobol::new(vars.len(), s.seed))
            };
            Ok((points, n))
        }
    }
}

fn parse_constraint(
    c: &ConstraintSpec,
) -> Result<(String, Option<f64>, Option<f64>), ExploreError> {
    match c {
        ConstraintSpec::Bounds { output, min, max } => {
            if min.is_none() && max.is_none() {
                return Err(ExploreError::spec(format!(
                    "constraint on `{output}`: give `min` and/or `max`"
                )));
            }
            if let (Some(a), Some(b)) = (min, max) {
                if a > b {
                    return Err(ExploreError::spec(format!(
                        "constraint on `{output}`: min {a:e} > max {b:e}"
                    )));
                }
            }
            Ok((output.clone(), *min, *max))
        }
        ConstraintSpec::Text(t) => {
            let t = t.replace('≥', ">=").replace('≤', "<=");
            let (mut name, mut op, mut rhs) = if let Some((a, b)) = t.split_once(">=") {
                (a, ">=", b)
            } else if let Some((a, b)) = t.split_once("<=") {
                (a, "<=", b)
            } else {
                return Err(ExploreError::spec(format!(
                    "constraint `{t}`: write `OUTPUT >= NUMBER` or `OUTPUT <= NUMBER`"
                )));
            };
            // `NUMBER <= OUTPUT` reads as `OUTPUT >= NUMBER`.
            if name.trim().parse::<f64>().is_ok() && rhs.trim().parse::<f64>().is_err() {
                std::mem::swap(&mut name, &mut rhs);
                op = if op == ">=" { "<=" } else { ">=" };
            }
            let bound: f64 = rhs.trim().parse().map_err(|_| {
                ExploreError::spec(format!(
                    "constraint `{t}`: `{}` is not a number",
                    rhs.trim()
                ))
            })?;
            if !bound.is_finite() {
                return Err(ExploreError::spec(format!(
                    "constraint `{t}`: the bound must be finite"
                )));
            }
            let name = name.trim().to_string();
            Ok(if op == ">=" {
                (name, Some(bound), None)
            } else {
                (name, None, Some(bound))
            })
        }
    }
}

fn mechanics_of(spec: &Spec) -> MechanicsChoice {
    match spec.mechanics {
        None | Some(MechanicsName::Linear) => MechanicsChoice::Linear,
        Some(MechanicsName::Frame) => MechanicsChoice::Frame,
        Some(MechanicsName::Nonlinear) => MechanicsChoice::Nonlinear,
    }
}

fn settings(
    spec: &Spec,
    solver: Option<etact::SolverSettings>,
    outputs: &[(String, Output)],
) -> Result<EvalSettings, ExploreError> {
    let mut s = EvalSettings {
        solver: solver.unwrap_or_else(|| etact::SolverSettings::of(SolverChoice::Analytic)),
        mechanics: mechanics_of(spec),
        ..EvalSettings::default()
    };
    if spec.shuttle_expansion && s.mechanics == MechanicsChoice::Linear {
        return Err(ExploreError::spec(
            "shuttle_expansion needs \"mechanics\": \"frame\" or \"nonlinear\"",
        ));
    }
    s.frame.shuttle_expansion = spec.shuttle_expansion;
    if let Some(p) = spec.pulse {
        if !(p.duty > 0.0 && p.duty < 1.0) {
            return Err(ExploreError::spec(format!(
                "pulse.duty = {} must be in (0, 1)",
                p.duty
            )));
        }
        s.duty = p.duty;
        if let Some(r) = p.residual {
            if !(r > 0.0 && r < p.duty) {
                return Err(ExploreError::spec(format!(
                    "pulse.residual = {r} must be in (0, duty = {})",
                    p.duty
                )));
            }
        }
        s.residual = p.residual;
        s.frequency = match p.frequency_hz {
            None => None,
            Some(Frequency::Named(_)) => Some(OperatingFrequency::Max),
            Some(Frequency::Fixed(f)) if f.is_finite() && f > 0.0 => {
                Some(OperatingFrequency::Fixed(f))
            }
            Some(Frequency::Fixed(f)) => {
                return Err(ExploreError::spec(format!(
                    "pulse.frequency_Hz = {f} must be a number > 0 or \"max\""
                )));
            }
        };
    }
    let needs_residual = outputs.iter().any(|(_, o)| o.needs_residual())
        || (s.frequency == Some(OperatingFrequency::Max)
            && outputs.iter().any(|(_, o)| o.needs_frequency()));
    if needs_residual && s.residual.is_none() {
        return Err(ExploreError::spec(
            "max_frequency_Hz needs the residual: \"pulse\": {\"residual\": 0.05, \"duty\": 0.5}",
        ));
    }
    if let Some((name, _)) = outputs.iter().find(|(_, o)| o.needs_frequency()) {
        if s.frequency.is_none() {
            return Err(ExploreError::spec(format!(
                "output `{name}` needs the operating frequency: \"pulse\": {{\"frequency_Hz\": 300}} or {{\"frequency_Hz\": \"max\", \"residual\": 0.05}}"
            )));
        }
    }
    Ok(s)
}
