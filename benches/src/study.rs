//! The work-precision study: every configuration run, timed and compared with the
//! closed form.

use std::time::Instant;

use etact_actuator::ThermalSample;
use etact_fv::{FvOptions, FvSolver};

use crate::error::StudyError;
use crate::problem::{Fig5Problem, RiseError};

/// Grids of the study \[cells per beam\].
pub const GRIDS: [usize; 6] = [22, 45, 90, 180, 360, 720];

/// CVODE relative tolerances of the study, 1e-3 to 1e-10.
pub const RTOLS: [f64; 8] = [1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10];

/// Kelvin scale of the absolute tolerance \[K\]: `atol = rtol × ATOL_SCALE`. The rises
/// are 10²–10³ K for most of the cycle, so the relative part governs there; the
/// absolute part governs near t = 0 and late in the cooling, where 1 K·rtol keeps the
/// error of a rise of a few kelvin at the same relative level.
pub const ATOL_SCALE: f64 = 1.0;

/// How one configuration integrates the semi-discrete system in time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// CVODE (BDF) with `rtol` and `atol = rtol × ATOL_SCALE`.
    Cvode {
        /// Relative tolerance.
        rtol: f64,
    },
    /// The exact solution by the generalised eigendecomposition (no time error); its
    /// time includes the eigensolve.
    Exact,
    /// Richardson extrapolation of the exact path on n and 2n cells per beam,
    /// `(4·f(2n) − f(n))/3`, which cancels the h² term of the spatial error as far as the
    /// shuttle cells (even, nearest to Ls/(Lb/n)) refine in the same ratio.
    Richardson,
}

/// One configuration: a grid and a time integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Config {
    /// Cells per beam n_b.
    pub cells_per_beam: usize,
    /// Geometric grading of the beam cells (1 = uniform; see [`FvOptions::grading`]).
    pub grading: f64,
    /// Time integration.
    pub method: Method,
}

impl Config {
    /// The solver options of this configuration (half grid, the default).
    pub fn options(&self) -> FvOptions {
        let mut o = FvOptions {
            cells_per_beam: self.cells_per_beam,
            grading: self.grading,
            ..FvOptions::default()
        };
        if let Method::Cvode { rtol } = self.method {
            o.rtol = rtol;
            o.atol = rtol * ATOL_SCALE;
        }
        o
    }

    /// Name of the configuration, e.g. `n180-g1-cvode-1e-6` or `n45-g2-exact`.
    pub fn label(&self) -> String {
        let m = match self.method {
            Method::Cvode { rtol } => format!("cvode-{rtol:e}"),
            Method::Exact => "exact".to_string(),
            Method::Richardson => format!("richardson{}", 2 * self.cells_per_beam),
        };
        format!("n{}-g{}-{m}", self.cells_per_beam, self.grading)
    }

    /// Runs the configuration once: a new solver (grid, and for the exact path the
    /// eigensolve) and the whole cycle. Returns the samples and the CVODE step count.
    pub fn run(&self, times: &[f64], problem: &Fig5Problem) -> Result<Run, StudyError> {
        let err = |source| StudyError::Fv {
            config: self.label(),
            source,
        };
        let solver = FvSolver::new(&problem.design, &self.options()).map_err(err)?;
        Ok(match self.method {
            Method::Cvode { .. } => {
                let (samples, stats) = solver.solve_cvode(times).map_err(err)?;
                Run {
                    samples,
                    steps: Some(stats.steps),
                    unknowns: solver.unknowns(),
                }
            }
            Method::Exact => Run {
                samples: solver.solve_exact(times).map_err(err)?,
                steps: None,
                unknowns: solver.unknowns(),
            },
            Method::Richardson => {
                let coarse = solver.solve_exact(times).map_err(err)?;
                let fine_options = FvOptions {
                    cells_per_beam: 2 * self.cells_per_beam,
                    ..self.options()
                };
                let fine_solver = FvSolver::new(&problem.design, &fine_options).map_err(err)?;
                let fine = fine_solver.solve_exact(times).map_err(err)?;
                let x = |c: f64, f: f64| (4.0 * f - c) / 3.0;
                let samples = coarse
                    .iter()
                    .zip(&fine)
                    .map(|(c, f)| ThermalSample {
                        beam_mean_rise: x(c.beam_mean_rise, f.beam_mean_rise),
                        shuttle_mid_rise: x(c.shuttle_mid_rise, f.shuttle_mid_rise),
                        max_rise: x(c.max_rise, f.max_rise),
                        segment_rise: std::array::from_fn(|i| {
                            x(c.segment_rise[i], f.segment_rise[i])
                        }),
                        ..*f
                    })
                    .collect();
                Run {
                    samples,
                    steps: None,
                    unknowns: solver.unknowns() + fine_solver.unknowns(),
                }
            }
        })
    }
}

/// The result of one run of a configuration.
#[derive(Debug, Clone)]
pub struct Run {
    /// Outputs at the problem's times.
    pub samples: Vec<ThermalSample>,
    /// CVODE internal steps (`None` for the exact path).
    pub steps: Option<u64>,
    /// Unknowns of the integrated (half) system.
    pub unknowns: usize,
}

/// How many times each configuration is timed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Repeats {
    /// At least this many timed runs.
    pub min: usize,
    /// ... and more until their total reaches this many seconds ...
    pub min_seconds: f64,
    /// ... but never more than this many.
    pub max: usize,
}

/// What the study runs.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Cells per beam.
    pub grids: Vec<usize>,
    /// Gradings of the beam cells; every grid is run with each.
    pub gradings: Vec<f64>,
    /// CVODE relative tolerances; every grid and grading is run with each.
    pub rtols: Vec<f64>,
    /// Coarse grids (cells per beam) of the [`Method::Richardson`] pairs n/2n, with
    /// every grading; they need not be among `grids`.
    pub richardson: Vec<usize>,
    /// If given, for each grading also search (by bisection over cells per beam) the
    /// coarsest exact-path grid whose errors are below this bound \[K\].
    pub search_bound: Option<f64>,
    /// Timing repetitions.
    pub repeats: Repeats,
}

impl Plan {
    /// The whole matrix: [`GRIDS`] × [`RTOLS`], uniform and graded (2, 4) grids,
    /// Richardson on 6/12, 12/24, 22/44, 24/48, 45/90 and 90/180, the search for the coarsest exact grid
    /// below 0.01 K; each timed at least 7 times and for at least 0.2 s (median reported).
    pub fn full() -> Self {
        Self {
            grids: GRIDS.to_vec(),
            gradings: vec![1.0, 2.0, 4.0],
            rtols: RTOLS.to_vec(),
            // 6/12, 12/24 and 24/48 double the shuttle cells exactly (2→4, 4→8, 8→16); 22/44 (8→14)
            // and 45/90 (16→30) do not.
            richardson: vec![6, 12, 22, 24, 45, 90],
            search_bound: Some(crate::report::HEADLINE_BOUND),
            repeats: Repeats {
                min: 7,
                min_seconds: 0.2,
                max: 400,
            },
        }
    }

    /// A small run for tests: 22, 45 and 90 cells, uniform, rtol 1e-3, 1e-6 and 1e-9,
    /// Richardson on 22/44, no search, each timed once.
    pub fn quick() -> Self {
        Self {
            grids: vec![22, 45, 90],
            gradings: vec![1.0],
            rtols: vec![1e-3, 1e-6, 1e-9],
            richardson: vec![22],
            search_bound: None,
            repeats: Repeats {
                min: 1,
                min_seconds: 0.0,
                max: 1,
            },
        }
    }

    /// Every configuration of the plan, grouped by grading, then grid: the exact path
    /// first, then CVODE from the loosest tolerance to the tightest; after the grids of
    /// a grading, its Richardson pairs.
    pub fn configs(&self) -> Vec<Config> {
        let mut rtols = self.rtols.clone();
        rtols.sort_by(|a, b| b.total_cmp(a));
        let mut out = Vec::new();
        for &grading in &self.gradings {
            for &cells_per_beam in &self.grids {
                let c = |method| Config {
                    cells_per_beam,
                    grading,
                    method,
                };
                out.push(c(Method::Exact));
                out.extend(rtols.iter().map(|&rtol| c(Method::Cvode { rtol })));
            }
            out.extend(self.richardson.iter().map(|&cells_per_beam| Config {
                cells_per_beam,
                grading,
                method: Method::Richardson,
            }));
        }
        out
    }
}

/// One row of the work-precision table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// The configuration.
    pub config: Config,
    /// Unknowns of the integrated half system.
    pub unknowns: usize,
    /// CVODE steps over the cycle (`None` for the exact path).
    pub steps: Option<u64>,
    /// Median wall time of one whole run \[s\] (new solver + cycle).
    pub median_s: f64,
    /// Fastest of the timed runs \[s\].
    pub min_s: f64,
    /// Number of timed runs.
    pub reps: usize,
    /// Error against the closed form \[K\].
    pub total: RiseError,
    /// Spatial part: the exact semi-discrete solution of this grid against the closed
    /// form \[K\].
    pub spatial: RiseError,
    /// Time-integration part: this run against the exact semi-discrete solution of the
    /// same grid \[K\] (zero for the exact and Richardson paths).
    pub time: RiseError,
    /// Found by the search for the coarsest grid below [`Plan::search_bound`], not one
    /// of the plan's grids.
    pub searched: bool,
}

/// The per-grid tolerance at which the time error falls below the spatial error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Crossover {
    /// Cells per beam.
    pub cells_per_beam: usize,
    /// Grading.
    pub grading: f64,
    /// The loosest rtol of the plan from which on (it and every tighter one) both time
    /// errors are below the spatial ones; `None` if no tolerance of the plan gets there.
    pub rtol: Option<f64>,
    /// The spatial error of the grid \[K\].
    pub spatial: RiseError,
}

/// The outcome of a study.
#[derive(Debug, Clone)]
pub struct Study {
    /// The problem's name, e.g. `v-vacuum`.
    pub problem: String,
    /// Number of output times of the cycle.
    pub samples: usize,
    /// Every configuration, in [`Plan::configs`] order.
    pub rows: Vec<Row>,
    /// Logical cores the process could use.
    pub cores: usize,
    /// `/proc/loadavg` (1, 5, 15 min) before and after the runs, where available.
    pub load: (Option<String>, Option<String>),
}

fn load_average() -> Option<String> {
    let s = std::fs::read_to_string("/proc/loadavg").ok()?;
    Some(s.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
}

/// Times `f` by `repeats`, returning the median and the fastest run \[s\] and the count.
pub fn time_runs<F, E>(repeats: Repeats, mut f: F) -> Result<(f64, f64, usize), E>
where
    F: FnMut() -> Result<(), E>,
{
    let mut t = Vec::new();
    let mut total = 0.0;
    while t.len() < repeats.max.max(1) && (t.len() < repeats.min || total < repeats.min_seconds) {
        let start = Instant::now();
        f()?;
        let s = start.elapsed().as_secs_f64();
        total += s;
        t.push(s);
    }
    t.sort_by(f64::total_cmp);
    let n = t.len();
    let median = if n % 2 == 1 {
        t[n / 2]
    } else {
        0.5 * (t[n / 2 - 1] + t[n / 2])
    };
    Ok((median, t[0], n))
}

/// Runs and times one configuration; `reference` is the exact semi-discrete solution
/// of its grid (for CVODE), `None` for the exact and Richardson paths.
fn measure(
    config: Config,
    reference: Option<&[ThermalSample]>,
    plan: &Plan,
    problem: &Fig5Problem,
    expected: &[ThermalSample],
    searched: bool,
) -> Result<Row, StudyError> {
    let run = config.run(&problem.times, problem)?;
    let (median_s, min_s, reps) = time_runs(plan.repeats, || {
        config.run(&problem.times, problem).map(|_| ())
    })?;
    let total = RiseError::between(&run.samples, expected);
    let (spatial, time) = match reference {
        Some(r) => (
            RiseError::between(r, expected),
            RiseError::between(&run.samples, r),
        ),
        None => (total, RiseError::default()),
    };
    Ok(Row {
        config,
        unknowns: run.unknowns,
        steps: run.steps,
        median_s,
        min_s,
        reps,
        total,
        spatial,
        time,
        searched,
    })
}

/// Runs every configuration of `plan` on `problem`, compares with `expected` (the
/// closed form at the same times), and times it. `progress` is called after each row.
pub fn run_study(
    plan: &Plan,
    problem: &Fig5Problem,
    expected: &[ThermalSample],
    mut progress: impl FnMut(&Row),
) -> Result<Study, StudyError> {
    if plan.grids.is_empty() || plan.gradings.is_empty() {
        return Err(StudyError::Plan("no grid or no grading".into()));
    }
    if expected.len() != problem.times.len() {
        return Err(StudyError::Plan(format!(
            "{} expected samples for {} times",
            expected.len(),
            problem.times.len()
        )));
    }
    let load_before = load_average();
    let mut rows = Vec::new();
    let mut exact: Option<((usize, f64), Vec<ThermalSample>)> = None;
    for config in plan.configs() {
        let key = (config.cells_per_beam, config.grading);
        let reference = match (&exact, config.method) {
            (_, Method::Exact | Method::Richardson) => None,
            (Some((k, s)), _) if *k == key => Some(s.clone()),
            _ => {
                let c = Config {
                    method: Method::Exact,
                    ..config
                };
                let s = c.run(&problem.times, problem)?.samples;
                exact = Some((key, s.clone()));
                Some(s)
            }
        };
        let row = measure(config, reference.as_deref(), plan, problem, expected, false)?;
        progress(&row);
        rows.push(row);
    }
    if let Some(bound) = plan.search_bound {
        for &grading in &plan.gradings {
            let err = |n: usize| -> Result<f64, StudyError> {
                let c = Config {
                    cells_per_beam: n,
                    grading,
                    method: Method::Exact,
                };
                Ok(RiseError::between(&c.run(&problem.times, problem)?.samples, expected).max())
            };
            let exact_rows = || {
                rows.iter().filter(|r: &&Row| {
                    r.config.method == Method::Exact && r.config.grading == grading
                })
            };
            let Some(hi) = exact_rows()
                .filter(|r| r.total.max() < bound)
                .map(|r| r.config.cells_per_beam)
                .min()
            else {
                continue;
            };
            let mut lo = exact_rows()
                .filter(|r| r.total.max() >= bound && r.config.cells_per_beam < hi)
                .map(|r| r.config.cells_per_beam)
                .max()
                .unwrap_or(1);
            let mut hi = hi;
            // Invariant: lo fails (or is below the smallest grid), hi passes.
            while hi - lo > 1 {
                let mid = (lo + hi) / 2;
                if mid >= 2 && err(mid)? < bound {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            if exact_rows().any(|r| r.config.cells_per_beam == hi) {
                continue;
            }
            let config = Config {
                cells_per_beam: hi,
                grading,
                method: Method::Exact,
            };
            let row = measure(config, None, plan, problem, expected, true)?;
            progress(&row);
            rows.push(row);
        }
    }
    Ok(Study {
        problem: problem.name.clone(),
        samples: problem.times.len(),
        rows,
        cores: std::thread::available_parallelism().map_or(1, |n| n.get()),
        load: (load_before, load_average()),
    })
}

impl Study {
    /// The fastest row (by median time) whose beam-mean and shuttle-centre errors are
    /// both below `bound` \[K\].
    pub fn cheapest_below(&self, bound: f64) -> Option<&Row> {
        self.rows
            .iter()
            .filter(|r| r.total.max() < bound)
            .min_by(|a, b| a.median_s.total_cmp(&b.median_s))
    }

    /// The row of one configuration, if it was run.
    pub fn row(&self, config: &Config) -> Option<&Row> {
        self.rows.iter().find(|r| r.config == *config)
    }

    /// For each grid and grading, the tolerance at which the time error falls below
    /// the spatial error.
    pub fn crossovers(&self) -> Vec<Crossover> {
        let mut out: Vec<Crossover> = Vec::new();
        for r in &self.rows {
            let Method::Cvode { rtol } = r.config.method else {
                continue;
            };
            let below = r.time.both_below(&r.spatial);
            match out.last_mut() {
                Some(c)
                    if c.cells_per_beam == r.config.cells_per_beam
                        && c.grading == r.config.grading =>
                {
                    // Rows go from loose to tight: a failure resets the crossover.
                    if !below {
                        c.rtol = None;
                    } else if c.rtol.is_none() {
                        c.rtol = Some(rtol);
                    }
                }
                _ => out.push(Crossover {
                    cells_per_beam: r.config.cells_per_beam,
                    grading: r.config.grading,
                    rtol: below.then_some(rtol),
                    spatial: r.spatial,
                }),
            }
        }
        out
    }

    /// The observed spatial order of accuracy between consecutive uniform grids, from
    /// the exact-path rows: `(n_coarse, n_fine, order of beam mean, order of shuttle
    /// centre)`.
    pub fn spatial_orders(&self) -> Vec<(usize, usize, f64, f64)> {
        let exact: Vec<&Row> = self
            .rows
            .iter()
            .filter(|r| r.config.method == Method::Exact && r.config.grading == 1.0 && !r.searched)
            .collect();
        exact
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let ratio = (b.config.cells_per_beam as f64 / a.config.cells_per_beam as f64).ln();
                (
                    a.config.cells_per_beam,
                    b.config.cells_per_beam,
                    (a.spatial.beam_mean / b.spatial.beam_mean).ln() / ratio,
                    (a.spatial.shuttle_mid / b.spatial.shuttle_mid).ln() / ratio,
                )
            })
            .collect()
    }
}
