//! The pair's geometry, stiffness and modal outputs at its reference mesh (`gearopt
//! geometry`, `static`, `modes`).

use super::{PairModel, StaticDesignResult};
use crate::contact::MeshStiffnessProfile;
use crate::geometry::relief::ReliefDesign;

/// The perfect involute's loaded mesh at the config's reference torque
/// ([`crate::config::Config::reference_torque_nm`]): the one static solution behind the
/// mean mesh stiffness and the natural modes of `geometry`, `static` and `modes`.
#[derive(Debug, Clone)]
pub struct ReferenceMesh {
    /// Reference torque (N·m) and where it comes from.
    pub torque_nm: f64,
    /// The config key the torque comes from.
    pub source: &'static str,
    /// Mean of the mesh stiffness over one mesh cycle (N/m).
    pub mesh_k_mean_n_per_m: f64,
    /// Per-pair profile along the path (seed eq. 14).
    pub profile: MeshStiffnessProfile,
}

impl PairModel {
    /// The [`ReferenceMesh`]; `progress` advances once per mesh position of its one static
    /// solution ([`static_work`] of 1 solution; the caller starts and finishes it).
    pub fn reference_mesh(&self, progress: &dyn crate::report::Progress) -> ReferenceMesh {
        let k = |s: f64| self.k(s);
        let (torque_nm, source) = self.config.reference_torque_nm();
        let involute = ReliefDesign::none();
        let sm = self.static_model(&involute, &k);
        let sol = sm.solve_observed(torque_nm, &|| progress.advance());
        let mesh_k_mean_n_per_m = sol.mesh_k_n_per_m.iter().sum::<f64>() / sol.mesh_k_n_per_m.len().max(1) as f64;
        ReferenceMesh { torque_nm, source, mesh_k_mean_n_per_m, profile: sm.profile_of(&sol) }
    }

    /// Geometry, line of action and stiffness of the pair as JSON (`gearopt geometry`);
    /// `speed_rad_s` adds the mesh period.
    pub fn geometry_json(&self, speed_rad_s: Option<f64>) -> serde_json::Value {
        self.geometry_json_at(speed_rad_s, &self.reference_mesh(&()))
    }

    /// As [`PairModel::geometry_json`], with the reference mesh already solved.
    pub fn geometry_json_at(&self, speed_rad_s: Option<f64>, r: &ReferenceMesh) -> serde_json::Value {
        let p = self.pair();
        let (t_ref, t_src, k_mean) = (r.torque_nm, r.source, r.mesh_k_mean_n_per_m);
        let gamma_per_n = self.config.rig.support_misalignment_per_n();
        serde_json::json!({
            "name": p.name,
            "contact_ratio": p.contact_ratio,
            "base_pitch_m": p.base_pitch_m,
            "path_of_contact_m": p.path_length_m,
            "module_m": p.module_m,
            "center_distance_m": p.center_distance_m,
            "operating_pressure_angle_deg": p.operating_pressure_angle_rad.to_degrees(),
            "l_xa_m": p.l_xa_m, "l_ap_m": p.l_ap_m, "l_yc_m": p.l_ya_m - p.s_c(), "l_xy_m": p.l_xy_m,
            "points_from_A_m": { "A": 0.0, "B": p.s_b(), "P": p.s_p(), "C": p.s_c(), "D": p.path_length_m },
            "mesh_period_s": speed_rad_s.map(|w| p.mesh_period_s(w)),
            "pinion": p.pinion, "gear": p.gear,
            "single_pair_stiffness_source": self.stiffness.source,
            "single_pair_stiffness_min_N_per_m": self.stiffness.min(),
            "single_pair_stiffness_max_N_per_m": self.stiffness.max(),
            "iso6336_single_stiffness_N_per_m": self.iso_single_n_per_m,
            "iso6336_mesh_stiffness_N_per_m": self.iso_mesh_n_per_m,
            "single_pair_stiffness_max_over_iso": self.stiffness.max() / self.iso_single_n_per_m,
            "mesh_stiffness_mean_N_per_m": k_mean,
            "reference_torque_Nm": t_ref,
            "reference_torque_source": t_src,
            "equivalent_mass_kg": p.equivalent_mass_kg(),
            "rig": self.config.rig,
            "natural_modes": self.natural_modes_at(r),
            "support_misalignment_rad_per_N": gamma_per_n,
            "support_misalignment_at_reference_rad": gamma_per_n.map(|g| g * t_ref / p.pinion.base_radius_m),
            "assumed": self.config.assumed(),
        })
    }

    /// The text summary of `gearopt geometry` (units on every number).
    pub fn geometry_text(&self, speed_rad_s: Option<f64>) -> String {
        self.geometry_text_at(speed_rad_s, &self.reference_mesh(&()))
    }

    /// As [`PairModel::geometry_text`], with the reference mesh already solved.
    pub fn geometry_text_at(&self, speed_rad_s: Option<f64>, r: &ReferenceMesh) -> String {
        let (p, u) = (self.pair(), self.pair().display_units);
        let mut s = format!(
            "{}: contact ratio {:.4}, base pitch {}, path of contact {}\n",
            p.name,
            p.contact_ratio,
            u.mm_text(p.base_pitch_m, 4),
            u.mm_text(p.path_length_m, 4)
        );
        s += &format!(
            "  A 0 | B {:.4} | P {:.4} | C {:.4} | D {:.4} mm from A; L_XA {:.4} mm\n",
            p.s_b() * 1e3,
            p.s_p() * 1e3,
            p.s_c() * 1e3,
            p.path_length_m * 1e3,
            p.l_xa_m * 1e3
        );
        s += &format!(
            "  single-pair stiffness {:.3}…{:.3} N/µm ({}), ISO 6336-1 c'b {:.3} N/µm\n",
            self.stiffness.min() * 1e-6,
            self.stiffness.max() * 1e-6,
            self.stiffness.source,
            self.iso_single_n_per_m * 1e-6
        );
        s += &format!(
            "  mean mesh stiffness {:.1} N/µm = {:.2} N/(mm·µm) per face width (involute at {}), ISO 6336-1 c_γα·b {:.1} N/µm ({:.2} N/(mm·µm))\n",
            r.mesh_k_mean_n_per_m * 1e-6,
            r.mesh_k_mean_n_per_m * 1e-9 / p.face_width_m,
            u.torque_text(r.torque_nm, 2),
            self.iso_mesh_n_per_m * 1e-6,
            self.iso_mesh_n_per_m * 1e-9 / p.face_width_m
        );
        if let Some(w) = speed_rad_s {
            s += &format!("  mesh period {:.4} ms at {:.0} rpm\n", p.mesh_period_s(w) * 1e3, crate::units::rad_s_to_rpm(w));
        }
        // f_mesh at the given speed, else the config's; without either the ratio is left out
        let f_mesh = speed_rad_s.or(self.config.operating.speed_rad_s).map(|w| 1.0 / p.mesh_period_s(w));
        let modes: Vec<String> = self
            .natural_modes_at(r)
            .iter()
            .map(|m| match f_mesh {
                Some(f) => format!("{} {:.0} Hz ({:.2} f_mesh)", m.name, m.frequency_hz, m.frequency_hz / f),
                None => format!("{} {:.0} Hz", m.name, m.frequency_hz),
            })
            .collect();
        let (t_ref, t_src) = (r.torque_nm, r.source);
        s +=
            &format!("  natural modes (mean mesh stiffness, involute at {} from {t_src}): {}\n", u.torque_text(t_ref, 2), modes.join(", "));
        let r = &self.config.rig;
        let sm = r.support_mass_kg;
        let kind = |o: &Option<crate::dynamics::support::ShaftSupport>| if o.is_some() { "shaft and bearings" } else { "lumped springs" };
        s += &format!(
            "  supports: pinion ({}) LOA {:.3e} / OLOA {:.3e} N/m, added mass {:.3} / {:.3} kg; gear ({}) LOA {:.3e} / OLOA {:.3e} N/m, added mass {:.3} / {:.3} kg\n",
            kind(&r.pinion_support),
            r.k_pinion_loa,
            r.k_pinion_oloa,
            sm[0],
            sm[1],
            kind(&r.gear_support),
            r.k_gear_loa,
            r.k_gear_oloa,
            sm[2],
            sm[3]
        );
        if let Some(g) = self.config.rig.support_misalignment_per_n() {
            // a symmetric mounting gives round-off (~1e-21 rad): shown as 0, not as −0.0000
            let gamma = Some(g * t_ref / p.pinion.base_radius_m).filter(|v| v.abs() > 1e-12).unwrap_or(0.0);
            s += &format!(
                "  mesh misalignment from the supports' deflection at {}: {:.4} mrad, γ b = {:.3} µm over the face ({:.3e} rad/N; {})\n",
                u.torque_text(t_ref, 2),
                gamma * 1e3,
                gamma * p.face_width_m * 1e6,
                g,
                if self.config.contact.face.misalignment_per_load_rad_per_n != 0.0 {
                    "applied to the contact"
                } else {
                    "not applied to the contact: [contact] support_misalignment = true applies it"
                }
            );
        }
        for w in &r.support_warnings {
            s += &format!("  warning: {w}\n");
        }
        s
    }

    /// Natural modes of the mean-stiffness system (perfect involute at the config's
    /// reference torque, [`crate::config::Config::reference_torque_nm`]): three LOA/torsional modes and the two OLOA support modes.
    pub fn natural_modes(&self) -> Vec<crate::dynamics::modal::Mode> {
        self.natural_modes_at(&self.reference_mesh(&()))
    }

    /// As [`PairModel::natural_modes`], with the reference mesh already solved.
    pub fn natural_modes_at(&self, r: &ReferenceMesh) -> Vec<crate::dynamics::modal::Mode> {
        let k = crate::dynamics::modal::mean_mesh_stiffness(&r.profile, self.pair().base_pitch_m);
        crate::dynamics::modal::natural_modes(self.pair(), &self.config.rig, k)
    }

    /// The text table of `gearopt static` (units in the header, the config's units: SI, or
    /// US customary with a line giving the conversion).
    pub fn static_text(&self, results: &[StaticDesignResult]) -> String {
        let (p, u) = (self.pair(), self.pair().display_units);
        let us = u == crate::units::DisplayUnits::Us;
        // roll lengths and contact positions: mm, or in with one more decimal
        let (big_unit, big_dec) = (u.big_unit(), if us { 4 } else { 3 });
        let mut s = format!(
            "{}: contact ratio {:.4}; single-pair stiffness {:.1}…{:.1} N/µm ({})\n",
            p.name,
            p.contact_ratio,
            self.stiffness.min() * 1e-6,
            self.stiffness.max() * 1e-6,
            self.stiffness.source
        );
        let (lu, tu) = (u.length_unit(), u.torque_unit());
        s += &format!(
            "{:<8} {:>12} {:>12} {:>16} {:>16} {:>26}\n",
            "design",
            format!("amount {lu}"),
            format!("length {big_unit}"),
            format!("min p-p STE {lu}"),
            format!("at torque {tu}"),
            format!("contact at max torque {big_unit}")
        );
        let mut edge = false;
        for r in results {
            let (a, l) = r.relief.pinion.map_or((0.0, 0.0), |t| (u.length(t.amount_m), u.big(t.length_m)));
            let (min, at) = match interior_minimum(r) {
                Some((t, ste)) => (format!("{:.3}", u.length(ste)), format!("{:.1}", u.torque(t))),
                None => {
                    edge = true;
                    ("–".to_string(), "–".to_string())
                }
            };
            let i = r.torques_nm.iter().enumerate().fold(0, |b, (i, &t)| if t > r.torques_nm[b] { i } else { b });
            let extent = match (r.contact_start_m.get(i), r.contact_end_m.get(i)) {
                (Some(a), Some(b)) => format!("{:.big_dec$} … {:.big_dec$}", u.big(*a), u.big(*b)),
                _ => "–".to_string(),
            };
            s += &format!("{:<8} {:>12.2} {:>12.big_dec$} {:>16} {:>16} {:>26}\n", r.name, a, l, min, at, extent);
        }
        if edge {
            s += "  –: the p-p STE has no minimum inside the torque range (it is smallest at an end of the range: no load this design is tuned for)\n";
        }
        s += &format!(
            "contact extent: {} (A at 0, D at {} along the line of action)\n",
            results.first().map_or("path", |r| r.contact_extent.name()),
            u.mm_text(p.path_length_m, 3)
        );
        if us {
            s += &format!("  units of the config (US customary); {}, 1 in = 25.4 mm\n", u.note());
        }
        s
    }
}

/// The smallest p-p STE of a Harris sweep over its loaded torques (> 0 N·m) and its torque,
/// when it lies inside the range (not at its first or last loaded torque): the load a
/// design is tuned for. `None` when the p-p STE is smallest at an end of the range.
pub fn interior_minimum(r: &StaticDesignResult) -> Option<(f64, f64)> {
    let loaded: Vec<(f64, f64)> =
        r.torques_nm.iter().zip(&r.ste_pp_m).filter(|(t, v)| **t > 0.0 && v.is_finite()).map(|(t, v)| (*t, *v)).collect();
    let (i, best) = loaded.iter().enumerate().min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?;
    (i > 0 && i + 1 < loaded.len()).then_some(*best)
}
