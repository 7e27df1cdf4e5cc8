//! Bearing stiffness scales along and off the line of action (both gears).

use super::{bad, find, has_friction, Args, Build, Candidate, Effect, EffectKind, EffectParams};
use crate::model::PairModel;
use crate::diagnose::fit::Problem;
use crate::diagnose::variant::ModelVariant;
use crate::diagnose::DiagnoseError;
use serde::{Deserialize, Serialize};

/// Bearing stiffness scales along and off the line of action (both gears) of the
/// config's rig. As a candidate: without friction in the base model the OLOA side
/// carries no signal, and one common scale (LOA = OLOA) is fitted.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BearingStiffness {
    /// Scale of the LOA bearing stiffness.
    pub loa_scale: f64,
    /// Scale of the OLOA bearing stiffness.
    pub oloa_scale: f64,
}

impl BearingStiffness {
    /// The registered candidate.
    pub const CANDIDATE: BearingStiffness = BearingStiffness { loa_scale: 1.0, oloa_scale: 1.0 };
}

impl EffectParams for BearingStiffness {
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![("loa_scale".into(), self.loa_scale), ("oloa_scale".into(), self.oloa_scale)]
    }
    fn check(&self) -> Result<(), String> {
        for (n, v) in [("loa", self.loa_scale), ("oloa", self.oloa_scale)] {
            if !(v.is_finite() && v > 0.01 && v < 100.0) {
                return bad(n, format!("scale must be within 0.01…100, got {v}"));
            }
        }
        Ok(())
    }
    fn apply(&self, model: &PairModel, b: &mut Build) -> Result<(), String> {
        let (nominal, rig) = (&model.config.rig, &mut b.rig);
        rig.k_pinion_loa = nominal.k_pinion_loa * self.loa_scale;
        rig.k_gear_loa = nominal.k_gear_loa * self.loa_scale;
        rig.k_pinion_oloa = nominal.k_pinion_oloa * self.oloa_scale;
        rig.k_gear_oloa = nominal.k_gear_oloa * self.oloa_scale;
        Ok(())
    }
}

impl EffectKind for BearingStiffness {
    const NAME: &'static str = "bearing_stiffness";
    const KEYS: &'static [&'static str] = &["loa", "oloa", "scale"];
    fn parse(a: &Args<'_>) -> Result<Self, DiagnoseError> {
        let both = a.number("scale")?;
        Ok(BearingStiffness {
            loa_scale: a.number("loa")?.or(both).unwrap_or(1.0),
            oloa_scale: a.number("oloa")?.or(both).unwrap_or(1.0),
        })
    }
}

impl Candidate for BearingStiffness {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn bounds(&self, _: &PairModel, base: &ModelVariant) -> Vec<(f64, f64)> {
        if has_friction(base) {
            vec![(0.1, 10.0), (0.1, 10.0)]
        } else {
            vec![(0.1, 10.0)]
        }
    }
    fn starts(&self, _: &Problem<'_>, base: &ModelVariant, _: &[(f64, f64)]) -> Vec<Vec<f64>> {
        if has_friction(base) {
            vec![vec![0.6, 0.6], vec![2.0, 2.0], vec![0.5, 2.0], vec![2.0, 0.5]]
        } else {
            vec![vec![0.5], vec![2.0]]
        }
    }
    /// One parameter: LOA and OLOA tied.
    fn effect(&self, p: &[f64]) -> Effect {
        Effect::BearingStiffness(BearingStiffness { loa_scale: p[0], oloa_scale: *p.get(1).unwrap_or(&p[0]) })
    }
    fn fitted_params(&self, _: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        let b = find(v, |e| match e {
            Effect::BearingStiffness(b) => Some(b),
            _ => None,
        })?;
        Some(if has_friction(v) { vec![b.loa_scale, b.oloa_scale] } else { vec![b.loa_scale] })
    }
}
