//! Per-pair mesh quantities along the path of contact at one mean torque, the
//! interface between the static model and the dynamics.

use serde::Serialize;

/// Per-pair quantities sampled on a uniform grid s_j = j·h over [0, Z] (h = λ/n),
/// from the static loaded contact at the mean pinion torque.
///
/// - `k_eff`: seed eq. 14, k_i = N_i^static / δ^static (0 where the pair carries no load);
/// - `k_contact`: the pair's own compliance-based stiffness k^c(s) (sum over face slices);
/// - `separation`: initial separation e(s) from the profile modifications;
/// - `static_load`: N_i^static(s).
///
/// Outside [0, Z] the pair is out of mesh and every quantity is 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MeshStiffnessProfile {
    /// Grid positions from A (m), uniform, starting at 0.
    pub s_m: Vec<f64>,
    /// Path of contact length Z (m); the last grid point is ≤ Z.
    pub path_length_m: f64,
    /// Effective stiffness (seed eq. 14), N/m.
    pub k_eff_n_per_m: Vec<f64>,
    /// Compliance-based single-pair stiffness, N/m.
    pub k_contact_n_per_m: Vec<f64>,
    /// Initial separation from relief, m.
    pub separation_m: Vec<f64>,
    /// Static normal load, N.
    pub static_load_n: Vec<f64>,
    /// Mean pinion torque of the static solution (N·m).
    pub torque_nm: f64,
}

impl MeshStiffnessProfile {
    /// Linear interpolation of one of the sampled vectors at s; 0 outside [0, Z].
    pub fn interp(&self, values: &[f64], s: f64) -> f64 {
        let n = self.s_m.len();
        if n == 0 || s < 0.0 || s > self.path_length_m {
            return 0.0;
        }
        let h = if n > 1 { self.s_m[1] - self.s_m[0] } else { 1.0 };
        let u = s / h;
        let j = (u as usize).min(n - 1); // u ≥ 0: truncation is the floor
        if j + 1 >= n {
            return values[n - 1];
        }
        let w = u - j as f64;
        values[j] * (1.0 - w) + values[j + 1] * w
    }
    /// k_eff(s) (N/m).
    pub fn k_eff(&self, s: f64) -> f64 {
        self.interp(&self.k_eff_n_per_m, s)
    }
    /// k^c(s) (N/m).
    pub fn k_contact(&self, s: f64) -> f64 {
        self.interp(&self.k_contact_n_per_m, s)
    }
    /// e(s) (m).
    pub fn separation(&self, s: f64) -> f64 {
        self.interp(&self.separation_m, s)
    }
    /// N^static(s) (N).
    pub fn static_load(&self, s: f64) -> f64 {
        self.interp(&self.static_load_n, s)
    }
    /// A profile with constant stiffness `k` and no relief, loaded by `torque_nm`
    /// through base radius `r_bp` (useful for tests and closed-form checks).
    pub fn constant(k: f64, path_length_m: f64, base_pitch_m: f64, n_per_cycle: usize, torque_nm: f64, r_bp: f64) -> Self {
        let h = base_pitch_m / n_per_cycle as f64;
        let n = (path_length_m / h).floor() as usize + 1;
        let s_m: Vec<f64> = (0..n).map(|j| j as f64 * h).collect();
        let w = torque_nm / r_bp;
        let load: Vec<f64> = s_m
            .iter()
            .map(|&s| {
                let double = s < path_length_m - base_pitch_m || s > base_pitch_m;
                if double {
                    w / 2.0
                } else {
                    w
                }
            })
            .collect();
        MeshStiffnessProfile {
            s_m,
            path_length_m,
            k_eff_n_per_m: vec![k; n],
            k_contact_n_per_m: vec![k; n],
            separation_m: vec![0.0; n],
            static_load_n: load,
            torque_nm,
        }
    }
}
