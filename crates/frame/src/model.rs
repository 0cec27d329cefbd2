//! Mesh, element matrices and the linear direct-stiffness solution.

use nalgebra::{DMatrix, DVector, Matrix6, Vector6};
use serde::Serialize;

use etact_actuator::{Design, Shape};

use crate::error::FrameError;

/// Five-point Gauss–Legendre abscissae on \[−1, 1\] (exact for polynomials of degree 9).
const GAUSS_X: [f64; 5] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683,
    0.0,
    0.538_469_310_105_683,
    0.906_179_845_938_664,
];
/// Five-point Gauss–Legendre weights.
const GAUSS_W: [f64; 5] = [
    0.236_926_885_056_189,
    0.478_628_670_499_366,
    0.568_888_888_888_889,
    0.478_628_670_499_366,
    0.236_926_885_056_189,
];

/// Options of the frame model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameOptions {
    /// Number of Euler–Bernoulli elements in each straight segment of the beam, in
    /// \[1, 200\] (the matrices are stored dense).
    /// Cubic elements are exact for end loads, so the linear solution does not depend on
    /// it; the co-rotational solution converges as it grows.
    pub elements_per_segment: usize,
    /// Impose the shuttle's own thermal expansion at the beams' shuttle ends (the paper
    /// neglects it). See [`FrameModel::shuttle_end_shift`].
    pub shuttle_expansion: bool,
    /// Load steps of the nonlinear solution (≥ 1).
    pub load_steps: usize,
    /// Relative residual tolerance of Newton's iteration (in (0, 1e-3]).
    pub tolerance: f64,
    /// Largest number of Newton iterations per load step (≥ 1).
    pub max_iterations: usize,
}

impl Default for FrameOptions {
    fn default() -> Self {
        Self {
            elements_per_segment: 16,
            shuttle_expansion: false,
            load_steps: 20,
            tolerance: 1e-10,
            max_iterations: 50,
        }
    }
}

impl FrameOptions {
    /// Checks every option against its valid range.
    pub fn validate(&self) -> Result<(), FrameError> {
        if !(1..=200).contains(&self.elements_per_segment) {
            return Err(FrameError::InvalidOption {
                name: "elements_per_segment",
                value: self.elements_per_segment as f64,
                range: "[1, 200]",
            });
        }
        if !(1..=100_000).contains(&self.load_steps) {
            return Err(FrameError::InvalidOption {
                name: "load_steps",
                value: self.load_steps as f64,
                range: "[1, 100000]",
            });
        }
        if !(self.tolerance > 0.0 && self.tolerance <= 1e-3) {
            return Err(FrameError::InvalidOption {
                name: "tolerance",
                value: self.tolerance,
                range: "(0, 1e-3]",
            });
        }
        if !(1..=10_000).contains(&self.max_iterations) {
            return Err(FrameError::InvalidOption {
                name: "max_iterations",
                value: self.max_iterations as f64,
                range: "[1, 10000]",
            });
        }
        Ok(())
    }
}

/// One straight two-node frame element.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Element {
    /// Index of the beam segment it belongs to (0 at the anchor).
    pub segment: usize,
    /// Arc position of its start \[m\].
    pub s_start: f64,
    /// Arc position of its end \[m\].
    pub s_end: f64,
    /// Undeformed length L_e \[m\].
    pub length: f64,
    /// Direction cosine cos β0 of its axis with the span x.
    pub cos: f64,
    /// Direction sine sin β0 (towards the output direction y).
    pub sin: f64,
}

/// Temperature rise of the beam elements and of the shuttle, the thermal load of a frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameField {
    /// Mean rise ΔT_e of each element over its length \[K\], from the anchor.
    pub element_rise: Vec<f64>,
    /// Mean rise of the shuttle ΔT_s \[K\] (used only with the shuttle expansion).
    pub shuttle_mean_rise: f64,
}

/// Axial force and bending moments of one element.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ElementForces {
    /// Axial force N \[N\], tension positive (constant along the element).
    pub axial: f64,
    /// Bending moment at the element's start \[N·m\] (counter-clockwise positive on the
    /// face looking towards the shuttle).
    pub moment_start: f64,
    /// Bending moment at the element's end \[N·m\], same convention.
    pub moment_end: f64,
}

/// Result of a frame solution. Forces and stiffness are for the whole actuator (2m beams
/// in parallel); internal forces are those of one beam.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrameResult {
    /// Shuttle displacement y along the output direction under the load P \[m\].
    pub displacement: f64,
    /// Free shuttle displacement y_free (P = 0) \[m\].
    pub free_displacement: f64,
    /// Blocked force F_b \[N\]: the force on the shuttle held at y = 0 (no load).
    pub blocked_force: f64,
    /// Output stiffness K = dF/dy of the whole actuator at the solved state \[N/m\]
    /// (the tangent stiffness for the nonlinear solution).
    pub stiffness: f64,
    /// External load P on the shuttle opposing the motion \[N\] (whole actuator).
    pub load: f64,
    /// Imposed inward shift of each beam's shuttle end along the span \[m\] (0 without the
    /// shuttle expansion).
    pub shuttle_end_shift: f64,
    /// Largest compressive axial force of one beam at the solved state \[N\] (compression
    /// positive; negative if the whole beam is in tension).
    pub axial_force: f64,
    /// Largest compressive axial force of one beam when blocked (y = 0) \[N\].
    pub blocked_axial_force: f64,
    /// Largest |M| of one beam at the solved state \[N·m\].
    pub max_moment: f64,
    /// Euler load of one beam as a clamped–guided column, P_cr = π²EI/Lb² \[N\].
    pub euler_load: f64,
    /// axial_force / P_cr at the solved state (> 1: beyond the Euler load).
    pub buckling_ratio: f64,
    /// blocked_axial_force / P_cr.
    pub blocked_buckling_ratio: f64,
    /// Internal forces of each element of one beam at the solved state, from the anchor.
    pub elements: Vec<ElementForces>,
    /// Internal forces of each element of one beam with the shuttle blocked (y = 0).
    pub blocked_elements: Vec<ElementForces>,
}

/// The frame model of one beam of a design.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameModel {
    pub(crate) options: FrameOptions,
    /// Node coordinates (x along the span, y along the output direction) \[m\].
    pub(crate) nodes: Vec<[f64; 2]>,
    pub(crate) elements: Vec<Element>,
    /// E·A \[N\].
    pub(crate) ea: f64,
    /// E·I \[N·m²\].
    pub(crate) ei: f64,
    /// α \[1/K\].
    pub(crate) alpha: f64,
    /// Number of beams 2m.
    pub(crate) beams: f64,
    /// Beam length Lb \[m\].
    pub(crate) beam_length: f64,
    /// Shuttle length Ls \[m\].
    pub(crate) shuttle_length: f64,
    /// External load P of the design \[N\].
    pub(crate) design_load: f64,
}

impl FrameModel {
    /// Builds the mesh of one beam of the design: V, one inclined segment (0,0)→(L0,L2);
    /// Z, (0,0)→(L1,0)→(L1,L2)→(L0,L2). Each segment is split into
    /// `elements_per_segment` equal elements. E, b and h0 come from the design:
    /// A = b·h0, I = b·h0³/12 (bending in the plane, about the thickness axis).
    pub fn new(design: &Design, options: &FrameOptions) -> Result<Self, FrameError> {
        options.validate()?;
        let g = &design.params.geometry;
        let mat = &design.params.material;
        let l0 = g.half_span;
        let l2 = g.offset;
        let corners: Vec<[f64; 2]> = match g.shape {
            Shape::V => vec![[0.0, 0.0], [l0, l2]],
            Shape::Z => {
                let l1 = design.segments[0].length();
                vec![[0.0, 0.0], [l1, 0.0], [l1, l2], [l0, l2]]
            }
        };
        let n = options.elements_per_segment;
        let mut nodes = vec![corners[0]];
        let mut elements = Vec::with_capacity(n * design.segments.len());
        for (k, seg) in design.segments.iter().enumerate() {
            let a = corners[k];
            let b = corners[k + 1];
            let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
            let chord = dx.hypot(dy);
            let (cos, sin) = (dx / chord, dy / chord);
            for j in 0..n {
                let t1 = (j + 1) as f64 / n as f64;
                let end = if j + 1 == n {
                    b
                } else {
                    [a[0] + t1 * dx, a[1] + t1 * dy]
                };
                let s0 = seg.start + seg.length() * j as f64 / n as f64;
                let s1 = if j + 1 == n {
                    seg.end
                } else {
                    seg.start + seg.length() * t1
                };
                let prev = *nodes.last().expect("at least the anchor node");
                elements.push(Element {
                    segment: k,
                    s_start: s0,
                    s_end: s1,
                    length: (end[0] - prev[0]).hypot(end[1] - prev[1]),
                    cos,
                    sin,
                });
                nodes.push(end);
            }
        }
        let e = mat.youngs_modulus;
        Ok(Self {
            options: options.clone(),
            nodes,
            elements,
            ea: e * design.beam_area,
            ei: e * g.thickness * g.beam_width.powi(3) / 12.0,
            alpha: mat.expansion_coefficient,
            beams: 2.0 * design.beam_pairs(),
            beam_length: design.beam_length,
            shuttle_length: design.shuttle_length,
            design_load: design.params.drive.load_force,
        })
    }

    /// The options the model was built with.
    pub fn options(&self) -> &FrameOptions {
        &self.options
    }

    /// Elements of one beam, from the anchor.
    pub fn elements(&self) -> &[Element] {
        &self.elements
    }

    /// Node coordinates \[m\] (x along the span, y along the output direction).
    pub fn nodes(&self) -> &[[f64; 2]] {
        &self.nodes
    }

    /// External load P of the design (`drive.load_force`) \[N\].
    pub fn design_load(&self) -> f64 {
        self.design_load
    }

    /// Euler load of one beam as a clamped–guided column \[N\].
    ///
    /// A column clamped at one end and guided at the other (no rotation, free to sway
    /// across its axis) buckles in the half-wave w = (1 − cos(πs/L))/2, effective length
    /// factor K = 1: P_cr = π²EI/(K·Lb)² = π²EI/Lb². The arc length Lb is used for Z
    /// beams too (conservative: their column L1 ∪ L3 is L0 < Lb long).
    pub fn euler_load(&self) -> f64 {
        std::f64::consts::PI.powi(2) * self.ei / self.beam_length.powi(2)
    }

    /// Thermal field from a rise function of the arc position s from the anchor, ΔT(s)
    /// \[K\], averaged over each element by 5-point Gauss–Legendre quadrature, and the
    /// shuttle's mean rise \[K\].
    pub fn field(&self, rise: impl Fn(f64) -> f64, shuttle_mean_rise: f64) -> FrameField {
        let element_rise = self
            .elements
            .iter()
            .map(|el| {
                let mid = 0.5 * (el.s_start + el.s_end);
                let half = 0.5 * (el.s_end - el.s_start);
                GAUSS_X
                    .iter()
                    .zip(GAUSS_W)
                    .map(|(x, w)| w * rise(mid + half * x))
                    .sum::<f64>()
                    * 0.5
            })
            .collect();
        FrameField {
            element_rise,
            shuttle_mean_rise,
        }
    }

    /// A uniform rise ΔT of the beam \[K\] and a shuttle mean rise \[K\].
    pub fn uniform_field(&self, rise: f64, shuttle_mean_rise: f64) -> FrameField {
        FrameField {
            element_rise: vec![rise; self.elements.len()],
            shuttle_mean_rise,
        }
    }

    /// Inward shift of each beam's shuttle end along the span from the shuttle's own
    /// expansion \[m\]: δs = α·ΔT_s·Ls/2 (0 if the option is off).
    ///
    /// The shuttle lies on the current path between the two beam sets, its length Ls along
    /// the span x. Heated by ΔT_s on average, it grows by α·ΔT_s·Ls, symmetrically about
    /// its centre, so each beam's shuttle end moves by α·ΔT_s·Ls/2 towards its own anchor.
    /// That shortens the anchor–shuttle distance, as an extra elongation of the beam would.
    /// The shuttle's expansion across the span (along y, over its width h1) only shifts
    /// the beam ends of each side relative to one another; it is neglected, as is any
    /// bending of the shuttle (taken rigid).
    pub fn shuttle_end_shift(&self, field: &FrameField) -> f64 {
        if self.options.shuttle_expansion {
            self.alpha * field.shuttle_mean_rise * 0.5 * self.shuttle_length
        } else {
            0.0
        }
    }

    /// Checks a field and a load before a solve.
    pub(crate) fn check_inputs(&self, field: &FrameField, load: f64) -> Result<(), FrameError> {
        if !load.is_finite() {
            return Err(FrameError::InvalidOption {
                name: "load",
                value: load,
                range: "finite",
            });
        }
        self.check_field(field)
    }

    pub(crate) fn check_field(&self, field: &FrameField) -> Result<(), FrameError> {
        if field.element_rise.len() != self.elements.len() {
            return Err(FrameError::RiseCount {
                expected: self.elements.len(),
                got: field.element_rise.len(),
            });
        }
        for (element, &value) in field.element_rise.iter().enumerate() {
            if !value.is_finite() {
                return Err(FrameError::NonFiniteRise { element, value });
            }
        }
        if !field.shuttle_mean_rise.is_finite() {
            return Err(FrameError::NonFiniteRise {
                element: self.elements.len(),
                value: field.shuttle_mean_rise,
            });
        }
        Ok(())
    }

    /// Number of degrees of freedom (u, v, φ per node).
    pub(crate) fn dofs(&self) -> usize {
        3 * self.nodes.len()
    }

    /// Index of the tip's v (free, output direction).
    pub(crate) fn tip_v(&self) -> usize {
        self.dofs() - 2
    }

    /// Constrained degrees of freedom: the anchor (u, v, φ) and the guided tip (u, φ);
    /// with `blocked`, the tip's v too.
    pub(crate) fn constrained(&self, blocked: bool) -> Vec<usize> {
        let n = self.dofs();
        let mut c = vec![0, 1, 2, n - 3, n - 1];
        if blocked {
            c.push(n - 2);
        }
        c.sort_unstable();
        c
    }

    pub(crate) fn free(&self, blocked: bool) -> Vec<usize> {
        let c = self.constrained(blocked);
        (0..self.dofs()).filter(|i| !c.contains(i)).collect()
    }

    /// Transformation local = T·global of one element, with rows (u, v, φ) per node.
    pub(crate) fn transform(el: &Element) -> Matrix6<f64> {
        let (c, s) = (el.cos, el.sin);
        let mut t = Matrix6::zeros();
        for k in [0, 3] {
            t[(k, k)] = c;
            t[(k, k + 1)] = s;
            t[(k + 1, k)] = -s;
            t[(k + 1, k + 1)] = c;
            t[(k + 2, k + 2)] = 1.0;
        }
        t
    }

    /// Local stiffness of an Euler–Bernoulli element with axial and bending stiffness.
    fn local_stiffness(&self, l: f64) -> Matrix6<f64> {
        let a = self.ea / l;
        let b12 = 12.0 * self.ei / l.powi(3);
        let b6 = 6.0 * self.ei / l.powi(2);
        let b4 = 4.0 * self.ei / l;
        let b2 = 2.0 * self.ei / l;
        Matrix6::from_row_slice(&[
            a, 0.0, 0.0, -a, 0.0, 0.0, //
            0.0, b12, b6, 0.0, -b12, b6, //
            0.0, b6, b4, 0.0, -b6, b2, //
            -a, 0.0, 0.0, a, 0.0, 0.0, //
            0.0, -b12, -b6, 0.0, b12, -b6, //
            0.0, b6, b2, 0.0, -b6, b4,
        ])
    }

    /// Global stiffness matrix K of one beam (undeformed geometry).
    pub(crate) fn stiffness_matrix(&self) -> DMatrix<f64> {
        let n = self.dofs();
        let mut k = DMatrix::zeros(n, n);
        for (e, el) in self.elements.iter().enumerate() {
            let t = Self::transform(el);
            let kg = t.transpose() * self.local_stiffness(el.length) * t;
            add_block(&mut k, e, &kg);
        }
        k
    }

    /// Equivalent nodal forces of the thermal strain α·ΔT_e: in local axes
    /// EA·α·ΔT_e·(−1, 0, 0, 1, 0, 0). Only an element's mean rise enters, because the
    /// axial strain of the element is constant.
    fn thermal_vector(&self, field: &FrameField) -> DVector<f64> {
        let mut f = DVector::zeros(self.dofs());
        for (e, el) in self.elements.iter().enumerate() {
            let p = self.ea * self.alpha * field.element_rise[e];
            let local = Vector6::new(-p, 0.0, 0.0, p, 0.0, 0.0);
            let g = Self::transform(el).transpose() * local;
            for i in 0..6 {
                f[3 * e + i] += g[i];
            }
        }
        f
    }

    /// Solves K_ff·u_f = f_f − K_fc·u_c for the given prescribed values.
    fn solve_constrained(
        &self,
        k: &DMatrix<f64>,
        f: &DVector<f64>,
        prescribed: &[(usize, f64)],
        blocked: bool,
        stage: &'static str,
    ) -> Result<DVector<f64>, FrameError> {
        let free = self.free(blocked);
        let mut u = DVector::zeros(self.dofs());
        for &(i, v) in prescribed {
            u[i] = v;
        }
        let kff = DMatrix::from_fn(free.len(), free.len(), |i, j| k[(free[i], free[j])]);
        let ku = k * &u;
        let rhs = DVector::from_fn(free.len(), |i, _| f[free[i]] - ku[free[i]]);
        let sol = band_solve(&kff, &rhs, HALF_BAND).ok_or(FrameError::Singular { stage })?;
        for (i, &d) in free.iter().enumerate() {
            u[d] = sol[i];
        }
        Ok(u)
    }

    /// Internal forces of each element for the nodal displacements u.
    fn element_forces(&self, u: &DVector<f64>, field: &FrameField) -> Vec<ElementForces> {
        self.elements
            .iter()
            .enumerate()
            .map(|(e, el)| {
                let ue = Vector6::from_fn(|i, _| u[3 * e + i]);
                let p = self.ea * self.alpha * field.element_rise[e];
                let fl = self.local_stiffness(el.length) * (Self::transform(el) * ue)
                    - Vector6::new(-p, 0.0, 0.0, p, 0.0, 0.0);
                ElementForces {
                    axial: fl[3],
                    moment_start: -fl[2],
                    moment_end: fl[5],
                }
            })
            .collect()
    }

    /// Linear solution (small displacements, undeformed geometry) for a thermal field and
    /// an external load P on the whole actuator, opposing the motion \[N\] (each beam
    /// carries P/(2m) at its tip, along −y).
    ///
    /// The free displacement, the stiffness and the blocked force are three separate
    /// solves (thermal load; unit tip force; thermal load with the tip held at y = 0), so
    /// that F_b = K·y_free is a check, not an identity of the code.
    pub fn solve_linear(&self, field: &FrameField, load: f64) -> Result<FrameResult, FrameError> {
        self.check_inputs(field, load)?;
        let k = self.stiffness_matrix();
        let n = self.dofs();
        let tip_u = n - 3;
        let tip_v = self.tip_v();
        let shift = self.shuttle_end_shift(field);
        let prescribed = [(tip_u, -shift)];
        let f_th = self.thermal_vector(field);

        let u_free = self.solve_constrained(&k, &f_th, &prescribed, false, "free displacement")?;
        let mut f_unit = DVector::zeros(n);
        f_unit[tip_v] = 1.0;
        let u_unit = self.solve_constrained(&k, &f_unit, &[], false, "stiffness")?;
        let beam_stiffness = 1.0 / u_unit[tip_v];
        let u_blocked = self.solve_constrained(&k, &f_th, &prescribed, true, "blocked force")?;
        let reaction = (&k * &u_blocked - &f_th)[tip_v];

        let per_beam = load / self.beams;
        let u = &u_free - &u_unit * per_beam;
        let elements = self.element_forces(&u, field);
        let blocked = self.element_forces(&u_blocked, field);
        Ok(self.result(
            u[tip_v],
            u_free[tip_v],
            -reaction * self.beams,
            beam_stiffness * self.beams,
            load,
            shift,
            elements,
            blocked,
        ))
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn result(
        &self,
        displacement: f64,
        free_displacement: f64,
        blocked_force: f64,
        stiffness: f64,
        load: f64,
        shift: f64,
        elements: Vec<ElementForces>,
        blocked: Vec<ElementForces>,
    ) -> FrameResult {
        let compression =
            |f: &[ElementForces]| f.iter().map(|e| -e.axial).fold(f64::NEG_INFINITY, f64::max);
        let axial_force = compression(&elements);
        let blocked_axial_force = compression(&blocked);
        let max_moment = elements
            .iter()
            .map(|e| e.moment_start.abs().max(e.moment_end.abs()))
            .fold(0.0, f64::max);
        let euler_load = self.euler_load();
        FrameResult {
            displacement,
            free_displacement,
            blocked_force,
            stiffness,
            load,
            shuttle_end_shift: shift,
            axial_force,
            blocked_axial_force,
            max_moment,
            euler_load,
            buckling_ratio: axial_force / euler_load,
            blocked_buckling_ratio: blocked_axial_force / euler_load,
            elements,
            blocked_elements: blocked,
        }
    }
}

/// Half-bandwidth of the reduced matrices: the dofs of one node couple only to those of
/// its neighbours, at most 5 positions away in node order.
pub(crate) const HALF_BAND: usize = 5;

/// Solves A·x = b for a matrix with half-bandwidth `hb` by Gaussian elimination within
/// the band, O(n·hb²). Without pivoting; if a pivot is small (|a_kk| ≤ 1e-13·max|a_k·|),
/// falls back to the dense LU with partial pivoting. `None` if A is singular.
pub(crate) fn band_solve(a: &DMatrix<f64>, b: &DVector<f64>, hb: usize) -> Option<DVector<f64>> {
    let n = b.len();
    let mut m = a.clone();
    let mut x = b.clone();
    for k in 0..n {
        let end = (k + hb + 1).min(n);
        let row_max = (k..end).fold(0.0_f64, |r, j| r.max(m[(k, j)].abs()));
        let piv = m[(k, k)];
        if piv.is_nan() || piv.abs() <= 1e-13 * row_max {
            return a.clone().lu().solve(b);
        }
        for i in (k + 1)..end {
            let f = m[(i, k)] / piv;
            if f == 0.0 {
                continue;
            }
            for j in k..end {
                m[(i, j)] -= f * m[(k, j)];
            }
            x[i] -= f * x[k];
        }
    }
    for k in (0..n).rev() {
        let end = (k + hb + 1).min(n);
        let mut v = x[k];
        for j in (k + 1)..end {
            v -= m[(k, j)] * x[j];
        }
        x[k] = v / m[(k, k)];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Adds a 6×6 element block for element e (nodes e, e+1) into the global matrix.
pub(crate) fn add_block(k: &mut DMatrix<f64>, e: usize, block: &Matrix6<f64>) {
    for i in 0..6 {
        for j in 0..6 {
            k[(3 * e + i, 3 * e + j)] += block[(i, j)];
        }
    }
}
