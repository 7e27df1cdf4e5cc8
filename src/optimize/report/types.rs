//! The optimizer's results object: [`Summary`] and its rows, built from the evaluations.

use super::*;

/// One tooth's relief in the summary (SI, with the roll angle of the relief start).
#[derive(Debug, Clone, Serialize)]
pub struct ToothOut {
    /// Amount at the tip (m).
    pub amount_m: f64,
    /// Roll length along the LOA from the tip (m).
    pub length_m: f64,
    /// Roll angle of the relief start on this gear (deg).
    pub start_roll_angle_deg: f64,
    /// `linear` or `parabolic`.
    pub shape: String,
}

impl Summary {
    /// The text the CLI prints: feasibility first, then the objective, the optimum in the
    /// config's units (µm and mm, or µin and in with SI after), the recommendation (or why there is none) and the constraint checks.
    pub fn text(&self) -> String {
        let u = self.display_units;
        let tooth = |t: &Option<ToothOut>| t.as_ref().map_or("none".to_string(), |t| u.relief_text(t.amount_m, t.length_m, (2, 3)));
        let (p, g) = (tooth(&self.optimum.pinion), tooth(&self.optimum.gear));
        let design = if p == g { format!("{p} on both gears") } else { format!("pinion {p}, gear {g}") };
        let mut s = String::new();
        if !self.any_feasible {
            s.push_str(&format!(
                "NO FEASIBLE DESIGN: none of the {} evaluated designs satisfies the constraints; nothing is recommended.\n",
                self.evaluations
            ));
        }
        let feasible = if self.feasible { "" } else { " — INFEASIBLE: violates a constraint" };
        s.push_str(&format!(
            "objective {} after {} evaluations (optimum: {design}){feasible}\n",
            super::f(self.objective, 6),
            self.evaluations
        ));
        if !self.optimum_at_bound.is_empty() {
            s.push_str(&format!("the optimum sits on the design bound {}\n", self.optimum_at_bound.join(" and ")));
        }
        if let Some(r) = &self.near_optimal {
            for g in &r.regions {
                s.push_str(&format!("within {:.0} % of J*: {}\n", 100.0 * g.tolerance, super::text::region_range_text(g, u)));
            }
        }
        s.push_str(&self.recommendation);
        s.push('\n');
        for c in &self.constraints {
            s.push_str(&format!("  {}\n", c.line()));
        }
        for w in &self.warnings {
            s.push_str(&format!("warning: {w}\n"));
        }
        for a in &self.assumed {
            s.push_str(&format!("  assumed: {a}\n"));
        }
        s
    }
}

/// A relief design in the summary.
#[derive(Debug, Clone, Serialize)]
pub struct DesignOut {
    /// Name.
    pub name: String,
    /// Pinion relief (none for the perfect involute).
    pub pinion: Option<ToothOut>,
    /// Gear relief.
    pub gear: Option<ToothOut>,
    /// Lead crowning of both gears (m; only when the design sets it, the optimizer's
    /// `design.crowning` variable).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crowning_m: Option<f64>,
}

/// One row of the design comparison.
#[derive(Debug, Clone, Serialize)]
pub struct DesignRow {
    /// The design.
    pub design: DesignOut,
    /// Every computed metric normalised by its reference, duty-cycle mean (dimensionless);
    /// `face_load_factor` only with a sliced face ([`super::computed_metrics`]).
    pub terms: BTreeMap<String, f64>,
    /// Every computed metric, duty-cycle mean (SI: N, m, W).
    pub means_si: BTreeMap<String, f64>,
    /// p-p STE at the duty cycle's largest torque (m); old name of
    /// `ste_pp_at_largest_duty_torque_m`, kept for scripts.
    pub ste_pp_at_peak_m: f64,
    /// p-p STE at the duty cycle's largest torque (m).
    pub ste_pp_at_largest_duty_torque_m: f64,
    /// p-p STE at the config's design load `relief.peak_torque` (m).
    pub ste_pp_at_design_load_m: f64,
    /// Objective J.
    pub objective: f64,
    /// Worst J over the tolerance band (= J without a band).
    pub worst_objective: f64,
    /// Cost minimised (J or a penalty).
    pub cost: f64,
    /// `ok`, `infeasible: …` or `failed: …`.
    pub status: String,
    /// This row is the recommended design.
    pub recommended: bool,
}

/// A weighted term of the objective, as run.
#[derive(Debug, Clone, Serialize)]
pub struct TermOut {
    /// Weight.
    pub weight: f64,
    /// Reference it is divided by.
    pub reference: String,
    /// Value at the optimum (normalised, duty-cycle mean).
    pub value: f64,
}

/// The manufacturing recommendation in the summary.
#[derive(Debug, Clone, Serialize)]
pub struct ManufacturingOut {
    /// The design charted is the recommended one (false: no design is feasible, the
    /// least-violating one is charted and must not be made).
    pub recommended: bool,
    /// The profile chart: start-of-modification diameter and roll angle, tip amount,
    /// tolerance band and the rounded values, per relieved gear.
    pub chart: ProfileChart,
    /// Objective J of the rounded design (NaN if it cannot be evaluated).
    pub rounded_objective: f64,
    /// Status of the rounded design (`ok`, `infeasible: …`, `failed: …`).
    pub rounded_status: String,
}

/// Results object of `gearopt optimize`; `summary.json` and `--json`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Objective name.
    pub objective_name: String,
    /// Pair (config) name.
    pub config_name: String,
    /// The units of the config, in which the text and figures show their numbers (`us`:
    /// lb-in, lb, in, µin with SI after; `si`). The numbers of this file stay SI.
    pub display_units: DisplayUnits,
    /// The optimum design (amounts, lengths in m).
    pub optimum: DesignOut,
    /// Objective J at the optimum.
    pub objective: f64,
    /// Worst J over the tolerance band at the optimum.
    pub worst_objective: f64,
    /// Optimum satisfies every constraint.
    pub feasible: bool,
    /// Weighted terms at the optimum (normalised).
    pub terms: BTreeMap<String, TermOut>,
    /// Number of evaluations (designs, each over the whole duty cycle and band).
    pub evaluations: usize,
    /// Static + dynamic analyses per evaluation (operating points × band points).
    pub analyses_per_evaluation: usize,
    /// Nelder–Mead iterations (all local runs).
    pub local_iterations: usize,
    /// Comparison rows: none, short, medium, long, ste-only, optimum.
    pub designs: Vec<DesignRow>,
    /// Some evaluated design (of the optimizer or the comparison) satisfies every constraint.
    pub any_feasible: bool,
    /// Name of the recommended row; `null` when no evaluated design is feasible.
    pub recommended: Option<String>,
    /// Name of the least-violating comparison row when no design is feasible, else `null`.
    pub least_violating: Option<String>,
    /// Every constraint checked at the recommended (or least-violating) design, as it came out.
    pub constraints: Vec<ConstraintCheck>,
    /// Defaults used and inputs worth a second look (printed in the console and the report).
    pub warnings: Vec<String>,
    /// Defaults of the objective file the run used (`key = value (default)`).
    pub defaults: Vec<String>,
    /// Physical quantities the config leaves out and gearopt derived from the pair's own
    /// geometry (`key = value (how)`, [`crate::config::Config::assumed`]).
    pub assumed: Vec<String>,
    /// The config's design load `relief.peak_torque` (N·m): the classical designs' load and
    /// the base of percent loads.
    #[serde(rename = "design_load_Nm")]
    pub design_load_nm: f64,
    /// The duty cycle's largest torque (N·m), where `load = "largest"` constraints are checked.
    #[serde(rename = "largest_duty_torque_Nm")]
    pub largest_duty_torque_nm: f64,
    /// Each duty-cycle torque as a percent of the design load (as written, or computed).
    pub load_percent_of_design_load: Vec<f64>,
    /// Spread of J, of each term and each constraint over the tolerance band, for the
    /// recommended (else the least-violating) design; empty without `[robust]`.
    pub band_spread: Vec<BandSpread>,
    /// The manufacturing recommendation: profile chart of the recommended (else the
    /// least-violating) design, rounded to the objective's `[manufacturing]` resolution.
    pub manufacturing: ManufacturingOut,
    /// Why (written from the numbers).
    pub recommendation: String,
    /// How the terms are normalised.
    pub normalisation: String,
    /// Duty cycle: torques (N·m) and weights.
    #[serde(rename = "load_torques_Nm")]
    pub load_torques_nm: Vec<f64>,
    /// Duty-cycle torque weights (sum 1).
    pub load_weights: Vec<f64>,
    /// Speeds (rad/s).
    pub speeds_rad_s: Vec<f64>,
    /// Speeds (rpm), for reading.
    pub speeds_rpm: Vec<f64>,
    /// Friction model (name).
    pub friction_model: String,
    /// Best cost after each evaluation (convergence history).
    pub convergence: Vec<f64>,
    /// Face load distribution of the recommended (else the least-violating) design at the
    /// design load, pair at the pitch point; only with a sliced face (`static.face_slices` > 1).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub face_load: Option<FaceLoadOut>,
    /// Design bounds the optimum sits on (`amount-lower`, `amount-upper`, `length-lower`,
    /// `length-upper`; empty: interior). Of the first two design variables.
    pub optimum_at_bound: Vec<String>,
    /// The 1 % and 5 % near-optimal regions and the design picked from the 1 % region
    /// ([`crate::optimize::region`]); `null` when not mapped (more than two design
    /// variables, no feasible optimum).
    pub near_optimal: Option<crate::optimize::NearOptimal>,
}

/// The face load distribution of one design at the design load (`face-load.csv`, the
/// `face-load` figure of the optimize report).
#[derive(Debug, Clone, Serialize)]
pub struct FaceLoadOut {
    /// Design name.
    pub design: String,
    /// The distribution ([`crate::model::FaceLoad`]).
    #[serde(flatten)]
    pub load: crate::model::FaceLoad,
}

/// The face load of `design` at the config's design load `relief.peak_torque`, with the
/// config's misalignment (`None` with one face slice).
pub fn face_load_out(ev: &Evaluator, design: &ReliefDesign) -> Option<FaceLoadOut> {
    if ev.model.config.statics.face_slices < 2 {
        return None;
    }
    Some(FaceLoadOut { design: design.name.clone(), load: ev.model.face_load(design, ev.model.config.relief_peak_torque_nm) })
}

pub(super) fn tooth_out(r: Option<ToothRelief>, model: &PairModel, pinion: bool) -> Option<ToothOut> {
    let p = model.pair();
    r.filter(|r| r.amount_m > 0.0 || r.length_m > 0.0).map(|r| {
        let xi = if pinion { p.pinion_roll_angle(p.path_length_m - r.length_m) } else { p.gear_roll_angle(r.length_m) };
        ToothOut {
            amount_m: r.amount_m,
            length_m: r.length_m,
            start_roll_angle_deg: xi.to_degrees(),
            shape: super::shape_name(r.shape).to_string(),
        }
    })
}

pub(super) fn design_out(d: &ReliefDesign, model: &PairModel) -> DesignOut {
    DesignOut {
        name: d.name.clone(),
        pinion: tooth_out(d.pinion, model, true),
        gear: tooth_out(d.gear, model, false),
        crowning_m: d.crowning_m,
    }
}

pub(super) fn row(e: &Evaluation, ev: &Evaluator) -> DesignRow {
    let peak = ev.spec.largest_duty_torque_nm();
    let at_largest = e.points.iter().filter(|p| p.torque_nm == peak).map(|p| p.ste_pp_m).fold(f64::NAN, f64::max);
    let metrics = crate::optimize::computed_metrics(ev);
    let computed: Vec<_> = e.terms.iter().filter(|t| metrics.contains(&t.metric)).collect();
    DesignRow {
        design: design_out(&e.design, ev.model),
        terms: computed.iter().map(|t| (t.metric.name().to_string(), t.normalised)).collect(),
        means_si: computed.iter().map(|t| (t.metric.name().to_string(), t.mean_si)).collect(),
        ste_pp_at_peak_m: at_largest,
        ste_pp_at_largest_duty_torque_m: at_largest,
        ste_pp_at_design_load_m: {
            let k = |s: f64| ev.model.k(s);
            ev.model.static_model(&e.design, &k).solve(ev.model.config.relief_peak_torque_nm).ste_pp_m
        },
        objective: e.objective,
        worst_objective: e.worst_objective,
        cost: e.cost,
        status: e.status.text(),
        recommended: false,
    }
}

/// The classical STE-only optimum of the same design box: minimum p-p STE at the
/// config's peak design torque (static model only; relief_amount tie-break of weight
/// 0.05, as `objectives/ste-only.toml`). Named `ste-only`.
pub fn ste_only_optimum(ev: &Evaluator) -> Option<ReliefDesign> {
    use crate::objective::{Metric as M, Term};
    let mut spec = ev.spec.clone();
    spec.terms = vec![
        Term { metric: M::StePp, weight: 1.0, reference: Reference::Involute },
        Term { metric: M::ReliefAmount, weight: 0.05, reference: Reference::Bound },
    ];
    spec.torques_nm = vec![ev.model.config.relief_peak_torque_nm];
    spec.torque_percent = vec![None];
    spec.torque_weights = vec![1.0];
    spec.constraints.clear();
    spec.robust = None;
    let sev = Evaluator::new(ev.model, &spec, false).ok()?;
    let r = crate::optimize::optimize(&sev, &());
    let mut d = r.best().eval.design.clone();
    d.name = "ste-only".into();
    Some(d)
}

/// Name of the comparison row of the design picked from the 1 % region.
pub const NEAR_OPTIMAL: &str = "near-optimal";

/// The comparison designs: the classical ones, the STE-only optimum, the design picked
/// from the 1 % near-optimal region when it is not the optimum (named `near-optimal`) and
/// the optimum (named `optimum`, last).
pub fn comparison_designs(ev: &Evaluator, result: &OptimizeResult) -> Vec<ReliefDesign> {
    let mut v: Vec<ReliefDesign> = Classical::ALL.iter().map(|&c| ev.model.classical(c)).collect();
    v.extend(ste_only_optimum(ev));
    if let Some(p) = result.region.as_ref().map(|r| &r.pick).filter(|p| p.record != result.best) {
        let mut d = result.records[p.record].eval.design.clone();
        d.name = NEAR_OPTIMAL.into();
        v.push(d);
    }
    let mut opt = result.best().eval.design.clone();
    opt.name = "optimum".into();
    v.push(opt);
    v
}

/// The recommended row: with a near-optimal region, its pick (the `near-optimal` row, or
/// the optimum when the pick is the optimum) when feasible; else the feasible comparison
/// design of lowest cost (none if none is feasible).
pub(super) fn recommended_row(rows: &[DesignRow], region: bool) -> Option<usize> {
    if region {
        let pick = rows.iter().position(|r| r.design.name == NEAR_OPTIMAL).unwrap_or(rows.len().saturating_sub(1));
        if rows.get(pick).is_some_and(|r| r.status == "ok") {
            return Some(pick);
        }
    }
    rows.iter()
        .enumerate()
        .filter(|(_, r)| r.status == "ok")
        .fold(None, |b: Option<(usize, f64)>, (i, r)| match b {
            Some((_, c)) if c <= r.cost => b,
            _ => Some((i, r.cost)),
        })
        .map(|b| b.0)
}

/// The comparison design of least summed relative violation (evaluable ones only).
pub(super) fn least_violating(evals: &[Evaluation]) -> Option<usize> {
    (0..evals.len()).filter(|&i| matches!(evals[i].status, Status::Infeasible(_))).fold(None, |b: Option<usize>, i| match b {
        Some(j) if evals[j].violation <= evals[i].violation => b,
        _ => Some(i),
    })
}

/// Build the summary (evaluates the comparison designs). Feasibility first: when no
/// evaluated design satisfies the constraints nothing is recommended, and the summary
/// names the least-violating design and each constraint's miss.
pub fn summarize(ev: &Evaluator, result: &OptimizeResult) -> (Summary, Vec<Evaluation>) {
    let designs = comparison_designs(ev, result);
    let evals: Vec<Evaluation> = designs.iter().map(|d| ev.evaluate(d)).collect();
    let mut rows: Vec<DesignRow> = evals.iter().map(|e| row(e, ev)).collect();
    let rec = recommended_row(&rows, result.region.is_some());
    let any_feasible = rec.is_some() || result.records.iter().any(|r| r.eval.status == Status::Ok);
    let lv = if rec.is_none() { least_violating(&evals) } else { None };
    if let Some(r) = rec {
        rows[r].recommended = true;
    }
    let opt = &evals[evals.len() - 1];
    let terms = ev
        .spec
        .terms
        .iter()
        .map(|t| {
            (
                t.metric.name().to_string(),
                TermOut { weight: t.weight, reference: t.reference.name().into(), value: opt.term(t.metric).normalised },
            )
        })
        .collect();
    let (speeds, _) = ev.speeds();
    let band = ev.spec.robust.map_or(1, |r| r.band_points().len());
    let shown = rec.or(lv).unwrap_or(evals.len() - 1);
    let constraints = ev.checks_over_band(&evals[shown]);
    let manufacturing = manufacturing_out(ev, &evals[shown].design, rec.is_some());
    let recommendation = match rec {
        Some(r) => recommendation(ev, &evals, &rows, r, result.region.as_ref()),
        None => infeasible_text(&evals, lv, &constraints, result.records.len(), units(ev)),
    };
    let summary = Summary {
        objective_name: ev.spec.name.clone(),
        config_name: ev.model.config.name.clone(),
        display_units: units(ev),
        optimum: design_out(&opt.design, ev.model),
        objective: opt.objective,
        worst_objective: opt.worst_objective,
        feasible: opt.status == Status::Ok,
        terms,
        evaluations: result.records.len(),
        analyses_per_evaluation: ev.spec.torques_nm.len() * speeds.len() * band,
        local_iterations: result.local_iterations.len(),
        recommendation,
        any_feasible,
        recommended: rec.map(|r| rows[r].design.name.clone()),
        least_violating: lv.map(|i| rows[i].design.name.clone()),
        constraints,
        warnings: ev.warnings(),
        defaults: ev.spec.defaults_used.clone(),
        assumed: ev.model.config.assumed(),
        design_load_nm: ev.model.config.relief_peak_torque_nm,
        largest_duty_torque_nm: ev.spec.largest_duty_torque_nm(),
        load_percent_of_design_load: ev.spec.torques_nm.iter().map(|t| 100.0 * t / ev.model.config.relief_peak_torque_nm).collect(),
        manufacturing,
        band_spread: band_spread(ev, &evals[shown]),
        designs: rows,
        normalisation: normalisation_text(ev),
        load_torques_nm: ev.spec.torques_nm.clone(),
        load_weights: ev.spec.torque_weights.clone(),
        speeds_rpm: speeds.iter().map(|&w| rad_s_to_rpm(w)).collect(),
        speeds_rad_s: speeds,
        friction_model: ev.friction.name().to_string(),
        face_load: face_load_out(ev, &evals[shown].design),
        convergence: result.best_so_far(),
        optimum_at_bound: crate::optimize::region::bounds_of(ev, &result.best().x),
        near_optimal: result.region.clone(),
    };
    (summary, evals)
}

/// The profile chart of `design` and the evaluation of its rounded version.
pub(super) fn manufacturing_out(ev: &Evaluator, design: &ReliefDesign, recommended: bool) -> ManufacturingOut {
    let chart = profile_chart(ev.model.pair(), design, &ev.spec.manufacturing);
    let mut rounded = design.clone();
    rounded.name = format!("{} (rounded)", design.name);
    for t in &chart.teeth {
        let r = Some(ToothRelief { amount_m: t.rounded.amount_m, length_m: t.rounded.length_m, shape: t.shape });
        if t.gear == "pinion" {
            rounded.pinion = r;
        } else {
            rounded.gear = r;
        }
    }
    let res = ev.spec.manufacturing.amount_resolution_m;
    rounded.crowning_m = design.crowning_m.map(|c| round_to(c, res));
    let e = ev.evaluate(&rounded);
    ManufacturingOut { recommended, chart, rounded_objective: e.objective, rounded_status: e.status.text() }
}
