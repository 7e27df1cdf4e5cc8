//! Fitting candidate effects (argmin Nelder–Mead in a transformed, unbounded space;
//! rayon over candidates and over runs) and choosing by the Bayesian information
//! criterion BIC = χ² + k ln n (n = synchronous-average bins used).
//!
//! The candidates themselves (bounds, start points, how they modify the model) are in
//! [`super::candidate`]; the once-per-revolution ones are fitted linearly
//! ([`super::linear`]).

use super::candidates::Candidate;
use super::candidates::Effect;
use super::compare::{channel_gap, compare_run, overall_gap, PhaseEstimate, RunData, RunFit};
use super::memo::Memo;
use super::variant::{Calibration, ModelSignals, ModelVariant};
use super::{linear, DiagnoseError};
use crate::model::PairModel;
use argmin::core::{CostFunction, Executor};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;

fn logistic(x: f64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) / (1.0 + (-x.clamp(-40.0, 40.0)).exp())
}

fn logit(p: f64, lo: f64, hi: f64) -> f64 {
    let u = ((p - lo) / (hi - lo)).clamp(1e-9, 1.0 - 1e-9);
    (u / (1.0 - u)).ln()
}

/// Evaluation of a variant on all runs (every run simulated and compared).
#[derive(Debug, Clone)]
pub struct Evaluation {
    /// Per run.
    pub fits: Vec<RunFit>,
    /// Total χ² (finite).
    pub chi2: f64,
    /// Overall gap.
    pub gap: f64,
    /// Channel gap (every channel with a signal counting equally, [`channel_gap`]).
    pub gap_channels: f64,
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
    /// How the mesh phase of each run is estimated.
    pub phase: PhaseEstimate,
    /// The diagnosis's memo of simulations (one per diagnosis and pair model).
    pub memo: &'a Memo,
}

impl<'a> Problem<'a> {
    /// Bins used (n of the BIC).
    pub fn n_data(&self) -> usize {
        self.runs.iter().flat_map(|r| r.channels.iter()).map(|c| c.count.iter().filter(|&&n| n > 0).count()).sum()
    }

    /// The signals of `v` at `op`, simulated once per diagnosis ([`Memo`]).
    pub fn signals(&self, v: &ModelVariant, op: &crate::dynamics::OperatingPoint) -> Result<std::sync::Arc<ModelSignals>, DiagnoseError> {
        self.memo.signals(self.model, v, op, self.steps_per_cycle)
    }

    /// Simulates every run with `v` and compares: per run the comparison, or why the
    /// model could not be compared there.
    pub fn run_fits(&self, v: &ModelVariant, keep: bool) -> Vec<Result<RunFit, DiagnoseError>> {
        self.runs
            .par_iter()
            .enumerate()
            .map(|(i, r)| {
                let sig = self.signals(v, &r.op)?;
                compare_run(r, &sig, self.eps, keep, self.entry_hints.get(i).copied().flatten(), self.phase)
                    .ok_or_else(|| DiagnoseError::NoSteadyState { run: r.file.clone() })
            })
            .collect()
    }

    /// Simulates every run with `v` and compares; an error when a run cannot be
    /// simulated or compared.
    pub fn evaluate(&self, v: &ModelVariant, keep: bool) -> Result<Evaluation, DiagnoseError> {
        let fits = self.run_fits(v, keep).into_iter().collect::<Result<Vec<RunFit>, _>>()?;
        let chi2 = fits.iter().map(|f| f.chi2).sum::<f64>();
        if !chi2.is_finite() {
            return Err(DiagnoseError::Simulation { message: "the misfit χ² of the model variant is not finite".into() });
        }
        let gap = overall_gap(self.runs, &fits);
        let gap_channels = channel_gap(self.runs, &fits);
        Ok(Evaluation { fits, chi2, gap, gap_channels })
    }

    /// The same problem with the mesh phase estimated by `phase`.
    pub fn with_phase(&self, phase: PhaseEstimate) -> Problem<'a> {
        Problem { entry_hints: self.entry_hints.clone(), phase, ..*self }
    }

    /// BIC of a χ² with `k` parameters.
    pub fn bic(&self, chi2: f64, k: usize) -> f64 {
        chi2 + k as f64 * (self.n_data().max(2) as f64).ln()
    }
}

/// The Nelder–Mead cost: χ² of the candidate at transformed parameters `x` (plus the
/// calibration's, last, when `calibrate`).
#[derive(Clone, Copy)]
struct Cost<'a, 'b> {
    problem: &'a Problem<'b>,
    base: &'a ModelVariant,
    candidate: Option<&'a dyn Candidate>,
    bounds: &'a [(f64, f64)],
    calibrate: bool,
}

impl Cost<'_, '_> {
    fn params(&self, x: &[f64]) -> Vec<f64> {
        self.bounds.iter().zip(x).map(|(&(lo, hi), &xi)| logistic(xi, lo, hi)).collect()
    }

    fn variant(&self, x: &[f64]) -> ModelVariant {
        let p = self.params(x);
        let mut v = match self.candidate {
            Some(c) => c.apply(&p, self.base),
            None => self.base.clone(),
        };
        if self.calibrate {
            if let Some(&xk) = x.get(self.bounds.len()) {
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
    /// Nelder–Mead needs a finite cost everywhere. Here, and only here, a non-finite
    /// point or a run whose simulation fails counts as a large finite misfit
    /// (`FAIL_CHI2_PER_BIN` per bin of the run; `PENALTY` when the sum is not finite), so
    /// that the simplex moves away from it; everywhere else a failure is an `Err`/`None`.
    fn cost(&self, x: &Vec<f64>) -> Result<f64, argmin::core::Error> {
        /// χ² per bin of a run whose simulation fails.
        const FAIL_CHI2_PER_BIN: f64 = 1e6;
        /// Cost of a non-finite point.
        const PENALTY: f64 = 1e300;
        if x.iter().any(|v| !v.is_finite()) {
            return Ok(PENALTY);
        }
        let fits = self.problem.run_fits(&self.variant(x), false);
        let c = self
            .problem
            .runs
            .iter()
            .zip(&fits)
            .map(|(r, f)| match f {
                Ok(f) => f.chi2,
                Err(_) => r.channels.iter().map(|cd| FAIL_CHI2_PER_BIN * cd.count.iter().filter(|&&c| c > 0).count() as f64).sum(),
            })
            .sum::<f64>();
        Ok(if c.is_finite() { c } else { PENALTY })
    }
}

/// A fitted candidate (or calibration).
#[derive(Debug, Clone)]
pub struct Fitted {
    /// The fitted effect (`None`: calibration only).
    pub effect: Option<Effect>,
    /// The variant at the optimum.
    pub variant: ModelVariant,
    /// χ² at the optimum.
    pub chi2: f64,
    /// Overall gap at the optimum.
    pub gap: f64,
    /// Channel gap at the optimum ([`channel_gap`]).
    pub gap_channels: f64,
    /// BIC (k = the effect's parameters plus those already in the base).
    pub bic: f64,
    /// Cost evaluations.
    pub evaluations: u64,
}

/// Nelder–Mead stops when the standard deviation of χ² over the simplex vertices is below
/// this (χ² units): a χ² difference of 0.05 changes no decision of the diagnosis (BIC
/// margin 10, shape margin 10, interval Δχ² 3.84), and the named parameters are moved to
/// the maximum of the likelihood afterwards ([`super::interval`]'s polish).
pub const SD_TOLERANCE_CHI2: f64 = 0.05;

/// Nelder–Mead from `x0`: the best point and the cost evaluations. A solver error leaves
/// the start point (it is then evaluated like any other result).
fn nelder_mead(cost: Cost<'_, '_>, x0: Vec<f64>, step: f64, iters: u64) -> (Vec<f64>, u64) {
    let d = x0.len();
    let mut simplex = vec![x0.clone()];
    for i in 0..d {
        let mut v = x0.clone();
        v[i] += step;
        simplex.push(v);
    }
    let run = || -> Result<(Vec<f64>, u64), argmin::core::Error> {
        let solver = NelderMead::new(simplex).with_sd_tolerance(SD_TOLERANCE_CHI2)?;
        let res = Executor::new(cost, solver).configure(|s| s.max_iters(iters).counting(true)).run()?;
        let st = res.state();
        let best = st.best_param.clone().unwrap_or_else(|| x0.clone());
        let evals = st.counts.get("cost_count").copied().unwrap_or(0);
        Ok((best, evals))
    };
    run().unwrap_or((x0, 0))
}

/// Fits `candidate` on top of `base`, jointly with the mesh-stiffness calibration when
/// `calibrate`; `k_base` parameters are already in `base`. `None` when no start point
/// gives a variant that can be simulated on every run.
pub fn fit_candidate(
    problem: &Problem<'_>,
    base: &ModelVariant,
    candidate: &dyn Candidate,
    calibrate: bool,
    k_base: usize,
    iters: u64,
) -> Option<Fitted> {
    if let Some(basis) = candidate.revolution_basis() {
        return linear::fit_excitation(problem, base, candidate, basis, k_base);
    }
    let bounds = candidate.bounds(problem.model, base);
    let starts = candidate.starts(problem, base, &bounds);
    let k_eff = candidate.n_params(problem.model, base) + k_base;
    let cost = Cost { problem, base, candidate: Some(candidate), bounds: &bounds, calibrate };
    nelder_mead_fit(cost, &starts, k_eff, iters)
}

/// Fits only the mesh-stiffness calibration on top of `base`.
pub fn fit_calibration(problem: &Problem<'_>, base: &ModelVariant, iters: u64) -> Option<Fitted> {
    let cost = Cost { problem, base, candidate: None, bounds: &[], calibrate: true };
    nelder_mead_fit(cost, &[vec![]], 0, iters)
}

/// Nelder–Mead from every start (× the calibration starts); the best result that can be
/// evaluated on every run.
fn nelder_mead_fit(cost: Cost<'_, '_>, starts: &[Vec<f64>], k_eff: usize, iters: u64) -> Option<Fitted> {
    let (problem, bounds) = (cost.problem, cost.bounds);
    let kappa0 = cost.base.calibration.mesh_stiffness_scale;
    let kappa0 = if kappa0.is_finite() { kappa0.clamp(KAPPA.0 + 1e-3, KAPPA.1 - 1e-3) } else { 1.0 };
    // start the calibration both at its current value and at the nominal 1 (the
    // calibration alone may have drifted to mimic the effect); on top of a named effect
    // the calibration was refitted with it, so its current value is the only start
    let kappas: Vec<f64> = if cost.calibrate && cost.candidate.is_some() && cost.base.effects.is_empty() && (kappa0 - 1.0).abs() > 0.02 {
        vec![kappa0, 1.0]
    } else {
        vec![kappa0]
    };
    let starts: Vec<(&Vec<f64>, f64)> = starts.iter().flat_map(|p| kappas.iter().map(move |&k| (p, k))).collect();
    let results: Vec<(Vec<f64>, u64)> = starts
        .par_iter()
        .map(|&(p0, k0)| {
            let mut x0: Vec<f64> = bounds.iter().zip(p0).map(|(&(lo, hi), &p)| logit(p, lo, hi)).collect();
            if cost.calibrate {
                x0.push(logit(k0, KAPPA.0, KAPPA.1));
            }
            if x0.is_empty() {
                (x0, 1)
            } else {
                nelder_mead(cost, x0, 0.6, iters)
            }
        })
        .collect();
    let mut best: Option<Fitted> = None;
    let mut evals_total = 0;
    for (x, ev) in results {
        evals_total += ev;
        let variant = cost.variant(&x);
        let Ok(e) = problem.evaluate(&variant, false) else { continue };
        let effect = cost.candidate.map(|c| c.effect(&cost.params(&x)));
        let f = Fitted {
            effect,
            variant,
            chi2: e.chi2,
            gap: e.gap,
            gap_channels: e.gap_channels,
            bic: problem.bic(e.chi2, k_eff),
            evaluations: 0,
        };
        if best.as_ref().is_none_or(|b| f.chi2 < b.chi2) {
            best = Some(f);
        }
    }
    best.map(|b| Fitted { evaluations: evals_total, ..b })
}

/// Standard uncertainties of the physical parameters of `candidate`'s effect in `v`
/// (those of [`Candidate::fitted_params`]), from the finite-difference Hessian of χ²
/// (cov = 2 H⁻¹). `None` where not identifiable or where a perturbed variant cannot be
/// simulated.
pub fn uncertainty(problem: &Problem<'_>, v: &ModelVariant, candidate: &dyn Candidate) -> Vec<Option<f64>> {
    let Some(p) = candidate.fitted_params(problem.model, v) else { return vec![] };
    let d = p.len();
    let f = |q: &[f64]| problem.evaluate(&candidate.apply(q, v), false).ok().map(|e| e.chi2);
    let Some(hess) = hessian(&f, &p) else { return vec![None; d] };
    match hess.try_inverse() {
        Some(inv) => (0..d).map(|i| Some(2.0 * inv[(i, i)]).filter(|c| c.is_finite() && *c > 0.0).map(f64::sqrt)).collect(),
        None => vec![None; d],
    }
}

/// Central finite-difference Hessian of `f` at `p` (relative steps 1e-3); `None` when `f`
/// fails at one of the points.
fn hessian(f: &impl Fn(&[f64]) -> Option<f64>, p: &[f64]) -> Option<nalgebra::DMatrix<f64>> {
    let d = p.len();
    let h: Vec<f64> = p.iter().map(|x| 1e-3 * x.abs().max(1e-9)).collect();
    // f at p with steps s_i h_i, s_j h_j
    let at = |i: usize, si: f64, j: usize, sj: f64| {
        let mut q = p.to_vec();
        q[i] += si * h[i];
        q[j] += sj * h[j];
        f(&q)
    };
    let f0 = f(p)?;
    let mut hess = nalgebra::DMatrix::<f64>::zeros(d, d);
    for i in 0..d {
        for j in i..d {
            let val = if i == j {
                let mut a = p.to_vec();
                a[i] += h[i];
                let mut b = p.to_vec();
                b[i] -= h[i];
                (f(&a)? - 2.0 * f0 + f(&b)?) / (h[i] * h[i])
            } else {
                (at(i, 1.0, j, 1.0)? - at(i, 1.0, j, -1.0)? - at(i, -1.0, j, 1.0)? + at(i, -1.0, j, -1.0)?) / (4.0 * h[i] * h[j])
            };
            hess[(i, j)] = val;
            hess[(j, i)] = val;
        }
    }
    Some(hess)
}
