//! After the search (steps 4–5 of the workflow in [`super`]): the friction law and the
//! relief model chosen by BIC, the intervals of the named effects, the relief's profile
//! chart and the summary's parameter map.

use super::candidates::Effect;
use super::fit::{Fitted, Problem};
use super::summary::{CandidateResult, DiagnoseOptions, NamedEffect, ParameterEstimate};
use super::{fit, interval, law, naming, relief};
use crate::model::PairModel;
use crate::study::Progress;

/// The friction law by BIC, when sliding friction is named: the named effect becomes the
/// chosen law's fit.
/// `label` heads the evidence line.
pub(super) fn choose_friction_law(
    problem: &Problem<'_>,
    opts: &DiagnoseOptions,
    st: &mut Outcome,
    label: &str,
) -> Option<law::FrictionLawReport> {
    let i = st.named.iter().position(|n| n.name == "sliding_friction")?;
    let k_fric = st.named[i].parameters.len();
    let (rep, fitted) = law::select(problem, &st.current, st.k_used - k_fric, opts.calibrate, opts.max_iters)?;
    let effect = fitted.effect.clone()?;
    st.evidence.push(format!(
        "{label}: {}{}",
        rep.chosen,
        match (&rep.runner_up, rep.runner_up_delta_bic) {
            (Some(r), Some(d)) => format!(" (runner-up {r}, ΔBIC {d:.1})"),
            _ => String::new(),
        }
    ));
    if let Some(n) = &rep.not_ranked {
        st.evidence.push(format!("{label}: {n}"));
    }
    st.k_used = st.k_used - k_fric + effect.parameters().len();
    st.adopt(i, effect, fitted);
    Some(rep)
}

/// The tip relief, when one is named: shared or per gear and the shape by BIC, both
/// refitted on the final model ([`relief::select`]); the named effect becomes the chosen fit.
pub(super) fn choose_relief(
    problem: &Problem<'_>,
    opts: &DiagnoseOptions,
    st: &mut Outcome,
    candidates: &[CandidateResult],
) -> Option<relief::ReliefReport> {
    let i = st.named.iter().position(|n| n.effect.slot() == "tip_relief")?;
    let k_base = st.k_used - st.named[i].parameters.len();
    let sel = relief::select(&relief::Selection {
        problem,
        current: &st.current,
        named: &st.named[i].effect,
        candidates,
        k_base,
        calibrate: opts.calibrate,
        iters: opts.max_iters,
        margin: opts.bic_margin,
    });
    let Some((rep, fitted)) = sel else {
        st.evidence.push("tip relief: the relief models could not be refitted (a simulation failed); the search's fit kept".into());
        return None;
    };
    st.evidence.push(rep.text.clone());
    if let Some(s) = &rep.shape {
        st.evidence.push(s.text.clone());
    }
    let effect = fitted.effect.clone()?;
    st.k_used = k_base + effect.parameters().len();
    st.named[i].name = effect.name().into();
    st.adopt(i, effect, fitted);
    Some(rep)
}

/// The profile chart of the named relief, its band the 95 % intervals (half-width
/// 1.96 σ; 0 where no interval was found).
pub(super) fn chart_relief(model: &PairModel, named: &[NamedEffect], rep: &mut relief::ReliefReport) {
    let Some(n) = named.iter().find(|n| n.effect.slot() == "tip_relief") else { return };
    let half = |i: usize| n.parameters.get(i).and_then(|p| p.std_error).map_or(0.0, |s| 1.96 * s);
    let h = match n.effect {
        Effect::TipReliefPerGear(_) => [(half(0), half(1)), (half(2), half(3))],
        _ => [(half(0), half(1)); 2],
    };
    rep.profile_chart = relief::profile_chart(model.pair(), &n.effect, h);
}

/// The 95 % intervals of every named effect (one after the other, each on top of the
/// others); the polished parameters replace the search's.
pub(super) fn effect_intervals(
    problem: &Problem<'_>,
    opts: &DiagnoseOptions,
    st: &mut Outcome,
    progress: &dyn Progress,
) -> serde_json::Map<String, serde_json::Value> {
    let mut out = serde_json::Map::new();
    let mut named = std::mem::take(&mut st.named);
    for n in named.iter_mut() {
        let Some(cand) = n.effect.candidate() else { continue };
        if cand.fitted_params(problem.model, &st.current.variant).is_none() {
            continue;
        }
        let res = interval::intervals(problem, &st.current.variant, cand, opts.calibrate, st.k_used);
        progress.advance();
        let Some((v, iv)) = res else {
            st.evidence.push(format!("{}: no interval (the χ² is not convex at the fit: not identifiable from these data)", n.name));
            continue;
        };
        let Ok(e) = problem.evaluate(&v, false) else { continue };
        if let Some(eff) = v.effects.iter().find(|x| x.name() == n.name) {
            n.effect = eff.clone();
        }
        for (p, x) in n.parameters.iter_mut().zip(&iv) {
            p.value = x.value;
            p.std_error = Some(x.std);
        }
        let m: serde_json::Map<String, serde_json::Value> = iv.iter().map(|x| (x.parameter.clone(), serde_json::json!(x))).collect();
        out.insert(n.name.clone(), serde_json::Value::Object(m));
        st.current = Fitted { variant: v, chi2: e.chi2, gap: e.gap, ..st.current.clone() };
    }
    st.named = named;
    out
}

/// Every named effect of the search checked on relative evidence ([`naming::evidence`]);
/// those that fail are removed from the model (κ refitted) and from the named list, and
/// returned with the gap they had reached.
pub(super) fn name_on_evidence(
    problem: &Problem<'_>,
    opts: &DiagnoseOptions,
    st: &mut Outcome,
) -> (Vec<naming::NamingEvidence>, Vec<(String, f64)>) {
    let mut out = Vec::new();
    let mut dropped: Vec<&'static str> = Vec::new();
    for n in &st.named {
        match naming::evidence(problem, opts, &st.current, n, (n.parameters.len(), st.k_used)) {
            Some((ev, _)) => {
                if !ev.named {
                    dropped.push(n.effect.slot());
                }
                st.evidence.push(ev.text.clone());
                out.push(ev);
            }
            None => st.evidence.push(format!("{}: the model without it could not be fitted; kept on the search's evidence", n.name)),
        }
    }
    if dropped.is_empty() {
        return (out, vec![]);
    }
    let partial: Vec<(String, f64)> =
        st.named.iter().filter(|n| dropped.contains(&n.effect.slot())).map(|n| (n.name.clone(), n.gap_after)).collect();
    let k_dropped: usize = st.named.iter().filter(|n| dropped.contains(&n.effect.slot())).map(|n| n.parameters.len()).sum();
    let mut base = st.current.variant.clone();
    base.effects.retain(|e| !dropped.contains(&e.slot()));
    let refit = if opts.calibrate { fit::fit_calibration(problem, &base, opts.max_iters) } else { None };
    let refit = refit.or_else(|| {
        let e = problem.evaluate(&base, false).ok()?;
        Some(Fitted {
            effect: None,
            variant: base.clone(),
            chi2: e.chi2,
            gap: e.gap,
            gap_channels: e.gap_channels,
            bic: 0.0,
            evaluations: 0,
        })
    });
    if let Some(f) = refit {
        st.k_used = st.k_used.saturating_sub(k_dropped);
        st.current = Fitted { bic: problem.bic(f.chi2, st.k_used), ..f };
        st.named.retain(|n| !dropped.contains(&n.effect.slot()));
    }
    (out, partial)
}

/// The state after the search.
pub(super) struct Outcome {
    pub(super) current: Fitted,
    pub(super) named: Vec<NamedEffect>,
    pub(super) k_used: usize,
    pub(super) evidence: Vec<String>,
}

impl Outcome {
    /// Named effect `i` becomes `effect` (the effect of the refit `fitted`), and `fitted`
    /// the current model (the friction law and the relief model chosen by BIC).
    fn adopt(&mut self, i: usize, effect: Effect, fitted: Fitted) {
        self.named[i].parameters =
            effect.parameters().into_iter().map(|(name, value)| ParameterEstimate { name, value, std_error: None }).collect();
        self.named[i].effect = effect;
        self.named[i].gap_after = fitted.gap;
        self.current = fitted;
    }
}

/// Fitted parameters by effect name: {"sliding_friction": {"model": …, "mu": 0.045, "mu_std": …}}.
pub(super) fn parameter_map(named: &[NamedEffect]) -> serde_json::Map<String, serde_json::Value> {
    let mut parameters = serde_json::Map::new();
    for n in named {
        let mut m = serde_json::Map::new();
        for (k, v) in n.effect.params().labels() {
            m.insert(k.into(), v);
        }
        for p in &n.parameters {
            m.insert(p.name.clone(), serde_json::json!(p.value));
            m.insert(format!("{}_std", p.name), serde_json::json!(p.std_error));
        }
        parameters.insert(n.name.clone(), serde_json::Value::Object(m));
    }
    parameters
}
