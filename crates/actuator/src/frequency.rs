//! The small-signal frequency response: the transfer function from the drive to the
//! temperatures, the resistance and the displacement about the DC operating point.
//!
//! A drive U(t) = U0 + u·e^{jωt} heats with the scale s = (U/U0)², which is
//! 1 + (2u/U0)·e^{jωt} to first order in u (a current drive likewise with I0), so the
//! response per unit of the drive is the thermal model's transfer per unit of heating
//! scale, [`ThermalTransfer`], times 2/U0. The models give that transfer exactly: the closed form as a sum over its modes
//! (each mode's steady share filtered by jω/(μ_n + jω)), the finite volumes by one
//! complex tridiagonal solve per frequency of the semi-discrete system, with the
//! temperature-dependent laws linearised about the DC steady state.

use serde::Serialize;

use crate::MAX_SEGMENTS;

/// A complex number (magnitude and phase of a harmonic response).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Complex {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Complex {
    /// re + j·im.
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// |z|.
    pub fn abs(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// arg z \[rad\] in (−π, π].
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }

    /// z·k for a real k.
    pub fn scale(self, k: f64) -> Self {
        Self::new(self.re * k, self.im * k)
    }
}

impl std::ops::Add for Complex {
    type Output = Self;
    fn add(self, w: Self) -> Self {
        Self::new(self.re + w.re, self.im + w.im)
    }
}

impl std::ops::Sub for Complex {
    type Output = Self;
    fn sub(self, w: Self) -> Self {
        Self::new(self.re - w.re, self.im - w.im)
    }
}

impl std::ops::Mul for Complex {
    type Output = Self;
    fn mul(self, w: Self) -> Self {
        Self::new(
            self.re * w.re - self.im * w.im,
            self.re * w.im + self.im * w.re,
        )
    }
}

impl std::ops::Div for Complex {
    type Output = Self;
    /// Scaled: no overflow for |w| near the limits of f64.
    fn div(self, w: Self) -> Self {
        let s = w.re.abs().max(w.im.abs());
        let (a, b) = (w.re / s, w.im / s);
        let d = a * a + b * b;
        Self::new(
            (self.re * a + self.im * b) / (d * s),
            (self.im * a - self.re * b) / (d * s),
        )
    }
}

/// The transfer of a thermal model at one frequency, per unit of heating scale (the
/// response to s(t) = 1 + e^{jωt} less the steady state): complex amplitudes of the
/// outputs of a [`ThermalSample`](crate::ThermalSample).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThermalTransfer {
    /// Frequency f = ω/2π \[Hz\] (0: the steady response to a change of scale).
    pub frequency_hz: f64,
    /// Beam-mean rise \[K\].
    pub beam_mean_rise: Complex,
    /// Rise at the centre output \[K\].
    pub shuttle_mid_rise: Complex,
    /// Rise at the point of the largest steady rise \[K\].
    pub max_rise: Complex,
    /// Mean rise of each straight beam segment \[K\] (the mechanics' input).
    pub segment_rise: [Complex; MAX_SEGMENTS],
    /// Resistance anchor to anchor \[Ω\] (0 with constant properties).
    pub resistance: Complex,
}

/// The outputs of a frequency response, by their `simulate` column names.
pub const FREQUENCY_OUTPUTS: [&str; 5] = [
    "beam_mean_rise_K",
    "shuttle_mid_rise_K",
    "max_rise_K",
    "resistance_ohm",
    "displacement_m",
];

/// One output's response over the frequencies, per unit of the drive.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OutputResponse {
    /// |H| in the output's unit per drive unit (V or A).
    pub magnitude: Vec<f64>,
    /// 20·log10(|H|/|H(0)|) \[dB\].
    #[serde(rename = "magnitude_dB")]
    pub magnitude_db: Vec<f64>,
    /// arg H \[°\], unwrapped from 0 at DC.
    pub phase_deg: Vec<f64>,
    /// |H(0)|, the DC sensitivity, per drive unit.
    pub dc: f64,
}

/// How the design is driven for its frequency response.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrequencyDrive {
    /// A small sinusoid about the DC drive U0: U0 + u·cos 2πft. The heating, and every
    /// output, respond at f; magnitudes per unit of u.
    SmallSignal,
    /// A pure AC drive of amplitude U0 and no DC: U0·cos 2πft. The heating
    /// (U0²/2)(1 + cos 4πft) and every output respond at 2f (plus a mean); magnitudes
    /// are the 2f amplitudes in the output's unit at U0. Exact with constant properties
    /// only (the heating swings between 0 and its peak: no small signal).
    Ac,
}

impl FrequencyDrive {
    /// `"small-signal"` or `"ac"`.
    pub fn name(self) -> &'static str {
        match self {
            Self::SmallSignal => "small-signal",
            Self::Ac => "ac",
        }
    }
}

/// The displacement that a field oscillating at one frequency drives: the mechanics
/// of the frequency response. The closed-form [`Mechanics`](crate::Mechanics) is
/// quasi-static (no inertia); a frame model with mass and damping shows the resonance.
pub trait DisplacementTransfer {
    /// The complex shuttle displacement \[m\] for the complex mean rise of each beam
    /// segment \[K\] oscillating at `frequency_hz` (≥ 0).
    fn displacement(
        &self,
        segment_rise: &[Complex],
        frequency_hz: f64,
    ) -> Result<Complex, crate::ModelError>;
}

impl DisplacementTransfer for crate::Mechanics {
    fn displacement(&self, segment_rise: &[Complex], _: f64) -> Result<Complex, crate::ModelError> {
        let part = |f: fn(&Complex) -> f64| -> Vec<f64> { segment_rise.iter().map(f).collect() };
        Ok(Complex::new(
            self.free_displacement(&part(|c| c.re)),
            self.free_displacement(&part(|c| c.im)),
        ))
    }
}

/// The small-signal frequency response of a design about its DC operating point, from
/// a thermal model's transfer and a mechanics' displacement transfer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponse {
    /// The drive frequencies \[Hz\].
    #[serde(rename = "frequency_Hz")]
    pub frequency_hz: Vec<f64>,
    /// The drive: small signal about U0, or pure AC of amplitude U0.
    pub drive: FrequencyDrive,
    /// The frequencies of the responses \[Hz\]: the drive's (small signal), or twice
    /// the drive's (pure AC).
    #[serde(rename = "response_frequency_Hz")]
    pub response_frequency_hz: Vec<f64>,
    /// `"V"` or `"A"`: the drive unit.
    pub drive_unit: &'static str,
    /// The DC operating point (small signal) or the AC amplitude, in that unit.
    pub operating_point: f64,
    /// The responses, keyed by [`FREQUENCY_OUTPUTS`] (in that order).
    pub outputs: Vec<(&'static str, OutputResponse)>,
    /// The −3 dB cut-off of each output \[Hz\] in drive frequency: the lowest frequency
    /// where |H| falls to |H(0)|/√2 (a mechanical resonance above may rise past it
    /// again); `None` for an output with no DC response (e.g. the resistance with
    /// constant properties).
    pub cutoff_hz: Vec<(&'static str, Option<f64>)>,
    /// The phase at each cut-off \[°\].
    pub phase_at_cutoff_deg: Vec<(&'static str, Option<f64>)>,
}

/// The five outputs of a transfer, as complex numbers per unit of heating scale.
fn outputs_of(
    t: &ThermalTransfer,
    mech: &dyn DisplacementTransfer,
) -> Result<[Complex; 5], crate::ModelError> {
    let y = mech.displacement(&t.segment_rise, t.frequency_hz)?;
    Ok([
        t.beam_mean_rise,
        t.shuttle_mid_rise,
        t.max_rise,
        t.resistance,
        y,
    ])
}

/// The phase of `z` \[rad\] on the branch in (prev − 3π/2, prev + π/2]: from one
/// frequency to the next the phase of a thermal low-pass, and of a mechanical resonance
/// (which turns it by −180° within its bandwidth), falls; a zero (the U's) raises it
/// gradually. A step across a sharp resonance is then taken as the fall it is.
fn unwrapped(z: Complex, prev: f64) -> f64 {
    let tau = 2.0 * std::f64::consts::PI;
    let p = z.arg();
    let low = prev - 1.5 * std::f64::consts::PI;
    p + tau * (((low - p) / tau).floor() + 1.0)
}

fn out_of_range(field: &'static str, value: f64, range: &str) -> crate::ModelError {
    crate::ModelError::input(crate::ParamError::OutOfRange {
        field,
        value,
        range: range.into(),
    })
}

impl FrequencyResponse {
    /// The small-signal response of `model` at `frequencies` \[Hz\] (> 0), with the
    /// closed-form (quasi-static) mechanics of its design; see [`Self::compute_with`].
    pub fn compute(
        model: &dyn crate::ThermalModel,
        frequencies: &[f64],
    ) -> Result<Self, crate::ModelError> {
        let mech = crate::Mechanics::closed_form(model.design());
        Self::compute_with(model, &mech, frequencies, FrequencyDrive::SmallSignal)
    }

    /// The response of `model` with the mechanics `mech` at the drive `frequencies`
    /// \[Hz\] (> 0). Small signal: per volt (voltage drive) or ampere (current drive)
    /// about the DC drive U0, the transfer per unit heating scale times ds/dU = 2/U0.
    /// Pure AC of amplitude U0: the 2f amplitude, half the transfer at 2f.
    pub fn compute_with(
        model: &dyn crate::ThermalModel,
        mech: &dyn DisplacementTransfer,
        frequencies: &[f64],
        drive: FrequencyDrive,
    ) -> Result<Self, crate::ModelError> {
        for &f in frequencies {
            if !(f.is_finite() && f > 0.0) {
                return Err(out_of_range("frequency", f, "(0, ∞) Hz"));
            }
        }
        let d = model.design();
        let (unit, op) = match d.params.drive.current {
            Some(i) => ("A", i),
            None => ("V", d.params.drive.voltage),
        };
        let field = if unit == "A" {
            "drive.current"
        } else {
            "drive.voltage"
        };
        let (per_unit, harmonic) = match drive {
            FrequencyDrive::SmallSignal => {
                if !(op.is_finite() && op > 0.0) {
                    return Err(out_of_range(
                        field,
                        op,
                        "(0, ∞): the small-signal response is about a DC operating point",
                    ));
                }
                (2.0 / op, 1.0)
            }
            FrequencyDrive::Ac => {
                if !(op.is_finite() && op > 0.0) {
                    return Err(out_of_range(
                        field,
                        op,
                        "(0, ∞): the amplitude of the pure AC drive",
                    ));
                }
                if d.params.material.temperature_dependence.is_some() {
                    return Err(crate::ModelError::input(
                        "a pure AC drive with temperature-dependent laws has no transfer function: its heating swings between zero and its peak, far from any small signal; simulate a sine drive to its periodic state instead",
                    ));
                }
                (0.5, 2.0)
            }
        };
        let response_f: Vec<f64> = frequencies.iter().map(|f| f * harmonic).collect();
        let dc = outputs_of(&model.transfer(&[0.0])?[0], mech)?;
        let all = model
            .transfer(&response_f)?
            .iter()
            .map(|t| outputs_of(t, mech))
            .collect::<Result<Vec<_>, _>>()?;
        let mut outputs = Vec::new();
        let mut cutoff = Vec::new();
        let mut phase_at = Vec::new();
        for (k, name) in FREQUENCY_OUTPUTS.iter().enumerate() {
            let h0 = dc[k].abs() * per_unit;
            // Phases from that of the DC response (a response falling with the drive,
            // such as a resistance of negative slope, starts at 0°, not 180°).
            let sign = if dc[k].re < 0.0 { -1.0 } else { 1.0 };
            let mut r = OutputResponse {
                magnitude: Vec::with_capacity(all.len()),
                magnitude_db: Vec::with_capacity(all.len()),
                phase_deg: Vec::with_capacity(all.len()),
                dc: h0,
            };
            let mut prev = 0.0f64;
            for o in &all {
                let h = o[k].scale(per_unit * sign);
                r.magnitude.push(h.abs());
                r.magnitude_db.push(if h0 > 0.0 {
                    20.0 * (h.abs() / h0).log10()
                } else {
                    0.0
                });
                prev = unwrapped(h, prev);
                r.phase_deg.push(prev.to_degrees());
            }
            let c = if h0 > 0.0 {
                cutoff_of(model, mech, k, dc[k].scale(sign))?
            } else {
                None
            };
            cutoff.push((*name, c.map(|c| c.0 / harmonic)));
            phase_at.push((*name, c.map(|c| c.1)));
            outputs.push((*name, r));
        }
        Ok(Self {
            frequency_hz: frequencies.to_vec(),
            drive,
            response_frequency_hz: response_f,
            drive_unit: unit,
            operating_point: op,
            outputs,
            cutoff_hz: cutoff,
            phase_at_cutoff_deg: phase_at,
        })
    }

    /// What the magnitudes mean, in one sentence (for the outputs).
    pub fn explanation(&self) -> String {
        match self.drive {
            FrequencyDrive::SmallSignal => format!(
                "small-signal response to U = U0 + u·cos 2πft about U0 = {} {}: magnitudes per {} of u, dB relative to DC, phase in degrees",
                self.operating_point, self.drive_unit, self.drive_unit
            ),
            FrequencyDrive::Ac => format!(
                "pure AC drive U0·cos 2πft, U0 = {} {}: the heating and the outputs respond at 2f (response_frequency_Hz) about their mean (the dc values); magnitudes are the 2f amplitudes in the output's unit, dB relative to their low-frequency limit, phase relative to cos 4πft; the cut-offs are in drive frequency f",
                self.operating_point, self.drive_unit
            ),
        }
    }
}

impl FrequencyResponse {
    /// The JSON of `etact frequency-response --format json`: `frequency_Hz`,
    /// `drive_unit`, `operating_point`, one object per output (keyed by its name) with
    /// `magnitude`, `magnitude_dB`, `phase_deg` and `dc`, and `cutoff_Hz` and
    /// `phase_at_cutoff_deg` keyed by output (null where an output has no DC response).
    pub fn to_json(&self) -> serde_json::Value {
        let mut m = serde_json::Map::new();
        m.insert("frequency_Hz".into(), serde_json::json!(self.frequency_hz));
        m.insert("drive".into(), serde_json::json!(self.drive.name()));
        m.insert(
            "response_frequency_Hz".into(),
            serde_json::json!(self.response_frequency_hz),
        );
        m.insert("explanation".into(), serde_json::json!(self.explanation()));
        m.insert("drive_unit".into(), serde_json::json!(self.drive_unit));
        m.insert(
            "operating_point".into(),
            serde_json::json!(self.operating_point),
        );
        for (name, o) in &self.outputs {
            m.insert(
                (*name).into(),
                serde_json::to_value(o).expect("numbers serialise"),
            );
        }
        let keyed = |v: &[(&str, Option<f64>)]| {
            serde_json::Value::Object(
                v.iter()
                    .map(|(k, c)| ((*k).to_string(), serde_json::json!(c)))
                    .collect(),
            )
        };
        m.insert("cutoff_Hz".into(), keyed(&self.cutoff_hz));
        m.insert(
            "phase_at_cutoff_deg".into(),
            keyed(&self.phase_at_cutoff_deg),
        );
        serde_json::Value::Object(m)
    }
}

/// The −3 dB cut-off of the displacement's small-signal response about the DC drive and
/// the phase there (\[Hz\], \[°\]), with the closed-form mechanics; for a design without
/// stroke (a line beam), of the beam-mean rise. The sweeps' `cutoff_frequency_Hz` and
/// `phase_at_cutoff_deg`.
pub fn stroke_cutoff(model: &dyn crate::ThermalModel) -> Result<(f64, f64), crate::ModelError> {
    let mech = crate::Mechanics::closed_form(model.design());
    let dc = outputs_of(&model.transfer(&[0.0])?[0], &mech)?;
    let k = if dc[4].abs() > 0.0 { 4 } else { 0 };
    let sign = if dc[k].re < 0.0 { -1.0 } else { 1.0 };
    cutoff_of(model, &mech, k, dc[k].scale(sign))?.ok_or_else(|| {
        crate::ModelError::computation(format!(
            "no −3 dB cut-off of {} below 1e15 Hz",
            FREQUENCY_OUTPUTS[k]
        ))
    })
}

/// The lowest frequency where output `k` has fallen to |H(0)|/√2 (`h0` = H(0) per unit
/// scale, its sign turned positive), by bracketing in decades and bisection in log f to
/// 1e-12 relative, with the phase there relative to that of H(0) \[°\]; `None` if it
/// never falls that far below 1e15 Hz.
fn cutoff_of(
    model: &dyn crate::ThermalModel,
    mech: &dyn DisplacementTransfer,
    k: usize,
    h0: Complex,
) -> Result<Option<(f64, f64)>, crate::ModelError> {
    let target = h0.abs() / std::f64::consts::SQRT_2;
    let sign = if h0.re < 0.0 { -1.0 } else { 1.0 };
    let at = |f: f64| -> Result<Complex, crate::ModelError> {
        Ok(outputs_of(&model.transfer(&[f])?[0], mech)?[k].scale(sign))
    };
    let above = |f: f64| -> Result<bool, crate::ModelError> { Ok(at(f)?.abs() > target) };
    // Up from below the thermal time scales: the first crossing, not one past a
    // mechanical resonance.
    let mut lo = 1e-3;
    while !above(lo)? {
        lo /= 10.0;
        if lo < 1e-12 {
            return Ok(None);
        }
    }
    let mut hi = lo * 10.0;
    while above(hi)? {
        lo = hi;
        hi *= 10.0;
        if hi > 1e15 {
            return Ok(None);
        }
    }
    while hi / lo - 1.0 > 1e-12 {
        let mid = (lo * hi).sqrt();
        if above(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let f = (lo * hi).sqrt();
    // Unwrapped along a path of frequencies up to the cut-off (a resonance below it
    // turns the phase past 180°).
    let mut prev = 0.0;
    let mut g = 1e-3f64.min(f);
    while g < f {
        prev = unwrapped(at(g)?, prev);
        g *= 1.25;
    }
    prev = unwrapped(at(f)?, prev);
    Ok(Some((f, prev.to_degrees())))
}
