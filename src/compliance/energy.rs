//! Potential-energy compliance terms of one tooth and the Hertzian term of a pair.
//!
//! The tooth is a non-uniform cantilever along its centre line (y), clamped at the
//! root chord y₀ = r_f cos θ_f, with half-thickness h(y) taken from the real generated
//! profile ([`ToothProfile`]: trochoid fillet, then involute), loaded at the contact
//! point (h_c, d) by a unit normal force along the line of action. The force makes the
//! angle α₁ with the normal to the centre line; its components are cos α₁ (bending,
//! shear) and sin α₁ (compression), and the lever arm of the radial component is h_c.
//!
//! Stored energies U = F²/(2k) (Yang & Lin, J. Mech. Trans. Autom. Des. 109 (1987)
//! 189–196, extended to shear by Tian, M.Sc. thesis, U. Alberta 2004, and written for a
//! profile with fillet by Chen & Shao, Eng. Fail. Anal. 18 (2011) 2149–2164):
//!
//! * bending: 1/k_b = ∫_{y₀}^{d} [cos α₁ (d − y) − h_c sin α₁]² / (E' I_y) dy, I_y = (2h)³ b/12;
//! * shear:   1/k_s = ∫_{y₀}^{d} 1.2 cos² α₁ / (G A_y) dy, A_y = 2 h b;
//! * axial:   1/k_a = ∫_{y₀}^{d} sin² α₁ / (E' A_y) dy.
//!
//! The integrals are evaluated in the profile parameters (fillet: rack-arc angle φ,
//! involute: radius r), with dy = y'(·) d(·), each section with `n` composite 3-point
//! Gauss–Legendre panels; the kink at the form circle is a panel boundary.
//!
//! Per tooth, once ([`ToothIntegrals`]): the load enters the integrands only through
//! the constants cos α₁, sin α₁, d and h_c. With v = y − y₀ and A = cos α₁ (d − y₀) − h_c sin α₁
//! the bending moment arm is A − v cos α₁, so
//!
//! * 1/k_b = 12/(E' b) [A² J₀ − 2 A cos α₁ J₁ + cos² α₁ J₂],  J_k = ∫_{y₀}^{d} v^k/(2h)³ dy;
//! * 1/k_s = 1.2 cos² α₁/(G b) H,  1/k_a = sin² α₁/(E' b) H,  H = ∫_{y₀}^{d} 1/(2h) dy.
//!
//! J_k and H depend on the load only through the upper limit d. They are integrated
//! once per tooth over the whole fillet and, cumulatively panel by panel, over the
//! involute from the form circle to the tip circle; for a contact at radius r_c the
//! involute part is the sum over the panels below r_c plus one panel [r_j, r_c] with the
//! same rule. This is the same integral as the direct quadrature ([`bending_compliance`]
//! etc., kept as the reference); the two agree to 5e-9 relative or better at 400 panels
//! (tests/compliance_stiffness.rs). The default panel count (64, `static.integration_points`)
//! is the one that keeps k(s), the static STE and mesh stiffness of every shipped config
//! within 1e-6 of a 6400-panel reference (tests/compliance_convergence.rs).
//!
//! Modulus E': plane stress E for a narrow face, plane strain E/(1 − ν²) for a wide one;
//! this crate uses plane strain when b > 5 m (see [`beam_modulus`]). Both test pairs
//! (b/m = 2.0 and 3.1) are therefore plane stress, as in Yang & Lin and Chen & Shao.

use super::profile::ToothProfile;
use super::{ComplianceError, ToothBlank};

/// Contact (load) point of a unit normal force on one tooth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadPoint {
    /// Contact radius r_c = √(r_b² + roll²) (m).
    pub radius_m: f64,
    /// Roll distance (radius of curvature of the involute) at the contact (m).
    pub roll_m: f64,
    /// Profile pressure angle α_c at the contact, cos α_c = r_b / r_c (rad).
    pub pressure_angle_rad: f64,
    /// Half-thickness h_c = r_c sin β_c at the contact (m).
    pub half_thickness_m: f64,
    /// Height d = r_c cos β_c of the contact along the centre line (m).
    pub height_m: f64,
    /// Angle α₁ = α_c − β_c between the force and the normal to the centre line (rad).
    pub load_angle_rad: f64,
}

impl LoadPoint {
    /// Load point at roll distance `roll_m` on the involute of `profile`; errors if the
    /// contact is outside the active profile.
    pub fn new(profile: &ToothProfile, roll_m: f64) -> Result<Self, ComplianceError> {
        let r = profile.contact_radius(roll_m)?;
        let beta = profile.involute_half_angle(r);
        let ac = (profile.base_radius_m() / r).clamp(-1.0, 1.0).acos();
        Ok(LoadPoint {
            radius_m: r,
            roll_m,
            pressure_angle_rad: ac,
            half_thickness_m: r * beta.sin(),
            height_m: r * beta.cos(),
            load_angle_rad: ac - beta,
        })
    }
}

/// Effective modulus E' of the tooth as a beam: E/(1 − ν²) (plane strain) if the face
/// width exceeds 5 modules, E (plane stress) otherwise. The threshold is this crate's
/// choice (a tooth is a plate of thickness ≈ 2 m at the root: b ≫ 2 m approaches plane
/// strain); the change is a step of 1/(1 − ν²) = 1.099 on the beam terms.
pub fn beam_modulus(blank: &ToothBlank, face_width_m: f64) -> f64 {
    if face_width_m > 5.0 * blank.module_m {
        blank.youngs_modulus_Pa / (1.0 - blank.poisson * blank.poisson)
    } else {
        blank.youngs_modulus_Pa
    }
}

const GL3: [(f64, f64); 3] = [(-0.774_596_669_241_483_4, 5.0 / 9.0), (0.0, 8.0 / 9.0), (0.774_596_669_241_483_4, 5.0 / 9.0)];

/// Nodes of the GL3 quadrature of [a, b] split into `n` panels: (p, scale) with
/// `scale` the panel half-width times the Gauss weight, panel by panel from a.
fn gl3_nodes(a: f64, b: f64, n: usize) -> impl Iterator<Item = (f64, f64)> {
    let w = (b - a) / n as f64;
    (0..n).flat_map(move |i| {
        let c = a + (i as f64 + 0.5) * w;
        GL3.iter().map(move |&(t, wt)| (c + 0.5 * w * t, 0.5 * w * wt))
    })
}

/// Add to `sum` the GL3 quadrature of a parameter interval [a, b] split into `n`
/// panels: `term(p, scale)` returns `scale · integrand(p)`.
fn add_gl3_panels(sum: &mut f64, a: f64, b: f64, n: usize, term: impl Fn(f64, f64) -> f64) {
    for (p, scale) in gl3_nodes(a, b, n) {
        *sum += term(p, scale);
    }
}

/// ∫_{y₀}^{d} f(h(y), y) dy over the fillet (φ from π/2 down to α) and the involute
/// (r from the form radius up to the contact radius), `n` GL3 panels per section.
fn integrate_along_tooth<F: Fn(f64, f64) -> f64>(profile: &ToothProfile, load: &LoadPoint, n: usize, f: F) -> f64 {
    let n = n.max(1);
    let (a, b) = profile.fillet_parameter_range();
    let mut sum = 0.0;
    // Fillet: y decreases with φ, so |dy/dφ| = −y'(φ).
    add_gl3_panels(&mut sum, a, b, n, |phi, scale| {
        let (x, y) = profile.trochoid_point(phi);
        let dy = -profile.trochoid_derivative(phi).1;
        scale * f(x, y) * dy
    });
    // Involute from the form circle to the load point.
    let (r0, r1) = (profile.form_radius_m(), load.radius_m);
    if r1 > r0 {
        add_gl3_panels(&mut sum, r0, r1, n, |r, scale| {
            let ((x, y), (_, dy)) = profile.involute_point_and_derivative(r);
            scale * f(x, y) * dy
        });
    }
    sum
}

/// The geometric integrals J₀, J₁, J₂, H of one tooth section (module docs), m⁻², m⁻¹, 1, 1.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Moments {
    j0: f64,
    j1: f64,
    j2: f64,
    h: f64,
}

impl Moments {
    /// Adds `scale` · (v^k/(2h)³, 1/(2h)) at half-thickness `h`, height above the root chord `v`.
    fn add(&mut self, h: f64, v: f64, scale: f64) {
        let t = 2.0 * h;
        let w3 = scale / (t * t * t);
        self.j0 += w3;
        self.j1 += w3 * v;
        self.j2 += w3 * v * v;
        self.h += scale / t;
    }
    fn plus(self, o: Moments) -> Moments {
        Moments { j0: self.j0 + o.j0, j1: self.j1 + o.j1, j2: self.j2 + o.j2, h: self.h + o.h }
    }
}

/// The load-independent integrals of one tooth's potential-energy terms (module docs),
/// computed once per tooth and reused for every contact position: the fillet (φ from
/// π/2 down to α) and the involute from the form to the tip circle, cumulative over
/// `n` Gauss–Legendre panels each (3 points per panel).
#[derive(Debug, Clone)]
pub struct ToothIntegrals {
    y0: f64,
    fillet: Moments,
    /// Involute panel edges r_0 = form radius … r_n = tip radius (m).
    r_edges: Vec<f64>,
    /// Cumulative moments of the involute from the form radius to `r_edges[j]`.
    cumulative: Vec<Moments>,
}

impl ToothIntegrals {
    /// Integrates the tooth of `profile` with `n` (≥ 1) GL3 panels per section.
    pub fn new(profile: &ToothProfile, n: usize) -> Self {
        let n = n.max(1);
        let y0 = profile.root_chord_y_m();
        let mut fillet = Moments::default();
        let (a, b) = profile.fillet_parameter_range();
        for (phi, scale) in gl3_nodes(a, b, n) {
            let (x, y) = profile.trochoid_point(phi);
            fillet.add(x, y - y0, scale * -profile.trochoid_derivative(phi).1);
        }
        let (r0, r1) = (profile.form_radius_m(), profile.tip_radius_m());
        let w = (r1 - r0) / n as f64;
        let r_edges: Vec<f64> = (0..=n).map(|j| if j == n { r1 } else { r0 + j as f64 * w }).collect();
        let mut cumulative = Vec::with_capacity(n + 1);
        let mut acc = Moments::default();
        cumulative.push(acc);
        for e in r_edges.windows(2) {
            acc = acc.plus(Self::involute_panel(profile, y0, e[0], e[1]));
            cumulative.push(acc);
        }
        ToothIntegrals { y0, fillet, r_edges, cumulative }
    }

    fn involute_panel(profile: &ToothProfile, y0: f64, r_lo: f64, r_hi: f64) -> Moments {
        let mut m = Moments::default();
        for (r, scale) in gl3_nodes(r_lo, r_hi, 1) {
            let ((x, y), (_, dy)) = profile.involute_point_and_derivative(r);
            m.add(x, y - y0, scale * dy);
        }
        m
    }

    /// J₀, J₁, J₂, H from the root chord to the contact of `load`.
    fn moments(&self, profile: &ToothProfile, load: &LoadPoint) -> Moments {
        let rc = load.radius_m;
        let n = self.r_edges.len() - 1;
        // Last panel edge at or below the contact radius.
        let j = self.r_edges.partition_point(|&r| r <= rc).saturating_sub(1).min(n);
        let mut m = self.fillet.plus(self.cumulative[j]);
        if rc > self.r_edges[j] {
            m = m.plus(Self::involute_panel(profile, self.y0, self.r_edges[j], rc));
        }
        m
    }

    /// Bending, shear and axial compliances (m/N) of the tooth at `load`, face width
    /// `face_width_m`: the closed forms of the module docs over the tabulated integrals.
    /// `profile` must be the one these integrals were built from.
    pub fn compliances(&self, profile: &ToothProfile, load: &LoadPoint, face_width_m: f64) -> (f64, f64, f64) {
        let m = self.moments(profile, load);
        let e = beam_modulus(profile.blank(), face_width_m);
        let g = profile.blank().shear_modulus_pa();
        let (s1, c1) = load.load_angle_rad.sin_cos();
        let a = c1 * (load.height_m - self.y0) - load.half_thickness_m * s1;
        let bending = 12.0 / (e * face_width_m) * (a * a * m.j0 - 2.0 * a * c1 * m.j1 + c1 * c1 * m.j2);
        let shear = 1.2 * c1 * c1 / (g * face_width_m) * m.h;
        let axial = s1 * s1 / (e * face_width_m) * m.h;
        (bending, shear, axial)
    }
}

/// Bending compliance 1/k_b (m/N) of one tooth, Yang & Lin (1987) / Chen & Shao (2011): ∫ [cos α₁ (d − y) − h_c sin α₁]² / (E' I_y) dy with I_y = (2h)³ b/12.
pub fn bending_compliance(profile: &ToothProfile, load: &LoadPoint, face_width_m: f64, n_integration: usize) -> f64 {
    let e = beam_modulus(profile.blank(), face_width_m);
    let (s1, c1) = load.load_angle_rad.sin_cos();
    let (d, hc) = (load.height_m, load.half_thickness_m);
    integrate_along_tooth(profile, load, n_integration, |h, y| {
        let m = c1 * (d - y) - hc * s1;
        let i = (2.0 * h).powi(3) * face_width_m / 12.0;
        m * m / (e * i)
    })
}

/// Shear compliance 1/k_s (m/N) of one tooth, Tian (2004) / Chen & Shao (2011):
/// ∫ 1.2 cos² α₁ / (G A_y) dy with A_y = 2 h b, G = E / (2(1 + ν)).
pub fn shear_compliance(profile: &ToothProfile, load: &LoadPoint, face_width_m: f64, n_integration: usize) -> f64 {
    let g = profile.blank().shear_modulus_pa();
    let c1 = load.load_angle_rad.cos();
    integrate_along_tooth(profile, load, n_integration, |h, _| 1.2 * c1 * c1 / (g * 2.0 * h * face_width_m))
}

/// Axial-compression compliance 1/k_a (m/N) of one tooth, Yang & Lin (1987) /
/// Chen & Shao (2011): ∫ sin² α₁ / (E' A_y) dy with A_y = 2 h b.
pub fn axial_compliance(profile: &ToothProfile, load: &LoadPoint, face_width_m: f64, n_integration: usize) -> f64 {
    let e = beam_modulus(profile.blank(), face_width_m);
    let s1 = load.load_angle_rad.sin();
    integrate_along_tooth(profile, load, n_integration, |h, _| s1 * s1 / (e * 2.0 * h * face_width_m))
}

/// Coefficients L*, M*, P*, Q* of the fillet-foundation formula of Sainsot, Velex &
/// Duverger (2004), their coefficient table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SainsotCoefficients {
    /// L*(h_f, θ_f).
    pub l: f64,
    /// M*(h_f, θ_f).
    pub m: f64,
    /// P*(h_f, θ_f).
    pub p: f64,
    /// Q*(h_f, θ_f).
    pub q: f64,
}

/// Sainsot, Velex & Duverger, "Contribution of gear body to tooth deflections — a new
/// bidimensional analytical formula", J. Mech. Des. 126 (2004) 748–752, coefficient
/// polynomial and table: X*(h_f, θ_f) = A/θ_f² + B h_f² + C h_f/θ_f + D/θ_f + E h_f + F with
/// h_f = r_f / r_int and θ_f (rad) the tooth half-angle on the root circle.
/// The polynomial is a fit over the body proportions and tooth numbers studied there;
/// far outside them (e.g. h_f → 1, a rim thinner than a small fraction of the tooth
/// height) it is extrapolated. For the NASA pair (h_f = 2.09, θ_f = 0.107 rad) it gives
/// L* = 6.89, M* = 1.17, P* = 2.80, Q* = 0.48.
pub fn sainsot_coefficients(h_f: f64, theta_f: f64) -> SainsotCoefficients {
    const T: [[f64; 6]; 4] = [
        [-5.574e-5, -1.9986e-3, -2.3015e-4, 4.7702e-3, 0.0271, 6.8045],
        [60.111e-5, 28.100e-3, -83.431e-4, -9.9256e-3, 0.1624, 0.9086],
        [-50.952e-5, 185.50e-3, 0.0538e-4, 53.300e-3, 0.2895, 0.9236],
        [-6.2042e-5, 9.0889e-3, -4.0964e-4, 7.8297e-3, -0.1472, 0.6904],
    ];
    let x = |c: &[f64; 6]| c[0] / (theta_f * theta_f) + c[1] * h_f * h_f + c[2] * h_f / theta_f + c[3] / theta_f + c[4] * h_f + c[5];
    SainsotCoefficients { l: x(&T[0]), m: x(&T[1]), p: x(&T[2]), q: x(&T[3]) }
}

/// Fillet-foundation (gear body) compliance 1/k_f (m/N) of one tooth, Sainsot, Velex &
/// Duverger (2004):
/// 1/k_f = cos² α_m /(E b) [L* (u_f/S_f)² + M* (u_f/S_f) + P* (1 + Q* tan² α_m)].
///
/// * α_m = α₁, the load angle to the normal of the centre line;
/// * u_f: distance, along the centre line, from the root circle (y = r_f) to the point
///   where the line of action of the load crosses the centre line, y = d − h_c tan α₁
///   (clamped at 0);
/// * S_f = 2 r_f θ_f: the root-circle arc between the two fillet–root junctions;
/// * h_f = r_f / r_int with r_int the bore (rim) radius; E plain Young's modulus.
///
/// With the bore held fixed, as in Sainsot's finite-element reference, the formula gives
/// a *larger* compliance for a larger h_f (thicker body between bore and root: more
/// material loaded in series); it does not model a thin rim bending as a ring.
pub fn foundation_compliance(profile: &ToothProfile, load: &LoadPoint, face_width_m: f64) -> f64 {
    let blank = profile.blank();
    let rf = blank.root_radius_m;
    let theta_f = profile.root_half_angle_rad();
    let a1 = load.load_angle_rad;
    let u_f = (load.height_m - load.half_thickness_m * a1.tan() - rf).max(0.0);
    let s_f = 2.0 * rf * theta_f;
    let c = sainsot_coefficients(rf / blank.bore_radius_m, theta_f);
    let ratio = u_f / s_f;
    a1.cos().powi(2) / (blank.youngs_modulus_Pa * face_width_m) * (c.l * ratio * ratio + c.m * ratio + c.p * (1.0 + c.q * a1.tan().powi(2)))
}

/// Hertzian contact compliance 1/k_h (m/N) of the pair, constant along the path:
/// Yang & Sun, J. Mech. Trans. Autom. Des. 107 (1985) 167–172: k_h = π E b / (4(1 − ν²))
/// for equal materials, written for two materials as k_h = π b E*/2 with
/// 1/E* = (1 − ν_p²)/E_p + (1 − ν_g²)/E_g (which reduces to Yang & Sun's form).
pub fn hertz_compliance(p: &ToothBlank, g: &ToothBlank, face_width_m: f64) -> f64 {
    let inv_e_star = (1.0 - p.poisson * p.poisson) / p.youngs_modulus_Pa + (1.0 - g.poisson * g.poisson) / g.youngs_modulus_Pa;
    2.0 * inv_e_star / (std::f64::consts::PI * face_width_m)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hertz_reduces_to_yang_sun() {
        let b = ToothBlank {
            teeth: 28,
            module_m: 3.175e-3,
            pressure_angle_rad: 0.349,
            profile_shift: 0.0,
            tip_radius_m: 0.047,
            root_radius_m: 0.04,
            cutter_tip_radius_m: 1e-3,
            tooth_thickness_pitch_m: 4.8e-3,
            bore_radius_m: 0.02,
            youngs_modulus_Pa: 207e9,
            poisson: 0.3,
        };
        let kh = 1.0 / hertz_compliance(&b, &b, 6.35e-3);
        let ys = std::f64::consts::PI * 207e9 * 6.35e-3 / (4.0 * (1.0 - 0.09));
        assert!((kh / ys - 1.0).abs() < 1e-12);
    }

    #[test]
    fn sainsot_table_value() {
        // Direct evaluation of the L* row at h_f = 2, θ_f = 0.1.
        let c = sainsot_coefficients(2.0, 0.1);
        let l = -5.574e-5 / 0.01 - 1.9986e-3 * 4.0 - 2.3015e-4 * 20.0 + 4.7702e-3 * 10.0 + 0.0271 * 2.0 + 6.8045;
        assert!((c.l - l).abs() < 1e-12);
        assert!(c.l > 6.5 && c.l < 7.2 && c.p > 0.0 && c.q > 0.0 && c.m > 0.0);
    }
}
