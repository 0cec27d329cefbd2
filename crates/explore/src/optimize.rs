//! Constrained optimisation of one output over the varied keys.
//!
//! Continuous keys (`range`, `log_range`) are searched in the unit cube (log-scaled for
//! `log_range`): a global stage of Sobol points, then Nelder–Mead (argmin) from the best
//! of them, on an exact penalty, objective/|objective of the first point| + 100 × the
//! summed relative violation of the constraints. Discrete keys (`values`, and every
//! whole-number key such as `geometry.beam_pairs`) are not relaxed: each combination of
//! their values is searched in turn and the best kept. Every design evaluated is kept;
//! the result is the best feasible one (or, if none is, the least violating).

use std::collections::HashMap;
use std::sync::Mutex;

use argmin::core::{CostFunction, Error as ArgminError, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

use crate::error::ExploreError;
use crate::eval::{Cell, EvalSettings};
use crate::plan::{Plan, Sense, VarDomain, VarValue};
use crate::sample;

/// Weight of the summed relative violation in the penalised objective.
const PENALTY: f64 = 100.0;
/// Most combinations of discrete values searched.
const MAX_COMBINATIONS: usize = 256;

/// One evaluated design.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// The variables' values.
    pub values: Vec<VarValue>,
    /// Every output, by name (NaN where it failed).
    pub outputs: Vec<(String, f64)>,
    /// The objective's value.
    pub objective: f64,
    /// Summed relative violation of the constraints (0: feasible; infinite: error).
    pub violation: f64,
    /// Each constraint as text with its margin (≥ 0 met), in the output's unit.
    pub margins: Vec<(String, f64)>,
    /// The design's warnings (the `warnings` column), if any.
    pub warnings: Option<String>,
    /// The errors of the evaluation, each naming its output, if any.
    pub error: Option<String>,
}

impl Evaluated {
    /// Whether every constraint holds.
    pub fn feasible(&self) -> bool {
        self.violation == 0.0
    }
}

/// The result of an optimisation.
#[derive(Debug, Clone)]
pub struct Optimum {
    /// The best feasible design, or the least violating one.
    pub best: Evaluated,
    /// The same design re-evaluated with the finite-volume solver.
    pub fv: Option<Result<Evaluated, String>>,
    /// Designs evaluated (distinct).
    pub evaluations: usize,
    /// Combinations of discrete values searched.
    pub combinations: usize,
    /// The warnings of the best design's summary (as `etact summary` prints them).
    pub warnings: Vec<String>,
}

impl Plan {
    /// Evaluates one design with the given settings: outputs, objective, violation and
    /// margins.
    pub fn evaluate(&self, values: &[VarValue], settings: &EvalSettings) -> Evaluated {
        let r = self.evaluate_with(values, settings);
        let outputs = self
            .outputs
            .iter()
            .enumerate()
            .filter(|(_, (_, o))| !o.is_text())
            .map(|(i, (n, _))| (n.clone(), r.number(i)))
            .collect();
        let (violation, _) = self.violation_of(&r);
        let mut margins: Vec<(String, f64)> = self
            .constraints
            .iter()
            .map(|c| (c.text(), c.margin(r.number(c.index))))
            .collect();
        if let Some(peak) = r.peak_temperature_k {
            let melt = etact::actuator::SILICON_MELTING_POINT_K;
            margins.push((
                format!("steady peak temperature < {melt} K (melting point of silicon)"),
                melt - peak,
            ));
        }
        let warnings = self
            .outputs
            .iter()
            .position(|(n, _)| n == "warnings")
            .and_then(|i| match r.cells.get(i) {
                Some(Some(Cell::Text(t))) if !t.is_empty() => Some(t.clone()),
                _ => None,
            });
        Evaluated {
            values: values.to_vec(),
            outputs,
            objective: self.objective.map_or(f64::NAN, |(i, _)| r.number(i)),
            violation,
            margins,
            warnings,
            error: r.error,
        }
    }

    /// The most evaluations [`Plan::optimize`] can make (every combination of discrete
    /// values × the global points and each local search's iterations, d + 1 a simplex),
    /// and the wall-clock time of one on one thread \[s\], measured on the centre of the
    /// box (up to 4 evaluations, or 2 s).
    pub fn optimize_estimate(&self) -> (f64, f64) {
        let opt = self.optimizer;
        let mut combinations = 1.0f64;
        let mut d = 0usize;
        let centre: Vec<VarValue> = self
            .vars
            .iter()
            .map(|v| match &v.domain {
                VarDomain::Discrete(l) => {
                    combinations *= l.len() as f64;
                    l[0].clone()
                }
                VarDomain::Continuous { .. } => {
                    d += 1;
                    v.at(0.5)
                }
            })
            .collect();
        let per_combination = opt.global.max(1) as f64
            + if d > 0 {
                opt.starts.max(1) as f64 * (opt.iterations as f64 + d as f64 + 1.0) * 2.0
            } else {
                0.0
            };
        let t0 = std::time::Instant::now();
        let mut n = 0u32;
        while n < 4 && (n == 0 || t0.elapsed().as_secs_f64() < 2.0) {
            let _ = self.evaluate_with(&centre, &self.settings);
            n += 1;
        }
        (
            combinations * per_combination,
            t0.elapsed().as_secs_f64() / f64::from(n),
        )
    }

    /// Maximises or minimises the spec's objective under its constraints (see the
    /// module's documentation), then re-evaluates the best design with the finite
    /// volumes.
    pub fn optimize(&self) -> Result<Optimum, ExploreError> {
        let (_, sense) = self
            .objective
            .ok_or_else(|| ExploreError::spec("no objective"))?;
        if self.vars.is_empty() {
            return Err(ExploreError::spec("optimize: nothing is varied"));
        }
        let continuous: Vec<usize> = (0..self.vars.len())
            .filter(|&j| matches!(self.vars[j].domain, VarDomain::Continuous { .. }))
            .collect();
        let discrete: Vec<(usize, Vec<VarValue>)> = self
            .vars
            .iter()
            .enumerate()
            .filter_map(|(j, v)| match &v.domain {
                VarDomain::Discrete(l) => Some((j, l.clone())),
                VarDomain::Continuous { .. } => None,
            })
            .collect();
        let combinations = discrete
            .iter()
            .try_fold(1usize, |a, (_, l)| a.checked_mul(l.len()))
            .filter(|&c| c <= MAX_COMBINATIONS)
            .ok_or_else(|| {
                ExploreError::spec(format!(
                    "optimize: more than {MAX_COMBINATIONS} combinations of discrete values"
                ))
            })?;
        let search = Search {
            plan: self,
            sense,
            cache: Mutex::new(HashMap::new()),
            scale: Mutex::new(None),
        };
        let opt = self.optimizer;
        // Every combination of the discrete values (the first key slowest).
        let combos: Vec<Vec<VarValue>> = (0..combinations)
            .map(|mut c| {
                let mut out = vec![VarValue::Number(0.0); discrete.len()];
                for (k, (_, l)) in discrete.iter().enumerate().rev() {
                    out[k] = l[c % l.len()].clone();
                    c /= l.len();
                }
                out
            })
            .collect();
        let global = if continuous.is_empty() {
            vec![Vec::new()]
        } else {
            sample::sobol(opt.global.max(1), continuous.len(), Some(opt.seed))
        };
        for combo in &combos {
            let point = |u: &[f64]| -> Vec<VarValue> {
                let mut v = vec![VarValue::Number(0.0); self.vars.len()];
                for ((j, _), x) in discrete.iter().zip(combo) {
                    v[*j] = x.clone();
                }
                for (&j, &x) in continuous.iter().zip(u) {
                    v[j] = self.vars[j].at(x.clamp(0.0, 1.0));
                }
                v
            };
            let mut scored: Vec<(f64, Vec<f64>)> = global
                .par_iter()
                .map(|u| (search.cost(&point(u)), u.clone()))
                .collect();
            if continuous.is_empty() {
                continue;
            }
            scored.sort_by(|a, b| a.0.total_cmp(&b.0));
            let d = continuous.len();
            let size = 0.5 / (opt.global.max(1) as f64).powf(1.0 / d as f64);
            scored.par_iter().take(opt.starts.max(1)).try_for_each(
                |(_, u0)| -> Result<(), ExploreError> {
                    let mut simplex = vec![u0.clone()];
                    for k in 0..d {
                        let mut u = u0.clone();
                        u[k] = if u[k] + size <= 1.0 {
                            u[k] + size
                        } else {
                            u[k] - size
                        };
                        simplex.push(u);
                    }
                    let problem = Local {
                        search: &search,
                        point: &point,
                    };
                    let solver = NelderMead::new(simplex)
                        .with_sd_tolerance(1e-12)
                        .map_err(|e| ExploreError::Optimizer(e.to_string()))?;
                    Executor::new(problem, solver)
                        .configure(|s| s.max_iters(opt.iterations))
                        .run()
                        .map_err(|e| ExploreError::Optimizer(e.to_string()))?;
                    Ok(())
                },
            )?;
        }
        let cache = search.cache.into_inner().expect("no panic while locked");
        let evaluations = cache.len();
        let better = |a: &Evaluated, b: &Evaluated| -> bool {
            match (a.feasible(), b.feasible()) {
                (true, false) => true,
                (false, true) => false,
                (true, true) => match sense {
                    Sense::Maximize => a.objective > b.objective,
                    Sense::Minimize => a.objective < b.objective,
                },
                (false, false) => a.violation < b.violation,
            }
        };
        // Deterministic choice: among equals, the first in key order.
        let mut all: Vec<(Vec<u64>, Evaluated)> = cache.into_iter().collect();
        all.sort_by(|a, b| a.0.cmp(&b.0));
        let mut best: Option<Evaluated> = None;
        for (_, e) in all {
            if e.objective.is_nan() && e.feasible() {
                continue;
            }
            if best.as_ref().is_none_or(|b| better(&e, b)) {
                best = Some(e);
            }
        }
        let best = best.ok_or_else(|| ExploreError::Optimizer("no design evaluated".into()))?;
        let mut fv_settings = self.settings.clone();
        fv_settings.solver = etact::SolverSettings::of(etact::SolverChoice::Fv);
        let fv = (self.settings.solver.solver != etact::SolverChoice::Fv).then(|| {
            let e = self.evaluate(&best.values, &fv_settings);
            match &e.error {
                Some(msg) => Err(msg.clone()),
                None => Ok(e),
            }
        });
        // The best design's full summary warnings (buckling, inertia, load as well as
        // validity and plausibility), as `etact summary` prints them.
        let summary_warnings = self
            .design(&best.values)
            .map_err(ExploreError::Optimizer)
            .and_then(|d| {
                crate::eval::Evaluation::new(&d, &self.settings)
                    .and_then(|mut ev| ev.summary().map(|s| s.warnings.clone()))
                    .map_err(|e| ExploreError::Optimizer(e.to_string()))
            });
        let warnings = match summary_warnings {
            Ok(w) => w,
            Err(e) => vec![format!("the summary of the best design failed: {e}")],
        };
        Ok(Optimum {
            best,
            fv,
            evaluations,
            combinations,
            warnings,
        })
    }
}

/// The evaluations of one optimisation, shared by its local searches.
struct Search<'p> {
    plan: &'p Plan,
    sense: Sense,
    cache: Mutex<HashMap<Vec<u64>, Evaluated>>,
    /// |objective| of the first design with one: the objective's scale.
    scale: Mutex<Option<f64>>,
}

fn key(values: &[VarValue]) -> Vec<u64> {
    values
        .iter()
        .map(|v| match v {
            VarValue::Number(x) => x.to_bits(),
            VarValue::Json(j) => crate::plan::fnv(j.to_string().as_bytes()),
        })
        .collect()
}

impl Search<'_> {
    fn cost(&self, values: &[VarValue]) -> f64 {
        let k = key(values);
        let cached = self
            .cache
            .lock()
            .expect("no panic while locked")
            .get(&k)
            .cloned();
        let e = match cached {
            Some(e) => e,
            None => {
                let e = self.plan.evaluate(values, &self.plan.settings);
                self.cache
                    .lock()
                    .expect("no panic while locked")
                    .insert(k, e.clone());
                e
            }
        };
        if e.error.is_some() || e.objective.is_nan() {
            return 1e30;
        }
        let scale = {
            let mut s = self.scale.lock().expect("no panic while locked");
            *s.get_or_insert(e.objective.abs().max(f64::MIN_POSITIVE))
        };
        let f = match self.sense {
            Sense::Maximize => -e.objective,
            Sense::Minimize => e.objective,
        } / scale;
        f + PENALTY * e.violation
    }
}

/// One local search: the penalised objective of the unit-cube point (clamped into the
/// cube, with a penalty on the distance outside it).
struct Local<'a, F: Fn(&[f64]) -> Vec<VarValue>> {
    search: &'a Search<'a>,
    point: &'a F,
}

impl<F: Fn(&[f64]) -> Vec<VarValue>> CostFunction for Local<'_, F> {
    type Param = Vec<f64>;
    type Output = f64;

    fn cost(&self, u: &Vec<f64>) -> Result<f64, ArgminError> {
        let outside: f64 = u.iter().map(|x| (x - x.clamp(0.0, 1.0)).abs()).sum();
        let c = self.search.cost(&(self.point)(u));
        Ok(c + PENALTY * outside)
    }
}
