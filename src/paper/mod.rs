//! Reproduction of the seed paper (He, Gunda & Singh, ASME DETC 2007) on the NASA pair:
//! every study of the paper, figures named after the seed's, a claims table computed
//! from the numbers, the investigation of the claims that do not hold (mesh resonance
//! vs speed, bearing modes), and a sensitivity study over the assumptions the seed does
//! not give.
//!
//! Entry points: [`run_paper`] (`gearopt paper`), [`run_paper_with`] (custom
//! [`PaperSettings`], e.g. [`PaperSettings::quick`] for tests) and [`run_paper_compare`]
//! (several configs, their claims side by side: `gearopt paper --compare`). Everything is written
//! into a [`StagedDir`], so the report folder appears complete or not at all.
//!
//! Output folder: `fig02-…` to `fig16-…`, `speed-sweep`, `fig11-optimum-vs-speed`,
//! `sens-*` figures (SVG + PNG), `report.md`, `index.html` (self-contained) and
//! `summary.json` (the [`PaperSummary`]).

pub mod claims;
pub mod compare;
/// The modal analysis lives with the dynamics; re-exported where the paper used it.
pub use crate::dynamics::modal;
mod page;
mod paperfigs;
pub mod studies;

use crate::dynamics::friction::{FrictionKind, FrictionModel, Lubricant};
use crate::dynamics::Rig;
use crate::dynamics::{DynamicSettings, DynamicsError};
use crate::geometry::relief::{Classical, ReliefDesign};
use crate::geometry::GearPair;
use crate::model::PairModel;
use crate::report::{ReportError, StagedDir};
use crate::study::{Problem, Progress, Study};
use crate::units::us::{M_PER_IN, NM_PER_LBIN};
use crate::units::{rad_s_to_rpm, rpm_to_rad_s};
use claims::Claim;
use modal::{Mode, Resonance};
use serde::Serialize;
use std::path::{Path, PathBuf};

/// Errors of `gearopt paper`.
#[derive(Debug, thiserror::Error)]
pub enum PaperError {
    /// Config or model input.
    #[error(transparent)]
    Model(#[from] crate::error::Error),
    /// Dynamic-model input.
    #[error(transparent)]
    Dynamics(#[from] DynamicsError),
    /// Friction-model input.
    #[error(transparent)]
    Friction(#[from] crate::dynamics::friction::FrictionError),
    /// Writing the report.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// Serialising the summary.
    #[error("summary.json: {0}")]
    Json(#[from] serde_json::Error),
    /// Writing the claims comparison table.
    #[error("claims-comparison.csv: {0}")]
    Csv(#[from] csv::Error),
    /// Bad settings.
    #[error("paper settings: `{field}`: {message}")]
    Settings {
        /// The setting.
        field: String,
        /// What is wrong.
        message: String,
    },
}

/// Values of the assumptions varied in the sensitivity study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivitySpec {
    /// Scale on masses and polar inertias of both gears (1 = solid steel disks).
    pub inertia_scales: Vec<f64>,
    /// Scale on the translational masses only (shafts, hubs, bearing races move with the gear).
    pub mass_scales: Vec<f64>,
    /// Bore radius of both gears (in); classical designs re-derived from the new stiffness.
    pub bore_radii_in: Vec<f64>,
    /// Mesh damping ratio ζ_m.
    pub mesh_damping_ratios: Vec<f64>,
    /// Coulomb μ_avg.
    pub mus: Vec<f64>,
}

/// What `gearopt paper` computes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperSettings {
    /// Torques of the dynamic sweeps (lb-in); the full run's grid is 100–1000 step 25.
    pub torques_lbin: Vec<f64>,
    /// Torques of the Harris (static) sweeps (lb-in).
    pub static_torques_lbin: Vec<f64>,
    /// Speeds of the speed sweep and of the optimum-vs-speed map (rpm).
    pub speeds_rpm: Vec<f64>,
    /// Samples (and minimum RK4 steps) per mesh period.
    pub steps_per_cycle: usize,
    /// Sensitivity study.
    pub sensitivity: SensitivitySpec,
    /// Single-pair stiffness table replacing the compliance model (`--stiffness-table`);
    /// with a table the bore-radius variants keep the table's stiffness.
    pub stiffness_table: Option<std::path::PathBuf>,
}

fn grid(a: f64, b: f64, step: f64) -> Vec<f64> {
    let n = ((b - a) / step).round() as usize;
    (0..=n).map(|i| a + step * i as f64).collect()
}

/// The steps of one config's report besides the sensitivity variants: the seven studies of
/// `compute`, the figures and the page (each one `Progress::advance`).
const STUDY_STEPS: u64 = 9;

impl PaperSettings {
    /// Steps of one config's report, as a progress observer counts them: the seven studies
    /// of `compute` (statics, single runs, torque sweep, pitch loads, speed sweep, map,
    /// modes), one per sensitivity variant, the figures and the page.
    pub fn steps(&self) -> u64 {
        let sp = &self.sensitivity;
        let variants =
            sp.inertia_scales.len() + sp.mass_scales.len() + sp.bore_radii_in.len() + sp.mesh_damping_ratios.len() + sp.mus.len();
        STUDY_STEPS + variants as u64
    }

    /// The full paper: 37 torques 100–1000 lb-in step 25 (the load optima of Figs. 9 and 11
    /// differ from the static ones by as little as 25 lb-in, which a 50 lb-in grid cannot
    /// resolve), statics 0–1000 step 25, speeds 500–15000 rpm step 250.
    pub fn full() -> Self {
        PaperSettings {
            torques_lbin: grid(100.0, 1000.0, 25.0),
            static_torques_lbin: grid(0.0, 1000.0, 25.0),
            speeds_rpm: grid(500.0, 15000.0, 250.0),
            steps_per_cycle: 256,
            sensitivity: SensitivitySpec {
                inertia_scales: vec![0.5, 1.0, 2.0, 5.0, 10.0],
                mass_scales: vec![1.0, 3.0, 10.0, 30.0, 100.0],
                bore_radii_in: vec![0.5, 0.75, 1.0, 1.25],
                mesh_damping_ratios: vec![0.02, 0.05, 0.07, 0.10, 0.15],
                mus: vec![0.02, 0.04, 0.06, 0.08],
            },
            stiffness_table: None,
        }
    }

    /// A reduced run for tests: 10 torques, statics step 50, 12 speeds, two values per
    /// assumption, 128 samples per period.
    pub fn quick() -> Self {
        PaperSettings {
            torques_lbin: grid(100.0, 1000.0, 100.0),
            static_torques_lbin: grid(0.0, 1000.0, 50.0),
            speeds_rpm: grid(1000.0, 12000.0, 1000.0),
            steps_per_cycle: 128,
            sensitivity: SensitivitySpec {
                inertia_scales: vec![1.0, 5.0],
                mass_scales: vec![1.0, 30.0],
                bore_radii_in: vec![0.75, 1.0],
                mesh_damping_ratios: vec![0.07, 0.15],
                mus: vec![0.04, 0.08],
            },
            stiffness_table: None,
        }
    }

    fn validate(&self) -> Result<(), PaperError> {
        let bad = |field: &str, message: &str| Err(PaperError::Settings { field: field.into(), message: message.into() });
        let pos = |v: &[f64]| !v.is_empty() && v.iter().all(|x| x.is_finite() && *x > 0.0);
        if !pos(&self.torques_lbin) || self.torques_lbin.len() < 3 {
            return bad("torques_lbin", "need ≥ 3 torques, all finite and > 0");
        }
        if self.static_torques_lbin.len() < 3 || self.static_torques_lbin.iter().any(|x| !x.is_finite() || *x < 0.0) {
            return bad("static_torques_lbin", "need ≥ 3 torques, all finite and ≥ 0");
        }
        if !pos(&self.speeds_rpm) || self.speeds_rpm.len() < 2 {
            return bad("speeds_rpm", "need ≥ 2 speeds, all finite and > 0");
        }
        let s = &self.sensitivity;
        for (name, v) in
            [("inertia_scales", &s.inertia_scales), ("mass_scales", &s.mass_scales), ("bore_radii_in", &s.bore_radii_in), ("mus", &s.mus)]
        {
            if v.iter().any(|x| !x.is_finite() || *x <= 0.0) {
                return bad(&format!("sensitivity.{name}"), "values must be finite and > 0");
            }
        }
        if s.mesh_damping_ratios.iter().any(|x| !x.is_finite() || *x < 0.0 || *x >= 1.0) {
            return bad("sensitivity.mesh_damping_ratios", "values must be within [0, 1)");
        }
        Ok(())
    }
}

impl Default for PaperSettings {
    fn default() -> Self {
        PaperSettings::full()
    }
}

/// One claim's outcome in one sensitivity variant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariantClaim {
    /// Claim id.
    pub id: String,
    /// Holds in this variant.
    pub holds: bool,
    /// The number gearopt gets in this variant.
    pub value: String,
}

/// One sensitivity variant: one assumption changed, everything else as the config.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SensitivityVariant {
    /// Assumption (`inertia-scale`, `mass-scale`, `bore-radius`, `mesh-damping`, `mu`).
    pub assumption: String,
    /// Value.
    pub value: f64,
    /// Label, e.g. `mass ×30`.
    pub label: String,
    /// Frequency of the mesh mode (the mode of most mesh strain energy) with this variant (Hz).
    pub mesh_mode_hz: f64,
    /// Frequency of the pinion OLOA bearing mode (Hz).
    pub oloa_mode_hz: f64,
    /// Dynamic claims (Figs. 11–16) in this variant.
    pub claims: Vec<VariantClaim>,
}

/// Result of `gearopt paper`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperSummary {
    /// Pair name.
    pub pair: String,
    /// Pinion speed of the torque sweeps (rpm).
    pub speed_rpm: f64,
    /// Friction model of the dynamic studies, with its μ_avg.
    pub friction: String,
    /// Settings used.
    pub settings: PaperSettings,
    /// Mean mesh stiffness of the involute at 400 lb-in (N/m).
    pub mean_mesh_stiffness_n_per_m: f64,
    /// Natural modes of the mean-stiffness system.
    pub modes: Vec<Mode>,
    /// Mesh-harmonic resonances (n = 1…3) within the speed sweep.
    pub resonances: Vec<Resonance>,
    /// The paper's findings and what gearopt gets.
    pub claims: Vec<Claim>,
    /// Sensitivity study.
    pub sensitivity: Vec<SensitivityVariant>,
    /// Files written, relative to the report folder, in report order.
    pub figures: Vec<String>,
    /// Stated assumptions and limitations.
    pub notes: Vec<String>,
    /// Physical quantities the config leaves out and gearopt derived from the pair's own
    /// geometry ([`crate::config::Config::assumed`]).
    pub assumed: Vec<String>,
}

impl PaperSummary {
    /// The text the CLI prints: how many claims hold, one line per claim.
    pub fn text(&self, out: &Path) -> String {
        let holds = self.claims.iter().filter(|c| c.holds).count();
        let mut s = format!("{} of {} claims of the seed hold; report in {}\n", holds, self.claims.len(), out.join("index.html").display());
        for c in &self.claims {
            s += &format!("  [{}] {:<36} {}\n", if c.holds { "holds" } else { "fails" }, c.id, c.value);
        }
        s
    }
}

/// `gearopt paper [--out DIR] [--force]`: the whole paper with [`PaperSettings::full`].
pub fn run_paper(config: &Path, out: &Path, force: bool) -> Result<PaperSummary, PaperError> {
    run_paper_with(config, out, force, &PaperSettings::full())
}

/// Display name of a design.
pub(crate) fn label(name: &str) -> String {
    match name {
        "none" => "perfect involute".into(),
        "short" | "medium" | "long" => format!("{name} relief"),
        other => other.to_string(),
    }
}

/// Everything the studies computed, for the page and the figures.
pub(crate) struct Results {
    pub model: PairModel,
    pub designs: Vec<ReliefDesign>,
    pub speed_rpm: f64,
    pub mu: f64,
    pub friction_name: String,
    pub statics: Vec<crate::model::StaticDesignResult>,
    pub friction_runs: Vec<(String, crate::dynamics::DynamicSolution)>,
    pub rebbechi: Vec<(f64, crate::dynamics::DynamicSolution)>,
    pub at400: Vec<(String, crate::dynamics::DynamicSolution)>,
    pub sweep: Study,
    /// `[design][torque]` simulated N_P at the pitch-point crossing of the sweep (N).
    pub pitch_loads: Vec<Vec<f64>>,
    pub speed: Study,
    pub speeds_rpm: Vec<f64>,
    pub map: Vec<Vec<Vec<f64>>>,
    pub map_designs: Vec<String>,
    pub k_mean: f64,
    pub modes: Vec<Mode>,
    pub resonances: Vec<Resonance>,
    pub variants: Vec<(SensitivityVariant, Study)>,
}

fn scaled_pair(pair: &GearPair, m: f64, j: f64) -> GearPair {
    let mut p = pair.clone();
    for g in [&mut p.pinion, &mut p.gear] {
        g.mass_kg *= m;
        g.inertia_kg_m2 *= j;
    }
    p
}

fn modes_of(model: &PairModel, pair: &GearPair, rig: &Rig, design: &ReliefDesign, torque_nm: f64) -> (f64, Vec<Mode>) {
    let prof = model.mesh_profile(design, torque_nm);
    let k = modal::mean_mesh_stiffness(&prof, pair.base_pitch_m);
    (k, modal::natural_modes(pair, rig, k))
}

/// A mode by role or name: [`MESH_MODE`] is the mode of most mesh strain energy
/// ([`modal::mesh_mode`]), [`LOA_SUPPORT_MODE`] the lowest line-of-action mode that is not
/// the mesh mode; any other `which` is a mode name (`OLOA-pinion`).
pub(crate) fn find_mode<'a>(modes: &'a [Mode], which: &str) -> Option<&'a Mode> {
    let mesh = modal::mesh_mode(modes);
    match which {
        MESH_MODE => mesh,
        LOA_SUPPORT_MODE => modes
            .iter()
            .filter(|m| m.name.starts_with("LOA-") && mesh.is_none_or(|x| x.name != m.name))
            .min_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz)),
        name => modes.iter().find(|m| m.name == name),
    }
}

/// The role of [`find_mode`] for the mesh mode.
pub(crate) const MESH_MODE: &str = "mesh";
/// The role of [`find_mode`] for the lowest LOA support mode.
pub(crate) const LOA_SUPPORT_MODE: &str = "loa-support";

fn mode_hz(modes: &[Mode], which: &str) -> f64 {
    find_mode(modes, which).map_or(f64::NAN, |m| m.frequency_hz)
}

/// The friction law `kind` with the config's μ, φ and lubricant (NASA oil if none).
fn friction_of(model: &PairModel, kind: FrictionKind, mu: f64) -> Result<FrictionModel, PaperError> {
    let lubricant = model.config.lubricant.unwrap_or_else(Lubricant::nasa_default);
    Ok(FrictionModel::from_kind(kind, mu, model.config.phi_per_m(), Some(lubricant))?)
}

/// The single-run studies: friction models (Figs. 2, 3), Rebbechi's tooth loads (Fig. 4),
/// the four designs at 400 lb-in (Figs. 9, 10).
type Runs = Vec<(String, crate::dynamics::DynamicSolution)>;
/// Rebbechi's runs: (speed in rpm, solution).
type SpeedRuns = Vec<(f64, crate::dynamics::DynamicSolution)>;
fn single_runs(problem: &Problem, designs: &[ReliefDesign]) -> Result<(Runs, SpeedRuns, Runs), PaperError> {
    let model = &problem.model;
    let speed_rad_s = model.config.speed_rad_s()?;
    let lbin = |v: f64| v * NM_PER_LBIN;
    let mu = model.config.friction()?.mu;
    // Friction models (Figs. 2, 3): perfect involute, 500 lb-in, the paper's speed.
    let mut friction_runs = Vec::new();
    for kind in [FrictionKind::Coulomb, FrictionKind::BenedictKelley, FrictionKind::XuKahraman, FrictionKind::Smooth] {
        let pr = problem.with_friction(friction_of(model, kind, mu)?);
        friction_runs.push((kind.name().to_string(), studies::simulate(&pr, &designs[0], lbin(500.0), speed_rad_s)?));
    }
    // Fig. 4: model III at 700 lb-in, 800 and 4000 rpm, three output cycles (teeth A, B).
    let s3 = DynamicSettings { output_cycles: 3, ..*problem.settings() };
    let pr = problem.with_settings(s3).with_friction(friction_of(model, FrictionKind::XuKahraman, mu)?);
    let mut rebbechi = Vec::new();
    for v in [800.0, 4000.0] {
        rebbechi.push((v, studies::simulate(&pr, &designs[0], lbin(700.0), rpm_to_rad_s(v))?));
    }
    // Figs. 9, 10.
    let mut at400 = Vec::new();
    for d in designs {
        at400.push((d.name.clone(), studies::simulate(problem, d, lbin(400.0), speed_rad_s)?));
    }
    Ok((friction_runs, rebbechi, at400))
}

/// Runs every study (no output); `progress` advances once per study and variant.
fn compute(config: &Path, s: &PaperSettings, progress: &dyn Progress) -> Result<Results, PaperError> {
    s.validate()?;
    let model = PairModel::load(config, s.stiffness_table.as_deref())?;
    let designs: Vec<ReliefDesign> = Classical::ALL.iter().map(|&c| model.classical(c)).collect();
    let pair = model.pair().clone();
    let rig = model.config.rig.clone();
    // the seed's operating speed and friction, from the config (no built-in values)
    let speed_rad_s = model.config.speed_rad_s()?;
    let speed_rpm = rad_s_to_rpm(speed_rad_s);
    let fd = model.config.friction()?.clone();
    let friction = friction_of(&model, fd.model, fd.mu)?;
    let settings = DynamicSettings { steps_per_cycle: s.steps_per_cycle, ..DynamicSettings::default() };
    let problem = Problem::new(model.clone(), friction.clone(), settings);
    let lbin = |v: f64| v * NM_PER_LBIN;
    let torques: Vec<f64> = s.torques_lbin.iter().map(|&t| lbin(t)).collect();
    let static_torques: Vec<f64> = s.static_torques_lbin.iter().map(|&t| lbin(t)).collect();

    // Statics (Figs. 5–8).
    let step = || progress.advance();
    let statics = studies::static_sweeps(&model, &designs, &static_torques, lbin(400.0));
    step();
    let (friction_runs, rebbechi, at400) = single_runs(&problem, &designs)?;
    step();
    // Figs. 11–16.
    let sweep = studies::torque_sweep(&problem, &designs, &torques, speed_rad_s)?;
    step();
    let pitch_loads = studies::pitch_loads(&problem, &designs, &torques, speed_rad_s)?;
    step();
    // Speed sweep at 400 lb-in and the optimum-vs-speed map (medium, long).
    let speed = studies::speed_sweep(&problem, &designs, &s.speeds_rpm, lbin(400.0))?;
    step();
    let map_designs: Vec<ReliefDesign> = designs.iter().filter(|d| d.name == "medium" || d.name == "long").cloned().collect();
    let speeds: Vec<f64> = s.speeds_rpm.iter().map(|&v| rpm_to_rad_s(v)).collect();
    let map_study = studies::dynamic_study(&problem, &map_designs, &torques, &speeds)?;
    let map = studies::map_values(&map_study, |m| m.normal_load_total.pp);
    step();
    let (k_mean, modes) = modes_of(&model, &pair, &rig, &designs[0], lbin(400.0));
    step();
    let lo = s.speeds_rpm.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = s.speeds_rpm.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let resonances = modal::resonances(&modes, pair.pinion.teeth, 3, lo, hi);
    let variants = sensitivity(&problem, &designs, &statics, s, progress, &torques, &static_torques)?;

    Ok(Results {
        model,
        designs,
        speed_rpm,
        mu: fd.mu,
        friction_name: fd.model.to_string(),
        statics,
        friction_runs,
        rebbechi,
        at400,
        sweep,
        pitch_loads,
        speed,
        speeds_rpm: s.speeds_rpm.clone(),
        map,
        map_designs: map_designs.iter().map(|d| d.name.clone()).collect(),
        k_mean,
        modes,
        resonances,
        variants,
    })
}

/// μ_avg of the friction law of `problem` (the config's μ for a law without one).
fn sweep_mu(problem: &Problem) -> Result<f64, PaperError> {
    Ok(match *problem.friction() {
        FrictionModel::Coulomb { mu_avg } | FrictionModel::Smooth { mu_avg, .. } => mu_avg,
        _ => problem.model.config.friction()?.mu,
    })
}

/// One sensitivity variant: the torque sweep of `designs` on `problem`, its dynamic
/// claims and its modes.
fn variant(
    (assumption, value, label): (&str, f64, String),
    problem: &Problem,
    designs: &[ReliefDesign],
    statics: &[crate::model::StaticDesignResult],
    torques: &[f64],
) -> Result<(SensitivityVariant, Study), PaperError> {
    let speed_rad_s = problem.model.config.speed_rad_s()?;
    let sw = studies::torque_sweep(problem, designs, torques, speed_rad_s)?;
    let loads = studies::pitch_loads(problem, designs, torques, speed_rad_s)?;
    let pitch = claims::PitchLoad::new(problem.dynamic_pair(), sweep_mu(problem)?, loads);
    let cl = claims::dynamic_claims(statics, &sw, &pitch);
    let (_, md) = modes_of(&problem.model, problem.dynamic_pair(), problem.rig(), &designs[0], 400.0 * NM_PER_LBIN);
    let v = SensitivityVariant {
        assumption: assumption.into(),
        value,
        label,
        mesh_mode_hz: mode_hz(&md, MESH_MODE),
        oloa_mode_hz: mode_hz(&md, "OLOA-pinion"),
        claims: cl.into_iter().map(|c| VariantClaim { id: c.id, holds: c.holds, value: c.value }).collect(),
    };
    Ok((v, sw))
}

/// The sensitivity study: one assumption changed at a time.
fn sensitivity(
    problem: &Problem,
    designs: &[ReliefDesign],
    statics: &[crate::model::StaticDesignResult],
    s: &PaperSettings,
    progress: &dyn Progress,
    torques: &[f64],
    static_torques: &[f64],
) -> Result<Vec<(SensitivityVariant, Study)>, PaperError> {
    let sp = &s.sensitivity;
    let (pair, rig) = (problem.dynamic_pair(), problem.rig());
    let with = |p: GearPair, r: Rig| problem.with_dynamic_pair(p).with_rig(r);
    let mut out = Vec::new();
    // one variant done: its sweep, claims and modes
    let mut push = |v: (SensitivityVariant, Study)| {
        out.push(v);
        progress.advance();
    };
    for &v in &sp.inertia_scales {
        let pr = with(scaled_pair(pair, v, v), rig.clone());
        push(variant(("inertia-scale", v, format!("m, J ×{v}")), &pr, designs, statics, torques)?);
    }
    for &v in &sp.mass_scales {
        let pr = with(scaled_pair(pair, v, 1.0), rig.clone());
        push(variant(("mass-scale", v, format!("m ×{v}")), &pr, designs, statics, torques)?);
    }
    for &v in &sp.mesh_damping_ratios {
        let pr = with(pair.clone(), Rig { mesh_damping_ratio: v, ..rig.clone() });
        push(variant(("mesh-damping", v, format!("ζ_m = {v}")), &pr, designs, statics, torques)?);
    }
    for &v in &sp.mus {
        let pr = problem.with_friction(friction_of(&problem.model, FrictionKind::Coulomb, v)?);
        push(variant(("mu", v, format!("μ = {v}")), &pr, designs, statics, torques)?);
    }
    for &v in &sp.bore_radii_in {
        let mut cfg = problem.model.config.clone();
        cfg.pair.pinion.bore_radius_m = v * M_PER_IN;
        cfg.pair.gear.bore_radius_m = v * M_PER_IN;
        let m2 = PairModel::new(cfg, s.stiffness_table.as_deref())?;
        let ds: Vec<ReliefDesign> = Classical::ALL.iter().map(|&c| m2.classical(c)).collect();
        let st = studies::static_sweeps(&m2, &ds, static_torques, 400.0 * NM_PER_LBIN);
        let pr = problem.with_model(m2);
        push(variant(("bore-radius", v, format!("bore {v} in")), &pr, &ds, &st, torques)?);
    }
    Ok(out)
}

/// [`run_paper`] with explicit settings.
pub fn run_paper_with(config: &Path, out: &Path, force: bool, settings: &PaperSettings) -> Result<PaperSummary, PaperError> {
    run_paper_observed(config, out, force, settings, &())
}

/// [`run_paper_with`] observed by `progress` ([`PaperSettings::steps`] steps).
pub fn run_paper_observed(
    config: &Path,
    out: &Path,
    force: bool,
    settings: &PaperSettings,
    progress: &dyn Progress,
) -> Result<PaperSummary, PaperError> {
    // Refuse an existing folder before computing anything.
    let staged = StagedDir::create(out, force)?;
    progress.start(settings.steps());
    let written = write_report(config, staged.path(), settings, progress);
    progress.finish();
    let (summary, _) = written?;
    staged.commit()?;
    Ok(summary)
}

/// Runs every study of `config` and writes its whole report into the existing folder
/// `dir`; returns the summary and the mesh frequency at the paper's speed (Hz).
fn write_report(config: &Path, dir: &Path, settings: &PaperSettings, progress: &dyn Progress) -> Result<(PaperSummary, f64), PaperError> {
    let res = compute(config, settings, progress)?;
    let claims = page::claims_with_reasons(&res);
    let dir = dir.to_path_buf();
    let figs = paperfigs::write_all(&dir, &res)?;
    progress.advance();
    let notes = page::notes(&res);
    let mut summary = PaperSummary {
        pair: res.model.pair().name.clone(),
        speed_rpm: res.speed_rpm,
        friction: format!("{} (μ_avg = {})", res.friction_name, res.mu),
        settings: settings.clone(),
        mean_mesh_stiffness_n_per_m: res.k_mean,
        modes: res.modes.clone(),
        resonances: res.resonances.clone(),
        claims,
        sensitivity: res.variants.iter().map(|v| v.0.clone()).collect(),
        figures: vec![],
        notes,
        assumed: res.model.config.assumed(),
    };
    let rel = |p: &PathBuf| p.strip_prefix(&dir).map_or_else(|_| p.display().to_string(), |r| r.display().to_string());
    summary.figures = figs.iter().map(rel).collect();
    let pg = page::build(&res, &summary);
    crate::report::write_atomic(&dir.join("report.md"), pg.to_markdown().as_bytes())?;
    let html = pg.to_html(&dir)?;
    crate::report::write_atomic(&dir.join("index.html"), html.as_bytes())?;
    let json = serde_json::to_string_pretty(&summary)?;
    crate::report::write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    progress.advance();
    let mesh_hz = res.model.pair().pinion.teeth as f64 * res.speed_rpm / 60.0;
    Ok((summary, mesh_hz))
}

/// `gearopt paper --config A --compare B …`: the whole report of every config in a
/// subfolder named after its config file (`<out>/<stem>/`, as [`run_paper_with`] writes
/// it), and the claims side by side in `<out>` ([`compare::PaperComparison`]:
/// `index.html`, `report.md`, `claims-comparison.csv`, `claims-comparison.json`). The
/// folder appears complete or not at all.
pub fn run_paper_compare(
    configs: &[PathBuf],
    out: &Path,
    force: bool,
    settings: &PaperSettings,
    progress: &dyn Progress,
) -> Result<compare::PaperComparison, PaperError> {
    let folders = compare::folder_names(configs)?;
    let staged = StagedDir::create(out, force)?;
    progress.start(settings.steps() * configs.len() as u64);
    let mut runs = Vec::new();
    for (config, folder) in configs.iter().zip(&folders) {
        let dir = staged.path().join(folder);
        std::fs::create_dir(&dir).map_err(|source| ReportError::Io { path: dir.clone(), source })?;
        let written = write_report(config, &dir, settings, progress);
        let (summary, mesh_hz) = written.inspect_err(|_| progress.finish())?;
        runs.push(compare::ConfigRun { config: config.display().to_string(), folder: folder.clone(), summary, mesh_frequency_hz: mesh_hz });
    }
    progress.finish();
    let cmp = compare::PaperComparison::new(&runs);
    cmp.write(staged.path())?;
    staged.commit()?;
    Ok(cmp)
}
