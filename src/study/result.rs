//! The result of a study: one [`PointResult`] per grid point, and the outputs it owns
//! (CSV, JSON, figures).

use super::metric::LEGACY_CSV_METRICS;
use super::{Analysis, OperatingGrid, Problem, METRICS};
use crate::dynamics::friction::FrictionModel;
use crate::dynamics::{DynamicSolution, DynamicsError, Formulation, OperatingPoint, SteadyStatus};
use crate::geometry::relief::ReliefDesign;
use crate::metrics::DynamicMetrics;
use crate::units::{rad_s_to_rpm, DisplayUnits};
use serde::{Deserialize, Serialize};

/// One design at one operating point. Dynamic fields are NaN (and `steady` is `None`)
/// for a static study, where the static contact was not solved, or where the dynamic
/// input was refused (`error`).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PointResult {
    /// Design name.
    pub design: String,
    /// Pinion torque T_p (N·m).
    #[serde(rename = "torque_Nm")]
    pub torque_nm: f64,
    /// Pinion speed Ω_p (rad/s).
    pub speed_rad_s: f64,
    /// Pinion speed (rpm), for reading.
    pub speed_rpm: f64,
    /// The loaded static contact was solved at every mesh position.
    pub static_solved: bool,
    /// p-p static transmission error (m).
    pub ste_pp_m: f64,
    /// Outcome of the steady-state search (None: not computed).
    pub steady: Option<SteadyStatus>,
    /// Dynamic metrics (all NaN where not computed).
    pub metrics: DynamicMetrics,
    /// Contact lost somewhere in the period.
    pub contact_lost: bool,
    /// Fraction of the period with contact loss.
    pub contact_loss_fraction: f64,
    /// Periodicity residual of the steady state.
    pub periodic_residual: f64,
    /// Why the dynamic model refused this point's input.
    #[serde(skip)]
    pub error: Option<DynamicsError>,
}

impl PointResult {
    pub(super) fn static_only(design: &str, op: OperatingPoint, static_solved: bool, ste_pp_m: f64) -> PointResult {
        PointResult {
            design: design.to_string(),
            torque_nm: op.torque_nm,
            speed_rad_s: op.speed_rad_s,
            speed_rpm: rad_s_to_rpm(op.speed_rad_s),
            static_solved,
            ste_pp_m,
            steady: None,
            metrics: DynamicMetrics::nan(),
            contact_lost: false,
            contact_loss_fraction: f64::NAN,
            periodic_residual: f64::NAN,
            error: None,
        }
    }

    pub(super) fn set_dynamic(&mut self, sol: &DynamicSolution) {
        self.steady = Some(sol.status.clone());
        self.metrics = sol.metrics.clone();
        self.contact_lost = sol.contact_lost;
        self.contact_loss_fraction = sol.contact_loss_fraction;
        self.periodic_residual = sol.periodic_residual;
    }

    pub(super) fn set_error(&mut self, e: DynamicsError) {
        self.error = Some(e);
    }

    /// A stable periodic steady state was found.
    pub fn converged(&self) -> bool {
        self.steady.as_ref().is_some_and(SteadyStatus::is_converged)
    }

    /// The dynamic metrics where the steady state converged, NaN otherwise.
    pub fn converged_metrics(&self) -> DynamicMetrics {
        if self.converged() {
            self.metrics.clone()
        } else {
            DynamicMetrics::nan()
        }
    }

    /// Status word of the CSV: the steady-state kind (`converged`, `unstable`, …), or
    /// `static` (static study), `static-not-solved`, `invalid-input`.
    pub fn status_word(&self) -> String {
        if self.error.is_some() {
            return "invalid-input".into();
        }
        if !self.static_solved {
            return "static-not-solved".into();
        }
        match &self.steady {
            None => "static".into(),
            Some(s) => serde_json::to_value(s).ok().and_then(|v| v["kind"].as_str().map(String::from)).unwrap_or_default(),
        }
    }
}

/// A study: the grid it ran over and one result per point, design-major, then torque,
/// then speed. Deserialize: a shard file embeds one ([`super::Shard`]).
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Study {
    /// The designs.
    pub designs: Vec<ReliefDesign>,
    /// Pinion torques (N·m).
    #[serde(rename = "torques_Nm")]
    pub torques_nm: Vec<f64>,
    /// Pinion speeds (rad/s).
    pub speeds_rad_s: Vec<f64>,
    /// Friction law of the dynamic model.
    pub friction: FrictionModel,
    /// Normal-load formulation of the dynamic model.
    pub formulation: Formulation,
    /// The dynamic model was run.
    pub dynamic: bool,
    /// Results in grid order.
    pub points: Vec<PointResult>,
    /// Units of the config: the figures follow them (the JSON and CSV stay SI). Absent in
    /// shards written before it existed: SI.
    #[serde(default = "si")]
    pub units: DisplayUnits,
}

fn si() -> DisplayUnits {
    DisplayUnits::Si
}

impl Study {
    pub(super) fn new(problem: &Problem, grid: &OperatingGrid, analysis: Analysis, points: Vec<PointResult>) -> Study {
        Study {
            designs: grid.designs.clone(),
            torques_nm: grid.torques_nm.clone(),
            speeds_rad_s: grid.speeds_rad_s.clone(),
            friction: problem.plant.friction.clone(),
            formulation: problem.plant.settings.formulation,
            dynamic: analysis == Analysis::Dynamic,
            points,
            units: problem.pair().display_units,
        }
    }

    /// The point of (design, torque, speed) indices.
    pub fn point(&self, design: usize, torque: usize, speed: usize) -> &PointResult {
        &self.points[(design * self.torques_nm.len() + torque) * self.speeds_rad_s.len() + speed]
    }

    /// The points of one design at one speed, in torque order.
    pub fn torque_curve(&self, design: usize, speed: usize) -> Vec<&PointResult> {
        (0..self.torques_nm.len()).map(|t| self.point(design, t, speed)).collect()
    }

    /// The points of one design at one torque, in speed order.
    pub fn speed_curve(&self, design: usize, torque: usize) -> Vec<&PointResult> {
        (0..self.speeds_rad_s.len()).map(|s| self.point(design, torque, s)).collect()
    }

    /// `[design][torque]` of `f` of the metrics at speed index `speed`, as computed (also
    /// where the steady state is not stable; [`PointResult::converged`] tells).
    pub fn values(&self, speed: usize, f: impl Fn(&DynamicMetrics) -> f64) -> Vec<Vec<f64>> {
        (0..self.designs.len()).map(|d| self.torque_curve(d, speed).iter().map(|p| f(&p.metrics)).collect()).collect()
    }

    /// Index of a design by name.
    pub fn design_index(&self, name: &str) -> Option<usize> {
        self.designs.iter().position(|d| d.name == name)
    }

    /// The CSV table: one row per point, the columns of the metric table. The first
    /// [`LEGACY_CSV_METRICS`] metrics keep the column positions of the first `sweep.csv`
    /// (before `status`, `contact_lost`, `periodic_residual`); every later metric and
    /// `speed_rad_s` follow them.
    pub fn to_csv(&self) -> String {
        let (old, new) = METRICS.split_at(LEGACY_CSV_METRICS);
        let mut out = String::from("design,torque_Nm,speed_rpm");
        for m in old {
            out.push(',');
            out.push_str(m.key);
        }
        out.push_str(",status,contact_lost,periodic_residual");
        for m in new {
            out.push(',');
            out.push_str(m.key);
        }
        out.push_str(",speed_rad_s\n");
        for p in &self.points {
            out.push_str(&format!("{},{:.9e},{:.9e}", p.design, p.torque_nm, p.speed_rpm));
            for m in old {
                out.push_str(&format!(",{:.9e}", (m.value)(p)));
            }
            out.push_str(&format!(",{},{},{:.3e}", p.status_word(), p.contact_lost, p.periodic_residual));
            for m in new {
                out.push_str(&format!(",{:.9e}", (m.value)(p)));
            }
            out.push_str(&format!(",{:.9e}\n", p.speed_rad_s));
        }
        out
    }

    /// The JSON rows: the keys of the CSV (metric table), one object per point.
    pub fn rows_json(&self) -> serde_json::Value {
        let rows: Vec<serde_json::Value> = self
            .points
            .iter()
            .map(|p| {
                let mut o = serde_json::Map::new();
                o.insert("design".into(), p.design.clone().into());
                o.insert("torque_Nm".into(), p.torque_nm.into());
                o.insert("speed_rad_s".into(), p.speed_rad_s.into());
                o.insert("speed_rpm".into(), p.speed_rpm.into());
                for m in &METRICS {
                    o.insert(m.key.into(), json_number((m.value)(p)));
                }
                o.insert("status".into(), p.status_word().into());
                o.insert("contact_lost".into(), p.contact_lost.into());
                o.insert("periodic_residual".into(), json_number(p.periodic_residual));
                serde_json::Value::Object(o)
            })
            .collect();
        serde_json::Value::Array(rows)
    }
}

/// A finite number, or null (JSON has no NaN).
fn json_number(v: f64) -> serde_json::Value {
    serde_json::Number::from_f64(v).map_or(serde_json::Value::Null, serde_json::Value::Number)
}

impl Study {
    /// The JSON document of the study: friction law, formulation and the rows of
    /// [`Study::rows_json`].
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "friction_model": self.friction.name(),
            "formulation": self.formulation.to_string(),
            "dynamic": self.dynamic,
            "rows": self.rows_json(),
        })
    }

    /// Writes `sweep.csv`, `sweep.json` and the figures into `dir` (a staged folder);
    /// returns the JSON document.
    pub fn write(&self, dir: &std::path::Path) -> crate::error::Result<serde_json::Value> {
        self.write_with_defaults(dir, &[])
    }

    /// As [`Study::write`]; `defaults_used` (the documented defaults the run took, as
    /// `key = value (why)`) is added to sweep.json as `defaults_used` when not empty.
    pub fn write_with_defaults(&self, dir: &std::path::Path, defaults_used: &[String]) -> crate::error::Result<serde_json::Value> {
        let mut json = self.to_json();
        if !defaults_used.is_empty() {
            json["defaults_used"] = serde_json::json!(defaults_used);
        }
        crate::report::write_atomic(&dir.join("sweep.csv"), self.to_csv().as_bytes())?;
        let text = serde_json::to_string_pretty(&json).map_err(|e| crate::error::Error::invalid("study.json", e.to_string()))?;
        crate::report::write_atomic(&dir.join("sweep.json"), text.as_bytes())?;
        self.write_figures(dir)?;
        Ok(json)
    }
}
