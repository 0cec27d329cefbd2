//! Derived quantities of a validated parameter set: the three-segment thermal problem.

use serde::Serialize;

use crate::error::ParamError;
use crate::params::{Medium, Params, Shape, ShapeFactorModel};

/// The paper's empirical constant S0 ≈ 161/180 in its shape factor.
pub const PAPER_S0: f64 = 161.0 / 180.0;

/// One straight segment of a beam, measured along the beam from its anchor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BeamSegment {
    /// Arc position of the segment's start \[m\] (0 at the anchor).
    pub start: f64,
    /// Arc position of the segment's end \[m\].
    pub end: f64,
}

impl BeamSegment {
    /// Length of the segment \[m\].
    pub fn length(&self) -> f64 {
        self.end - self.start
    }
}

/// Largest number of straight segments of one beam (Z: L1, L2, L3).
pub const MAX_SEGMENTS: usize = 3;

/// A validated design with every derived quantity of the 1-D thermal problem.
///
/// The coordinate x runs along the current path: left beam `[0, Lb]`, shuttle
/// `[Lb, Lb + Ls]`, right beam `[Lb + Ls, 2Lb + Ls]`. The temperature rise is zero at
/// both anchors; at the interfaces it is continuous and `du_beam/dx = H du_shuttle/dx`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Design {
    /// The parameters this design was derived from.
    #[serde(skip)]
    pub params: Params,
    /// Beam length Lb \[m\] along the beam (V: L0/cos θ; Z: L0 + L2).
    pub beam_length: f64,
    /// Shuttle length Ls \[m\].
    pub shuttle_length: f64,
    /// Total length of the current path L = 2Lb + Ls \[m\].
    pub total_length: f64,
    /// Cross-section of one beam Ab = b·h0 \[m²\].
    pub beam_area: f64,
    /// Cross-section of the shuttle As = b·h1 \[m²\].
    pub shuttle_area: f64,
    /// Area ratio H = As/(m·Ab) = h1/(m·h0).
    pub area_ratio: f64,
    /// Electrical resistance R = ρ̂(2Lb/(m·Ab) + Ls/As) \[Ω\].
    pub resistance: f64,
    /// Current I = U/R \[A\].
    pub current: f64,
    /// Joule power U²/R \[W\].
    pub power: f64,
    /// Volumetric heating in the shuttle q_s = U²/(ρ̂(2Lb·H + Ls)²) [W/m³] (eq. 4).
    pub q_shuttle: f64,
    /// Volumetric heating in the beams q_b = H²·q_s [W/m³] (eq. 5).
    pub q_beam: f64,
    /// Shape factor S of the substrate loss (1 in vacuum, where it is unused).
    pub shape_factor: f64,
    /// Substrate loss coefficient ε0 = ka·S/(b·ha) [W/(m³·K)] (0 in vacuum).
    pub loss_coefficient: f64,
    /// r = √(ε0/k) [1/m].
    pub r: f64,
    /// Thermal diffusivity k̂ = k/(ρ·Cp) [m²/s].
    pub diffusivity: f64,
    /// Decay rate of the substrate loss ε = ε0/(ρ·Cp) [1/s].
    pub loss_rate: f64,
    /// Volumetric heat capacity ρ·Cp [J/(m³·K)].
    pub heat_capacity: f64,
    /// Beam angle θ \[rad\] for V beams (tan θ = L2/L0); 0 for Z beams.
    pub angle: f64,
    /// Straight segments of one beam, from the anchor (V: one; Z: L1, L2, L3).
    pub segments: Vec<BeamSegment>,
}

impl Design {
    /// Validates the parameters and derives the design.
    pub fn new(params: &Params) -> Result<Self, ParamError> {
        params.validate()?;
        let g = &params.geometry;
        let mat = &params.material;
        let env = &params.environment;
        let m = f64::from(g.beam_pairs);
        let l0 = g.half_span;
        let l2 = g.offset;
        let (beam_length, angle, segments) = match g.shape {
            Shape::V => {
                let lb = l0.hypot(l2);
                (
                    lb,
                    l2.atan2(l0),
                    vec![BeamSegment {
                        start: 0.0,
                        end: lb,
                    }],
                )
            }
            Shape::Z => {
                let l3 = g.z_shuttle_segment.expect("validated: Z has L3");
                let l1 = l0 - l3;
                let lb = l0 + l2;
                (
                    lb,
                    0.0,
                    vec![
                        BeamSegment {
                            start: 0.0,
                            end: l1,
                        },
                        BeamSegment {
                            start: l1,
                            end: l1 + l2,
                        },
                        BeamSegment {
                            start: l1 + l2,
                            end: lb,
                        },
                    ],
                )
            }
        };
        let ls = g.shuttle_length;
        let beam_area = g.thickness * g.beam_width;
        let shuttle_area = g.thickness * g.shuttle_width;
        let area_ratio = shuttle_area / (m * beam_area);
        let rho_e = mat.resistivity;
        let resistance = rho_e * (2.0 * beam_length / (m * beam_area) + ls / shuttle_area);
        let u = params.drive.voltage;
        let current = u / resistance;
        let power = u * u / resistance;
        let q_shuttle = u * u / (rho_e * (2.0 * beam_length * area_ratio + ls).powi(2));
        let q_beam = area_ratio * area_ratio * q_shuttle;
        let (shape_factor, loss_coefficient) = match env.medium {
            Medium::Vacuum => (1.0, 0.0),
            Medium::Air => {
                let s = shape_factor(env.shape_factor, g.thickness, g.beam_width, g.air_gap);
                (s, env.air_conductivity * s / (g.thickness * g.air_gap))
            }
        };
        let k = mat.thermal_conductivity;
        let heat_capacity = mat.density * mat.specific_heat;
        Ok(Self {
            params: params.clone(),
            beam_length,
            shuttle_length: ls,
            total_length: 2.0 * beam_length + ls,
            beam_area,
            shuttle_area,
            area_ratio,
            resistance,
            current,
            power,
            q_shuttle,
            q_beam,
            shape_factor,
            loss_coefficient,
            r: (loss_coefficient / k).sqrt(),
            diffusivity: k / heat_capacity,
            loss_rate: loss_coefficient / heat_capacity,
            heat_capacity,
            angle,
            segments,
        })
    }

    /// Thermal conductivity k [W/(m·K)].
    pub fn conductivity(&self) -> f64 {
        self.params.material.thermal_conductivity
    }

    /// Number of beam pairs m.
    pub fn beam_pairs(&self) -> f64 {
        f64::from(self.params.geometry.beam_pairs)
    }

    /// Position of the shuttle centre x_c = Lb + Ls/2 \[m\].
    pub fn shuttle_centre(&self) -> f64 {
        self.beam_length + 0.5 * self.shuttle_length
    }

    /// Joule heating of the beams per unit length of the current path, summed over the
    /// m parallel beams, q_b·m·Ab [W/m].
    pub fn beam_heating_per_length(&self) -> f64 {
        self.q_beam * self.beam_pairs() * self.beam_area
    }

    /// Joule heating of the shuttle per unit length, q_s·As [W/m].
    pub fn shuttle_heating_per_length(&self) -> f64 {
        self.q_shuttle * self.shuttle_area
    }

    /// Steady-state vacuum rise as a function of the local electric potential φ
    /// (Kohlrausch): θ = φ(U − φ)/(2kρ̂) \[K\], whatever the cross-sections.
    pub fn kohlrausch_rise(&self, phi: f64) -> f64 {
        let u = self.params.drive.voltage;
        phi * (u - phi) / (2.0 * self.conductivity() * self.params.material.resistivity)
    }

    /// Electric potential along the current path \[V\], 0 at the left anchor, U at the right.
    pub fn potential(&self, x: f64) -> f64 {
        let rho = self.params.material.resistivity;
        let i = self.current;
        let lb = self.beam_length;
        let ls = self.shuttle_length;
        let r_beam = rho / (self.beam_pairs() * self.beam_area);
        let r_shuttle = rho / self.shuttle_area;
        let x = x.clamp(0.0, self.total_length);
        if x <= lb {
            i * r_beam * x
        } else if x <= lb + ls {
            i * (r_beam * lb + r_shuttle * (x - lb))
        } else {
            i * (r_beam * (x - ls) + r_shuttle * ls)
        }
    }
}

/// Shape factor S of the heat flow from a beam of thickness b and width h0 through an
/// air gap ha.
pub fn shape_factor(model: ShapeFactorModel, b: f64, h0: f64, ha: f64) -> f64 {
    match model {
        ShapeFactorModel::Paper => PAPER_S0 * b * ha / (h0 * (b + ha)) + 1.0,
        ShapeFactorModel::LinChiao => (b / h0) * (2.0 * ha / b + 1.0) + 1.0,
    }
}
