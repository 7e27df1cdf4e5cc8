//! ISO 6336-1:2006 Method B tooth stiffness: single stiffness c' and mesh stiffness c_γα.
//!
//! q' = 0.04723 + 0.15551/z_n1 + 0.25791/z_n2 − 0.00635 x1 − 0.11654 x1/z_n1
//!      − 0.00193 x2 − 0.24188 x2/z_n2 + 0.00529 x1² + 0.00182 x2²   (mm·µm/N),
//! c'_th = 1/q', c' = c'_th C_M C_R C_B cos β with C_M = 0.8 (theoretical-to-measured
//! correction), C_R = 1 (solid blanks), C_B = [1 + 0.5(1.2 − h_fP/m_n)][1 − 0.02(20° − α_Pn)]
//! (basic rack), cos β = 1 (spur); c_γα = c'(0.75 ε_α + 0.25). Values in N/(mm·µm),
//! multiplied here by the face width to give N/m (1 N/(mm·µm) = 1e9 N/m²).
//! (ISO 6336-1:2006, Method B tooth stiffness; as restated in docs/friction-models.md.)
//! Spur gears: z_n = z. External gears only.

use super::ToothBlank;

/// ISO 6336-1 single stiffness c' per unit face width (N/m² = N/m per m of face):
/// `rack_dedendum_m` is the basic-rack dedendum h_fP (m) entering C_B; `p`, `g` give
/// z, x, m and α_Pn (the pinion's module and pressure angle are used). NaN if the inputs
/// are not finite or give a non-positive q'.
pub fn iso6336_single_stiffness_per_width(p: &ToothBlank, g: &ToothBlank, rack_dedendum_m: f64) -> f64 {
    let (z1, z2) = (p.teeth as f64, g.teeth as f64);
    let (x1, x2) = (p.profile_shift, g.profile_shift);
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2 - 0.00635 * x1 - 0.11654 * x1 / z1 - 0.00193 * x2 - 0.24188 * x2 / z2
        + 0.00529 * x1 * x1
        + 0.00182 * x2 * x2;
    if !(q.is_finite() && q > 0.0 && p.module_m > 0.0 && rack_dedendum_m.is_finite()) {
        return f64::NAN;
    }
    let c_th = 1.0 / q; // N/(mm·µm)
    let (c_m, c_r) = (0.8, 1.0);
    let alpha_deg = p.pressure_angle_rad.to_degrees();
    let c_b = (1.0 + 0.5 * (1.2 - rack_dedendum_m / p.module_m)) * (1.0 - 0.02 * (20.0 - alpha_deg));
    c_th * c_m * c_r * c_b * 1e9
}

/// ISO 6336-1 single stiffness c'·b of the pair (N/m) for face width `face_width_m`
/// (see [`iso6336_single_stiffness_per_width`]). NaN on invalid input.
pub fn iso6336_single_stiffness(p: &ToothBlank, g: &ToothBlank, face_width_m: f64, rack_dedendum_m: f64) -> f64 {
    if !(face_width_m.is_finite() && face_width_m > 0.0) {
        return f64::NAN;
    }
    iso6336_single_stiffness_per_width(p, g, rack_dedendum_m) * face_width_m
}

/// ISO 6336-1 mesh stiffness c_γα·b = c'·b (0.75 ε_α + 0.25) (N/m), from the single
/// stiffness c'·b (N/m) and the transverse contact ratio ε_α. NaN on invalid input.
pub fn iso6336_mesh_stiffness(single_stiffness_n_per_m: f64, contact_ratio: f64) -> f64 {
    if !(single_stiffness_n_per_m.is_finite() && contact_ratio.is_finite() && contact_ratio > 0.0) {
        return f64::NAN;
    }
    single_stiffness_n_per_m * (0.75 * contact_ratio + 0.25)
}
