//! Output types shared by the thermal solvers: samples of the thermal state, the
//! trajectory table with the mechanics applied, and the temperature profile.

use std::io::{self, Write};

use serde::Serialize;

use crate::design::MAX_SEGMENTS;
use crate::mechanics::Mechanics;

/// Whether the voltage is on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// Voltage on, `0 ≤ t ≤ t_h`.
    Heating,
    /// Voltage off, `t > t_h`.
    Cooling,
}

impl Phase {
    /// Lower-case name, as in the CSV and JSON output.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Heating => "heating",
            Phase::Cooling => "cooling",
        }
    }
}

/// The thermal state at one time, reduced to what the outputs and the mechanics need.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ThermalSample {
    /// Time from the start of heating \[s\].
    pub time: f64,
    /// Phase of the drive.
    pub phase: Phase,
    /// Mean rise of a beam over its length \[K\] (eq. 37).
    pub beam_mean_rise: f64,
    /// Rise at the middle of the shuttle \[K\].
    pub shuttle_mid_rise: f64,
    /// Largest rise anywhere along the actuator \[K\].
    pub max_rise: f64,
    /// Mean rise of each straight beam segment \[K\] (V: one; Z: L1, L2, L3; rest 0).
    pub segment_rise: [f64; MAX_SEGMENTS],
}

/// A response table: thermal state and mechanics over time. Serialises as an object of
/// equal-length arrays with the documented keys.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Trajectory {
    /// Time from the start of heating \[s\].
    pub time_s: Vec<f64>,
    /// `"heating"` or `"cooling"`.
    pub phase: Vec<Phase>,
    /// Mean beam rise \[K\].
    #[serde(rename = "beam_mean_rise_K")]
    pub beam_mean_rise_k: Vec<f64>,
    /// Shuttle-centre rise \[K\].
    #[serde(rename = "shuttle_mid_rise_K")]
    pub shuttle_mid_rise_k: Vec<f64>,
    /// Largest rise along the actuator \[K\].
    #[serde(rename = "max_rise_K")]
    pub max_rise_k: Vec<f64>,
    /// Shuttle displacement under the load \[m\].
    pub displacement_m: Vec<f64>,
    /// Output force at the initial position net of the load \[N\].
    #[serde(rename = "force_N")]
    pub force_n: Vec<f64>,
}

impl Trajectory {
    /// Applies the mechanics to thermal samples.
    pub fn from_samples(samples: &[ThermalSample], mechanics: &Mechanics) -> Self {
        let mut t = Trajectory::default();
        for s in samples {
            t.time_s.push(s.time);
            t.phase.push(s.phase);
            t.beam_mean_rise_k.push(s.beam_mean_rise);
            t.shuttle_mid_rise_k.push(s.shuttle_mid_rise);
            t.max_rise_k.push(s.max_rise);
            t.displacement_m
                .push(mechanics.displacement(&s.segment_rise));
            t.force_n.push(mechanics.force(&s.segment_rise));
        }
        t
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time_s.len()
    }

    /// Whether the table has no rows.
    pub fn is_empty(&self) -> bool {
        self.time_s.is_empty()
    }

    /// Writes the table as CSV with a header row.
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        writeln!(
            w,
            "time_s,phase,beam_mean_rise_K,shuttle_mid_rise_K,max_rise_K,displacement_m,force_N"
        )?;
        for i in 0..self.len() {
            writeln!(
                w,
                "{:e},{},{:e},{:e},{:e},{:e},{:e}",
                self.time_s[i],
                self.phase[i].name(),
                self.beam_mean_rise_k[i],
                self.shuttle_mid_rise_k[i],
                self.max_rise_k[i],
                self.displacement_m[i],
                self.force_n[i]
            )?;
        }
        Ok(())
    }
}

/// The temperature rise along the whole actuator at one time.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Profile {
    /// Time \[s\].
    pub time_s: f64,
    /// Position along the current path \[m\] (0 at the left anchor).
    pub x_m: Vec<f64>,
    /// Rise above ambient \[K\].
    #[serde(rename = "rise_K")]
    pub rise_k: Vec<f64>,
}

impl Profile {
    /// Writes the profile as CSV with a header row.
    pub fn write_csv<W: Write>(&self, mut w: W) -> io::Result<()> {
        writeln!(w, "x_m,rise_K")?;
        for (x, u) in self.x_m.iter().zip(&self.rise_k) {
            writeln!(w, "{x:e},{u:e}")?;
        }
        Ok(())
    }
}

/// `n` equally spaced times over `\[0, t_end\]` \[s\] (`n ≥ 2`; `n = 1` gives `\[0\]`).
pub fn uniform_times(t_end: f64, n: usize) -> Vec<f64> {
    match n {
        0 => Vec::new(),
        1 => vec![0.0],
        _ => (0..n)
            .map(|i| t_end * (i as f64) / ((n - 1) as f64))
            .collect(),
    }
}

/// Steady-state temperatures of the heating process.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SteadySummary {
    /// Mean rise of a beam \[K\].
    #[serde(rename = "beam_mean_rise_K")]
    pub beam_mean_rise_k: f64,
    /// Rise at the middle of the shuttle \[K\].
    #[serde(rename = "shuttle_mid_rise_K")]
    pub shuttle_mid_rise_k: f64,
    /// Largest rise anywhere \[K\].
    #[serde(rename = "max_rise_K")]
    pub max_rise_k: f64,
}

/// The design summary both solvers report.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Electrical resistance anchor to anchor \[Ω\].
    pub resistance_ohm: f64,
    /// Joule power \[W\].
    #[serde(rename = "power_W")]
    pub power_w: f64,
    /// Area ratio H = As/(m·Ab).
    #[serde(rename = "area_ratio_H")]
    pub area_ratio_h: f64,
    /// Beam length Lb \[m\].
    pub beam_length_m: f64,
    /// Substrate loss coefficient ε0 [W/(m³·K)].
    #[serde(rename = "loss_coefficient_W_per_m3K")]
    pub loss_coefficient_w_per_m3k: f64,
    /// Shape factor S (1 in vacuum).
    pub shape_factor: f64,
    /// Steady state of heating.
    pub steady: SteadySummary,
    /// Eigenvalues λ_n of the excited (symmetric) modes [1/m], ascending.
    pub eigenvalues_per_m: Vec<f64>,
    /// Time constants 1/(ε + k̂λ_n²) \[s\].
    pub time_constants_s: Vec<f64>,
    /// Rise time of the beam-mean rise, 10 %–90 % on heating \[s\].
    pub rise_time_s: f64,
    /// Steady shuttle displacement under the load \[m\].
    pub displacement_m: f64,
    /// Blocked force at steady state \[N\].
    #[serde(rename = "blocked_force_N")]
    pub blocked_force_n: f64,
    /// Output force at the initial position net of the load, eq. (43) \[N\].
    #[serde(rename = "force_N")]
    pub force_n: f64,
    /// Output stiffness of the actuator [N/m].
    #[serde(rename = "stiffness_N_per_m")]
    pub stiffness_n_per_m: f64,
}

/// Melting point of silicon \[K\].
pub const SILICON_MELTING_POINT_K: f64 = 1687.0;
/// Rise above which constant material properties are doubtful \[K\].
pub const CONSTANT_PROPERTY_RISE_LIMIT_K: f64 = 300.0;

/// Warnings for results that leave the model's range of validity: temperatures near or
/// above melting, rises large enough that constant properties are doubtful, and a
/// substrate-loss length 1/r shorter than the beam width (the 1-D assumption strained).
pub fn validity_warnings(design: &crate::Design, max_rise_k: f64) -> Vec<String> {
    let mut w = Vec::new();
    let t0 = design.params.environment.ambient_temperature;
    let peak = t0 + max_rise_k;
    if peak >= SILICON_MELTING_POINT_K {
        w.push(format!(
            "peak temperature {peak:.0} K reaches the melting point of silicon ({SILICON_MELTING_POINT_K} K): the result is not physical"
        ));
    }
    if max_rise_k > CONSTANT_PROPERTY_RISE_LIMIT_K {
        w.push(format!(
            "maximum rise {max_rise_k:.0} K exceeds {CONSTANT_PROPERTY_RISE_LIMIT_K} K: k, ρ̂ and α of silicon vary strongly over such a range, and the model takes them constant"
        ));
    }
    let h0 = design.params.geometry.beam_width;
    if design.r > 0.0 && 1.0 / design.r < h0 {
        w.push(format!(
            "substrate-loss length 1/r = {:.3e} m is shorter than the beam width {h0:.3e} m: the 1-D heat-flow assumption is strained",
            1.0 / design.r
        ));
    }
    w
}
