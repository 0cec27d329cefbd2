//! Weighted least squares from several starts, and what the optimum says about the
//! parameters: standard errors, 95 % intervals, correlations, identifiability.

use std::sync::atomic::{AtomicUsize, Ordering};

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt};
use nalgebra_lm::{DMatrix, DVector, Dyn, Owned};
use rayon::prelude::*;

use etact::actuator::Shown;

use crate::FitError;
use crate::data::{Dataset, rms};
use crate::model::{Free, ModelSpec, Scale};
use crate::result::{DatasetFit, FitResult, Fitted, SeriesFit, StartOutcome, Uncertainties};

/// How a fit searches.
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// Number of starts: the base design's values, then Sobol points within the
    /// bounds; at least 1.
    pub starts: usize,
    /// Largest number of model evaluations of one start, per free key plus one
    /// (MINPACK's patience).
    pub patience: usize,
    /// Step of the finite-difference Jacobian, in the bounds' unit coordinate (central
    /// differences).
    pub step: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            starts: 4,
            patience: 60,
            step: 1e-4,
        }
    }
}

/// Largest number of starts.
pub const MAX_STARTS: usize = 256;

/// Correlation above which two keys are flagged as not separately identifiable.
pub const CORRELATION_LIMIT: f64 = 0.99;

/// The weighted residuals of the data against the model, as a function of the unit
/// coordinates of the free keys.
struct Problem<'a> {
    spec: &'a ModelSpec,
    free: &'a [Free],
    data: &'a [Dataset],
    /// Divisor of each series' residuals, row by row.
    weights: &'a [Vec<Vec<f64>>],
    step: f64,
    evaluations: &'a AtomicUsize,
    /// Evaluations of this start, and those where the model failed.
    calls: AtomicUsize,
    failures: AtomicUsize,
    /// Number of residuals.
    points: usize,
    /// The unconstrained search coordinates z: unit coordinate s = 1/(1 + e^(−z)).
    z: DVector<f64>,
}

/// The model's values: data set → series → row.
type Prediction = Vec<Vec<Vec<f64>>>;

/// The residual of a trial point where the model fails.
const FAILED_RESIDUAL: f64 = 1e12;

fn logistic(z: f64) -> f64 {
    1.0 / (1.0 + (-z).exp())
}

fn logit(s: f64) -> f64 {
    (s / (1.0 - s)).ln()
}

impl Problem<'_> {
    fn values(&self, s: &[f64]) -> Vec<f64> {
        self.free
            .iter()
            .zip(s)
            .map(|(f, &u)| f.value_at(u))
            .collect()
    }

    /// The weighted residuals at unit coordinates `s`.
    fn residuals_at(&self, s: &[f64]) -> Result<Vec<f64>, FitError> {
        Ok(self.evaluate(s)?.1)
    }

    /// The model's values of every series at unit coordinates `s`, and the weighted
    /// residuals (model − data)/w, a phase's wrapped to ±180°.
    fn evaluate(&self, s: &[f64]) -> Result<(Prediction, Vec<f64>), FitError> {
        self.evaluations.fetch_add(1, Ordering::Relaxed);
        self.calls.fetch_add(1, Ordering::Relaxed);
        let pred = self.spec.predict(self.free, &self.values(s), self.data)?;
        let mut r = Vec::with_capacity(self.points);
        for ((d, p), w) in self.data.iter().zip(&pred).zip(self.weights) {
            for ((s, p), w) in d.series().iter().zip(p).zip(w) {
                let phase = s.name == "phase_deg";
                for ((y, m), w) in s.values.iter().zip(p).zip(w) {
                    let mut e = m - y;
                    if phase {
                        e -= 360.0 * (e / 360.0).round();
                    }
                    r.push(e / w);
                }
            }
        }
        if r.iter().any(|v| !v.is_finite()) {
            return Err(FitError::computation("the model gave a non-finite value"));
        }
        Ok((pred, r))
    }

    /// The Jacobian of the residuals with respect to the unit coordinates, by central
    /// differences (one-sided within a step of a bound).
    fn jacobian_unit(&self, s: &[f64]) -> Result<DMatrix<f64>, FitError> {
        let n = s.len();
        let mut cols: Vec<Vec<f64>> = Vec::with_capacity(n);
        for j in 0..n {
            let h = self.step;
            let (a, b) = ((s[j] - h).max(0.0), (s[j] + h).min(1.0));
            let at = |u: f64| {
                let mut t = s.to_vec();
                t[j] = u;
                self.residuals_at(&t)
            };
            // Central differences; one-sided where the model fails on one side.
            let (ra, rb, width) = match (at(a), at(b)) {
                (Ok(ra), Ok(rb)) => (ra, rb, b - a),
                (Ok(ra), Err(_)) => (ra, self.residuals_at(s)?, s[j] - a),
                (Err(_), Ok(rb)) => (self.residuals_at(s)?, rb, b - s[j]),
                (Err(e), Err(_)) => return Err(e),
            };
            cols.push(ra.iter().zip(&rb).map(|(x, y)| (y - x) / width).collect());
        }
        let m = cols[0].len();
        Ok(DMatrix::from_fn(m, n, |i, j| cols[j][i]))
    }

    fn unit(&self) -> Vec<f64> {
        self.z.iter().map(|&z| logistic(z)).collect()
    }
}

impl LeastSquaresProblem<f64, Dyn, Dyn> for Problem<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, Dyn>;
    type ParameterStorage = Owned<f64, Dyn>;

    fn set_params(&mut self, z: &DVector<f64>) {
        self.z.copy_from(z);
    }

    fn params(&self) -> DVector<f64> {
        self.z.clone()
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        match self.residuals_at(&self.unit()) {
            Ok(r) => Some(DVector::from_vec(r)),
            // A trial point where the model fails (a runaway, a design the laws make
            // invalid) is a step to reject: a χ² far above any fit's, so that the
            // trust region shrinks back towards the last good point.
            Err(_) if self.calls.load(Ordering::Relaxed) > 1 => {
                self.failures.fetch_add(1, Ordering::Relaxed);
                Some(DVector::from_element(self.points, FAILED_RESIDUAL))
            }
            Err(_) => None,
        }
    }

    fn jacobian(&self) -> Option<DMatrix<f64>> {
        let s = self.unit();
        let mut j = self.jacobian_unit(&s).ok()?;
        // ds/dz of the logistic map.
        for (k, &u) in s.iter().enumerate() {
            j.column_mut(k).scale_mut(u * (1.0 - u));
        }
        Some(j)
    }
}

/// Fits the free keys of `spec`'s base design to `data`.
///
/// The residuals are (model − data)/σ with the stated uncertainties, or /RMS of the
/// column where none are stated. Each free key is searched in its unit coordinate
/// (ln of the value for positive bounds) through a logistic map, so the bounds are
/// never left. The best converged start is reported, with the covariance from the
/// Jacobian at its optimum.
pub fn fit(
    spec: &ModelSpec,
    free: &[Free],
    data: &[Dataset],
    options: &FitOptions,
) -> Result<FitResult, FitError> {
    check(free, data, options)?;
    let start_values: Vec<f64> = free.iter().map(|f| f.start).collect();
    let model_start = spec
        .predict(free, &start_values, data)
        .map_err(|e| match e {
            FitError::Computation(m) => {
                FitError::computation(format!("the model fails at the start values: {m}"))
            }
            e => e,
        })?;
    let mut warnings = unit_slips(data, &model_start);
    let (weights, uncertainties) = weights(data, &model_start);
    if uncertainties == Uncertainties::Estimated
        && data
            .iter()
            .any(|d| d.series().iter().any(|s| s.sigma.is_some()))
    {
        warnings.push("some columns have stated uncertainties and some not: the columns without are weighted by their RMS and the covariance is scaled by χ²/dof".into());
    }
    let evaluations = AtomicUsize::new(0);
    let problem = |s: &[f64]| Problem {
        spec,
        free,
        data,
        weights: &weights,
        step: options.step,
        evaluations: &evaluations,
        calls: AtomicUsize::new(0),
        failures: AtomicUsize::new(0),
        points: data.iter().map(Dataset::points).sum(),
        z: DVector::from_iterator(s.len(), s.iter().map(|&u| logit(u))),
    };
    let starts = start_points(free, options.starts);
    let lm = LevenbergMarquardt::new()
        .with_ftol(1e-10)
        .with_xtol(1e-9)
        .with_gtol(1e-10)
        .with_patience(options.patience);
    let outcomes: Vec<(StartOutcome, Vec<f64>)> = starts
        .par_iter()
        .map(|s0| {
            let (p, report) = lm.minimize(problem(s0));
            let s = p.unit();
            let chi2 = 2.0 * report.objective_function;
            let outcome = StartOutcome {
                start: p.values(s0),
                end: p.values(&s),
                chi2,
                converged: report.termination.was_successful() && chi2.is_finite(),
                termination: format!("{:?}", report.termination),
                evaluations: p.calls.load(Ordering::Relaxed),
                failed_evaluations: p.failures.load(Ordering::Relaxed),
            };
            (outcome, s)
        })
        .collect();
    let best = best_start(&outcomes)?;
    let s = outcomes[best].1.clone();
    let p = problem(&s);
    let (fitted_pred, r) = p.evaluate(&s)?;
    let j = p.jacobian_unit(&s)?;
    let points = r.len();
    let dof = points - free.len();
    let chi2: f64 = r.iter().map(|v| v * v).sum();
    let chi2_per_dof = chi2 / dof as f64;
    let values = p.values(&s);
    let errors = errors(free, &values, &j, chi2_per_dof, uncertainties, dof);
    warnings.extend(errors.warnings);
    warnings.extend(bound_warnings(free, &s));
    warnings.extend(minima_warning(&outcomes, best));
    warnings.extend(chi2_warning(uncertainties, chi2_per_dof, dof));
    let params = spec.params_at(free, &values)?;
    let parameters = free
        .iter()
        .enumerate()
        .map(|(k, f)| Fitted {
            key: f.key.clone(),
            value: values[k],
            std_error: errors.std_error[k],
            ci95: errors.ci95[k],
            start: outcomes[best].0.start[k],
            bounds: [f.lo, f.hi],
            scale: f.scale,
        })
        .collect();
    let datasets = data
        .iter()
        .zip(&model_start)
        .zip(&fitted_pred)
        .map(|((d, m0), m)| dataset_fit(d, m0, m))
        .collect();
    Ok(FitResult {
        parameters,
        correlation: errors.correlation,
        chi2_per_dof,
        residual_rms: (chi2 / points as f64).sqrt(),
        converged: outcomes[best].0.converged,
        uncertainties,
        points,
        dof,
        evaluations: evaluations.load(Ordering::Relaxed),
        starts: outcomes.into_iter().map(|(o, _)| o).collect(),
        warnings,
        datasets,
        params,
    })
}

/// The best start: converged before not, then the lowest χ².
fn best_start(outcomes: &[(StartOutcome, Vec<f64>)]) -> Result<usize, FitError> {
    outcomes
        .iter()
        .enumerate()
        .filter(|(_, (o, _))| o.chi2.is_finite())
        .min_by(|a, b| {
            (!a.1.0.converged, a.1.0.chi2)
                .partial_cmp(&(!b.1.0.converged, b.1.0.chi2))
                .expect("finite")
        })
        .map(|(i, _)| i)
        .ok_or_else(|| {
            FitError::computation(format!(
                "no start reached a finite χ²: {}",
                outcomes[0].0.termination
            ))
        })
}

/// χ²/dof far from 1 with stated uncertainties.
fn chi2_warning(uncertainties: Uncertainties, chi2_per_dof: f64, dof: usize) -> Option<String> {
    if uncertainties != Uncertainties::Stated || dof < 10 {
        return None;
    }
    // χ²/dof of a correct model with correct σ is 1 ± √(2/dof).
    let spread = (2.0 / dof as f64).sqrt();
    ((chi2_per_dof - 1.0).abs() > 5.0 * spread.max(0.02)).then(|| {
        format!(
            "χ²/dof = {:.4}: the residuals are {:.3} times the stated uncertainties (a correct model with correct σ gives 1 ± {:.2}); the model misses the data or the σ are off",
            chi2_per_dof,
            chi2_per_dof.sqrt(),
            spread
        )
    })
}

fn check(free: &[Free], data: &[Dataset], options: &FitOptions) -> Result<(), FitError> {
    if free.is_empty() {
        return Err(FitError::input("no free key: name one or more to fit"));
    }
    if let Some((_, f)) = free
        .iter()
        .enumerate()
        .find(|(i, f)| free[..*i].iter().any(|g| g.key == f.key))
    {
        return Err(FitError::input(format!(
            "free key `{}` is named twice",
            f.key
        )));
    }
    if free.len() > etact_explore::SOBOL_MAX_DIMS {
        return Err(FitError::input(format!(
            "{} free keys: at most {}",
            free.len(),
            etact_explore::SOBOL_MAX_DIMS
        )));
    }
    if data.is_empty() {
        return Err(FitError::input("no data: give one or more data files"));
    }
    let points: usize = data.iter().map(Dataset::points).sum();
    if points <= free.len() {
        return Err(FitError::input(format!(
            "{points} data points for {} free keys: a fit needs more points than keys",
            free.len()
        )));
    }
    if !(1..=MAX_STARTS).contains(&options.starts) {
        return Err(FitError::input(format!(
            "starts = {}: valid range is 1..={MAX_STARTS}",
            options.starts
        )));
    }
    if options.patience == 0 {
        return Err(FitError::input("patience = 0: valid range is ≥ 1"));
    }
    if !(options.step > 0.0 && options.step < 0.1) {
        return Err(FitError::input(format!(
            "step = {}: valid range is (0, 0.1)",
            Shown(options.step)
        )));
    }
    Ok(())
}

/// The starts in unit coordinates: the base's values, then Sobol points (the origin
/// left out) mapped into the central 90 % of the bounds.
fn start_points(free: &[Free], n: usize) -> Vec<Vec<f64>> {
    let clamp = |u: f64| u.clamp(1e-6, 1.0 - 1e-6);
    let mut out = vec![free.iter().map(|f| clamp(f.unit_of(f.start))).collect()];
    for p in etact_explore::sobol_points(n, free.len())
        .into_iter()
        .skip(1)
    {
        out.push(p.iter().map(|&u| clamp(0.05 + 0.9 * u)).collect());
    }
    out.truncate(n);
    out
}

/// The divisor of each residual: the stated σ, or the column's RMS (the model's at the
/// start where the data's is zero).
fn weights(data: &[Dataset], model_start: &[Vec<Vec<f64>>]) -> (Vec<Vec<Vec<f64>>>, Uncertainties) {
    let mut stated = true;
    let w = data
        .iter()
        .zip(model_start)
        .map(|(d, m)| {
            d.series()
                .iter()
                .zip(m)
                .map(|(s, m)| match &s.sigma {
                    Some(sig) => sig.clone(),
                    None => {
                        stated = false;
                        let scale = [rms(&s.values), rms(m), 1.0]
                            .into_iter()
                            .find(|&x| x > 0.0 && x.is_finite())
                            .expect("1 is positive");
                        vec![scale; s.values.len()]
                    }
                })
                .collect()
        })
        .collect();
    let u = if stated {
        Uncertainties::Stated
    } else {
        Uncertainties::Estimated
    };
    (w, u)
}

/// Columns whose RMS is 10^2.5–10^6.5 times the model's at the start, or as far below:
/// a unit slip (µm written as m).
fn unit_slips(data: &[Dataset], model_start: &[Vec<Vec<f64>>]) -> Vec<String> {
    let mut out = Vec::new();
    for (d, m) in data.iter().zip(model_start) {
        for (s, m) in d.series().iter().zip(m) {
            if s.name == "phase_deg" {
                continue;
            }
            let (a, b) = (rms(&s.values), rms(m));
            if !(a > 0.0 && b > 0.0) {
                continue;
            }
            let decades = (a / b).log10();
            if (2.5..=6.5).contains(&decades.abs()) {
                let factor = 10f64.powf((decades / 3.0).round() * 3.0);
                let unit = s.name.rsplit_once('_').map_or("", |(_, u)| u);
                let likely = if unit.is_empty() {
                    "a unit prefix slipped?".to_string()
                } else {
                    match (decades > 0.0, (decades.abs() / 3.0).round() as i32) {
                        (true, 1) => format!("given in m{unit} instead of {unit}?"),
                        (true, _) => format!("given in µ{unit} instead of {unit}?"),
                        (false, 1) => format!("given in k{unit} instead of {unit}?"),
                        (false, _) => format!("given in M{unit} instead of {unit}?"),
                    }
                };
                out.push(format!(
                    "{}: column {} is {:.3e} times the model at the start values (about {:e}): {likely} The columns are read in SI units",
                    d.label(),
                    s.name,
                    a / b,
                    factor
                ));
            }
        }
    }
    out
}

struct Errors {
    std_error: Vec<Option<f64>>,
    ci95: Vec<Option<[f64; 2]>>,
    correlation: Vec<Vec<f64>>,
    warnings: Vec<String>,
}

/// Standard errors, intervals and correlations from the Jacobian `j` of the weighted
/// residuals with respect to the unit coordinates at the optimum.
fn errors(
    free: &[Free],
    values: &[f64],
    j: &DMatrix<f64>,
    chi2_per_dof: f64,
    uncertainties: Uncertainties,
    dof: usize,
) -> Errors {
    let n = free.len();
    let svd = j.clone().svd(false, true);
    let v_t = svd.v_t.expect("asked for V");
    let sv = &svd.singular_values;
    let smax = sv.max();
    // A direction the data do not see: a singular value 1e-8 of the largest (the
    // finite-difference Jacobian resolves about that much).
    let floor = smax * 1e-8;
    let mut cov = DMatrix::<f64>::zeros(n, n);
    let mut blind = vec![false; n];
    for k in 0..n {
        let sk = sv[k].max(smax * 1e-14).max(f64::MIN_POSITIVE);
        let vk = v_t.row(k);
        for a in 0..n {
            for b in 0..n {
                cov[(a, b)] += vk[a] * vk[b] / (sk * sk);
            }
            if sv[k] < floor && vk[a].abs() > 0.1 {
                blind[a] = true;
            }
        }
    }
    if uncertainties == Uncertainties::Estimated {
        cov *= chi2_per_dof;
    }
    let t = student_t_975(dof);
    let mut std_error = Vec::with_capacity(n);
    let mut ci95 = Vec::with_capacity(n);
    for (k, f) in free.iter().enumerate() {
        if blind[k] || !(cov[(k, k)].is_finite()) {
            std_error.push(None);
            ci95.push(None);
            continue;
        }
        // σ in the unit coordinate, then in the search scale v (ln x or x) and in x.
        let su = cov[(k, k)].sqrt();
        let (se, ci) = match f.scale {
            Scale::Log => {
                let span = (f.hi / f.lo).ln();
                let sv = su * span;
                let x = values[k];
                (x * sv, [x * (-t * sv).exp(), x * (t * sv).exp()])
            }
            Scale::Linear => {
                let sx = su * (f.hi - f.lo);
                (sx, [values[k] - t * sx, values[k] + t * sx])
            }
        };
        std_error.push(Some(se));
        ci95.push(Some(ci));
    }
    let mut correlation = vec![vec![0.0; n]; n];
    let mut warnings = Vec::new();
    for a in 0..n {
        for b in 0..n {
            correlation[a][b] = if a == b {
                1.0
            } else {
                (cov[(a, b)] / (cov[(a, a)] * cov[(b, b)]).sqrt()).clamp(-1.0, 1.0)
            };
        }
    }
    for a in 0..n {
        for b in a + 1..n {
            let rho = correlation[a][b];
            if rho.abs() > CORRELATION_LIMIT {
                warnings.push(format!(
                    "{} and {} are not separately identifiable from these data (correlation {:+.4}): the data determine mainly a combination of them, and each one's interval is wide along it; fix one, or add data that separates them",
                    free[a].key, free[b].key, rho
                ));
            }
        }
    }
    for (k, f) in free.iter().enumerate() {
        if blind[k] && !warnings.iter().any(|w| w.contains(&f.key)) {
            warnings.push(format!(
                "{} is not identifiable from these data: the residuals do not change with it",
                f.key
            ));
        }
    }
    Errors {
        std_error,
        ci95,
        correlation,
        warnings,
    }
}

/// The 97.5 % quantile of Student's t with `dof` degrees of freedom (Cornish–Fisher
/// expansion about the normal quantile; within 2e-3 of the exact value for dof ≥ 3,
/// exact tabulated values below).
pub fn student_t_975(dof: usize) -> f64 {
    match dof {
        0 => f64::INFINITY,
        1 => 12.706_204_736,
        2 => 4.302_652_730,
        _ => {
            let z: f64 = 1.959_963_984_540;
            let v = dof as f64;
            let (z3, z5, z7, z9) = (z.powi(3), z.powi(5), z.powi(7), z.powi(9));
            z + (z3 + z) / (4.0 * v)
                + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * v * v)
                + (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * v.powi(3))
                + (79.0 * z9 + 776.0 * z7 + 1482.0 * z5 - 1920.0 * z3 - 945.0 * z)
                    / (92160.0 * v.powi(4))
        }
    }
}

fn bound_warnings(free: &[Free], s: &[f64]) -> Vec<String> {
    free.iter()
        .zip(s)
        .filter(|(_, u)| **u < 1e-3 || **u > 1.0 - 1e-3)
        .map(|(f, &u)| {
            format!(
                "{} ended at its {} bound {}: the best fit may lie beyond it; widen the bounds",
                f.key,
                if u < 0.5 { "lower" } else { "upper" },
                Shown(if u < 0.5 { f.lo } else { f.hi })
            )
        })
        .collect()
}

fn minima_warning(outcomes: &[(StartOutcome, Vec<f64>)], best: usize) -> Option<String> {
    let chi2 = outcomes[best].0.chi2;
    let others: Vec<usize> = outcomes
        .iter()
        .enumerate()
        .filter(|(i, (o, _))| {
            *i != best && o.converged && o.chi2 > chi2 * (1.0 + 1e-6) + 1e-9 && o.chi2 > chi2 + 1.0
        })
        .map(|(i, _)| i + 1)
        .collect();
    let failed = outcomes.iter().filter(|(o, _)| !o.converged).count();
    let mut parts = Vec::new();
    if !others.is_empty() {
        parts.push(format!(
            "start(s) {} converged to a worse minimum (χ² higher by more than 1): the data admit several fits; the best is reported",
            others.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ")
        ));
    }
    if failed > 0 {
        parts.push(format!(
            "{failed} of {} starts did not converge",
            outcomes.len()
        ));
    }
    (!parts.is_empty()).then(|| parts.join("; "))
}

fn dataset_fit(d: &Dataset, m0: &[Vec<f64>], m: &[Vec<f64>]) -> DatasetFit {
    DatasetFit {
        label: d.label().to_string(),
        kind: d.kind().describe(),
        axis_name: d.kind().axis(),
        axis: d.axis().to_vec(),
        series: d
            .series()
            .iter()
            .zip(m0)
            .zip(m)
            .map(|((s, m0), m)| {
                let misfit: Vec<f64> = s.values.iter().zip(m).map(|(y, f)| y - f).collect();
                SeriesFit {
                    name: s.name.clone(),
                    data: s.values.clone(),
                    sigma: s.sigma.clone(),
                    model_start: m0.clone(),
                    model: m.clone(),
                    residual_rms: rms(&misfit),
                }
            })
            .collect(),
    }
}
