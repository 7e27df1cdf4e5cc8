//! Shared fixtures of the dynamics tests: the NASA pair from `configs/nasa-28t.toml` and
//! mesh profiles from a local, exact 1-slice static load sharing (the real static model
//! lives in `src/contact/`; this helper is deliberately independent of it).
#![allow(dead_code)]

use gearopt::config::Config;
use gearopt::contact::MeshStiffnessProfile;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::{DynamicSettings, OperatingPoint};
use gearopt::geometry::GearPair;
use std::path::Path;

/// N·m per lb-in.
pub const LBIN: f64 = 0.112_984_829;

/// rad/s per rpm.
pub fn rpm(v: f64) -> f64 {
    v * std::f64::consts::PI / 30.0
}

/// The NASA pair config.
pub fn nasa() -> Config {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml");
    Config::load(&path).expect("configs/nasa-28t.toml must load")
}

/// Single-pair stiffness table (s from A, k) of `tests/data/stiffness/nasa-28t-single-pair.csv`.
pub fn stiffness_table() -> (Vec<f64>, Vec<f64>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/stiffness/nasa-28t-single-pair.csv");
    let text = std::fs::read_to_string(path).expect("stiffness table");
    let mut s = vec![];
    let mut k = vec![];
    for line in text.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let mut it = line.split(',');
        s.push(it.next().unwrap().trim().parse::<f64>().unwrap());
        k.push(it.next().unwrap().trim().parse::<f64>().unwrap());
    }
    (s, k)
}

fn lerp(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    if x <= xs[0] {
        return ys[0];
    }
    for j in 0..xs.len() - 1 {
        if x <= xs[j + 1] {
            let w = (x - xs[j]) / (xs[j + 1] - xs[j]);
            return ys[j] * (1.0 - w) + ys[j + 1] * w;
        }
    }
    *ys.last().unwrap()
}

/// Exact 1-slice load sharing: δ with Σ k_i (δ − e_i)₊ = W; returns (δ, N_i).
pub fn share(k: &[f64], e: &[f64], w: f64) -> (f64, Vec<f64>) {
    let mut idx: Vec<usize> = (0..k.len()).collect();
    idx.sort_by(|&a, &b| e[a].total_cmp(&e[b]));
    let mut ksum = 0.0;
    let mut kesum = 0.0;
    let mut delta = f64::NAN;
    for (m, &i) in idx.iter().enumerate() {
        ksum += k[i];
        kesum += k[i] * e[i];
        let d = (w + kesum) / ksum;
        let next = idx.get(m + 1).map_or(f64::INFINITY, |&j| e[j]);
        if d <= next {
            delta = d;
            break;
        }
    }
    let n = (0..k.len()).map(|i| (k[i] * (delta - e[i])).max(0.0)).collect();
    (delta, n)
}

/// Mesh profile from a single-pair stiffness k(s) and separation e(s), solving the static
/// load sharing at `torque_nm` on the grid s_j = j λ/n.
pub fn profile_from(
    pair: &GearPair,
    torque_nm: f64,
    n: usize,
    k_of: &dyn Fn(f64) -> f64,
    e_of: &dyn Fn(f64) -> f64,
) -> MeshStiffnessProfile {
    let lambda = pair.base_pitch_m;
    let z = pair.path_length_m;
    let h = lambda / n as f64;
    let count = (z / h).floor() as usize + 1;
    let s_m: Vec<f64> = (0..count).map(|j| j as f64 * h).collect();
    let w = torque_nm / pair.pinion.base_radius_m;
    let mut k_eff = vec![];
    let mut load = vec![];
    for &s in &s_m {
        // all positions engaged together with s
        let mut pos = vec![s];
        for m in 1..3 {
            for sign in [-1.0, 1.0] {
                let q = s + sign * m as f64 * lambda;
                if (0.0..=z).contains(&q) {
                    pos.push(q);
                }
            }
        }
        let ks: Vec<f64> = pos.iter().map(|&q| k_of(q)).collect();
        let es: Vec<f64> = pos.iter().map(|&q| e_of(q)).collect();
        let (delta, nn) = share(&ks, &es, w);
        load.push(nn[0]);
        k_eff.push(nn[0] / delta);
    }
    MeshStiffnessProfile {
        k_contact_n_per_m: s_m.iter().map(|&s| k_of(s)).collect(),
        separation_m: s_m.iter().map(|&s| e_of(s)).collect(),
        s_m,
        path_length_m: z,
        k_eff_n_per_m: k_eff,
        static_load_n: load,
        torque_nm,
        corner: None,
    }
}

/// Profile of the unmodified NASA pair from the stiffness table.
pub fn table_profile(pair: &GearPair, torque_nm: f64, n: usize) -> MeshStiffnessProfile {
    let (ts, tk) = stiffness_table();
    let scale = pair.path_length_m / ts.last().unwrap();
    let k_of = move |s: f64| lerp(&ts, &tk, s / scale);
    profile_from(pair, torque_nm, n, &k_of, &|_| 0.0)
}

/// Table profile with linear tip relief of `amount` over `length` at both ends of the path.
pub fn relief_profile(pair: &GearPair, torque_nm: f64, n: usize, amount: f64, length: f64) -> MeshStiffnessProfile {
    let (ts, tk) = stiffness_table();
    let z = pair.path_length_m;
    let scale = z / ts.last().unwrap();
    let k_of = move |s: f64| lerp(&ts, &tk, s / scale);
    let e_of = move |s: f64| amount * ((length - s) / length).max(0.0) + amount * ((s - (z - length)) / length).max(0.0);
    profile_from(pair, torque_nm, n, &k_of, &e_of)
}

/// Constant-stiffness profile.
pub fn constant_profile(pair: &GearPair, torque_nm: f64, k: f64, n: usize) -> MeshStiffnessProfile {
    MeshStiffnessProfile::constant(k, pair.path_length_m, pair.base_pitch_m, n, torque_nm, pair.pinion.base_radius_m)
}

/// Operating point in lb-in and rpm.
pub fn op(torque_lbin: f64, speed_rpm: f64) -> OperatingPoint {
    OperatingPoint { torque_nm: torque_lbin * LBIN, speed_rad_s: rpm(speed_rpm) }
}

/// Coulomb friction.
pub fn coulomb(mu: f64) -> FrictionModel {
    FrictionModel::Coulomb { mu_avg: mu }
}

/// Smoothed Coulomb (model IV).
pub fn smooth(mu: f64, phi: f64) -> FrictionModel {
    FrictionModel::Smooth { mu_avg: mu, phi_per_m: phi }
}

/// Default settings with a given number of steps.
/// Exactly `n` samples (and minimum RK4 steps) per mesh period: an explicit resolution, so
/// the automatic mode rule (`samples_per_mode_period`) is off.
pub fn settings(n: usize) -> DynamicSettings {
    DynamicSettings { steps_per_cycle: n, samples_per_mode_period: 0, ..DynamicSettings::default() }
}

/// Relative difference |a − b|/|b|.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
