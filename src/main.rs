//! gearopt command line: parse, call the library, print or write.

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};
use gearopt::analysis::{self, PairModel};
use gearopt::units::{self, Dimension, Range};
use serde_json::json;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "gearopt",
    version,
    about = "Spur-gear tip relief vs sliding friction: static and dynamic mesh model, optimizer, diagnosis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Args, Clone)]
struct ModelArgs {
    /// Gear-pair config (TOML), e.g. configs/nasa-28t.toml.
    #[arg(long, default_value = "configs/nasa-28t.toml")]
    config: PathBuf,
    /// Single-pair stiffness table (CSV `s_m,k_N_per_m`), replacing the compliance model.
    #[arg(long)]
    stiffness_table: Option<PathBuf>,
}

#[derive(Subcommand)]
enum Command {
    /// Involute geometry, line of action and single-pair stiffness of the pair.
    Geometry {
        #[command(flatten)]
        model: ModelArgs,
        /// Pinion speed for the mesh period, e.g. 4875rpm.
        #[arg(long)]
        speed: Option<String>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Static loaded tooth contact: STE, load sharing, k_i = N_i/δ, Harris maps.
    Static {
        #[command(flatten)]
        model: ModelArgs,
        /// none|short|medium|long|all or a relief file (TOML).
        #[arg(long, default_value = "all")]
        relief: String,
        /// One pinion torque, e.g. 400lbin.
        #[arg(long, conflicts_with = "torque_range")]
        torque: Option<String>,
        /// Torque range A:B:S, e.g. 0lbin:1000lbin:25lbin (default: the config's).
        #[arg(long)]
        torque_range: Option<String>,
        /// Pinion speed (for the mesh period), e.g. 4875rpm.
        #[arg(long)]
        speed: Option<String>,
        /// Folder for the figures (SVG + PNG).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Dynamic periodic steady state of one operating point (seed eqs. 1–13).
    Simulate {
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        dynamic: DynamicArgs,
        /// none|short|medium|long or a relief file (TOML).
        #[arg(long, default_value = "none")]
        relief: String,
        /// Pinion torque, e.g. 400lbin (default: the config's).
        #[arg(long)]
        torque: Option<String>,
        /// Pinion speed, e.g. 4875rpm (default: the config's).
        #[arg(long)]
        speed: Option<String>,
        /// Folder for the time-series CSV (measurement-format columns) and plots.
        #[arg(long)]
        out: Option<PathBuf>,
        /// Write the run "as if measured" (measurement format v1) into this dataset folder.
        #[arg(long)]
        export_measurement: Option<PathBuf>,
        /// Relative measurement noise for --export-measurement (σ = noise·std + floor).
        #[arg(long, default_value_t = 0.02)]
        noise: f64,
        /// Seed of the random phase origin and the noise.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Hidden effect for --export-measurement, NAME:PARAM=VALUE,... (repeatable), e.g.
        /// sliding_friction:mu=0.05,model=coulomb or tip_relief:amount=15um,length=4mm.
        #[arg(long)]
        effect: Vec<String>,
        /// Mesh cycles in the exported record.
        #[arg(long, default_value_t = 32)]
        export_cycles: usize,
        /// Replace an existing --export-measurement folder.
        #[arg(long)]
        force: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Model-vs-measurement diagnosis of a measurement set (measurement format v1).
    Diagnose {
        /// The dataset folder (with dataset.toml).
        dataset: PathBuf,
        /// Gear-pair config (default: the dataset's gear_pair).
        #[arg(long)]
        config: Option<PathBuf>,
        /// Single-pair stiffness table (CSV `s_m,k_N_per_m`), replacing the compliance model.
        #[arg(long)]
        stiffness_table: Option<PathBuf>,
        /// Report folder (SVG/PNG, report.md, index.html, summary.json).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace an existing report folder.
        #[arg(long)]
        force: bool,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Dynamic sweep over torque (and speed), in parallel, with CSV + JSON + plots.
    Sweep {
        #[command(flatten)]
        model: ModelArgs,
        #[command(flatten)]
        dynamic: DynamicArgs,
        /// none|short|medium|long|all or a relief file.
        #[arg(long, default_value = "all")]
        relief: String,
        /// Torque range A:B:S (default: the config's).
        #[arg(long)]
        torque_range: Option<String>,
        /// One speed (default: the config's).
        #[arg(long, conflicts_with = "speed_range")]
        speed: Option<String>,
        /// Speed range A:B:S, e.g. 500rpm:10000rpm:250rpm.
        #[arg(long)]
        speed_range: Option<String>,
        /// Output folder (CSV, JSON, plots).
        #[arg(long, default_value = "reports/sweep")]
        out: PathBuf,
        /// Replace an existing output folder.
        #[arg(long)]
        force: bool,
        /// Print one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Optimise relief amount and length for an objective file (the main job).
    Optimize {
        #[command(flatten)]
        model: ModelArgs,
        /// Objective file (TOML), e.g. objectives/balanced.toml.
        #[arg(long, default_value = "objectives/balanced.toml")]
        objective: PathBuf,
        /// Report folder (SVG/PNG figures, summary.json, report.md, index.html).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Replace an existing report folder.
        #[arg(long)]
        force: bool,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Reproduce the seed paper: Figs. 2–16, claims table, sensitivity, report.
    Paper {
        #[command(flatten)]
        model: ModelArgs,
        /// Output folder.
        #[arg(long, default_value = "reports/paper")]
        out: PathBuf,
        /// Replace an existing output folder.
        #[arg(long)]
        force: bool,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(clap::Args, Clone)]
struct DynamicArgs {
    /// Friction model: none|coulomb|benedict-kelley|xu-kahraman|smooth (default: the config's).
    #[arg(long)]
    friction: Option<String>,
    /// μ_avg of models I and IV (default: the config's).
    #[arg(long)]
    mu: Option<f64>,
    /// φ of model IV, e.g. 5000 1/m (default: the config's).
    #[arg(long)]
    phi: Option<String>,
    /// Normal-load formulation: linear (seed eq. 3 with eq. 14) or separation (contact loss).
    #[arg(long, default_value = "linear")]
    formulation: String,
    /// Samples (and minimum RK4 steps) per mesh period.
    #[arg(long, default_value_t = 256)]
    steps_per_cycle: usize,
    /// Mesh periods in the output series.
    #[arg(long, default_value_t = 2)]
    cycles: usize,
}

impl DynamicArgs {
    fn friction(&self, m: &PairModel) -> Result<gearopt::dynamics::friction::FrictionModel> {
        if let Some(mu) = self.mu {
            anyhow::ensure!(mu.is_finite() && mu >= 0.0, "--mu: must be ≥ 0, got {mu}");
        }
        let phi = self.phi.as_ref().map(|p| quantity("phi", p, Dimension::InverseLength)).transpose()?;
        Ok(m.friction_model(self.friction.as_deref(), self.mu, phi)?)
    }
    fn settings(&self) -> Result<gearopt::dynamics::DynamicSettings> {
        let formulation = self.formulation.parse().map_err(|e: gearopt::dynamics::DynamicsError| anyhow::anyhow!("--formulation: {e}"))?;
        Ok(gearopt::dynamics::DynamicSettings {
            steps_per_cycle: self.steps_per_cycle,
            output_cycles: self.cycles,
            formulation,
            ..Default::default()
        })
    }
}

/// The simulated run's own options as the diagnosis effects the exported data carry:
/// the relief as `tip_relief`, friction as `sliding_friction`, the separation
/// formulation as `contact_loss`. Options the effect list cannot represent exactly are
/// refused rather than exported as something else.
fn export_effects(
    m: &PairModel,
    design: &gearopt::geometry::relief::ReliefDesign,
    friction: &gearopt::dynamics::friction::FrictionModel,
    dynamic: &DynamicArgs,
    settings: &gearopt::dynamics::DynamicSettings,
) -> Result<Vec<gearopt::diagnose::Effect>> {
    use gearopt::diagnose::{Effect, GearSide};
    use gearopt::geometry::relief::Shape;
    let mut out = Vec::new();
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1e-12);
    let side = match (design.pinion, design.gear) {
        (None, None) => None,
        (Some(p), Some(g)) if same(p.amount_m, g.amount_m) && same(p.length_m, g.length_m) && p.shape == g.shape => Some((GearSide::Both, p)),
        (Some(p), None) => Some((GearSide::Pinion, p)),
        (None, Some(g)) => Some((GearSide::Gear, g)),
        _ => anyhow::bail!("--export-measurement: relief `{}` differs between pinion and gear; the tip_relief effect has one amount and length (use --effect)", design.name),
    };
    if let Some((side, r)) = side {
        anyhow::ensure!(
            r.shape == Shape::Linear,
            "--export-measurement: the tip_relief effect is linear; relief `{}` is parabolic",
            design.name
        );
        out.push(Effect::TipRelief { amount_m: r.amount_m, length_m: r.length_m, side });
    }
    if friction.name() != "none" {
        anyhow::ensure!(
            dynamic.phi.is_none(),
            "--export-measurement: the sliding_friction effect uses the config's φ; drop --phi or change the config"
        );
        out.push(Effect::SlidingFriction { model: friction.name().to_string(), mu: dynamic.mu.unwrap_or(m.config.friction.mu) });
    }
    if settings.formulation == gearopt::dynamics::Formulation::Separation {
        out.push(Effect::ContactLoss);
    }
    Ok(out)
}

fn quantity(flag: &str, v: &str, d: Dimension) -> Result<f64> {
    let x = units::parse(v, d).with_context(|| format!("--{flag}"))?;
    anyhow::ensure!(x > 0.0 || (d == Dimension::Torque && x == 0.0), "--{flag}: must be > 0, got {v}");
    Ok(x)
}

fn geometry_json(model: &PairModel, speed: Option<f64>) -> serde_json::Value {
    let p = model.pair();
    let k_mean = {
        let k = |s: f64| model.k(s);
        let none = gearopt::geometry::relief::ReliefDesign::none();
        let sol = model.static_model(&none, &k).solve(model.config.operating.torque_nm);
        sol.mesh_k_n_per_m.iter().sum::<f64>() / sol.mesh_k_n_per_m.len().max(1) as f64
    };
    json!({
        "name": p.name,
        "contact_ratio": p.contact_ratio,
        "base_pitch_m": p.base_pitch_m,
        "path_of_contact_m": p.path_length_m,
        "module_m": p.module_m,
        "center_distance_m": p.center_distance_m,
        "operating_pressure_angle_deg": p.operating_pressure_angle_rad.to_degrees(),
        "l_xa_m": p.l_xa_m, "l_ap_m": p.l_ap_m, "l_yc_m": p.l_ya_m - p.s_c(), "l_xy_m": p.l_xy_m,
        "points_from_A_m": { "A": 0.0, "B": p.s_b(), "P": p.s_p(), "C": p.s_c(), "D": p.path_length_m },
        "mesh_period_s": speed.map(|w| p.mesh_period_s(w)),
        "pinion": p.pinion, "gear": p.gear,
        "single_pair_stiffness_source": model.stiffness.source,
        "single_pair_stiffness_min_N_per_m": model.stiffness.min(),
        "single_pair_stiffness_max_N_per_m": model.stiffness.max(),
        "iso6336_single_stiffness_N_per_m": model.iso_single_n_per_m,
        "iso6336_mesh_stiffness_N_per_m": model.iso_mesh_n_per_m,
        "single_pair_stiffness_max_over_iso": model.stiffness.max() / model.iso_single_n_per_m,
        "mesh_stiffness_mean_N_per_m": k_mean,
        "equivalent_mass_kg": p.equivalent_mass_kg(),
    })
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Geometry { model, speed, json } => {
            let m = PairModel::load(&model.config, model.stiffness_table.as_deref())?;
            let speed = speed.map(|s| quantity("speed", &s, Dimension::AngularSpeed)).transpose()?;
            let v = geometry_json(&m, speed);
            if json {
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                let p = m.pair();
                println!(
                    "{}: contact ratio {:.4}, base pitch {:.4} mm, path of contact {:.4} mm",
                    p.name,
                    p.contact_ratio,
                    p.base_pitch_m * 1e3,
                    p.path_length_m * 1e3
                );
                println!(
                    "  A 0 | B {:.4} | P {:.4} | C {:.4} | D {:.4} mm from A; L_XA {:.4} mm",
                    p.s_b() * 1e3,
                    p.s_p() * 1e3,
                    p.s_c() * 1e3,
                    p.path_length_m * 1e3,
                    p.l_xa_m * 1e3
                );
                println!(
                    "  single-pair stiffness {:.3}…{:.3} N/µm ({}), ISO 6336-1 c'b {:.3} N/µm",
                    m.stiffness.min() * 1e-6,
                    m.stiffness.max() * 1e-6,
                    m.stiffness.source,
                    m.iso_single_n_per_m * 1e-6
                );
                if let Some(w) = speed {
                    println!("  mesh period {:.4} ms", p.mesh_period_s(w) * 1e3);
                }
            }
        }
        Command::Static { model, relief, torque, torque_range, speed, out, json } => {
            let m = PairModel::load(&model.config, model.stiffness_table.as_deref())?;
            let torques = match (&torque, &torque_range) {
                (Some(t), _) => vec![quantity("torque", t, Dimension::Torque)?],
                (None, Some(r)) => Range::parse(r, Dimension::Torque).context("--torque-range")?.values(),
                (None, None) => m.config.operating.torque_range_nm.clone(),
            };
            anyhow::ensure!(torques.iter().all(|&t| t >= 0.0), "--torque-range: torques must be ≥ 0 N·m");
            let speed = speed.map(|s| quantity("speed", &s, Dimension::AngularSpeed)).transpose()?;
            let designs = m.designs(&relief)?;
            let reference = torque.as_ref().map_or(m.config.operating.torque_nm, |_| torques[0]);
            let results: Vec<_> = designs.iter().map(|d| analysis::static_design(&m, d, &torques, reference)).collect();
            let mut files = Vec::new();
            if let Some(dir) = &out {
                files = analysis::write_static_figures(&m, &designs, &results, dir, reference)?;
            }
            let mut v = geometry_json(&m, speed);
            v["designs"] = serde_json::to_value(&results)?;
            for (d, r) in v["designs"].as_array_mut().into_iter().flatten().zip(&results) {
                d["torques_Nm"] = json!(r.torques_nm);
                d["optimal_torque_Nm"] = json!(r.optimal_torque_nm);
            }
            v["figures"] = json!(files);
            if json {
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!(
                    "{}: contact ratio {:.4}; single-pair stiffness {:.1}…{:.1} N/µm ({})",
                    m.pair().name,
                    m.pair().contact_ratio,
                    m.stiffness.min() * 1e-6,
                    m.stiffness.max() * 1e-6,
                    m.stiffness.source
                );
                println!("{:<8} {:>12} {:>12} {:>16} {:>14}", "design", "amount µm", "length mm", "min p-p STE µm", "at torque N·m");
                for r in &results {
                    let (a, l) = r.relief.pinion.map_or((0.0, 0.0), |t| (t.amount_m * 1e6, t.length_m * 1e3));
                    println!("{:<8} {:>12.2} {:>12.3} {:>16.3} {:>14.1}", r.name, a, l, r.min_ste_pp_m * 1e6, r.optimal_torque_nm);
                }
                for f in &files {
                    println!("wrote {}", f.display());
                }
            }
        }
        Command::Simulate {
            model,
            dynamic,
            relief,
            torque,
            speed,
            out,
            export_measurement,
            noise,
            seed,
            effect,
            export_cycles,
            force,
            json,
        } => {
            let m = PairModel::load(&model.config, model.stiffness_table.as_deref())?;
            let torque = torque.map_or(Ok(m.config.operating.torque_nm), |t| quantity("torque", &t, Dimension::Torque))?;
            anyhow::ensure!(torque > 0.0, "--torque: must be > 0");
            let speed = speed.map_or(Ok(m.config.operating.speed_rad_s), |s| quantity("speed", &s, Dimension::AngularSpeed))?;
            let friction = dynamic.friction(&m)?;
            let settings = dynamic.settings()?;
            let designs = m.designs(&relief)?;
            anyhow::ensure!(designs.len() == 1, "--relief: simulate takes one design (none|short|medium|long|FILE)");
            let design = &designs[0];
            let profile = m.mesh_profile(design, torque);
            let op = gearopt::dynamics::OperatingPoint { torque_nm: torque, speed_rad_s: speed };
            let sol = gearopt::dynamics::simulate(m.pair(), &m.config.rig, &profile, &friction, &op, &settings)?;
            let mut files = Vec::new();
            if let Some(dir) = &out {
                std::fs::create_dir_all(dir).with_context(|| format!("--out {}", dir.display()))?;
                let csv = gearopt::measure::timeseries::solution_csv(&sol, m.pair().pinion.teeth);
                let path = dir.join("timeseries.csv");
                gearopt::report::write_atomic(&path, csv.as_bytes())?;
                files.push(path);
                let context = format!("{:.1} N·m, {:.0} rpm, {}", torque, speed * 30.0 / std::f64::consts::PI, friction.name());
                files.extend(gearopt::paper::figures::write_simulation_figures(
                    dir,
                    &[(design.name.as_str(), &sol)],
                    gearopt::paper::figures::Units::Si,
                    &context,
                )?);
            }
            if let Some(dir) = &export_measurement {
                anyhow::ensure!(noise.is_finite() && noise >= 0.0, "--noise: must be ≥ 0, got {noise}");
                let mut effects = effect
                    .iter()
                    .map(|e| gearopt::diagnose::parse_effect(e, m.pair().pinion.teeth))
                    .collect::<std::result::Result<Vec<_>, _>>()?;
                effects.extend(export_effects(&m, design, &friction, &dynamic, &settings)?);
                let opts = gearopt::diagnose::ExportOptions {
                    noise_rel: noise,
                    seed,
                    cycles: export_cycles,
                    steps_per_cycle: settings.steps_per_cycle,
                    ..Default::default()
                };
                gearopt::diagnose::export_measurement(&m, &[(torque, speed)], &effects, &opts, dir, force)?;
                files.push(dir.clone());
            }
            let me = &sol.metrics;
            let v = json!({
                "design": design, "friction_model": friction.name(), "formulation": settings.formulation.to_string(),
                "torque_Nm": torque, "speed_rpm": speed * 30.0 / std::f64::consts::PI,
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
            if json {
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!(
                    "{} relief, {:.1} N·m, {:.0} rpm, friction {} ({}): status {:?}",
                    design.name,
                    torque,
                    speed * 30.0 / std::f64::consts::PI,
                    friction.name(),
                    settings.formulation,
                    sol.status
                );
                println!(
                    "  p-p DTE {:.3} µm (STE {:.3} µm) | p-p ΣN {:.1} N | p-p ΣF {:.2} N",
                    me.dte.pp * 1e6,
                    me.ste.pp * 1e6,
                    me.normal_load_total.pp,
                    me.friction_force_total.pp
                );
                println!(
                    "  pinion bearing p-p LOA {:.1} N (mean {:.1} N), OLOA {:.2} N | friction power {:.2} W, efficiency {:.5}",
                    me.bearing_pinion_loa.pp,
                    me.bearing_pinion_loa.mean,
                    me.bearing_pinion_oloa.pp,
                    me.friction_power_w,
                    me.mesh_efficiency
                );
                if sol.contact_lost {
                    println!("  contact lost over {:.1} % of the mesh period", 100.0 * sol.contact_loss_fraction);
                }
                for f in &files {
                    println!("wrote {}", f.display());
                }
            }
        }
        Command::Sweep { model, dynamic, relief, torque_range, speed, speed_range, out, force, json } => {
            let m = PairModel::load(&model.config, model.stiffness_table.as_deref())?;
            let torques = match &torque_range {
                Some(r) => Range::parse(r, Dimension::Torque).context("--torque-range")?.values(),
                None => m.config.operating.torque_range_nm.clone(),
            };
            let torques: Vec<f64> = torques.into_iter().filter(|&t| t > 0.0).collect();
            anyhow::ensure!(!torques.is_empty(), "--torque-range: needs at least one torque > 0");
            let speeds = match (&speed, &speed_range) {
                (Some(s), _) => vec![quantity("speed", s, Dimension::AngularSpeed)?],
                (None, Some(r)) => Range::parse(r, Dimension::AngularSpeed).context("--speed-range")?.values(),
                (None, None) => vec![m.config.operating.speed_rad_s],
            };
            anyhow::ensure!(speeds.iter().all(|&w| w > 0.0), "--speed-range: speeds must be > 0");
            let friction = dynamic.friction(&m)?;
            let settings = dynamic.settings()?;
            let designs = m.designs(&relief)?;
            let total = (designs.len() * torques.len() * speeds.len()) as u64;
            let bar = indicatif::ProgressBar::new(total);
            if json {
                bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
            }
            let tick = || bar.inc(1);
            let rows = analysis::dynamic_sweep(&m, &designs, &torques, &speeds, &friction, &settings, Some(&tick))?;
            bar.finish_and_clear();
            let staged = gearopt::report::StagedDir::create(&out, force)?;
            let mut csv = String::from("design,torque_Nm,speed_rpm,ste_pp_m,dte_pp_m,normal_load_pp_N,friction_force_pp_N,bearing_loa_pp_N,bearing_oloa_pp_N,bearing_loa_mean_N,friction_power_W,mesh_efficiency,status,contact_lost,periodic_residual\n");
            for r in &rows {
                csv.push_str(&format!(
                    "{},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{:.9e},{},{},{:.3e}\n",
                    r.design,
                    r.torque_nm,
                    r.speed_rpm,
                    r.ste_pp_m,
                    r.dte_pp_m,
                    r.normal_load_pp_n,
                    r.friction_force_pp_n,
                    r.bearing_loa_pp_n,
                    r.bearing_oloa_pp_n,
                    r.bearing_loa_mean_n,
                    r.friction_power_w,
                    r.mesh_efficiency,
                    r.status,
                    r.contact_lost,
                    r.periodic_residual
                ));
            }
            gearopt::report::write_atomic(&staged.path().join("sweep.csv"), csv.as_bytes())?;
            let v = json!({ "friction_model": friction.name(), "formulation": settings.formulation.to_string(), "rows": rows });
            gearopt::report::write_atomic(&staged.path().join("sweep.json"), serde_json::to_string_pretty(&v)?.as_bytes())?;
            gearopt::report::dynamic::write_sweep_figures(staged.path(), &rows)?;
            let dir = staged.commit()?;
            if json {
                println!("{}", serde_json::to_string_pretty(&v)?);
            } else {
                println!(
                    "{} cases ({} designs × {} torques × {} speeds), friction {}: wrote {}",
                    rows.len(),
                    designs.len(),
                    torques.len(),
                    speeds.len(),
                    friction.name(),
                    dir.display()
                );
            }
        }
        Command::Optimize { model, objective, out, force, json } => {
            let args = gearopt::optimize::OptimizeArgs {
                config: model.config,
                stiffness_table: model.stiffness_table,
                objective,
                out: out.clone(),
                force,
                progress: !json,
            };
            let summary = gearopt::optimize::run_cli_like(&args)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&summary)?);
            } else {
                let v = serde_json::to_value(&summary)?;
                println!("{}", serde_json::to_string_pretty(&v["optimum"])?);
                println!("objective {} after {} evaluations", v["objective"], v["evaluations"]);
                if let Some(dir) = &out {
                    println!("report: {}", dir.join("index.html").display());
                }
            }
        }
        Command::Diagnose { dataset, config, stiffness_table, out, force, json } => {
            let opts = gearopt::diagnose::DiagnoseOptions { stiffness_table, ..Default::default() };
            let summary = gearopt::diagnose::diagnose_with(&dataset, config.as_deref(), out.as_deref(), force, &opts)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&summary)?);
            } else {
                let v = serde_json::to_value(&summary)?;
                println!("named effects: {}", v["named_effects"]);
                println!("parameters: {}", v["parameters"]);
                println!("gap before {} → after {}", v["gap_before"], v["gap_after"]);
                if let Some(dir) = &out {
                    println!("report: {}", dir.join("index.html").display());
                }
            }
        }
        Command::Paper { model, out, force, json } => {
            let settings =
                gearopt::paper::PaperSettings { stiffness_table: model.stiffness_table, ..gearopt::paper::PaperSettings::full() };
            let summary = gearopt::paper::run_paper_with(&model.config, &out, force, &settings)?;
            if json {
                println!("{}", serde_json::to_string_pretty(&summary)?);
            } else {
                let holds = summary.claims.iter().filter(|c| c.holds).count();
                println!("{} of {} claims of the seed hold; report in {}", holds, summary.claims.len(), out.join("index.html").display());
                for c in &summary.claims {
                    println!("  [{}] {:<36} {}", if c.holds { "holds" } else { "fails" }, c.id, c.value);
                }
            }
        }
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("error: {e:#}");
        std::process::exit(2);
    }
}
