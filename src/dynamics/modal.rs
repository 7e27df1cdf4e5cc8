//! Natural frequencies of the mean-stiffness (linear time-invariant) system and the
//! speeds at which a mesh harmonic meets one of them.
//!
//! With the time-varying mesh stiffness replaced by its period mean
//! k̄ = (1/λ)∫₀^Z k_eff(s) ds (the same mean the dynamics uses for its damping), the LOA
//! subsystem in (u = r_bp θ_p − r_bg θ_g, x_p, x_g) is M q̈ + K q = 0 with
//! M = diag(m_e, m_p, m_g) and K = k̄ v vᵀ + diag(0, k_px, k_gx), v = (1, 1, −1)
//! (δ = u + x_p − x_g). The eigenvalues of the symmetric M^{-1/2} K M^{-1/2} are found
//! by cyclic Jacobi rotations (3 × 3; no extra dependency). The OLOA oscillators are
//! uncoupled: ω² = k_py/m_p and k_gy/m_g.
//!
//! A resonance of mesh harmonic n with mode f_j happens at the pinion speed where
//! n · f_mesh = f_j, f_mesh = z_p Ω_p/(2π), i.e. Ω_p = 2π f_j/(n z_p).

use crate::config::Rig;
use crate::contact::MeshStiffnessProfile;
use crate::geometry::GearPair;
use serde::Serialize;

/// One natural mode of the mean-stiffness system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Short name, e.g. `LOA-1` (lowest LOA/torsional mode), `OLOA-pinion`.
    pub name: String,
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Share of the modal strain energy stored in the mesh spring (0…1): ≈ 1 for the
    /// "mesh mode" that the mesh excitation drives hardest.
    pub mesh_energy_fraction: f64,
}

/// A speed at which a mesh harmonic coincides with a natural frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resonance {
    /// Mode name.
    pub mode: String,
    /// Mesh harmonic n (n · f_mesh = f_mode).
    pub harmonic: u32,
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
}

/// Period-mean mesh stiffness k̄ = (1/λ) ∫₀^Z k_eff(s) ds of a profile (N/m), trapezoidal.
pub fn mean_mesh_stiffness(mesh: &MeshStiffnessProfile, base_pitch_m: f64) -> f64 {
    let s = &mesh.s_m;
    let k = &mesh.k_eff_n_per_m;
    let n = s.len().min(k.len());
    let mut acc = 0.0;
    for j in 1..n {
        acc += 0.5 * (k[j] + k[j - 1]) * (s[j] - s[j - 1]);
    }
    if base_pitch_m > 0.0 {
        acc / base_pitch_m
    } else {
        f64::NAN
    }
}

/// Eigenvalues and eigenvectors (columns) of a symmetric 3 × 3 matrix, ascending.
#[allow(clippy::needless_range_loop)]
fn jacobi3(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _sweep in 0..100 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        let scale = a[0][0].abs() + a[1][1].abs() + a[2][2].abs();
        if off <= 1e-15 * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for (p, q) in [(0usize, 1usize), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← Jᵀ A J with the rotation in the (p, q) plane.
            for k in 0..3 {
                let akp = a[k][p];
                let akq = a[k][q];
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let apk = a[p][k];
                let aqk = a[q][k];
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in v.iter_mut() {
                let vp = row[p];
                let vq = row[q];
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut idx = [0usize, 1, 2];
    idx.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let vals = [a[idx[0]][idx[0]], a[idx[1]][idx[1]], a[idx[2]][idx[2]]];
    let mut vecs = [[0.0; 3]; 3];
    for (col, &i) in idx.iter().enumerate() {
        for r in 0..3 {
            vecs[r][col] = v[r][i];
        }
    }
    (vals, vecs)
}

/// Natural modes of the mean-stiffness system with mesh stiffness `k_mean` (N/m):
/// three LOA/torsional modes (ascending) and the two OLOA bearing modes; translational
/// masses include the supports' participating masses ([`Rig::support_mass_kg`]).
#[allow(clippy::needless_range_loop)]
pub fn natural_modes(pair: &GearPair, rig: &Rig, k_mean: f64) -> Vec<Mode> {
    let me = pair.equivalent_mass_kg();
    let sm = rig.support_mass_kg;
    let m = [me, pair.pinion.mass_kg + sm[0], pair.gear.mass_kg + sm[2]];
    let vdir = [1.0, 1.0, -1.0];
    let mut k = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            k[i][j] = k_mean * vdir[i] * vdir[j];
        }
    }
    k[1][1] += rig.k_pinion_loa;
    k[2][2] += rig.k_gear_loa;
    let mut a = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            a[i][j] = k[i][j] / (m[i] * m[j]).sqrt();
        }
    }
    let mut modes = Vec::new();
    if m.iter().all(|v| v.is_finite() && *v > 0.0) && a.iter().flatten().all(|v| v.is_finite()) {
        let (vals, vecs) = jacobi3(a);
        for c in 0..3 {
            // physical mode shape q = M^{-1/2} φ; mesh strain energy k̄ (vᵀq)² over qᵀKq = ω².
            let q: Vec<f64> = (0..3).map(|r| vecs[r][c] / m[r].sqrt()).collect();
            let delta: f64 = (0..3).map(|r| vdir[r] * q[r]).sum();
            let total: f64 = (0..3).map(|i| (0..3).map(|j| q[i] * k[i][j] * q[j]).sum::<f64>()).sum();
            let frac = if total > 0.0 { (k_mean * delta * delta / total).clamp(0.0, 1.0) } else { f64::NAN };
            modes.push(Mode {
                name: format!("LOA-{}", c + 1),
                frequency_hz: vals[c].max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                mesh_energy_fraction: frac,
            });
        }
    }
    let osc = |kk: f64, mm: f64| (kk / mm).sqrt() / (2.0 * std::f64::consts::PI);
    modes.push(Mode {
        name: "OLOA-pinion".into(),
        frequency_hz: osc(rig.k_pinion_oloa, pair.pinion.mass_kg + sm[1]),
        mesh_energy_fraction: 0.0,
    });
    modes.push(Mode { name: "OLOA-gear".into(), frequency_hz: osc(rig.k_gear_oloa, pair.gear.mass_kg + sm[3]), mesh_energy_fraction: 0.0 });
    modes
}

/// Pinion speed (rpm) at which mesh harmonic `n` equals `f_hz`.
pub fn resonance_speed_rpm(f_hz: f64, harmonic: u32, pinion_teeth: u32) -> f64 {
    60.0 * f_hz / (harmonic as f64 * pinion_teeth as f64)
}

/// All speeds within `[lo_rpm, hi_rpm]` at which mesh harmonics 1…`max_harmonic` meet a mode.
pub fn resonances(modes: &[Mode], pinion_teeth: u32, max_harmonic: u32, lo_rpm: f64, hi_rpm: f64) -> Vec<Resonance> {
    let mut out = Vec::new();
    for m in modes {
        for n in 1..=max_harmonic {
            let rpm = resonance_speed_rpm(m.frequency_hz, n, pinion_teeth);
            if rpm.is_finite() && rpm >= lo_rpm && rpm <= hi_rpm {
                out.push(Resonance { mode: m.name.clone(), harmonic: n, frequency_hz: m.frequency_hz, speed_rpm: rpm });
            }
        }
    }
    out.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_diagonalises() {
        let a = [[4.0, 1.0, 0.5], [1.0, 3.0, -0.2], [0.5, -0.2, 1.0]];
        let (vals, vecs) = jacobi3(a);
        for c in 0..3 {
            for r in 0..3 {
                let av: f64 = (0..3).map(|k| a[r][k] * vecs[k][c]).sum();
                assert!((av - vals[c] * vecs[r][c]).abs() < 1e-12);
            }
        }
        assert!(vals[0] <= vals[1] && vals[1] <= vals[2]);
        let trace: f64 = vals.iter().sum();
        assert!((trace - 8.0).abs() < 1e-12);
    }

    #[test]
    fn resonance_speed_formula() {
        // 28 teeth, 2275 Hz mesh at 4875 rpm
        assert!((resonance_speed_rpm(2275.0, 1, 28) - 4875.0).abs() < 1e-9);
        assert!((resonance_speed_rpm(3.0 * 2275.0, 3, 28) - 4875.0).abs() < 1e-9);
    }
}
