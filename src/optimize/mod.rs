//! The optimizer: a global stage (a coarse grid over the design box, plus optional
//! seeded random samples, evaluated in parallel with rayon) followed by Nelder–Mead
//! refinement (argmin) from the best distinct global points, each with one restart.
//! With the lead crowning as a variable (`design.crowning`) the grid over (amount, length)
//! is run at the lower, middle and upper crowning; the report's grid slice is the one of
//! the crowning level holding the best grid point.
//!
//! Bounds: Nelder–Mead works in the unit cube u ∈ [0, 1]ⁿ, x = lo + u (hi − lo); a vertex
//! outside the cube is evaluated at its projection plus 100·‖u − clamp(u)‖², so every
//! cost is finite and the simplex is pulled back into the box. Every fresh evaluation is
//! recorded in order (the evaluation log); repeated points are served from a cache.
//! While one local start runs, the next one is run ahead beside it (a `Shadow`: both cores
//! busy, since a local start evaluates one design at a time); its recorded run afterwards
//! takes those evaluations, so the log is the one of the starts run one after the other.
//! Deterministic: the grid is fixed, random samples use ChaCha8 seeded from the objective
//! file, parallel results are collected in order and the best design is the first
//! evaluation with the lowest cost. Same inputs ⇒ the same log, byte for byte.
//!
//! Entry point of the `optimize` command: [`run_job`]; of `friction-sensitivity` (the
//! optimum re-optimized over a list of μ_avg): [`run_sensitivity`].

pub mod band;
mod cli;
pub mod profile;
pub mod region;
mod report;
mod sensitivity;

pub use cli::{run_job, OptimizeError, OptimizeJob};
pub use region::{near_optimal, NearOptimal, Pick, Region, REGION_TOLERANCES};
pub use report::{
    comparison_designs, convergence, interpolated_landscape, landscape, pareto_front, speed_weighted, summarize, vs_torque, write_report,
    BandSpread, DesignOut, DesignRow, FigureOut, ManufacturingOut, Summary, TermOut, ToothOut, LANDSCAPE_CELLS,
};
pub use sensitivity::{run_sensitivity, validate_mu_list, Sensitivity, SensitivityJob, SensitivityRow, MAX_MU_VALUES, MU_RANGE};

use crate::objective::{Coupling, Evaluation, Evaluator, Metric, OptimizerSettings};
use crate::study::Progress;
use argmin::core::observers::{Observe, ObserverMode};
use argmin::core::{CostFunction, Executor, State, KV};
use argmin::solver::neldermead::NelderMead;
use rand::{Rng, SeedableRng};
use rayon::prelude::*;
use serde::Serialize;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Which stage produced an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Stage {
    /// Global grid.
    Grid,
    /// Global seeded random sample.
    Random,
    /// Nelder–Mead refinement.
    Local,
    /// The lattice of the near-optimal region ([`near_optimal`]).
    Region,
}

impl Stage {
    fn name(self) -> &'static str {
        match self {
            Stage::Grid => "grid",
            Stage::Random => "random",
            Stage::Local => "local",
            Stage::Region => "region",
        }
    }
}

/// One recorded evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct Record {
    /// 0-based order of evaluation.
    pub index: usize,
    /// Stage.
    pub stage: Stage,
    /// Design variables (m), `[a, L]` or `[a_p, L_p, a_g, L_g]`.
    pub x: Vec<f64>,
    /// The evaluation.
    pub eval: Evaluation,
}

/// One Nelder–Mead iteration (from the argmin observer).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LocalIteration {
    /// Which local run (start or restart), 0-based.
    pub run: usize,
    /// Iteration within the run.
    pub iteration: u64,
    /// Best cost of the simplex.
    pub best_cost: f64,
}

/// Result of an optimization: the full record and the best design.
#[derive(Debug, Clone, Serialize)]
pub struct OptimizeResult {
    /// Every fresh evaluation, in order.
    pub records: Vec<Record>,
    /// Index of the best record (lowest cost, first on ties).
    pub best: usize,
    /// Nelder–Mead iterations of every local run.
    pub local_iterations: Vec<LocalIteration>,
    /// Grid axes of the global stage: amounts (m) and lengths (m).
    pub grid_axes: (Vec<f64>, Vec<f64>),
    /// Record index of each grid cell, `[i_length][i_amount]`.
    pub grid_records: Vec<Vec<usize>>,
    /// Every local start ended on the tolerance: a Nelder–Mead restart gained at most
    /// `optimizer.tolerance` (true without local stage). False if a start used up its
    /// restarts while still improving, or its Nelder–Mead run could not be set up.
    pub converged: bool,
    /// The metrics this run computes, in [`Metric::ALL`] order ([`computed_metrics`]); the
    /// evaluation log and the summary carry only these.
    pub metrics: Vec<Metric>,
    /// The near-optimal regions and the design recommended from them; `None` until
    /// [`near_optimal`] maps them (and for runs it cannot map).
    pub region: Option<NearOptimal>,
}

impl OptimizeResult {
    /// The best record.
    pub fn best(&self) -> &Record {
        &self.records[self.best]
    }

    /// Best cost so far after each evaluation.
    pub fn best_so_far(&self) -> Vec<f64> {
        let mut b = f64::INFINITY;
        self.records
            .iter()
            .map(|r| {
                b = b.min(r.eval.cost);
                b
            })
            .collect()
    }
}

struct Driver<'a, 'b> {
    ev: &'b Evaluator<'a>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    records: Mutex<Vec<Record>>,
    cache: Mutex<HashMap<Vec<u64>, usize>>,
    /// Evaluations computed ahead by a [`Shadow`] run and not yet asked for: `cost_at`
    /// takes them instead of evaluating again (an evaluation is a function of x only).
    ahead: Mutex<HashMap<Vec<u64>, Evaluation>>,
    progress: &'b dyn Progress,
}

impl Driver<'_, '_> {
    fn x_of(&self, u: &[f64]) -> Vec<f64> {
        u.iter().zip(self.lo.iter().zip(&self.hi)).map(|(u, (lo, hi))| lo + u.clamp(0.0, 1.0) * (hi - lo)).collect()
    }

    fn key(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    /// Record evaluations (in order); returns their indices.
    fn push(&self, stage: Stage, items: Vec<(Vec<f64>, Evaluation)>) -> Vec<usize> {
        let (Ok(mut recs), Ok(mut cache)) = (self.records.lock(), self.cache.lock()) else { return Vec::new() };
        items
            .into_iter()
            .map(|(x, eval)| {
                let index = recs.len();
                cache.insert(Driver::key(&x), index);
                recs.push(Record { index, stage, x, eval });
                index
            })
            .collect()
    }

    /// Evaluate many points in parallel and record them in order.
    fn evaluate_all(&self, stage: Stage, xs: Vec<Vec<f64>>) -> Vec<usize> {
        let evals: Vec<(Vec<f64>, Evaluation)> = xs
            .into_par_iter()
            .map(|x| {
                let e = self.ev.evaluate(&self.ev.design("candidate", &x));
                self.progress.advance();
                (x, e)
            })
            .collect();
        self.push(stage, evals)
    }

    /// Cost at x (cached).
    fn cost_at(&self, x: Vec<f64>) -> f64 {
        let key = Driver::key(&x);
        if let Some(&i) = self.cache.lock().ok().and_then(|c| c.get(&key).copied()).as_ref() {
            if let Ok(r) = self.records.lock() {
                return r[i].eval.cost;
            }
        }
        let early = self.ahead.lock().ok().and_then(|mut a| a.remove(&key));
        let e = early.unwrap_or_else(|| self.ev.evaluate(&self.ev.design("candidate", &x)));
        self.progress.advance();
        let c = e.cost;
        self.push(Stage::Local, vec![(x, e)]);
        c
    }

    /// The costs known now (every recorded evaluation), for a [`Shadow`].
    fn known_costs(&self) -> HashMap<Vec<u64>, f64> {
        let (Ok(recs), Ok(cache)) = (self.records.lock(), self.cache.lock()) else { return HashMap::new() };
        cache.iter().map(|(k, &i)| (k.clone(), recs[i].eval.cost)).collect()
    }
}

/// What a local run needs: the design of a point of the unit cube and its cost.
trait Costs {
    fn x_of(&self, u: &[f64]) -> Vec<f64>;
    fn cost_at(&self, x: Vec<f64>) -> f64;
}

impl Costs for Driver<'_, '_> {
    fn x_of(&self, u: &[f64]) -> Vec<f64> {
        Driver::x_of(self, u)
    }
    fn cost_at(&self, x: Vec<f64>) -> f64 {
        Driver::cost_at(self, x)
    }
}

/// A local start run ahead of its turn, beside the run of the start before it (so both
/// cores stay busy in the local stage, whose evaluations come one at a time): it sees the
/// costs recorded before it began and evaluates everything else itself, without
/// recording. The recorded run of that start replays it afterwards and takes these
/// evaluations instead of computing them again: the same trajectory (a cost is a function
/// of x), so the same log as a run without the shadow.
struct Shadow<'d, 'a, 'b> {
    driver: &'d Driver<'a, 'b>,
    known: HashMap<Vec<u64>, f64>,
    fresh: Mutex<HashMap<Vec<u64>, Evaluation>>,
}

impl Costs for Shadow<'_, '_, '_> {
    fn x_of(&self, u: &[f64]) -> Vec<f64> {
        self.driver.x_of(u)
    }
    fn cost_at(&self, x: Vec<f64>) -> f64 {
        let key = Driver::key(&x);
        if let Some(&c) = self.known.get(&key) {
            return c;
        }
        if let Some(c) = self.fresh.lock().ok().and_then(|f| f.get(&key).map(|e| e.cost)) {
            return c;
        }
        let ev = self.driver.ev;
        let e = ev.evaluate(&ev.design("candidate", &x));
        let c = e.cost;
        if let Ok(mut f) = self.fresh.lock() {
            f.insert(key, e);
        }
        c
    }
}

struct LocalProblem<'d> {
    driver: &'d (dyn Costs + Sync),
}

impl CostFunction for LocalProblem<'_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, u: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        let outside: f64 = u.iter().map(|v| (v - v.clamp(0.0, 1.0)).powi(2)).sum();
        let c = self.driver.cost_at(self.driver.x_of(u));
        Ok(if c.is_finite() { c + 100.0 * outside } else { crate::objective::FAILED_COST + 100.0 * outside })
    }
}

#[derive(Clone)]
struct History {
    run: usize,
    out: Arc<Mutex<Vec<LocalIteration>>>,
}

impl<I: State<Float = f64>> Observe<I> for History {
    fn observe_iter(&mut self, state: &I, _kv: &KV) -> Result<(), argmin::core::Error> {
        if let Ok(mut o) = self.out.lock() {
            o.push(LocalIteration { run: self.run, iteration: state.get_iter(), best_cost: state.get_best_cost() });
        }
        Ok(())
    }
}

/// Design-variable bounds (lower, upper) of the objective, in the order of `x`: the
/// relief variables, then (with `design.crowning`) the lead crowning of both gears.
pub fn variable_bounds(ev: &Evaluator) -> (Vec<f64>, Vec<f64>) {
    let b = ev.spec.bounds;
    let (mut lo, mut hi) = match ev.spec.coupling {
        Coupling::Together => (vec![b.amount_m.0, b.length_m.0], vec![b.amount_m.1, b.length_m.1]),
        Coupling::Separate => {
            (vec![b.amount_m.0, b.length_m.0, b.amount_m.0, b.length_m.0], vec![b.amount_m.1, b.length_m.1, b.amount_m.1, b.length_m.1])
        }
    };
    if let Some((c0, c1)) = b.crowning_m {
        lo.push(c0);
        hi.push(c1);
    }
    (lo, hi)
}

/// Crowning levels of the global grid: the lower bound, the middle and the upper bound of
/// `design.crowning`; one level (no crowning variable) otherwise.
fn crowning_levels(ev: &Evaluator) -> Vec<Option<f64>> {
    match ev.spec.bounds.crowning_m {
        Some((a, b)) => vec![Some(a), Some(0.5 * (a + b)), Some(b)],
        None => vec![None],
    }
}

/// Number of evaluations of the global stage.
pub fn global_evaluations(ev: &Evaluator) -> usize {
    let o = ev.spec.optimizer;
    o.grid * o.grid * crowning_levels(ev).len() + o.random_samples
}

/// Run the optimizer of `ev`'s objective (module docs). `progress` counts evaluations.
pub fn optimize(ev: &Evaluator, progress: &dyn Progress) -> OptimizeResult {
    let (lo, hi) = variable_bounds(ev);
    let n = lo.len();
    let driver = Driver {
        ev,
        lo: lo.clone(),
        hi: hi.clone(),
        records: Mutex::new(Vec::new()),
        cache: Mutex::new(HashMap::new()),
        ahead: Mutex::new(HashMap::new()),
        progress,
    };
    let o = ev.spec.optimizer;
    let g = o.grid.max(2);
    let axis = |i: usize| (0..g).map(|k| lo[i] + (hi[i] - lo[i]) * k as f64 / (g - 1) as f64).collect::<Vec<f64>>();
    let (amounts, lengths) = (axis(0), axis(1));
    let separate = ev.spec.coupling == Coupling::Separate;
    // Grid over (amount, length) at each crowning level, length index outer so rows are
    // lengths (heat-map order).
    let levels = crowning_levels(ev);
    let mut grid_x: Vec<Vec<f64>> = Vec::with_capacity(g * g * levels.len());
    for c in &levels {
        for &l in &lengths {
            for &a in &amounts {
                let mut x = if separate { vec![a, l, a, l] } else { vec![a, l] };
                x.extend(c);
                grid_x.push(x);
            }
        }
    }
    let idx = driver.evaluate_all(Stage::Grid, grid_x);
    // the (amount, length) slice of the crowning level that holds the best grid point
    let costs: Vec<f64> = driver.records.lock().map(|r| idx.iter().map(|&i| r[i].eval.cost).collect()).unwrap_or_default();
    let level = costs.iter().enumerate().fold(0, |b, (k, &c)| if c < costs[b] { k } else { b }) / (g * g);
    let grid_records: Vec<Vec<usize>> = idx[level * g * g..(level + 1) * g * g].chunks(g).map(|c| c.to_vec()).collect();
    if o.random_samples > 0 {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(o.seed);
        let xs: Vec<Vec<f64>> =
            (0..o.random_samples).map(|_| (0..n).map(|i| lo[i] + (hi[i] - lo[i]) * rng.random::<f64>()).collect()).collect();
        driver.evaluate_all(Stage::Random, xs);
    }
    let history = Arc::new(Mutex::new(Vec::new()));
    let starts = pick_starts(&driver, o.starts, 1.5 / (g - 1) as f64);
    let h = 1.0 / (g - 1) as f64;
    let mut run = 0;
    let mut converged = true;
    for (i, u0) in starts.iter().enumerate() {
        // start i recorded, start i + 1 run ahead beside it (its evaluations are then
        // taken by its own recorded run)
        let shadow = starts.get(i + 1).map(|_| Shadow { driver: &driver, known: driver.known_costs(), fresh: Mutex::new(HashMap::new()) });
        let recorded = |run: &mut usize| local_start(&driver, u0, (h, &o), Some((&history, run)));
        let settled = match &shadow {
            Some(sh) => {
                let (settled, _) = rayon::join(|| recorded(&mut run), || local_start(sh, &starts[i + 1], (h, &o), None));
                settled
            }
            None => recorded(&mut run),
        };
        if let (Some(sh), Ok(mut ahead)) = (shadow, driver.ahead.lock()) {
            ahead.extend(sh.fresh.into_inner().unwrap_or_default());
        }
        converged &= settled;
    }
    let records = driver.records.into_inner().unwrap_or_default();
    let best = records.iter().fold(0, |b, r| if r.eval.cost < records[b].eval.cost { r.index } else { b });
    let local_iterations = history.lock().map(|h| h.clone()).unwrap_or_default();
    OptimizeResult {
        records,
        best,
        local_iterations,
        grid_axes: (amounts, lengths),
        grid_records,
        converged,
        metrics: computed_metrics(ev),
        region: None,
    }
}

/// One local start from `u0`: Nelder–Mead, then restarts from the best vertex with a fresh
/// simplex (progress along narrow valleys), until a restart gains less than the
/// tolerance. `history` (the run counter and the log of the iterations) is `None` for a
/// [`Shadow`]. Returns whether the start settled on the tolerance.
fn local_start(
    costs: &(dyn Costs + Sync),
    u0: &[f64],
    (h, o): (f64, &OptimizerSettings),
    mut history: Option<(&Arc<Mutex<Vec<LocalIteration>>>, &mut usize)>,
) -> bool {
    let mut u = u0.to_vec();
    let mut best = costs.cost_at(costs.x_of(&u));
    for r in 0..=o.restarts {
        let (step, iters) =
            if r == 0 { (h, o.local_iterations) } else { (h * 0.5f64.powi(r.min(3) as i32), o.local_iterations.div_ceil(2)) };
        if iters == 0 {
            return true;
        }
        let obs = match &mut history {
            Some((out, run)) => {
                let obs = History { run: **run, out: (*out).clone() };
                **run += 1;
                obs
            }
            None => History { run: 0, out: Arc::new(Mutex::new(Vec::new())) },
        };
        let Some(v) = nelder_mead(costs, &u, step, iters, o.tolerance, obs) else { return false };
        let c = costs.cost_at(costs.x_of(&v));
        let gain = best - c;
        if c < best {
            best = c;
            u = v;
        }
        if gain <= o.tolerance {
            return true;
        }
    }
    false
}

/// The metrics a run of `ev` computes, in [`Metric::ALL`] order: every metric but the face
/// load factor K_Hβ on an unsliced face (`static.face_slices` = 1), where it is not computed
/// (the summary and the evaluation log omit it rather than writing null / empty cells).
pub fn computed_metrics(ev: &Evaluator) -> Vec<Metric> {
    Metric::ALL.iter().copied().filter(|&m| m != Metric::FaceLoadFactor || ev.model.config.statics.face_slices > 1).collect()
}

/// The best `k` global records, at least `min_dist` apart in the unit cube.
fn pick_starts(driver: &Driver, k: usize, min_dist: f64) -> Vec<Vec<f64>> {
    let Ok(recs) = driver.records.lock() else { return Vec::new() };
    let mut order: Vec<&Record> = recs.iter().collect();
    order.sort_by(|a, b| a.eval.cost.total_cmp(&b.eval.cost).then(a.index.cmp(&b.index)));
    let to_u =
        |x: &[f64]| -> Vec<f64> { x.iter().zip(driver.lo.iter().zip(&driver.hi)).map(|(x, (lo, hi))| (x - lo) / (hi - lo)).collect() };
    let mut starts: Vec<Vec<f64>> = Vec::new();
    for r in order {
        if starts.len() >= k {
            break;
        }
        let u = to_u(&r.x);
        let far = starts.iter().all(|s| s.iter().zip(&u).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max) >= min_dist);
        if far {
            starts.push(u);
        }
    }
    starts
}

/// One Nelder–Mead run from `u0` with an axis-aligned initial simplex of size `step`
/// (stepping inwards at the upper bound). Returns the best vertex.
fn nelder_mead(driver: &(dyn Costs + Sync), u0: &[f64], step: f64, iters: usize, tol: f64, obs: History) -> Option<Vec<f64>> {
    let mut simplex = vec![u0.to_vec()];
    for i in 0..u0.len() {
        let mut v = u0.to_vec();
        v[i] += if v[i] + step <= 1.0 { step } else { -step };
        simplex.push(v);
    }
    let solver = NelderMead::new(simplex).with_sd_tolerance(tol).ok()?;
    let res = Executor::new(LocalProblem { driver }, solver)
        .configure(|s| s.max_iters(iters as u64))
        .add_observer(obs, ObserverMode::Always)
        .run()
        .ok()?;
    res.state().get_best_param().cloned()
}

/// Write the evaluation log (CSV): design (µm, mm), every computed term
/// ([`OptimizeResult::metrics`], normalised and its duty-cycle mean in SI), objective,
/// cost, status.
pub fn write_log_csv(result: &OptimizeResult) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = ["index", "stage", "amount_pinion_um", "length_pinion_mm", "amount_gear_um", "length_gear_mm"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    let crowned = result.records.iter().any(|r| r.eval.design.crowning_m.is_some());
    if crowned {
        header.push("crowning_um".into());
    }
    for &m in &result.metrics {
        header.push(format!("{}_normalised", m.name()));
        header.push(match si_unit(m) {
            "" => format!("{}_mean", m.name()),
            u => format!("{}_mean_{u}", m.name()),
        });
    }
    header.extend(["objective", "worst_objective", "violation", "cost", "status"].iter().map(|s| s.to_string()));
    w.write_record(&header)?;
    for r in &result.records {
        let d = &r.eval.design;
        let t = |t: Option<crate::geometry::relief::ToothRelief>| t.map_or((0.0, 0.0), |t| (t.amount_m * 1e6, t.length_m * 1e3));
        let (ap, lp) = t(d.pinion);
        let (ag, lg) = t(d.gear);
        let mut row = vec![r.index.to_string(), r.stage.name().to_string(), fmt(ap), fmt(lp), fmt(ag), fmt(lg)];
        if crowned {
            row.push(fmt(d.crowning_m.map_or(f64::NAN, |c| c * 1e6)));
        }
        for tv in r.eval.terms.iter().filter(|t| result.metrics.contains(&t.metric)) {
            row.push(fmt(tv.normalised));
            row.push(fmt(tv.mean_si));
        }
        row.extend([fmt(r.eval.objective), fmt(r.eval.worst_objective), fmt(r.eval.violation), fmt(r.eval.cost), r.eval.status.text()]);
        w.write_record(&row)?;
    }
    w.into_inner().map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))
}

fn si_unit(m: Metric) -> &'static str {
    match m {
        Metric::LoaPp | Metric::OloaPp | Metric::LoaH1 | Metric::OloaH1 => "N",
        Metric::PowerLoss => "W",
        Metric::FaceLoadFactor => "",
        _ => "m",
    }
}

fn fmt(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.9e}")
    } else {
        String::new()
    }
}
