//! The steady state ŵ(x) of the heating process, exactly.
//!
//! Eq. (7) with the boundary and continuity conditions of Table 1. In each segment the
//! rise w solves `w'' − r²w = −q/k`; vacuum (r = 0) gives the piecewise quadratic of
//! eq. (11), air the piecewise exponential of eq. (12). By symmetry only the left half is
//! needed; writing each segment's solution as the particular solution that vanishes at
//! both ends of the segment plus the homogeneous solution that carries the interface
//! rise w_I,
//!
//! ```text
//! beam     w_b(s) = π_b(s) + w_I·sinh(rs)/sinh(rLb),                0 ≤ s ≤ Lb
//! shuttle  w_s(y) = π_s(y + a) + w_I·cosh(ry)/cosh(ra),            |y| ≤ a = Ls/2
//! π(s; ℓ) = (2q/(k r²))·sinh(rs/2)·sinh(r(ℓ−s)/2)/cosh(rℓ/2)     (→ q s(ℓ−s)/(2k))
//! ```
//!
//! the flux condition `w_b'(Lb) = H·w_s'(−a)` gives w_I in closed form:
//!
//! ```text
//! w_I·(r·coth(rLb) + H·r·tanh(ra)) = (q_b·Lb/2k)·tanhc(rLb/2) + H·(q_s·Ls/2k)·tanhc(ra)
//! ```
//!
//! All expressions are evaluated in forms that are exact at r = 0 and free of overflow
//! for large r·L.

use etact_actuator::Design;

use crate::special::{
    cosh_ratio, one_minus_tanhc_over_z2, sinh_minus_z_over_z3, sinh_ratio, sinh_sinh_over_cosh,
    sinhc, tanhc, z_coth_z,
};

/// The exact steady rise of the heating process.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyState {
    lb: f64,
    ls: f64,
    a: f64,
    h: f64,
    r: f64,
    /// q_b/k [K/m²].
    qb_k: f64,
    /// q_s/k [K/m²].
    qs_k: f64,
    /// Rise at the beam–shuttle interfaces w_I [K].
    interface_rise: f64,
}

/// The particular solution π(s) on a segment of length ℓ, zero at both ends.
fn particular(q_k: f64, r: f64, s: f64, len: f64) -> f64 {
    let s = s.clamp(0.0, len);
    if r == 0.0 {
        0.5 * q_k * s * (len - s)
    } else {
        2.0 * q_k / (r * r) * sinh_sinh_over_cosh(0.5 * r * s, 0.5 * r * (len - s))
    }
}

/// ∫ π(s) ds over [s0, s1] ⊂ [0, ℓ].
fn particular_integral(q_k: f64, r: f64, s0: f64, s1: f64, len: f64) -> f64 {
    let half = 0.5 * len;
    let (u0, u1) = (s0 - half, s1 - half);
    let ds = s1 - s0;
    let z = r * half;
    if z <= 20.0 {
        // π = (q/k)(cosh(rℓ/2) − cosh(ru))/(r² cosh(rℓ/2)) split into
        // Δs·(cosh Z − 1)/r² and (Δs − Δsinh/r)/r², each free of cancellation as r → 0.
        let f = |u: f64| u * u * u * sinh_minus_z_over_z3(r * u);
        let c = z.cosh();
        let sc = sinhc(0.5 * z);
        q_k / c * (ds * len * len / 8.0 * sc * sc - (f(u1) - f(u0)))
    } else {
        // Large r·ℓ: the direct form, with sinh(ru)/cosh(Z) evaluated without overflow.
        let ratio = |u: f64| {
            let s = u.signum();
            let au = u.abs();
            s * (-(z - r * au)).exp() * (-(-2.0 * r * au).exp_m1()) / (1.0 + (-2.0 * z).exp())
        };
        q_k / (r * r) * (ds - (ratio(u1) - ratio(u0)) / r)
    }
}

/// ∫ sinh(rs)/sinh(rℓ) ds over [s0, s1] ⊂ [0, ℓ].
fn sinh_ratio_integral(r: f64, s0: f64, s1: f64, len: f64) -> f64 {
    if r == 0.0 {
        return (s1 * s1 - s0 * s0) / (2.0 * len);
    }
    let sigma = 0.5 * (s0 + s1);
    let delta = 0.5 * (s1 - s0);
    // (cosh rs1 − cosh rs0)/(r sinh rℓ) = 2 sinh(rσ) sinh(rδ)/(r sinh rℓ).
    (-r * (len - s1)).exp() * (-2.0 * r * sigma).exp_m1() * (-2.0 * r * delta).exp_m1()
        / (-r * (-2.0 * r * len).exp_m1())
}

impl SteadyState {
    /// The steady state of the design's heating process.
    pub fn new(design: &Design) -> Self {
        let k = design.conductivity();
        let lb = design.beam_length;
        let ls = design.shuttle_length;
        let a = 0.5 * ls;
        let h = design.area_ratio;
        let r = design.r;
        let qb_k = design.q_beam / k;
        let qs_k = design.q_shuttle / k;
        let rhs = 0.5 * qb_k * lb * tanhc(0.5 * r * lb) + h * 0.5 * qs_k * ls * tanhc(r * a);
        let lhs = z_coth_z(r * lb) / lb + h * r * r * a * tanhc(r * a);
        Self {
            lb,
            ls,
            a,
            h,
            r,
            qb_k,
            qs_k,
            interface_rise: rhs / lhs,
        }
    }

    /// Rise at the beam–shuttle interfaces w_I \[K\].
    pub fn interface_rise(&self) -> f64 {
        self.interface_rise
    }

    /// Rise on the left beam at arc position s ∈ \[0, Lb\] from the anchor \[K\].
    pub fn beam_rise(&self, s: f64) -> f64 {
        particular(self.qb_k, self.r, s, self.lb)
            + self.interface_rise * sinh_ratio(self.r, s.clamp(0.0, self.lb), self.lb)
    }

    /// Rise on the shuttle at y ∈ \[−a, a\] from its centre \[K\].
    pub fn shuttle_rise(&self, y: f64) -> f64 {
        let y = y.clamp(-self.a, self.a);
        particular(self.qs_k, self.r, y + self.a, self.ls)
            + self.interface_rise * cosh_ratio(self.r, y, self.a)
    }

    /// Rise at position x along the whole current path, 0 ≤ x ≤ 2Lb + Ls \[K\].
    pub fn rise(&self, x: f64) -> f64 {
        let total = 2.0 * self.lb + self.ls;
        let x = x.clamp(0.0, total);
        if x <= self.lb {
            self.beam_rise(x)
        } else if x < self.lb + self.ls {
            self.shuttle_rise(x - self.lb - self.a)
        } else {
            self.beam_rise(total - x)
        }
    }

    /// Rise at the middle of the shuttle \[K\].
    pub fn shuttle_mid_rise(&self) -> f64 {
        let z = self.r * self.a;
        let centre = if self.r == 0.0 {
            self.qs_k * self.ls * self.ls / 8.0
        } else {
            2.0 * self.qs_k / (self.r * self.r) * sinh_sinh_over_cosh(0.5 * z, 0.5 * z)
        };
        centre + self.interface_rise * cosh_ratio(self.r, 0.0, self.a)
    }

    /// Mean rise over the beam arc interval \[s0, s1\] ⊂ \[0, Lb\] \[K\].
    pub fn beam_interval_mean(&self, s0: f64, s1: f64) -> f64 {
        let s0 = s0.clamp(0.0, self.lb);
        let s1 = s1.clamp(s0, self.lb);
        if s1 <= s0 {
            return self.beam_rise(s0);
        }
        let int = particular_integral(self.qb_k, self.r, s0, s1, self.lb)
            + self.interface_rise * sinh_ratio_integral(self.r, s0, s1, self.lb);
        int / (s1 - s0)
    }

    /// Mean rise of a beam over its whole length (ΔT_ŵ1 of eq. 38) \[K\].
    pub fn beam_mean_rise(&self) -> f64 {
        let z = 0.5 * self.r * self.lb;
        let particular = 0.25 * self.qb_k * self.lb.powi(3) * one_minus_tanhc_over_z2(z);
        let homogeneous = self.interface_rise * 0.5 * self.lb * tanhc(z);
        (particular + homogeneous) / self.lb
    }

    /// Mean rise over the shuttle \[K\].
    pub fn shuttle_mean_rise(&self) -> f64 {
        let int = particular_integral(self.qs_k, self.r, 0.0, self.ls, self.ls)
            + self.interface_rise * 2.0 * self.a * tanhc(self.r * self.a);
        int / self.ls
    }

    /// Gradient of the rise at the left anchor, dw/dx at x = 0 [K/m].
    pub fn anchor_gradient(&self) -> f64 {
        let z = self.r * self.lb;
        // d/ds sinh(rs)/sinh(rLb) at 0 = r/sinh(rLb) = 1/(Lb·sinhc(rLb)).
        let homogeneous = if z > 700.0 {
            0.0
        } else {
            1.0 / (self.lb * sinhc(z))
        };
        0.5 * self.qb_k * self.lb * tanhc(0.5 * z) + self.interface_rise * homogeneous
    }

    /// Area ratio H of the design this steady state belongs to.
    pub fn area_ratio(&self) -> f64 {
        self.h
    }
}
