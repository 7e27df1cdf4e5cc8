//! 95 % intervals of the parameters of a named effect from the residuals as they are
//! (`summary.json` key `intervals`).
//!
//! The objective is χ²_noise(q) = Σ r_b² n_b / σ² ([`super::gof`]) over the effect's
//! parameters and the mesh-stiffness calibration κ jointly, q = (p, κ). From the central
//! finite-difference gradient g and Hessian H at the fit:
//!
//! 1. **Polish.** The Nelder–Mead optimum of the search (tolerance-weighted misfit, few
//!    iterations) is moved by one Newton step −H⁻¹ g (halved until χ²_noise decreases),
//!    so that the interval is centred on the maximum-likelihood point.
//! 2. **Inflation.** When the fit is poor — the residual fails the goodness-of-fit test
//!    against the noise ([`gof`]: χ²_min/ν above its limit) — the noise does not account
//!    for the residual: χ² is divided by the Birge ratio s = χ²_min/ν (Birge 1932, Phys.
//!    Rev. 40: 207; the residual variance estimated from the residuals themselves). At the
//!    noise level s = 1 ([`birge`]): σ is itself estimated from the residual samples
//!    ([`gof::set_noise_from_residual`], within a few % of the export's true noise, see
//!    tests/diagnose_coverage.rs), and the mesh phase of each run is at its
//!    maximum-likelihood value in every evaluation of this stage (profiled out,
//!    [`super::compare::PhaseEstimate`]), so χ²_min/ν ≈ 1 (0.88–1.16 over the 60 coverage
//!    draws) and the intervals are the plain profile-likelihood ones.
//! 3. **Profile likelihood.** Each end of the interval of parameter i is where the
//!    profile Δχ²/s reaches 3.84 (χ²₁ at 95 %), searched along the profile ridge of the
//!    quadratic model (the other parameters at their conditional optimum, direction
//!    H⁻¹e_i) with up to [`PROFILE_STEPS`] rescalings t ← t √(3.84 s / Δχ²) on the actual
//!    χ²_noise, so a flatter or steeper χ² than the quadratic one widens or narrows that
//!    side. The ends are clamped to the candidate's bounds.
//!
//! The standard uncertainty reported beside the value is the half-width / 1.96.

use super::candidates::Candidate;
use super::fit::{Problem, KAPPA};
use super::gof;
use super::variant::{Calibration, ModelVariant};
use rayon::prelude::*;
use serde::Serialize;

/// Rescalings of each profile end.
pub const PROFILE_STEPS: usize = 3;
/// Δχ² of a 95 % interval of one parameter (χ² with one degree of freedom).
pub const DELTA_CHI2_95: f64 = 3.841_458_820_694_124;
/// Relative finite-difference step of the gradient and Hessian.
const REL_STEP: f64 = 1e-2;

/// The 95 % interval of one parameter.
#[derive(Debug, Clone, Serialize)]
pub struct Interval {
    /// Parameter name (SI unit in the suffix).
    pub parameter: String,
    /// Value (after the polish).
    pub value: f64,
    /// Lower end.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Standard uncertainty (half-width / 1.96).
    pub std: f64,
    /// Birge ratio s applied (1 when the fit is at the noise level).
    pub inflation: f64,
    /// How the interval was found.
    pub method: &'static str,
}

/// χ²_noise of `candidate` at `q` (its parameters, then κ when `calibrate`) on top of `v`.
struct Objective<'a, 'b> {
    problem: &'a Problem<'b>,
    v: &'a ModelVariant,
    candidate: &'a dyn Candidate,
    calibrate: bool,
    k_params: usize,
}

impl Objective<'_, '_> {
    fn variant(&self, q: &[f64]) -> ModelVariant {
        let d = q.len() - usize::from(self.calibrate);
        let mut w = self.candidate.apply(&q[..d], self.v);
        if self.calibrate {
            w.calibration = Calibration { mesh_stiffness_scale: q[d] };
        }
        w
    }
    /// χ²_noise, ν and the largest χ²/ν at the noise level ([`gof::statistics`]).
    fn eval(&self, q: &[f64]) -> Option<(f64, usize, f64)> {
        let e = self.problem.evaluate(&self.variant(q), false).ok()?;
        let (c, _, dof, limit) = gof::statistics(self.problem.runs, &e, self.k_params);
        c.is_finite().then_some((c, dof, limit))
    }
}

/// Central-difference gradient and Hessian of `f` at `q` with steps `h`; `None` when
/// `f` fails at one of the points (the points are evaluated in parallel).
fn derivatives(f: &(impl Fn(&[f64]) -> Option<f64> + Sync), q: &[f64], h: &[f64]) -> Option<(f64, Vec<f64>, nalgebra::DMatrix<f64>)> {
    let d = q.len();
    let mut pts: Vec<Vec<f64>> = vec![q.to_vec()];
    let shifted = |moves: &[(usize, f64)]| {
        let mut p = q.to_vec();
        moves.iter().for_each(|&(i, s)| p[i] += s * h[i]);
        p
    };
    for i in 0..d {
        pts.push(shifted(&[(i, 1.0)]));
        pts.push(shifted(&[(i, -1.0)]));
    }
    for i in 0..d {
        for j in i + 1..d {
            for (si, sj) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                pts.push(shifted(&[(i, si), (j, sj)]));
            }
        }
    }
    let vals: Vec<Option<f64>> = pts.par_iter().map(|p| f(p)).collect();
    let vals: Vec<f64> = vals.into_iter().collect::<Option<Vec<f64>>>()?;
    let f0 = vals[0];
    let mut g = vec![0.0; d];
    let mut hess = nalgebra::DMatrix::<f64>::zeros(d, d);
    for i in 0..d {
        let (fp, fm) = (vals[1 + 2 * i], vals[2 + 2 * i]);
        g[i] = (fp - fm) / (2.0 * h[i]);
        hess[(i, i)] = (fp - 2.0 * f0 + fm) / (h[i] * h[i]);
    }
    let mut k = 1 + 2 * d;
    for i in 0..d {
        for j in i + 1..d {
            let v = (vals[k] - vals[k + 1] - vals[k + 2] + vals[k + 3]) / (4.0 * h[i] * h[j]);
            hess[(i, j)] = v;
            hess[(j, i)] = v;
            k += 4;
        }
    }
    Some((f0, g, hess))
}

/// Bounds of q (the candidate's, then κ's).
fn q_bounds(o: &Objective<'_, '_>) -> Vec<(f64, f64)> {
    let mut b = o.candidate.bounds(o.problem.model, o.v);
    if o.calibrate {
        b.push(KAPPA);
    }
    b
}

fn clamp_to(q: &mut [f64], b: &[(f64, f64)]) {
    for (x, &(lo, hi)) in q.iter_mut().zip(b) {
        *x = x.clamp(lo, hi);
    }
}

/// One Newton step from `q` (halved until χ² decreases, at most 4 tries).
fn polish(o: &Objective<'_, '_>, q: &[f64], f0: f64, g: &[f64], inv: &nalgebra::DMatrix<f64>, b: &[(f64, f64)]) -> (Vec<f64>, f64) {
    let step: Vec<f64> = (0..q.len()).map(|i| -(0..q.len()).map(|j| inv[(i, j)] * g[j]).sum::<f64>()).collect();
    let mut t = 1.0;
    for _ in 0..4 {
        let mut p: Vec<f64> = q.iter().zip(&step).map(|(x, s)| x + t * s).collect();
        clamp_to(&mut p, b);
        if let Some((c, _, _)) = o.eval(&p) {
            if c < f0 {
                return (p, c);
            }
        }
        t *= 0.5;
    }
    (q.to_vec(), f0)
}

/// The fit the profile starts from: the parameters, their χ², bounds and the Δχ² of the
/// interval's ends.
struct Centre<'a> {
    q: &'a [f64],
    f: f64,
    bounds: &'a [(f64, f64)],
    target: f64,
}

/// One end of the profile interval of parameter `i`, from the centre along the ridge
/// direction `u` (u_i = 1), starting at the quadratic end `t0` (its sign gives the side).
fn profile_end(o: &Objective<'_, '_>, c: &Centre<'_>, u: &[f64], t0: f64, i: usize) -> f64 {
    let mut t = t0;
    let at = |t: f64| {
        let mut p: Vec<f64> = c.q.iter().zip(u).map(|(x, ui)| x + t * ui).collect();
        clamp_to(&mut p, c.bounds);
        p
    };
    for _ in 0..PROFILE_STEPS {
        let p = at(t);
        let Some((chi2, _, _)) = o.eval(&p) else { break };
        let dc = chi2 - c.f;
        if !(dc.is_finite() && dc > 0.0) {
            t *= 2.0;
            continue;
        }
        let next = t * (c.target / dc).sqrt();
        if ((next - t) / t).abs() < 0.05 {
            t = next;
            break;
        }
        t = t.signum() * next.abs().clamp(t.abs() / 4.0, 4.0 * t.abs());
    }
    at(t)[i]
}

/// The inflation of Δχ²: the Birge ratio s = χ²_min/ν when the residual fails the noise
/// test of [`gof`] (χ²/ν above its `limit`: the noise does not account for the residual),
/// else 1 (a χ²/ν within the test's scatter is the noise itself; inflating by it would
/// widen every interval by the chance excess of the noise, √(χ²/ν) ≈ 1 ± √(1/(2ν))).
pub fn birge(chi2: f64, dof: usize, limit: f64) -> f64 {
    let r = chi2 / dof.max(1) as f64;
    if r.is_finite() && r > limit {
        r
    } else {
        1.0
    }
}

/// The polished variant and the 95 % intervals of `candidate`'s parameters in `v`
/// (`k_params` fitted parameters in all). `None` when a derivative point cannot be
/// simulated or the Hessian is not positive definite (the parameters are then not
/// identifiable from these data).
pub fn intervals(
    problem: &Problem<'_>,
    v: &ModelVariant,
    candidate: &dyn Candidate,
    calibrate: bool,
    k_params: usize,
) -> Option<(ModelVariant, Vec<Interval>)> {
    let p = candidate.fitted_params(problem.model, v)?;
    let o = Objective { problem, v, candidate, calibrate, k_params };
    let mut q = p.clone();
    if calibrate {
        q.push(v.calibration.mesh_stiffness_scale);
    }
    let b = q_bounds(&o);
    let h: Vec<f64> = q.iter().zip(&b).map(|(x, &(lo, hi))| (REL_STEP * x.abs()).max(1e-4 * (hi - lo))).collect();
    let f = |x: &[f64]| o.eval(x).map(|r| r.0);
    let (f0, g, hess) = derivatives(&f, &q, &h)?;
    let chol = hess.clone().cholesky()?;
    let inv = chol.inverse();
    let (q, fmin) = polish(&o, &q, f0, &g, &inv, &b);
    let s = o.eval(&q).map_or(1.0, |(_, dof, limit)| birge(fmin, dof, limit));
    let target = DELTA_CHI2_95 * s;
    let names = candidate.effect(&q[..p.len()]).parameters();
    let ends: Vec<(usize, f64, f64)> = (0..p.len())
        .into_par_iter()
        .map(|i| {
            let u: Vec<f64> = (0..q.len()).map(|j| inv[(j, i)] / inv[(i, i)]).collect();
            let half = (2.0 * target * inv[(i, i)]).sqrt();
            let c = Centre { q: &q, f: fmin, bounds: &b, target };
            let hi = profile_end(&o, &c, &u, half, i);
            let lo = profile_end(&o, &c, &u, -half, i);
            (i, lo.min(q[i]), hi.max(q[i]))
        })
        .collect();
    let out = ends
        .into_iter()
        .map(|(i, lo, hi)| Interval {
            parameter: names.get(i).map_or(format!("p{i}"), |n| n.0.clone()),
            value: q[i],
            lo,
            hi,
            std: (hi - lo) / (2.0 * 1.959_963_985),
            inflation: s,
            method: if s > 1.0 {
                "profile likelihood (quadratic ridge), Birge-inflated: the fit is above the noise"
            } else {
                "profile likelihood (quadratic ridge)"
            },
        })
        .collect();
    Some((o.variant(&q), out))
}
