//! The frequency response with the mechanics a front end names: the closed form
//! (quasi-static) or the linear frame with its inertia and damping.

use etact_actuator::{FrequencyDrive, FrequencyResponse, Mechanics, ModelError, ThermalModel};
use etact_frame::{FrameDynamics, FrameOptions};

/// The first natural frequency \[Hz\] and its quality factor, when the frame's inertia
/// is in the response.
pub type Resonance = Option<(f64, f64)>;

/// The response of `model` at `frequencies` \[Hz\] under `drive`: with the closed-form
/// mechanics (`frame` `None`), or with the frame of `frame`'s options, its mass and
/// damping (and then its first resonance).
pub fn frequency_response(
    model: &dyn ThermalModel,
    frame: Option<&FrameOptions>,
    frequencies: &[f64],
    drive: FrequencyDrive,
) -> Result<(FrequencyResponse, Resonance), ModelError> {
    let design = model.design();
    match frame {
        None => {
            let mech = Mechanics::closed_form(design);
            Ok((
                FrequencyResponse::compute_with(model, &mech, frequencies, drive)?,
                None,
            ))
        }
        Some(options) => {
            let dynamics = FrameDynamics::new(design, options)?;
            let resonance = Some((
                dynamics.natural_frequencies()[0],
                dynamics.quality_factors()[0],
            ));
            Ok((
                FrequencyResponse::compute_with(model, &dynamics, frequencies, drive)?,
                resonance,
            ))
        }
    }
}
