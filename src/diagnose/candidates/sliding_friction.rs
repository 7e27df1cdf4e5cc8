//! Sliding friction: a friction law of the seed (He et al. 2007, eqs. 10–13) with μ_avg,
//! and for the smooth law (eq. 13) its sharpness φ,
//!
//! μ(x) = μ_avg (2/π)[arctan(φ x) + φ x/(1 + φ² x²)], x = s − L_AP (m), φ (1/m),
//!
//! fitted from the data like μ_avg: the law's shape is a property of the contact (how
//! gradually the sliding reverses at the pitch point), not of the config. Its range
//! [`PHI_RANGE_PER_M`]: φ = 100 1/m turns over ±10 mm (more than the NASA pair's path of
//! contact, about 9 mm: friction then barely acts), φ = 1e5 1/m within ±10 µm (below one
//! sample of a 100 kHz record at 5000 rpm: indistinguishable from Coulomb, eq. 10).

use super::{bad, find, Args, Build, Candidate, CandidateRef, Effect, EffectKind, EffectParams};
use crate::model::PairModel;
use crate::diagnose::fit::Problem;
use crate::diagnose::variant::{lubricant_of, ModelVariant};
use crate::diagnose::DiagnoseError;
use crate::dynamics::friction::{FrictionKind, FrictionModel, FRICTION_MODEL_NAMES};
use serde::{Deserialize, Serialize};

/// Sliding friction with a friction law (`coulomb`, `smooth`, …) and μ_avg. As a
/// candidate: the law is fixed, μ_avg fitted when the law uses it
/// ([`FrictionKind::uses_mu`]) and the smooth law's φ with it; the registered candidate
/// is Coulomb's, the friction-law step compares [`LAWS`] by BIC ([`crate::diagnose::law`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SlidingFriction {
    /// The friction law.
    pub model: FrictionKind,
    /// μ_avg (models I and IV; ignored by the lubrication models), within
    /// [`FrictionKind::MU_RANGE`].
    pub mu: f64,
    /// The smooth law's sharpness φ (1/m); `None`: the config's `friction.phi` (ignored by
    /// the other laws).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi_per_m: Option<f64>,
}

/// Range of the fitted φ of the smooth law (1/m; module docs).
pub const PHI_RANGE_PER_M: (f64, f64) = (100.0, 1e5);

/// The laws the friction-law step compares (`summary.json` key `friction_law`).
pub static LAWS: [SlidingFriction; 4] = [
    SlidingFriction { model: FrictionKind::Coulomb, mu: 0.0, phi_per_m: None },
    SlidingFriction { model: FrictionKind::Smooth, mu: 0.0, phi_per_m: None },
    SlidingFriction { model: FrictionKind::BenedictKelley, mu: 0.0, phi_per_m: None },
    SlidingFriction { model: FrictionKind::XuKahraman, mu: 0.0, phi_per_m: None },
];

impl SlidingFriction {
    /// The registered candidate: Coulomb friction, μ fitted.
    pub const CANDIDATE: SlidingFriction = SlidingFriction { model: FrictionKind::Coulomb, mu: 0.0, phi_per_m: None };

    /// A law with μ_avg (and the config's φ for the smooth law).
    pub fn new(model: FrictionKind, mu: f64) -> SlidingFriction {
        SlidingFriction { model, mu, phi_per_m: None }
    }

    /// The φ (1/m) this effect simulates with: its own, else the config's.
    pub fn phi(&self, model: &PairModel) -> f64 {
        self.phi_per_m.unwrap_or_else(|| model.config.phi_per_m())
    }

    /// True for the smooth law, whose φ is fitted with μ_avg.
    fn fits_phi(&self) -> bool {
        self.model == FrictionKind::Smooth
    }

    /// Friction acts: μ_avg > 0, or a law that takes μ from the lubricant (its `mu` is
    /// ignored).
    pub fn acts(&self) -> bool {
        self.mu > 0.0 || !(self.model.uses_mu() || self.model == FrictionKind::None)
    }
}

impl EffectParams for SlidingFriction {
    fn parameters(&self) -> Vec<(String, f64)> {
        // μ_avg is a parameter of the Coulomb and smooth laws only; the others ignore it
        let mut p = if self.model.uses_mu() { vec![("mu".into(), self.mu)] } else { vec![] };
        if let (true, Some(phi)) = (self.fits_phi(), self.phi_per_m) {
            p.push(("phi_per_m".into(), phi));
        }
        p
    }
    fn labels(&self) -> Vec<(&'static str, serde_json::Value)> {
        vec![("model", serde_json::Value::String(self.model.name().into()))]
    }
    fn check(&self) -> Result<(), String> {
        FrictionKind::check_mu(self.mu).map(|_| ()).or_else(|m| bad("mu", m))?;
        match self.phi_per_m {
            Some(phi) if !(phi.is_finite() && phi > 0.0) => bad("phi", format!("must be finite and > 0 (1/m), got {phi}")),
            _ => Ok(()),
        }
    }
    fn apply(&self, model: &PairModel, b: &mut Build) -> Result<(), String> {
        b.friction = FrictionModel::from_kind(self.model, self.mu, self.phi(model), Some(lubricant_of(model)))
            .map_err(|e| e.to_string())?;
        Ok(())
    }
    fn candidate(&self, _: CandidateRef) -> Option<CandidateRef> {
        LAWS.iter().find(|l| l.model == self.model).map(|l| l as CandidateRef)
    }
}

impl EffectKind for SlidingFriction {
    const NAME: &'static str = "sliding_friction";
    const KEYS: &'static [&'static str] = &["mu", "model", "phi"];
    fn parse(a: &Args<'_>) -> Result<Self, DiagnoseError> {
        let mu = a.required("mu", a.number("mu")?)?;
        let model = match a.get("model") {
            None => FrictionKind::Coulomb,
            Some(m) => m.parse().map_err(|_| {
                a.err(format!("`model`: unknown friction model `{m}`; allowed: {}", FRICTION_MODEL_NAMES.join(", ")))
            })?,
        };
        // `phi=2000/m` or a plain number in 1/m: the smooth law's sharpness
        let phi_per_m = match a.get("phi") {
            None => None,
            Some(v) => Some(v.trim_end_matches("/m").trim().parse::<f64>().map_err(|_| a.err(format!("`phi`: `{v}` is not a number (1/m)")))?),
        };
        if phi_per_m.is_some() && model != FrictionKind::Smooth {
            return Err(a.err(format!("`phi` is the smooth law's sharpness; the model is `{}`", model.name())));
        }
        Ok(SlidingFriction { model, mu, phi_per_m })
    }
}

impl Candidate for SlidingFriction {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn bounds(&self, _: &PairModel, _: &ModelVariant) -> Vec<(f64, f64)> {
        match (self.model.uses_mu(), self.fits_phi()) {
            (true, true) => vec![(0.0, 0.2), PHI_RANGE_PER_M],
            (true, false) => vec![(0.0, 0.2)],
            _ => vec![],
        }
    }
    /// μ from 0.03 and 0.08; φ (smooth law) from the config's value, clamped into its range.
    fn starts(&self, problem: &Problem<'_>, _: &ModelVariant, _: &[(f64, f64)]) -> Vec<Vec<f64>> {
        let phi0 = problem.model.config.phi_per_m().clamp(PHI_RANGE_PER_M.0 * 1.01, PHI_RANGE_PER_M.1 * 0.99);
        match (self.model.uses_mu(), self.fits_phi()) {
            (true, true) => vec![vec![0.03, phi0], vec![0.08, phi0]],
            (true, false) => vec![vec![0.03], vec![0.08]],
            _ => vec![vec![]],
        }
    }
    fn effect(&self, p: &[f64]) -> Effect {
        let phi_per_m = if self.fits_phi() { p.get(1).copied() } else { None };
        Effect::SlidingFriction(SlidingFriction { model: self.model, mu: p.first().copied().unwrap_or(0.0), phi_per_m })
    }
    /// In the order and units of [`Candidate::bounds`]: μ, then the smooth law's φ (1/m),
    /// the config's when the effect has none (a smooth law at the config's φ, as
    /// `--friction mu=…,model=smooth` gives it: its φ is still one of the two parameters the
    /// bounds, the intervals and the refits count).
    fn fitted_params(&self, model: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        let found = find(v, |e| match e {
            Effect::SlidingFriction(f) => Some(f),
            _ => None,
        })?;
        match (self.model.uses_mu(), self.fits_phi()) {
            // a config's φ may lie outside the fitted range (it accepts 10…1e7 1/m): clamped
            // into it as the starts are, so the vector stays inside its bounds
            (true, true) => Some(vec![found.mu, found.phi(model).clamp(PHI_RANGE_PER_M.0, PHI_RANGE_PER_M.1)]),
            (true, false) => Some(vec![found.mu]),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn nasa() -> PairModel {
        PairModel::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml"), None).expect("config")
    }

    /// The fitted parameters are the bounds' vector (one value per bound, in its order and
    /// units, inside it) for every law, the smooth law at the config's φ included; with μ
    /// alone there, the intervals' κ took φ's bounds (κ clamped to ≥ 100) and the refits
    /// started φ at the value of μ (0.05 1/m).
    #[test]
    fn fitted_parameters_match_the_bounds() {
        let model = nasa();
        let phi_config = model.config.phi_per_m();
        let cases = [
            (FrictionKind::Coulomb, None, vec![0.05]),
            (FrictionKind::Smooth, Some(2000.0), vec![0.05, 2000.0]),
            (FrictionKind::Smooth, None, vec![0.05, phi_config]),
            (FrictionKind::BenedictKelley, None, vec![]),
        ];
        for (kind, phi_per_m, expected) in cases {
            let law = LAWS.iter().find(|l| l.model == kind).expect("law");
            let v = ModelVariant::nominal().with(Effect::SlidingFriction(SlidingFriction { model: kind, mu: 0.05, phi_per_m }));
            let bounds = law.bounds(&model, &v);
            let p = law.fitted_params(&model, &v).unwrap_or_default();
            assert_eq!(p, expected, "{kind:?}, φ {phi_per_m:?}");
            assert_eq!(p.len(), bounds.len(), "{kind:?}, φ {phi_per_m:?}: parameters {p:?}, bounds {bounds:?}");
            for (x, (lo, hi)) in p.iter().zip(&bounds) {
                assert!((lo..=hi).contains(&x), "{kind:?}: {x} outside {lo}…{hi}");
            }
            // and the effect at those parameters is the law at the same μ and φ
            if !p.is_empty() {
                let Effect::SlidingFriction(f) = law.effect(&p) else { panic!("not friction") };
                assert_eq!((f.mu, f.phi(&model)), (0.05, phi_per_m.unwrap_or(phi_config)));
            }
        }
    }

    /// A config's φ outside the fitted range (the config accepts 10…1e7 1/m) is clamped
    /// into the bounds, as the starts are: the refits never start outside them.
    #[test]
    fn a_config_phi_outside_the_fitted_range_is_clamped_into_the_bounds() {
        let mut model = nasa();
        let smooth = LAWS.iter().find(|l| l.model == FrictionKind::Smooth).expect("smooth law");
        let v = ModelVariant::nominal().with(Effect::SlidingFriction(SlidingFriction { model: FrictionKind::Smooth, mu: 0.05, phi_per_m: None }));
        for (phi, expected) in [(2e5, PHI_RANGE_PER_M.1), (20.0, PHI_RANGE_PER_M.0)] {
            model.config.friction.as_mut().expect("the NASA config has [friction]").phi_per_m = phi;
            assert_eq!(smooth.fitted_params(&model, &v), Some(vec![0.05, expected]), "config φ {phi}");
        }
    }
}
