//! Model-vs-measurement diagnosis (`gearopt diagnose`) and the export of simulations
//! "as if measured" (`gearopt simulate … --export-measurement`).
//!
//! # Workflow ([`diagnose`])
//!
//! 1. **Baseline.** Every run of a [`crate::measure`] dataset is simulated with the
//!    nominal model of the config (no optional effect: no friction, perfect involute,
//!    linear formulation). Each record's mesh phase is found by cross-correlation of the
//!    synchronous average with the model ([`compare`]); channel by channel the gap is the
//!    normalised RMS residual of the synchronous average, broken down by mesh harmonic,
//!    by part of the mesh cycle (A–B double contact, B–P, P–C single contact) and by
//!    operating point; non-mesh (shaft-order) lines of the residual are listed.
//! 2. **Calibration** (not an effect): a mesh-stiffness scale κ and a DC offset per channel,
//!    the nominal parameters an independent implementation or a real rig does not pin
//!    down. κ is refitted jointly with every candidate, so it cannot swallow an effect
//!    whose signature it does not share.
//! 3. **Candidates** ([`Effect`]): each fitted by Nelder–Mead (argmin) in a bounded
//!    transformed space, in parallel (rayon). The best is accepted when it lowers the
//!    BIC = χ² + k ln n by more than [`DiagnoseOptions::bic_margin`]; χ² counts the
//!    residual of the synchronous average against the noise of the average plus a
//!    model-form tolerance ε ([`DiagnoseOptions::model_tolerance`]), so that small
//!    model-form differences are not evidence. Then the next effect is searched on top,
//!    until nothing improves the criterion.
//!    `spacing_error` and `eccentricity` (once-per-revolution content) are fitted by linear
//!    least squares on the responses to unit excitations ([`fit::fit_excitation`]), then
//!    evaluated by the full simulation. They are tested only when every record spans at
//!    least one pinion revolution; the comparison of *all* candidates then switches to the
//!    revolution-synchronous average (z_p cycles, [`compare::RunData::revolution_bins_per_cycle`]
//!    bins per cycle) with a search over the revolution phase (which of the z_p cycles the
//!    record starts in, [`compare::revolution_offset`]). They are in the default candidate
//!    list; with records shorter than a revolution they are dropped and the evidence says so.
//! 4. **Report** ([`report`]): `report.md`, `index.html`, `summary.json`, SVG + PNG figures.

pub mod compare;
pub mod effect;
pub mod excitation;
pub mod export;
pub mod fit;
pub mod report;

pub use effect::{parse_effect, Calibration, Effect, GearSide, ModelSignals, ModelVariant, EFFECT_NAMES};
pub use export::{export_measurement, ExportOptions};

use crate::analysis::PairModel;
use crate::config::Config;
use crate::measure::{self, Channel, Dataset, MeasureError};
use compare::{RunData, RunFit};
use fit::{Evaluation, Kind, Problem};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Errors of the diagnosis and the export.
#[derive(Debug, thiserror::Error)]
pub enum DiagnoseError {
    /// The measurement set is invalid (names file, line and column).
    #[error(transparent)]
    Measure(#[from] MeasureError),
    /// The gear pair of the dataset could not be resolved to a config.
    #[error("{dataset}: gear_pair `{gear_pair}`: no config found (looked at {})", searched.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "))]
    GearPair {
        /// The dataset.toml.
        dataset: PathBuf,
        /// The `gear_pair` value.
        gear_pair: String,
        /// Paths tried.
        searched: Vec<PathBuf>,
    },
    /// The config or model could not be built.
    #[error(transparent)]
    Model(#[from] crate::error::Error),
    /// An effect specification is invalid.
    #[error("effect `{effect}`: {message}")]
    Effect {
        /// Effect name.
        effect: String,
        /// What is wrong.
        message: String,
    },
    /// Invalid input to the simulation.
    #[error("simulation: {message}")]
    Simulation {
        /// Message.
        message: String,
    },
    /// An option is out of range.
    #[error("`{field}`: {message}")]
    Invalid {
        /// Option name.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// Writing the report failed.
    #[error(transparent)]
    Report(#[from] crate::report::ReportError),
}

/// Options of the diagnosis.
#[derive(Debug, Clone, Serialize)]
pub struct DiagnoseOptions {
    /// Model-form tolerance ε (fraction of each channel's synchronous-average RMS).
    pub model_tolerance: f64,
    /// BIC decrease required to accept an effect.
    pub bic_margin: f64,
    /// Maximum number of effects named.
    pub max_effects: usize,
    /// Candidates considered (names of [`EFFECT_NAMES`]).
    pub candidates: Vec<String>,
    /// Dynamic-model samples per mesh cycle.
    pub steps_per_cycle: usize,
    /// Single-pair stiffness table replacing the compliance model (`--stiffness-table`).
    pub stiffness_table: Option<PathBuf>,
    /// Nelder–Mead iterations per start.
    pub max_iters: u64,
    /// Fit the mesh-stiffness calibration.
    pub calibrate: bool,
    /// Overall gap below which the data count as explained (noise plus model-form
    /// differences between implementations): no further effect is searched.
    pub explained_gap: f64,
    /// Relative reduction of the overall gap an effect must bring (effect size).
    pub min_gap_reduction: f64,
}

impl Default for DiagnoseOptions {
    fn default() -> Self {
        DiagnoseOptions {
            model_tolerance: 0.03,
            bic_margin: 10.0,
            max_effects: 3,
            candidates: [
                "sliding_friction",
                "tip_relief",
                "contact_loss",
                "bearing_stiffness",
                "mesh_damping",
                "spacing_error",
                "eccentricity",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect(),
            steps_per_cycle: 256,
            stiffness_table: None,
            max_iters: 60,
            calibrate: true,
            explained_gap: 0.03,
            min_gap_reduction: 0.25,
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

/// Summary of a diagnosis (`summary.json`, `--json`).
#[derive(Debug, Clone, Serialize)]
pub struct DiagnosisSummary {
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
    /// Calibration (reported as such, not an effect).
    pub calibration: Calibration,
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
}

/// Resolves the config of a dataset: `--config` override, then `<dataset>/<gear_pair>`
/// when it is a path, then `./configs/<name>.toml`, then the crate's `configs/`.
pub fn resolve_config(dataset_dir: &Path, gear_pair: &str, config: Option<&Path>) -> Result<PathBuf, DiagnoseError> {
    if let Some(c) = config {
        return Ok(c.to_path_buf());
    }
    let mut searched = Vec::new();
    let looks_like_path = gear_pair.contains('/') || gear_pair.contains('\\') || gear_pair.ends_with(".toml");
    if looks_like_path {
        let p = dataset_dir.join(gear_pair);
        if p.is_file() {
            return Ok(p);
        }
        searched.push(p);
    } else {
        let file = format!("{gear_pair}.toml");
        for base in [PathBuf::from("configs"), Path::new(env!("CARGO_MANIFEST_DIR")).join("configs")] {
            let p = base.join(&file);
            if p.is_file() {
                return Ok(p);
            }
            searched.push(p);
        }
    }
    Err(DiagnoseError::GearPair { dataset: dataset_dir.join(measure::DATASET_FILE), gear_pair: gear_pair.to_string(), searched })
}

/// Reads a dataset, resolving its gear pair to a config (see [`resolve_config`]).
pub fn load_dataset(dir: &Path, config: Option<&Path>) -> Result<(Dataset, PairModel), DiagnoseError> {
    let resolved: std::cell::RefCell<Option<Result<(PathBuf, Config), DiagnoseError>>> = std::cell::RefCell::new(None);
    let cb = |gp: &str, rpm: f64| -> Result<f64, String> {
        let mut slot = resolved.borrow_mut();
        if slot.is_none() {
            *slot = Some(resolve_config(dir, gp, config).and_then(|p| Config::load(&p).map(|c| (p, c)).map_err(DiagnoseError::from)));
        }
        match slot.as_ref() {
            Some(Ok((_, c))) => Ok(c.pair.mesh_period_s(rpm * std::f64::consts::PI / 30.0)),
            Some(Err(e)) => Err(e.to_string()),
            None => Err("unresolved".into()),
        }
    };
    let ds = measure::read_dataset(dir, &cb)?;
    let cfg = match resolved.into_inner() {
        Some(Ok((_, c))) => c,
        Some(Err(e)) => return Err(e),
        None => {
            let p = resolve_config(dir, &ds.gear_pair, config)?;
            Config::load(&p)?
        }
    };
    let model = PairModel::new(cfg, None)?;
    Ok((ds, model))
}

/// Nominal mean mesh stiffness (N/m) at `torque_nm`.
pub fn mean_mesh_stiffness(model: &PairModel, torque_nm: f64) -> f64 {
    let none = crate::geometry::relief::ReliefDesign::none();
    let k = |s: f64| model.k(s);
    let sol = model.static_model(&none, &k).solve(torque_nm);
    let v = &sol.mesh_k_n_per_m;
    let m = v.iter().sum::<f64>() / v.len().max(1) as f64;
    if m.is_finite() && m > 0.0 {
        m
    } else {
        1e8
    }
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

/// The diagnosis of a dataset in memory (no file written).
pub fn diagnose_dataset(ds: &Dataset, model: &PairModel, opts: &DiagnoseOptions) -> Result<Diagnosis, DiagnoseError> {
    let started = std::time::Instant::now();
    if !(opts.model_tolerance.is_finite() && opts.model_tolerance >= 0.0) {
        return Err(DiagnoseError::Invalid { field: "model_tolerance".into(), message: "must be finite and ≥ 0".into() });
    }
    let mut kinds = Vec::new();
    for c in &opts.candidates {
        let k = Kind::from_name(c).ok_or_else(|| DiagnoseError::Invalid {
            field: "candidates".into(),
            message: format!("unknown effect `{c}`; allowed: {}", EFFECT_NAMES.join(", ")),
        })?;
        kinds.push(k);
    }
    let pair = model.pair();
    let teeth = pair.pinion.teeth as usize;
    let mut evidence = Vec::new();
    // once-per-revolution candidates need records of ≥ 1 revolution and the
    // revolution-synchronous comparison
    let rev_kinds = kinds.iter().any(|k| matches!(k, Kind::SpacingError | Kind::Eccentricity));
    let long_enough = ds
        .runs
        .iter()
        .all(|r| r.record.duration_s() >= 0.999 * pair.mesh_period_s(r.pinion_speed_rpm * std::f64::consts::PI / 30.0) * teeth as f64);
    if rev_kinds && !long_enough {
        evidence.push(format!(
            "spacing_error and eccentricity not tested: they need records of at least one pinion revolution ({teeth} mesh cycles) in every run"
        ));
        kinds.retain(|k| !matches!(k, Kind::SpacingError | Kind::Eccentricity));
    }
    let revolution = rev_kinds && long_enough;
    let runs: Vec<RunData> =
        ds.runs.iter().map(|r| RunData::with_mode(r, pair, mean_mesh_stiffness(model, r.pinion_torque_Nm), revolution)).collect();
    let mut problem = Problem { model, runs: &runs, eps: opts.model_tolerance, steps_per_cycle: opts.steps_per_cycle, entry_hints: vec![] };
    let nominal = ModelVariant::nominal();
    let baseline = problem.evaluate(&nominal, true);
    problem.entry_hints = baseline.fits.iter().map(|f| f.tooth_entry_cycle).collect();
    let problem = problem;
    // calibration
    let mut current = if opts.calibrate {
        fit::fit_candidate(&problem, &nominal, None, true, 0, opts.max_iters)
    } else {
        fit::Fitted {
            kind: None,
            variant: nominal.clone(),
            chi2: baseline.chi2,
            gap: baseline.gap,
            bic: problem.bic(baseline.chi2, 0),
            evaluations: 0,
        }
    };
    let calibrated_eval = problem.evaluate(&current.variant, false);
    let k_cal = usize::from(opts.calibrate);
    current.bic = problem.bic(current.chi2, k_cal);
    let mut k_used = k_cal;
    let mut named: Vec<NamedEffect> = Vec::new();
    let mut candidates = Vec::new();
    for round in 1..=opts.max_effects {
        if current.gap <= opts.explained_gap {
            evidence.push(format!(
                "round {round}: the overall gap {:.4} is within the explained level {:.3} (noise and model-form tolerance): no further effect needed",
                current.gap, opts.explained_gap
            ));
            break;
        }
        let remaining: Vec<Kind> = kinds.iter().copied().filter(|k| !named.iter().any(|n| n.name == k.name())).collect();
        if remaining.is_empty() {
            break;
        }
        use rayon::prelude::*;
        let fits: Vec<fit::Fitted> = remaining
            .par_iter()
            .map(|&k| fit::fit_candidate(&problem, &current.variant, Some(k), opts.calibrate, k_used, opts.max_iters))
            .collect();
        for f in &fits {
            let k = f.kind.expect("candidate");
            let e = f.variant.effects.iter().find(|e| e.name() == k.name());
            candidates.push(CandidateResult {
                round,
                name: k.name().into(),
                parameters: e.map(|e| e.parameters()).unwrap_or_default(),
                mesh_stiffness_scale: f.variant.calibration.mesh_stiffness_scale,
                chi2: f.chi2,
                bic: f.bic,
                delta_bic: current.bic - f.bic,
                gap: f.gap,
            });
        }
        let gap_limit = (1.0 - opts.min_gap_reduction) * current.gap;
        let (ok, rejected): (Vec<fit::Fitted>, Vec<fit::Fitted>) =
            fits.into_iter().filter(|f| f.bic.is_finite()).partition(|f| current.bic - f.bic > opts.bic_margin && f.gap <= gap_limit);
        let best = ok.into_iter().min_by(|a, b| a.bic.total_cmp(&b.bic));
        let Some(best) = best else {
            let top = rejected.iter().min_by(|a, b| a.bic.total_cmp(&b.bic));
            evidence.push(match top {
                Some(t) => format!(
                    "round {round}: no candidate lowers the BIC by > {:.1} and the gap by ≥ {:.0} % (best {}: ΔBIC {:.1}, gap {:.4} → {:.4}): no further effect needed",
                    opts.bic_margin, 100.0 * opts.min_gap_reduction, t.kind.map_or("-", |k| k.name()), current.bic - t.bic, current.gap, t.gap
                ),
                None => format!("round {round}: no candidate could be fitted"),
            });
            break;
        };
        let delta = current.bic - best.bic;
        let kind = best.kind.expect("candidate");
        evidence.push(format!(
            "round {round}: {} lowers the BIC by {:.1}; overall gap {:.4} → {:.4}",
            kind.name(),
            delta,
            current.gap,
            best.gap
        ));
        let unc = fit::uncertainty(&problem, &best.variant, kind);
        let eff = best.variant.effects.iter().find(|e| e.name() == kind.name()).cloned().unwrap_or(Effect::ContactLoss);
        let parameters = eff
            .parameters()
            .into_iter()
            .enumerate()
            .map(|(i, (n, v))| ParameterEstimate { name: n, value: v, std_error: unc.get(i).copied().filter(|x| x.is_finite()) })
            .collect();
        named.push(NamedEffect { name: kind.name().into(), effect: eff, parameters, delta_bic: delta, gap_after: best.gap });
        k_used += if kind == Kind::BearingStiffness && !fit::has_friction(&current.variant) { 1 } else { kind.n_params(teeth) };
        current = best;
    }
    let final_eval = problem.evaluate(&current.variant, true);
    let per_channel = report::channel_gaps(&runs, &baseline, &calibrated_eval, &final_eval, model);
    evidence.extend(report::evidence_lines(&runs, &baseline, &per_channel));
    let mut parameters = serde_json::Map::new();
    for n in &named {
        let mut m = serde_json::Map::new();
        if let Effect::SlidingFriction { model, .. } = &n.effect {
            m.insert("model".into(), serde_json::Value::String(model.clone()));
        }
        for p in &n.parameters {
            m.insert(p.name.clone(), serde_json::json!(p.value));
            m.insert(format!("{}_std", p.name), serde_json::json!(p.std_error));
        }
        parameters.insert(n.name.clone(), serde_json::Value::Object(m));
    }
    let summary = DiagnosisSummary {
        dataset: ds.name.clone(),
        config: model.config.path.clone(),
        named_effects: named.iter().map(|n| n.name.clone()).collect(),
        parameters,
        effects: named,
        gap_before: baseline.gap,
        gap_calibrated: calibrated_eval.gap,
        gap_after: final_eval.gap,
        calibration: current.variant.calibration,
        per_channel,
        candidates,
        phases_cycles: baseline.fits.iter().map(|f: &RunFit| f.phase_cycles).collect(),
        evidence,
        options: opts.clone(),
        elapsed_s: started.elapsed().as_secs_f64(),
        files: vec![],
        warnings: ds.warnings.clone(),
    };
    Ok(Diagnosis { summary, runs, baseline, final_eval, variant: current.variant })
}

/// `gearopt diagnose DATASET_DIR [--config C] [--out DIR] [--force]`: reads and diagnoses
/// the dataset; with `out`, writes report.md, index.html, summary.json and the figures
/// into `out` atomically (nothing is written on error).
pub fn diagnose(dataset: &Path, config: Option<&Path>, out: Option<&Path>, force: bool) -> Result<DiagnosisSummary, DiagnoseError> {
    diagnose_with(dataset, config, out, force, &DiagnoseOptions::default())
}

/// [`diagnose`] with explicit options.
pub fn diagnose_with(
    dataset: &Path,
    config: Option<&Path>,
    out: Option<&Path>,
    force: bool,
    opts: &DiagnoseOptions,
) -> Result<DiagnosisSummary, DiagnoseError> {
    let (ds, model) = load_dataset(dataset, config)?;
    let model = match &opts.stiffness_table {
        Some(t) => PairModel::new(model.config.clone(), Some(t))?,
        None => model,
    };
    if let Some(o) = out {
        if o.exists() && !force {
            return Err(crate::report::ReportError::AlreadyExists { path: o.to_path_buf() }.into());
        }
    }
    let d = diagnose_dataset(&ds, &model, opts)?;
    let mut summary = d.summary.clone();
    if let Some(o) = out {
        summary.files = report::write_report(&d, &model, o, force)?;
    }
    Ok(summary)
}

/// The channel columns of a run (for reports).
pub fn channel_names(run: &RunData) -> Vec<Channel> {
    run.channels.iter().map(|c| c.channel).collect()
}
