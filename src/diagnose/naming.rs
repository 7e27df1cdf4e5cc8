//! Naming an effect on relative evidence (issue 25), apart from the adequacy of the final
//! model ([`super::adequacy`]).
//!
//! An effect found by the search is named when, on the final model, every one of these
//! holds against the **final model without it** (its slot removed, the mesh-stiffness
//! calibration κ refitted):
//!
//! 1. it lowers the BIC by more than [`super::DiagnoseOptions::bic_margin`] and the overall
//!    gap or the channel gap ([`super::compare::channel_gap`]) by at least
//!    [`super::DiagnoseOptions::min_gap_reduction`], and the part of the gap it explains,
//!    √(gap_without² − gap_with²), is at least the model-form tolerance ε (the search's rule
//!    for telling an effect from model-form differences), unless the final model is at the
//!    noise level;
//! 2. the BIC decrease stays above the margin under two other noise models: the noise σ
//!    inflated [`NOISE_INFLATION`]× (an underestimated noise does not make the effect), and
//!    the noise of each run and channel set to the RMS residual of the final model in that
//!    channel (a model-form residual counted as noise: the effect must stand out against
//!    what remains, not only against the instrument's noise);
//! 3. its parameters, fitted on each run alone (κ held at the final model's value), agree across the runs
//!    within their intervals (95 % from the curvature of each run's χ², inflated by that
//!    run's Birge ratio when its residual is above the noise, and widened to a family-wise
//!    95 % over all comparisons by Bonferroni), when there are at least two
//!    runs and the effect has continuous parameters fitted by the nonlinear search (not the
//!    once-per-revolution linear fits).
//!
//! None of these tests compares the residual with the noise in absolute terms: two
//! implementations of one model never agree to the noise floor, and that difference is the
//! adequacy's business, not the naming's.

use super::candidates::FromStarts;
use super::compare::{bin_variance, RunData};
use super::fit::{self, Evaluation, Fitted, Problem};
use super::summary::{DiagnoseOptions, NamedEffect};
use super::variant::ModelVariant;
use rayon::prelude::*;
use serde::Serialize;

/// Factor on the noise σ of the stability test.
pub const NOISE_INFLATION: f64 = 3.0;

/// Half-width of a 95 % interval in standard deviations.
const Z95: f64 = 1.96;

/// The effect's parameters fitted on one run alone.
#[derive(Debug, Clone, Serialize)]
pub struct RunEstimate {
    /// Run file.
    pub run: String,
    /// Pinion torque (N·m).
    pub torque_nm: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
    /// (name with its SI unit suffix, value, half-width of the 95 % interval or null).
    pub parameters: Vec<(String, f64, Option<f64>)>,
}

/// The relative evidence for one effect found by the search (`summary.json` key
/// `naming`).
#[derive(Debug, Clone, Serialize)]
pub struct NamingEvidence {
    /// Effect name.
    pub effect: String,
    /// BIC of the final model without the effect minus with it (the fit's noise model).
    pub delta_bic: f64,
    /// The same with the noise σ inflated [`NOISE_INFLATION`]×.
    pub delta_bic_noise_x3: f64,
    /// The same with each channel's noise the final model's RMS residual there.
    pub delta_bic_residual_noise: f64,
    /// Overall gap without the effect.
    pub gap_without: f64,
    /// Overall gap with it (the final model).
    pub gap_with: f64,
    /// Channel gap without the effect ([`super::compare::channel_gap`]).
    pub channel_gap_without: f64,
    /// Channel gap with it.
    pub channel_gap_with: f64,
    /// The larger of 1 − gap_with / gap_without and the same of the channel gaps.
    pub gap_reduction: f64,
    /// The parameters fitted on each run alone (empty when not tested).
    pub per_run: Vec<RunEstimate>,
    /// Whether the per-run parameters agree within their 95 % intervals (null: not tested).
    pub consistent: Option<bool>,
    /// Whether the effect is named.
    pub named: bool,
    /// The evidence in words.
    pub text: String,
}

/// χ² of `e` with the fit's noise model, σ multiplied by `inflate`.
fn chi2_inflated(runs: &[RunData], e: &Evaluation, eps: f64, inflate: f64) -> f64 {
    let mut c = 0.0;
    for (r, f) in runs.iter().zip(&e.fits) {
        for (cd, cf) in r.channels.iter().zip(&f.channels) {
            let tol = (eps * cd.rms_avg).powi(2);
            for (&x, &n) in cf.residual_bins.iter().zip(&cd.count) {
                if n > 0 && x.is_finite() {
                    let v = inflate * inflate * (bin_variance(cd, n, tol) - tol) + tol;
                    c += x * x / v.max(f64::MIN_POSITIVE);
                }
            }
        }
    }
    c
}

/// χ² of `e` with each run's channel noise the mean square residual of `reference` there.
fn chi2_residual_noise(runs: &[RunData], e: &Evaluation, reference: &Evaluation) -> f64 {
    let mut c = 0.0;
    for ((r, f), g) in runs.iter().zip(&e.fits).zip(&reference.fits) {
        for ((cd, cf), cg) in r.channels.iter().zip(&f.channels).zip(&g.channels) {
            let used =
                |v: &[f64]| -> Vec<f64> { v.iter().zip(&cd.count).filter(|(x, &n)| n > 0 && x.is_finite()).map(|(x, _)| *x).collect() };
            let (own, refr) = (used(&cf.residual_bins), used(&cg.residual_bins));
            let v = refr.iter().map(|x| x * x).sum::<f64>() / refr.len().max(1) as f64;
            let v = v.max(f64::MIN_POSITIVE);
            c += own.iter().map(|x| x * x / v).sum::<f64>();
        }
    }
    c
}

/// The final model without the effect of `slot`, κ refitted (or evaluated as is without
/// calibration).
fn without(problem: &Problem<'_>, v: &ModelVariant, slot: &str, calibrate: bool, iters: u64) -> Option<Fitted> {
    let mut base = v.clone();
    base.effects.retain(|e| e.slot() != slot);
    if calibrate {
        return fit::fit_calibration(problem, &base, iters);
    }
    let e = problem.evaluate(&base, false).ok()?;
    Some(Fitted { effect: None, variant: base, chi2: e.chi2, gap: e.gap, gap_channels: e.gap_channels, bic: 0.0, evaluations: 0 })
}

/// The effect's parameters fitted on each run alone, from the joint fit, on `base` (the
/// final model without it); empty when the effect has no such parameters or is fitted
/// linearly.
fn per_run(problem: &Problem<'_>, v: &ModelVariant, base: &ModelVariant, n: &NamedEffect, opts: &DiagnoseOptions) -> Vec<RunEstimate> {
    let Some(cand) = n.effect.candidate() else { return vec![] };
    if cand.revolution_basis().is_some() || problem.runs.len() < 2 {
        return vec![];
    }
    let Some(p0) = cand.fitted_params(problem.model, v).filter(|p| !p.is_empty()) else { return vec![] };
    let names: Vec<String> = n.parameters.iter().map(|p| p.name.clone()).collect();
    (0..problem.runs.len())
        .into_par_iter()
        .filter_map(|i| {
            let sub = Problem {
                runs: &problem.runs[i..=i],
                entry_hints: problem.entry_hints.get(i).map(|h| vec![*h]).unwrap_or_default(),
                ..*problem
            };
            let start = FromStarts { inner: cand, starts: vec![p0.clone()] };
            // κ held at the joint fit's value: on one run a relief and κ trade off (a relief
            // looks like a stiffer mesh), the calibration is a property of the pair
            let f = fit::fit_candidate(&sub, base, &start, false, 0, opts.max_iters)?;
            let p = cand.fitted_params(problem.model, &f.variant)?;
            let e = sub.evaluate(&f.variant, false).ok()?;
            let (chi2, _, dof, _) = super::gof::statistics(sub.runs, &e, p.len());
            let birge = (chi2 / dof as f64).max(1.0).sqrt();
            let unc = fit::uncertainty(&sub, &f.variant, cand);
            let r = &sub.runs[0];
            let parameters = p
                .iter()
                .enumerate()
                .map(|(j, &x)| (names.get(j).cloned().unwrap_or_default(), x, unc.get(j).copied().flatten().map(|s| Z95 * s * birge)))
                .collect();
            Some(RunEstimate { run: r.file.clone(), torque_nm: r.torque_nm, speed_rpm: r.speed_rpm, parameters })
        })
        .collect()
}

/// Standard normal quantile Φ⁻¹(p), 0 < p < 1 (Acklam's rational approximation, relative
/// error < 1.2·10⁻⁹).
fn normal_quantile(p: f64) -> f64 {
    const A: [f64; 6] =
        [-3.969683028665376e1, 2.209460984245205e2, -2.759285104469687e2, 1.38357751867269e2, -3.066479806614716e1, 2.506628277459239];
    const B: [f64; 5] = [-5.447609879822406e1, 1.615858368580409e2, -1.556989798598866e2, 6.680131188771972e1, -1.328068155288572e1];
    const C: [f64; 6] =
        [-7.784894002430293e-3, -3.223964580411365e-1, -2.400758277161838, -2.549732539343734, 4.374664141464968, 2.938163982698783];
    const D: [f64; 4] = [7.784695709041462e-3, 3.224671290700398e-1, 2.445134137142996, 3.754408661907416];
    let tail = |q: f64| {
        let q = (-2.0 * q.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5]) / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    };
    if p < 0.02425 {
        tail(p)
    } else if p > 1.0 - 0.02425 {
        -tail(1.0 - p)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    }
}

/// Whether the per-run estimates agree: for every parameter with an interval in both runs
/// of every pair of runs, the two intervals overlap, each widened from 95 % to the
/// Bonferroni level of all m comparisons (pairs × parameters: a family-wise 95 %, z =
/// Φ⁻¹(1 − 0.025/m)); null with fewer than two runs estimated.
fn consistent(est: &[RunEstimate]) -> Option<bool> {
    if est.len() < 2 {
        return None;
    }
    let np = est[0].parameters.len();
    let m = (np * est.len() * (est.len() - 1) / 2).max(1);
    let widen = normal_quantile(1.0 - 0.025 / m as f64) / Z95;
    let mut ok = true;
    for j in 0..np {
        for a in 0..est.len() {
            for b in a + 1..est.len() {
                let (Some(pa), Some(pb)) = (est[a].parameters.get(j), est[b].parameters.get(j)) else { continue };
                if let (Some(ha), Some(hb)) = (pa.2, pb.2) {
                    ok &= (pa.1 - pb.1).abs() <= widen * (ha + hb);
                }
            }
        }
    }
    Some(ok)
}

/// The evidence for named effect `n` of the final model `current` (`k_eff` its
/// parameters), and the model without it.
pub fn evidence(
    problem: &Problem<'_>,
    opts: &DiagnoseOptions,
    current: &Fitted,
    n: &NamedEffect,
    (k_eff, k_total): (usize, usize),
) -> Option<(NamingEvidence, Fitted)> {
    let w = without(problem, &current.variant, n.effect.slot(), opts.calibrate, opts.max_iters)?;
    let (with_e, without_e) = (problem.evaluate(&current.variant, false).ok()?, problem.evaluate(&w.variant, false).ok()?);
    let penalty = k_eff as f64 * (problem.n_data().max(2) as f64).ln();
    let d = |a: f64, b: f64| a - b - penalty;
    let runs = problem.runs;
    let delta_bic = d(without_e.chi2, with_e.chi2);
    let delta_bic_noise_x3 =
        d(chi2_inflated(runs, &without_e, problem.eps, NOISE_INFLATION), chi2_inflated(runs, &with_e, problem.eps, NOISE_INFLATION));
    let delta_bic_residual_noise = d(chi2_residual_noise(runs, &without_e, &with_e), chi2_residual_noise(runs, &with_e, &with_e));
    let reduction = |with: f64, without: f64| 1.0 - with / without.max(f64::MIN_POSITIVE);
    let gap_reduction = reduction(with_e.gap, without_e.gap).max(reduction(with_e.gap_channels, without_e.gap_channels));
    let run_base = ModelVariant { calibration: current.variant.calibration, ..w.variant.clone() };
    let per_run = per_run(problem, &current.variant, &run_base, n, opts);
    let consistent = consistent(&per_run);
    let m = opts.bic_margin;
    let mut fails = Vec::new();
    if delta_bic <= m {
        fails.push(format!("ΔBIC {delta_bic:.1} ≤ {m:.1}"));
    }
    // the part of the gap it explains must exceed the model-form tolerance ε (the search's
    // rule), unless the final model is at the noise level
    let part = |before: f64, after: f64| (before.powi(2) - after.powi(2)).max(0.0).sqrt();
    let explained = part(without_e.gap, with_e.gap).max(part(without_e.gap_channels, with_e.gap_channels));
    if explained < opts.model_tolerance && !super::gof::at_noise_level(runs, &with_e, k_total) {
        fails.push(format!("it explains a gap of {explained:.4} < the model-form tolerance ε = {:.3}", opts.model_tolerance));
    }
    if gap_reduction < opts.min_gap_reduction {
        fails.push(format!("gap reduced by {:.0} % < {:.0} %", 100.0 * gap_reduction, 100.0 * opts.min_gap_reduction));
    }
    if delta_bic_noise_x3 <= m {
        fails.push(format!("ΔBIC {delta_bic_noise_x3:.1} ≤ {m:.1} with the noise ×{NOISE_INFLATION}"));
    }
    if delta_bic_residual_noise <= m {
        fails.push(format!("ΔBIC {delta_bic_residual_noise:.1} ≤ {m:.1} with the residual as the noise"));
    }
    if consistent == Some(false) {
        fails.push("its parameters fitted run by run disagree beyond their 95 % intervals".into());
    }
    let named = fails.is_empty();
    let runs_text = per_run_text(&per_run);
    let text = format!(
        "{}: {} — against the model without it ΔBIC {delta_bic:.1} (noise ×{NOISE_INFLATION}: {delta_bic_noise_x3:.1}; residual as noise: {delta_bic_residual_noise:.1}), gap {:.4} → {:.4}, channel gap {:.4} → {:.4} (reduced by {:.0} %){runs_text}{}",
        n.name,
        if named { "named" } else { "not named" },
        without_e.gap,
        with_e.gap,
        without_e.gap_channels,
        with_e.gap_channels,
        100.0 * gap_reduction,
        if named { String::new() } else { format!("; fails: {}", fails.join(", ")) }
    );
    let ev = NamingEvidence {
        effect: n.name.clone(),
        delta_bic,
        delta_bic_noise_x3,
        delta_bic_residual_noise,
        gap_without: without_e.gap,
        gap_with: with_e.gap,
        channel_gap_without: without_e.gap_channels,
        channel_gap_with: with_e.gap_channels,
        gap_reduction,
        per_run,
        consistent,
        named,
        text,
    };
    Some((ev, w))
}

/// The per-run estimates in words.
fn per_run_text(est: &[RunEstimate]) -> String {
    if est.is_empty() {
        return String::new();
    }
    let runs: Vec<String> = est
        .iter()
        .map(|e| {
            let p: Vec<String> = e
                .parameters
                .iter()
                .map(|(n, v, h)| match h {
                    Some(h) => format!("{n} {v:.4e} ± {h:.1e}"),
                    None => format!("{n} {v:.4e}"),
                })
                .collect();
            format!("{} ({:.0} N·m, {:.0} rpm) {}", e.run, e.torque_nm, e.speed_rpm, p.join(", "))
        })
        .collect();
    format!("; run by run: {}", runs.join("; "))
}

#[cfg(test)]
mod tests {
    #[test]
    fn normal_quantile_matches_tables() {
        for (p, z) in [(0.975, 1.959964), (0.5, 0.0), (0.995, 2.575829), (0.025, -1.959964), (0.999, 3.090232), (1e-4, -3.719016)] {
            assert!((super::normal_quantile(p) - z).abs() < 1e-5, "{p}: {}", super::normal_quantile(p));
        }
    }
}
