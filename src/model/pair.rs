//! The analysis of one pair: config → single-pair stiffness → relief designs → static
//! model (and, through [`crate::dynamics`], the dynamic model). Everything that does not
//! depend on the relief design (geometry, tooth compliance) is computed once here and
//! shared by all designs and torques.

use super::kgrid::StiffnessGrid;
use super::{load_relief_file, scale_amounts, ReliefChoice};
use crate::compliance::{self, contact_path, tooth_blank, SinglePairStiffness};
use crate::config::Config;
use crate::contact::{MeshStiffnessProfile, Solver, StaticModel};
use crate::error::{Error, Result};
use crate::geometry::relief::{Classical, ReliefDesign};
use crate::geometry::GearPair;
use std::path::Path;

/// A pair with its single-pair stiffness, ready to analyse any relief design.
#[derive(Debug, Clone)]
pub struct PairModel {
    /// The validated config.
    pub config: Config,
    /// Single-pair stiffness along the path (analytical or from a table). [`PairModel::k`]
    /// reads it through `k_grid`, built from it by [`PairModel::new`]: its values are not
    /// to be changed in place (build another model from a table instead).
    pub stiffness: SinglePairStiffness,
    /// k(s) at the static model's positions, from `stiffness` (unscaled).
    k_grid: std::sync::Arc<StiffnessGrid>,
    /// ISO 6336-1 single stiffness c'·b (N/m), for reference.
    pub iso_single_n_per_m: f64,
    /// ISO 6336-1 mesh stiffness c_γα·b (N/m), for reference.
    pub iso_mesh_n_per_m: f64,
    /// Factor on the single-pair stiffness (1: as computed or tabulated). The diagnose
    /// calibration sets it; every static and dynamic result uses k(s) × this factor.
    pub stiffness_scale: f64,
}

impl PairModel {
    /// Build from a config; `table` (e.g. `--stiffness-table`) overrides the config's
    /// table; with neither, the analytical compliance model is used.
    pub fn new(config: Config, table: Option<&Path>) -> Result<PairModel> {
        let pair = &config.pair;
        let (p, g) = (tooth_blank(pair, &pair.pinion), tooth_blank(pair, &pair.gear));
        let path = contact_path(pair);
        let table = table.map(Path::to_path_buf).or_else(|| config.statics.stiffness_table.clone());
        let stiffness = match table {
            Some(t) => compliance::read_table(&t, pair.path_length_m)?,
            None => compliance::analytical(&p, &g, &path, config.statics.stiffness_points, config.statics.integration_points)?,
        };
        // ISO C_B with the standard basic rack dedendum h_fP = 1.25 m (the reference the
        // spec quotes: c'b ≈ 8.0e7 N/m for the NASA pair).
        let iso_single = compliance::iso6336_single_stiffness(&p, &g, pair.face_width_m, 1.25 * pair.module_m);
        let iso_mesh = compliance::iso6336_mesh_stiffness(iso_single, pair.contact_ratio);
        let k_grid = std::sync::Arc::new(StiffnessGrid::new(&stiffness, pair, config.statics.positions_per_cycle));
        let model =
            PairModel { config, stiffness, k_grid, iso_single_n_per_m: iso_single, iso_mesh_n_per_m: iso_mesh, stiffness_scale: 1.0 };
        model.check_face_contact()?;
        Ok(model)
    }

    /// Load a config file and build.
    pub fn load(config: &Path, table: Option<&Path>) -> Result<PairModel> {
        PairModel::new(Config::load(config)?, table)
    }

    /// The pair.
    pub fn pair(&self) -> &GearPair {
        &self.config.pair
    }

    /// Single-pair stiffness at s (N/m), times [`PairModel::stiffness_scale`]: the
    /// interpolation of the table, read from the grid of the static model's positions
    /// when s is one of them (the same value, `kgrid`).
    pub fn k(&self, s: f64) -> f64 {
        self.stiffness_scale * self.k_grid.get(s).unwrap_or_else(|| self.stiffness.at(s))
    }

    /// The same model with the single-pair stiffness scaled by `f` (calibration).
    pub fn with_stiffness_scale(&self, f: f64) -> PairModel {
        PairModel { stiffness_scale: f, ..self.clone() }
    }

    /// A classical design with the config's peak torque and shape.
    ///
    /// The lengths follow the rules of [`crate::geometry::relief`]. The amounts of
    /// `medium` and `long` are then tuned to their design load (0.75 and 1.0 × peak)
    /// in the sense of Harris (1958): the amount that minimises the p-p STE at that
    /// load. With constant single-pair stiffness this is exactly the closed form of the
    /// relief module (Δ = W/k for long); with the real k(s), which is lower near the
    /// tips, the closed form leaves the double-contact STE above the single-contact STE
    /// and puts the Harris minimum ≈ 15 % above the design load, so the amount is found
    /// numerically (both gears scaled by one factor). `short` keeps Δ = W_peak/k(s₀):
    /// it is the light-load design whose STE is flat at zero torque.
    pub fn classical(&self, c: Classical) -> ReliefDesign {
        let peak = self.config.relief_peak_torque_nm;
        let d = c.design(self.pair(), &|s| self.k(s), peak, self.config.relief_shape);
        match c {
            Classical::Medium => self.tune_amount(&d, 0.75 * peak),
            Classical::Long => self.tune_amount(&d, peak),
            _ => d,
        }
    }

    /// Scale both amounts of `design` by the factor that minimises p-p STE at `torque_nm`
    /// (argmin golden-section search over 0.3…2.0).
    pub fn tune_amount(&self, design: &ReliefDesign, torque_nm: f64) -> ReliefDesign {
        use argmin::core::{CostFunction, Executor};
        use argmin::solver::goldensectionsearch::GoldenSectionSearch;
        struct Cost<'a>(&'a PairModel, &'a ReliefDesign, f64);
        impl CostFunction for Cost<'_> {
            type Param = f64;
            type Output = f64;
            fn cost(&self, f: &f64) -> std::result::Result<f64, argmin::core::Error> {
                let d = scale_amounts(self.1, *f);
                let k = |s: f64| self.0.k(s);
                Ok(self.0.static_model(&d, &k).solve(self.2).ste_pp_m)
            }
        }
        let run = || -> std::result::Result<f64, argmin::core::Error> {
            let solver = GoldenSectionSearch::new(0.3, 2.0)?.with_tolerance(1e-6)?;
            let res = Executor::new(Cost(self, design, torque_nm), solver).configure(|s| s.param(1.0).max_iters(200)).run()?;
            Ok(res.state().best_param.unwrap_or(1.0))
        };
        scale_amounts(design, run().unwrap_or(1.0))
    }

    /// The designs of a relief choice.
    pub fn designs(&self, choice: &ReliefChoice) -> Result<Vec<ReliefDesign>> {
        match choice {
            ReliefChoice::All => Ok(Classical::ALL.iter().map(|&c| self.classical(c)).collect()),
            ReliefChoice::Classical(c) => Ok(vec![self.classical(*c)]),
            ReliefChoice::File(path) => Ok(vec![load_relief_file(path, self.pair())?]),
        }
    }

    /// The static model of one design.
    pub fn static_model<'a>(&'a self, relief: &'a ReliefDesign, stiffness: &'a (dyn Fn(f64) -> f64 + Sync)) -> StaticModel<'a> {
        let slices = self.config.statics.face_slices;
        StaticModel {
            pair: self.pair(),
            stiffness,
            relief,
            positions: self.config.statics.positions_per_cycle,
            slices,
            solver: if slices > 1 { Solver::ActiveSet } else { Solver::Exact },
            extent: self.config.contact.extent,
            face: Some(&self.config.contact.face),
        }
    }

    /// Per-pair profile for the dynamics of `relief` at `torque_nm` (seed eq. 14).
    pub fn mesh_profile(&self, relief: &ReliefDesign, torque_nm: f64) -> MeshStiffnessProfile {
        self.mesh_profile_observed(relief, torque_nm, &())
    }

    /// As [`PairModel::mesh_profile`]; `progress` advances once per mesh position of the
    /// one static solution behind it ([`static_work`] of 1 solution; the caller starts and
    /// finishes it).
    pub fn mesh_profile_observed(
        &self,
        relief: &ReliefDesign,
        torque_nm: f64,
        progress: &dyn crate::report::Progress,
    ) -> MeshStiffnessProfile {
        let k = |s: f64| self.k(s);
        self.static_model(relief, &k).mesh_profile_observed(torque_nm, &|| progress.advance())
    }
}

/// The load distribution across the face of the pair at the pitch point (single contact
/// for the shipped pairs) at one torque.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FaceLoad {
    /// Pinion torque (N·m).
    #[serde(rename = "torque_Nm")]
    pub torque_nm: f64,
    /// Kinematic position of the pair (m from A): the pitch point.
    pub s_m: f64,
    /// Slice centres (m from mid-face).
    pub y_m: Vec<f64>,
    /// Load per unit face width of each slice (N/m).
    #[serde(rename = "line_load_N_per_m")]
    pub line_load_n_per_m: Vec<f64>,
    /// Load of each slice (N): line load × slice width; they sum to the pair's load.
    #[serde(rename = "slice_load_N")]
    pub slice_load_n: Vec<f64>,
    /// Normal load of the mesh W = T/r_bp (N), shared by every pair in contact at this
    /// position (the pair carries all of it in single contact).
    #[serde(rename = "mesh_load_N")]
    pub mesh_load_n: f64,
    /// Load of all pairs at this position (N): W when solved (force balance).
    #[serde(rename = "position_load_N")]
    pub position_load_n: f64,
    /// Face load factor K_Hβ = max / mean line load (ISO 6336-1 §7).
    pub face_load_factor: f64,
    /// Slices that carry load.
    pub loaded_slices: usize,
    /// The position was solved.
    pub solved: bool,
}

impl PairModel {
    /// The face load distribution of `relief` at `torque_nm`, of the pair at the pitch point.
    pub fn face_load(&self, relief: &ReliefDesign, torque_nm: f64) -> FaceLoad {
        let k = |s: f64| self.k(s);
        let sm = self.static_model(relief, &k);
        let pair = self.pair();
        let (lambda, sp) = (pair.base_pitch_m, pair.s_p());
        // pair #1 sits at s = τ, pair #0 at s = τ + λ
        let (tau, which) = if sp < lambda { (sp, 1) } else { (sp - lambda, 0) };
        let w = torque_nm / pair.pinion.base_radius_m;
        let sol = sm.solve_position(tau, w);
        let ns = sm.slices.max(1);
        let dy = pair.face_width_m / ns as f64;
        let q: Vec<f64> = sol.slice_load_n[which].iter().map(|p| p / dy).collect();
        let mean = q.iter().sum::<f64>() / ns as f64;
        let max = q.iter().copied().fold(0.0, f64::max);
        FaceLoad {
            torque_nm,
            s_m: sp,
            y_m: self.config.contact.face.slice_centres(ns),
            loaded_slices: q.iter().filter(|&&v| v > 1e-9 * mean.abs().max(f64::MIN_POSITIVE)).count(),
            face_load_factor: if mean > 0.0 { max / mean } else { f64::NAN },
            line_load_n_per_m: q,
            slice_load_n: sol.slice_load_n[which].clone(),
            mesh_load_n: w,
            position_load_n: sol.slice_load_n.iter().flatten().sum(),
            solved: sol.solved,
        }
    }

    /// Refuse lead modifications or a misalignment under which the contact vanishes
    /// across the face: at the peak design torque the pair at the pitch point carries load
    /// on at most one of several slices (an edge or point contact the sliced face cannot
    /// resolve). The error names the `[contact]` field with the largest separation across
    /// the face.
    pub fn check_face_contact(&self) -> Result<()> {
        let ns = self.config.statics.face_slices;
        let face = &self.config.contact.face;
        if ns < 2 {
            return Ok(());
        }
        if face.coupled(ns) {
            // the local (Hertz) part of the slice compliance is c_H of the pair's materials;
            // a single-pair stiffness at or above 1/c_H leaves no structural part to couple
            let kmax = self.stiffness.k_N_per_m.iter().map(|&k| self.stiffness_scale * k).fold(0.0, f64::max);
            if face.local_fraction(kmax) >= 1.0 {
                return Err(Error::Config {
                    file: self.config.path.clone(),
                    field: "contact.coupling".to_string(),
                    message: format!(
                        "the single-pair stiffness ({}) reaches {kmax:.4e} N/m, at or above the Hertz line-contact stiffness 1/c_H = {:.4e} N/m of the pair, so no bending part is left to couple across the face; use coupling = \"independent\" or check the stiffness",
                        self.stiffness.source,
                        1.0 / face.local_compliance_m_per_n
                    ),
                });
            }
        }
        let torque = self.config.relief_peak_torque_nm;
        let fl = self.face_load(&ReliefDesign::none(), torque);
        if fl.solved && fl.loaded_slices >= 2 {
            return Ok(());
        }
        let b = face.face_width_m;
        let parts = [
            ("contact.pinion.crowning", face.pinion.crowning_m),
            ("contact.gear.crowning", face.gear.crowning_m),
            ("contact.pinion.end_relief", face.pinion.end_relief_m),
            ("contact.gear.end_relief", face.gear.end_relief_m),
            ("contact.pinion.helix_slope", face.pinion.helix_slope_m.abs()),
            ("contact.gear.helix_slope", face.gear.helix_slope_m.abs()),
            ("contact.misalignment", face.misalignment_rad.abs() * b),
            ("contact.support_misalignment", (face.misalignment_per_load_rad_per_n * fl.mesh_load_n).abs() * b),
        ];
        let (field, amount) = parts.iter().copied().fold(("contact.misalignment", 0.0), |a, p| if p.1 > a.1 { p } else { a });
        Err(Error::Config {
            file: self.config.path.clone(),
            field: field.to_string(),
            message: format!(
                "{:.2} µm across the face leaves contact on {} of {ns} face slices at the peak design torque {torque:.1} N·m (pair at the pitch point): the contact vanishes across the face; reduce it below the elastic approach of the pair (a few µm)",
                amount * 1e6,
                fl.loaded_slices
            ),
        })
    }
}
