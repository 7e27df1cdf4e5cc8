//! Which friction law, once sliding friction is named (`summary.json` key `friction_law`).
//!
//! The laws of the seed (He et al. 2007, eqs. 10–13; ../shared/spec/friction-models.md)
//! are refitted one by one on top of the final model without its friction, each jointly
//! with the mesh-stiffness calibration: Coulomb (μ), smooth (μ and its sharpness φ,
//! one more parameter, so that the smooth law beats Coulomb only when the data show a
//! gradual reversal: ΔBIC > ln n), Benedict–Kelley and Xu–Kahraman (no free parameter: μ follows
//! from the config's lubricant and the contact kinematics). They are ranked by
//! BIC = χ² + k ln n (k counts every fitted parameter of the model); the chosen law
//! replaces the friction of the search, and the runner-up is given with its ΔBIC
//! (> 10: very strong evidence for the chosen law, Kass & Raftery 1995, J. Am. Stat.
//! Assoc. 90: 773–795; < 2: the data do not distinguish the two).

use super::candidates::{sliding_friction::LAWS, Effect, SlidingFriction};
use super::fit::{fit_candidate, Fitted, Problem};
use super::variant::ModelVariant;
use crate::dynamics::friction::FrictionKind;
use rayon::prelude::*;
use serde::Serialize;

/// One law's fit.
#[derive(Debug, Clone, Serialize)]
pub struct LawFit {
    /// Law name.
    pub law: String,
    /// Fitted parameters (SI), φ of the smooth law included.
    pub parameters: Vec<(String, f64)>,
    /// Calibrated mesh-stiffness scale with it.
    pub mesh_stiffness_scale: f64,
    /// χ² of the fit.
    pub chi2: f64,
    /// BIC.
    pub bic: f64,
    /// BIC − BIC of the chosen law (≥ 0).
    pub delta_bic: f64,
}

/// The law comparison (`friction_law`).
#[derive(Debug, Clone, Serialize)]
pub struct FrictionLawReport {
    /// The chosen law (lowest BIC).
    pub chosen: String,
    /// Its parameters (SI).
    pub parameters: Vec<(String, f64)>,
    /// The runner-up.
    pub runner_up: Option<String>,
    /// BIC(runner-up) − BIC(chosen).
    pub runner_up_delta_bic: Option<f64>,
    /// Every law that could be fitted, best first.
    pub laws: Vec<LawFit>,
}

/// Compares the laws on top of `v` without its friction (`k_base` parameters in it,
/// calibration included). `None` when no law can be fitted.
///
/// `current` is the search's fit: its law is refitted as well and the better of the two
/// fits kept.
pub fn select(problem: &Problem<'_>, current: &Fitted, k_base: usize, calibrate: bool, iters: u64) -> Option<(FrictionLawReport, Fitted)> {
    let v = &current.variant;
    let law_of_current = v.effects.iter().find_map(|e| match e {
        Effect::SlidingFriction(f) => Some(f.model),
        _ => None,
    });
    let base = ModelVariant {
        calibration: v.calibration,
        effects: v.effects.iter().filter(|e| e.name() != "sliding_friction").cloned().collect(),
    };
    let phi = problem.model.config.phi_per_m();
    let fits: Vec<(&SlidingFriction, Fitted)> = LAWS
        .par_iter()
        .filter_map(|l| {
            let refit = fit_candidate(problem, &base, l, calibrate, k_base, iters);
            if law_of_current != Some(l.model) {
                return refit.map(|f| (l, f));
            }
            // the search's law is refitted too (its fit may stop short of the optimum, e.g.
            // after a joint search over five parameters), and the better of the two kept,
            // so that every law is compared at its best fit
            match refit {
                Some(f) if f.chi2 < current.chi2 => Some((l, f)),
                // the search's fit carries the effect adopted last (a relief after the relief
                // choice): the law's entry is the friction effect of its variant
                _ => {
                    let own = v.effects.iter().find(|e| e.name() == "sliding_friction").cloned();
                    Some((l, Fitted { effect: own, ..current.clone() }))
                }
            }
        })
        .collect();
    let best = fits.iter().map(|(_, f)| f.bic).fold(f64::INFINITY, f64::min);
    let mut laws: Vec<(LawFit, Fitted)> = fits
        .into_iter()
        .map(|(l, f)| {
            let mut parameters = f.effect.as_ref().map(|e| e.parameters()).unwrap_or_default();
            // a smooth law at the config's φ (the search's effect, not refitted) states it
            if l.model == FrictionKind::Smooth && !parameters.iter().any(|(k, _)| k == "phi_per_m") {
                parameters.push(("phi_per_m".into(), phi));
            }
            let lf = LawFit {
                law: l.model.name().into(),
                parameters,
                mesh_stiffness_scale: f.variant.calibration.mesh_stiffness_scale,
                chi2: f.chi2,
                bic: f.bic,
                delta_bic: f.bic - best,
            };
            (lf, f)
        })
        .collect();
    laws.sort_by(|a, b| a.0.bic.total_cmp(&b.0.bic));
    let (first, fitted) = laws.first().cloned()?;
    let report = FrictionLawReport {
        chosen: first.law.clone(),
        parameters: first.parameters.clone(),
        runner_up: laws.get(1).map(|l| l.0.law.clone()),
        runner_up_delta_bic: laws.get(1).map(|l| l.0.delta_bic),
        laws: laws.into_iter().map(|l| l.0).collect(),
    };
    Some((report, fitted))
}
