//! The numerical studies of the paper: torque sweeps of the four classical designs,
//! friction-model comparison, tooth loads, speed sweep.

use crate::analysis::{self, PairModel, StaticDesignResult};
use crate::config::Rig;
use crate::dynamics::friction::FrictionModel;
use crate::dynamics::{self, DynamicSettings, DynamicSolution, DynamicsError, OperatingPoint};
use crate::geometry::relief::ReliefDesign;
use crate::geometry::GearPair;
use crate::metrics::DynamicMetrics;
use rayon::prelude::*;
use serde::Serialize;

/// rpm → rad/s.
pub fn rpm(v: f64) -> f64 {
    v * std::f64::consts::PI / 30.0
}

/// Everything a dynamic study needs besides the design and the operating point.
#[derive(Clone, Copy)]
pub struct Rigging<'a> {
    /// Pair model (stiffness, static model).
    pub model: &'a PairModel,
    /// Pair used by the dynamics (may differ from `model.pair()` in masses/inertias).
    pub pair: &'a GearPair,
    /// Rig.
    pub rig: &'a Rig,
    /// Friction model.
    pub friction: &'a FrictionModel,
    /// Solver settings.
    pub settings: &'a DynamicSettings,
}

impl Rigging<'_> {
    /// One operating point of one design (mesh profile built at the case's torque, eq. 14).
    pub fn simulate(&self, design: &ReliefDesign, torque_nm: f64, speed_rad_s: f64) -> Result<DynamicSolution, DynamicsError> {
        let profile = self.model.mesh_profile(design, torque_nm);
        dynamics::simulate(self.pair, self.rig, &profile, self.friction, &OperatingPoint { torque_nm, speed_rad_s }, self.settings)
    }
}

/// Metrics of the four designs over a torque grid at one speed.
#[derive(Debug, Clone, Serialize)]
pub struct TorqueSweep {
    /// Torques (N·m).
    pub torques_nm: Vec<f64>,
    /// Pinion speed (rad/s).
    pub speed_rad_s: f64,
    /// Design names.
    pub designs: Vec<String>,
    /// `[design][torque]` metrics (NaN for a failed point).
    pub metrics: Vec<Vec<DynamicMetrics>>,
    /// `[design][torque]`: a stable periodic steady state was found.
    pub converged: Vec<Vec<bool>>,
    /// `[design][torque]`: the linear model predicts tension somewhere (contact loss).
    pub contact_lost: Vec<Vec<bool>>,
}

impl TorqueSweep {
    /// `[design][torque]` values of one metric.
    pub fn values(&self, f: impl Fn(&DynamicMetrics) -> f64) -> Vec<Vec<f64>> {
        self.metrics.iter().map(|row| row.iter().map(&f).collect()).collect()
    }

    /// Index of a design by name.
    pub fn design(&self, name: &str) -> Option<usize> {
        self.designs.iter().position(|d| d == name)
    }
}

/// Torque sweep of `designs` at `speed_rad_s` (rayon over designs × torques).
pub fn torque_sweep(r: &Rigging<'_>, designs: &[ReliefDesign], torques_nm: &[f64], speed_rad_s: f64) -> Result<TorqueSweep, DynamicsError> {
    let cases: Vec<(usize, usize)> = (0..designs.len()).flat_map(|d| (0..torques_nm.len()).map(move |t| (d, t))).collect();
    let sols: Vec<Result<(DynamicMetrics, bool, bool), DynamicsError>> = cases
        .par_iter()
        .map(|&(d, t)| r.simulate(&designs[d], torques_nm[t], speed_rad_s).map(|s| (s.metrics, s.status.is_converged(), s.contact_lost)))
        .collect();
    let nt = torques_nm.len();
    let mut metrics = vec![Vec::with_capacity(nt); designs.len()];
    let mut converged = vec![Vec::with_capacity(nt); designs.len()];
    let mut lost = vec![Vec::with_capacity(nt); designs.len()];
    for ((d, _), s) in cases.iter().zip(sols) {
        let (m, c, l) = s?;
        metrics[*d].push(m);
        converged[*d].push(c);
        lost[*d].push(l);
    }
    Ok(TorqueSweep {
        torques_nm: torques_nm.to_vec(),
        speed_rad_s,
        designs: designs.iter().map(|d| d.name.clone()).collect(),
        metrics,
        converged,
        contact_lost: lost,
    })
}

/// Harris sweeps (static p-p STE vs torque) of the designs.
pub fn static_sweeps(model: &PairModel, designs: &[ReliefDesign], torques_nm: &[f64], reference_nm: f64) -> Vec<StaticDesignResult> {
    designs.iter().map(|d| analysis::static_design(model, d, torques_nm, reference_nm)).collect()
}

/// p-p metrics of the designs over a speed grid at one torque.
#[derive(Debug, Clone, Serialize)]
pub struct SpeedSweep {
    /// Speeds (rpm).
    pub speeds_rpm: Vec<f64>,
    /// Torque (N·m).
    pub torque_nm: f64,
    /// Design names.
    pub designs: Vec<String>,
    /// `[design][speed]` p-p DTE (m).
    pub dte_pp_m: Vec<Vec<f64>>,
    /// `[design][speed]` p-p ΣN (N).
    pub normal_pp_n: Vec<Vec<f64>>,
    /// `[design][speed]` p-p pinion OLOA bearing force (N).
    pub oloa_pp_n: Vec<Vec<f64>>,
    /// `[design][speed]` p-p pinion LOA bearing force (N).
    pub loa_pp_n: Vec<Vec<f64>>,
    /// `[design][speed]` stable periodic steady state found.
    pub converged: Vec<Vec<bool>>,
}

/// Speed sweep at `torque_nm` (rayon over designs × speeds; one mesh profile per design).
pub fn speed_sweep(r: &Rigging<'_>, designs: &[ReliefDesign], speeds_rpm: &[f64], torque_nm: f64) -> Result<SpeedSweep, DynamicsError> {
    let profiles: Vec<_> = designs.par_iter().map(|d| r.model.mesh_profile(d, torque_nm)).collect();
    let cases: Vec<(usize, usize)> = (0..designs.len()).flat_map(|d| (0..speeds_rpm.len()).map(move |s| (d, s))).collect();
    let sols: Vec<Result<DynamicMetrics, DynamicsError>> = cases
        .par_iter()
        .map(|&(d, s)| {
            dynamics::simulate(
                r.pair,
                r.rig,
                &profiles[d],
                r.friction,
                &OperatingPoint { torque_nm, speed_rad_s: rpm(speeds_rpm[s]) },
                r.settings,
            )
            .map(|sol| {
                let mut m = sol.metrics;
                if !sol.status.is_converged() {
                    m = DynamicMetrics::nan();
                }
                m
            })
        })
        .collect();
    let nd = designs.len();
    let mut out = SpeedSweep {
        speeds_rpm: speeds_rpm.to_vec(),
        torque_nm,
        designs: designs.iter().map(|d| d.name.clone()).collect(),
        dte_pp_m: vec![vec![]; nd],
        normal_pp_n: vec![vec![]; nd],
        oloa_pp_n: vec![vec![]; nd],
        loa_pp_n: vec![vec![]; nd],
        converged: vec![vec![]; nd],
    };
    for ((d, _), m) in cases.iter().zip(sols) {
        let m = m?;
        out.converged[*d].push(m.dte.pp.is_finite());
        out.dte_pp_m[*d].push(m.dte.pp);
        out.normal_pp_n[*d].push(m.normal_load_total.pp);
        out.oloa_pp_n[*d].push(m.bearing_pinion_oloa.pp);
        out.loa_pp_n[*d].push(m.bearing_pinion_loa.pp);
    }
    Ok(out)
}

/// Index of the smallest finite value (None if none is finite).
pub fn argmin(v: &[f64]) -> Option<usize> {
    v.iter().enumerate().filter(|(_, x)| x.is_finite()).min_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i)
}

/// Index of the largest finite value (None if none is finite).
pub fn argmax(v: &[f64]) -> Option<usize> {
    v.iter().enumerate().filter(|(_, x)| x.is_finite()).max_by(|a, b| a.1.total_cmp(b.1)).map(|(i, _)| i)
}

/// Element-wise ratio a/b (NaN where b is 0 or non-finite).
pub fn ratio(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| if y.is_finite() && *y != 0.0 { x / y } else { f64::NAN }).collect()
}

/// Median of the finite values (NaN if none).
pub fn median(v: &[f64]) -> f64 {
    let mut f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        return f64::NAN;
    }
    f.sort_by(|a, b| a.total_cmp(b));
    let n = f.len();
    if n % 2 == 1 {
        f[n / 2]
    } else {
        0.5 * (f[n / 2 - 1] + f[n / 2])
    }
}

/// p-p ΣN over a torque × speed grid: `[design][speed][torque]` (N), NaN where no stable
/// steady state. One mesh profile per (design, torque), reused over the speeds.
pub fn torque_speed_map(
    r: &Rigging<'_>,
    designs: &[ReliefDesign],
    torques_nm: &[f64],
    speeds_rpm: &[f64],
) -> Result<Vec<Vec<Vec<f64>>>, DynamicsError> {
    let pairs: Vec<(usize, usize)> = (0..designs.len()).flat_map(|d| (0..torques_nm.len()).map(move |t| (d, t))).collect();
    let profiles: Vec<_> = pairs.par_iter().map(|&(d, t)| r.model.mesh_profile(&designs[d], torques_nm[t])).collect();
    let cases: Vec<(usize, usize)> = (0..pairs.len()).flat_map(|p| (0..speeds_rpm.len()).map(move |s| (p, s))).collect();
    let vals: Vec<Result<f64, DynamicsError>> = cases
        .par_iter()
        .map(|&(p, s)| {
            let (_, t) = pairs[p];
            dynamics::simulate(
                r.pair,
                r.rig,
                &profiles[p],
                r.friction,
                &OperatingPoint { torque_nm: torques_nm[t], speed_rad_s: rpm(speeds_rpm[s]) },
                r.settings,
            )
            .map(|sol| if sol.status.is_converged() { sol.metrics.normal_load_total.pp } else { f64::NAN })
        })
        .collect();
    let mut out = vec![vec![vec![f64::NAN; torques_nm.len()]; speeds_rpm.len()]; designs.len()];
    for (&(p, s), v) in cases.iter().zip(vals) {
        let (d, t) = pairs[p];
        out[d][s][t] = v?;
    }
    Ok(out)
}
