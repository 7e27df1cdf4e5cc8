//! Tip relief of the same amount and length on the gear(s) of one side, fed through the
//! static model to the mesh profile; the relief search's scan (shared with
//! [`super::TipReliefPerGear`]).

use super::{bad, find, within, Args, Build, Candidate, CandidateRef, Effect, EffectKind, EffectParams, GearSide};
use crate::model::PairModel;
use crate::diagnose::fit::Problem;
use crate::diagnose::variant::ModelVariant;
use crate::diagnose::DiagnoseError;
use crate::geometry::relief::{ReliefDesign, Shape, ToothRelief};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Tip relief of `amount_m` over the roll length `length_m` from the tip, the same on
/// the gear(s) of `side`. As a candidate: both gears, amount and length fitted (2
/// parameters); the search uses linear, the shape step refits parabolic.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TipRelief {
    /// Relief amount at the tip (m).
    pub amount_m: f64,
    /// Roll length along the LOA (m).
    pub length_m: f64,
    /// Which gear(s) are relieved.
    pub side: GearSide,
    /// Linear or parabolic (linear when absent).
    #[serde(default = "linear")]
    pub shape: Shape,
}

pub(crate) fn linear() -> Shape {
    Shape::Linear
}

impl TipRelief {
    /// The registered candidate (linear).
    pub const CANDIDATE: TipRelief = TipRelief::shaped(Shape::Linear);

    const fn shaped(shape: Shape) -> TipRelief {
        TipRelief { amount_m: 0.0, length_m: 0.0, side: GearSide::Both, shape }
    }
}

/// One gear's relief, `None` for an amount of 0.
pub(crate) fn tooth(amount_m: f64, length_m: f64, shape: Shape) -> Option<ToothRelief> {
    (amount_m > 0.0).then_some(ToothRelief { amount_m, length_m, shape })
}

/// Checks one gear's relief: amount within 0…1 mm, length > 0 (`who` prefixes the keys).
pub(crate) fn check_tooth(who: &str, amount_m: f64, length_m: f64) -> Result<(), String> {
    if !within(amount_m, 0.0, 1e-3) {
        return bad(&format!("{who}amount"), format!("must be within 0…1 mm, got {amount_m} m"));
    }
    if !(length_m.is_finite() && length_m > 0.0) {
        return bad(&format!("{who}length"), format!("must be > 0, got {length_m} m"));
    }
    Ok(())
}

/// Sets the relief design of a tip-relief effect, checked against the pair.
pub(crate) fn apply_relief(e: &dyn EffectParams, model: &PairModel, b: &mut Build) -> Result<(), String> {
    b.relief = e.relief_design().expect("a tip-relief effect");
    b.relief.validate(model.pair()).map_err(|x| x.to_string())
}

/// The shared or per-gear relief candidate of `shape`.
pub(crate) fn shaped_candidate(per_gear: bool, shape: Shape) -> CandidateRef {
    static SHARED: [TipRelief; 2] = [TipRelief::shaped(Shape::Linear), TipRelief::shaped(Shape::Parabolic)];
    static PER_GEAR: [super::TipReliefPerGear; 2] =
        [super::TipReliefPerGear::shaped(Shape::Linear), super::TipReliefPerGear::shaped(Shape::Parabolic)];
    let i = usize::from(shape == Shape::Parabolic);
    if per_gear {
        &PER_GEAR[i]
    } else {
        &SHARED[i]
    }
}

/// The tip-relief candidate called `name` (`tip_relief` or `tip_relief_per_gear`) with
/// `shape`.
pub fn relief_candidate(name: &str, shape: Shape) -> Option<CandidateRef> {
    match name {
        TipRelief::NAME => Some(shaped_candidate(false, shape)),
        super::TipReliefPerGear::NAME => Some(shaped_candidate(true, shape)),
        _ => None,
    }
}

impl EffectParams for TipRelief {
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![("amount_m".into(), self.amount_m), ("length_m".into(), self.length_m)]
    }
    fn labels(&self) -> Vec<(&'static str, serde_json::Value)> {
        vec![("shape", serde_json::json!(self.shape))]
    }
    fn relief_shape(&self) -> Option<Shape> {
        Some(self.shape)
    }
    fn relief_design(&self) -> Option<ReliefDesign> {
        let r = tooth(self.amount_m, self.length_m, self.shape);
        let pinion = r.filter(|_| matches!(self.side, GearSide::Both | GearSide::Pinion));
        let gear = r.filter(|_| matches!(self.side, GearSide::Both | GearSide::Gear));
        Some(ReliefDesign { name: Self::NAME.into(), pinion, gear, crowning_m: None })
    }
    fn check(&self) -> Result<(), String> {
        check_tooth("", self.amount_m, self.length_m)
    }
    fn apply(&self, model: &PairModel, b: &mut Build) -> Result<(), String> {
        apply_relief(self, model, b)
    }
    fn candidate(&self, _: CandidateRef) -> Option<CandidateRef> {
        Some(shaped_candidate(false, self.shape))
    }
}

impl EffectKind for TipRelief {
    const NAME: &'static str = "tip_relief";
    const KEYS: &'static [&'static str] = &["amount", "length", "gear", "shape"];
    fn parse(a: &Args<'_>) -> Result<Self, DiagnoseError> {
        let shape = a.shape()?;
        Ok(TipRelief { amount_m: a.length("amount")?, length_m: a.length("length")?, side: a.gear("gear", GearSide::Both)?, shape })
    }
}

/// Bounds of one gear's relief: amount up to 5 % of the module (at most 80 µm, the
/// relief validation's limit), roll length 0.3 mm up to 98 % of the shorter of the two
/// addendum roll lengths (tip to pitch point).
pub(crate) fn relief_bounds(model: &PairModel) -> [(f64, f64); 2] {
    let pair = model.pair();
    let lmax = pair.s_p().min(pair.path_length_m - pair.s_p()) * 0.98;
    [(0.0, (0.05 * pair.module_m).min(80e-6)), (0.3e-3, lmax)]
}

/// The parameter vectors of `grid` (applied by `c` on top of `base`), best χ² first;
/// points whose simulation fails come last. On the calibrated nominal model the grid is
/// also evaluated at the nominal stiffness (κ = 1): the calibration alone may have drifted
/// to mimic the effect (as in [`crate::diagnose::fit`]'s calibration starts).
pub(crate) fn scan(problem: &Problem<'_>, base: &ModelVariant, c: &dyn Candidate, grid: Vec<Vec<f64>>) -> Vec<Vec<f64>> {
    let mut bases = vec![base.clone()];
    if base.effects.is_empty() && (base.calibration.mesh_stiffness_scale - 1.0).abs() > 0.02 {
        bases.push(ModelVariant::nominal());
    }
    let mut g: Vec<(Option<f64>, &ModelVariant, Vec<f64>)> =
        bases.iter().flat_map(|b| grid.iter().map(move |p| (None, b, p.clone()))).collect();
    g.par_iter_mut().for_each(|(chi2, b, p)| *chi2 = problem.evaluate(&c.apply(p, b), false).ok().map(|e| e.chi2));
    g.sort_by(|a, b| match (a.0, b.0) {
        (Some(x), Some(y)) => x.total_cmp(&y),
        (x, y) => y.is_some().cmp(&x.is_some()),
    });
    g.into_iter().map(|x| x.2).collect()
}

/// Grid of (amount, length) points of one relief: `amounts` × fractions of `lmax`.
pub(crate) fn relief_grid(amounts: &[f64], fractions: &[f64], lmax: f64) -> Vec<Vec<f64>> {
    amounts.iter().flat_map(|&a| fractions.iter().map(move |&f| vec![a, f * lmax])).collect()
}

impl Candidate for TipRelief {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn bounds(&self, model: &PairModel, _: &ModelVariant) -> Vec<(f64, f64)> {
        relief_bounds(model).to_vec()
    }
    /// The relief misfit is multimodal in the length: a coarse grid scan, keeping the
    /// best 3 points (grid points whose simulation fails come last).
    fn starts(&self, problem: &Problem<'_>, base: &ModelVariant, bounds: &[(f64, f64)]) -> Vec<Vec<f64>> {
        let grid =
            relief_grid(&[4e-6, 8e-6, 12e-6, 16e-6, 20e-6, 26e-6, 34e-6], &[0.15, 0.22, 0.3, 0.38, 0.46, 0.55, 0.65, 0.8], bounds[1].1);
        scan(problem, base, self, grid).into_iter().take(3).collect()
    }
    fn effect(&self, p: &[f64]) -> Effect {
        Effect::TipRelief(TipRelief { amount_m: p[0], length_m: p[1], side: GearSide::Both, shape: self.shape })
    }
    fn fitted_params(&self, _: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        let r = find(v, |e| match e {
            Effect::TipRelief(r) => Some(r),
            _ => None,
        })?;
        Some(vec![r.amount_m, r.length_m])
    }
}
