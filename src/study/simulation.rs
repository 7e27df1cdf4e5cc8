//! One operating point of one design (`gearopt simulate`): the solution and the outputs
//! it owns (JSON summary, text summary, time-series CSV and Figs. 9–10).

use super::{Metric, PointResult, Problem, METRICS};
use crate::dynamics::friction::FrictionModel;
use crate::dynamics::{DynamicSolution, Formulation, OperatingPoint};
use crate::error::{Error, Result};
use crate::geometry::relief::ReliefDesign;
use crate::units::{rad_s_to_rpm, DisplayUnits};
use serde_json::json;
use std::path::{Path, PathBuf};

/// A simulated operating point.
#[derive(Debug, Clone)]
pub struct Simulation {
    /// The design.
    pub design: ReliefDesign,
    /// Friction law used.
    pub friction: FrictionModel,
    /// Normal-load formulation used.
    pub formulation: Formulation,
    /// Pinion teeth (for the instrumented-tooth columns).
    pub pinion_teeth: u32,
    /// The periodic steady state.
    pub solution: DynamicSolution,
    /// Units of the config (text and figures follow them; JSON and CSV stay SI).
    pub units: DisplayUnits,
}

impl Simulation {
    /// Simulates `design` at `op` on `problem` (an input the model refuses is an error).
    pub fn run(problem: &Problem, design: &ReliefDesign, op: &OperatingPoint) -> Result<Simulation> {
        Simulation::run_observed(problem, design, op, &())
    }

    /// As [`Simulation::run`], reporting the static solution's progress
    /// ([`Problem::simulate_observed`]).
    pub fn run_observed(
        problem: &Problem,
        design: &ReliefDesign,
        op: &OperatingPoint,
        progress: &dyn super::Progress,
    ) -> Result<Simulation> {
        problem.check_operating(op.torque_nm, op.speed_rad_s)?;
        let solution = problem.simulate_observed(design, op, progress)?;
        Ok(Simulation {
            design: design.clone(),
            friction: problem.plant.friction.clone(),
            formulation: problem.plant.settings.formulation,
            pinion_teeth: problem.pair().pinion.teeth,
            solution,
            units: problem.pair().display_units,
        })
    }

    /// The JSON summary (keys of the README's naming rule; `files` are listed as given).
    /// The mesh-order amplitudes of the metric table are added as flat keys
    /// (`bearing_oloa_h1_N`, …).
    pub fn to_json(&self, files: &[PathBuf]) -> serde_json::Value {
        let (sol, me) = (&self.solution, &self.solution.metrics);
        let mut v = json!({
            "design": self.design, "friction_model": self.friction.name(), "formulation": self.formulation.to_string(),
            "torque_Nm": sol.operating.torque_nm, "speed_rad_s": sol.operating.speed_rad_s,
            "speed_rpm": rad_s_to_rpm(sol.operating.speed_rad_s),
            "status": sol.status, "mesh_period_s": sol.mesh_period_s,
            "dte_pp_m": me.dte.pp, "dte_mean_m": me.dte.mean, "ste_pp_m": me.ste.pp,
            "normal_load_pp_N": me.normal_load_total.pp, "friction_force_pp_N": me.friction_force_total.pp,
            "bearing_loa_pp_N": me.bearing_pinion_loa.pp, "bearing_oloa_pp_N": me.bearing_pinion_oloa.pp,
            "bearing_loa_mean_N": me.bearing_pinion_loa.mean, "bearing_gear_loa_pp_N": me.bearing_gear_loa.pp,
            "bearing_gear_oloa_pp_N": me.bearing_gear_oloa.pp,
            "friction_power_W": me.friction_power_w, "mesh_efficiency": me.mesh_efficiency,
            "periodic_residual": sol.periodic_residual, "contact_lost": sol.contact_lost,
            "contact_loss_fraction": sol.contact_loss_fraction, "metrics": me, "files": files,
        });
        let mut point = PointResult::static_only(&self.design.name, sol.operating, true, f64::NAN);
        point.set_dynamic(sol);
        for row in METRICS.iter().filter(|r| matches!(r.metric, Metric::Harmonic(..))) {
            v[row.key] = serde_json::Number::from_f64((row.value)(&point)).map_or(serde_json::Value::Null, serde_json::Value::Number);
        }
        v
    }

    /// The text summary (units on every number, in the config's units: SI, or US customary
    /// with SI after each value).
    pub fn text(&self) -> String {
        let (sol, me, u) = (&self.solution, &self.solution.metrics, self.units);
        let op = sol.operating;
        let mut s = format!(
            "{} relief, {}, {:.0} rpm, friction {} ({}): {}\n",
            self.design.name,
            u.torque_text(op.torque_nm, 1),
            rad_s_to_rpm(op.speed_rad_s),
            self.friction.name(),
            self.formulation,
            super::status_text(&sol.status)
        );
        s += &format!(
            "  p-p DTE {}, p-p STE {} | p-p ΣN {} | p-p ΣF {}\n",
            u.small_text(me.dte.pp, 3),
            u.small_text(me.ste.pp, 3),
            u.force_text(me.normal_load_total.pp, 1),
            u.force_text(me.friction_force_total.pp, 2)
        );
        s += &format!(
            "  pinion bearing: p-p LOA {}, mean LOA {}, p-p OLOA {} | friction power {:.2} W, efficiency {:.5}\n",
            u.force_text(me.bearing_pinion_loa.pp, 1),
            u.force_text(me.bearing_pinion_loa.mean, 1),
            u.force_text(me.bearing_pinion_oloa.pp, 2),
            me.friction_power_w,
            me.mesh_efficiency
        );
        if sol.contact_lost {
            s += &format!("  contact lost over {:.1} % of the mesh period\n", 100.0 * sol.contact_loss_fraction);
        }
        s
    }

    /// Writes `timeseries.csv` (measurement-format columns) and Figs. 9–10 (SI) into `dir`.
    pub fn write(&self, dir: &Path) -> Result<Vec<PathBuf>> {
        self.write_with(dir, &())
    }

    /// As [`Simulation::write`], reporting the progress of the CSV rows to `progress`.
    pub fn write_with(&self, dir: &Path, progress: &dyn super::Progress) -> Result<Vec<PathBuf>> {
        std::fs::create_dir_all(dir).map_err(|e| Error::Io { path: dir.to_path_buf(), source: e })?;
        let csv = crate::measure::timeseries::solution_csv_with(&self.solution, self.pinion_teeth, progress);
        let path = dir.join("timeseries.csv");
        crate::report::write_atomic(&path, csv.as_bytes())?;
        let op = self.solution.operating;
        let context =
            format!("{}, {:.0} rpm, {}", self.units.torque_text(op.torque_nm, 1), rad_s_to_rpm(op.speed_rad_s), self.friction.name());
        let runs = [(self.design.name.as_str(), &self.solution)];
        let mut files = vec![path];
        files.extend(super::figures::write_simulation_figures(dir, &runs, self.units, &context)?);
        Ok(files)
    }
}
