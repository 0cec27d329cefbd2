//! The model's predictions of the data, at given values of the free keys.

use etact::actuator::{ModelError, Shown, Temperatures, ThermalModel, TrajectoryRow};
use etact::{
    Design, FrameOptions, MechanicsChoice, MechanicsModel, Params, SolverSettings,
    frequency_response, run_with_mechanics,
};
use etact_explore::NumberKey;

use crate::FitError;
use crate::data::{DataKind, Dataset, DriveAxis};

/// How a free key is scaled for the search and its interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Scale {
    /// Searched in ln of the value (both bounds > 0): relative steps, positive values.
    Log,
    /// Searched in the value itself (a bound ≤ 0).
    Linear,
}

/// One free key: its bounds, its scale and its start.
#[derive(Debug, Clone)]
pub struct Free {
    /// The dotted key of the parameter file.
    pub key: String,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// The search scale.
    pub scale: Scale,
    /// The base design's value (or, if it has none, the middle of the bounds).
    pub start: f64,
    pub(crate) setter: NumberKey,
}

impl Free {
    /// The key `key` of designs like `base`, within `bounds` (by default a decade either
    /// side of the base's value, which must then be non-zero).
    pub fn new(key: &str, bounds: Option<(f64, f64)>, base: &Params) -> Result<Self, FitError> {
        let bad = |m: String| FitError::input(format!("free key `{key}`: {m}"));
        let setter = NumberKey::new(key, base).map_err(FitError::input)?;
        let value = setter.get(base).or_else(|| law_value(key, base));
        let (lo, hi) = match (bounds, value) {
            (Some(b), _) => b,
            (None, Some(v)) if v != 0.0 && v.is_finite() => {
                let (a, b) = (v / 10.0, v * 10.0);
                (a.min(b), a.max(b))
            }
            (None, v) => {
                return Err(bad(format!(
                    "the base design's value is {}, which sets no default bounds: give the bounds, lo < hi",
                    v.map_or("absent".into(), |v| Shown(v).to_string())
                )));
            }
        };
        if !(lo.is_finite() && hi.is_finite() && lo < hi) {
            return Err(bad(format!(
                "bounds {}:{} are not finite numbers LO < HI",
                Shown(lo),
                Shown(hi)
            )));
        }
        let start = match value {
            Some(v) if (lo..=hi).contains(&v) => v,
            _ => 0.5 * (lo + hi),
        };
        let scale = if lo > 0.0 { Scale::Log } else { Scale::Linear };
        Ok(Self {
            key: key.to_string(),
            lo,
            hi,
            scale,
            start,
            setter,
        })
    }

    /// The search coordinate of a value: ln v or v, over the bounds' span, in [0, 1].
    pub(crate) fn unit_of(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Log => (v / self.lo).ln() / (self.hi / self.lo).ln(),
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
        }
    }

    /// The value at a coordinate in [0, 1].
    pub(crate) fn value_at(&self, s: f64) -> f64 {
        match self.scale {
            Scale::Log => self.lo * (self.hi / self.lo).powf(s),
            Scale::Linear => self.lo + s * (self.hi - self.lo),
        }
    }
}

/// The value a law's preset gives a law key the file leaves out.
fn law_value(key: &str, base: &Params) -> Option<f64> {
    let name = key.strip_prefix("material.temperature_dependence.")?;
    let laws = serde_json::to_value(base.laws()?).ok()?;
    laws.get(name)?.as_f64()
}

/// What the model is: the base design, its solver and mechanics.
#[derive(Debug, Clone)]
pub struct ModelSpec {
    /// The design the free keys are set on.
    pub base: Params,
    /// The thermal solver.
    pub solver: SolverSettings,
    /// The mechanics of the displacement and force. A frequency response takes the
    /// closed form quasi-statically (linear) or the frame with its mass and damping
    /// (frame); the co-rotational frame has no small-signal response.
    pub mechanics: MechanicsChoice,
    /// Options of the frame mechanics.
    pub frame: FrameOptions,
}

impl ModelSpec {
    /// The closed form and its mechanics on `base`.
    pub fn new(base: Params, solver: SolverSettings) -> Self {
        Self {
            base,
            solver,
            mechanics: MechanicsChoice::Linear,
            frame: FrameOptions::default(),
        }
    }

    /// The parameters with `values` of `free` set.
    pub fn params_at(&self, free: &[Free], values: &[f64]) -> Result<Params, FitError> {
        let mut p = self.base.clone();
        for (f, &v) in free.iter().zip(values) {
            f.setter
                .set(&mut p, v)
                .map_err(|m| FitError::input(format!("{}: {m}", f.key)))?;
        }
        Ok(p)
    }

    /// The model's value of every series of every data set, at `values` of `free`.
    pub fn predict(
        &self,
        free: &[Free],
        values: &[f64],
        data: &[Dataset],
    ) -> Result<Vec<Vec<Vec<f64>>>, FitError> {
        let params = self.params_at(free, values)?;
        data.iter().map(|d| self.predict_one(&params, d)).collect()
    }

    fn predict_one(&self, params: &Params, d: &Dataset) -> Result<Vec<Vec<f64>>, FitError> {
        let at = |e: String| FitError::computation(format!("{}: {e}", d.label()));
        match d.kind() {
            DataKind::Transient => {
                let (model, mech) = self.models(params)?;
                let ambient = params.environment.ambient_temperature;
                let mut rows = Vec::with_capacity(d.axis().len());
                run_with_mechanics(
                    model.as_ref(),
                    mech.as_ref(),
                    &params.drive.schedule(),
                    d.axis(),
                    &mut |s, r| {
                        rows.push(TrajectoryRow::new(&s.sample, &r, ambient));
                        Ok(())
                    },
                )
                .map_err(|e| at(e.to_string()))?;
                Ok(d.series()
                    .iter()
                    .map(|s| rows.iter().map(|r| row_value(r, &s.name)).collect())
                    .collect())
            }
            DataKind::QuasiStatic(axis) => {
                let mut out = vec![Vec::with_capacity(d.axis().len()); d.series().len()];
                for &u in d.axis() {
                    let row = self.steady_at(params, *axis, u).map_err(|e| match e {
                        FitError::Computation(m) => {
                            at(format!("at {} = {}: {m}", axis.column(), Shown(u)))
                        }
                        e => e,
                    })?;
                    for (o, s) in out.iter_mut().zip(d.series()) {
                        o.push(steady_value(&row, &s.name));
                    }
                }
                Ok(out)
            }
            DataKind::Frequency { output, drive } => {
                let model = self.thermal(params)?;
                let frame = match self.mechanics {
                    MechanicsChoice::Linear => None,
                    MechanicsChoice::Frame => Some(&self.frame),
                    MechanicsChoice::Nonlinear => {
                        return Err(FitError::input(format!(
                            "{}: the nonlinear (co-rotational) mechanics has no small-signal response; a frequency response is fitted with the linear or the frame mechanics",
                            d.label()
                        )));
                    }
                };
                let (resp, _) = frequency_response(model.as_ref(), frame, d.axis(), *drive)
                    .map_err(|e| at(e.to_string()))?;
                let o = &resp
                    .outputs
                    .iter()
                    .find(|(n, _)| n == output)
                    .expect("checked output name")
                    .1;
                Ok(d.series()
                    .iter()
                    .map(|s| match s.name.as_str() {
                        "magnitude" => o.magnitude.clone(),
                        _ => o.phase_deg.clone(),
                    })
                    .collect())
            }
        }
    }

    /// The thermal model of the design of `p`.
    fn thermal(&self, p: &Params) -> Result<Box<dyn ThermalModel>, FitError> {
        let design = Design::new(p)
            .map_err(|e| FitError::computation(format!("the design is invalid: {e}")))?;
        self.solver.model(&design).map_err(model_error)
    }

    /// The thermal model and the mechanics of the design of `p`.
    fn models(&self, p: &Params) -> Result<Models, FitError> {
        let model = self.thermal(p)?;
        let mech = self
            .mechanics
            .model(model.design(), &self.frame)
            .map_err(|e| FitError::computation(e.to_string()))?;
        Ok((model, mech))
    }

    /// The steady state with the drive `axis` at `u`.
    fn steady_at(&self, params: &Params, axis: DriveAxis, u: f64) -> Result<Steady, FitError> {
        let mut p = params.clone();
        // The drive keys' setters: a voltage clears the current and the other way round.
        NumberKey::new(axis.key(), params)
            .and_then(|k| k.set(&mut p, u))
            .map_err(FitError::input)?;
        let (model, mech) = self.models(&p)?;
        let mut row = None;
        model
            .steady(&mut |s| {
                let r = mech.response(&s)?;
                row = Some(TrajectoryRow::new(
                    &s.sample,
                    &r,
                    p.environment.ambient_temperature,
                ));
                Ok(())
            })
            .map_err(model_error)?;
        let row = row.expect("steady visits once");
        let (voltage, current, power) = match model.steady_electrical().map_err(model_error)? {
            Some(e) => (e.voltage_v, e.current_a, e.power_w),
            None => {
                let r = row.resistance_ohm;
                match axis {
                    DriveAxis::Voltage => (u, u / r, u * u / r),
                    DriveAxis::Current => (u * r, u, u * u * r),
                }
            }
        };
        Ok(Steady {
            row,
            voltage,
            current,
            power,
        })
    }
}

/// A design's thermal model and its mechanics.
type Models = (Box<dyn ThermalModel>, Box<dyn MechanicsModel>);

/// The steady state at one drive.
struct Steady {
    row: TrajectoryRow,
    voltage: f64,
    current: f64,
    power: f64,
}

fn steady_value(s: &Steady, name: &str) -> f64 {
    match name {
        "power_W" => s.power,
        "current_A" => s.current,
        "voltage_V" => s.voltage,
        other => row_value(&s.row, other),
    }
}

/// The value of the column `name` of [`crate::data::TRANSIENT_COLUMNS`] in a row.
fn row_value(r: &TrajectoryRow, name: &str) -> f64 {
    let t: &Temperatures = &r.temperatures;
    match name {
        "displacement_m" => r.displacement_m,
        "force_N" => r.force_n,
        "beam_mean_rise_K" => t.beam_mean_rise_k,
        "shuttle_mid_rise_K" => t.shuttle_mid_rise_k,
        "max_rise_K" => t.max_rise_k,
        "beam_mean_temperature_K" => t.beam_mean_temperature_k,
        "shuttle_mid_temperature_K" => t.shuttle_mid_temperature_k,
        "max_temperature_K" => t.max_temperature_k,
        "resistance_ohm" => r.resistance_ohm,
        _ => unreachable!("column {name} is checked on reading"),
    }
}

fn model_error(e: ModelError) -> FitError {
    if e.is_input() {
        FitError::input(e.to_string())
    } else {
        FitError::computation(e.to_string())
    }
}
