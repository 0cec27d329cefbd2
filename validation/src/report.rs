//! The report run: every section, the criteria summary, index.html and report.md.

use std::time::Instant;

use crate::doc::Document;
use crate::error::ValidationError;
use crate::fig5;
use crate::output::OutDir;
use crate::{ReportOutcome, ValidationOptions};

/// Writes the validation report into `options.out_dir` and evaluates its pass criteria.
///
/// Refuses an existing non-empty directory unless `options.force`. Every file is
/// written under a temporary name and renamed into place. Returns the criteria even
/// when some fail; errors are reserved for a report that could not be produced.
pub fn run(options: &ValidationOptions) -> Result<ReportOutcome, ValidationError> {
    let start = Instant::now();
    let mut out = OutDir::prepare(&options.out_dir, options.force)?;
    let mut body = Document::default();
    let mut criteria = Vec::new();
    criteria.extend(fig5::build(options.resolution, &mut out, &mut body)?);
    let statements = Vec::new();
    let elapsed = start.elapsed();
    let mut doc = Document {
        title: "etact validation report".into(),
        blocks: Vec::new(),
    };
    summary(&mut doc, &criteria, elapsed.as_secs_f64());
    doc.blocks.extend(body.blocks);
    out.write("report.md", doc.markdown().as_bytes())?;
    out.write("index.html", doc.html().as_bytes())?;
    Ok(ReportOutcome {
        out_dir: options.out_dir.clone(),
        files: out.written().to_vec(),
        criteria,
        statements,
        elapsed,
    })
}

fn summary(doc: &mut Document, criteria: &[crate::Criterion], seconds: f64) {
    let passed = criteria.iter().all(|c| c.passed);
    doc.heading(1, "Pass criteria");
    doc.para(format!(
        "Overall: {}. {} of {} criteria hold. Computed in {seconds:.1} s.",
        if passed { "PASS" } else { "FAIL" },
        criteria.iter().filter(|c| c.passed).count(),
        criteria.len()
    ));
    let rows = criteria
        .iter()
        .map(|c| {
            vec![
                c.name.clone(),
                format!("{:.3e} {}", c.measured, c.unit),
                format!("< {:.3e} {}", c.limit, c.unit),
                fig5::verdict(c.passed),
            ]
        })
        .collect();
    doc.table(&["criterion", "measured", "limit", "verdict"], rows);
}
