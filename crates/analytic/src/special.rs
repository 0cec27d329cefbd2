//! Elementary functions in forms that stay accurate for r → 0 (vacuum limit) and do not
//! overflow for large arguments (long beams in air). Every exponential here has a
//! non-positive argument.

/// sinh(A)·sinh(B)/cosh(A + B) for A, B ≥ 0.
pub(crate) fn sinh_sinh_over_cosh(a: f64, b: f64) -> f64 {
    let ea = (-2.0 * a).exp_m1();
    let eb = (-2.0 * b).exp_m1();
    ea * eb / (2.0 * (1.0 + (-2.0 * (a + b)).exp()))
}

/// tanh(z)/z, with the value 1 at z = 0.
pub(crate) fn tanhc(z: f64) -> f64 {
    if z.abs() < 1e-8 {
        1.0 - z * z / 3.0
    } else {
        z.tanh() / z
    }
}

/// z/tanh(z), with the value 1 at z = 0.
pub(crate) fn z_coth_z(z: f64) -> f64 {
    if z.abs() < 1e-8 {
        1.0 + z * z / 3.0
    } else {
        z / z.tanh()
    }
}

/// (1 − tanh(z)/z)/z², with the value 1/3 at z = 0.
pub(crate) fn one_minus_tanhc_over_z2(z: f64) -> f64 {
    if z.abs() < 0.1 {
        // Maclaurin series of (1 − tanh z / z)/z²; the first omitted term is below
        // 1.5e-3·z^12 < 1.5e-15 for |z| < 0.1.
        let z2 = z * z;
        1.0 / 3.0
            + z2 * (-2.0 / 15.0
                + z2 * (17.0 / 315.0
                    + z2 * (-62.0 / 2835.0
                        + z2 * (1382.0 / 155_925.0 + z2 * (-21_844.0 / 6_081_075.0)))))
    } else {
        (1.0 - z.tanh() / z) / (z * z)
    }
}

/// (sinh(z) − z)/z³, with the value 1/6 at z = 0.
pub(crate) fn sinh_minus_z_over_z3(z: f64) -> f64 {
    if z.abs() < 0.1 {
        // Series Σ z^{2j}/(2j+3)!; first omitted term z^8/11! < 3e-16 for |z| < 0.1.
        let z2 = z * z;
        1.0 / 6.0 + z2 * (1.0 / 120.0 + z2 * (1.0 / 5040.0 + z2 * (1.0 / 362_880.0)))
    } else {
        (z.sinh() - z) / (z * z * z)
    }
}

/// sinh(z)/z, with the value 1 at z = 0.
pub(crate) fn sinhc(z: f64) -> f64 {
    if z.abs() < 1e-8 {
        1.0 + z * z / 6.0
    } else {
        z.sinh() / z
    }
}

/// sinh(r·s)/sinh(r·L) for 0 ≤ s ≤ L (s/L when r = 0).
pub(crate) fn sinh_ratio(r: f64, s: f64, l: f64) -> f64 {
    if r == 0.0 {
        return s / l;
    }
    (-r * (l - s)).exp() * (-2.0 * r * s).exp_m1() / (-2.0 * r * l).exp_m1()
}

/// cosh(r·y)/cosh(r·a) for |y| ≤ a.
pub(crate) fn cosh_ratio(r: f64, y: f64, a: f64) -> f64 {
    let y = y.abs();
    (-r * (a - y)).exp() * (1.0 + (-2.0 * r * y).exp()) / (1.0 + (-2.0 * r * a).exp())
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn series_branches_join_smoothly() {
        // At the switch-over point the series and the direct formula must agree to the
        // accuracy of the direct formula there (it loses ~3 digits to cancellation).
        for z in [0.0999999f64, 0.1] {
            let direct = (1.0 - z.tanh() / z) / (z * z);
            assert_relative_eq!(one_minus_tanhc_over_z2(z), direct, max_relative = 1e-12);
            let direct = (z.sinh() - z) / (z * z * z);
            assert_relative_eq!(sinh_minus_z_over_z3(z), direct, max_relative = 1e-12);
        }
    }

    #[test]
    fn stable_forms_match_naive_where_naive_is_good() {
        for (a, b) in [(0.3f64, 0.7f64), (2.0, 1.0), (5.0, 0.01)] {
            let naive = a.sinh() * b.sinh() / (a + b).cosh();
            assert_relative_eq!(sinh_sinh_over_cosh(a, b), naive, max_relative = 1e-13);
        }
        let (r, s, l) = (3.0e3, 50e-6, 180e-6);
        assert_relative_eq!(
            sinh_ratio(r, s, l),
            (r * s).sinh() / (r * l).sinh(),
            max_relative = 1e-13
        );
        assert_relative_eq!(
            cosh_ratio(r, 10e-6, 30e-6),
            (r * 10e-6).cosh() / (r * 30e-6).cosh(),
            max_relative = 1e-13
        );
    }

    #[test]
    fn no_overflow_for_huge_arguments() {
        assert!(sinh_sinh_over_cosh(800.0, 900.0).is_finite());
        assert_relative_eq!(sinh_sinh_over_cosh(800.0, 900.0), 0.5, max_relative = 1e-15);
        assert!(sinh_ratio(1e6, 0.5e-3, 1e-3).is_finite());
        assert!(cosh_ratio(1e6, 0.2e-3, 1e-3).is_finite());
        assert!(one_minus_tanhc_over_z2(1e3).is_finite());
    }
}
