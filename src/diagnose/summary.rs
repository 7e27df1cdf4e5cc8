//! The options and results of a diagnosis: the named effects, the candidates of every
//! round, the calibration report and the summary (`summary.json`, `--json`).

use super::candidates::{self, CandidateRef, Effect};
use super::compare::RunData;
use super::fit::Evaluation;
use super::variant::{Calibration, ModelVariant};
use super::{gof, law, relief};
use serde::Serialize;
use std::path::PathBuf;

/// Options of the diagnosis.
#[derive(Debug, Clone, Serialize)]
pub struct DiagnoseOptions {
    /// Model-form tolerance ε (fraction of each channel's synchronous-average RMS).
    pub model_tolerance: f64,
    /// BIC decrease required to accept an effect.
    pub bic_margin: f64,
    /// Maximum number of effects named.
    pub max_effects: usize,
    /// Candidates considered (serialised by name; [`candidates::parse_list`] reads names).
    pub candidates: Vec<CandidateRef>,
    /// Dynamic-model samples per mesh cycle.
    pub steps_per_cycle: usize,
    /// Single-pair stiffness table replacing the compliance model (`--stiffness-table`).
    pub stiffness_table: Option<PathBuf>,
    /// Nelder–Mead iterations per start.
    pub max_iters: u64,
    /// Fit the mesh-stiffness calibration.
    pub calibrate: bool,
    /// Overall gap at or below which a residual above the noise still counts as within
    /// the model-form tolerance (differences between implementations of the model): the
    /// result is then not "unexplained" ([`gof`]). The search itself stops only at the
    /// noise level.
    pub explained_gap: f64,
    /// Relative reduction of the overall gap an effect must bring (effect size).
    pub min_gap_reduction: f64,
    /// Largest overall gap of a residual above the noise that is still a model-form
    /// discrepancy ([`super::adequacy`]); above it the residual is unexplained.
    pub model_form_gap: f64,
    /// The ordered relief (`--relief FILE`): part of the nominal model, and compared with
    /// the as-built relief ([`super::order`]).
    pub relief_order: Option<PathBuf>,
    /// The known friction (`--friction`): part of the nominal model.
    pub friction: Option<Effect>,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        DiagnoseOptions {
            model_tolerance: 0.03,
            bic_margin: 10.0,
            max_effects: 3,
            candidates: candidates::ALL.to_vec(),
            steps_per_cycle: 256,
            stiffness_table: None,
            max_iters: 60,
            calibrate: true,
            explained_gap: 0.03,
            min_gap_reduction: 0.25,
            model_form_gap: 0.10,
            relief_order: None,
            friction: None,
        }
    }
}

/// One named effect with its fitted parameters.
#[derive(Debug, Clone, Serialize)]
pub struct NamedEffect {
    /// Effect name.
    pub name: String,
    /// The effect (SI parameters).
    pub effect: Effect,
    /// Parameter names, values (SI) and standard uncertainties.
    pub parameters: Vec<ParameterEstimate>,
    /// BIC decrease when the effect was added.
    pub delta_bic: f64,
    /// Overall gap after adding it.
    pub gap_after: f64,
}

/// One fitted parameter.
#[derive(Debug, Clone, Serialize)]
pub struct ParameterEstimate {
    /// Name (SI unit in the suffix).
    pub name: String,
    /// Value.
    pub value: f64,
    /// Standard uncertainty (NaN → null when not identifiable).
    pub std_error: Option<f64>,
}

/// One candidate of one round.
#[derive(Debug, Clone, Serialize)]
pub struct CandidateResult {
    /// Round (1 = first effect).
    pub round: usize,
    /// Candidate name.
    pub name: String,
    /// Fitted parameters.
    pub parameters: Vec<(String, f64)>,
    /// Calibrated mesh-stiffness scale with it.
    pub mesh_stiffness_scale: f64,
    /// χ².
    pub chi2: f64,
    /// BIC.
    pub bic: f64,
    /// BIC decrease vs the current model (positive = better).
    pub delta_bic: f64,
    /// Overall gap.
    pub gap: f64,
}

/// Per-channel gap of one run.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelGap {
    /// Run file.
    pub run: String,
    /// Pinion torque (N·m).
    pub torque_nm: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
    /// Channel column name.
    pub channel: String,
    /// Gap of the nominal model.
    pub gap_before: f64,
    /// Gap of the calibrated nominal model.
    pub gap_calibrated: f64,
    /// Gap of the final model.
    pub gap_after: f64,
    /// Noise floor of the gap.
    pub noise_floor: f64,
    /// Noise σ of the channel.
    pub noise_sigma: f64,
    /// Mesh harmonics with the largest baseline residual (harmonic, amplitude).
    pub top_harmonics: Vec<(usize, f64)>,
    /// RMS baseline residual per part of the mesh cycle (name, RMS).
    pub cycle_parts: Vec<(String, f64)>,
    /// Largest residual shaft orders (non-mesh), (order, amplitude), if the record is long enough.
    pub shaft_orders: Vec<(f64, f64)>,
}

/// Band of the mesh-stiffness calibration scale within which it counts as a calibration
/// of the nominal stiffness (±10 %, the scatter of ISO 6336-1 single-pair stiffness
/// against FE and measurement, ISO 6336-1:2019 §9); outside it the stiffness model itself
/// differs from the data's and the scale is reported as a model-form discrepancy.
pub const STIFFNESS_BAND: (f64, f64) = (0.9, 1.1);

/// A calibrated nominal value outside its band: a model-form discrepancy.
#[derive(Debug, Clone, Serialize)]
pub struct Discrepancy {
    /// Which nominal (`mesh_stiffness`).
    pub name: String,
    /// Its calibrated value (a scale of the nominal).
    pub value: f64,
    /// The band of a calibration.
    pub band: (f64, f64),
    /// In words.
    pub text: String,
}

/// The calibration of the nominal model (`summary.json` key `calibration`, first): the
/// mesh-stiffness scale κ, its band and the discrepancies outside it. A DC offset per
/// channel is also removed (per channel in the comparison, not listed).
#[derive(Debug, Clone, Serialize)]
pub struct CalibrationReport {
    /// Scale of the single-pair (compliance) mesh stiffness (1 without calibration).
    pub mesh_stiffness_scale: f64,
    /// Whether κ was fitted.
    pub fitted: bool,
    /// Band of a calibration ([`STIFFNESS_BAND`]).
    pub band: (f64, f64),
    /// Calibrated nominals outside their band (model-form discrepancies).
    pub discrepancies: Vec<Discrepancy>,
    /// In words (the first line of the report).
    pub text: String,
}

impl CalibrationReport {
    /// The report of a fitted (or fixed) calibration.
    pub fn new(c: &Calibration, fitted: bool) -> CalibrationReport {
        let k = c.mesh_stiffness_scale;
        let (lo, hi) = STIFFNESS_BAND;
        let mut discrepancies = Vec::new();
        if fitted && !(lo..=hi).contains(&k) {
            discrepancies.push(Discrepancy {
                name: "mesh_stiffness".into(),
                value: k,
                band: STIFFNESS_BAND,
                text: format!(
                    "model-form discrepancy mesh_stiffness: the data need {:.3}× the model's mesh stiffness ({:+.0} %), outside the calibration band {lo}…{hi}: the stiffness model differs from the data's",
                    k,
                    100.0 * (k - 1.0)
                ),
            });
        }
        let text = if !fitted {
            "calibration: none (mesh-stiffness scale fixed at 1)".to_string()
        } else if let Some(d) = discrepancies.first() {
            format!("calibration: mesh-stiffness scale {k:.4} — {}", d.text)
        } else {
            format!("calibration: mesh-stiffness scale {k:.4} (within the band {lo}…{hi}); a DC offset per channel")
        };
        CalibrationReport { mesh_stiffness_scale: k, fitted, band: STIFFNESS_BAND, discrepancies, text }
    }
}

/// Summary of a diagnosis (`summary.json`, `--json`).
#[derive(Debug, Clone, Serialize)]
pub struct DiagnosisSummary {
    /// Calibration (reported first; a scale outside its band is a model-form discrepancy).
    pub calibration: CalibrationReport,
    /// The adequacy of the final model: explained to the noise, up to a model-form
    /// discrepancy (its size and place), or unexplained; the verdict in one sentence.
    pub adequacy: super::adequacy::Adequacy,
    /// Goodness of fit of the final model against the noise, and where a residual that
    /// remains is (`unexplained.remains`: the binary exits with code 4).
    pub unexplained: gof::Unexplained,
    /// The relative evidence for each effect the search found (named or not).
    pub naming: Vec<super::naming::NamingEvidence>,
    /// The friction law, when sliding friction is named.
    pub friction_law: Option<law::FrictionLawReport>,
    /// The tip relief, when one is named: shared or per gear (both fits, ΔBIC), linear or
    /// parabolic, and its profile chart per gear.
    pub relief: Option<relief::ReliefReport>,
    /// The as-built relief against the order (`--relief FILE`, [`super::order`]).
    pub relief_order: Option<super::order::OrderReport>,
    /// 95 % intervals by effect name (profile likelihood, inflated when the fit is poor).
    pub intervals: serde_json::Map<String, serde_json::Value>,
    /// Dataset name.
    pub dataset: String,
    /// Config used.
    pub config: PathBuf,
    /// Names of the effects found (empty when none is needed).
    pub named_effects: Vec<String>,
    /// Fitted parameters by effect name: {"sliding_friction": {"mu": 0.045, "mu_std": …}}.
    pub parameters: serde_json::Map<String, serde_json::Value>,
    /// Details of the named effects.
    pub effects: Vec<NamedEffect>,
    /// Overall gap of the nominal model.
    pub gap_before: f64,
    /// Overall gap after calibration only.
    pub gap_calibrated: f64,
    /// Overall gap of the final model.
    pub gap_after: f64,
    /// Per run and channel.
    pub per_channel: Vec<ChannelGap>,
    /// All candidates of all rounds.
    pub candidates: Vec<CandidateResult>,
    /// Mesh phase of the nominal model per run (cycles at the first sample).
    pub phases_cycles: Vec<f64>,
    /// Evidence pointing to the effects, in words.
    pub evidence: Vec<String>,
    /// Options used.
    pub options: DiagnoseOptions,
    /// Wall time (s).
    pub elapsed_s: f64,
    /// Files written.
    pub files: Vec<PathBuf>,
    /// Reader warnings.
    pub warnings: Vec<String>,
    /// Physical quantities the config leaves out and gearopt derived from the pair's own
    /// geometry ([`crate::config::Config::assumed`]).
    pub assumed: Vec<String>,
}

/// Result of the in-memory diagnosis (the report is drawn from it).
#[derive(Debug, Clone)]
pub struct Diagnosis {
    /// The summary.
    pub summary: DiagnosisSummary,
    /// Prepared runs.
    pub runs: Vec<RunData>,
    /// Nominal evaluation (with samples).
    pub baseline: Evaluation,
    /// Final evaluation (with samples).
    pub final_eval: Evaluation,
    /// Final model variant.
    pub variant: ModelVariant,
}
