//! Linear least-squares fit of the once-per-revolution candidates (spacing error,
//! eccentricity) on the revolution-synchronous averages.
//!
//! With the linear formulation the response is linear in ε, so the response to a unit
//! excitation (computed once per run from the difference of two simulations) is the basis
//! ([`RevolutionBasis`]: one implementation per candidate).
//!
//! Every record starts at an unknown cycle of the revolution: the first run fixes the
//! origin, each further run's offset s_r is found from its own fit (circular correlation of
//! the per-tooth patterns, or the phase difference), then all runs are fitted jointly. The
//! mesh-stiffness calibration is kept from `base`. The result is evaluated by the full
//! simulation of the fitted variant (not by the linearisation).

use super::candidates::Candidate;
use super::candidates::Effect;
use super::compare::{bin_variance, compare_run, is_tooth, model_bins, RunData};
use super::fit::{Fitted, Problem};
use super::variant::ModelVariant;
use rayon::prelude::*;

/// Unit amplitude of the basis excitations of the linear fits (m).
pub const UNIT_M: f64 = 1e-6;

/// The linear model of a once-per-revolution candidate.
pub trait RevolutionBasis: Sync {
    /// The unit excitations whose responses are the basis.
    fn unit_effects(&self, teeth: usize) -> Vec<Effect>;
    /// Number of columns of the joint least-squares problem.
    fn n_columns(&self, teeth: usize) -> usize;
    /// The columns of run `p` at revolution offset `s` (mesh cycles).
    fn columns(&self, p: &Prepared, s: i64, teeth: usize) -> Vec<Vec<f64>>;
    /// Revolution offset of a run with solution `x` relative to the first run's `first`.
    fn offset(&self, first: &[f64], x: &[f64], teeth: usize) -> i64;
    /// The effect of the joint least-squares solution `x` (m).
    fn solution_effect(&self, x: &[f64]) -> Effect;
}

/// `v`, or 0 when it is not finite.
pub fn finite(v: f64) -> f64 {
    if v.is_finite() {
        v
    } else {
        0.0
    }
}

/// Weighted, centred least-squares rows of one run: the residual target (data − base
/// model) and the basis responses, per used bin of every mesh-periodic channel.
pub struct RunRows {
    /// √w · (target − mean).
    target: Vec<f64>,
    /// Per bin: (channel index, bin index, √w).
    rows: Vec<(usize, usize, f64)>,
    /// Per channel: count-weighted mean over used bins (for centring a basis column).
    chans: Vec<(Vec<usize>, Vec<f64>)>,
}

/// One run prepared for the linear fit: its rows, the basis responses (per unit
/// excitation, channel and bin) and its binning.
pub struct Prepared {
    /// Least-squares rows.
    pub rows: RunRows,
    /// Basis response per unit excitation, channel and bin (per m).
    pub basis: Vec<Vec<Vec<f64>>>,
    /// Bins per mesh cycle.
    pub bpc: usize,
    /// Bins of the revolution-synchronous average.
    pub nb: usize,
}

fn run_rows(run: &RunData, base_bins: &[Vec<f64>], eps: f64) -> RunRows {
    let mut target = Vec::new();
    let mut rows = Vec::new();
    let mut chans = Vec::new();
    for (ci, cd) in run.channels.iter().enumerate() {
        if is_tooth(cd.channel) || base_bins[ci].is_empty() {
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
            let w = 1.0 / bin_variance(cd, cd.count[b], tol);
            target.push(w.sqrt() * (r[k] - m));
            rows.push((ci, b, w.sqrt()));
        }
        chans.push((used, cnt));
    }
    RunRows { target, rows, chans }
}

/// A basis column on the rows of a run: `col(ci, b)` is the model response in bin b of
/// channel ci; centred per channel like the target.
pub fn column(rr: &RunRows, col: impl Fn(usize, usize) -> f64) -> Vec<f64> {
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

/// Rows and basis of run `i` (`None` when a simulation fails).
fn prepare(problem: &Problem<'_>, base: &ModelVariant, units: &[Effect], i: usize, r: &RunData) -> Option<Prepared> {
    let sb = problem.signals(base, &r.op).ok().filter(|s| s.ok)?;
    let f = compare_run(r, &sb, problem.eps, false, problem.entry_hints.get(i).copied().flatten(), problem.phase)?;
    let u0 = f.phase_cycles + f.revolution_offset as f64;
    let base_bins: Vec<Vec<f64>> =
        r.channels.iter().map(|cd| if is_tooth(cd.channel) { vec![] } else { model_bins(cd, &sb, u0, 0) }).collect();
    let rows = run_rows(r, &base_bins, problem.eps);
    let mut basis = Vec::new();
    for u in units {
        let su = problem.signals(&base.with(u.clone()), &r.op).ok().filter(|s| s.ok)?;
        let b: Vec<Vec<f64>> = r
            .channels
            .iter()
            .enumerate()
            .map(|(ci, cd)| {
                if base_bins[ci].is_empty() {
                    return vec![];
                }
                let m = model_bins(cd, &su, u0, 0);
                m.iter().zip(&base_bins[ci]).map(|(a, b)| (a - b) / UNIT_M).collect()
            })
            .collect();
        basis.push(b);
    }
    let nb = r.channels.iter().find(|c| !is_tooth(c.channel)).map_or(0, |c| c.nbins);
    Some(Prepared { rows, basis, bpc: r.bins_per_cycle, nb })
}

/// Fits the once-per-revolution candidate `cand` (with basis `basis`) on top of `base` by
/// linear least squares on the revolution-synchronous averages; `k_base` parameters are
/// already in `base`. `None` when a run cannot be prepared (a simulation fails or the
/// records are not revolution-binned) or the fitted variant cannot be simulated.
pub fn fit_excitation(
    problem: &Problem<'_>,
    base: &ModelVariant,
    cand: &dyn Candidate,
    basis: &dyn RevolutionBasis,
    k_base: usize,
) -> Option<Fitted> {
    let teeth = problem.model.pair().pinion.teeth as usize;
    let k_eff = cand.n_params(problem.model, base) + k_base;
    let units = basis.unit_effects(teeth);
    let base_has_rev = base.effects.iter().any(|e| e.candidate().is_some_and(|c| c.revolution_basis().is_some()));
    let prepared: Vec<Option<Prepared>> = problem.runs.par_iter().enumerate().map(|(i, r)| prepare(problem, base, &units, i, r)).collect();
    let prepared: Vec<Prepared> = prepared.into_iter().flatten().collect();
    if prepared.is_empty() || prepared.iter().any(|p| p.nb != p.bpc * teeth) {
        return None;
    }
    // per-run fits at offset 0, then the offsets relative to run 0
    let solo: Vec<Vec<f64>> = prepared.par_iter().map(|p| lstsq(&basis.columns(p, 0, teeth), &p.rows.target)).collect();
    let offsets: Vec<i64> = if base_has_rev {
        // the revolution is already pinned by the base model's excitation
        vec![0; prepared.len()]
    } else {
        solo.iter().map(|x| basis.offset(&solo[0], x, teeth)).collect()
    };
    // joint fit
    let mut cols: Vec<Vec<f64>> = vec![vec![]; units.len().max(basis.n_columns(teeth))];
    let mut target = Vec::new();
    for (p, &s) in prepared.iter().zip(&offsets) {
        for (c, v) in cols.iter_mut().zip(basis.columns(p, s, teeth)) {
            c.extend(v);
        }
        target.extend_from_slice(&p.rows.target);
    }
    let x = lstsq(&cols, &target);
    let effect = basis.solution_effect(&x);
    let variant = base.with(effect.clone());
    let e = problem.evaluate(&variant, false).ok()?;
    Some(Fitted {
        effect: Some(effect),
        variant,
        chi2: e.chi2,
        gap: e.gap,
        gap_channels: e.gap_channels,
        bic: problem.bic(e.chi2, k_eff),
        evaluations: (prepared.len() * (1 + units.len())) as u64,
    })
}
