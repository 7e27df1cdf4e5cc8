//! The model variant that turns a [`PairModel`] plus effects into the inputs of
//! [`dynamics::simulate`], and the measurable signals of its solution.
//!
//! The effects ([`super::candidates`]) are the simulator's own options, not a second
//! model: friction is a [`FrictionModel`], tip relief a [`ReliefDesign`] fed through the
//! static model to the mesh profile, contact loss the [`Formulation::Separation`],
//! bearing stiffness and mesh damping scale the rig. Spacing error and eccentricity are
//! a kinematic displacement excitation ε(t), periodic over one pinion revolution (see
//! [`super::excitation`]). Export (`--effect`) and fitting use exactly this code.

use super::candidates::{Build, Effect};
use super::DiagnoseError;
use crate::contact::MeshStiffnessProfile;
use crate::dynamics::friction::{FrictionModel, Lubricant};
use crate::dynamics::{self, DynamicSettings, DynamicSolution, OperatingPoint};
use crate::geometry::relief::ReliefDesign;
use crate::measure::Channel;
use crate::model::PairModel;
use crate::study::{Problem, Progress};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Nominal-parameter calibration (not an effect): uncertain nominal values adjusted
/// before effects are tested. DC offsets per channel are handled in the comparison.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Calibration {
    /// Scale of the single-pair (compliance) mesh stiffness.
    pub mesh_stiffness_scale: f64,
}

impl Default for Calibration {
    fn default() -> Self {
        Calibration { mesh_stiffness_scale: 1.0 }
    }
}

/// A model variant: the nominal model of the config, a calibration, and effects.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct ModelVariant {
    /// Nominal-parameter calibration.
    pub calibration: Calibration,
    /// Effects, applied in order (a later effect of the same slot, [`Effect::slot`],
    /// replaces an earlier one).
    pub effects: Vec<Effect>,
}

/// Friction lubricant of the config (NASA default when the config has none).
pub fn lubricant_of(model: &PairModel) -> Lubricant {
    model.config.lubricant.unwrap_or_else(Lubricant::nasa_default)
}

impl ModelVariant {
    /// The nominal model (no effect, no calibration).
    pub fn nominal() -> Self {
        ModelVariant::default()
    }

    /// This variant with one more effect.
    pub fn with(&self, e: Effect) -> ModelVariant {
        let mut v = self.clone();
        v.effects.retain(|x| x.slot() != e.slot());
        v.effects.push(e);
        v
    }

    /// The study problem of this variant: the pair model with the calibrated stiffness,
    /// and the plant with the variant's rig, friction law, formulation and kinematic
    /// excitation; plus the relief design it implies (each effect modifies one part,
    /// [`Effect::apply`]).
    pub fn problem(&self, model: &PairModel, steps_per_cycle: usize) -> Result<(Problem, ReliefDesign), DiagnoseError> {
        let mut build = Build {
            rig: model.config.rig.clone(),
            friction: FrictionModel::None,
            formulation: None,
            excitation: vec![],
            relief: ReliefDesign::none(),
        };
        for e in &self.effects {
            e.apply(model, &mut build)?;
        }
        let f = self.calibration.mesh_stiffness_scale;
        if !(f.is_finite() && f > 0.1 && f < 10.0) {
            return Err(DiagnoseError::Effect {
                effect: "calibration".into(),
                message: format!("mesh stiffness scale {f} outside 0.1…10"),
            });
        }
        // the diagnosis compares at the resolution it was given (exactly steps_per_cycle)
        let mut settings = DynamicSettings { steps_per_cycle, output_cycles: 2, samples_per_mode_period: 0, ..Default::default() };
        if let Some(formulation) = build.formulation {
            settings.formulation = formulation;
        }
        let problem =
            Problem::new(model.with_stiffness_scale(f), build.friction, settings).with_rig(build.rig).with_excitation(build.excitation);
        Ok((problem, build.relief))
    }

    /// Simulates one operating point and extracts the measurable signals.
    pub fn signals(&self, model: &PairModel, op: &OperatingPoint, steps_per_cycle: usize) -> Result<ModelSignals, DiagnoseError> {
        self.signals_observed(model, op, steps_per_cycle, &())
    }

    /// As [`ModelVariant::signals`]; `progress` advances once per mesh position of the
    /// static contact solution behind the mesh profile (`model::static_work` of 1).
    pub fn signals_observed(
        &self,
        model: &PairModel,
        op: &OperatingPoint,
        steps_per_cycle: usize,
        progress: &dyn Progress,
    ) -> Result<ModelSignals, DiagnoseError> {
        self.signals_with(model, op, steps_per_cycle, |m, relief, torque| {
            std::sync::Arc::new(m.mesh_profile_observed(relief, torque, progress))
        })
    }

    /// As [`ModelVariant::signals`], the static mesh profile of the variant's pair model
    /// (its calibrated stiffness), relief and torque from `profile` (the diagnosis's memo,
    /// [`super::memo::Memo`]: the profile does not depend on the rest of the variant).
    pub fn signals_with(
        &self,
        model: &PairModel,
        op: &OperatingPoint,
        steps_per_cycle: usize,
        profile: impl FnOnce(&PairModel, &ReliefDesign, f64) -> std::sync::Arc<MeshStiffnessProfile>,
    ) -> Result<ModelSignals, DiagnoseError> {
        let (problem, relief) = self.problem(model, steps_per_cycle)?;
        let mesh = profile(&problem.model, &relief, op.torque_nm);
        let sol = dynamics::simulate(&problem.plant, &mesh, op).map_err(|e| DiagnoseError::Simulation { message: e.to_string() })?;
        let excited = !problem.plant.excitation.is_empty();
        let cycles = if excited { dynamics::excitation_period_cycles(model.pair()).unwrap_or(1) } else { 1 };
        Ok(ModelSignals::from_solution(&sol, model.pair().pinion.teeth, cycles))
    }
}

/// The measurable signals of one simulated operating point, periodic over `cycles`
/// mesh cycles (1 without excitation, z_p with a once-per-revolution excitation).
#[derive(Debug, Clone)]
pub struct ModelSignals {
    /// A converged, finite periodic steady state.
    pub ok: bool,
    /// Contact was lost somewhere in the period.
    pub contact_lost: bool,
    /// Samples per mesh cycle.
    pub samples_per_cycle: usize,
    /// Mesh cycles in one period of the series.
    pub cycles: usize,
    /// Mesh period (s).
    pub mesh_period_s: f64,
    /// Pinion teeth.
    pub pinion_teeth: u32,
    /// Mesh-periodic channels, `samples_per_cycle · cycles` values from the mesh phase 0.
    pub series: BTreeMap<Channel, Vec<f64>>,
    /// Normal load of pair #0 and #1 (for the one-tooth channels).
    pub pair_load: [Vec<f64>; 2],
    /// Friction force of pair #0 and #1 (for the one-tooth channels).
    pub pair_friction: [Vec<f64>; 2],
}

impl ModelSignals {
    /// Extracts one period of every channel from a solution.
    /// `cycles`: mesh cycles in one period of the series (1, or the excitation period).
    pub fn from_solution(sol: &DynamicSolution, pinion_teeth: u32, cycles: usize) -> ModelSignals {
        let n = sol.samples_per_cycle;
        let cycles = cycles.max(1);
        let len = n * cycles;
        let one = |v: &Vec<f64>| -> Vec<f64> { v.iter().take(len).copied().collect() };
        let ok = sol.status.is_converged() && sol.dte_m.len() >= len && n > 0 && sol.dte_m.iter().all(|x| x.is_finite());
        let mut series = BTreeMap::new();
        if ok {
            series.insert(Channel::Dte, one(&sol.dte_m));
            series.insert(Channel::Ste, one(&sol.ste_m));
            series.insert(Channel::BearingLoa, one(&sol.bearing_pinion_loa_n));
            series.insert(Channel::BearingOloa, one(&sol.bearing_pinion_oloa_n));
            series.insert(Channel::GearBearingLoa, one(&sol.bearing_gear_loa_n));
            series.insert(Channel::GearBearingOloa, one(&sol.bearing_gear_oloa_n));
            series.insert(Channel::NormalLoadTotal, one(&sol.normal_load_total_n));
            series.insert(Channel::FrictionForceTotal, one(&sol.friction_force_total_n));
        }
        let pl = if ok { [one(&sol.normal_load_n[0]), one(&sol.normal_load_n[1])] } else { [vec![], vec![]] };
        let pf = if ok { [one(&sol.friction_force_n[0]), one(&sol.friction_force_n[1])] } else { [vec![], vec![]] };
        ModelSignals {
            ok,
            contact_lost: sol.contact_lost,
            samples_per_cycle: n,
            cycles,
            mesh_period_s: sol.mesh_period_s,
            pinion_teeth,
            series,
            pair_load: pl,
            pair_friction: pf,
        }
    }

    /// Value of `channel` at `u` mesh cycles after the model's phase origin; for the
    /// one-tooth channels the instrumented tooth enters at A at the start of cycle
    /// `entry_cycle` (mod z_p). 0 for a missing channel or a failed solution.
    pub fn eval(&self, channel: Channel, u: f64, entry_cycle: i64) -> f64 {
        self.sampler(channel, entry_cycle).at(u)
    }

    /// The sampler of `channel` (instrumented tooth entering in cycle `entry_cycle`): the
    /// series looked up once, for evaluation at many times ([`Sampler::at`]).
    pub fn sampler(&self, channel: Channel, entry_cycle: i64) -> Sampler<'_> {
        let n = self.samples_per_cycle;
        let len = n * self.cycles;
        let usable = |v: &[f64]| self.ok && n > 0 && v.len() == len;
        let tooth = match channel {
            Channel::NormalLoadTooth => Some(&self.pair_load),
            Channel::FrictionForceTooth => Some(&self.pair_friction),
            _ => None,
        };
        let (v, pairs): (&[f64], _) = match tooth {
            Some(p) => (&[], Some([p[0].as_slice(), p[1].as_slice()]).filter(|p| p.iter().all(|s| usable(s)))),
            None => (self.series.get(&channel).map_or(&[][..], |v| v.as_slice()), None),
        };
        let v = if usable(v) { v } else { &[] };
        Sampler { v, pairs, n, len, cycles: self.cycles.max(1), teeth: self.pinion_teeth.max(2) as i64, entry_cycle }
    }
}

/// One channel of [`ModelSignals`] ready for evaluation at many times: linear
/// interpolation of the periodic series (period `len` samples); for a one-tooth channel
/// the load of the pair carrying the instrumented tooth (pair #1 in its entry cycle,
/// pair #0 in the next, 0 otherwise), interpolated within the cycle.
#[derive(Debug, Clone, Copy)]
pub struct Sampler<'a> {
    v: &'a [f64],
    pairs: Option<[&'a [f64]; 2]>,
    n: usize,
    len: usize,
    cycles: usize,
    teeth: i64,
    entry_cycle: i64,
}

impl Sampler<'_> {
    /// Value at `u` mesh cycles after the model's phase origin (0 for a missing channel,
    /// a failed solution or a non-finite `u`).
    #[inline]
    pub fn at(&self, u: f64) -> f64 {
        if !u.is_finite() {
            return 0.0;
        }
        match self.pairs {
            Some(p) => self.tooth_at(p, u),
            None => self.series_at(u),
        }
    }

    /// `f(k, self.at(u[k] + phi))` for every k of `range`, in order, with the same values
    /// as [`Sampler::at`]; for a mesh-periodic series over ascending `u` (the samples of a
    /// record) the period index is advanced from the previous sample's instead of a
    /// remainder per sample (the comparison's inner loop).
    #[inline]
    pub fn for_each_at(&self, u: &[f64], phi: f64, range: std::ops::Range<usize>, mut f: impl FnMut(usize, f64)) {
        let len = self.len;
        if self.pairs.is_some() || self.v.len() != len || len == 0 {
            for k in range {
                f(k, self.at(u[k] + phi));
            }
            return;
        }
        let (n, len64) = (self.n as f64, len as u64);
        // the last sample's floor(x) and its index in the period (floor(x) mod len)
        let mut last: Option<(u64, usize)> = None;
        for k in range {
            let x = (u[k] + phi) * n;
            if !(0.0..9.0e15).contains(&x) {
                f(k, self.at(u[k] + phi));
                continue;
            }
            let j0 = x as u64;
            let j = match last {
                Some((l0, lj)) if j0 >= l0 && j0 - l0 < len64 => {
                    let j = lj + (j0 - l0) as usize;
                    if j >= len {
                        j - len
                    } else {
                        j
                    }
                }
                _ => (j0 % len64) as usize,
            };
            last = Some((j0, j));
            let w = x - j0 as f64;
            let j1 = if j + 1 == len { 0 } else { j + 1 };
            f(k, self.v[j] * (1.0 - w) + self.v[j1] * w);
        }
    }

    #[inline]
    fn series_at(&self, u: f64) -> f64 {
        let len = self.len;
        if self.v.len() != len || len == 0 {
            return 0.0;
        }
        let x = u * self.n as f64;
        // floor by truncation for x ≥ 0 (the usual case: times from the record start plus a
        // phase in [0, z_p)); the Euclidean remainder otherwise
        let (j, w) = if (0.0..9.0e15).contains(&x) {
            let j0 = x as u64;
            ((j0 % len as u64) as usize, x - j0 as f64)
        } else {
            let x = x.rem_euclid(len as f64);
            let j = (x.floor() as usize).min(len - 1);
            (j, x - j as f64)
        };
        let j1 = if j + 1 == len { 0 } else { j + 1 };
        self.v[j] * (1.0 - w) + self.v[j1] * w
    }

    #[inline]
    fn tooth_at(&self, p: [&[f64]; 2], u: f64) -> f64 {
        let c = u.floor();
        let r = (c as i64 - self.entry_cycle).rem_euclid(self.teeth);
        let pair = match r {
            0 => 1,
            1 => 0,
            _ => return 0.0,
        };
        let n = self.n;
        // within the cycle: interpolate without wrapping into the next cycle
        let frac = (u - c) * n as f64;
        let cyc = (c as i64).rem_euclid(self.cycles as i64) as usize;
        let v = p[pair];
        let j = (frac.floor() as usize).min(n - 1);
        let w = frac - j as f64;
        let a = v[cyc * n + j];
        let b = if j + 1 < n { v[cyc * n + j + 1] } else { a };
        a * (1.0 - w) + b * w
    }
}
