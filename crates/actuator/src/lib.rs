//! Physical description of V- and Z-shaped electrothermal microactuators (and of the
//! line-shaped beam of the paper's appendix and the U-shaped hot/cold-arm actuator of its
//! Sect. 4: [`UGeometry`], its chain hot arm → connector → cold arm → flexure, its
//! closed-form mechanics [`UCompliance`]).
//!
//! This crate is shared by the thermal solvers (closed-form Fourier series and finite
//! volumes) and the mechanics: it parses and validates the parameter file, derives the
//! thermal problem — a [`Chain`] of segments of constant cross-section along the current
//! path (beam, shuttle, beam for V and Z, with the area ratio H at the interfaces; one
//! segment for a line beam; any chain through [`Design::with_chain`]) — holds the
//! closed-form thermomechanics of eqs. (42)–(49), and defines the output types both
//! solvers fill.
//!
//! All quantities are SI: metres, kelvin (rises above ambient), seconds, volts, newtons.
//!
//! ```
//! use etact_actuator::{Design, Mechanics, Params};
//!
//! let params = Params::paper_v(); // Table 2, V shape, vacuum
//! let design = Design::new(&params)?;
//! assert!((design.area_ratio - 15.0).abs() < 1e-12); // H = h1/(m·h0) = 60/(2·2)
//! let mech = Mechanics::closed_form(&design);
//! // Free displacement for a uniform 100 K rise of the beams.
//! let y = mech.free_displacement(&[100.0]);
//! assert!(y > 0.0);
//! # Ok::<(), etact_actuator::ParamError>(())
//! ```

mod chain;
mod design;
mod drive;
mod error;
mod frequency;
pub mod laws;
mod mechanics;
mod model;
mod params;
mod response;
mod tools;

pub use chain::{
    Chain, ChainSegment, MAX_CHAIN_SEGMENTS, MAX_LOSS_COEFFICIENT, MAX_SEGMENT_LENGTH,
};
pub use design::{
    BeamSegment, Design, MAX_SEGMENTS, PAPER_S0, UGeometry, cross_section_problem, shape_factor,
};
pub use drive::{MAX_SWITCHES, PiecewiseSchedule, Schedule, SineSchedule, Waveform, check_pulse};
pub use error::{ParamError, Shown};
pub use frequency::{
    Complex, DisplacementTransfer, FREQUENCY_OUTPUTS, FrequencyDrive, FrequencyResponse,
    OutputResponse, ThermalTransfer, stroke_cutoff,
};
pub use laws::{
    AirLaw, ExpansionLaw, LawRange, Laws, MAX_LAW_TEMPERATURE_K, Preset, TemperatureDependence,
    okada_tokumaru,
};
pub use mechanics::{Mechanics, UCompliance, ZCompliance};
pub use model::{
    BoxError, MechanicalResponse, MechanicsModel, ModelError, PeriodicState, RestField, RiseField,
    RiseTime, Samples, Snapshot, SolverStats, ThermalModel, Visit,
};
pub use params::{
    DEFAULT_ACCOMMODATION, Drive, Environment, Geometry, LINE_BEAM_JSON, LossModel, MAX_BEAM_PAIRS,
    MAX_CURRENT, MAX_LENGTH, MAX_QUALITY_FACTOR, MAX_TIME, MAX_VOLTAGE, MIN_LENGTH, MIN_TIME,
    Material, Medium, PAPER_TABLE2_V_JSON, PAPER_TABLE2_Z_JSON, Params, Rarefaction,
    STANDARD_PRESSURE_PA, Shape, ShapeFactorModel, U_BENCHMARK_JSON, apply_override,
};
pub use response::{
    CONSTANT_PROPERTY_RISE_LIMIT_K, Electrical, PLAUSIBLE_MAX_BEAM_LENGTH_M,
    PLAUSIBLE_MIN_AMBIENT_K, Phase, Profile, SILICON_MELTING_POINT_K, Summary, Temperatures,
    ThermalSample, Trajectory, TrajectoryRow, plausibility_warnings, uniform_times,
    validity_warnings,
};
pub use tools::{
    Cycle, CycleRow, CycleTable, Difference, MaxFrequency, ResidualMeasure, SampleDifferences,
    bisect_max_frequency, crossing_time, cycle_times, max_frequency, periodic_row,
    rise_time_from_samples, run_with_mechanics, scan_max_frequency, undersampling_warning,
};

/// The most bytes an input file (a parameter file, a sweep spec) may hold: 64 MiB, far
/// above any real one, so that a wrong path (a device, a data file) fails at once.
pub const MAX_INPUT_BYTES: u64 = 64 << 20;

/// Reads a text input file of at most [`MAX_INPUT_BYTES`]: larger ones (and endless
/// ones such as `/dev/zero`) are an error of kind `InvalidData` after reading only that
/// much.
pub fn read_input(path: &std::path::Path) -> std::io::Result<String> {
    use std::io::Read;
    let f = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than {} MiB, the most an input file may hold: not a parameter or spec file",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "not UTF-8 text: not a parameter or spec file",
        )
    })
}
