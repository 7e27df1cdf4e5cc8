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
    /// Every law that could be fitted and is ranked, best first.
    pub laws: Vec<LawFit>,
    /// A smooth-law fit left out of the ranking because its φ is beyond the model's
    /// resolution ([`phi_resolution_limit`]), with the reason.
    pub not_ranked: Option<String>,
}

/// Full width of the smooth law's reversal from −0.9 μ to +0.9 μ in units of 1/φ:
/// (2/π)[arctan u + u/(1 + u²)] = 0.9 at u ≈ 1.33 (eq. 13, [`crate::dynamics::friction::laws::smooth_mu`]).
pub const SMOOTH_REVERSAL_WIDTH: f64 = 2.66;

/// The sharpest smooth law the dynamic model resolves (1/m): a reversal whose full width
/// [`SMOOTH_REVERSAL_WIDTH`]/φ is one integration step along the path of contact,
/// p_b / steps_per_cycle (p_b = 2π r_b / z, the base pitch: one mesh cycle). A sharper φ
/// only moves Coulomb's sign change within one step (a sub-step shift of the reversal,
/// a model-form difference between implementations), so such a smooth fit is not told
/// from Coulomb (eq. 10) and is not ranked.
pub fn phi_resolution_limit(pair: &crate::geometry::GearPair, steps_per_cycle: usize) -> f64 {
    let pb = 2.0 * std::f64::consts::PI * pair.pinion.base_radius_m / f64::from(pair.pinion.teeth.max(1));
    SMOOTH_REVERSAL_WIDTH * steps_per_cycle.max(1) as f64 / pb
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
    // a smooth fit sharper than the model resolves is Coulomb's sign change moved within a step
    let limit = phi_resolution_limit(problem.model.pair(), problem.steps_per_cycle);
    let sharp = |f: &Fitted| match &f.effect {
        Some(Effect::SlidingFriction(SlidingFriction { model: FrictionKind::Smooth, phi_per_m: Some(p), .. })) => {
            (*p >= limit).then_some(*p)
        }
        _ => None,
    };
    let mut not_ranked = None;
    let fits: Vec<(&SlidingFriction, Fitted)> = fits
        .into_iter()
        .filter(|(_, f)| match sharp(f) {
            Some(p) => {
                not_ranked = Some(format!(
                    "smooth law not ranked: its fitted φ = {p:.0} 1/m is beyond the model's resolution ({limit:.0} 1/m: a reversal narrower than one integration step along the path), i.e. Coulomb's reversal moved within a step"
                ));
                false
            }
            None => true,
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
        not_ranked,
    };
    Some((report, fitted))
}
