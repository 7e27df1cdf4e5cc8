//! `gearopt simulate`: the dynamic periodic steady state of one operating point (seed eqs.
//! 1–13), its time series and figures, and the run written "as if measured".

use super::args::{DynamicArgs, ModelArgs, OutputArgs};
use super::{check_operating, defaults_text, emit, emit_json, quantity, static_bar, Bar};
use anyhow::{Context, Result};
use gearopt::dynamics::OperatingPoint;
use gearopt::model::ReliefChoice;
use gearopt::study::{Problem, Progress, Simulation};
use gearopt::units::{self, Dimension};
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(mut_arg("out", |a| a.help("Folder for the time-series CSV (measurement-format columns) and plots")))]
#[command(mut_arg("force", |a| a.help("Replace an existing --out or --export-measurement folder (only an earlier gearopt output)")))]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    #[command(flatten)]
    pub dynamic: DynamicArgs,
    /// none|short|medium|long or a relief file (TOML); without it the unmodified involute
    /// (`none`), said as a default used.
    #[arg(long)]
    pub relief: Option<ReliefChoice>,
    /// Pinion torque, e.g. 400lbin (default: the config's).
    #[arg(long, allow_hyphen_values = true)]
    pub torque: Option<String>,
    /// Pinion speed, e.g. 4875rpm (default: the config's).
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Write the run "as if measured" (measurement format v1) into this dataset folder.
    #[arg(long)]
    pub export_measurement: Option<PathBuf>,
    /// Relative measurement noise for --export-measurement (σ = noise·std + floor).
    #[arg(long, default_value_t = 0.02)]
    pub noise: f64,
    /// Seed of the random phase origin and the noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Hidden effect for --export-measurement, NAME:PARAM=VALUE,... (repeatable), e.g.
    /// sliding_friction:mu=0.05,model=coulomb or tip_relief:amount=15um,length=4mm.
    #[arg(long)]
    pub effect: Vec<String>,
    /// Add this run to the existing measurement set of --export-measurement (same gear
    /// pair; its runs are kept, the new one gets the next free run-NN.csv).
    #[arg(long, requires = "export_measurement")]
    pub append: bool,
    /// Mesh cycles in the exported record.
    #[arg(long, default_value_t = 32)]
    pub export_cycles: usize,
}

pub fn run(a: SimulateArgs) -> Result<()> {
    let m = a.model.load()?;
    let torque = a.torque.as_ref().map_or_else(|| Ok(m.config.torque_nm()?), |t| quantity("torque", t, Dimension::Torque))?;
    let speed = a.speed.as_ref().map_or_else(|| Ok(m.config.speed_rad_s()?), |s| quantity("speed", s, Dimension::AngularSpeed))?;
    check_operating(&m.config.pair, &[torque], &[speed], ("--torque", "--speed"))?;
    let none: ReliefChoice = "none".parse().map_err(|e| anyhow::anyhow!("--relief none: {e}"))?;
    let designs = m.designs(a.relief.as_ref().unwrap_or(&none))?;
    anyhow::ensure!(designs.len() == 1, "--relief: simulate takes one design (none|short|medium|long|FILE)");
    let (problem, mut defaults) = a.dynamic.problem(m)?;
    if a.relief.is_none() {
        defaults.insert(0, "--relief none (the unmodified involute: no --relief given)".to_string());
    }
    // Every input is read: refuse a bad --out or --export-measurement before computing, creating nothing.
    a.output.out.iter().try_for_each(|d| gearopt::report::check_output_dir(d, a.output.force))?;
    if let Some(dir) = &a.export_measurement {
        check_export_target(dir, a.output.force, a.append)?;
    }
    let bar = static_bar(&problem.model, 1, a.output.json);
    let sim = Simulation::run_observed(&problem, &designs[0], &OperatingPoint { torque_nm: torque, speed_rad_s: speed }, &bar)?;
    bar.finish();
    let mut files = match &a.output.out {
        Some(dir) => {
            let staged = gearopt::report::StagedDir::create(dir, a.output.force)?;
            let tmp = staged.path().to_path_buf();
            // a long record (up to the output limit of 4e6 samples) takes seconds to write
            let bar = Bar::new(
                !a.output.json && sim.solution.time_s.len() > 200_000,
                "writing timeseries.csv {bar:40} {percent} % {elapsed_precise}",
            );
            let written = sim.write_with(&tmp, &bar).with_context(|| format!("--out {}", dir.display()))?;
            staged.commit()?;
            written.iter().map(|f| dir.join(f.strip_prefix(&tmp).unwrap_or(f))).collect()
        }
        None => vec![],
    };
    if let Some(dir) = &a.export_measurement {
        export(&a, &problem, &sim, (torque, speed), dir).context("--export-measurement")?;
        files.push(dir.clone());
    }
    if a.output.json {
        let mut v = sim.to_json(&files);
        v["defaults_used"] = serde_json::json!(defaults);
        v["assumed"] = serde_json::json!(problem.model.config.assumed());
        return emit_json(&v);
    }
    emit(&sim.text())?;
    emit(&super::assumed_text(&problem.model.config))?;
    emit(&defaults_text(&defaults))?;
    files.iter().try_for_each(|f| emit(&format!("wrote {}\n", f.display())))
}

/// `--export-measurement DIR` before computing: with `--append` an existing measurement
/// set, else a new path, an empty folder, or (with `--force`) an earlier set.
fn check_export_target(dir: &std::path::Path, force: bool, append: bool) -> Result<()> {
    let flag = "--export-measurement";
    if append {
        return gearopt::measure::check_append_target(dir).with_context(|| flag.to_string());
    }
    gearopt::report::check_not_input(dir).with_context(|| flag.to_string())?;
    let busy = std::fs::symlink_metadata(dir).is_ok() && !std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_none());
    anyhow::ensure!(
        !busy || force,
        "{flag}: {} already exists and is not empty: pass --force to replace an earlier measurement set, or --append to add this run to it",
        dir.display()
    );
    Ok(())
}

/// Writes the run "as if measured" into `dir` (a new set, or appended with `--append`).
fn export(a: &SimulateArgs, problem: &Problem, sim: &Simulation, (torque, speed): (f64, f64), dir: &std::path::Path) -> Result<()> {
    anyhow::ensure!(a.noise.is_finite() && a.noise >= 0.0, "--noise: must be ≥ 0, got {}", a.noise);
    let teeth = problem.pair().pinion.teeth;
    let user = a
        .effect
        .iter()
        .map(|e| gearopt::diagnose::parse_effect(e, teeth).with_context(|| format!("--effect {e}")))
        .collect::<Result<Vec<_>>>()?;
    // an --effect overrides the run's own option of the same part (the config's friction) and says so
    let (effects, notes) = sim.export_effects(&problem.model.config, user)?;
    super::args::warn_all(&notes);
    let opts = gearopt::diagnose::ExportOptions {
        noise_rel: a.noise,
        seed: a.seed,
        cycles: a.export_cycles,
        steps_per_cycle: problem.plant.settings.steps_per_cycle,
        ..Default::default()
    };
    // the exported variant (effects on top of the run) has its own static contact solution
    let bar = static_bar(&problem.model, 1, a.output.json);
    let new = gearopt::diagnose::export_dataset_observed(&problem.model, &[(torque, speed)], &effects, &opts, &bar);
    bar.finish();
    let new = new?;
    if !a.append {
        gearopt::measure::write_dataset(dir, &new, a.output.force)?;
        return Ok(());
    }
    let pair = problem.pair();
    let same_pair = |gp: &str| -> std::result::Result<(), String> {
        gearopt::measure::same_name(gp, &new.gear_pair)?;
        // a config of the same name must also be the same pair
        let other = gearopt::diagnose::resolve_config(dir, gp, None).ok().and_then(|p| gearopt::config::Config::load(&p).ok());
        match other {
            Some(c) if &c.pair != pair => Err(format!(
                "the set's gear pair `{gp}` ({}) is not the pair of --config (another geometry under the same name)",
                c.path.display()
            )),
            _ => Ok(()),
        }
    };
    gearopt::measure::append_dataset(dir, &new, &|rpm| pair.mesh_period_s(units::rpm_to_rad_s(rpm)), &same_pair)?;
    Ok(())
}
