//! Memo of the simulations of one diagnosis: the simulated signals of a model variant at
//! an operating point, and the static mesh profile behind them.
//!
//! A diagnosis simulates the same variant at the same operating point many times: the
//! best point of every Nelder–Mead fit is evaluated again for its record, the calibrated
//! and the named models are evaluated at both phase estimates and with the report's
//! samples, the friction-law and relief steps refit from the search's optimum, and the
//! linear fits of the once-per-revolution candidates share their base model. The static
//! contact of a pair (the mesh profile k_i(s), seed eq. 14, `contact::statics`) depends only
//! on the stiffness calibration κ, the relief and the torque, not on friction, damping,
//! the rig or the formulation, so variants that differ only there share it.
//!
//! Both the simulation and the static solution are deterministic functions of their
//! inputs, so a memo hit returns exactly what the computation would (the diagnosis is
//! unchanged bit for bit; `memo::tests` checks a first answer and a hit against the simulation itself, bit for bit). Keys are exact: the
//! variant serialised (serde_json writes every `f64` in its shortest round-trip form, so two
//! keys are equal only for equal parameters), the operating point's and κ's bits. The memo
//! holds at most [`MAX_BYTES`] of signals and [`MAX_PROFILES`] profiles; past that it is
//! emptied (a later request computes again).

use super::variant::{ModelSignals, ModelVariant};
use super::DiagnoseError;
use crate::contact::MeshStiffnessProfile;
use crate::dynamics::OperatingPoint;
use crate::geometry::relief::ReliefDesign;
use crate::model::PairModel;
use std::collections::HashMap;
use std::sync::{Arc, Mutex};

/// Largest memory of the memoised signals (bytes, approximate: the series' samples).
pub const MAX_BYTES: usize = 256 << 20;

/// Largest number of memoised static mesh profiles.
pub const MAX_PROFILES: usize = 4096;

/// The memo of one diagnosis (shared by every [`super::fit::Problem`] of it).
#[derive(Default)]
pub struct Memo {
    signals: Mutex<SignalMap>,
    profiles: Mutex<HashMap<ProfileKey, Arc<MeshStiffnessProfile>>>,
}

#[derive(Default)]
struct SignalMap {
    map: HashMap<String, Arc<ModelSignals>>,
    bytes: usize,
}

/// κ, the relief (serialised) and the torque, by their bits.
type ProfileKey = (u64, String, u64);

fn signal_bytes(s: &ModelSignals) -> usize {
    let n: usize = s.series.values().map(Vec::len).sum::<usize>() + s.pair_load.iter().chain(&s.pair_friction).map(Vec::len).sum::<usize>();
    8 * n + 256
}

impl Memo {
    /// The signals of `v` at `op` (`steps_per_cycle` samples per mesh cycle), simulated
    /// once. A failed simulation is not kept (it is computed again when asked again).
    pub fn signals(
        &self,
        model: &PairModel,
        v: &ModelVariant,
        op: &OperatingPoint,
        steps_per_cycle: usize,
    ) -> Result<Arc<ModelSignals>, DiagnoseError> {
        // a variant that cannot be written as a key is simulated without the memo (an empty
        // key would make every such variant share one result)
        let Ok(variant) = serde_json::to_string(v) else {
            return Ok(Arc::new(v.signals_with(model, op, steps_per_cycle, |m, relief, torque| self.profile(m, relief, torque))?));
        };
        let key = format!("{variant}|{:x}|{:x}|{steps_per_cycle}", op.torque_nm.to_bits(), op.speed_rad_s.to_bits());
        if let Some(s) = self.signals.lock().ok().and_then(|m| m.map.get(&key).cloned()) {
            return Ok(s);
        }
        let sig = Arc::new(v.signals_with(model, op, steps_per_cycle, |m, relief, torque| self.profile(m, relief, torque))?);
        if let Ok(mut m) = self.signals.lock() {
            let b = signal_bytes(&sig);
            if m.bytes + b > MAX_BYTES {
                *m = SignalMap::default();
            }
            m.bytes += b;
            m.map.insert(key, sig.clone());
        }
        Ok(sig)
    }

    /// The static mesh profile of `model` (its stiffness scale κ) with `relief` at
    /// `torque_nm`, solved once.
    pub fn profile(&self, model: &PairModel, relief: &ReliefDesign, torque_nm: f64) -> Arc<MeshStiffnessProfile> {
        let Ok(r) = serde_json::to_string(relief) else {
            return Arc::new(model.mesh_profile(relief, torque_nm));
        };
        let key = (model.stiffness_scale.to_bits(), r, torque_nm.to_bits());
        if let Some(p) = self.profiles.lock().ok().and_then(|m| m.get(&key).cloned()) {
            return p;
        }
        let p = Arc::new(model.mesh_profile(relief, torque_nm));
        if let Ok(mut m) = self.profiles.lock() {
            if m.len() >= MAX_PROFILES {
                m.clear();
            }
            m.insert(key, p.clone());
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnose::candidates::{Effect, SlidingFriction};
    use crate::dynamics::friction::FrictionKind;

    /// A memo's first answer and its hit are the simulation itself, bit for bit (Debug
    /// writes every f64 in its shortest round-trip form), and two variants that differ in
    /// one parameter do not share a key.
    #[test]
    fn a_memo_hit_is_the_simulation_bit_for_bit() {
        let model = PairModel::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml"), None).expect("config");
        let op = OperatingPoint { torque_nm: 45.19, speed_rad_s: 510.5 };
        let memo = Memo::default();
        let friction = |mu| {
            ModelVariant::nominal().with(Effect::SlidingFriction(SlidingFriction { model: FrictionKind::Coulomb, mu, phi_per_m: None }))
        };
        let mut seen = Vec::new();
        for v in [ModelVariant::nominal(), friction(0.05), friction(0.050001)] {
            let direct = format!("{:?}", v.signals(&model, &op, 64).expect("simulation"));
            let first = format!("{:?}", memo.signals(&model, &v, &op, 64).expect("memo"));
            let hit = format!("{:?}", memo.signals(&model, &v, &op, 64).expect("memo hit"));
            assert!(direct == first && first == hit, "memo differs from the simulation for {v:?}");
            assert!(!seen.contains(&direct), "two variants gave one result: a shared key");
            seen.push(direct);
        }
    }
}
