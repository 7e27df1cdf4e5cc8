//! Physical plausibility of a converged steady state (issue 12 item 4).
//!
//! A periodic solution of the equations of motion is not necessarily a state of the rig.
//! Under the separation formulation (seed eq. 3 with N_i = max(0, …)) the solver can find
//! a "periodic" state in which no tooth pair touches for (almost) the whole period, with a
//! p-p DTE of kilometres: the bodies then drift apart along the line of action and the
//! model's premise (small displacements about the static mesh position, contact on the
//! fixed line of action) no longer holds. Such a state is reported as a distinct,
//! non-converged [`SteadyStatus`], never as [`SteadyStatus::Converged`]; the objective's
//! evaluator then treats the design as failed (`objective::eval`).
//!
//! The checks, in order (the first that fires is the status):
//! 1. [`SteadyStatus::ContactLoss`]: ΣN ≤ 0 (no pair in contact) for more than
//!    [`NO_CONTACT_FRACTION_LIMIT`] of the period.
//! 2. [`SteadyStatus::ImplausibleAmplitude`]: p-p DTE above the pinion's whole tooth depth
//!    h = r_a − r_f ([`DTE_PP_TOOTH_DEPTHS`] × h), or a p-p mesh or bearing force above
//!    [`FORCE_PP_LOADS`] × the transmitted load W = T_p / r_bp.

use super::{DynamicSolution, SteadyStatus};
use crate::geometry::GearPair;

/// Largest fraction of the period in which no pair may be in contact (ΣN ≤ 0) for the
/// steady state to count as converged.
///
/// Reasoning: over a periodic steady state the angular momentum of each gear returns to its
/// start, so the period mean of the mesh load balances the torque, ⟨ΣN⟩ ≈ W (friction
/// aside). If no pair touches for a fraction f of the period, the mean load while in
/// contact is W/(1 − f): f = 0.9 already means a mean contact load of 10 W delivered in
/// impacts, an order of magnitude above the dynamic factors of ISO 6336-1 (K_v ≲ 2 in the
/// main resonance) and above the single-sided impact regimes reported for spur pairs
/// (Kahraman & Singh 1990, J. Sound Vib. 142(1), dynamic load ratios of a few). Beyond it
/// the "steady state" is a drift of the bodies, not a mesh: "near-total contact loss".
pub const NO_CONTACT_FRACTION_LIMIT: f64 = 0.9;

/// Largest p-p DTE, in whole pinion tooth depths h = r_a − r_f.
///
/// Reasoning: the DTE is the relative displacement of the flanks along the line of action.
/// A swing larger than the whole tooth depth would carry the teeth past each other (or
/// out of the mesh altogether); the model assumes contact at the static positions on the
/// fixed line of action (seed eqs. 1–3), so such a result is outside its validity.
pub const DTE_PP_TOOTH_DEPTHS: f64 = 1.0;

/// Largest p-p of the total mesh load ΣN and of each bearing force, in transmitted loads
/// W = T_p / r_bp.
///
/// Reasoning: in the static state the mesh and each LOA bearing carry W. Dynamic factors
/// of spur pairs are K_v ≲ 2 (ISO 6336-1, method B, main resonance), impact regimes reach
/// a few W (Kahraman & Singh 1990); a bearing force is the support reaction of that load
/// filtered by the shaft–bearing stage. A p-p of 100 W is two orders of magnitude beyond
/// anything reported for a transmitting pair: a numerical state, not a physical one.
pub const FORCE_PP_LOADS: f64 = 100.0;

/// Fraction of the samples with ΣN ≤ 0 (no pair in contact); NaN for an empty series.
pub fn no_contact_fraction(sol: &DynamicSolution) -> f64 {
    let s = &sol.normal_load_total_n;
    if s.is_empty() {
        return f64::NAN;
    }
    s.iter().filter(|&&n| n <= 0.0).count() as f64 / s.len() as f64
}

/// The implausibility of a solution, if any (checks in the module docs), else `None`.
/// Only a solution whose series are filled is checked.
pub fn implausibility(sol: &DynamicSolution, pair: &GearPair) -> Option<SteadyStatus> {
    let f = no_contact_fraction(sol);
    if !f.is_finite() {
        return None;
    }
    if f > NO_CONTACT_FRACTION_LIMIT {
        return Some(SteadyStatus::ContactLoss { no_contact_fraction: f, limit: NO_CONTACT_FRACTION_LIMIT });
    }
    let depth = pair.pinion.tip_radius_m - pair.pinion.root_radius_m;
    let dte_bound = DTE_PP_TOOTH_DEPTHS * depth;
    let m = &sol.metrics;
    if m.dte.pp > dte_bound {
        return Some(SteadyStatus::ImplausibleAmplitude { quantity: "dte_pp_m".into(), value: m.dte.pp, bound: dte_bound });
    }
    let w = sol.operating.torque_nm / pair.pinion.base_radius_m;
    let force_bound = FORCE_PP_LOADS * w;
    let forces = [
        // keys of `study::Metric` where one exists (pinion bearings are `bearing_*`)
        ("normal_load_pp_N", m.normal_load_total.pp),
        ("bearing_loa_pp_N", m.bearing_pinion_loa.pp),
        ("bearing_oloa_pp_N", m.bearing_pinion_oloa.pp),
        ("bearing_gear_loa_pp_N", m.bearing_gear_loa.pp),
        ("bearing_gear_oloa_pp_N", m.bearing_gear_oloa.pp),
    ];
    forces.iter().find(|(_, v)| *v > force_bound).map(|(k, v)| SteadyStatus::ImplausibleAmplitude {
        quantity: (*k).into(),
        value: *v,
        bound: force_bound,
    })
}

/// `sol` with a [`SteadyStatus::Converged`] status replaced by its implausibility, if any
/// (the series and metrics are kept, for inspection; the status says they are not a state
/// of the rig).
pub fn classify(mut sol: DynamicSolution, pair: &GearPair) -> DynamicSolution {
    if sol.status.is_converged() {
        if let Some(s) = implausibility(&sol, pair) {
            sol.status = s;
        }
    }
    sol
}
