//! Building the paper's cases and their variations.

use etact_actuator::{Design, Medium, Params, Shape};
use etact_analytic::AnalyticModel;

use crate::error::ValidationError;

pub(crate) fn shape_name(s: Shape) -> &'static str {
    match s {
        Shape::V => "V",
        Shape::Z => "Z",
    }
}

pub(crate) fn medium_name(m: Medium) -> &'static str {
    match m {
        Medium::Vacuum => "vacuum",
        Medium::Air => "air",
    }
}

/// Validated design of a parameter set, the error naming the case.
pub(crate) fn design(case: &str, params: &Params) -> Result<Design, ValidationError> {
    Design::new(params).map_err(|source| ValidationError::Params {
        case: case.to_string(),
        source,
    })
}

/// The analytical model of a parameter set.
pub(crate) fn model(case: &str, params: &Params) -> Result<AnalyticModel, ValidationError> {
    let d = design(case, params)?;
    AnalyticModel::new(&d).map_err(|source| ValidationError::Analytic {
        case: case.to_string(),
        source,
    })
}

/// Rise time [s] of the beam-mean rise, 10 %–90 % of its steady value on heating.
pub(crate) fn rise_time(case: &str, params: &Params) -> Result<f64, ValidationError> {
    Ok(model(case, params)?.rise_time())
}

/// Sets the beam length Lb [m] of a V design by its half span L0 = √(Lb² − L2²),
/// keeping the offset L2 (the thermal problem depends on Lb only, not on the angle).
pub(crate) fn set_v_beam_length(p: &mut Params, lb: f64) {
    let l2 = p.geometry.offset;
    p.geometry.half_span = (lb * lb - l2 * l2).sqrt();
}
