//! Friction sensitivity of the optimum (`gearopt friction-sensitivity`, issue 10 item 5):
//! the objective re-optimized from scratch for each μ_avg of a list.
//!
//! For each μ_k the objective file's friction law (or `--friction`: Model I, Coulomb,
//! seed eq. 10, or Model IV, smoothed Coulomb, eq. 13, the laws with a μ_avg) gets
//! μ_avg = μ_k, everything else unchanged, and [`optimize`] runs with the file's
//! optimizer settings: the same driver, grid, starts and tolerances as `gearopt optimize`,
//! so the row of a μ equals `gearopt optimize` with that μ in the objective file. The
//! result x*(μ) = (amount, length) of the optimum relief is reported against μ, with J at
//! the optimum and the duty-cycle means of the p-p pinion bearing forces along and off
//! the LOA.
//!
//! The μ runs go in parallel (rayon); every run is deterministic (module docs of
//! [`crate::optimize`]) and the rows are collected in the order of the list. A μ whose
//! optimum is infeasible, failed or whose local stage did not reach its tolerance
//! ([`OptimizeResult::converged`]) is a row with that status, never `ok`.

use super::region::REGION_TOLERANCES;
use super::{global_evaluations, near_optimal, optimize, OptimizeError, OptimizeResult};
use crate::config::FrictionDefaults;
use crate::dynamics::friction::FrictionKind;
use crate::geometry::relief::{ReliefDesign, ToothRelief};
use crate::model::PairModel;
use crate::objective::{Evaluation, Evaluator, Metric, ObjectiveSpec, Reference, Status};
use crate::report::{save_figure_default, write_atomic, Figure, Grid, LinePlot, Page, ReportError, Series, StagedDir};
use crate::study::Progress;
use crate::units::DisplayUnits;
use rayon::prelude::*;
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Most μ values of one study.
pub const MAX_MU_VALUES: usize = 50;

/// Allowed μ_avg (inclusive): the friction law's own range, [`FrictionKind::MU_RANGE`].
pub const MU_RANGE: (f64, f64) = FrictionKind::MU_RANGE;

/// A friction-sensitivity job: the inputs, the μ list and where the report goes.
#[derive(Debug, Clone)]
pub struct SensitivityJob {
    /// Gear-pair config file.
    pub config: PathBuf,
    /// Optional single-pair stiffness table overriding the config's.
    pub stiffness_table: Option<PathBuf>,
    /// Objective file.
    pub objective: PathBuf,
    /// μ_avg values, in report order ([`validate_mu_list`]).
    pub mu: Vec<f64>,
    /// Friction law whose μ_avg is varied (`coulomb` or `smooth`); none = the objective's
    /// `[friction]` model, else the config's.
    pub friction: Option<FrictionKind>,
    /// Report folder; none = no report.
    pub out: Option<PathBuf>,
    /// Replace an existing report folder.
    pub force: bool,
}

/// The optimum at one μ_avg. Lengths and amounts in m, forces in N (serialized keys carry
/// the unit suffix).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityRow {
    /// μ_avg of the run (dimensionless).
    pub mu: f64,
    /// Pinion relief amount at the tip (m); with `coupling = "together"` also the gear's.
    pub relief_amount_m: f64,
    /// Pinion relief roll length along the LOA from the tip (m).
    pub relief_length_m: f64,
    /// Gear relief amount (m).
    pub gear_relief_amount_m: f64,
    /// Gear relief roll length (m).
    pub gear_relief_length_m: f64,
    /// Objective J at the optimum (NaN if not evaluable).
    pub objective: f64,
    /// Worst J over the tolerance band (= J without a `[robust]` band).
    pub worst_objective: f64,
    /// Duty-cycle mean of the p-p pinion bearing force along the LOA at the optimum (N).
    #[serde(rename = "bearing_loa_pp_mean_N")]
    pub bearing_loa_pp_mean_n: f64,
    /// Duty-cycle mean of the p-p pinion bearing force off the LOA at the optimum (N).
    #[serde(rename = "bearing_oloa_pp_mean_N")]
    pub bearing_oloa_pp_mean_n: f64,
    /// The same for the perfect involute at this μ (N).
    #[serde(rename = "involute_bearing_loa_pp_mean_N")]
    pub involute_bearing_loa_pp_mean_n: f64,
    /// The same for the perfect involute at this μ (N).
    #[serde(rename = "involute_bearing_oloa_pp_mean_N")]
    pub involute_bearing_oloa_pp_mean_n: f64,
    /// Design bounds the optimum sits on (`amount-upper`, `length-lower`, … joined by `+`),
    /// `none` for an interior optimum.
    pub at_bound: String,
    /// Envelope of the designs within 1 % of J*: amount (m) smallest, largest (NaN when the
    /// region is not mapped, [`crate::optimize::region`]).
    pub region_1pct_amount_m: (f64, f64),
    /// The same: roll length (m).
    pub region_1pct_length_m: (f64, f64),
    /// Envelope of the designs within 5 % of J*: amount (m).
    pub region_5pct_amount_m: (f64, f64),
    /// The same: roll length (m).
    pub region_5pct_length_m: (f64, f64),
    /// The recommended design (the 1 % region's pick, else the optimum): amount (m).
    pub recommended_amount_m: f64,
    /// Its roll length (m).
    pub recommended_length_m: f64,
    /// J of the recommended design.
    pub recommended_objective: f64,
    /// Duty-cycle mean p-p LOA + OLOA pinion bearing force of the recommended design (N).
    #[serde(rename = "recommended_bearing_total_pp_mean_N")]
    pub recommended_bearing_total_pp_mean_n: f64,
    /// What the recommended relief is worth: 100 (1 − its total force / the involute's) (%).
    pub relief_worth_percent: f64,
    /// Designs evaluated by the optimizer.
    pub evaluations: usize,
    /// The optimum satisfies every constraint.
    pub feasible: bool,
    /// The local stage reached its tolerance ([`OptimizeResult::converged`]).
    pub converged: bool,
    /// `ok`, `not-converged`, `infeasible: …` or `failed: …`.
    pub status: String,
}

/// Results object of `gearopt friction-sensitivity`: `sensitivity.json` and `--json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sensitivity {
    /// Objective name.
    pub objective_name: String,
    /// Objective file.
    pub objective_file: PathBuf,
    /// Pair (config) name.
    pub config_name: String,
    /// Config file.
    pub config_file: PathBuf,
    /// The config's units, in which the text and figure show their numbers (`us`: µin and in
    /// with SI after, lb; `si`: µm, mm, N). The numbers of this file stay SI.
    pub display_units: DisplayUnits,
    /// Friction law whose μ_avg was varied.
    pub friction_model: String,
    /// φ of model IV (1/m), used only by `smooth`.
    pub phi_per_m: f64,
    /// Duty-cycle torques (N·m).
    #[serde(rename = "load_torques_Nm")]
    pub load_torques_nm: Vec<f64>,
    /// Duty-cycle speeds (rad/s).
    pub speeds_rad_s: Vec<f64>,
    /// Design bounds: amount (m), lower and upper.
    pub amount_bounds_m: (f64, f64),
    /// Design bounds: roll length (m), lower and upper.
    pub length_bounds_m: (f64, f64),
    /// The reference of the force terms, in words (the same for every μ).
    pub reference: String,
    /// One row per μ, in the order of the list.
    pub rows: Vec<SensitivityRow>,
    /// Physical quantities the config leaves out and gearopt derived from the pair's own
    /// geometry ([`crate::config::Config::assumed`]).
    pub assumed: Vec<String>,
}

fn arg_error(message: String) -> OptimizeError {
    OptimizeError::Argument { flag: "--mu", message }
}

/// Checks a μ list: 1…[`MAX_MU_VALUES`] values, each finite within [`MU_RANGE`], no
/// duplicates. The error names `--mu` and the allowed range.
pub fn validate_mu_list(mu: &[f64]) -> Result<(), OptimizeError> {
    let (lo, hi) = MU_RANGE;
    if mu.is_empty() || mu.len() > MAX_MU_VALUES {
        return Err(arg_error(format!("give 1…{MAX_MU_VALUES} comma-separated values of μ_avg, got {}", mu.len())));
    }
    for (i, &m) in mu.iter().enumerate() {
        if FrictionKind::check_mu(m).is_err() {
            return Err(arg_error(format!("value {} ({m}) must be finite and within {lo}…{hi}", i + 1)));
        }
        if let Some(j) = mu[..i].iter().position(|&p| p == m) {
            return Err(arg_error(format!("value {} ({m}) repeats value {}; give each μ_avg once", i + 1, j + 1)));
        }
    }
    Ok(())
}

/// The friction law of the study and its φ: `--friction`, else the objective's, else the
/// config's; it must have a μ_avg (Model I or IV).
fn friction_of(job: &SensitivityJob, spec: &ObjectiveSpec, model: &PairModel) -> Result<FrictionDefaults, OptimizeError> {
    // μ_avg is varied, so only the law (and φ) must come from somewhere: --friction, the
    // objective's [friction] or the config's
    let given = spec.friction.clone().or_else(|| model.config.friction.clone());
    let base = match (given, job.friction) {
        (Some(b), _) => b,
        (None, Some(kind)) => FrictionDefaults { model: kind, mu: 0.0, phi_per_m: model.config.phi_per_m() },
        (None, None) => return Err(model.config.missing("friction.model", "a friction law", "--friction").into()),
    };
    let kind = job.friction.unwrap_or(base.model);
    if !kind.uses_mu() {
        let flag = if job.friction.is_some() { "--friction" } else { "--friction (from the objective or config)" };
        return Err(OptimizeError::Argument {
            flag,
            message: format!("the study varies μ_avg, which `{kind}` does not have; allowed: coulomb, smooth"),
        });
    }
    Ok(FrictionDefaults { model: kind, ..base })
}

/// Run the study (module docs) and, with `out`, write its folder atomically. Inputs are
/// checked before any optimization; an existing `out` without `force` is an error first.
/// `progress` counts evaluations over all runs.
pub fn run_sensitivity(job: &SensitivityJob, progress: &dyn Progress) -> Result<Sensitivity, OptimizeError> {
    validate_mu_list(&job.mu)?;
    let model = PairModel::load(&job.config, job.stiffness_table.as_deref())?;
    let spec = ObjectiveSpec::load(&job.objective)?;
    let friction = friction_of(job, &spec, &model)?;
    let staged = job.out.as_deref().map(|o| StagedDir::create(o, job.force)).transpose()?;
    let specs: Vec<ObjectiveSpec> =
        job.mu.iter().map(|&mu| ObjectiveSpec { friction: Some(FrictionDefaults { mu, ..friction.clone() }), ..spec.clone() }).collect();
    // one reference for every μ: per-point involute references are the involute's at the
    // study law with the objective's own μ_avg (design-load references do not depend on μ)
    let base = Evaluator::new(&model, &ObjectiveSpec { friction: Some(friction.clone()), ..spec.clone() }, true)?;
    let evs = specs
        .par_iter()
        .map(|s| Evaluator::new(&model, s, true).and_then(|e| e.with_references_of(&base)))
        .collect::<Result<Vec<_>, _>>()?;
    progress.start(evs.iter().map(global_evaluations).sum::<usize>() as u64);
    let rows: Vec<SensitivityRow> = evs
        .par_iter()
        .zip(&job.mu)
        .map(|(ev, &mu)| {
            let mut r = optimize(ev, progress);
            near_optimal(ev, &mut r, progress);
            row(ev, mu, &r)
        })
        .collect();
    progress.finish();
    let (speeds, _) = spec.speeds(&model.config)?;
    let study = Sensitivity {
        objective_name: spec.name.clone(),
        objective_file: job.objective.clone(),
        config_name: model.config.name.clone(),
        config_file: job.config.clone(),
        display_units: model.config.units,
        friction_model: friction.model.name().to_string(),
        phi_per_m: friction.phi_per_m,
        load_torques_nm: evs.first().map_or_else(|| spec.torques_nm.clone(), |e| e.spec.torques_nm.clone()),
        speeds_rad_s: speeds,
        amount_bounds_m: spec.bounds.amount_m,
        length_bounds_m: spec.bounds.length_m,
        reference: reference_text(&spec, &base, friction.mu, model.config.units),
        rows,
        assumed: model.config.assumed(),
    };
    if let Some(st) = staged {
        study.write(st.path())?;
        st.commit()?;
    }
    Ok(study)
}

/// The force terms' reference in words: `W_d = 1487.6 N (design-load)` or the involute at the file's μ.
fn reference_text(spec: &ObjectiveSpec, base: &Evaluator, mu: f64, u: DisplayUnits) -> String {
    let force = [Metric::LoaPp, Metric::OloaPp, Metric::LoaH1, Metric::OloaH1];
    let refs: Vec<Reference> = spec.terms.iter().filter(|t| force.contains(&t.metric)).map(|t| t.reference).collect();
    let mut parts: Vec<String> = Vec::new();
    if refs.contains(&Reference::DesignLoad) {
        parts
            .push(format!("the mean normal load at the design load W_d = {} (`design-load`)", u.force_text(base.design_load_force_n(), 1)));
    }
    if refs.contains(&Reference::Involute) {
        parts.push(format!("the perfect involute at each operating point with μ_avg = {mu} (`involute`)"));
    }
    if refs.contains(&Reference::MeanLoad) {
        parts.push("the mean normal load W = T/r_bp at each operating point (`mean-load`)".into());
    }
    if parts.is_empty() {
        "none (no force term)".into()
    } else {
        parts.join(" and ")
    }
}

fn tooth(t: Option<ToothRelief>) -> (f64, f64) {
    t.map_or((0.0, 0.0), |t| (t.amount_m, t.length_m))
}

/// The bounds design `d` sits on (relative tolerance 10⁻⁹ of each range).
fn bounds_hit(ev: &Evaluator, d: &ReliefDesign) -> String {
    let b = ev.spec.bounds;
    let mut hit: Vec<&str> = Vec::new();
    let mut check = |v: f64, (lo, hi): (f64, f64), names: [&'static str; 2]| {
        let tol = 1e-9 * (hi - lo);
        for (edge, name) in [lo, hi].into_iter().zip(names) {
            if (v - edge).abs() <= tol && !hit.contains(&name) {
                hit.push(name);
            }
        }
    };
    for t in [d.pinion, d.gear].into_iter().flatten() {
        check(t.amount_m, b.amount_m, ["amount-lower", "amount-upper"]);
        check(t.length_m, b.length_m, ["length-lower", "length-upper"]);
    }
    if hit.is_empty() {
        "none".into()
    } else {
        hit.join("+")
    }
}

fn row(ev: &Evaluator, mu: f64, result: &OptimizeResult) -> SensitivityRow {
    let opt: &Evaluation = &result.best().eval;
    let involute = ev.evaluate(&ReliefDesign::none());
    let nan2 = (f64::NAN, f64::NAN);
    let region = |tol: f64| result.region.as_ref().and_then(|r| r.region(tol)).map_or((nan2, nan2), |g| (g.amount_m, g.length_m));
    let ((a1, l1), (a5, l5)) = (region(REGION_TOLERANCES[0]), region(REGION_TOLERANCES[1]));
    let rec = result.region.as_ref().map_or(result.best(), |r| &result.records[r.pick.record]);
    let total = |e: &Evaluation| e.term(Metric::LoaPp).mean_si + e.term(Metric::OloaPp).mean_si;
    let (rec_total, inv_total) = (total(&rec.eval), total(&involute));
    let (a, l) = tooth(opt.design.pinion);
    let (ag, lg) = tooth(opt.design.gear);
    let status = match &opt.status {
        Status::Ok if !result.converged => "not-converged".to_string(),
        s => s.text(),
    };
    SensitivityRow {
        mu,
        relief_amount_m: a,
        relief_length_m: l,
        gear_relief_amount_m: ag,
        gear_relief_length_m: lg,
        objective: opt.objective,
        worst_objective: opt.worst_objective,
        bearing_loa_pp_mean_n: opt.term(Metric::LoaPp).mean_si,
        bearing_oloa_pp_mean_n: opt.term(Metric::OloaPp).mean_si,
        involute_bearing_loa_pp_mean_n: involute.term(Metric::LoaPp).mean_si,
        involute_bearing_oloa_pp_mean_n: involute.term(Metric::OloaPp).mean_si,
        at_bound: bounds_hit(ev, &opt.design),
        region_1pct_amount_m: a1,
        region_1pct_length_m: l1,
        region_5pct_amount_m: a5,
        region_5pct_length_m: l5,
        recommended_amount_m: rec.x[0],
        recommended_length_m: rec.x.get(1).copied().unwrap_or(f64::NAN),
        recommended_objective: rec.eval.objective,
        recommended_bearing_total_pp_mean_n: rec_total,
        relief_worth_percent: 100.0 * (1.0 - rec_total / inv_total),
        evaluations: result.records.len(),
        feasible: opt.status == Status::Ok,
        converged: result.converged,
        status,
    }
}

/// A CSV number: 10 significant digits, empty when not finite (`sensitivity.csv`, `band.csv`).
pub(super) fn num(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.9e}")
    } else {
        String::new()
    }
}

impl SensitivityRow {
    /// The row is a usable optimum (feasible and converged).
    pub fn ok(&self) -> bool {
        self.status == "ok"
    }
}

impl Sensitivity {
    /// Column names of `sensitivity.csv` (SI, unit suffixes; non-finite values are empty).
    pub const CSV_HEADER: [&'static str; 30] = [
        "mu",
        "relief_amount_m",
        "relief_length_m",
        "gear_relief_amount_m",
        "gear_relief_length_m",
        "objective",
        "worst_objective",
        "bearing_loa_pp_mean_N",
        "bearing_oloa_pp_mean_N",
        "involute_bearing_loa_pp_mean_N",
        "involute_bearing_oloa_pp_mean_N",
        "region_1pct_amount_min_m",
        "region_1pct_amount_max_m",
        "region_1pct_length_min_m",
        "region_1pct_length_max_m",
        "region_5pct_amount_min_m",
        "region_5pct_amount_max_m",
        "region_5pct_length_min_m",
        "region_5pct_length_max_m",
        "recommended_amount_m",
        "recommended_length_m",
        "recommended_objective",
        "recommended_bearing_total_pp_mean_N",
        "relief_worth_percent",
        "at_bound",
        "evaluations",
        "feasible",
        "converged",
        "status",
        "friction_model",
    ];

    /// `sensitivity.csv`: one row per μ, in list order.
    pub fn to_csv(&self) -> Result<Vec<u8>, csv::Error> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(Self::CSV_HEADER)?;
        for r in &self.rows {
            let mut rec: Vec<String> = [
                r.mu,
                r.relief_amount_m,
                r.relief_length_m,
                r.gear_relief_amount_m,
                r.gear_relief_length_m,
                r.objective,
                r.worst_objective,
                r.bearing_loa_pp_mean_n,
                r.bearing_oloa_pp_mean_n,
                r.involute_bearing_loa_pp_mean_n,
                r.involute_bearing_oloa_pp_mean_n,
                r.region_1pct_amount_m.0,
                r.region_1pct_amount_m.1,
                r.region_1pct_length_m.0,
                r.region_1pct_length_m.1,
                r.region_5pct_amount_m.0,
                r.region_5pct_amount_m.1,
                r.region_5pct_length_m.0,
                r.region_5pct_length_m.1,
                r.recommended_amount_m,
                r.recommended_length_m,
                r.recommended_objective,
                r.recommended_bearing_total_pp_mean_n,
                r.relief_worth_percent,
            ]
            .into_iter()
            .map(num)
            .collect();
            rec.extend([r.at_bound.clone(), r.evaluations.to_string(), r.feasible.to_string(), r.converged.to_string()]);
            rec.extend([r.status.clone(), self.friction_model.clone()]);
            w.write_record(&rec)?;
        }
        w.into_inner().map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))
    }

    /// `sensitivity.json` (pretty, non-finite numbers as `null`).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// The figure `optimum_vs_mu`: relief amount (µm or µin) and roll length (mm or in, the
    /// config's units) of the optimum
    /// against μ, the design bounds dashed; rows that are not `ok` drawn apart.
    pub fn figure(&self) -> Figure {
        let split = |f: &dyn Fn(&SensitivityRow) -> f64| {
            let (good, bad): (Vec<&SensitivityRow>, Vec<&SensitivityRow>) = self.rows.iter().partition(|r| r.ok());
            let xy = |rs: &[&SensitivityRow]| (rs.iter().map(|r| r.mu).collect::<Vec<_>>(), rs.iter().map(|r| f(r)).collect::<Vec<_>>());
            (xy(&good), xy(&bad))
        };
        type Get<'a> = &'a dyn Fn(&SensitivityRow) -> f64;
        let panel = |title: &str, y_label: &str, f: Get, band: [Get; 2], rec: Get, (lo, hi): (f64, f64)| {
            let ((gx, gy), (bx, by)) = split(f);
            let mut p =
                LinePlot::new(title, "μ_avg (–)", y_label).with_series(Series::line("optimum", gx, gy).with_markers().with_color(0));
            let ((rx, ry), _) = split(rec);
            p = p.with_series(Series::line("recommended", rx, ry).with_markers().with_color(2));
            for (edge, label) in band.iter().zip(["1 % region", ""]) {
                let ((ex, ey), _) = split(*edge);
                p = p.with_series(Series::line(label, ex, ey).dashed().with_color(1));
            }
            if !bx.is_empty() {
                p = p.with_series(Series::scatter("not ok (see status)", bx, by).with_color(3));
            }
            let (x0, x1) = self.rows.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| (a.min(r.mu), b.max(r.mu)));
            for (edge, label) in [(hi, "design bounds"), (lo, "")] {
                p = p.with_series(Series::line(label, vec![x0, x1], vec![edge, edge]).dashed().with_color(7));
            }
            let pad = 0.05 * (hi - lo);
            p.with_y_range(lo - pad, hi + pad)
        };
        let (a, l, u) = (self.amount_bounds_m, self.length_bounds_m, self.display_units);
        Figure::Grid(
            Grid::new(format!("Optimum relief against friction: {} on {}", self.objective_name, self.config_name), 2)
                .with_panel(panel(
                    "relief amount",
                    &format!("amount at the tip ({})", u.length_unit()),
                    &|r| u.length(r.relief_amount_m),
                    [&|r| u.length(r.region_1pct_amount_m.0), &|r| u.length(r.region_1pct_amount_m.1)],
                    &|r| u.length(r.recommended_amount_m),
                    (u.length(a.0), u.length(a.1)),
                ))
                .with_panel(panel(
                    "relief length",
                    &format!("roll length from the tip ({})", u.big_unit()),
                    &|r| u.big(r.relief_length_m),
                    [&|r| u.big(r.region_1pct_length_m.0), &|r| u.big(r.region_1pct_length_m.1)],
                    &|r| u.big(r.recommended_length_m),
                    (u.big(l.0), u.big(l.1)),
                )),
        )
    }

    /// Write `sensitivity.csv`, `sensitivity.json`, `optimum_vs_mu.svg/png` and
    /// `index.md`/`index.html` into `dir` (a staged folder).
    pub fn write(&self, dir: &Path) -> Result<(), ReportError> {
        let csv = self.to_csv().map_err(|e| ReportError::Render { path: dir.join("sensitivity.csv"), message: e.to_string() })?;
        write_atomic(&dir.join("sensitivity.csv"), &csv)?;
        write_atomic(&dir.join("sensitivity.json"), self.to_json().as_bytes())?;
        save_figure_default(&self.figure(), &dir.join("optimum_vs_mu"))?;
        self.page().save(dir)?;
        Ok(())
    }
}

fn fixed(v: f64, digits: usize) -> String {
    if v.is_finite() {
        format!("{v:.digits$}")
    } else {
        "–".into()
    }
}

/// `v` with one decimal, "–" if not finite (shared with the support band).
pub(super) fn f1(v: f64) -> String {
    fixed(v, 1)
}

fn f5(v: f64) -> String {
    fixed(v, 5)
}

/// A region's envelope: `amount 2.08–6.25 µm × length 5.92–7.00 mm` (– when not mapped),
/// in the config's units.
fn range_text(a: (f64, f64), l: (f64, f64), u: DisplayUnits) -> String {
    if !(a.0.is_finite() && l.0.is_finite()) {
        return "not mapped".into();
    }
    format!("amount {} × length {}", u.small_range_text(a.0, Some(a.1), 2), u.mm_range_text(l.0, Some(l.1), 3))
}

impl Sensitivity {
    /// One line per μ (the CLI's output): μ, the optimum (in the config's units), J, bound, the 1 % region,
    /// the recommended design and what it is worth, status.
    pub fn text(&self) -> String {
        let mut s = format!(
            "{} on {} ({} friction, force reference {}), optimum relief against μ_avg:\n",
            self.objective_name, self.config_name, self.friction_model, self.reference
        );
        let u = self.display_units;
        for r in &self.rows {
            s.push_str(&format!(
                "  μ = {:.3}: optimum {}, J = {}, bound {}; within 1 %: {}; recommended {}, relief worth {} % of the bearing force; {}\n",
                r.mu,
                u.relief_text(r.relief_amount_m, r.relief_length_m, (2, 3)),
                f5(r.objective),
                r.at_bound,
                range_text(r.region_1pct_amount_m, r.region_1pct_length_m, u),
                u.relief_text(r.recommended_amount_m, r.recommended_length_m, (2, 3)),
                f1(r.relief_worth_percent),
                r.status
            ));
        }
        for a in &self.assumed {
            s.push_str(&format!("  assumed: {a}\n"));
        }
        s
    }

    /// The answer in one sentence: where friction moves the best relief and what relief is worth.
    fn answer(&self, ok: &[&SensitivityRow]) -> Option<String> {
        let (first, last) = (ok.first()?, ok.last()?);
        let overlap = |a: (f64, f64), b: (f64, f64)| a.0 <= b.1 && b.0 <= a.1;
        let joint = overlap(first.region_1pct_amount_m, last.region_1pct_amount_m)
            && overlap(first.region_1pct_length_m, last.region_1pct_length_m);
        let worth: Vec<String> = ok.iter().map(|r| format!("{} % at μ_avg = {}", f1(r.relief_worth_percent), r.mu)).collect();
        let u = self.display_units;
        Some(format!(
            "Friction moves the best relief from {} at μ_avg = {} to {} at μ_avg = {} (recommended designs {} and {}). Within 1 % of J* lie {} at μ_avg = {} and {} at μ_avg = {}: the two envelopes {}. The recommended relief is worth {} of the duty-cycle mean p-p LOA + OLOA pinion bearing force against the perfect involute at the same μ.",
            u.relief_text(first.relief_amount_m, first.relief_length_m, (2, 3)), first.mu,
            u.relief_text(last.relief_amount_m, last.relief_length_m, (2, 3)), last.mu,
            u.relief_text(first.recommended_amount_m, first.recommended_length_m, (2, 3)),
            u.relief_text(last.recommended_amount_m, last.recommended_length_m, (2, 3)),
            range_text(first.region_1pct_amount_m, first.region_1pct_length_m, u), first.mu,
            range_text(last.region_1pct_amount_m, last.region_1pct_length_m, u), last.mu,
            if joint { "overlap (the change is within the flatness of the objective)" } else { "do not overlap (friction moves the optimum beyond the flatness of the objective)" },
            worth.join(", ")
        ))
    }

    /// What the study shows, in plain words, from the numbers.
    fn findings(&self) -> Vec<String> {
        let ok: Vec<&SensitivityRow> = self.rows.iter().filter(|r| r.ok()).collect();
        let mut out = vec![format!(
            "For each friction coefficient μ_avg of the list, the objective `{}` ({}) is optimized from scratch on the pair `{}` ({}), with the {} friction law and the objective file's optimizer settings (the same run as `gearopt optimize` with that μ in the objective file), and its 1 % and 5 % near-optimal regions are mapped. Force terms are divided by {}, the same for every μ, so J is comparable between the rows.",
            self.objective_name,
            self.objective_file.display(),
            self.config_name,
            self.config_file.display(),
            self.friction_model,
            self.reference
        )];
        out.extend(self.answer(&ok));
        let at_bound: Vec<String> =
            self.rows.iter().filter(|r| r.at_bound != "none").map(|r| format!("μ_avg = {} ({})", r.mu, r.at_bound)).collect();
        if !at_bound.is_empty() {
            out.push(format!(
                "At {} the optimum sits on a design bound: the objective still falls towards the bound, so that number is the bound, not an interior optimum.",
                at_bound.join(", ")
            ));
        }
        let bad: Vec<String> = self.rows.iter().filter(|r| !r.ok()).map(|r| format!("μ_avg = {}: {}", r.mu, r.status)).collect();
        if !bad.is_empty() {
            out.push(format!("Not usable as an optimum: {}.", bad.join("; ")));
        }
        out
    }

    fn page(&self) -> Page {
        let u = self.display_units;
        let (a, l, n) = (u.length_unit(), u.big_unit(), u.force_unit());
        let headers = [
            "μ_avg".to_string(),
            format!("optimum amount ({a})"),
            format!("optimum length ({l})"),
            "J*".into(),
            "at bound".into(),
            format!("1 % region: amount ({a})"),
            format!("1 % region: length ({l})"),
            format!("5 % region: amount ({a})"),
            format!("5 % region: length ({l})"),
            format!("recommended ({a} / {l})"),
            format!("mean p-p LOA ({n})"),
            format!("mean p-p OLOA ({n})"),
            format!("involute mean p-p LOA + OLOA ({n})"),
            format!("recommended mean p-p LOA + OLOA ({n})"),
            "relief worth (%)".into(),
            "evaluations".into(),
            "status".into(),
        ];
        let (am, mm, nf) = (|m: f64| u.small_cell(m, 2), |m: f64| u.mm_cell(m, 3), |x: f64| u.force_cell(x, 1));
        let span = |(a, b): (f64, f64), c: &dyn Fn(f64) -> String| format!("{} … {}", c(a), c(b));
        let rows = self
            .rows
            .iter()
            .map(|r| {
                vec![
                    format!("{}", r.mu),
                    am(r.relief_amount_m),
                    mm(r.relief_length_m),
                    f5(r.objective),
                    r.at_bound.clone(),
                    span(r.region_1pct_amount_m, &am),
                    span(r.region_1pct_length_m, &mm),
                    span(r.region_5pct_amount_m, &am),
                    span(r.region_5pct_length_m, &mm),
                    format!("{} / {}", am(r.recommended_amount_m), mm(r.recommended_length_m)),
                    nf(r.bearing_loa_pp_mean_n),
                    nf(r.bearing_oloa_pp_mean_n),
                    nf(r.involute_bearing_loa_pp_mean_n + r.involute_bearing_oloa_pp_mean_n),
                    nf(r.recommended_bearing_total_pp_mean_n),
                    f1(r.relief_worth_percent),
                    r.evaluations.to_string(),
                    r.status.clone(),
                ]
            })
            .collect();
        let mut page = Page::new(format!("Friction sensitivity of the optimum: {} on {}", self.objective_name, self.config_name))
            .heading(2, "What it shows");
        for p in self.findings() {
            page = page.paragraph(p);
        }
        page.heading(2, "Optimum against μ_avg")
            .table(headers.to_vec(), rows)
            .paragraph("Amounts at the tip and roll lengths along the line of action from the tip (both gears); means are duty-cycle weighted over the objective's torques and speeds; forces are the pinion bearing's. `at bound` names the design bounds the optimum sits on. The 1 % and 5 % regions are the envelopes of the designs with J ≤ 1.01 J* and ≤ 1.05 J* (a curved valley does not fill its envelope); the recommended design is the one of the 1 % region furthest from its boundary and from the design bounds, in manufacturing tolerances; `relief worth` is 100 (1 − its mean p-p LOA + OLOA force / the involute's). `status` is `ok`, `not-converged` (a Nelder–Mead start used up its restarts while still improving), `infeasible: …` or `failed: …`. Data: `sensitivity.csv`, `sensitivity.json` (SI).")
            .figure("optimum_vs_mu", "Optimum relief amount (left) and roll length (right) against μ_avg with the 1 % region's envelope and the recommended design; dashed: the design bounds of the objective file.")
            .assumed(&self.assumed)
    }
}
