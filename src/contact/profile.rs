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
/// Outside [0, Z] the pair is out of mesh and every quantity is 0, unless the profile
/// was built with extended contact: then `corner` continues the grid before A and after D.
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
    /// With extended contact ([`super::ContactExtent::Extended`]): the quantities on the
    /// whole candidate range before A, on A–D and after D; `None` on A–D only (and then
    /// not serialised, so the profile's JSON is the one of contact on A–D).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corner: Option<CornerGrid>,
}

/// A pair's mesh quantities on the uniform grid s_j = start + j·h (h the profile's
/// spacing, start = −m h ≤ 0) over the whole candidate range of extended contact: before A
/// and after D the corner contact of [`super::extended::corner_contact`] (gap plus tip
/// relief as separation, end-of-path stiffness, torque-equivalent load), on A–D the
/// profile's own values at the same s. Piecewise-linear between the grid points, 0 outside.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CornerGrid {
    /// First grid position (m from A, ≤ 0).
    pub start_m: f64,
    /// Grid spacing h (m), the profile's.
    pub step_m: f64,
    /// k_eff = W_i/δ of the extended static solution (seed eq. 14, N/m).
    pub k_eff_n_per_m: Vec<f64>,
    /// Pair stiffness: k(s) on A–D, k(0) before A, k(Z)(h_p/r_bp)² after D (N/m).
    pub k_contact_n_per_m: Vec<f64>,
    /// Separation: e(s) on A–D, the corner gap plus the relief at the tip outside (m).
    pub separation_m: Vec<f64>,
    /// Static (torque-equivalent) load of the pair (N).
    pub static_load_n: Vec<f64>,
    /// Friction moment arm about the pinion centre, X_p = L_XA + s on A–D (m).
    pub pinion_arm_m: Vec<f64>,
    /// Friction moment arm about the gear centre, X_g = L_YA − s on A–D (m).
    pub gear_arm_m: Vec<f64>,
}

impl CornerGrid {
    /// Last grid position (m from A).
    pub fn end_m(&self) -> f64 {
        self.start_m + (self.k_eff_n_per_m.len().max(1) - 1) as f64 * self.step_m
    }

    /// The grid index j and weight w of s (value = c[j](1 − w) + c[j + 1] w); None outside.
    #[inline(always)]
    pub fn locate(&self, s: f64) -> Option<(usize, f64)> {
        let n = self.k_eff_n_per_m.len();
        let u = (s - self.start_m) / self.step_m;
        if u.is_nan() || u < 0.0 || n < 2 || u > (n - 1) as f64 * (1.0 + 1e-12) {
            return None;
        }
        let j = (u as usize).min(n - 2);
        Some((j, (u - j as f64).min(1.0)))
    }

    /// Linear interpolation of one column at s; 0 outside the grid.
    pub fn interp(&self, values: &[f64], s: f64) -> f64 {
        self.locate(s).map_or(0.0, |(j, w)| values[j] * (1.0 - w) + values[j + 1] * w)
    }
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
            corner: None,
        }
    }
}
