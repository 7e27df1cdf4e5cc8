//! Extended (corner, tip) contact outside the theoretical path of contact A–D.
//!
//! Under load the teeth deflect: the tip corner of the gear meets the pinion flank before
//! A, and the pinion's tip corner stays on the gear flank after D (Lin, Wang, Oswald &
//! Coy, "Effect of extended tooth contact on the modeling of spur gear transmissions",
//! NASA TM-106174 / AIAA-93-2148, 1993, and Gear Technology, July 1994; measured by
//! Munro, Palmer & Morrish, Proc. IMechE C 215, 2001, "An experimental method to measure
//! gear tooth stiffness throughout and beyond the path of contact"). A pair whose rigid
//! (kinematic) position lies at s < 0 or s > Z carries load when the loaded approach δ
//! exceeds the unloaded gap g(s) between the tip corner and the mating flank, plus any
//! tip relief at the corner.
//!
//! **The gap** (exact involute geometry, e.g. Litvin & Fuentes, *Gear Geometry and
//! Applied Theory*, 2004, ch. 10). The involutes of one base circle r_b are parallel
//! curves: the flank whose base-circle origin is at polar angle θ₀ passes through a point
//! Q (radius r ≥ r_b, polar angle ψ) when θ₀ = ψ + inv α_Q, cos α_Q = r_b/r; and the
//! normal distance from Q to the flank of origin θ₀,f is r_b (θ₀(Q) − θ₀,f) (a rotation
//! dθ of the gear moves its involute by r_b dθ along the normal everywhere). So
//!
//! - before A (s < 0), Q = the gear's tip corner (roll length L_YA on the gear involute,
//!   radius r_ag), the mating flank is the pinion's: g(s) = r_bp (θ₀p(Q) − θ₀p,f(s)).
//!   Its normal is tangent to the pinion base circle, so a pinion rotation dφ (gear held,
//!   the STE coordinate δ = r_bp φ) closes it one for one;
//! - after D (s > Z), Q = the pinion's tip corner (roll L_XD, radius r_ap), the mating
//!   flank is the gear's: g_n(s) = r_bg (θ₀g(Q) − θ₀g,f(s)) along the gear-involute normal
//!   through Q, whose moment arm about the pinion centre h_p differs slightly from r_bp.
//!   In the STE coordinate the gap is g = g_n r_bp/h_p and the pair stiffness
//!   k (h_p/r_bp)² (torque N_n h_p = W_i r_bp).
//!
//! g(0) = g(Z) = 0, and g grows quadratically away from A and D (the flanks are conjugate
//! at A and D, so the tip corner slides tangentially there).
//!
//! **The stiffness outside A–D** is the single-pair stiffness at the end of the path it
//! leaves, k(0) before A and k(Z) after D: the tip-loaded tooth is still loaded at its
//! tip corner (its bending compliance is the one at A/D), the mating tooth is loaded
//! slightly lower on its flank (a little stiffer) and the corner's Hertz compliance is
//! taken as the line-contact one at A/D. Lin et al. (1993) make the same end-of-path
//! choice; it is a first-order model, documented in docs/contact.md.
//!
//! Candidates are considered up to half a base pitch outside A–D; the gap there is
//! hundreds of µm for the shipped pairs, far beyond any elastic approach (docs/contact.md).
//!
//! **Friction at the corner** (for the dynamics, docs/contact.md §1). The contact point Q
//! is the tip corner, off the line of action, and the contact normal is the mating flank's
//! involute normal through Q, unit vector u_c (oriented like the LOA direction u, from the
//! pinion side to the gear side). Friction acts at Q along d_c = rot90(u_c), perpendicular
//! to the normal. For a rotation ω about a centre O the surface speed at Q along d_c is
//! ω (Q − O)·u_c, and a force F d_c at Q has the moment F (Q − O)·u_c about O, so with
//!
//!   X_p^c = (Q − O_p)·u_c,   X_g^c = −(Q − O_g)·u_c
//!
//! the sliding velocity (pinion surface relative to the gear's, along d_c) is
//! v_s = Ω_p X_p^c − Ω_g X_g^c and the friction moments are F X_p^c on the pinion and
//! F X_g^c on the gear: the same form as on the LOA, where u_c = u, X_p = L_XA + s and
//! X_g = L_YA − s. Before A, u_c is tangent to the pinion base circle and X_p^c is the
//! pinion's roll length at Q; the corner, still swinging into mesh about the gear centre,
//! is farther from the pinion centre than A, so X_p^c > L_XA, and its off-LOA position
//! makes X_g^c > L_YA too (NASA pair, 1 mm before A: X_p^c = 9.66 mm against L_XA = 7.85 mm,
//! X_g^c = 26.25 mm against L_YA = 22.56 mm). After D the roles swap (u_c tangent to the
//! gear base circle, X_g^c the gear's roll length at Q, X_g^c > L_YD, X_p^c > L_XD). Both
//! arms are continuous at A and D (u_c → u). v_s < 0 before A (approach) and > 0 after D
//! (recess), so sgn v_s = sgn(s − L_AP) as on the path and every friction law keeps
//! μ v_s ≥ 0 (tested on the NASA pair up to 2 mm outside A–D).
//! The normal is tilted from the LOA by the angle γ between u_c and u
//! ([`CornerContact::normal_tilt_rad`]; first order in the distance from A or D: 3.8° at
//! 1 mm on the NASA pair, the corner being off the LOA by about that distance times r_a/r_b).

use crate::geometry::GearPair;
use serde::Serialize;
use std::f64::consts::PI;

/// Where a pair may carry load: only on the path of contact A–D, or also outside it by
/// tip-corner contact under load.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum ContactExtent {
    /// Contact confined to A–D, 0 ≤ s ≤ Z (the classical rigid-kinematics extent).
    #[serde(rename = "path")]
    #[cfg_attr(feature = "cli", value(name = "path"))]
    PathOfContact,
    /// Also the extended (corner) contact before A and after D (module docs).
    Extended,
}

impl ContactExtent {
    /// Every extent, in documentation order.
    pub const ALL: [ContactExtent; 2] = [ContactExtent::PathOfContact, ContactExtent::Extended];

    /// The config / CLI name: `path` or `extended`.
    pub fn name(self) -> &'static str {
        match self {
            ContactExtent::PathOfContact => "path",
            ContactExtent::Extended => "extended",
        }
    }

    /// Parse a config / CLI name.
    pub fn from_name(name: &str) -> Option<ContactExtent> {
        ContactExtent::ALL.into_iter().find(|e| e.name() == name)
    }
}

/// How far outside A–D a pair is a candidate for corner contact, in base pitches.
pub const EXTENSION_BASE_PITCHES: f64 = 0.5;

/// A tooth pair at a kinematic position outside A–D, in the STE coordinate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerContact {
    /// Unloaded gap between the tip corner and the mating flank (m, STE coordinate).
    pub gap_m: f64,
    /// Factor on the single-pair stiffness (h_p/r_bp)²: 1 before A, ≤ 1 after D.
    pub stiffness_factor: f64,
    /// Friction moment arm about the pinion centre X_p^c = (Q − O_p)·u_c (m, module docs).
    pub pinion_arm_m: f64,
    /// Friction moment arm about the gear centre X_g^c = −(Q − O_g)·u_c (m).
    pub gear_arm_m: f64,
    /// Angle between the contact normal u_c and the line of action (rad, ≥ 0).
    pub normal_tilt_rad: f64,
}

/// (X_p^c, X_g^c, γ) of a contact at `q` with unit normal `uc` in frame `f` (module docs).
fn arms(f: &Frame, q: [f64; 2], uc: [f64; 2]) -> (f64, f64, f64) {
    let u = rot90(f.n);
    let xp = q[0] * uc[0] + q[1] * uc[1];
    let xg = -((q[0] - f.og[0]) * uc[0] + (q[1] - f.og[1]) * uc[1]);
    let cross = u[0] * uc[1] - u[1] * uc[0];
    let dot = u[0] * uc[0] + u[1] * uc[1];
    (xp, xg, cross.atan2(dot).abs())
}

fn rot90(v: [f64; 2]) -> [f64; 2] {
    [-v[1], v[0]]
}

fn unit(angle: f64) -> [f64; 2] {
    [angle.cos(), angle.sin()]
}

/// Wrap an angle difference into (−π, π].
fn wrap(d: f64) -> f64 {
    let w = (d + PI).rem_euclid(2.0 * PI) - PI;
    if w <= -PI {
        w + 2.0 * PI
    } else {
        w
    }
}

/// Frame of the pair: pinion centre at the origin, gear centre at (a_w, 0), the line of
/// action through X = r_bp n and Y = O_g − r_bg n with direction u = rot90(n),
/// n = (cos α_w, −sin α_w); the pinion turns counter-clockwise (θ₀ grows with s).
struct Frame {
    og: [f64; 2],
    n: [f64; 2],
}

impl Frame {
    fn new(pair: &GearPair) -> Frame {
        let a = pair.operating_pressure_angle_rad;
        Frame { og: [pair.center_distance_m, 0.0], n: [a.cos(), -a.sin()] }
    }
    /// Polar angle of X about the pinion centre, of Y about the gear centre.
    fn angle_x(&self) -> f64 {
        self.n[1].atan2(self.n[0])
    }
    fn angle_y(&self) -> f64 {
        (-self.n[1]).atan2(-self.n[0])
    }
}

/// Origin angle θ₀ = ψ + inv α of the involute (base radius `rb`, centre `c`) through `q`.
fn origin_angle(c: [f64; 2], rb: f64, q: [f64; 2]) -> f64 {
    let (dx, dy) = (q[0] - c[0], q[1] - c[1]);
    let r = dx.hypot(dy);
    let alpha = (rb / r).min(1.0).acos();
    dy.atan2(dx) + alpha.tan() - alpha
}

/// Point of roll length `l` on the involute of origin angle `theta0` (base radius `rb`,
/// centre `c`): tangent point at θ₀ − l/r_b, then l along the counter-clockwise tangent.
fn involute_point(c: [f64; 2], rb: f64, theta0: f64, l: f64) -> [f64; 2] {
    let e = unit(theta0 - l / rb);
    let t = rot90(e);
    [c[0] + rb * e[0] + l * t[0], c[1] + rb * e[1] + l * t[1]]
}

/// The corner contact of a pair at kinematic LOA position `s` (m from A): `None` inside
/// A–D (no corner geometry there) and beyond [`EXTENSION_BASE_PITCHES`] outside it.
pub fn corner_contact(pair: &GearPair, s: f64) -> Option<CornerContact> {
    let z = pair.path_length_m;
    let reach = EXTENSION_BASE_PITCHES * pair.base_pitch_m;
    if (0.0..=z).contains(&s) || s < -reach || s > z + reach {
        return None;
    }
    let f = Frame::new(pair);
    let (rbp, rbg) = (pair.pinion.base_radius_m, pair.gear.base_radius_m);
    let theta_p = f.angle_x() + (pair.l_xa_m + s) / rbp;
    let theta_g = f.angle_y() + (pair.l_ya_m - s) / rbg;
    if s < 0.0 {
        // gear tip corner against the pinion flank
        let q = involute_point(f.og, rbg, theta_g, pair.l_ya_m);
        let gap = rbp * wrap(origin_angle([0.0, 0.0], rbp, q) - theta_p);
        // the pinion-involute normal through q: tangent to the pinion base circle at the
        // point of angle ψ − atan(l/r_bp), l the roll length at q
        let l_q = (q[0] * q[0] + q[1] * q[1] - rbp * rbp).max(0.0).sqrt();
        let uc = rot90(unit(q[1].atan2(q[0]) - (l_q / rbp).atan()));
        let (pinion_arm_m, gear_arm_m, normal_tilt_rad) = arms(&f, q, uc);
        return Some(CornerContact { gap_m: gap, stiffness_factor: 1.0, pinion_arm_m, gear_arm_m, normal_tilt_rad });
    }
    // pinion tip corner against the gear flank
    let l_xd = pair.l_xa_m + z;
    let q = involute_point([0.0, 0.0], rbp, theta_p, l_xd);
    let gap_n = rbg * wrap(origin_angle(f.og, rbg, q) - theta_g);
    // the gear-involute normal through q: tangent to the gear base circle at angle β
    let (dx, dy) = (q[0] - f.og[0], q[1] - f.og[1]);
    let l_q = (dx * dx + dy * dy - rbg * rbg).max(0.0).sqrt();
    let beta = dy.atan2(dx) - (l_q / rbg).atan();
    let e = unit(beta);
    let t = rot90(e);
    let foot = [f.og[0] + rbg * e[0], f.og[1] + rbg * e[1]];
    let h_p = (foot[0] * t[1] - foot[1] * t[0]).abs();
    // u_c along the LOA direction: at D the gear's tangent point is Y (e = −n), u = −rot90(e)
    let (pinion_arm_m, gear_arm_m, normal_tilt_rad) = arms(&f, q, [-t[0], -t[1]]);
    Some(CornerContact { gap_m: gap_n * rbp / h_p, stiffness_factor: (h_p / rbp).powi(2), pinion_arm_m, gear_arm_m, normal_tilt_rad })
}

/// The normal distance (m) from the tip corner to the mating flank at `s`, computed
/// independently of [`corner_contact`] as the smallest Euclidean distance from the corner
/// to a densely sampled mating involute (`samples` points over the mating flank's roll
/// range); for tests of the involute-function gap.
pub fn corner_distance_by_sampling(pair: &GearPair, s: f64, samples: usize) -> f64 {
    let f = Frame::new(pair);
    let (rbp, rbg) = (pair.pinion.base_radius_m, pair.gear.base_radius_m);
    let theta_p = f.angle_x() + (pair.l_xa_m + s) / rbp;
    let theta_g = f.angle_y() + (pair.l_ya_m - s) / rbg;
    let (corner, centre, rb, theta0, l_max) = if s < 0.0 {
        (involute_point(f.og, rbg, theta_g, pair.l_ya_m), [0.0, 0.0], rbp, theta_p, pair.l_xa_m + pair.path_length_m)
    } else {
        (involute_point([0.0, 0.0], rbp, theta_p, pair.l_xa_m + pair.path_length_m), f.og, rbg, theta_g, pair.l_ya_m)
    };
    (0..=samples)
        .map(|i| {
            let p = involute_point(centre, rb, theta0, l_max * i as f64 / samples as f64);
            (p[0] - corner[0]).hypot(p[1] - corner[1])
        })
        .fold(f64::INFINITY, f64::min)
}
