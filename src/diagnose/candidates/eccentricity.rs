//! Once-per-revolution runout: a kinematic displacement excitation of the mesh, fitted
//! by linear least squares over one pinion revolution.

use super::{bad, find, within, Args, Build, Candidate, Effect, EffectKind, EffectParams, GearSide};
use crate::model::PairModel;
use crate::diagnose::linear::{column, finite, Prepared, RevolutionBasis, UNIT_M};
use crate::diagnose::variant::ModelVariant;
use crate::diagnose::DiagnoseError;
use crate::dynamics::Excitation;
use crate::units::Dimension;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_2, PI};

/// Once-per-revolution runout of one gear: ε(t) = e sin(Ω t + φ) along the LOA.
/// The diagnosis fits one equivalent pinion runout: for a 1:1 pair (NASA 28/28) a gear
/// runout has the same shaft order and cannot be separated from the pinion's, and φ is
/// identifiable only modulo 2π/z_p (the record start within the revolution is unknown).
///
/// Linear basis: ε = A sin(θ_p + φ) = p sin θ_p + q cos θ_p, two bases (φ = 0, π/2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Eccentricity {
    /// The eccentric gear (`pinion` or `gear`).
    pub gear: GearSide,
    /// Runout amplitude e (m).
    pub amount_m: f64,
    /// Phase φ (rad) at the record's model time origin.
    pub phase_rad: f64,
}

impl Eccentricity {
    /// The registered candidate (one equivalent pinion runout).
    pub const CANDIDATE: Eccentricity = Eccentricity { gear: GearSide::Pinion, amount_m: 0.0, phase_rad: 0.0 };

    fn pinion(amount_m: f64, phase_rad: f64) -> Effect {
        Effect::Eccentricity(Eccentricity { gear: GearSide::Pinion, amount_m, phase_rad })
    }
}

impl EffectParams for Eccentricity {
    fn parameters(&self) -> Vec<(String, f64)> {
        vec![("amount_m".into(), self.amount_m), ("phase_rad".into(), self.phase_rad)]
    }
    fn check(&self) -> Result<(), String> {
        if self.gear == GearSide::Both {
            return bad("gear", "must be `pinion` or `gear`".into());
        }
        if !within(self.amount_m, 0.0, 1e-3) {
            return bad("amount", format!("must be within 0…1 mm, got {} m", self.amount_m));
        }
        if !self.phase_rad.is_finite() {
            return bad("phase", "must be finite".into());
        }
        Ok(())
    }
    fn apply(&self, _: &PairModel, b: &mut Build) -> Result<(), String> {
        let (e, phi) = (self.amount_m, self.phase_rad);
        b.excitation.push(match self.gear {
            GearSide::Gear => Excitation::Eccentricity { pinion_m: 0.0, pinion_phase_rad: 0.0, gear_m: e, gear_phase_rad: phi },
            _ => Excitation::Eccentricity { pinion_m: e, pinion_phase_rad: phi, gear_m: 0.0, gear_phase_rad: 0.0 },
        });
        Ok(())
    }
}

impl EffectKind for Eccentricity {
    const NAME: &'static str = "eccentricity";
    const KEYS: &'static [&'static str] = &["gear", "amount", "phase"];
    fn parse(a: &Args<'_>) -> Result<Self, DiagnoseError> {
        Ok(Eccentricity {
            gear: a.gear("gear", GearSide::Pinion)?,
            amount_m: a.length("amount")?,
            phase_rad: a.quantity("phase", Dimension::Angle)?.unwrap_or(0.0),
        })
    }
}

impl Candidate for Eccentricity {
    fn name(&self) -> &'static str {
        Self::NAME
    }
    /// Physical range of the runout (the fit itself is linear).
    fn bounds(&self, _: &PairModel, _: &ModelVariant) -> Vec<(f64, f64)> {
        vec![(0.0, 100e-6), (-10.0, 10.0)]
    }
    fn effect(&self, p: &[f64]) -> Effect {
        Eccentricity::pinion(p[0], p[1])
    }
    fn fitted_params(&self, _: &PairModel, v: &ModelVariant) -> Option<Vec<f64>> {
        let e = find(v, |e| match e {
            Effect::Eccentricity(e) => Some(e),
            _ => None,
        })?;
        Some(vec![e.amount_m, e.phase_rad])
    }
    fn revolution_basis(&self) -> Option<&dyn RevolutionBasis> {
        Some(self)
    }
}

impl RevolutionBasis for Eccentricity {
    fn unit_effects(&self, _: usize) -> Vec<Effect> {
        vec![Eccentricity::pinion(UNIT_M, 0.0), Eccentricity::pinion(UNIT_M, FRAC_PI_2)]
    }
    fn n_columns(&self, _: usize) -> usize {
        2
    }
    /// The two bases rotated by the revolution offset s (a phase of 2π s / z_p).
    fn columns(&self, p: &Prepared, s: i64, teeth: usize) -> Vec<Vec<f64>> {
        let d = 2.0 * PI * s as f64 / teeth as f64;
        let (sd, cdl) = d.sin_cos();
        let sb = &p.basis[0];
        let cb = &p.basis[1];
        vec![
            column(&p.rows, |ci, b| finite(sb[ci][b]) * cdl + finite(cb[ci][b]) * sd),
            column(&p.rows, |ci, b| finite(cb[ci][b]) * cdl - finite(sb[ci][b]) * sd),
        ]
    }
    /// The phase difference to the first run, in whole mesh cycles.
    fn offset(&self, first: &[f64], x: &[f64], teeth: usize) -> i64 {
        let (p0, q0) = (first[0], first[1]);
        let d = x[1].atan2(x[0]) - q0.atan2(p0);
        ((d * teeth as f64 / (2.0 * PI)).round() as i64).rem_euclid(teeth as i64)
    }
    fn solution_effect(&self, x: &[f64]) -> Effect {
        let (p, q) = (x[0], x[1]);
        Eccentricity::pinion((p * p + q * q).sqrt().min(0.99e-3), q.atan2(p))
    }
}
