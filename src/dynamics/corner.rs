//! The corner grid of extended contact as the dynamics reads it (module docs of
//! [`super`], "Extended (corner) contact"; docs/contact.md §1): validation, the stage
//! coefficients of a pair slot outside A–D, ∫ k_eff ds and the peak Σk over the slots.

use super::system::OFFSETS;
use super::DynamicsError;
use crate::contact::profile::CornerGrid;
use crate::geometry::GearPair;

fn invalid(field: &str, message: impl Into<String>) -> DynamicsError {
    DynamicsError::Invalid { field: field.to_string(), message: message.into() }
}

/// The corner grid of extended contact: columns of one length, finite, k ≥ 0, the
/// profile's spacing, starting at or before A and ending at or after D.
pub(super) fn check_corner(pair: &GearPair, g: &CornerGrid, h: f64) -> Result<(), DynamicsError> {
    let n = g.k_eff_n_per_m.len();
    let cols = [&g.k_contact_n_per_m, &g.separation_m, &g.static_load_n, &g.pinion_arm_m, &g.gear_arm_m];
    if n < 2 || cols.iter().any(|c| c.len() != n) {
        return Err(invalid("mesh.corner", "the corner-grid columns need one common length ≥ 2"));
    }
    if cols.iter().chain([&&g.k_eff_n_per_m]).any(|c| c.iter().any(|x| !x.is_finite())) {
        return Err(invalid("mesh.corner", "holds non-finite values"));
    }
    if g.k_eff_n_per_m.iter().chain(&g.k_contact_n_per_m).any(|&k| k < 0.0) {
        return Err(invalid("mesh.corner.k_eff_n_per_m", "stiffness must be ≥ 0"));
    }
    let same_step = (g.step_m - h).abs() <= 1e-9 * h;
    if !(same_step && g.start_m <= 0.0 && g.end_m() >= pair.path_length_m) {
        return Err(invalid("mesh.corner", "grid must have the profile's spacing and cover A–D"));
    }
    Ok(())
}

/// `system::peak_stiffness` over the slots of extended contact (on the corner grid's points).
pub(super) fn peak_stiffness_corner(g: &CornerGrid, lambda: f64) -> f64 {
    let mut k2: f64 = 0.0;
    let n = (lambda / g.step_m).round() as usize;
    for j in 0..n {
        let tau = j as f64 * g.step_m;
        let sum = |c: &[f64]| OFFSETS.iter().map(|m| g.interp(c, tau + m * lambda)).sum::<f64>();
        k2 = k2.max(sum(&g.k_eff_n_per_m)).max(sum(&g.k_contact_n_per_m));
    }
    k2
}

/// Exact ∫ k_eff ds over the corner grid outside A–D, with the rules of [`corner_coefs`]
/// (the A–D part is `system::integral` of the profile).
pub(super) fn corner_integral_outside(g: &CornerGrid, z: f64) -> f64 {
    let k = &g.k_eff_n_per_m;
    let h = g.step_m;
    let mut acc = 0.0;
    for j in 0..k.len() - 1 {
        let (a, b) = (g.start_m + j as f64 * h, g.start_m + (j + 1) as f64 * h);
        if b <= 1e-9 * h {
            // before A; the cell next to A holds no corner contact when its outer point is unloaded
            let adjacent = b > -0.5 * h;
            if !(adjacent && k[j] == 0.0) {
                acc += 0.5 * (k[j] + k[j + 1]) * h;
            }
        } else if a <= z && b > z {
            if k[j + 1] != 0.0 {
                acc += 0.5 * (k[j] + k[j + 1]) * (b - z);
            }
        } else if a > z {
            acc += 0.5 * (k[j] + k[j + 1]) * h;
        }
    }
    acc
}

/// (k_eff, k_c, e, X_p, X_g) of a slot at s outside A–D (`region` −1 before A, 1 after
/// D) on the corner grid, 0 outside the grid. Piecewise linear between the grid points,
/// with two rules at the ends of the path that keep the A–D profile's own representation:
/// the cell holding D runs from the profile's value at D (its last grid point's, the
/// profile being constant beyond it) at s = Z to the first grid point past D; and in the
/// two cells next to A and D, k_eff is 0 when the static load at the cell's outer grid point
/// is 0 (no corner contact resolved on the static grid: the path model's jump at A or D).
#[inline(always)]
pub(super) fn corner_coefs(g: &CornerGrid, s: f64, z: f64, region: i8) -> [f64; 5] {
    let Some((mut j, mut w)) = g.locate(s) else {
        return [0.0; 5];
    };
    if region < 0 && j > 0 && g.start_m + j as f64 * g.step_m > -0.5 * g.step_m {
        // s = 0⁻ (the end of a step before A): the cell left of A
        (j, w) = (j - 1, 1.0);
    }
    let cols = [&g.k_eff_n_per_m, &g.k_contact_n_per_m, &g.separation_m, &g.pinion_arm_m, &g.gear_arm_m];
    let mut v = cols.map(|c| c[j] * (1.0 - w) + c[j + 1] * w);
    let s_a = g.start_m + j as f64 * g.step_m;
    if region > 0 && s_a <= z {
        let wd = ((s - z) / (s_a + g.step_m - z)).clamp(0.0, 1.0);
        for c in 0..3 {
            v[c] = cols[c][j] * (1.0 - wd) + cols[c][j + 1] * wd;
        }
        if g.k_eff_n_per_m[j + 1] == 0.0 {
            v[0] = 0.0;
        }
    } else if region < 0 && s_a + 1.5 * g.step_m > 0.0 && g.k_eff_n_per_m[j] == 0.0 {
        v[0] = 0.0;
    }
    v
}
