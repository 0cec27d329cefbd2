//! Closed-form thermomechanics against the printed and reconstructed formulas.

use approx::assert_relative_eq;
use etact_actuator::{Design, Mechanics, Params, ZCompliance};

/// G1 as printed in eq. (42) (checked in PAPER-NOTES against a frame analysis).
fn g1_printed(l1: f64, l2: f64, l3: f64, h0: f64) -> f64 {
    let l0 = l1 + l3;
    let lb = l0 + l2;
    let n1 = 2.0 * l1 * l1 * l3 + l1 * l1 * l2 + 2.0 * l1 * l3 * l3 + l2 * l3 * l3;
    let dz =
        h0 * h0 * l0 * lb + l2 * l2 * (l2 * l2 + 12.0 * l1 * l3 + 4.0 * l1 * l2 + 4.0 * l2 * l3);
    3.0 * l2 * n1 / dz
}

/// The reconstruction of the garbled G2 of eq. (42) given in PAPER-NOTES.
fn g2_reconstructed(l1: f64, l2: f64, l3: f64, h0: f64) -> f64 {
    let l0 = l1 + l3;
    let lb = l0 + l2;
    let n1 = 2.0 * l1 * l1 * l3 + l1 * l1 * l2 + 2.0 * l1 * l3 * l3 + l2 * l3 * l3;
    let dz =
        h0 * h0 * l0 * lb + l2 * l2 * (l2 * l2 + 12.0 * l1 * l3 + 4.0 * l1 * l2 + 4.0 * l2 * l3);
    let h2 = h0 * h0;
    -36.0 * l2 * n1 * n1 / (4.0 * h2 * lb * dz)
        + 4.0 * (l1.powi(3) + 3.0 * (l2 + l3) * l1 * l1 + 3.0 * l1 * l3 * l3 + l3.powi(3))
            / (h2 * l2)
        - 3.0 * (l1 * l1 + 2.0 * l1 * l2 + 2.0 * l1 * l3 + l3 * l3).powi(2) / (h2 * l2 * lb)
}

#[test]
fn castigliano_z_beam_matches_printed_g1_and_reconstructed_g2() {
    // Sweep of Z geometries; EI = E·b·h0³/12, EA = E·b·h0, so that the G formulas
    // (which carry h0² = 12·EI/EA) apply.
    let (e, b) = (160e9, 10e-6);
    for (l1, l2, l3, h0) in [
        (88e-6f64, 4e-6f64, 88e-6f64, 2e-6f64),
        (88e-6, 4e-6, 88e-6, 2e-6),
        (50e-6, 10e-6, 120e-6, 3e-6),
        (150e-6, 2e-6, 20e-6, 1e-6),
        (80e-6, 40e-6, 80e-6, 5e-6),
    ] {
        let ei = e * b * h0.powi(3) / 12.0;
        let ea = e * b * h0;
        let c = ZCompliance::new(l1, l2, l3, ei, ea);
        assert_relative_eq!(c.g1(), g1_printed(l1, l2, l3, h0), max_relative = 1e-12);
        // Compliance along the output = B2/E per beam, B2 = L2(1 + G2)/Ab.
        let expected = l2 * (1.0 + g2_reconstructed(l1, l2, l3, h0)) / (e * b * h0);
        assert_relative_eq!(c.guided_compliance(), expected, max_relative = 1e-9);
    }
}

#[test]
fn v_beam_matches_eq42_form() {
    // B = L0²/(h0² cos⁴θ + L0² sin²θ), y = α·Lb·B·sinθ·ΔT, B2 = B·Lb/Ab,
    // blocked force 2mαE·Ab·sinθ·ΔT.
    let d = Design::new(&Params::paper_v()).unwrap();
    let p = &d.params;
    let mech = Mechanics::closed_form(&d);
    let (l0, h0) = (p.geometry.half_span, p.geometry.beam_width);
    let (s, c) = d.angle.sin_cos();
    let bb = l0 * l0 / (h0 * h0 * c.powi(4) + l0 * l0 * s * s);
    let alpha = p.material.expansion_coefficient;
    let e = p.material.youngs_modulus;
    let dt = 100.0;
    assert_relative_eq!(
        mech.free_displacement(&[dt]),
        alpha * d.beam_length * bb * s * dt,
        max_relative = 1e-13
    );
    let m = d.beam_pairs();
    assert_relative_eq!(
        mech.blocked_force(&[dt]),
        2.0 * m * alpha * e * d.beam_area * s * dt,
        max_relative = 1e-13
    );
    let b2 = bb * d.beam_length / d.beam_area;
    assert_relative_eq!(mech.stiffness, 2.0 * m * e / b2, max_relative = 1e-13);
}

#[test]
fn load_enters_as_in_eqs_42_43() {
    let mut p = Params::paper_z();
    p.drive.load_force = 2e-5;
    let d = Design::new(&p).unwrap();
    let mech = Mechanics::closed_form(&d);
    let rises = [150.0, 300.0, 350.0];
    let free = mech.free_displacement(&rises);
    assert!(free > 0.0);
    assert_relative_eq!(
        mech.displacement(&rises),
        free - 2e-5 / mech.stiffness,
        max_relative = 1e-14
    );
    assert_relative_eq!(
        mech.force(&rises),
        mech.stiffness * free - 2e-5,
        max_relative = 1e-14
    );
    // Z: y = α(ΔT2·L2 + ΔT13·L0·G1) with ΔT13 the length-weighted mean over L1 ∪ L3.
    let l = [88e-6, 4e-6, 88e-6];
    let dt13 = (rises[0] * l[0] + rises[2] * l[2]) / (l[0] + l[2]);
    let g1 = g1_printed(l[0], l[1], l[2], 2e-6);
    let alpha = p.material.expansion_coefficient;
    assert_relative_eq!(
        free,
        alpha * (rises[1] * l[1] + dt13 * 176e-6 * g1),
        max_relative = 1e-12
    );
}
