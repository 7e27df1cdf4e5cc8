//! A simulated run (`gearopt simulate`) as the diagnosis effects its exported data carry
//! (`--export-measurement`).

use super::candidates::{ContactLoss, Effect, GearSide, SlidingFriction, TipRelief, TipReliefPerGear};
use crate::dynamics::friction::FrictionModel;
use crate::dynamics::Formulation;
use crate::error::{Error, Result};
use crate::study::Simulation;

impl Simulation {
    /// The effects an export of this run carries: `user` (the `--effect` list) first, then
    /// the run's own options ([`Simulation::as_effects`]: the config's friction, the relief,
    /// the formulation). A user effect that modifies the same part of the model as one of
    /// the run's options (its slot: `sliding_friction` against the config's `[friction]`,
    /// a tip relief against `--relief`) **overrides** it, and the returned notes say so
    /// (issue 26: an `--effect` is never dropped silently). Two user effects of one slot
    /// are refused.
    pub fn export_effects(&self, config: &crate::config::Config, user: Vec<Effect>) -> Result<(Vec<Effect>, Vec<String>)> {
        for (i, a) in user.iter().enumerate() {
            if let Some(b) = user[..i].iter().find(|b| b.slot() == a.slot()) {
                return Err(Error::invalid(
                    "export_measurement",
                    format!("--effect {} and --effect {} modify the same part of the model (`{}`): give one", b.name(), a.name(), a.slot()),
                ));
            }
        }
        let mut notes = Vec::new();
        let mut out = user;
        for own in self.as_effects(config)? {
            match out.iter().find(|u| u.slot() == own.slot()) {
                Some(u) => notes.push(format!(
                    "--effect {} overrides the run's own {} ({}): the export carries {}",
                    u.name(),
                    own.name(),
                    describe(&own),
                    describe(u)
                )),
                None => out.push(own),
            }
        }
        Ok((out, notes))
    }

    /// The run's own options as the diagnosis effects exported data carry: the relief as
    /// `tip_relief` (`tip_relief_per_gear` when the two gears' reliefs differ), friction as `sliding_friction`, the separation formulation as
    /// `contact_loss`. Options the effect list cannot represent exactly are refused
    /// rather than exported as something else. `config` is the run's config:
    /// the `sliding_friction` effect uses its φ, and its μ for the lubrication models
    /// (which ignore μ).
    pub fn as_effects(&self, config: &crate::config::Config) -> Result<Vec<Effect>> {
        let refuse = |m: String| Err(Error::invalid("export_measurement", m));
        let d = &self.design;
        let mut out = Vec::new();
        let same = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-12);
        match (d.pinion, d.gear) {
            (None, None) => {}
            (Some(p), Some(g)) if same(p.amount_m, g.amount_m) && same(p.length_m, g.length_m) && p.shape == g.shape => {
                out.push(TipRelief { amount_m: p.amount_m, length_m: p.length_m, side: GearSide::Both, shape: p.shape }.into())
            }
            (Some(p), None) => {
                out.push(TipRelief { amount_m: p.amount_m, length_m: p.length_m, side: GearSide::Pinion, shape: p.shape }.into())
            }
            (None, Some(g)) => {
                out.push(TipRelief { amount_m: g.amount_m, length_m: g.length_m, side: GearSide::Gear, shape: g.shape }.into())
            }
            (Some(p), Some(g)) if p.shape == g.shape => out.push(Effect::TipReliefPerGear(TipReliefPerGear {
                pinion_amount_m: p.amount_m,
                pinion_length_m: p.length_m,
                gear_amount_m: g.amount_m,
                gear_length_m: g.length_m,
                shape: p.shape,
            })),
            _ => {
                return refuse(format!(
                    "relief `{}`: the pinion and the gear relief differ in shape; a tip-relief effect has one shape",
                    d.name
                ))
            }
        }
        let mut phi = None;
        let mu = match &self.friction {
            FrictionModel::None => None,
            FrictionModel::Coulomb { mu_avg } => Some(*mu_avg),
            FrictionModel::Smooth { mu_avg, phi_per_m } => {
                // the effect carries its own φ where it is not the config's
                phi = (!same(*phi_per_m, config.phi_per_m())).then_some(*phi_per_m);
                Some(*mu_avg)
            }
            // these laws have no μ_avg input: the effect carries the config's (unused) μ, or 0
            FrictionModel::BenedictKelley { .. } | FrictionModel::XuKahraman { .. } | FrictionModel::CoulombBkAverage { .. } => {
                Some(config.friction.as_ref().map_or(0.0, |f| f.mu))
            }
        };
        if let Some(mu) = mu {
            out.push(SlidingFriction { model: self.friction.kind(), mu, phi_per_m: phi }.into());
        }
        if self.formulation == Formulation::Separation {
            out.push(ContactLoss {}.into());
        }
        Ok(out)
    }
}

/// An effect and its parameters in words (SI values with their units in the names).
fn describe(e: &Effect) -> String {
    let mut parts: Vec<String> =
        e.params().labels().into_iter().map(|(k, v)| format!("{k} {}", v.as_str().map_or(v.to_string(), String::from))).collect();
    parts.extend(e.parameters().into_iter().map(|(k, v)| format!("{k} {v}")));
    if parts.is_empty() {
        e.name().to_string()
    } else {
        format!("{} {}", e.name(), parts.join(", "))
    }
}
