//! Candidates made of candidates: one fitted from given start points ([`FromStarts`]),
//! several fitted jointly ([`Joint`]).

use super::{Candidate, Effect};
use crate::diagnose::fit::Problem;
use crate::diagnose::variant::ModelVariant;
use crate::model::PairModel;

/// A candidate fitted from given start points (its own starts replaced).
pub struct FromStarts<'c> {
    /// The candidate.
    pub inner: &'c dyn Candidate,
    /// Start points (physical units).
    pub starts: Vec<Vec<f64>>,
}

impl FromStarts<'_> {
    /// The start points moved just inside `bounds` (the transformed search space cannot
    /// start on a bound); those of another length are dropped.
    fn starts_inside(&self, bounds: &[(f64, f64)]) -> Vec<Vec<f64>> {
        let inside =
            |p: &Vec<f64>| p.iter().zip(bounds).map(|(x, &(lo, hi))| x.clamp(lo + 1e-6 * (hi - lo), hi - 1e-6 * (hi - lo))).collect();
        self.starts.iter().filter(|p| p.len() == bounds.len()).map(inside).collect()
    }
}

impl Candidate for FromStarts<'_> {
    fn name(&self) -> &'static str {
        self.inner.name()
    }
    fn slot(&self) -> &'static str {
        self.inner.slot()
    }
    fn bounds(&self, model: &PairModel, base: &ModelVariant) -> Vec<(f64, f64)> {
        self.inner.bounds(model, base)
    }
    fn starts(&self, _: &Problem<'_>, _: &ModelVariant, bounds: &[(f64, f64)]) -> Vec<Vec<f64>> {
        self.starts_inside(bounds)
    }
    fn n_params(&self, model: &PairModel, base: &ModelVariant) -> usize {
        self.inner.n_params(model, base)
    }
    fn effect(&self, params: &[f64]) -> Effect {
        self.inner.effect(params)
    }
    fn fitted_params(&self, model: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        self.inner.fitted_params(model, v)
    }
    fn refines(&self) -> Option<&'static str> {
        self.inner.refines()
    }
}

/// Several candidates fitted jointly (the joint search of the diagnosis, issue 13 item 3):
/// their parameters concatenated (each part's on top of the base with the parts before it
/// applied), from given start points. Its effect is the first part's; the fitted variant
/// holds every part's effect.
pub struct Joint<'c> {
    /// The parts, in the order they are applied.
    pub parts: Vec<&'c dyn Candidate>,
    /// Parameter count of each part (on the base with the others at their starts).
    pub sizes: Vec<usize>,
    /// Start points (physical units, the parts' parameters concatenated).
    pub starts: Vec<Vec<f64>>,
}

impl Joint<'_> {
    /// The parameters of each part in a joint vector `p`.
    fn split<'p>(&self, p: &'p [f64]) -> Vec<&'p [f64]> {
        let mut out = Vec::with_capacity(self.parts.len());
        let mut i = 0;
        for &n in &self.sizes {
            out.push(&p[i.min(p.len())..(i + n).min(p.len())]);
            i += n;
        }
        out
    }
}

impl Candidate for Joint<'_> {
    fn name(&self) -> &'static str {
        self.parts.first().map_or("joint", |c| c.name())
    }
    fn bounds(&self, model: &PairModel, base: &ModelVariant) -> Vec<(f64, f64)> {
        let probe = self.starts.first().map(|p| self.apply(p, base)).unwrap_or_else(|| base.clone());
        let mut b: Vec<(f64, f64)> = Vec::new();
        for (c, &n) in self.parts.iter().zip(&self.sizes) {
            b.extend(c.bounds(model, &probe).into_iter().take(n));
        }
        b
    }
    fn starts(&self, _: &Problem<'_>, _: &ModelVariant, bounds: &[(f64, f64)]) -> Vec<Vec<f64>> {
        FromStarts { inner: self, starts: self.starts.clone() }.starts_inside(bounds)
    }
    fn n_params(&self, _: &PairModel, _: &ModelVariant) -> usize {
        self.sizes.iter().sum()
    }
    fn effect(&self, p: &[f64]) -> Effect {
        self.parts[0].effect(self.split(p)[0])
    }
    fn apply(&self, p: &[f64], base: &ModelVariant) -> ModelVariant {
        self.parts.iter().zip(self.split(p)).fold(base.clone(), |v, (c, q)| c.apply(q, &v))
    }
    fn fitted_params(&self, model: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        self.parts.iter().map(|c| c.fitted_params(model, v)).collect::<Option<Vec<_>>>().map(|v| v.concat())
    }
}
