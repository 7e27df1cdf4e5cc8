//! Fitting candidate effects (argmin Nelder–Mead in a transformed, unbounded space;
//! rayon over candidates and over runs) and choosing by the Bayesian information
//! criterion BIC = χ² + k ln n (n = synchronous-average bins used).

use super::compare::{compare_run, overall_gap, RunData, RunFit};
use super::effect::{Calibration, Effect, GearSide, ModelVariant};
use crate::analysis::PairModel;
use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;

/// The candidate kinds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// Sliding friction (Coulomb, μ).
    SlidingFriction,
    /// Tip relief on both gears (amount, length).
    TipRelief,
    /// Pinion spacing error.
    SpacingError,
    /// Runout of one gear.
    Eccentricity,
    /// Separation formulation (no parameter).
    ContactLoss,
    /// Bearing stiffness scales (LOA, OLOA).
    BearingStiffness,
    /// Mesh damping ratio.
    MeshDamping,
}

impl Kind {
    /// All kinds fitted by default.
    pub const ALL: [Kind; 7] = [
        Kind::SlidingFriction,
        Kind::TipRelief,
        Kind::SpacingError,
        Kind::Eccentricity,
        Kind::ContactLoss,
        Kind::BearingStiffness,
        Kind::MeshDamping,
    ];

    /// Effect name.
    pub fn name(self) -> &'static str {
        match self {
            Kind::SlidingFriction => "sliding_friction",
            Kind::TipRelief => "tip_relief",
            Kind::SpacingError => "spacing_error",
            Kind::Eccentricity => "eccentricity",
            Kind::ContactLoss => "contact_loss",
            Kind::BearingStiffness => "bearing_stiffness",
            Kind::MeshDamping => "mesh_damping",
        }
    }

    /// Kind of a name.
    pub fn from_name(s: &str) -> Option<Kind> {
        Kind::ALL.iter().copied().find(|k| k.name() == s)
    }

    /// Number of fitted parameters (k of the BIC).
    pub fn n_params(self, teeth: usize) -> usize {
        match self {
            Kind::SlidingFriction | Kind::MeshDamping => 1,
            Kind::TipRelief | Kind::BearingStiffness | Kind::Eccentricity => 2,
            Kind::SpacingError => teeth.saturating_sub(1),
            Kind::ContactLoss => 0,
        }
    }
}

fn logistic(x: f64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) / (1.0 + (-x.clamp(-40.0, 40.0)).exp())
}

fn logit(p: f64, lo: f64, hi: f64) -> f64 {
    let u = ((p - lo) / (hi - lo)).clamp(1e-9, 1.0 - 1e-9);
    (u / (1.0 - u)).ln()
}

/// Bounds of the fitted parameters in physical units.
fn bounds(kind: Kind, model: &PairModel) -> Vec<(f64, f64)> {
    let pair = model.pair();
    let lmax = pair.s_p().min(pair.path_length_m - pair.s_p()) * 0.98;
    match kind {
        Kind::SlidingFriction => vec![(0.0, 0.2)],
        Kind::TipRelief => vec![(0.0, (0.05 * pair.module_m).min(80e-6)), (0.3e-3, lmax)],
        Kind::BearingStiffness => vec![(0.1, 10.0), (0.1, 10.0)],
        Kind::MeshDamping => vec![(0.002, 0.5)],
        Kind::Eccentricity => vec![(0.0, 100e-6), (-10.0, 10.0)],
        Kind::SpacingError | Kind::ContactLoss => vec![],
    }
}

/// The effect from physical parameters.
pub fn effect_of(kind: Kind, p: &[f64]) -> Effect {
    match kind {
        Kind::SlidingFriction => Effect::SlidingFriction { model: "coulomb".into(), mu: p[0] },
        Kind::TipRelief => Effect::TipRelief { amount_m: p[0], length_m: p[1], side: GearSide::Both },
        // one parameter: LOA and OLOA tied (the OLOA side is not observable without friction)
        Kind::BearingStiffness => Effect::BearingStiffness { loa_scale: p[0], oloa_scale: *p.get(1).unwrap_or(&p[0]) },
        Kind::MeshDamping => Effect::MeshDamping { ratio: p[0] },
        Kind::Eccentricity => Effect::Eccentricity { gear: GearSide::Pinion, amount_m: p[0], phase_rad: p[1] },
        Kind::SpacingError => Effect::SpacingError { deviations_m: p.to_vec() },
        Kind::ContactLoss => Effect::ContactLoss,
    }
}

/// Start points (physical units).
fn starts(kind: Kind, model: &PairModel) -> Vec<Vec<f64>> {
    let pair = model.pair();
    let lmax = pair.s_p().min(pair.path_length_m - pair.s_p());
    match kind {
        Kind::SlidingFriction => vec![vec![0.03], vec![0.08]],
        Kind::TipRelief => vec![vec![10e-6, 0.35 * lmax], vec![25e-6, 0.7 * lmax], vec![8e-6, 0.8 * lmax]],
        Kind::BearingStiffness => vec![vec![0.6, 0.6], vec![2.0, 2.0], vec![0.5, 2.0], vec![2.0, 0.5]],
        Kind::MeshDamping => vec![vec![0.03], vec![0.15]],
        _ => vec![vec![]],
    }
}

/// True when the variant has sliding friction (the OLOA side is then observable).
pub fn has_friction(v: &ModelVariant) -> bool {
    v.effects.iter().any(|e| matches!(e, Effect::SlidingFriction { mu, .. } if *mu > 0.0))
}

/// Evaluation of a variant on all runs.
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Per run.
    pub fits: Vec<RunFit>,
    /// Total χ².
    pub chi2: f64,
    /// Overall gap.
    pub gap: f64,
}

/// The fitting problem: model, runs, tolerance, resolution.
pub struct Problem<'a> {
    /// The pair.
    pub model: &'a PairModel,
    /// Prepared runs.
    pub runs: &'a [RunData],
    /// Model-form tolerance ε.
    pub eps: f64,
    /// Dynamic-model samples per mesh cycle.
    pub steps_per_cycle: usize,
    /// Entry cycle of the instrumented tooth per run (from the baseline).
    pub entry_hints: Vec<Option<i64>>,
}

impl Problem<'_> {
    /// Bins used (n of the BIC).
    pub fn n_data(&self) -> usize {
        self.runs.iter().flat_map(|r| r.channels.iter()).map(|c| c.count.iter().filter(|&&n| n > 0).count()).sum()
    }

    /// Simulates every run with `v` and compares.
    pub fn evaluate(&self, v: &ModelVariant, keep: bool) -> Evaluation {
        let fits: Vec<RunFit> = self
            .runs
            .par_iter()
            .enumerate()
            .map(|(i, r)| {
                let sig = v.signals(self.model, &r.op, self.steps_per_cycle);
                match sig {
                    Ok(s) => compare_run(r, &s, self.eps, keep, self.entry_hints.get(i).copied().flatten()),
                    Err(_) => {
                        let mut s = super::effect::ModelSignals {
                            ok: false,
                            contact_lost: false,
                            samples_per_cycle: 0,
                            cycles: 1,
                            mesh_period_s: r.mesh_period_s,
                            pinion_teeth: r.teeth,
                            series: Default::default(),
                            pair_load: [vec![], vec![]],
                            pair_friction: [vec![], vec![]],
                        };
                        s.ok = false;
                        compare_run(r, &s, self.eps, keep, self.entry_hints.get(i).copied().flatten())
                    }
                }
            })
            .collect();
        let chi2 = fits.iter().map(|f| f.chi2).sum::<f64>();
        let gap = overall_gap(self.runs, &fits);
        Evaluation { fits, chi2: if chi2.is_finite() { chi2 } else { 1e300 }, gap }
    }

    /// BIC of a χ² with `k` parameters.
    pub fn bic(&self, chi2: f64, k: usize) -> f64 {
        chi2 + k as f64 * (self.n_data().max(2) as f64).ln()
    }
}

struct Cost<'a, 'b> {
    problem: &'a Problem<'b>,
    base: &'a ModelVariant,
    kind: Option<Kind>,
    bounds: Vec<(f64, f64)>,
    fit_calibration: bool,
}

impl Cost<'_, '_> {
    fn variant(&self, x: &[f64]) -> ModelVariant {
        let nb = self.bounds.len();
        let p: Vec<f64> = self.bounds.iter().zip(x).map(|(&(lo, hi), &xi)| logistic(xi, lo, hi)).collect();
        let mut v = match self.kind {
            Some(k) => self.base.with(effect_of(k, &p)),
            None => self.base.clone(),
        };
        if self.fit_calibration {
            if let Some(&xk) = x.get(nb) {
                v.calibration = Calibration { mesh_stiffness_scale: logistic(xk, KAPPA.0, KAPPA.1) };
            }
        }
        v
    }
}

/// Bounds of the mesh-stiffness calibration scale.
pub const KAPPA: (f64, f64) = (0.6, 1.6);

impl CostFunction for Cost<'_, '_> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        if x.iter().any(|v| !v.is_finite()) {
            return Ok(1e300);
        }
        let c = self.problem.evaluate(&self.variant(x), false).chi2;
        Ok(if c.is_finite() { c } else { 1e300 })
    }
}

/// A fitted candidate.
#[derive(Debug, Clone)]
pub struct Fitted {
    /// The kind (None: calibration only).
    pub kind: Option<Kind>,
    /// The variant at the optimum.
    pub variant: ModelVariant,
    /// χ² at the optimum.
    pub chi2: f64,
    /// Overall gap at the optimum.
    pub gap: f64,
    /// BIC (k = the effect's parameters plus those already in the base).
    pub bic: f64,
    /// Cost evaluations.
    pub evaluations: u64,
}

fn nelder_mead(cost: Cost<'_, '_>, x0: Vec<f64>, step: f64, iters: u64) -> (Vec<f64>, f64, u64) {
    let d = x0.len();
    let mut simplex = vec![x0.clone()];
    for i in 0..d {
        let mut v = x0.clone();
        v[i] += step;
        simplex.push(v);
    }
    let run = || -> Result<(Vec<f64>, f64, u64), argmin::core::Error> {
        let solver = NelderMead::new(simplex).with_sd_tolerance(1e-3)?;
        let res = Executor::new(cost, solver).configure(|s| s.max_iters(iters)).run()?;
        let st = res.state();
        let best = st.best_param.clone().unwrap_or_else(|| x0.clone());
        let evals = st.counts.get("cost_count").copied().unwrap_or(0);
        Ok((best, st.best_cost, evals))
    };
    run().unwrap_or((x0.clone(), f64::INFINITY, 0))
}

/// Fits `kind` (or, with `None`, only the calibration) on top of `base`, jointly with
/// the mesh-stiffness calibration when `fit_calibration`; `k_base` parameters are
/// already in `base`.
pub fn fit_candidate(
    problem: &Problem<'_>,
    base: &ModelVariant,
    kind: Option<Kind>,
    fit_calibration: bool,
    k_base: usize,
    iters: u64,
) -> Fitted {
    if let Some(k @ (Kind::SpacingError | Kind::Eccentricity)) = kind {
        return fit_excitation(problem, base, k, k_base);
    }
    let teeth = problem.model.pair().pinion.teeth as usize;
    let mut bnds = kind.map(|k| bounds(k, problem.model)).unwrap_or_default();
    let mut st = kind.map(|k| starts(k, problem.model)).unwrap_or_else(|| vec![vec![]]);
    let tied = kind == Some(Kind::BearingStiffness) && !has_friction(base);
    if tied {
        bnds.truncate(1);
        st = vec![vec![0.5], vec![2.0]];
    }
    let kappa0 = base.calibration.mesh_stiffness_scale;
    let kappa0 = if kappa0.is_finite() { kappa0.clamp(KAPPA.0 + 1e-3, KAPPA.1 - 1e-3) } else { 1.0 };
    let k_eff = kind.map_or(0, |k| if tied { 1 } else { k.n_params(teeth) }) + k_base;
    let mut best: Option<Fitted> = None;
    let mut evals_total = 0;
    if kind == Some(Kind::TipRelief) {
        // the relief misfit is multimodal in the length: coarse grid scan, keep the best 3
        let lmax = bnds[1].1;
        let mut grid: Vec<(f64, Vec<f64>)> = Vec::new();
        for a in [4e-6, 8e-6, 12e-6, 16e-6, 20e-6, 26e-6, 34e-6] {
            for f in [0.15, 0.22, 0.3, 0.38, 0.46, 0.55, 0.65, 0.8] {
                grid.push((0.0, vec![a, f * lmax]));
            }
        }
        grid.par_iter_mut().for_each(|(c, p)| *c = problem.evaluate(&base.with(effect_of(Kind::TipRelief, p)), false).chi2);
        grid.sort_by(|a, b| a.0.total_cmp(&b.0));
        st = grid.into_iter().take(3).map(|g| g.1).collect();
    }
    // start the calibration both at its current value and at the nominal 1 (the
    // calibration alone may have drifted to mimic the effect)
    let kappas: Vec<f64> = if fit_calibration && kind.is_some() && (kappa0 - 1.0).abs() > 0.02 { vec![kappa0, 1.0] } else { vec![kappa0] };
    let st: Vec<(Vec<f64>, f64)> = st.iter().flat_map(|p| kappas.iter().map(move |&k| (p.clone(), k))).collect();
    let results: Vec<(Vec<f64>, f64, u64)> = st
        .par_iter()
        .map(|(p0, k0)| {
            let mut x0: Vec<f64> = bnds.iter().zip(p0).map(|(&(lo, hi), &p)| logit(p, lo, hi)).collect();
            if fit_calibration {
                x0.push(logit(*k0, KAPPA.0, KAPPA.1));
            }
            let cost = Cost { problem, base, kind, bounds: bnds.clone(), fit_calibration };
            if x0.is_empty() {
                let c = cost.cost(&x0).unwrap_or(1e300);
                (x0, c, 1)
            } else {
                nelder_mead(cost, x0, 0.6, iters)
            }
        })
        .collect();
    for (x, _, ev) in results {
        evals_total += ev;
        let cost = Cost { problem, base, kind, bounds: bnds.clone(), fit_calibration };
        let v = cost.variant(&x);
        let e = problem.evaluate(&v, false);
        let f = Fitted { kind, variant: v, chi2: e.chi2, gap: e.gap, bic: problem.bic(e.chi2, k_eff), evaluations: 0 };
        if best.as_ref().is_none_or(|b| f.chi2 < b.chi2) {
            best = Some(f);
        }
    }
    let mut b = best.unwrap_or(Fitted { kind, variant: base.clone(), chi2: 1e300, gap: 1e3, bic: 1e300, evaluations: 0 });
    b.evaluations = evals_total;
    b
}

/// Standard uncertainties of the physical parameters of effect `kind` in `v`, from the
/// finite-difference Hessian of χ² (cov = 2 H⁻¹). NaN where not identifiable.
pub fn uncertainty(problem: &Problem<'_>, v: &ModelVariant, kind: Kind) -> Vec<f64> {
    let Some(e) = v.effects.iter().find(|e| e.name() == kind.name()) else { return vec![] };
    let p: Vec<f64> = match (kind, e) {
        (Kind::SlidingFriction, Effect::SlidingFriction { mu, .. }) => vec![*mu],
        (Kind::TipRelief, Effect::TipRelief { amount_m, length_m, .. }) => vec![*amount_m, *length_m],
        (Kind::BearingStiffness, Effect::BearingStiffness { loa_scale, oloa_scale }) => {
            if has_friction(v) {
                vec![*loa_scale, *oloa_scale]
            } else {
                vec![*loa_scale]
            }
        }
        (Kind::MeshDamping, Effect::MeshDamping { ratio }) => vec![*ratio],
        (Kind::Eccentricity, Effect::Eccentricity { amount_m, phase_rad, .. }) => vec![*amount_m, *phase_rad],
        _ => return vec![],
    };
    let d = p.len();
    let h: Vec<f64> = p.iter().map(|x| 1e-3 * x.abs().max(1e-9)).collect();
    let f = |q: &[f64]| problem.evaluate(&v.with(effect_of(kind, q)), false).chi2;
    let _ = &f;
    let f0 = f(&p);
    let mut hess = nalgebra::DMatrix::<f64>::zeros(d, d);
    for i in 0..d {
        for j in i..d {
            let val = if i == j {
                let mut a = p.clone();
                a[i] += h[i];
                let mut b = p.clone();
                b[i] -= h[i];
                (f(&a) - 2.0 * f0 + f(&b)) / (h[i] * h[i])
            } else {
                let mut pp = p.clone();
                pp[i] += h[i];
                pp[j] += h[j];
                let mut pm = p.clone();
                pm[i] += h[i];
                pm[j] -= h[j];
                let mut mp = p.clone();
                mp[i] -= h[i];
                mp[j] += h[j];
                let mut mm = p.clone();
                mm[i] -= h[i];
                mm[j] -= h[j];
                (f(&pp) - f(&pm) - f(&mp) + f(&mm)) / (4.0 * h[i] * h[j])
            };
            hess[(i, j)] = val;
            hess[(j, i)] = val;
        }
    }
    match hess.try_inverse() {
        Some(inv) => (0..d)
            .map(|i| {
                let c = 2.0 * inv[(i, i)];
                if c.is_finite() && c > 0.0 {
                    c.sqrt()
                } else {
                    f64::NAN
                }
            })
            .collect(),
        None => vec![f64::NAN; d],
    }
}

/// Overall gap of an evaluation (re-export for the report).
pub fn gap_of(e: &Evaluation) -> f64 {
    e.gap
}

/// Unit amplitude of the basis excitations of the linear fits (m).
const UNIT_M: f64 = 1e-6;

/// Weighted, centred least-squares rows of one run: the residual target (data − base
/// model) and the basis responses, per used bin of every mesh-periodic channel.
struct RunRows {
    /// √w · (target − mean).
    target: Vec<f64>,
    /// Per bin: (channel index, bin index, √w).
    rows: Vec<(usize, usize, f64)>,
    /// Per channel: count-weighted mean over used bins (for centring a basis column).
    chans: Vec<(Vec<usize>, Vec<f64>)>,
}

fn run_rows(run: &RunData, base_bins: &[Vec<f64>], eps: f64) -> RunRows {
    let mut target = Vec::new();
    let mut rows = Vec::new();
    let mut chans = Vec::new();
    for (ci, cd) in run.channels.iter().enumerate() {
        if super::compare::is_tooth(cd.channel) || base_bins[ci].is_empty() {
            chans.push((vec![], vec![]));
            continue;
        }
        let tol = (eps * cd.rms_avg).powi(2);
        let used: Vec<usize> = (0..cd.nbins).filter(|&b| cd.count[b] > 0 && base_bins[ci][b].is_finite()).collect();
        let cnt: Vec<f64> = used.iter().map(|&b| cd.count[b] as f64).collect();
        let tot: f64 = cnt.iter().sum::<f64>().max(1.0);
        let r: Vec<f64> = used.iter().map(|&b| cd.avg[b] - base_bins[ci][b]).collect();
        let m = r.iter().zip(&cnt).map(|(a, c)| a * c).sum::<f64>() / tot;
        for (k, &b) in used.iter().enumerate() {
            let w = 1.0 / (cd.sigma * cd.sigma / cd.count[b] as f64 + tol).max(f64::MIN_POSITIVE);
            target.push(w.sqrt() * (r[k] - m));
            rows.push((ci, b, w.sqrt()));
        }
        chans.push((used, cnt));
    }
    RunRows { target, rows, chans }
}

/// A basis column on the rows of a run: `col(ci, b)` is the model response in bin b of
/// channel ci; centred per channel like the target.
fn column(rr: &RunRows, col: impl Fn(usize, usize) -> f64) -> Vec<f64> {
    let mut means = vec![0.0; rr.chans.len()];
    for (ci, (used, cnt)) in rr.chans.iter().enumerate() {
        let tot: f64 = cnt.iter().sum::<f64>().max(1.0);
        means[ci] = used.iter().zip(cnt).map(|(&b, c)| col(ci, b) * c).sum::<f64>() / tot;
    }
    rr.rows.iter().map(|&(ci, b, w)| w * (col(ci, b) - means[ci])).collect()
}

/// Least squares (SVD, pseudo-inverse) of stacked rows.
fn lstsq(cols: &[Vec<f64>], target: &[f64]) -> Vec<f64> {
    let m = target.len();
    let n = cols.len();
    if m == 0 || n == 0 {
        return vec![0.0; n];
    }
    let a = nalgebra::DMatrix::<f64>::from_fn(m, n, |i, j| cols[j][i]);
    let b = nalgebra::DVector::<f64>::from_column_slice(target);
    let svd = a.svd(true, true);
    let smax = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    match svd.solve(&b, 1e-9 * smax.max(f64::MIN_POSITIVE)) {
        Ok(x) => x.iter().copied().collect(),
        Err(_) => vec![0.0; n],
    }
}

/// Fits a spacing error or an eccentricity on top of `base` by linear least squares on the
/// revolution-synchronous averages.
///
/// With the linear formulation the response is linear in ε, so the response to a unit
/// excitation (computed once per run from the difference of two simulations) is the basis:
/// - **eccentricity**: ε = A sin(θ_p + φ) = p sin θ_p + q cos θ_p, two bases (φ = 0, π/2).
///   One equivalent pinion runout is fitted: for the 1:1 pair a gear runout has the same
///   order and cannot be separated from the pinion's.
/// - **spacing error**: the response to a deviation of tooth j is that of tooth 0 delayed by
///   j mesh cycles (the system is mesh-periodic), so one simulation gives all z_p bases.
///   The mean deviation is not observable (removed); the summary parameter is the RMS.
///
/// Every record starts at an unknown cycle of the revolution: the first run fixes the
/// origin, each further run's offset s_r is found from its own fit (circular correlation of
/// the per-tooth patterns, or the phase difference), then all runs are fitted jointly. The
/// mesh-stiffness calibration is kept from `base`. The result is evaluated by the full
/// simulation of the fitted variant (not by the linearisation).
pub fn fit_excitation(problem: &Problem<'_>, base: &ModelVariant, kind: Kind, k_base: usize) -> Fitted {
    let fail = Fitted { kind: Some(kind), variant: base.clone(), chi2: 1e300, gap: 1e3, bic: 1e300, evaluations: 0 };
    let teeth = problem.model.pair().pinion.teeth as usize;
    let k_eff = kind.n_params(teeth) + k_base;
    let units: Vec<Effect> = match kind {
        Kind::Eccentricity => vec![
            Effect::Eccentricity { gear: GearSide::Pinion, amount_m: UNIT_M, phase_rad: 0.0 },
            Effect::Eccentricity { gear: GearSide::Pinion, amount_m: UNIT_M, phase_rad: std::f64::consts::FRAC_PI_2 },
        ],
        Kind::SpacingError => {
            let mut d = vec![0.0; teeth];
            d[0] = UNIT_M;
            vec![Effect::SpacingError { deviations_m: d }]
        }
        _ => return fail,
    };
    let base_has_rev = base.effects.iter().any(|e| matches!(e, Effect::SpacingError { .. } | Effect::Eccentricity { .. }));
    // per run: rows, basis bins (per unit), alignment
    struct Prepared {
        rows: RunRows,
        basis: Vec<Vec<Vec<f64>>>,
        bpc: usize,
        nb: usize,
    }
    let prepared: Vec<Option<Prepared>> = problem
        .runs
        .par_iter()
        .enumerate()
        .map(|(i, r)| {
            let sb = base.signals(problem.model, &r.op, problem.steps_per_cycle).ok().filter(|s| s.ok)?;
            let f = compare_run(r, &sb, problem.eps, false, problem.entry_hints.get(i).copied().flatten());
            let u0 = f.phase_cycles + f.revolution_offset as f64;
            let tp = r.mesh_period_s;
            let base_bins: Vec<Vec<f64>> = r
                .channels
                .iter()
                .map(|cd| if super::compare::is_tooth(cd.channel) { vec![] } else { super::compare::model_bins(cd, &sb, tp, u0, 0) })
                .collect();
            let rows = run_rows(r, &base_bins, problem.eps);
            let mut basis = Vec::new();
            for u in &units {
                let su = base.with(u.clone()).signals(problem.model, &r.op, problem.steps_per_cycle).ok().filter(|s| s.ok)?;
                let b: Vec<Vec<f64>> = r
                    .channels
                    .iter()
                    .enumerate()
                    .map(|(ci, cd)| {
                        if base_bins[ci].is_empty() {
                            return vec![];
                        }
                        let m = super::compare::model_bins(cd, &su, tp, u0, 0);
                        m.iter().zip(&base_bins[ci]).map(|(a, b)| (a - b) / UNIT_M).collect()
                    })
                    .collect();
                basis.push(b);
            }
            let nb = r.channels.iter().find(|c| !super::compare::is_tooth(c.channel)).map_or(0, |c| c.nbins);
            Some(Prepared { rows, basis, bpc: r.bins_per_cycle, nb })
        })
        .collect();
    let prepared: Vec<Prepared> = prepared.into_iter().flatten().collect();
    if prepared.is_empty() || prepared.iter().any(|p| p.nb != p.bpc * teeth) {
        return fail;
    }
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    // columns of run p for revolution offset s
    let cols_of = |p: &Prepared, s: i64| -> Vec<Vec<f64>> {
        match kind {
            Kind::Eccentricity => {
                let d = 2.0 * std::f64::consts::PI * s as f64 / teeth as f64;
                let (sd, cdl) = d.sin_cos();
                let sb = &p.basis[0];
                let cb = &p.basis[1];
                vec![
                    column(&p.rows, |ci, b| finite(sb[ci][b]) * cdl + finite(cb[ci][b]) * sd),
                    column(&p.rows, |ci, b| finite(cb[ci][b]) * cdl - finite(sb[ci][b]) * sd),
                ]
            }
            _ => {
                let g = &p.basis[0];
                (0..teeth)
                    .map(|j| {
                        column(&p.rows, |ci, b| {
                            let nb = p.nb as i64;
                            let k = (b as i64 + (s - j as i64) * p.bpc as i64).rem_euclid(nb) as usize;
                            let v = g[ci][k];
                            if v.is_finite() {
                                v
                            } else {
                                finite(g[ci][(k + 1) % p.nb])
                            }
                        })
                    })
                    .collect()
            }
        }
    };
    // per-run fits at offset 0, then the offsets relative to run 0
    let solo: Vec<Vec<f64>> = prepared.par_iter().map(|p| lstsq(&cols_of(p, 0), &p.rows.target)).collect();
    let offsets: Vec<i64> = if base_has_rev {
        // the revolution is already pinned by the base model's excitation
        vec![0; prepared.len()]
    } else {
        solo.iter()
            .map(|x| match kind {
                Kind::Eccentricity => {
                    let (p0, q0) = (solo[0][0], solo[0][1]);
                    let d = x[1].atan2(x[0]) - q0.atan2(p0);
                    ((d * teeth as f64 / (2.0 * std::f64::consts::PI)).round() as i64).rem_euclid(teeth as i64)
                }
                _ => {
                    // pattern of run r at offset 0: p_r[j] = e[j + s_r]
                    let p1 = &solo[0];
                    (0..teeth as i64)
                        .map(|s| (s, (0..teeth).map(|j| p1[j] * x[(j as i64 - s).rem_euclid(teeth as i64) as usize]).sum::<f64>()))
                        .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
                        .0
                }
            })
            .collect()
    };
    // joint fit
    let mut cols: Vec<Vec<f64>> = vec![vec![]; units.len().max(if kind == Kind::SpacingError { teeth } else { 2 })];
    let mut target = Vec::new();
    for (p, &s) in prepared.iter().zip(&offsets) {
        for (c, v) in cols.iter_mut().zip(cols_of(p, s)) {
            c.extend(v);
        }
        target.extend_from_slice(&p.rows.target);
    }
    let x = lstsq(&cols, &target);
    let eff = match kind {
        Kind::Eccentricity => {
            let (p, q) = (x[0], x[1]);
            Effect::Eccentricity { gear: GearSide::Pinion, amount_m: (p * p + q * q).sqrt().min(0.99e-3), phase_rad: q.atan2(p) }
        }
        _ => {
            let d: Vec<f64> = super::excitation::remove_mean(&x.iter().map(|v| v.clamp(-0.99e-3, 0.99e-3)).collect::<Vec<_>>());
            Effect::SpacingError { deviations_m: d }
        }
    };
    let v = base.with(eff);
    let e = problem.evaluate(&v, false);
    Fitted {
        kind: Some(kind),
        variant: v,
        chi2: e.chi2,
        gap: e.gap,
        bic: problem.bic(e.chi2, k_eff),
        evaluations: (prepared.len() * (1 + units.len())) as u64,
    }
}
