//! Mesh damping ratio ζ_m of the rig (seed eq. 14's c_m).

use super::{bad, find, Args, Build, Candidate, Effect, EffectKind, EffectParams};
use crate::model::PairModel;
use crate::diagnose::fit::Problem;
use crate::diagnose::variant::ModelVariant;
use crate::diagnose::DiagnoseError;
use serde::{Deserialize, Serialize};

/// Mesh damping ratio ζ_m (replaces the config's).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeshDamping {
    /// ζ_m, within 0…1.
    pub ratio: f64,
}

impl MeshDamping {
    /// The registered candidate.
    pub const CANDIDATE: MeshDamping = MeshDamping { ratio: 0.0 };
}

impl EffectParams for MeshDamping {
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![("ratio".into(), self.ratio)]
    }
    fn check(&self) -> Result<(), String> {
        let r = self.ratio;
        if !(r.is_finite() && (0.0..=1.0).contains(&r)) {
            return bad("ratio", format!("must be within 0…1, got {r}"));
        }
        Ok(())
    }
    fn apply(&self, _: &PairModel, b: &mut Build) -> Result<(), String> {
        b.rig.mesh_damping_ratio = self.ratio;
        Ok(())
    }
}

impl EffectKind for MeshDamping {
    const NAME: &'static str = "mesh_damping";
    const KEYS: &'static [&'static str] = &["ratio"];
    fn parse(a: &Args<'_>) -> Result<Self, DiagnoseError> {
        Ok(MeshDamping { ratio: a.required("ratio", a.number("ratio")?)? })
    }
}

impl Candidate for MeshDamping {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn bounds(&self, _: &PairModel, _: &ModelVariant) -> Vec<(f64, f64)> {
        vec![(0.002, 0.5)]
    }
    fn starts(&self, _: &Problem<'_>, _: &ModelVariant, _: &[(f64, f64)]) -> Vec<Vec<f64>> {
        vec![vec![0.03], vec![0.15]]
    }
    fn effect(&self, p: &[f64]) -> Effect {
        Effect::MeshDamping(MeshDamping { ratio: p[0] })
    }
    fn fitted_params(&self, _: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        let m = find(v, |e| match e {
            Effect::MeshDamping(m) => Some(m),
            _ => None,
        })?;
        Some(vec![m.ratio])
    }
}
