//! Joint search when greedy fails (issue 13, item 3).
//!
//! The search names one effect per round, each fitted on top of the effects named before
//! with those frozen. Two effects whose signatures overlap then mislead it: with sliding
//! friction in the data, the first round's tip relief (or the calibration κ) takes up part
//! of the friction's approach/recess asymmetry, and friction fitted on top of that biased
//! relief explains nothing more (an exported `medium` relief with the config's Coulomb
//! μ = 0.04 at 4875 rpm: relief 8–11 µm at κ ≈ 1.6 instead of 19.3 µm at κ = 1). So when
//! a round names nothing while the residual is **unexplained** (above the noise and above
//! the model-form tolerance, [`super::gof::status`]), pairs of candidates are fitted
//! jointly, all their parameters together with the calibration, before the search
//! concludes:
//!
//! * the pool: the named effects (from their fitted values, refitted without being frozen)
//!   and the [`POOL_CANDIDATES`] best candidates of the failed round by BIC (from their
//!   fits of that round); once-per-revolution candidates (linear fits) are left out;
//! * first the named effects are refitted together from their values and adopted when the
//!   BIC falls by more than the margin (a better fit of what is named is not a new effect:
//!   the pairs are judged against it);
//! * the pairs: every pair of the pool with at least one new member and at most one member
//!   per model part (slot), in a fixed order (named × new, new × new), at most [`MAX_PAIRS`];
//! * starts: the members' values, and each member's own best start point on top of the
//!   other member, at its value and at its own first start on the nominal stiffness
//!   (for the tip relief: its grid scan), at most [`MAX_STARTS`];
//! * the best pair by BIC is accepted under the rules of a single effect (BIC lower by more
//!   than the margin, gap reduced by the minimum fraction, the part of the gap it explains
//!   at least the model-form tolerance ε or the residual left at the noise level); its
//!   members are named (a named member is replaced by its joint refit).
//!
//! Bounded (at most [`MAX_PAIRS`] × [`MAX_STARTS`] Nelder–Mead runs, only when a round
//! fails with an unexplained residual) and deterministic (fixed orders, no randomness).

use super::candidates::{self, CandidateRef, Joint};
use super::fit::{self, Fitted};
use super::gof;
use super::search::Search;
use super::summary::{CandidateResult, NamedEffect, ParameterEstimate};
use super::variant::ModelVariant;
use rayon::prelude::*;

/// Best candidates of the failed round that enter the pool.
pub const POOL_CANDIDATES: usize = 2;
/// Pairs fitted at most.
pub const MAX_PAIRS: usize = 6;
/// Start points of one pair at most.
pub const MAX_STARTS: usize = 5;

/// One member of a pair: a candidate, its parameters and whether it is named.
#[derive(Clone)]
struct Member {
    cand: CandidateRef,
    params: Vec<f64>,
    named: bool,
}

/// Position of a candidate's slot in the default order (the order of application).
fn order(c: CandidateRef) -> usize {
    candidates::ALL.iter().position(|k| k.slot() == c.slot()).unwrap_or(usize::MAX)
}

/// `p` resized to `n` parameters (a bearing-stiffness scale fitted without friction is
/// one scale, with friction two: the last value is repeated).
fn resized(p: &[f64], n: usize) -> Vec<f64> {
    let last = p.last().copied().unwrap_or(0.0);
    (0..n).map(|i| p.get(i).copied().unwrap_or(last)).collect()
}

impl Search<'_, '_> {
    /// The joint search of a round `round` that named nothing (`fits`: its single fits).
    /// True when a pair was accepted (the search goes on).
    pub(super) fn joint(&mut self, round: usize, fits: &[(CandidateRef, Fitted)]) -> bool {
        let (problem, opts) = (self.problem, self.opts);
        let Ok(e) = problem.evaluate(&self.current.variant, false) else { return false };
        if gof::status(problem.runs, &e, self.k_used, opts.explained_gap) != gof::FitStatus::Unexplained {
            return false;
        }
        self.refit_named(round, &self.pool(fits));
        match problem.evaluate(&self.current.variant, false) {
            Ok(e) if gof::status(problem.runs, &e, self.k_used, opts.explained_gap) == gof::FitStatus::Unexplained => {}
            _ => return false,
        }
        let pool = self.pool(fits);
        let pairs: Vec<(Member, Member)> =
            pairs(&pool).into_iter().filter(|(a, b)| !(a.named && b.named) && self.room_for(a, b)).take(MAX_PAIRS).collect();
        if pairs.is_empty() {
            return false;
        }
        let results: Vec<Option<Fitted>> = pairs
            .par_iter()
            .map(|(a, b)| {
                let f = self.fit_pair(a, b);
                self.progress.advance();
                f
            })
            .collect();
        let cur_bic = self.current.bic;
        for ((a, b), f) in pairs.iter().zip(&results) {
            if let Some(f) = f {
                self.candidates.push(CandidateResult {
                    round,
                    name: format!("{}+{}", a.cand.name(), b.cand.name()),
                    parameters: [a, b]
                        .iter()
                        .flat_map(|m| member_effect(&f.variant, m.cand.slot()).map(|e| e.parameters()).unwrap_or_default())
                        .collect(),
                    mesh_stiffness_scale: f.variant.calibration.mesh_stiffness_scale,
                    chi2: f.chi2,
                    bic: f.bic,
                    delta_bic: cur_bic - f.bic,
                    gap: f.gap,
                });
            }
        }
        let best = pairs
            .iter()
            .zip(results)
            .filter_map(|(p, f)| Some((p, f?)))
            .filter(|(_, f)| f.bic.is_finite() && cur_bic - f.bic > opts.bic_margin && self.reduces_gap(f))
            .filter(|(_, f)| self.distinguishable(f).is_ok())
            .min_by(|x, y| x.1.bic.total_cmp(&y.1.bic));
        match best {
            Some(((a, b), f)) => {
                self.accept_pair(round, a, b, f);
                true
            }
            None => {
                self.evidence.push(format!(
                    "round {round}: joint search: no pair of {} lowers the BIC by > {:.1} and the gap by ≥ {:.0} %",
                    pool.iter().map(|m| m.cand.name()).collect::<Vec<_>>().join(", "),
                    opts.bic_margin,
                    100.0 * opts.min_gap_reduction
                ));
                false
            }
        }
    }

    /// The named effects refitted together (not frozen), from their values: adopted when
    /// the BIC falls by more than the margin. A better fit of what is named is not a new
    /// effect, so a pair is then judged against it.
    fn refit_named(&mut self, round: usize, pool: &[Member]) {
        let named: Vec<&Member> = pool.iter().filter(|m| m.named).collect();
        if named.is_empty() {
            return;
        }
        let slots: Vec<&str> = named.iter().map(|m| m.cand.slot()).collect();
        let mut base = self.current.variant.clone();
        base.effects.retain(|e| !slots.contains(&e.slot()));
        let k_base = self.k_used.saturating_sub(named.iter().map(|m| m.params.len()).sum());
        let joint = Joint {
            parts: named.iter().map(|m| m.cand).collect(),
            sizes: named.iter().map(|m| m.params.len()).collect(),
            starts: vec![named.iter().flat_map(|m| m.params.clone()).collect()],
        };
        let (problem, opts) = (self.problem, self.opts);
        let Some(f) = fit::fit_candidate(problem, &base, &joint, opts.calibrate, k_base, opts.max_iters) else { return };
        self.progress.advance();
        if !(f.bic.is_finite() && self.current.bic - f.bic > opts.bic_margin) {
            return;
        }
        self.evidence.push(format!(
            "round {round}: joint search: {} refitted together (BIC {:.1} → {:.1}, gap {:.4} → {:.4})",
            slots.join(" and "),
            self.current.bic,
            f.bic,
            self.current.gap,
            f.gap
        ));
        for n in self.named.iter_mut() {
            if let Some(e) = member_effect(&f.variant, n.effect.slot()) {
                n.parameters = e.parameters().into_iter().map(|(name, value)| ParameterEstimate { name, value, std_error: None }).collect();
                n.effect = e;
                n.gap_after = f.gap;
            }
        }
        self.current = f;
    }

    /// The pool: the named effects, then the best single fits of the round.
    fn pool(&self, fits: &[(CandidateRef, Fitted)]) -> Vec<Member> {
        let mut pool: Vec<Member> = self
            .named
            .iter()
            .filter_map(|n| {
                let cand = n.effect.candidate()?;
                let params = cand.fitted_params(self.problem.model, &self.current.variant).unwrap_or_default();
                Some(Member { cand, params, named: true })
            })
            .collect();
        let mut singles: Vec<&(CandidateRef, Fitted)> =
            fits.iter().filter(|(k, f)| f.bic.is_finite() && k.revolution_basis().is_none()).collect();
        singles.sort_by(|x, y| x.1.bic.total_cmp(&y.1.bic));
        for (k, f) in singles.into_iter().take(POOL_CANDIDATES) {
            pool.push(Member { cand: *k, params: k.fitted_params(self.problem.model, &f.variant).unwrap_or_default(), named: false });
        }
        pool
    }

    /// Whether naming the pair keeps at most `max_effects` effects.
    fn room_for(&self, a: &Member, b: &Member) -> bool {
        let new = usize::from(!a.named) + usize::from(!b.named);
        new == 0 || self.named.len() + new <= self.opts.max_effects
    }

    /// The current model without the named members of a pair, and its parameter count.
    fn pair_base(&self, a: &Member, b: &Member) -> (ModelVariant, usize) {
        let slots = [a.cand.slot(), b.cand.slot()];
        let mut base = self.current.variant.clone();
        base.effects.retain(|e| !slots.contains(&e.slot()));
        let freed: usize = [a, b].iter().filter(|m| m.named).map(|m| m.params.len()).sum();
        (base, self.k_used.saturating_sub(freed))
    }

    /// Fits a pair jointly (with the calibration) on top of its base.
    fn fit_pair(&self, a: &Member, b: &Member) -> Option<Fitted> {
        let (base, k_base) = self.pair_base(a, b);
        let model = self.problem.model;
        // each member's size on top of the other at its value
        let with = |m: &Member, v: &ModelVariant| m.cand.apply(&resized(&m.params, m.cand.n_params(model, v)), v);
        let sizes = [a.cand.n_params(model, &with(b, &base)), b.cand.n_params(model, &with(a, &base))];
        let starts = self.pair_starts([a, b], sizes, &base);
        let joint = Joint { parts: vec![a.cand, b.cand], sizes: sizes.to_vec(), starts };
        fit::fit_candidate(self.problem, &base, &joint, self.opts.calibrate, k_base, self.opts.max_iters)
    }

    /// Start points of a pair: the members' values; then each member's own best start
    /// points on top of the other member, once at its value (on the current calibration)
    /// and once at its own first start point on the nominal stiffness (κ = 1: a member
    /// fitted alone may be near 0 and the calibration drifted to mimic it, as the friction
    /// and κ ≈ 1.6 beside a relief at 4875 rpm).
    fn pair_starts(&self, m: [&Member; 2], sizes: [usize; 2], base: &ModelVariant) -> Vec<Vec<f64>> {
        let (problem, model) = (self.problem, self.problem.model);
        let values = [resized(&m[0].params, sizes[0]), resized(&m[1].params, sizes[1])];
        let mut starts = vec![values.concat()];
        for i in 0..2 {
            let (own, other) = (m[i], m[1 - i]);
            let first = {
                let b = other.cand.bounds(model, base);
                other.cand.starts(problem, base, &b).into_iter().next().map(|p| resized(&p, sizes[1 - i]))
            };
            let nominal = ModelVariant { calibration: Default::default(), ..base.clone() };
            let probes = [Some((values[1 - i].clone(), base.clone())), first.map(|p| (p, nominal))];
            for (op, b) in probes.into_iter().flatten() {
                let probe = other.cand.apply(&op, &b);
                let bounds = own.cand.bounds(model, &probe);
                let s = own.cand.starts(problem, &probe, &bounds).into_iter().next().map(|p| resized(&p, sizes[i]));
                if let Some(s) = s {
                    starts.push(if i == 0 { [s, op].concat() } else { [op, s].concat() });
                }
            }
        }
        starts.dedup();
        starts.truncate(MAX_STARTS);
        starts
    }

    /// Names the members of the accepted pair (a named member is replaced by its refit).
    fn accept_pair(&mut self, round: usize, a: &Member, b: &Member, f: Fitted) {
        let delta = self.current.bic - f.bic;
        self.evidence.push(format!(
            "round {round}: joint search: {} and {} fitted jointly lower the BIC by {delta:.1}; overall gap {:.4} → {:.4}",
            a.cand.name(),
            b.cand.name(),
            self.current.gap,
            f.gap
        ));
        let (_, k_base) = self.pair_base(a, b);
        let slots = [a.cand.slot(), b.cand.slot()];
        self.named.retain(|n| !slots.contains(&n.effect.slot()));
        let mut k = k_base;
        for m in [a, b] {
            let Some(effect) = member_effect(&f.variant, m.cand.slot()) else { continue };
            let parameters: Vec<ParameterEstimate> =
                effect.parameters().into_iter().map(|(name, value)| ParameterEstimate { name, value, std_error: None }).collect();
            k += m.cand.n_params(self.problem.model, &f.variant);
            self.named.push(NamedEffect { name: effect.name().into(), effect, parameters, delta_bic: delta, gap_after: f.gap });
        }
        self.k_used = k;
        self.current = f;
    }
}

/// The effect of the model part `slot` in `v`.
fn member_effect(v: &ModelVariant, slot: &str) -> Option<super::Effect> {
    v.effects.iter().find(|e| e.slot() == slot).cloned()
}

/// The pairs of the pool in a fixed order: named × named, named × new, new × new; at most
/// one member per slot; members ordered as the default candidate list.
fn pairs(pool: &[Member]) -> Vec<(Member, Member)> {
    let mut out: Vec<(u8, Member, Member)> = Vec::new();
    for (i, a) in pool.iter().enumerate() {
        for b in &pool[i + 1..] {
            if a.cand.slot() == b.cand.slot() {
                continue;
            }
            let class = match (a.named, b.named) {
                (true, true) => 0,
                (true, false) | (false, true) => 1,
                (false, false) => 2,
            };
            let (x, y) = if order(a.cand) <= order(b.cand) { (a, b) } else { (b, a) };
            out.push((class, x.clone(), y.clone()));
        }
    }
    out.sort_by_key(|p| p.0);
    out.into_iter().map(|(_, a, b)| (a, b)).collect()
}
