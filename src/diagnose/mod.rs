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
//! 3. **Candidates** ([`candidates`]: one type per effect in one file, its parameters the
//!    [`Effect`], fitted as a [`Candidate`]): each fitted by Nelder–Mead (argmin) in a bounded
//!    transformed space, in parallel (rayon). The best is accepted when it lowers the
//!    BIC = χ² + k ln n by more than [`DiagnoseOptions::bic_margin`]; χ² counts the
//!    residual of the synchronous average against the noise of the average plus a
//!    model-form tolerance ε ([`DiagnoseOptions::model_tolerance`]), so that small
//!    model-form differences are not evidence. Then the next effect is searched on top,
//!    until nothing improves the criterion or the residual is at the noise level
//!    ([`gof`]: a χ²/ν test against the noise σ estimated from the residual; only then
//!    "no further effect needed"). An effect is not named when the part of the gap it
//!    explains is below the model-form tolerance ε and it leaves the residual above the
//!    noise. A **refinement** ([`Candidate::refines`]: the per-gear relief of the shared
//!    one) is fitted only in a round where the candidate it refines fits best, from that
//!    fit, and replaces it when its BIC is lower. **Joint search** ([`joint`]): when a
//!    round names nothing and the residual is unexplained, pairs of candidates (the named
//!    effects refitted, and the round's best) are fitted jointly before the search
//!    concludes (bounded, deterministic).
//!    `spacing_error` and `eccentricity` (once-per-revolution content) are fitted by linear
//!    least squares on the responses to unit excitations ([`linear::fit_excitation`]), then
//!    evaluated by the full simulation. They are tested only when every record spans at
//!    least one pinion revolution; the comparison of *all* candidates then switches to the
//!    revolution-synchronous average (z_p cycles, [`compare::RunData::revolution_bins_per_cycle`]
//!    bins per cycle) with a search over the revolution phase (which of the z_p cycles the
//!    record starts in, [`compare::revolution_offset`]). They are in the default candidate
//!    list; with records shorter than a revolution they are dropped and the evidence says so.
//! 4. **Friction law** ([`law`]): when sliding friction is named, the seed's laws are
//!    compared by BIC, each at its best fit (the search's own law refitted too); the
//!    chosen one replaces the search's Coulomb fit. When a relief is also named, the laws
//!    are compared again on the relief refitted with the chosen law (the two overlap: on
//!    the relief of the search the medium-relief set chose smooth over its true Coulomb).
//!    **Tip relief** ([`relief`]): when a tip relief is named, the shared (`tip_relief`) and
//!    the per-gear (`tip_relief_per_gear`) model are refitted on the final model and the
//!    BIC picks one (both fits and the ΔBIC are reported), then linear against parabolic
//!    (or "cannot be distinguished"); the report charts the relief per gear as the
//!    optimizer's profile chart.
//! 5. **Intervals** ([`interval`]): 95 % profile-likelihood intervals of every named
//!    parameter, inflated by the Birge ratio when the fit is poor. From here on (and for
//!    the noise re-estimate on the named effects' residual) the mesh phase of each run is
//!    at its maximum likelihood, profiled out of every χ² ([`compare::PhaseEstimate`]);
//!    the search before uses the correlation phase.
//! 6. **Naming and adequacy** (issue 25): every effect of the search is named only on
//!    relative evidence against the final model without it ([`naming`]: ΔBIC and gap
//!    reduction, stable under a 3× noise and with the residual as the noise, parameters
//!    consistent run by run); those that fail are dropped (listed as partial fits). The
//!    adequacy is stated apart ([`adequacy`]): explained to the noise, up to a model-form
//!    discrepancy (its size in % of each channel's p-p and where it sits), or unexplained;
//!    exit code 4 only for "unexplained" with nothing named. The goodness of fit ([`gof`])
//!    locates the residual by channel, operating point, mesh harmonic and shaft order. The
//!    calibration is reported first ([`CalibrationReport`]; a mesh-stiffness scale outside
//!    [`STIFFNESS_BAND`] is the model-form discrepancy `mesh_stiffness`).
//! 7. **Report** ([`report`]): `report.md`, `index.html`, `summary.json`, SVG + PNG figures.

pub mod adequacy;
pub mod candidates;
pub mod compare;
mod conclude;
pub mod excitation;
pub mod export;
pub mod fit;
pub mod gof;
pub mod interval;
pub mod joint;
pub mod law;
pub mod linear;
mod load;
pub mod memo;
pub mod naming;
pub mod order;
pub mod relief;
pub mod report;
pub mod rundata;
mod search;
pub mod simulation;
pub mod summary;
pub mod variant;

pub use crate::geometry::relief::Shape;
pub use candidates::{parse_effect, Candidate, CandidateRef, Effect, GearSide};
pub use export::{export_dataset, export_dataset_observed, export_measurement, ExportOptions};
pub use load::{load_dataset, mean_mesh_stiffness, resolve_config};
pub use summary::{
    CalibrationReport, CandidateResult, ChannelGap, DiagnoseOptions, Diagnosis, DiagnosisSummary, Discrepancy, NamedEffect,
    ParameterEstimate, STIFFNESS_BAND,
};
pub use variant::{Calibration, ModelSignals, ModelVariant};

use crate::measure::{Channel, Dataset, MeasureError};
use crate::model::PairModel;
use crate::study::Progress;
use compare::{
    PhaseEstimate::{Correlation, MaximumLikelihood},
    RunData, RunFit,
};
use conclude::Outcome;
use fit::{Evaluation, Fitted, Problem};
use search::Search;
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
    /// A run where the model has no converged periodic steady state (or no finite misfit).
    #[error("run {run}: the model has no converged periodic steady state with a finite misfit")]
    NoSteadyState {
        /// Run file.
        run: String,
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

/// The diagnosis of a dataset in memory (no file written).
pub fn diagnose_dataset(ds: &Dataset, model: &PairModel, opts: &DiagnoseOptions) -> Result<Diagnosis, DiagnoseError> {
    diagnose_dataset_with(ds, model, opts, &())
}

/// [`diagnose_dataset`] reporting progress (one unit per model fit) to `progress`: the
/// baseline and calibration, the effect search with the friction law and relief model
/// chosen by BIC, the intervals and the goodness of fit (the workflow above).
pub fn diagnose_dataset_with(
    ds: &Dataset,
    model: &PairModel,
    opts: &DiagnoseOptions,
    progress: &dyn Progress,
) -> Result<Diagnosis, DiagnoseError> {
    let started = std::time::Instant::now();
    search::check_options(opts)?;
    let mut evidence = Vec::new();
    let (kinds, revolution) = search::testable_candidates(ds, model, opts, &mut evidence);
    let refinements = kinds.iter().filter(|k| k.refines().is_some_and(|r| kinds.iter().any(|c| c.name() == r))).count();
    progress.start((4 + opts.max_effects * (kinds.len() - refinements) + refinements) as u64);
    let order = opts.relief_order.as_deref().map(|p| crate::model::load_ordered_relief(p, model.pair())).transpose()?;
    let nominal = order::nominal(order.as_ref(), opts.friction.as_ref())?;
    let job = Job { model, opts, progress, nominal, memo: memo::Memo::default() };
    let mut runs = load::prepare_runs(ds, model, revolution)?;
    let start = job.baseline(&runs)?;
    progress.advance();
    gof::set_noise_from_residual(&mut runs, &start.calibrated_eval);
    let calibration = CalibrationReport::new(&start.cal.variant.calibration, opts.calibrate);
    evidence.insert(0, calibration.text.clone());
    let found = job.search(&runs, &start, kinds, evidence)?;
    // with named effects, the noise of the intervals and of the test is re-estimated on
    // their residual (an unmodelled sharp effect inflates the estimate on the calibrated one)
    if let Some(e) = &found.named_eval {
        gof::set_noise_from_residual(&mut runs, e);
    }
    let mut end = job.conclude(&runs, found, start.entry_hints.clone())?;
    if let Some(o) = &order {
        let problem = job.problem(&runs, start.entry_hints.clone(), MaximumLikelihood);
        // the relief parameters the search counted: those of a named relief (the ordered
        // relief of the nominal model never entered k_used), replaced by the order's fit
        let named_relief = end.st.named.iter().find(|n| n.effect.slot() == "tip_relief").map_or(0, |n| n.parameters.len());
        let k_base = end.st.k_used.saturating_sub(named_relief);
        end.relief_order = order::compare(&problem, &end.st.current.variant, o, opts.calibrate, k_base, opts.max_iters);
        if end.relief_order.is_none() {
            end.st.evidence.push(
                "the as-built relief could not be compared with the order: its fit has no interval (not identifiable from these data)"
                    .into(),
            );
        }
    }
    progress.finish();
    Ok(job.diagnosis(ds, runs, start, end, started.elapsed().as_secs_f64()))
}

/// One diagnosis: the pair model, the options and the progress.
struct Job<'a> {
    model: &'a PairModel,
    opts: &'a DiagnoseOptions,
    progress: &'a dyn Progress,
    /// The nominal model: no effect, or the ordered relief and the known friction.
    nominal: ModelVariant,
    /// The simulations of this diagnosis ([`memo`]).
    memo: memo::Memo,
}

/// The nominal model's evaluation, the calibrated model and its evaluation, and the
/// entry cycle of the instrumented tooth per run (from the baseline).
struct Start {
    baseline: Evaluation,
    cal: Fitted,
    calibrated_eval: Evaluation,
    entry_hints: Vec<Option<i64>>,
}

/// After the search: the state, every candidate tried, the friction law and relief
/// chosen, and the evaluation of the named effects at the maximum-likelihood phase.
struct Found {
    st: Outcome,
    candidates: Vec<CandidateResult>,
    friction_law: Option<law::FrictionLawReport>,
    relief: Option<relief::ReliefReport>,
    named_eval: Option<Evaluation>,
    naming: Vec<naming::NamingEvidence>,
    dropped: Vec<(String, f64)>,
}

/// The final model and its goodness of fit.
struct End {
    st: Outcome,
    candidates: Vec<CandidateResult>,
    friction_law: Option<law::FrictionLawReport>,
    relief: Option<relief::ReliefReport>,
    intervals: serde_json::Map<String, serde_json::Value>,
    final_eval: Evaluation,
    unexplained: gof::Unexplained,
    naming: Vec<naming::NamingEvidence>,
    adequacy: adequacy::Adequacy,
    relief_order: Option<order::OrderReport>,
}

impl<'a> Job<'a> {
    fn problem<'r>(&'r self, runs: &'r [RunData], entry_hints: Vec<Option<i64>>, phase: compare::PhaseEstimate) -> Problem<'r>
    where
        'a: 'r,
    {
        Problem {
            model: self.model,
            runs,
            eps: self.opts.model_tolerance,
            steps_per_cycle: self.opts.steps_per_cycle,
            entry_hints,
            phase,
            memo: &self.memo,
        }
    }

    /// Steps 1–2: the nominal model and the calibrated one.
    fn baseline(&self, runs: &[RunData]) -> Result<Start, DiagnoseError> {
        let mut problem = self.problem(runs, vec![], Correlation);
        let nominal = self.nominal.clone();
        let baseline = problem.evaluate(&nominal, true)?;
        problem.entry_hints = baseline.fits.iter().map(|f| f.tooth_entry_cycle).collect();
        let cal = search::calibrated(&problem, &nominal, &baseline, self.opts)?;
        let calibrated_eval = problem.evaluate(&cal.variant, true)?;
        Ok(Start { baseline, cal, calibrated_eval, entry_hints: problem.entry_hints })
    }

    /// Steps 3–4: the effect search, the naming on relative evidence ([`naming`]), then
    /// the friction law and the relief model by BIC.
    fn search(&self, runs: &[RunData], start: &Start, kinds: Vec<CandidateRef>, evidence: Vec<String>) -> Result<Found, DiagnoseError> {
        let (opts, progress) = (self.opts, self.progress);
        let problem = self.problem(runs, start.entry_hints.clone(), Correlation);
        let k_cal = usize::from(opts.calibrate);
        let search = Search {
            problem: &problem,
            opts,
            kinds,
            current: start.cal.clone(),
            k_used: k_cal,
            named: Vec::new(),
            candidates: Vec::new(),
            evidence,
            progress,
        }
        .run();
        let Search { current, named, candidates, evidence, k_used, .. } = search;
        let mut st = Outcome { current, named, k_used, evidence };
        let mut friction_law = conclude::choose_friction_law(&problem, opts, &mut st, "friction law by BIC");
        let mut relief = conclude::choose_relief(&problem, opts, &mut st, &candidates);
        if friction_law.is_some() && relief.is_some() {
            // the laws were compared on the relief of the search; compared again on the
            // relief refitted with the chosen law (the two effects overlap)
            let again = "friction law by BIC, compared again on the refitted relief";
            friction_law = conclude::choose_friction_law(&problem, opts, &mut st, again).or(friction_law);
        }
        // named on relative evidence; when an effect fails, the friction law is chosen again
        // without it (it was compared beside the effect)
        let (naming, dropped) = conclude::name_on_evidence(&problem, opts, &mut st);
        if !dropped.is_empty() {
            relief = relief.filter(|_| st.named.iter().any(|n| n.effect.slot() == "tip_relief"));
            let again = "friction law by BIC, compared again without the effects not named";
            friction_law = conclude::choose_friction_law(&problem, opts, &mut st, again);
        }
        progress.advance();
        let ml = problem.with_phase(MaximumLikelihood);
        let named_eval = if st.named.is_empty() { None } else { Some(ml.evaluate(&st.current.variant, true)?) };
        Ok(Found { st, candidates, friction_law, relief, named_eval, naming, dropped })
    }

    /// Steps 5–6: the intervals, the relief's chart, the goodness of fit and the adequacy
    /// ([`adequacy`]).
    fn conclude(&self, runs: &[RunData], found: Found, entry_hints: Vec<Option<i64>>) -> Result<End, DiagnoseError> {
        let opts = self.opts;
        let Found { mut st, candidates, friction_law, mut relief, naming, dropped, .. } = found;
        let problem = self.problem(runs, entry_hints, MaximumLikelihood);
        let intervals = conclude::effect_intervals(&problem, opts, &mut st, self.progress);
        if let Some(rep) = relief.as_mut() {
            conclude::chart_relief(self.model, &st.named, rep);
        }
        let final_eval = problem.evaluate(&st.current.variant, true)?;
        let mut unexplained = gof::assess(runs, &final_eval, st.k_used, opts.explained_gap);
        let names: Vec<String> = st.named.iter().map(|n| n.name.clone()).collect();
        let adequacy = adequacy::assess(self.model, runs, &final_eval, unexplained.status, &names, opts.model_form_gap);
        unexplained.remains = adequacy.exit_unexplained;
        unexplained.partial_fits = dropped;
        Ok(End { st, candidates, friction_law, relief, intervals, final_eval, unexplained, naming, adequacy, relief_order: None })
    }

    /// Step 7's input: the summary and the evaluations the report draws.
    fn diagnosis(&self, ds: &Dataset, runs: Vec<RunData>, start: Start, end: End, elapsed_s: f64) -> Diagnosis {
        let Start { baseline, calibrated_eval, .. } = start;
        let End { st, candidates, friction_law, relief, intervals, final_eval, unexplained, naming, adequacy, relief_order } = end;
        let Outcome { current, named, mut evidence, .. } = st;
        evidence.push(unexplained.text.clone());
        evidence.push(adequacy.sentence.clone());
        evidence.extend(excitation::spacing_text(&current.variant, &final_eval.fits, &runs));
        let per_channel = report::channel_gaps(&runs, &baseline, &calibrated_eval, &final_eval, self.model);
        evidence.extend(report::evidence_lines(&runs, &baseline, &per_channel));
        let summary = DiagnosisSummary {
            calibration: CalibrationReport::new(&current.variant.calibration, self.opts.calibrate),
            adequacy,
            unexplained,
            naming,
            friction_law,
            relief,
            relief_order,
            intervals,
            dataset: ds.name.clone(),
            config: self.model.config.path.clone(),
            named_effects: named.iter().map(|n| n.name.clone()).collect(),
            parameters: conclude::parameter_map(&named),
            effects: named,
            gap_before: baseline.gap,
            gap_calibrated: calibrated_eval.gap,
            gap_after: final_eval.gap,
            per_channel,
            candidates,
            phases_cycles: baseline.fits.iter().map(|f: &RunFit| f.phase_cycles).collect(),
            evidence,
            options: self.opts.clone(),
            elapsed_s,
            files: vec![],
            warnings: ds.warnings.clone(),
            assumed: self.model.config.assumed(),
        };
        Diagnosis { summary, runs, baseline, final_eval, variant: current.variant }
    }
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
    diagnose_with_progress(dataset, config, out, force, opts, &())
}

/// [`diagnose_with`] reporting progress (one unit per model fit) to `progress`.
pub fn diagnose_with_progress(
    dataset: &Path,
    config: Option<&Path>,
    out: Option<&Path>,
    force: bool,
    opts: &DiagnoseOptions,
    progress: &dyn Progress,
) -> Result<DiagnosisSummary, DiagnoseError> {
    let (ds, model) = load_dataset(dataset, config)?;
    let model = match &opts.stiffness_table {
        Some(t) => PairModel::new(model.config.clone(), Some(t))?,
        None => model,
    };
    // every input is read: refuse a bad --out (an input, inside the measurement set, an
    // existing folder without force) before the fit, which takes seconds
    if let Some(o) = out {
        crate::report::check_output_dir(o, force)?;
    }
    let d = diagnose_dataset_with(&ds, &model, opts, progress)?;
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
