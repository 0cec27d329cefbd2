//! The report run: every section, the criteria summary, index.html and report.md.

use std::time::Instant;

use crate::doc::Document;
use crate::error::ValidationError;
use crate::output::OutDir;
use crate::{Criterion, Finding, Progress, ReportOutcome, Resolution, Silent, ValidationOptions};
use crate::{fig5, fig6, mechanics, pulses, study, sweeps, table5};

/// Writes the validation report into `options.out_dir` and evaluates its pass criteria.
///
/// Refuses an existing non-empty directory unless `options.force`. Every file is
/// written under a temporary name and renamed into place; `index.html` and `report.md`
/// come last. Returns the criteria even when some fail; an error means the report could
/// not be produced.
pub fn run(options: &ValidationOptions) -> Result<ReportOutcome, ValidationError> {
    run_with_progress(options, &mut Silent)
}

/// [`run`], telling `progress` which section it computes.
pub fn run_with_progress(
    options: &ValidationOptions,
    progress: &mut dyn Progress,
) -> Result<ReportOutcome, ValidationError> {
    let start = Instant::now();
    let mut out = OutDir::prepare(&options.out_dir, options.force)?;
    let mut body = Document::default();
    let mut criteria = Vec::new();
    let res = options.resolution;
    let section = |name: &str, progress: &mut dyn Progress| progress.section(name, 1);
    section("Fig. 5: analytical vs finite volumes", progress);
    criteria.extend(fig5::build(res, &options.fv, &mut out, &mut body)?);
    progress.step();
    section("Fig. 6: voltage sweep", progress);
    fig6::build(res, &mut out, &mut body)?;
    progress.step();
    section("line beam against V and Z", progress);
    crate::line::build(res, &options.fv, &mut out, &mut body)?;
    progress.step();
    section("Figs. 9–10: rise-time sweeps", progress);
    let mut findings = sweeps::build(res, &mut out, &mut body)?;
    progress.step();
    section("Sect. 4, Figs. 7–8: U against V and Z", progress);
    let (c8, f8) = crate::fig8::build(res, &options.fv, &mut out, &mut body)?;
    criteria.extend(c8);
    findings.extend(f8);
    progress.step();
    section("Table 5: parameter study", progress);
    findings.extend(table5::build(res, &mut out, &mut body)?);
    progress.step();
    section("pulse trains and maximum frequency", progress);
    criteria.extend(pulses::build(res, &options.fv, &mut out, &mut body)?);
    progress.step();
    section("frequency response: Bode plots", progress);
    criteria.extend(crate::bode::build(&mut out, &mut body)?);
    progress.step();
    section("mechanics beyond the paper", progress);
    mechanics::build(&mut body)?;
    crate::mechanics_sweep::build(res, &mut out, &mut body)?;
    progress.step();
    section(
        "where the closed form holds (temperature-dependent laws)",
        progress,
    );
    crate::laws::build(res, &mut out, &mut body)?;
    progress.step();
    section("air from first principles: the shape factor", progress);
    findings.extend(crate::shape_factor::build(&mut out, &mut body)?);
    progress.step();
    section("design space: Pareto fronts", progress);
    crate::pareto::build(res, &mut out, &mut body)?;
    progress.step();
    let staging = out.staging().to_path_buf();
    let study_files = study::build(options.study, &staging, &mut body, progress)?;
    // Where the study's files land.
    let study_files: Vec<_> = study_files
        .into_iter()
        .map(|f| match f.strip_prefix(&staging) {
            Ok(rel) => options.out_dir.join(rel),
            Err(_) => f,
        })
        .collect();
    differences(&mut body);
    let elapsed = start.elapsed();
    let mut doc = Document {
        title: "etact validation report".into(),
        blocks: Vec::new(),
    };
    summary(
        &mut doc,
        &criteria,
        &findings,
        options.resolution,
        elapsed.as_secs_f64(),
    );
    doc.blocks.extend(body.blocks);
    out.write("report.md", doc.markdown().as_bytes())?;
    out.write("index.html", doc.html().as_bytes())?;
    out.commit()?;
    let mut files = out.written().to_vec();
    files.extend(study_files);
    Ok(ReportOutcome {
        out_dir: options.out_dir.clone(),
        files,
        criteria,
        findings,
        elapsed,
    })
}

fn summary(
    doc: &mut Document,
    criteria: &[Criterion],
    findings: &[Finding],
    resolution: Resolution,
    seconds: f64,
) {
    let passed = criteria.iter().all(|c| c.passed);
    let reproduced = findings.iter().filter(|f| f.reproduced).count();
    doc.para(format!(
        "Reproduces the paper's Fig. 5 (analytical model against an independent finite-volume \
         solution), Fig. 6, the comparison benchmark of Sect. 4 (Figs. 7–8), Figs. 9–10 and Table 5 (for the V and Z designs, with the curve \
         behind each sign) with the etact models, and adds periodic \
         driving (a pulse train by both solvers, heat accumulation, maximum operating \
         frequency), mechanics beyond the paper and the work-precision study of the finite \
         volumes ({} resolution, computed in {seconds:.2} s). Every figure is an SVG file in \
         this directory with the CSV of its curves beside it (SI units: s, K, m, N, V). \
         Regenerate with `etact validate --out DIR`.",
        match resolution {
            Resolution::Full => "full",
            Resolution::Reduced => "reduced",
        }
    ));
    doc.heading(1, "Cross-checks of the software");
    doc.para(format!(
        "Overall: {}. {} of {} checks hold. The two thermal solvers share only the 1-D physics: \
         on the FV solver's default grid, the largest difference between the analytical and the \
         FV (CVODE) shuttle-centre rise over the Fig. 5 cycle is below {} K, and the largest \
         displacement difference is below 0.1 % of the steady displacement, for each of the \
         four cases; the same two limits hold over a {}-pulse train (period {} ms, duty {}) of \
         the V actuator in vacuum and in air. A failed check makes `etact validate` exit with \
         status 1.",
        if passed { "PASS" } else { "FAIL" },
        criteria.iter().filter(|c| c.passed).count(),
        criteria.len(),
        fig5::TEMPERATURE_LIMIT_K,
        pulses::CYCLES,
        pulses::PERIOD * 1e3,
        pulses::DUTY,
    ));
    let rows = criteria
        .iter()
        .map(|c| {
            vec![
                c.name.clone(),
                format!("{:.3e} {}", c.measured, c.unit)
                    .trim_end()
                    .to_string(),
                c.limit_text.clone(),
                fig5::verdict(c.passed),
            ]
        })
        .collect();
    doc.table(&["check", "measured", "limit", "verdict"], rows);
    doc.heading(1, "Findings: the paper's claims");
    doc.para(format!(
        "The paper's printed claims, checked against the model: {reproduced} of {} reproduced. A \
         claim that is not reproduced is a finding about the paper (or about what it left \
         unsaid), with the numbers and the reason in its section; it does not fail the report \
         (`etact validate --strict` makes it).",
        findings.len()
    ));
    let rows = findings
        .iter()
        .map(|f| {
            vec![
                f.source.clone(),
                f.claim.clone(),
                if f.reproduced {
                    "reproduced"
                } else {
                    "not reproduced"
                }
                .to_string(),
                f.detail.clone(),
            ]
        })
        .collect();
    doc.table(&["source", "paper", "verdict", "model"], rows);
}

fn differences(doc: &mut Document) {
    doc.heading(1, "Where the model and the paper differ");
    doc.list(vec![
        "Eq. (31)'s coefficient D, read with the double-bar symbols (angle λLs) as it must be, \
         divides by sin(λLb). For the paper's own Z beam (Lb = 180 µm = 3·Ls) every λ = jπ/Ls is an \
         eigenvalue (symmetric modes 7, 21, 35, …) where D is 0/0; read with single bars its series \
         is about 30 K off at t = 0. The model computes every coefficient as the H-weighted \
         projection of the initial condition onto eigenfunctions normalised without that division \
         (eq. 24), and the segment ratios of eqs. (27)–(28) by a transfer relation across each \
         interface."
            .into(),
        "Eq. (19) factors into symmetric and antisymmetric families whose roots come in \
         near-coincident pairs; only the symmetric modes are excited by the symmetric Joule load, \
         and they are found per factor, bracketed between poles."
            .into(),
        "The shape factor. The paper prints S_F = S0·b·ha/(h0(b + ha)) + 1 (S0 ≈ 161/180); the \
         widely used Lin & Chiao (1996) factor is S = (b/h0)(2ha/b + 1) + 1, about twice as large \
         for Table 2. The report uses the printed one (the parameter files' default) and applies one \
         ε to beams and shuttle, computed with the beam width h0, as the paper does."
            .into(),
        "The paper states that the shape factor does not affect the transient response. It does: \
         ε = ε0/(ρCp) with ε0 = ka·S/(b·ha) enters every decay rate ε + k̂λn² of eq. (35), so in \
         air the rise time depends on S (and the Table 5 sign of h0 in air is set by it)."
            .into(),
        "The paper takes k, ρ̂, Cp and α constant at its own Table 2 case, whose shuttle centre \
         rises by 393 K. With the temperature dependence of single-crystal silicon (the \
         single-crystal-silicon preset: k ∝ T^−1.3, ξ = 1e-3 1/K, Cp ∝ T^0.25, Okada–Tokumaru α) \
         the finite volumes give a shuttle-centre rise of 729.5 K and a steady displacement of \
         8.73 µm for the V actuator at 5 V in vacuum, against 392.8 K and 4.15 µm for the closed \
         form, and a beam-mean rise time of 7.2 ms against 2.0 ms; the closed form's displacement \
         error passes 5 % at a peak rise of about 22 K in vacuum and 40 K in air (section \
         'Where the closed form holds')."
            .into(),
        "Eq. (36), cooling = minus heating, holds only once heating has reached the steady state; \
         the model uses the exact step(t) − step(t − t_h), valid for any heating time."
            .into(),
        "Eq. (38)'s Q and T are undefined in the paper; the steady state is computed exactly \
         (vacuum: shuttle-centre rise U²/(8kρ̂) for any geometry, beam-mean rise \
         U²·H·Lb·(4H·Lb + 3Ls)/(12kρ̂(2H·Lb + Ls)²))."
            .into(),
        "The printed G2 of the Z beam (and so its stiffness and blocked force) is garbled; the \
         stiffness here comes from Castigliano's theorem on the clamped–guided Z beam."
            .into(),
    ]);
}
