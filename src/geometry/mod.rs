//! Involute geometry of an external spur pair and its line of action (seed §2, Fig. 1a).
//!
//! Equations (standard involute geometry, e.g. ISO 21771, Litvin & Fuentes 2004):
//! - reference radius r = z m / 2, base radius r_b = r cos α;
//! - operating pressure angle from the centre distance: cos α_w = a₀ cos α / a_w with
//!   a₀ = (z₁ + z₂) m / 2; for a pair given only by profile shifts,
//!   inv α_w = inv α + 2 tan α (x₁ + x₂)/(z₁ + z₂);
//! - LOA between the base tangency points X (pinion) and Y (gear): L_XY = a_w sin α_w;
//! - A (gear tip) at L_YA = √(r_ag² − r_bg²) from Y, D (pinion tip) at L_XD = √(r_ap² − r_bp²);
//! - path of contact Z = AD = L_XD − L_XA, base pitch λ = p_b = π m cos α,
//!   contact ratio σ = Z/λ; B = D − λ (LPSTC), C = A + λ (HPSTC), P at L_XP = r_bp tan α_w.
//!
//! Positions `s` along the LOA are measured from A towards D (m).

mod error;
pub mod relief;

use crate::units::LengthUnit;
pub use error::{GeometryError, Result};
use serde::Serialize;
use std::f64::consts::PI;

/// Largest lead modification and misalignment separation across the face: 5 % of the
/// module, the bound of the tip relief amount (deeper is not a modification).
pub const MAX_LEAD_MODULES: f64 = 0.05;

/// Involute function inv α = tan α − α.
pub fn inv(alpha: f64) -> f64 {
    alpha.tan() - alpha
}

/// Inverse of the involute function (Newton, converges for 0 ≤ inv < 1).
pub fn inv_inverse(value: f64) -> f64 {
    let mut a = (3.0 * value).cbrt().min(1.4); // inv α ≈ α³/3 for small α
    for _ in 0..50 {
        let f = inv(a) - value;
        let df = a.tan().powi(2);
        if df <= 0.0 {
            break;
        }
        let step = f / df;
        a -= step;
        if step.abs() < 1e-15 {
            break;
        }
    }
    a
}

/// Input description of one gear (SI), as read from a config.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GearSpec {
    /// Number of teeth.
    pub teeth: u32,
    /// Tip (outside) radius; default r + m (h_a* + x).
    pub tip_radius_m: Option<f64>,
    /// Root radius; default r − m (h_f* − x).
    pub root_radius_m: Option<f64>,
    /// Addendum coefficient h_a* (used when no tip radius is given).
    pub addendum_coefficient: f64,
    /// Dedendum coefficient h_f* (used when no root radius is given).
    pub dedendum_coefficient: f64,
    /// Profile shift coefficient x.
    pub profile_shift: f64,
    /// Circular tooth thickness on the reference circle; default m(π/2 + 2 x tan α).
    pub tooth_thickness_m: Option<f64>,
    /// Bore (rim inner) radius, enters the fillet-foundation compliance only.
    pub bore_radius_m: f64,
    /// Young's modulus (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Density (kg/m³).
    pub density_kg_m3: f64,
    /// Mass, if given (else a solid disk of reference radius and face width).
    pub mass_kg: Option<f64>,
    /// Polar moment of inertia, if given (else the solid disk's m r²/2).
    pub inertia_kg_m2: Option<f64>,
}

/// Input description of the pair (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PairSpec {
    /// Name of the pair.
    pub name: String,
    /// Module m (m).
    pub module_m: f64,
    /// Generating (reference) pressure angle α (rad).
    pub pressure_angle_rad: f64,
    /// Operating centre distance; default from the profile shifts.
    pub center_distance_m: Option<f64>,
    /// Face width b (m).
    pub face_width_m: f64,
    /// Tip radius of the generating rack ρ_fP (m).
    pub cutter_tip_radius_m: f64,
    /// Pinion (driving gear).
    pub pinion: GearSpec,
    /// Gear (driven).
    pub gear: GearSpec,
}

/// One gear of a validated pair (SI).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Gear {
    /// Number of teeth.
    pub teeth: u32,
    /// Reference radius r (m).
    pub pitch_radius_m: f64,
    /// Base radius r_b (m).
    pub base_radius_m: f64,
    /// Tip radius r_a (m).
    pub tip_radius_m: f64,
    /// Root radius r_f (m).
    pub root_radius_m: f64,
    /// Radius where the generated involute begins (true involute form radius, m).
    pub form_radius_m: f64,
    /// Profile shift x.
    pub profile_shift: f64,
    /// Circular tooth thickness on the reference circle (m).
    pub tooth_thickness_m: f64,
    /// Normal tooth thickness at the tip circle (m).
    pub tip_thickness_m: f64,
    /// Addendum of the generating rack, h_aP0 = r + x m − r_f (m).
    pub rack_addendum_m: f64,
    /// Bore radius (m).
    pub bore_radius_m: f64,
    /// Young's modulus (Pa).
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio.
    pub poisson: f64,
    /// Mass (kg).
    pub mass_kg: f64,
    /// Polar moment of inertia (kg·m²).
    pub inertia_kg_m2: f64,
}

/// A validated external spur pair with its line of action. Two pairs are equal when their
/// geometry and materials are (to 1e-9 relative, so that a pair written in mm and the same
/// pair written in inches are one pair); the display units are not compared.
#[derive(Debug, Clone, Serialize)]
pub struct GearPair {
    /// Name.
    pub name: String,
    /// Module (m).
    pub module_m: f64,
    /// Reference pressure angle (rad).
    pub pressure_angle_rad: f64,
    /// Operating pressure angle α_w (rad).
    pub operating_pressure_angle_rad: f64,
    /// Operating centre distance a_w (m).
    pub center_distance_m: f64,
    /// Face width (m).
    pub face_width_m: f64,
    /// Cutter tip radius ρ_fP (m).
    pub cutter_tip_radius_m: f64,
    /// Pinion.
    pub pinion: Gear,
    /// Gear.
    pub gear: Gear,
    /// Base pitch λ (m).
    pub base_pitch_m: f64,
    /// L_XY, length of the LOA between the base tangency points (m).
    pub l_xy_m: f64,
    /// L_XA (m).
    pub l_xa_m: f64,
    /// L_YA = L_XY − L_XA (m).
    pub l_ya_m: f64,
    /// Path of contact Z = AD (m).
    pub path_length_m: f64,
    /// Contact ratio σ = Z/λ.
    pub contact_ratio: f64,
    /// L_AP, from A to the pitch point (m).
    pub l_ap_m: f64,
    /// The unit system of the file the pair was read from (inches: US, else SI): the units
    /// of its figures and manufacturing charts.
    #[serde(skip)]
    pub display_units: crate::units::DisplayUnits,
}

impl PartialEq for GearPair {
    fn eq(&self, other: &GearPair) -> bool {
        match (serde_json::to_value(self), serde_json::to_value(other)) {
            (Ok(a), Ok(b)) => same_value(&a, &b),
            _ => false,
        }
    }
}

/// JSON values equal, numbers to 1e-9 relative (unit conversions round in the last digits).
fn same_value(a: &serde_json::Value, b: &serde_json::Value) -> bool {
    use serde_json::Value as V;
    match (a, b) {
        (V::Number(x), V::Number(y)) => match (x.as_f64(), y.as_f64()) {
            (Some(x), Some(y)) => x == y || (x - y).abs() <= 1e-9 * x.abs().max(y.abs()),
            _ => x == y,
        },
        (V::Array(x), V::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(x, y)| same_value(x, y)),
        (V::Object(x), V::Object(y)) => x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same_value(v, w))),
        _ => a == b,
    }
}

fn positive(field: &str, v: f64) -> Result<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(GeometryError::pair(field, format!("must be a finite size > 0, got {v}")))
    }
}

impl GearSpec {
    /// The config field that sets this gear's tip: `outside_diameter` when given, else
    /// `addendum_coefficient` (the field an error about the tip must name).
    fn tip_field(&self) -> &'static str {
        if self.tip_radius_m.is_some() {
            "outside_diameter"
        } else {
            "addendum_coefficient"
        }
    }

    fn build(&self, who: &str, m: f64, alpha: f64, face: f64, rho_fp: f64, u: LengthUnit) -> Result<Gear> {
        let f = |name: &str| format!("{who}.{name}");
        if self.teeth < 5 || self.teeth > 10_000 {
            return Err(GeometryError::pair(&f("teeth"), format!("must be 5…10000, got {}", self.teeth)));
        }
        if !self.profile_shift.is_finite() || self.profile_shift.abs() > 2.0 {
            return Err(GeometryError::pair(&f("profile_shift"), format!("must be within −2…2, got {}", self.profile_shift)));
        }
        let r = self.teeth as f64 * m / 2.0;
        let rb = r * alpha.cos();
        let x = self.profile_shift;
        let ra = match self.tip_radius_m {
            Some(v) => positive(&f("outside_diameter"), v)?,
            None => r + m * (positive(&f("addendum_coefficient"), self.addendum_coefficient)? + x),
        };
        let rf = match self.root_radius_m {
            Some(v) => positive(&f("root_diameter"), v)?,
            None => r - m * (positive(&f("dedendum_coefficient"), self.dedendum_coefficient)? - x),
        };
        if rf <= 0.0 || rf >= r {
            return Err(GeometryError::pair(
                &f("root_diameter"),
                format!("root diameter {} must lie inside the reference diameter {}", u.show(2.0 * rf), u.show(2.0 * r)),
            ));
        }
        if ra <= r || ra > r + 2.5 * m {
            return Err(GeometryError::pair(
                &f(self.tip_field()),
                format!(
                    "tip diameter {} must lie between the reference diameter {} and {} (2.5 modules above it)",
                    u.show(2.0 * ra),
                    u.show(2.0 * r),
                    u.show(2.0 * (r + 2.5 * m))
                ),
            ));
        }
        let s = self.tooth_thickness_m.unwrap_or(m * (PI / 2.0 + 2.0 * x * alpha.tan()));
        positive(&f("tooth_thickness"), s)?;
        if s >= PI * m {
            return Err(GeometryError::pair(
                &f("tooth_thickness"),
                format!("{} must be < the circular pitch π m = {}", u.show(s), u.show(PI * m)),
            ));
        }
        // Tip thickness: s_a = 2 r_a (s/(2r) + inv α − inv α_a).
        let alpha_a = (rb / ra).acos();
        let sa = 2.0 * ra * (s / (2.0 * r) + inv(alpha) - inv(alpha_a));
        if sa <= 0.0 {
            return Err(GeometryError::pair(
                &f(self.tip_field()),
                format!("the tooth is pointed: tip thickness {} ≤ 0; reduce the tip diameter or the profile shift", u.show(sa)),
            ));
        }
        let (h_a0, form) = self.form_point(who, (m, alpha, rho_fp), (r, rb, rf), u)?;
        positive(&f("bore_radius"), self.bore_radius_m)?;
        if self.bore_radius_m >= rf - m {
            return Err(GeometryError::pair(
                &f("bore_radius"),
                format!("{} leaves a rim thinner than one module below the root radius {}", u.show(self.bore_radius_m), u.show(rf)),
            ));
        }
        positive(&f("youngs_modulus"), self.youngs_modulus_pa)?;
        if !(self.poisson > 0.0 && self.poisson < 0.5) {
            return Err(GeometryError::pair(&f("poisson"), format!("must be in (0, 0.5), got {}", self.poisson)));
        }
        let rho = positive(&f("density"), self.density_kg_m3)?;
        let mass = match self.mass_kg {
            Some(v) => positive(&f("mass"), v)?,
            None => rho * PI * r * r * face,
        };
        let inertia = match self.inertia_kg_m2 {
            Some(v) => positive(&f("inertia"), v)?,
            None => 0.5 * rho * PI * r * r * face * r * r,
        };
        Ok(Gear {
            teeth: self.teeth,
            pitch_radius_m: r,
            base_radius_m: rb,
            tip_radius_m: ra,
            root_radius_m: rf,
            form_radius_m: form,
            profile_shift: x,
            tooth_thickness_m: s,
            tip_thickness_m: sa,
            rack_addendum_m: h_a0,
            bore_radius_m: self.bore_radius_m,
            youngs_modulus_pa: self.youngs_modulus_pa,
            poisson: self.poisson,
            mass_kg: mass,
            inertia_kg_m2: inertia,
        })
    }

    /// The rack-generated form point (ISO 21771): the rack's straight flank ends
    /// ρ_fP(1 − sin α) above its tip line; returns the rack addendum h_a0 = r + x m − r_f
    /// and the form radius r_F = √(r_b² + l_F²) (m), or the undercut error.
    fn form_point(
        &self,
        who: &str,
        (m, alpha, rho_fp): (f64, f64, f64),
        (r, rb, rf): (f64, f64, f64),
        u: LengthUnit,
    ) -> Result<(f64, f64)> {
        let f = |name: &str| format!("{who}.{name}");
        let x = self.profile_shift;
        // Rack-generated form: the rack's straight flank ends ρ_fP(1 − sin α) above its tip line.
        let h_a0 = r + x * m - rf;
        let h_straight = h_a0 - x * m - rho_fp * (1.0 - alpha.sin());
        // generating point distance from the pitch point along the generating line:
        let g = h_straight / alpha.sin();
        let l_form = r * alpha.sin() - g; // roll distance of the form point from the base tangency
        if l_form < 0.0 {
            return Err(GeometryError::pair(
                &f("profile_shift"),
                format!(
                    "undercut: the rack cutter's tip reaches {} below the base circle (roll length along the line of action) with {} teeth and profile shift {x}; increase {who}.profile_shift or {who}.teeth",
                    u.show(-l_form),
                    self.teeth
                ),
            ));
        }
        let form = (rb * rb + l_form * l_form).sqrt();
        Ok((h_a0, form))
    }
}

impl GearPair {
    /// Validate a pair specification and derive the line of action (messages in metres).
    pub fn new(spec: &PairSpec) -> Result<GearPair> {
        GearPair::new_in(spec, LengthUnit::METRE)
    }

    /// [`GearPair::new`] with the lengths of its error messages in `u` (the config's unit).
    /// Field names are the config's (`pair.center_distance`, `gear.addendum_coefficient`).
    pub fn new_in(spec: &PairSpec, u: LengthUnit) -> Result<GearPair> {
        let m = positive("pair.module", spec.module_m)?;
        let alpha = spec.pressure_angle_rad;
        if !(alpha >= MIN_PRESSURE_ANGLE_DEG.to_radians() && alpha <= MAX_PRESSURE_ANGLE_DEG.to_radians()) {
            return Err(GeometryError::pair(
                "pair.pressure_angle",
                format!("must be within {MIN_PRESSURE_ANGLE_DEG}°…{MAX_PRESSURE_ANGLE_DEG}°, got {:.3}°", alpha.to_degrees()),
            ));
        }
        let b = positive("pair.face_width", spec.face_width_m)?;
        let rho_fp = spec.cutter_tip_radius_m;
        if !(rho_fp.is_finite() && rho_fp >= 0.0 && rho_fp <= 0.5 * m) {
            return Err(GeometryError::pair(
                "pair.cutter_tip_radius_coefficient",
                format!("must be within 0…0.5 (of the module), got {}", rho_fp / m),
            ));
        }
        let p = spec.pinion.build("pinion", m, alpha, b, rho_fp, u)?;
        let g = spec.gear.build("gear", m, alpha, b, rho_fp, u)?;
        let (aw, alpha_w) = operating_centre_distance(spec, &p, &g, u)?;
        for (who, a, other, tip) in [("pinion", &p, &g, spec.pinion.tip_field()), ("gear", &g, &p, spec.gear.tip_field())] {
            let clearance = aw - a.tip_radius_m - other.root_radius_m;
            if clearance <= 0.0 {
                return Err(GeometryError::pair(
                    &format!("{who}.{tip}"),
                    format!(
                        "tip–root interference: tip clearance −{} ≤ 0, the {who}'s tip diameter {} overlaps the mating root circle at the centre distance {}",
                        u.show(-clearance),
                        u.show(2.0 * a.tip_radius_m),
                        u.show(aw)
                    ),
                ));
            }
        }
        let l_xy = aw * alpha_w.sin();
        let l_xd = (p.tip_radius_m.powi(2) - p.base_radius_m.powi(2)).sqrt();
        let l_ya = (g.tip_radius_m.powi(2) - g.base_radius_m.powi(2)).sqrt();
        let l_xa = l_xy - l_ya;
        // Tip interference: the mating tip must not reach below the involute form circle.
        for (who, a, l_start, tip) in [("gear", &p, l_xa, spec.gear.tip_field()), ("pinion", &g, l_xy - l_xd, spec.pinion.tip_field())] {
            let l_form = (a.form_radius_m.powi(2) - a.base_radius_m.powi(2)).sqrt();
            if l_start < l_form {
                let mate = if who == "gear" { "pinion" } else { "gear" };
                return Err(GeometryError::pair(
                    &format!("{who}.{tip}"),
                    format!(
                        "tip interference: the {who}'s tip reaches {} (roll length along the line of action) below the {mate}'s involute form diameter {}; reduce {who}.{tip} or increase the centre distance",
                        u.show(l_form - l_start),
                        u.show(2.0 * a.form_radius_m)
                    ),
                ));
            }
        }
        let z = l_xd - l_xa;
        let base_pitch = PI * m * alpha.cos();
        check_contact_ratio(spec, z / base_pitch, aw, &p, &g, u)?;
        let eps = z / base_pitch;
        let l_ap = p.base_radius_m * alpha_w.tan() - l_xa;
        Ok(GearPair {
            display_units: if u.name == "in" { crate::units::DisplayUnits::Us } else { crate::units::DisplayUnits::Si },
            name: spec.name.clone(),
            module_m: m,
            pressure_angle_rad: alpha,
            operating_pressure_angle_rad: alpha_w,
            center_distance_m: aw,
            face_width_m: b,
            cutter_tip_radius_m: rho_fp,
            pinion: p,
            gear: g,
            base_pitch_m: base_pitch,
            l_xy_m: l_xy,
            l_xa_m: l_xa,
            l_ya_m: l_ya,
            path_length_m: z,
            contact_ratio: eps,
            l_ap_m: l_ap,
        })
    }

    /// Normal backlash j_bn at the operating centre distance (m, along the line of action;
    /// ISO 21771:2007 §5.3): 0 for the tight mesh, negative never (refused by `new`
    /// beyond rounding).
    pub fn normal_backlash_m(&self) -> f64 {
        normal_backlash(self.pressure_angle_rad, self.operating_pressure_angle_rad, &self.pinion, &self.gear)
    }

    /// Recommended minimum normal backlash j_bn,min = ⅔ (0.06 + 0.0005 a + 0.03 m) mm (a, m
    /// in mm; ISO/TR 10064-2:1996 eq. 12, AGMA 2002) (m).
    pub fn minimum_backlash_m(&self) -> f64 {
        2.0 / 3.0 * (0.06 + 0.0005 * self.center_distance_m * 1e3 + 0.03 * self.module_m * 1e3) * 1e-3
    }

    /// A warning when the backlash exceeds [`BACKLASH_WARNING_FACTOR`] × the minimum: the
    /// centre distance is probably larger than meant (the contact ratio falls with it).
    pub fn backlash_warning(&self, u: LengthUnit) -> Option<String> {
        let (j, jmin) = (self.normal_backlash_m(), self.minimum_backlash_m());
        (j > BACKLASH_WARNING_FACTOR * jmin).then(|| {
            format!(
                "pair.center_distance: {} gives a normal backlash of {} ({:.1} × the ISO/TR 10064-2 minimum {}) and a contact ratio of {:.3}; check the centre distance",
                u.show(self.center_distance_m),
                u.show(j),
                j / jmin,
                u.show(jmin),
                self.contact_ratio
            )
        })
    }

    /// Position of B (LPSTC) from A: Z − λ.
    pub fn s_b(&self) -> f64 {
        self.path_length_m - self.base_pitch_m
    }
    /// Position of C (HPSTC) from A: λ.
    pub fn s_c(&self) -> f64 {
        self.base_pitch_m
    }
    /// Position of the pitch point P from A.
    pub fn s_p(&self) -> f64 {
        self.l_ap_m
    }
    /// Pinion radius of curvature (= friction moment arm X_p, seed eq. 5a) at s.
    pub fn rho_p(&self, s: f64) -> f64 {
        self.l_xa_m + s
    }
    /// Gear radius of curvature (= moment arm X_g, seed eq. 5b) at s.
    pub fn rho_g(&self, s: f64) -> f64 {
        self.l_ya_m - s
    }
    /// Gear ratio z_g / z_p (= Ω_p/Ω_g).
    pub fn ratio(&self) -> f64 {
        self.gear.teeth as f64 / self.pinion.teeth as f64
    }
    /// Mesh period t_c = λ / (Ω_p r_bp) (s).
    pub fn mesh_period_s(&self, pinion_speed_rad_s: f64) -> f64 {
        self.base_pitch_m / (pinion_speed_rad_s * self.pinion.base_radius_m)
    }
    /// Equivalent (torsional) mass m_e = J_p J_g / (J_p r_bg² + J_g r_bp²) (kg).
    pub fn equivalent_mass_kg(&self) -> f64 {
        let (jp, jg) = (self.pinion.inertia_kg_m2, self.gear.inertia_kg_m2);
        jp * jg / (jp * self.gear.base_radius_m.powi(2) + jg * self.pinion.base_radius_m.powi(2))
    }
    /// E* of the pair: 1/E* = (1 − ν_p²)/E_p + (1 − ν_g²)/E_g (Pa).
    pub fn e_star_pa(&self) -> f64 {
        let c = |g: &Gear| (1.0 - g.poisson * g.poisson) / g.youngs_modulus_pa;
        1.0 / (c(&self.pinion) + c(&self.gear))
    }
    /// Pinion roll angle (rad) at LOA position s: (L_XA + s)/r_bp.
    pub fn pinion_roll_angle(&self, s: f64) -> f64 {
        (self.l_xa_m + s) / self.pinion.base_radius_m
    }
    /// Gear roll angle (rad) at s: (L_YA − s)/r_bg.
    pub fn gear_roll_angle(&self, s: f64) -> f64 {
        (self.l_ya_m - s) / self.gear.base_radius_m
    }
    /// Radius (m) of the involute point of roll angle ξ on a gear of base radius r_b:
    /// r = r_b √(1 + ξ²) (the radius of curvature r_b ξ is the tangent from the base circle).
    pub fn involute_radius(base_radius_m: f64, roll_angle_rad: f64) -> f64 {
        base_radius_m * (1.0 + roll_angle_rad * roll_angle_rad).sqrt()
    }
    /// Roll angle (rad) of the involute point at radius r (≥ r_b): ξ = √((r/r_b)² − 1).
    pub fn involute_roll_angle(base_radius_m: f64, radius_m: f64) -> f64 {
        ((radius_m / base_radius_m).powi(2) - 1.0).max(0.0).sqrt()
    }
    /// Pinion radius (m) of the contact point at LOA position s.
    pub fn pinion_radius_at(&self, s: f64) -> f64 {
        GearPair::involute_radius(self.pinion.base_radius_m, self.pinion_roll_angle(s))
    }
    /// Gear radius (m) of the contact point at LOA position s.
    pub fn gear_radius_at(&self, s: f64) -> f64 {
        GearPair::involute_radius(self.gear.base_radius_m, self.gear_roll_angle(s))
    }
    /// LOA position s of the pinion contact point at radius r (inverse of
    /// [`GearPair::pinion_radius_at`]): s = r_bp ξ − L_XA.
    pub fn pinion_s_at_radius(&self, radius_m: f64) -> f64 {
        self.pinion.base_radius_m * GearPair::involute_roll_angle(self.pinion.base_radius_m, radius_m) - self.l_xa_m
    }
    /// LOA position s of the gear contact point at radius r: s = L_YA − r_bg ξ.
    pub fn gear_s_at_radius(&self, radius_m: f64) -> f64 {
        self.l_ya_m - self.gear.base_radius_m * GearPair::involute_roll_angle(self.gear.base_radius_m, radius_m)
    }

    /// Hertz pressure at the pitch point under the whole load, p₀ = √(w′E*/(πR′)),
    /// w′ = W/b, W = T_p/r_bp, 1/R′ = 1/ρ_p + 1/ρ_g (line contact; Johnson, *Contact
    /// Mechanics*, 1985, eq. 4.45) (Pa).
    pub fn pitch_hertz_pressure_pa(&self, pinion_torque_nm: f64) -> f64 {
        let w = pinion_torque_nm.abs() / self.pinion.base_radius_m / self.face_width_m;
        let (rp, rg) = (self.rho_p(self.s_p()), self.rho_g(self.s_p()));
        let r = rp * rg / (rp + rg);
        (w * self.e_star_pa() / (std::f64::consts::PI * r)).sqrt()
    }

    /// The operating range in which this model means something ([`OperatingLimits`]).
    pub fn operating_limits(&self) -> OperatingLimits {
        let p1 = self.pitch_hertz_pressure_pa(1.0);
        OperatingLimits {
            max_torque_nm: (MAX_HERTZ_PRESSURE_PA / p1).powi(2),
            max_speed_rad_s: MAX_PITCH_LINE_VELOCITY_M_S / self.pinion.pitch_radius_m,
        }
    }

    /// `Err(message)` when a pinion torque (N·m) or speed (rad/s) lies outside
    /// [`GearPair::operating_limits`]; the message gives the value, the cause and the range.
    pub fn check_operating(&self, torque_nm: f64, speed_rad_s: f64) -> std::result::Result<(), (&'static str, String)> {
        self.check_torque(torque_nm).map_err(|m| ("torque", m))?;
        self.check_speed(speed_rad_s).map_err(|m| ("speed", m))
    }

    /// `Err(message)` when a pinion torque (N·m) is negative, non-finite or above
    /// [`OperatingLimits::max_torque_nm`].
    pub fn check_torque(&self, torque_nm: f64) -> std::result::Result<(), String> {
        let max = self.operating_limits().max_torque_nm;
        if torque_nm.is_finite() && torque_nm >= 0.0 && torque_nm <= max {
            return Ok(());
        }
        let p = self.pitch_hertz_pressure_pa(torque_nm) / 1e9;
        Err(format!(
            "{torque_nm} N·m is outside 0…{max:.1} N·m: it gives a pitch-point Hertz pressure of {p:.3} GPa, above the {:.1} GPa at which this elastic model stops meaning anything",
            MAX_HERTZ_PRESSURE_PA / 1e9
        ))
    }

    /// `Err(message)` when a pinion speed (rad/s) is not > 0, non-finite or above
    /// [`OperatingLimits::max_speed_rad_s`].
    pub fn check_speed(&self, speed_rad_s: f64) -> std::result::Result<(), String> {
        let max = self.operating_limits().max_speed_rad_s;
        if speed_rad_s.is_finite() && speed_rad_s > 0.0 && speed_rad_s <= max {
            return Ok(());
        }
        let v = speed_rad_s * self.pinion.pitch_radius_m;
        Err(format!(
            "{} rpm is outside (0, {:.0}] rpm: its pitch-line velocity {v:.1} m/s exceeds {MAX_PITCH_LINE_VELOCITY_M_S} m/s",
            crate::units::rad_s_to_rpm(speed_rad_s),
            crate::units::rad_s_to_rpm(max)
        ))
    }
}

/// Range of the reference (generating) pressure angle α (°): 14.5°, 20° and 25° are the
/// standard racks (ISO 53, AGMA 201); the involute relations hold well beyond, and
/// gearopt refuses outside 10°…35° (a typing or unit error, e.g. radians written as °).
pub const MIN_PRESSURE_ANGLE_DEG: f64 = 10.0;
/// See [`MIN_PRESSURE_ANGLE_DEG`].
pub const MAX_PRESSURE_ANGLE_DEG: f64 = 35.0;

/// Negative backlash tolerated before a centre distance counts as tooth interference:
/// 0.1 % of the module (≈ 3 µm at m = 3.2 mm), so that tooth data rounded to four digits
/// (FZG type C: x = 0.1817/0.1715 at a = 91.5 mm gives −0.06 µm) is not refused.
const BACKLASH_TOLERANCE_MODULES: f64 = 1e-3;

/// A centre distance whose normal backlash exceeds this many times the ISO/TR 10064-2
/// minimum ([`GearPair::minimum_backlash_m`]) draws a warning (a gearopt choice: design
/// backlash plus tolerances rarely exceeds 2–3 × the minimum; the NASA pair has 1.9 ×).
pub const BACKLASH_WARNING_FACTOR: f64 = 3.0;

/// Operating pressure angle α_w0 of the tight (zero-backlash) mesh of two gears with
/// reference tooth thicknesses s₁, s₂: inv α_w0 = inv α + (s₁ + s₂ − π m)/(m (z₁ + z₂))
/// (ISO 21771:2007 §5.3; with s = m(π/2 + 2 x tan α) it is the profile-shift form).
fn tight_mesh_angle(alpha: f64, m: f64, p: &Gear, g: &Gear) -> f64 {
    let z = (p.teeth + g.teeth) as f64;
    inv_inverse(inv(alpha) + (p.tooth_thickness_m + g.tooth_thickness_m - PI * m) / (m * z))
}

/// Normal backlash j_bn (m, along the line of action) at the operating pressure angle
/// α_w: j_bn = p_bt − (s_w1 + s_w2) cos α_w with the tooth thickness on the operating
/// pitch circle s_w = 2 r_w (s/(2r) + inv α − inv α_w), r_w = r_b/cos α_w (ISO 21771:2007
/// §5.3, ISO/TR 10064-2:1996 §2.3). Negative: the teeth would have to overlap.
fn normal_backlash(alpha: f64, alpha_w: f64, p: &Gear, g: &Gear) -> f64 {
    let sw =
        |x: &Gear| 2.0 * x.base_radius_m / alpha_w.cos() * (x.tooth_thickness_m / (2.0 * x.pitch_radius_m) + inv(alpha) - inv(alpha_w));
    2.0 * PI * p.base_radius_m / p.teeth as f64 - (sw(p) + sw(g)) * alpha_w.cos()
}

/// The operating centre distance and pressure angle: the config's `pair.center_distance`
/// (refused when the base circles overlap or the teeth would interfere, negative backlash)
/// or, without it, the distance of the profile shifts.
fn operating_centre_distance(spec: &PairSpec, p: &Gear, g: &Gear, u: LengthUnit) -> Result<(f64, f64)> {
    let (m, alpha) = (spec.module_m, spec.pressure_angle_rad);
    let a0 = (p.teeth + g.teeth) as f64 * m / 2.0;
    let Some(aw) = spec.center_distance_m else {
        let inv_w = inv(alpha) + 2.0 * alpha.tan() * (p.profile_shift + g.profile_shift) / (p.teeth + g.teeth) as f64;
        let aw_ = inv_inverse(inv_w);
        return Ok((a0 * alpha.cos() / aw_.cos(), aw_));
    };
    let aw = positive("pair.center_distance", aw)?;
    let tight = a0 * alpha.cos() / tight_mesh_angle(alpha, m, p, g).cos();
    let c = a0 * alpha.cos() / aw;
    if !(c > 0.0 && c < 1.0) {
        let msg = format!(
            "{} is too small for the base circles (sum {}); the tight-mesh centre distance is {}",
            u.show(aw),
            u.show(a0 * alpha.cos()),
            u.show(tight)
        );
        return Err(GeometryError::pair("pair.center_distance", msg));
    }
    let j = normal_backlash(alpha, c.acos(), p, g);
    if j < -BACKLASH_TOLERANCE_MODULES * m {
        return Err(GeometryError::pair(
            "pair.center_distance",
            format!(
                "tooth interference: {} is {} below the tight-mesh (zero-backlash) centre distance {} of these tooth thicknesses (normal backlash {}); increase pair.center_distance or reduce the tooth thicknesses",
                u.show(aw),
                u.show(tight - aw),
                u.show(tight),
                u.show(j)
            ),
        ));
    }
    Ok((aw, c.acos()))
}

/// Refuse a contact ratio outside 1 ≤ σ < 2, naming the field that causes it: a given
/// centre distance when the tight mesh would have σ ≥ 1 (with the largest centre distance
/// of σ = 1, found by bisection: σ falls as the centre distance grows), else the tips.
fn check_contact_ratio(spec: &PairSpec, eps: f64, aw: f64, p: &Gear, g: &Gear, u: LengthUnit) -> Result<()> {
    let tips = format!("pinion.{} / gear.{}", spec.pinion.tip_field(), spec.gear.tip_field());
    if eps >= 2.0 {
        return Err(GeometryError::pair(&tips, format!("contact ratio {eps:.4} ≥ 2: gearopt models low-contact-ratio pairs (1 ≤ σ < 2)")));
    }
    if eps >= 1.0 {
        return Ok(());
    }
    let (m, alpha) = (spec.module_m, spec.pressure_angle_rad);
    let a0 = (p.teeth + g.teeth) as f64 * m / 2.0;
    let sigma = |a: f64| {
        let aw_ = (a0 * alpha.cos() / a).min(1.0).acos();
        let (l_xd, l_ya) =
            ((p.tip_radius_m.powi(2) - p.base_radius_m.powi(2)).sqrt(), (g.tip_radius_m.powi(2) - g.base_radius_m.powi(2)).sqrt());
        (l_xd + l_ya - a * aw_.sin()) / (PI * m * alpha.cos())
    };
    // the centre distance is the cause when the tight mesh of these teeth has σ ≥ 1
    let tight = a0 * alpha.cos() / tight_mesh_angle(alpha, m, p, g).cos();
    if spec.center_distance_m.is_some() && sigma(tight) >= 1.0 {
        let (mut lo, mut hi) = (tight, aw);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if sigma(mid) >= 1.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let j = normal_backlash(alpha, (a0 * alpha.cos() / aw).acos(), p, g);
        return Err(GeometryError::pair(
            "pair.center_distance",
            format!(
                "contact ratio {eps:.4} < 1 at {} (tight mesh {}, normal backlash {}): the teeth lose contact; the contact ratio reaches 1 at {}",
                u.show(aw),
                u.show(tight),
                u.show(j),
                u.show(lo)
            ),
        ));
    }
    Err(GeometryError::pair(&tips, format!("contact ratio {eps:.4} < 1: the teeth lose contact; increase the tip diameters")))
}

/// Largest pitch-point Hertz pressure the elastic model accepts (Pa): 4.0 GPa, the
/// line-contact pressure at which hardened bearing steel takes a permanent set of
/// 10⁻⁴ of the roller diameter (ISO 76:2006, static load rating of roller bearings).
/// Case-hardened gears are rated at σ_Hlim ≈ 1.5 GPa (ISO 6336-5, MQ), so any design
/// load sits well inside it.
pub const MAX_HERTZ_PRESSURE_PA: f64 = 4.0e9;

/// Largest pitch-line velocity (m/s): 200 m/s, the upper end of high-speed turbo gear
/// units (Niemann & Winter, *Maschinenelemente* II, 1989, §21); beyond it windage,
/// lubricant film and centrifugal effects this model lacks dominate.
pub const MAX_PITCH_LINE_VELOCITY_M_S: f64 = 200.0;

/// The physical operating range of a pair ([`GearPair::operating_limits`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingLimits {
    /// Pinion torque giving [`MAX_HERTZ_PRESSURE_PA`] at the pitch point (N·m).
    pub max_torque_nm: f64,
    /// Pinion speed giving [`MAX_PITCH_LINE_VELOCITY_M_S`] (rad/s).
    pub max_speed_rad_s: f64,
}
