//! Pinion tooth spacing (index) errors: a kinematic displacement excitation of the mesh,
//! fitted by linear least squares over one pinion revolution.

use super::{bad, Args, Build, Candidate, Effect, EffectKind, EffectParams};
use crate::model::PairModel;
use crate::diagnose::excitation::{remove_mean, seeded_spacing};
use crate::diagnose::linear::{column, finite, Prepared, RevolutionBasis, UNIT_M};
use crate::diagnose::variant::ModelVariant;
use crate::diagnose::DiagnoseError;
use crate::dynamics::Excitation;
use crate::units::{self, Dimension};
use serde::{Deserialize, Serialize};

/// Tooth spacing (index) errors of the pinion: the cumulative pitch deviation of each
/// tooth's flank along the LOA (m), the kinematic displacement excitation of the mesh
/// while that tooth is in contact (tooth j enters at A in mesh cycle j of the model).
///
/// Linear basis: the response to a deviation of tooth j is that of tooth 0 delayed by j
/// mesh cycles (the system is mesh-periodic), so one simulation gives all z_p bases. The
/// mean deviation is not observable (removed); the summary parameter is the RMS.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpacingError {
    /// Cumulative deviation of each pinion tooth (m), one per tooth (the mean is removed).
    pub deviations_m: Vec<f64>,
}

impl SpacingError {
    /// The registered candidate.
    pub const CANDIDATE: SpacingError = SpacingError { deviations_m: Vec::new() };
}

impl EffectParams for SpacingError {
    fn parameters(&self) -> Vec<(String, f64)> {
        let d = &self.deviations_m;
        let rms = (d.iter().map(|d| d * d).sum::<f64>() / d.len().max(1) as f64).sqrt();
        vec![("rms_m".into(), rms)]
    }
    fn check(&self) -> Result<(), String> {
        let d = &self.deviations_m;
        if d.is_empty() || d.iter().any(|d| !d.is_finite() || d.abs() > 1e-3) {
            return bad("deviations", "must be one finite value (|e| < 1 mm) per pinion tooth".into());
        }
        Ok(())
    }
    fn apply(&self, _: &PairModel, b: &mut Build) -> Result<(), String> {
        b.excitation.push(Excitation::SpacingError { pinion_m: self.deviations_m.clone(), gear_m: vec![] });
        Ok(())
    }
}

impl EffectKind for SpacingError {
    const NAME: &'static str = "spacing_error";
    const KEYS: &'static [&'static str] = &["rms", "seed", "values"];
    /// `values=1um;-2um;…` (one per pinion tooth, the mean removed) or `rms=…[,seed=…]`
    /// (seeded Gaussian deviations).
    fn parse(a: &Args<'_>) -> Result<Self, DiagnoseError> {
        let teeth = a.pinion_teeth;
        if let Some(v) = a.get("values") {
            let mut d = Vec::new();
            for x in v.split(';').map(str::trim).filter(|x| !x.is_empty()) {
                let val = match x.parse::<f64>() {
                    Ok(f) => f,
                    Err(_) => units::parse(x, Dimension::Length).map_err(|e| a.err(format!("`values`: {e}")))?,
                };
                d.push(val);
            }
            if d.len() != teeth as usize {
                return Err(a.err(format!("`values`: {} values given, the pinion has {teeth} teeth", d.len())));
            }
            return Ok(SpacingError { deviations_m: remove_mean(&d) });
        }
        let rms = a.required("rms", a.quantity("rms", Dimension::Length)?)?;
        let seed = a.number("seed")?.unwrap_or(0.0);
        if !(seed >= 0.0 && seed.fract() == 0.0) {
            return Err(a.err("`seed` must be a non-negative integer".into()));
        }
        Ok(SpacingError { deviations_m: seeded_spacing(teeth as usize, rms, seed as u64) })
    }
}

impl Candidate for SpacingError {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    fn bounds(&self, _: &PairModel, _: &ModelVariant) -> Vec<(f64, f64)> {
        vec![]
    }
    fn n_params(&self, model: &PairModel, _: &ModelVariant) -> usize {
        (model.pair().pinion.teeth as usize).saturating_sub(1)
    }
    fn effect(&self, p: &[f64]) -> Effect {
        Effect::SpacingError(SpacingError { deviations_m: p.to_vec() })
    }
    fn fitted_params(&self, _: &PairModel, _: &ModelVariant) -> Option<Vec<f64>> {
        None
    }
    fn revolution_basis(&self) -> Option<&dyn RevolutionBasis> {
        Some(self)
    }
}

impl RevolutionBasis for SpacingError {
    fn unit_effects(&self, teeth: usize) -> Vec<Effect> {
        let mut d = vec![0.0; teeth];
        d[0] = UNIT_M;
        vec![Effect::SpacingError(SpacingError { deviations_m: d })]
    }
    fn n_columns(&self, teeth: usize) -> usize {
        teeth
    }
    fn columns(&self, p: &Prepared, s: i64, teeth: usize) -> Vec<Vec<f64>> {
        let g = &p.basis[0];
        (0..teeth)
            .map(|j| {
                column(&p.rows, |ci, b| {
                    let nb = p.nb as i64;
                    let k = (b as i64 + (s - j as i64) * p.bpc as i64).rem_euclid(nb) as usize;
                    let v = g[ci][k];
                    if v.is_finite() {
                        v
                    } else {
                        finite(g[ci][(k + 1) % p.nb])
                    }
                })
            })
            .collect()
    }
    /// Circular correlation of the per-tooth patterns: the pattern of run r at offset 0
    /// is p_r[j] = e[j + s_r].
    fn offset(&self, first: &[f64], x: &[f64], teeth: usize) -> i64 {
        (0..teeth as i64)
            .map(|s| (s, (0..teeth).map(|j| first[j] * x[(j as i64 - s).rem_euclid(teeth as i64) as usize]).sum::<f64>()))
            .fold((0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a })
            .0
    }
    fn solution_effect(&self, x: &[f64]) -> Effect {
        let d: Vec<f64> = remove_mean(&x.iter().map(|v| v.clamp(-0.99e-3, 0.99e-3)).collect::<Vec<_>>());
        Effect::SpacingError(SpacingError { deviations_m: d })
    }
}
