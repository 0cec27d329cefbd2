//! What a fit returns: the fitted keys with their uncertainty, every start's outcome,
//! the data against the model.

use serde::Serialize;

use etact::Params;

use crate::model::Scale;
/// Whether the residuals are weighted by stated uncertainties.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Uncertainties {
    /// Every series has `sigma_<column>`: the covariance is (JᵀJ)⁻¹ of the weighted
    /// residuals and χ²/dof tests the model against them.
    Stated,
    /// Some series have none (they are weighted by their RMS): the covariance is scaled
    /// by χ²/dof, the residuals' own estimate of the noise.
    Estimated,
}

/// One fitted key.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Fitted {
    /// The dotted key.
    pub key: String,
    /// The fitted value.
    pub value: f64,
    /// Its standard error (`None`: not identifiable from the data).
    pub std_error: Option<f64>,
    /// The 95 % interval (Student t on the residuals' degrees of freedom), symmetric in
    /// the search scale: in ln of the value for a log-scaled key.
    pub ci95: Option<[f64; 2]>,
    /// The start of the best run.
    pub start: f64,
    /// The bounds.
    pub bounds: [f64; 2],
    /// The search scale.
    pub scale: Scale,
}

/// How one start ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StartOutcome {
    /// The start values, in the order of the free keys.
    pub start: Vec<f64>,
    /// The values it ended at.
    pub end: Vec<f64>,
    /// χ² at the end (the weighted residuals' sum of squares).
    pub chi2: f64,
    /// Whether the search converged (MINPACK's tests met).
    pub converged: bool,
    /// Why it ended.
    pub termination: String,
    /// Model evaluations.
    pub evaluations: usize,
    /// Trial points where the model failed (rejected as steps).
    pub failed_evaluations: usize,
}

/// One fitted series: data, uncertainties and model.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeriesFit {
    /// The column.
    pub name: String,
    /// The data.
    pub data: Vec<f64>,
    /// The stated uncertainties, if given.
    pub sigma: Option<Vec<f64>>,
    /// The model at the start values of the base design.
    pub model_start: Vec<f64>,
    /// The model at the fitted values.
    pub model: Vec<f64>,
    /// RMS of data − model, in the column's unit.
    pub residual_rms: f64,
}

impl SeriesFit {
    /// RMS of the data, in the column's unit (the scale of [`SeriesFit::residual_rms`]).
    pub fn data_rms(&self) -> f64 {
        crate::data::rms(&self.data)
    }
}

/// One data set's fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DatasetFit {
    /// The data set's name (its file).
    pub label: String,
    /// What it is.
    pub kind: String,
    /// The axis column.
    pub axis_name: &'static str,
    /// The axis.
    pub axis: Vec<f64>,
    /// Its series.
    pub series: Vec<SeriesFit>,
}

/// The outcome of a fit.
#[derive(Debug, Clone, Serialize)]
pub struct FitResult {
    /// The fitted keys, in the order given.
    pub parameters: Vec<Fitted>,
    /// Correlation matrix of the fitted keys, in their order.
    pub correlation: Vec<Vec<f64>>,
    /// χ² per degree of freedom.
    pub chi2_per_dof: f64,
    /// RMS of the weighted residuals, √(χ²/points).
    pub residual_rms: f64,
    /// Whether the best start converged.
    pub converged: bool,
    /// Stated or estimated uncertainties.
    pub uncertainties: Uncertainties,
    /// Data points fitted.
    pub points: usize,
    /// Degrees of freedom, points − free keys.
    pub dof: usize,
    /// Model evaluations over all starts.
    pub evaluations: usize,
    /// Every start's outcome, in order.
    pub starts: Vec<StartOutcome>,
    /// What the caller should know: non-identifiable pairs, keys at their bounds, a χ²
    /// far from its expectation, data off the model by a unit's factor.
    pub warnings: Vec<String>,
    /// The data against the fit.
    pub datasets: Vec<DatasetFit>,
    /// The base design with the fitted values.
    #[serde(skip)]
    pub params: Params,
}

impl FitResult {
    /// The result in the JSON of `etact fit --format json`: `parameters` keyed by the
    /// key (`value`, `std_error`, `ci95`), `correlation` in the order of `free`,
    /// `chi2_per_dof`, `residual_rms`, `converged`, and the rest.
    pub fn to_json(&self) -> serde_json::Value {
        let mut params = serde_json::Map::new();
        for p in &self.parameters {
            params.insert(
                p.key.clone(),
                serde_json::json!({
                    "value": p.value,
                    "std_error": p.std_error,
                    "ci95": p.ci95,
                    "start": p.start,
                    "bounds": p.bounds,
                    "scale": p.scale,
                }),
            );
        }
        serde_json::json!({
            "parameters": params,
            "free": self.parameters.iter().map(|p| &p.key).collect::<Vec<_>>(),
            "correlation": self.correlation,
            "chi2_per_dof": self.chi2_per_dof,
            "residual_rms": self.residual_rms,
            "converged": self.converged,
            "uncertainties": self.uncertainties,
            "points": self.points,
            "dof": self.dof,
            "evaluations": self.evaluations,
            "starts": self.starts,
            "warnings": self.warnings,
            "datasets": self.datasets,
        })
    }
}
