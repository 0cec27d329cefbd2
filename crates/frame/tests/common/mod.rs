//! Reference problems shared by the test modules.

use etact_actuator::{Design, Medium, Params, Shape};
use etact_analytic::AnalyticModel;

/// The paper's Table 2 design, V or Z, in vacuum or air.
pub fn design(shape: Shape, medium: Medium) -> Design {
    Design::new(&Params::paper_case(shape, medium)).expect("paper case is valid")
}

/// The same design with the external load P [N].
pub fn loaded(shape: Shape, medium: Medium, load: f64) -> Design {
    let mut p = Params::paper_case(shape, medium);
    p.drive.load_force = load;
    Design::new(&p).expect("paper case is valid")
}

/// All four paper cases.
pub fn cases() -> Vec<(Shape, Medium)> {
    vec![
        (Shape::V, Medium::Vacuum),
        (Shape::V, Medium::Air),
        (Shape::Z, Medium::Vacuum),
        (Shape::Z, Medium::Air),
    ]
}

/// Steady analytic field of a design: the model (beam_rise, segment means, shuttle mean).
pub fn steady(design: &Design) -> AnalyticModel {
    AnalyticModel::new(design).expect("analytic model builds")
}

/// Relative difference |a − b| / |b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// Formats numbers in scientific notation for the test logs.
pub fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|x| format!("{x:.3e}")).collect();
    format!("[{}]", parts.join(", "))
}
