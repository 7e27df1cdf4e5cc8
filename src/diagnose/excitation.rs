//! Kinematic displacement excitation ε(t) of the spacing-error and eccentricity effects.
//!
//! The dynamics has gained the excitation input (N_i = k_i(δ − ε_i) + c_i(δ̇ − ε̇_i),
//! [`crate::dynamics::simulate_excited`], periodic over one revolution for the 28/28 pair),
//! so no separate superposition solver is needed here: the effects are mapped onto
//! [`crate::dynamics::Excitation`] and simulated by the dynamics itself. Export and fitting
//! use this same mapping.
//!
//! - `spacing_error`: per-pinion-tooth cumulative (index) deviation along the LOA, m, tooth j
//!   entering at A at the start of mesh cycle j of the model (mean removed).
//! - `eccentricity`: runout e of the pinion or gear, ε(t) = e sin(Ω t + φ).

use super::effect::{Effect, GearSide};
use crate::dynamics::Excitation as DynExcitation;

/// The excitation of a set of effects (spacing error and eccentricity are summed).
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    /// The dynamics' excitation terms.
    pub terms: Vec<DynExcitation>,
}

impl Excitation {
    /// Builds ε(t) from spacing-error / eccentricity effects (others are ignored).
    pub fn from_effects(effects: &[&Effect]) -> Excitation {
        let mut terms = Vec::new();
        for e in effects {
            match e {
                Effect::SpacingError { deviations_m } => {
                    terms.push(DynExcitation::SpacingError { pinion_m: deviations_m.clone(), gear_m: vec![] })
                }
                Effect::Eccentricity { gear, amount_m, phase_rad } => terms.push(match gear {
                    GearSide::Gear => {
                        DynExcitation::Eccentricity { pinion_m: 0.0, pinion_phase_rad: 0.0, gear_m: *amount_m, gear_phase_rad: *phase_rad }
                    }
                    _ => {
                        DynExcitation::Eccentricity { pinion_m: *amount_m, pinion_phase_rad: *phase_rad, gear_m: 0.0, gear_phase_rad: 0.0 }
                    }
                }),
                _ => {}
            }
        }
        Excitation { terms }
    }
}

/// `d` with its mean removed.
pub fn remove_mean(d: &[f64]) -> Vec<f64> {
    let m = d.iter().sum::<f64>() / d.len().max(1) as f64;
    d.iter().map(|x| x - m).collect()
}

/// Seeded Gaussian per-tooth deviations with the given RMS (mean removed, rescaled).
pub fn seeded_spacing(teeth: usize, rms_m: f64, seed: u64) -> Vec<f64> {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let raw: Vec<f64> = (0..teeth.max(1)).map(|_| StandardNormal.sample(&mut rng)).collect();
    let d = remove_mean(&raw);
    let r = (d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt();
    if r > 0.0 {
        d.iter().map(|x| x * rms_m / r).collect()
    } else {
        d
    }
}
