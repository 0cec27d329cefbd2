//! Setting a dotted key of the parameter file on a parameter set.
//!
//! Every numeric field has a typed setter, so that a sweep does not parse JSON per
//! design; any other key (an enum such as `geometry.shape`, a waveform) goes through
//! the parameter file's own path, [`etact::actuator::apply_override`] on the JSON tree
//! followed by [`Params::from_value`]. Both give the same parameters (a test checks
//! every setter against the JSON path).

use etact::Params;
use serde_json::Value;

/// How a key's value is written into the parameters.
#[derive(Clone, Copy)]
pub(crate) enum Setter {
    /// A number.
    Number(fn(&mut Params) -> &mut f64),
    /// An optional number.
    Optional(fn(&mut Params) -> &mut Option<f64>),
    /// A count (`geometry.beam_pairs`).
    Count(fn(&mut Params) -> &mut u32),
    /// The current of a current drive (`drive.current`): the voltage is cleared, as
    /// `--set drive.voltage=null --set drive.current=I` does.
    Current,
    /// The voltage of a voltage drive (`drive.voltage`): the current is cleared.
    Voltage,
}

impl std::fmt::Debug for Setter {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Number(_) => "Number",
            Self::Optional(_) => "Optional",
            Self::Count(_) => "Count",
            Self::Current => "Current",
            Self::Voltage => "Voltage",
        })
    }
}

/// The typed setters, by dotted key.
pub(crate) const SETTERS: &[(&str, Setter)] = &[
    (
        "geometry.beam_pairs",
        Setter::Count(|p| &mut p.geometry.beam_pairs),
    ),
    (
        "geometry.thickness",
        Setter::Number(|p| &mut p.geometry.thickness),
    ),
    (
        "geometry.beam_width",
        Setter::Number(|p| &mut p.geometry.beam_width),
    ),
    (
        "geometry.shuttle_width",
        Setter::Number(|p| &mut p.geometry.shuttle_width),
    ),
    (
        "geometry.shuttle_length",
        Setter::Number(|p| &mut p.geometry.shuttle_length),
    ),
    (
        "geometry.half_span",
        Setter::Number(|p| &mut p.geometry.half_span),
    ),
    (
        "geometry.offset",
        Setter::Number(|p| &mut p.geometry.offset),
    ),
    (
        "geometry.z_shuttle_segment",
        Setter::Optional(|p| &mut p.geometry.z_shuttle_segment),
    ),
    (
        "geometry.beam_length",
        Setter::Number(|p| &mut p.geometry.beam_length),
    ),
    (
        "geometry.hot_arm_length",
        Setter::Number(|p| &mut p.geometry.hot_arm_length),
    ),
    (
        "geometry.hot_arm_width",
        Setter::Number(|p| &mut p.geometry.hot_arm_width),
    ),
    (
        "geometry.cold_arm_length",
        Setter::Number(|p| &mut p.geometry.cold_arm_length),
    ),
    (
        "geometry.cold_arm_width",
        Setter::Number(|p| &mut p.geometry.cold_arm_width),
    ),
    (
        "geometry.flexure_length",
        Setter::Number(|p| &mut p.geometry.flexure_length),
    ),
    (
        "geometry.flexure_width",
        Setter::Number(|p| &mut p.geometry.flexure_width),
    ),
    (
        "geometry.arm_gap",
        Setter::Number(|p| &mut p.geometry.arm_gap),
    ),
    (
        "geometry.air_gap",
        Setter::Number(|p| &mut p.geometry.air_gap),
    ),
    (
        "geometry.beam_pitch",
        Setter::Optional(|p| &mut p.geometry.beam_pitch),
    ),
    (
        "material.density",
        Setter::Number(|p| &mut p.material.density),
    ),
    (
        "material.specific_heat",
        Setter::Number(|p| &mut p.material.specific_heat),
    ),
    (
        "material.thermal_conductivity",
        Setter::Number(|p| &mut p.material.thermal_conductivity),
    ),
    (
        "material.resistivity",
        Setter::Number(|p| &mut p.material.resistivity),
    ),
    (
        "material.youngs_modulus",
        Setter::Number(|p| &mut p.material.youngs_modulus),
    ),
    (
        "material.expansion_coefficient",
        Setter::Number(|p| &mut p.material.expansion_coefficient),
    ),
    (
        "environment.air_conductivity",
        Setter::Number(|p| &mut p.environment.air_conductivity),
    ),
    (
        "environment.ambient_temperature",
        Setter::Number(|p| &mut p.environment.ambient_temperature),
    ),
    (
        "material.temperature_dependence.resistivity_tcr",
        Setter::Optional(|p| &mut laws(p).resistivity_tcr),
    ),
    (
        "material.temperature_dependence.resistivity_tcr2",
        Setter::Optional(|p| &mut laws(p).resistivity_tcr2),
    ),
    (
        "material.temperature_dependence.conductivity_exponent",
        Setter::Optional(|p| &mut laws(p).conductivity_exponent),
    ),
    (
        "material.temperature_dependence.specific_heat_exponent",
        Setter::Optional(|p| &mut laws(p).specific_heat_exponent),
    ),
    (
        "material.temperature_dependence.air_conductivity_exponent",
        Setter::Optional(|p| &mut laws(p).air_conductivity_exponent),
    ),
    (
        "environment.quality_factor",
        Setter::Optional(|p| &mut p.environment.quality_factor),
    ),
    (
        "environment.heat_transfer_coefficient",
        Setter::Optional(|p| &mut p.environment.heat_transfer_coefficient),
    ),
    (
        "environment.pressure",
        Setter::Optional(|p| &mut p.environment.pressure),
    ),
    (
        "environment.accommodation_coefficient",
        Setter::Optional(|p| &mut p.environment.accommodation_coefficient),
    ),
    ("drive.voltage", Setter::Voltage),
    ("drive.current", Setter::Current),
    (
        "drive.heating_time",
        Setter::Number(|p| &mut p.drive.heating_time),
    ),
    (
        "drive.cooling_time",
        Setter::Number(|p| &mut p.drive.cooling_time),
    ),
    (
        "drive.load_force",
        Setter::Number(|p| &mut p.drive.load_force),
    ),
];

/// The laws of `p`, created empty (constant properties) if absent.
fn laws(p: &mut Params) -> &mut etact::actuator::laws::TemperatureDependence {
    p.material
        .temperature_dependence
        .get_or_insert_with(Default::default)
}

/// Prefix of the keys of the temperature-dependent laws.
pub(crate) const LAW_PREFIX: &str = "material.temperature_dependence.";

/// The keys that only some shapes have, the shapes that have them and why the others
/// do not.
const SHAPE_KEYS: &[(&[&str], &[&str], &str)] = &[
    (
        &[
            "geometry.hot_arm_length",
            "geometry.hot_arm_width",
            "geometry.cold_arm_length",
            "geometry.cold_arm_width",
            "geometry.flexure_length",
            "geometry.flexure_width",
            "geometry.arm_gap",
        ],
        &["U"],
        "the arm keys are for \"shape\": \"U\"",
    ),
    (
        &["geometry.beam_length"],
        &["line"],
        "it is the anchor-to-anchor length of a line beam; a V or Z beam's length follows from geometry.half_span and geometry.offset, a U's from its arms",
    ),
    (
        &[
            "geometry.shuttle_width",
            "geometry.shuttle_length",
            "geometry.half_span",
            "geometry.offset",
        ],
        &["V", "Z"],
        "it is a key of the V- and Z-shaped actuators",
    ),
    (
        &["geometry.z_shuttle_segment"],
        &["Z"],
        "it is the length L3 of a Z beam's segment at the shuttle (a V beam is straight; varying it would give identical rows)",
    ),
    (
        &["geometry.beam_width"],
        &["V", "Z", "line"],
        "a U-shaped actuator has its arms' widths instead (geometry.hot_arm_width, geometry.cold_arm_width, geometry.flexure_width)",
    ),
    (
        &["geometry.beam_pitch"],
        &["V", "Z", "line"],
        "a U-shaped actuator has one hot and one cold arm, not a row of beams",
    ),
    (
        &["geometry.beam_pairs"],
        &["V", "Z", "line"],
        "a U-shaped actuator is one hot/cold-arm pair (its beam_pairs is 1)",
    ),
];

/// Whether `key` is a key of a design of shape `shape` (the name as in the file); if
/// not, why.
pub(crate) fn shape_has(key: &str, shape: &str) -> Result<(), String> {
    match SHAPE_KEYS.iter().find(|(keys, _, _)| keys.contains(&key)) {
        Some((_, shapes, why)) if !shapes.contains(&shape) => Err(format!(
            "the base design is \"{shape}\"-shaped, which has no {key}: {why}"
        )),
        _ => Ok(()),
    }
}

/// The typed setter of `key`, if it has one.
pub(crate) fn setter(key: &str) -> Option<Setter> {
    SETTERS.iter().find(|(k, _)| *k == key).map(|&(_, s)| s)
}

/// Largest count a `Count` key takes from a number.
const MAX_COUNT: f64 = u32::MAX as f64;

impl Setter {
    /// Writes `v` (a count must be a whole number ≥ 0; the range is checked by the
    /// parameters' validation).
    pub(crate) fn set(self, p: &mut Params, v: f64) -> Result<(), String> {
        match self {
            Self::Number(f) => *f(p) = v,
            Self::Optional(f) => *f(p) = Some(v),
            Self::Current => {
                p.drive.voltage = 0.0;
                p.drive.current = Some(v);
            }
            Self::Voltage => {
                p.drive.current = None;
                p.drive.voltage = v;
            }
            Self::Count(f) => {
                if !(v.fract() == 0.0 && (0.0..=MAX_COUNT).contains(&v)) {
                    return Err(format!("takes a whole number, not {v}"));
                }
                *f(p) = v as u32;
            }
        }
        Ok(())
    }

    /// Whether the key takes whole numbers only.
    pub(crate) fn is_count(self) -> bool {
        matches!(self, Self::Count(_))
    }
}

/// A continuous numeric key of the parameter file, checked against a base design: what a
/// fit varies. Built by [`NumberKey::new`]; counts (`geometry.beam_pairs`), enums and
/// keys the base's shape lacks are refused with a message naming the key.
#[derive(Debug, Clone, Copy)]
pub struct NumberKey {
    setter: Setter,
}

impl NumberKey {
    /// The key `key` of designs like `base`.
    pub fn new(key: &str, base: &Params) -> Result<Self, String> {
        shape_has(key, base.geometry.shape.name())?;
        match setter(key) {
            Some(s) if s.is_count() => Err(format!(
                "`{key}` is a count (a whole number), which a fit does not vary"
            )),
            Some(setter) => Ok(Self { setter }),
            None => {
                let tree = serde_json::to_value(base).map_err(|e| e.to_string())?;
                let pointer = format!("/{}", key.replace('.', "/"));
                match tree.pointer(&pointer) {
                    Some(v) => Err(format!("`{key}` is not a number (it is {v})")),
                    None => Err(format!(
                        "unknown key `{key}`: not a numeric key of the parameter file"
                    )),
                }
            }
        }
    }

    /// Writes `v` into `p`.
    pub fn set(&self, p: &mut Params, v: f64) -> Result<(), String> {
        self.setter.set(p, v)
    }

    /// The value in `p`, if it has one (an optional key or a law the laws' preset
    /// gives may have none here; see [`Params::laws`]).
    pub fn get(&self, p: &Params) -> Option<f64> {
        let mut q = p.clone();
        match self.setter {
            Setter::Number(f) => Some(*f(&mut q)),
            Setter::Optional(f) => *f(&mut q),
            Setter::Count(f) => Some(f64::from(*f(&mut q))),
            Setter::Current => p.drive.current,
            Setter::Voltage => p.drive.current.is_none().then_some(p.drive.voltage),
        }
    }
}

/// Writes `value` at the dotted `key` of a parameter tree (the path of
/// `etact summary --set KEY=VALUE`).
/// `drive.voltage` and `drive.current` replace each other, as with `--set`'s `null`.
pub(crate) fn set_json(tree: &mut Value, key: &str, value: &Value) -> Result<(), String> {
    let other = match key {
        "drive.voltage" => Some("current"),
        "drive.current" => Some("voltage"),
        _ => None,
    };
    if let Some(d) = other.and(tree.get_mut("drive").and_then(Value::as_object_mut)) {
        d.remove(other.expect("matched above"));
    }
    let assignment = format!("{key}={value}");
    etact::actuator::apply_override(tree, &assignment).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The four shapes' benchmark designs, and one driven by a current with laws.
    fn bases() -> Vec<Params> {
        let mut laws = Params::paper_v();
        laws.drive.voltage = 0.0;
        laws.drive.current = Some(2e-3);
        laws.environment.quality_factor = Some(100.0);
        laws.environment.heat_transfer_coefficient = Some(1e3);
        laws.material.temperature_dependence = Some(etact::actuator::laws::TemperatureDependence {
            resistivity_tcr: Some(1e-3),
            resistivity_tcr2: Some(1e-7),
            conductivity_exponent: Some(1.3),
            specific_heat_exponent: Some(0.25),
            air_conductivity_exponent: Some(0.8),
            ..Default::default()
        });
        vec![
            Params::paper_v(),
            Params::paper_z(),
            Params::line_beam(),
            Params::u_benchmark(),
            laws,
        ]
    }

    /// Every typed setter gives the parameters the JSON path gives, on every shape that
    /// has the key.
    #[test]
    fn setters_agree_with_the_json_path() {
        let mut checked = 0;
        for base in bases() {
            let tree = serde_json::to_value(&base).unwrap();
            for &(key, s) in SETTERS {
                if shape_has(key, base.geometry.shape.name()).is_err() {
                    continue;
                }
                let v = if s.is_count() { 3.0 } else { 1.234_567e-5 };
                let mut typed = base.clone();
                s.set(&mut typed, v).unwrap();
                let mut t = tree.clone();
                let value = if s.is_count() {
                    Value::from(3)
                } else {
                    Value::from(v)
                };
                set_json(&mut t, key, &value).unwrap();
                let parsed: Params = serde_json::from_value(t).unwrap();
                assert_eq!(typed, parsed, "{key}");
                checked += 1;
            }
        }
        assert!(checked > 4 * 20, "only {checked} setters checked");
    }

    /// Every number of the parameter file has a typed setter, on every shape, and
    /// every key of a shape is one `shape_has` gives it.
    #[test]
    fn every_numeric_leaf_has_a_setter() {
        fn leaves(prefix: &str, v: &Value, out: &mut Vec<String>) {
            for (name, x) in v.as_object().unwrap() {
                let key = format!("{prefix}{name}");
                if x.is_number() {
                    out.push(key);
                } else if x.is_object() {
                    leaves(&format!("{key}."), x, out);
                }
            }
        }
        for base in bases() {
            let mut keys = Vec::new();
            leaves("", &serde_json::to_value(&base).unwrap(), &mut keys);
            for key in keys {
                assert!(setter(&key).is_some(), "{key} has no typed setter");
                let shape = base.geometry.shape.name();
                // A U's file holds beam_pairs = 1, the only value it takes.
                if !(shape == "U" && key == "geometry.beam_pairs") {
                    assert!(shape_has(&key, shape).is_ok(), "{key} on {shape}");
                }
            }
        }
    }

    #[test]
    fn shapes_refuse_the_keys_of_others() {
        let e = shape_has("geometry.hot_arm_length", "V").unwrap_err();
        assert!(e.contains("\"V\"-shaped") && e.contains("\"U\""), "{e}");
        assert!(shape_has("geometry.half_span", "U").is_err());
        assert!(shape_has("geometry.beam_length", "Z").is_err());
        assert!(shape_has("geometry.beam_width", "U").is_err());
        let e = shape_has("geometry.beam_pairs", "U").unwrap_err();
        assert!(e.contains("one hot/cold-arm pair"), "{e}");
        assert!(shape_has("geometry.beam_length", "line").is_ok());
    }

    /// The current replaces the voltage and back.
    #[test]
    fn drive_setters_switch_the_drive() {
        let mut p = Params::paper_v();
        setter("drive.current").unwrap().set(&mut p, 1e-3).unwrap();
        assert_eq!((p.drive.voltage, p.drive.current), (0.0, Some(1e-3)));
        p.validate().unwrap();
        setter("drive.voltage").unwrap().set(&mut p, 2.0).unwrap();
        assert_eq!((p.drive.voltage, p.drive.current), (2.0, None));
    }

    #[test]
    fn counts_refuse_fractions() {
        let mut p = Params::paper_v();
        let s = setter("geometry.beam_pairs").unwrap();
        assert!(s.set(&mut p, 2.5).is_err());
        s.set(&mut p, 4.0).unwrap();
        assert_eq!(p.geometry.beam_pairs, 4);
    }
}
