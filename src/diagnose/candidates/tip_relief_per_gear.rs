//! A tip relief of each gear on its own (issue 16): 4 parameters, a refinement of the
//! shared [`super::TipRelief`].

use super::tip_relief::{apply_relief, check_tooth, linear, relief_bounds, relief_grid, scan, shaped_candidate, tooth};
use super::{find, Args, Build, Candidate, CandidateRef, Effect, EffectKind, EffectParams, TipRelief};
use crate::model::PairModel;
use crate::diagnose::fit::Problem;
use crate::diagnose::variant::ModelVariant;
use crate::diagnose::DiagnoseError;
use crate::geometry::relief::{ReliefDesign, Shape};
use serde::{Deserialize, Serialize};

/// A tip relief of each gear on its own (the pinion's acts in recess towards D, the
/// gear's in approach towards A); an amount of 0 leaves that gear unmodified. The DTE is
/// asymmetric between the two ends of the path of contact, and the friction force
/// reverses at the pitch point, so the OLOA bearing forces tell them apart when friction
/// is present (issue 16).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TipReliefPerGear {
    /// Pinion relief amount at the tip (m).
    pub pinion_amount_m: f64,
    /// Pinion roll length along the LOA (m).
    pub pinion_length_m: f64,
    /// Gear relief amount at the tip (m).
    pub gear_amount_m: f64,
    /// Gear roll length along the LOA (m).
    pub gear_length_m: f64,
    /// Linear or parabolic, both gears (linear when absent).
    #[serde(default = "linear")]
    pub shape: Shape,
}

impl TipReliefPerGear {
    /// The registered candidate (linear).
    pub const CANDIDATE: TipReliefPerGear = TipReliefPerGear::shaped(Shape::Linear);

    pub(crate) const fn shaped(shape: Shape) -> TipReliefPerGear {
        TipReliefPerGear { pinion_amount_m: 0.0, pinion_length_m: 0.0, gear_amount_m: 0.0, gear_length_m: 0.0, shape }
    }
}

/// Amount of the "unmodified" side of a one-sided start (m): inside the bounds (the
/// transformed search space cannot start at 0), far below any relief that matters.
const NO_RELIEF_START_M: f64 = 0.3e-6;

impl EffectParams for TipReliefPerGear {
    fn slot(&self) -> Option<&'static str> {
        Some(TipRelief::NAME)
    }
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![
            ("pinion_amount_m".into(), self.pinion_amount_m),
            ("pinion_length_m".into(), self.pinion_length_m),
            ("gear_amount_m".into(), self.gear_amount_m),
            ("gear_length_m".into(), self.gear_length_m),
        ]
    }
    fn labels(&self) -> Vec<(&'static str, serde_json::Value)> {
        vec![("shape", serde_json::json!(self.shape))]
    }
    fn relief_shape(&self) -> Option<Shape> {
        Some(self.shape)
    }
    fn relief_design(&self) -> Option<ReliefDesign> {
        let pinion = tooth(self.pinion_amount_m, self.pinion_length_m, self.shape);
        let gear = tooth(self.gear_amount_m, self.gear_length_m, self.shape);
        Some(ReliefDesign { name: Self::NAME.into(), pinion, gear, crowning_m: None })
    }
    fn check(&self) -> Result<(), String> {
        check_tooth("pinion_", self.pinion_amount_m, self.pinion_length_m)?;
        check_tooth("gear_", self.gear_amount_m, self.gear_length_m)
    }
    fn apply(&self, model: &PairModel, b: &mut Build) -> Result<(), String> {
        apply_relief(self, model, b)
    }
    fn candidate(&self, _: CandidateRef) -> Option<CandidateRef> {
        Some(shaped_candidate(true, self.shape))
    }
}

impl EffectKind for TipReliefPerGear {
    const NAME: &'static str = "tip_relief_per_gear";
    const KEYS: &'static [&'static str] = &["pinion_amount", "pinion_length", "gear_amount", "gear_length", "shape"];
    fn parse(a: &Args<'_>) -> Result<Self, DiagnoseError> {
        let shape = a.shape()?;
        Ok(TipReliefPerGear {
            pinion_amount_m: a.length("pinion_amount")?,
            pinion_length_m: a.length("pinion_length")?,
            gear_amount_m: a.length("gear_amount")?,
            gear_length_m: a.length("gear_length")?,
            shape,
        })
    }
}

impl Candidate for TipReliefPerGear {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn slot(&self) -> &'static str {
        TipRelief::NAME
    }
    fn bounds(&self, model: &PairModel, _: &ModelVariant) -> Vec<(f64, f64)> {
        let [a, l] = relief_bounds(model);
        vec![a, l, a, l]
    }
    /// Start points when fitted alone (the shared candidate not in the list): those of a
    /// refinement ([`Candidate::refine_starts`]) from the best point of the shared relief's scan.
    fn starts(&self, problem: &Problem<'_>, base: &ModelVariant, bounds: &[(f64, f64)]) -> Vec<Vec<f64>> {
        let s = shaped_candidate(false, self.shape).starts(problem, base, &bounds[..2]).swap_remove(0);
        self.refine_starts(problem, base, bounds, &s)
    }
    /// Refines the shared relief (the per-gear model contains it).
    fn refines(&self) -> Option<&'static str> {
        Some(TipRelief::NAME)
    }
    /// From the shared fit `refined` = (Δ, L): it on both gears (the per-gear fit is then
    /// never worse), and from two one-sided scans (pinion relief alone, gear relief alone)
    /// the best one-sided points combined (the two reliefs act at opposite ends of the
    /// path of contact) and each alone, the other gear unmodified (a relief of one gear
    /// only: the shared fit of a pinion-only relief is a compromise far from it, issue 16).
    fn refine_starts(&self, problem: &Problem<'_>, base: &ModelVariant, bounds: &[(f64, f64)], refined: &[f64]) -> Vec<Vec<f64>> {
        let lmax = bounds[1].1;
        let (amounts, fractions) = ([5e-6, 10e-6, 16e-6, 24e-6, 34e-6], [0.2, 0.35, 0.5, 0.7]);
        let mid = 0.5 * lmax;
        let one_sided = |pinion: bool| -> Vec<f64> {
            let grid = relief_grid(&amounts, &fractions, lmax)
                .into_iter()
                .map(|p| if pinion { vec![p[0], p[1], NO_RELIEF_START_M, mid] } else { vec![NO_RELIEF_START_M, mid, p[0], p[1]] })
                .collect();
            scan(problem, base, self, grid).swap_remove(0)
        };
        let (p, g) = rayon::join(|| one_sided(true), || one_sided(false));
        let mut starts = vec![vec![p[0], p[1], g[2], g[3]], p, g];
        if let [a, l] = refined {
            starts.insert(0, vec![*a, *l, *a, *l]);
        }
        starts
    }
    fn effect(&self, p: &[f64]) -> Effect {
        Effect::TipReliefPerGear(TipReliefPerGear {
            pinion_amount_m: p[0],
            pinion_length_m: p[1],
            gear_amount_m: p[2],
            gear_length_m: p[3],
            shape: self.shape,
        })
    }
    fn fitted_params(&self, _: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        let r = find(v, |e| match e {
            Effect::TipReliefPerGear(r) => Some(r),
            _ => None,
        })?;
        Some(vec![r.pinion_amount_m, r.pinion_length_m, r.gear_amount_m, r.gear_length_m])
    }
}
