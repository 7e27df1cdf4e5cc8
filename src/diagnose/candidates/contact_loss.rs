//! Contact loss: the separation formulation of the normal load (no parameter).

use super::{Args, Build, Candidate, Effect, EffectKind, EffectParams};
use crate::model::PairModel;
use crate::diagnose::variant::ModelVariant;
use crate::diagnose::DiagnoseError;
use crate::dynamics::Formulation;
use serde::{Deserialize, Serialize};

/// Contact loss allowed: the separation formulation N = max(0, k_c(δ − e) + c δ̇).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ContactLoss {}

impl ContactLoss {
    /// The registered candidate.
    pub const CANDIDATE: ContactLoss = ContactLoss {};
}

impl EffectParams for ContactLoss {
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![]
    }
    fn check(&self) -> Result<(), String> {
        Ok(())
    }
    fn apply(&self, _: &PairModel, b: &mut Build) -> Result<(), String> {
        b.formulation = Some(Formulation::Separation);
        Ok(())
    }
}

impl EffectKind for ContactLoss {
    const NAME: &'static str = "contact_loss";
    const KEYS: &'static [&'static str] = &[];
    fn parse(_: &Args<'_>) -> Result<Self, DiagnoseError> {
        Ok(ContactLoss {})
    }
}

impl Candidate for ContactLoss {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn bounds(&self, _: &PairModel, _: &ModelVariant) -> Vec<(f64, f64)> {
        vec![]
    }
    fn effect(&self, _: &[f64]) -> Effect {
        Effect::ContactLoss(ContactLoss {})
    }
    fn fitted_params(&self, _: &PairModel, _: &ModelVariant) -> Option<Vec<f64>> {
        None
    }
}
