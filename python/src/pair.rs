//! `Pair`: one gear-pair config loaded once (the library's `PairModel`), and what the CLI
//! computes on it: geometry, static contact, one simulated point, a study over a grid.

use crate::{arg_err, py_err};
use gearopt::config::Config;
use gearopt::dynamics::{DynamicSettings, OperatingPoint};
use gearopt::geometry::relief::ReliefDesign;
use gearopt::model::{self, FrictionChoice, PairModel, Problem, ReliefChoice};
use gearopt::study::{self, Analysis, OperatingGrid, Simulation};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The dynamic options of `simulate`/`sweep`, as the CLI's `DynamicArgs` (src/args.rs):
/// friction law and μ, φ (1/m), formulation, exact samples per mesh period, output cycles.
#[derive(Clone, Debug)]
pub(crate) struct DynOpts {
    pub friction: Option<String>,
    pub mu: Option<f64>,
    pub phi_per_m: Option<f64>,
    pub formulation: String,
    pub steps_per_cycle: Option<usize>,
    pub cycles: usize,
}

impl DynOpts {
    /// The problem of `model` with these options (the CLI's `DynamicArgs::problem`).
    pub fn problem(&self, model: PairModel) -> PyResult<Problem> {
        let kind = self.friction.as_deref().map(str::parse).transpose().map_err(|e| arg_err("friction", e))?;
        let formulation = self.formulation.parse().map_err(|e| arg_err("formulation", e))?;
        if self.cycles == 0 {
            return Err(arg_err("cycles", "must be ≥ 1, got 0"));
        }
        let choice = FrictionChoice { kind, mu: self.mu, phi_per_m: self.phi_per_m };
        let d = DynamicSettings::default();
        let settings = DynamicSettings {
            steps_per_cycle: self.steps_per_cycle.unwrap_or(d.steps_per_cycle),
            samples_per_mode_period: if self.steps_per_cycle.is_some() { 0 } else { d.samples_per_mode_period },
            output_cycles: self.cycles,
            formulation,
            ..d
        };
        Problem::with_choice(model, &choice, settings).map_err(py_err)
    }

    /// The documented defaults the run takes (`defaults_used` of `simulate --json`).
    pub fn defaults_used(&self, model: &PairModel) -> PyResult<Vec<String>> {
        let kind = self.friction.as_deref().map(str::parse).transpose().map_err(|e| arg_err("friction", e))?;
        Ok(model.friction_defaults_used(&FrictionChoice { kind, mu: self.mu, phi_per_m: self.phi_per_m }))
    }
}

/// A gear pair loaded from a config (file or TOML text), with its stiffness source.
#[pyclass(name = "NativePair", module = "gearopt._native", frozen)]
pub struct NativePair {
    pub(crate) model: PairModel,
}

pub(crate) fn designs_from_json(text: &str) -> PyResult<Vec<ReliefDesign>> {
    serde_json::from_str(text).map_err(|e| arg_err("designs", e))
}

pub(crate) fn to_json(v: &impl serde::Serialize) -> PyResult<String> {
    serde_json::to_string(v).map_err(|e| arg_err("result", e))
}

impl NativePair {
    /// Refuse a torque or speed outside the pair's physical range, naming the argument.
    fn check(&self, torques: &[f64], speeds: &[f64], names: (&str, &str)) -> PyResult<()> {
        let pair = self.model.pair();
        torques.iter().try_for_each(|&t| pair.check_torque(t).map_err(|m| arg_err(names.0, m)))?;
        speeds.iter().try_for_each(|&w| pair.check_speed(w).map_err(|m| arg_err(names.1, m)))
    }

    /// Runs the grid designs × torques × speeds (`study::run`, dynamic) and returns the
    /// CSV header of `sweep.csv` and the JSON rows of `sweep.json`.
    pub(crate) fn run_study(&self, py: Python<'_>, grid: OperatingGrid, opts: &DynOpts) -> PyResult<(String, String)> {
        self.check(&grid.torques_nm, &grid.speeds_rad_s, ("torques", "speeds"))?;
        let problem = opts.problem(self.model.clone())?;
        let s = py.allow_threads(|| study::run(&problem, &grid, Analysis::Dynamic, &())).map_err(py_err)?;
        s.check().map_err(py_err)?;
        let csv = s.to_csv();
        let header = csv.lines().next().unwrap_or_default().to_string();
        Ok((header, to_json(&s.rows_json())?))
    }
}

#[pymethods]
impl NativePair {
    /// Load a config file (`stiffness_table`: a CSV `s_m,k_N_per_m` replacing the
    /// compliance model, as `--stiffness-table`).
    #[staticmethod]
    #[pyo3(signature = (path, stiffness_table=None))]
    fn from_config(py: Python<'_>, path: PathBuf, stiffness_table: Option<PathBuf>) -> PyResult<NativePair> {
        let model = py.allow_threads(|| PairModel::load(&path, stiffness_table.as_deref())).map_err(py_err)?;
        Ok(NativePair { model })
    }

    /// Parse config text; `path` names it in errors and resolves its relative paths.
    #[staticmethod]
    #[pyo3(signature = (text, path, stiffness_table=None))]
    fn from_toml(py: Python<'_>, text: &str, path: PathBuf, stiffness_table: Option<PathBuf>) -> PyResult<NativePair> {
        let model = py
            .allow_threads(|| Config::from_str(text, &path).and_then(|c| PairModel::new(c, stiffness_table.as_deref())))
            .map_err(py_err)?;
        Ok(NativePair { model })
    }

    /// The config's name.
    #[getter]
    fn name(&self) -> String {
        self.model.config.name.clone()
    }

    /// The config's operating point: (torque N·m, speed rad/s, torque range N·m); each
    /// `None` where the config's `[operating]` does not give it (no built-in default).
    fn operating(&self) -> (Option<f64>, Option<f64>, Option<Vec<f64>>) {
        let o = &self.model.config.operating;
        (o.torque_nm, o.speed_rad_s, o.torque_range_nm.clone())
    }

    /// `gearopt geometry --json` (speed in rad/s, optional).
    #[pyo3(signature = (speed_rad_s=None))]
    fn geometry_json(&self, speed_rad_s: Option<f64>) -> PyResult<String> {
        self.check(&[], speed_rad_s.as_slice(), ("torque", "speed"))?;
        to_json(&self.model.geometry_json(speed_rad_s))
    }

    /// The designs of a relief choice (`none|short|medium|long|all` or a relief file) as JSON.
    fn designs_json(&self, py: Python<'_>, relief: &str) -> PyResult<String> {
        let choice: ReliefChoice = relief.parse().map_err(py_err)?;
        let designs = py.allow_threads(|| self.model.designs(&choice)).map_err(py_err)?;
        to_json(&designs)
    }

    /// `gearopt static --json`'s `designs`: p-p STE of each design over `torques_nm`.
    fn static_json(&self, py: Python<'_>, designs: &str, torques_nm: Vec<f64>, reference_nm: f64) -> PyResult<String> {
        let designs = designs_from_json(designs)?;
        if let Some(t) = torques_nm.iter().find(|t| !(t.is_finite() && **t >= 0.0)) {
            return Err(arg_err("torques", format!("torques must be finite and ≥ 0 N·m, got {t}")));
        }
        self.check(&torques_nm, &[], ("torques", "speed"))?;
        designs.iter().try_for_each(|d| d.validate(self.model.pair()).map_err(py_err))?;
        let results = py
            .allow_threads(|| designs.iter().map(|d| model::static_design(&self.model, d, &torques_nm, reference_nm)).collect::<Vec<_>>());
        to_json(&results)
    }

    /// `gearopt simulate --json` of one design (JSON) at (N·m, rad/s), and its time series.
    #[pyo3(signature = (design, torque_nm, speed_rad_s, friction=None, mu=None, phi_per_m=None, formulation="linear".to_string(), steps_per_cycle=None, cycles=2))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        design: &str,
        torque_nm: f64,
        speed_rad_s: f64,
        friction: Option<String>,
        mu: Option<f64>,
        phi_per_m: Option<f64>,
        formulation: String,
        steps_per_cycle: Option<usize>,
        cycles: usize,
    ) -> PyResult<(String, Bound<'py, PyDict>)> {
        if !(torque_nm.is_finite() && torque_nm > 0.0) {
            return Err(arg_err("torque", format!("must be > 0, got {torque_nm}")));
        }
        self.check(&[torque_nm], &[speed_rad_s], ("torque", "speed"))?;
        let design: ReliefDesign = serde_json::from_str(design).map_err(|e| arg_err("relief", e))?;
        let opts = DynOpts { friction, mu, phi_per_m, formulation, steps_per_cycle, cycles };
        let problem = opts.problem(self.model.clone())?;
        let op = OperatingPoint { torque_nm, speed_rad_s };
        let sim = py.allow_threads(|| Simulation::run(&problem, &design, &op)).map_err(py_err)?;
        let series = crate::study::series(py, &sim)?;
        let mut v = sim.to_json(&[]);
        v["defaults_used"] = serde_json::json!(opts.defaults_used(&self.model)?);
        // as `simulate --json`: the quantities the config leaves out, derived for this pair
        v["assumed"] = serde_json::json!(self.model.config.assumed());
        Ok((to_json(&v)?, series))
    }

    /// A dynamic study of `designs` (JSON) × torques (N·m) × speeds (rad/s):
    /// (CSV header, JSON rows) in grid order.
    #[pyo3(signature = (designs, torques_nm, speeds_rad_s, friction=None, mu=None, phi_per_m=None, formulation="linear".to_string(), steps_per_cycle=None, cycles=2))]
    #[allow(clippy::too_many_arguments)]
    fn study(
        &self,
        py: Python<'_>,
        designs: &str,
        torques_nm: Vec<f64>,
        speeds_rad_s: Vec<f64>,
        friction: Option<String>,
        mu: Option<f64>,
        phi_per_m: Option<f64>,
        formulation: String,
        steps_per_cycle: Option<usize>,
        cycles: usize,
    ) -> PyResult<(String, String)> {
        let grid = OperatingGrid::new(designs_from_json(designs)?, torques_nm, speeds_rad_s).map_err(py_err)?;
        let opts = DynOpts { friction, mu, phi_per_m, formulation, steps_per_cycle, cycles };
        self.run_study(py, grid, &opts)
    }

    /// The points `start..stop` (grid order) of the study of [`NativePair::study`]: the
    /// chunk of a distributed study (`gearopt.dask`).
    #[pyo3(signature = (designs, torques_nm, speeds_rad_s, start, stop, friction=None, mu=None, phi_per_m=None, formulation="linear".to_string(), steps_per_cycle=None, cycles=2))]
    #[allow(clippy::too_many_arguments)]
    fn study_chunk(
        &self,
        py: Python<'_>,
        designs: &str,
        torques_nm: Vec<f64>,
        speeds_rad_s: Vec<f64>,
        start: usize,
        stop: usize,
        friction: Option<String>,
        mu: Option<f64>,
        phi_per_m: Option<f64>,
        formulation: String,
        steps_per_cycle: Option<usize>,
        cycles: usize,
    ) -> PyResult<(String, String)> {
        // the whole grid is validated as the whole study validates it
        let grid = OperatingGrid::new(designs_from_json(designs)?, torques_nm, speeds_rad_s).map_err(py_err)?;
        let opts = DynOpts { friction, mu, phi_per_m, formulation, steps_per_cycle, cycles };
        crate::study::study_chunk(self, py, grid, (start, stop), &opts)
    }
}
