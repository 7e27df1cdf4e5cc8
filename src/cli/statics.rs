//! `gearopt static`: loaded tooth contact, STE, load sharing, k_i = N_i/δ, Harris maps.

use super::args::{ModelArgs, OutputArgs};
use super::{check_operating, emit, emit_json, quantity, range_or, static_bar, torque_sign};
use anyhow::Result;
use gearopt::model::{self, ReliefChoice};
use gearopt::study::Progress;
use gearopt::units::Dimension;

#[derive(clap::Args)]
#[command(mut_arg("out", |a| a.help("Folder for the figures (SVG + PNG) and summary.json")))]
#[command(mut_arg("force", |a| a.help("Replace an existing --out folder (only an earlier gearopt report)")))]
pub struct StaticArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// none|short|medium|long|all or a relief file (TOML).
    #[arg(long, default_value = "all")]
    pub relief: ReliefChoice,
    /// One pinion torque, e.g. 400lbin.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "torque_range")]
    pub torque: Option<String>,
    /// Torque range A:B:S, e.g. 0lbin:1000lbin:25lbin (default: the config's).
    #[arg(long, allow_hyphen_values = true)]
    pub torque_range: Option<String>,
    /// Pinion speed (for the mesh period), e.g. 4875rpm.
    #[arg(long, allow_hyphen_values = true)]
    pub speed: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
    /// Contact on the path A–D only, or with extended (corner) contact under load
    /// (default: the config's `contact.extent`, else path).
    #[arg(long, value_enum)]
    pub contact_extent: Option<gearopt::contact::ContactExtent>,
}

/// The torques asked for: `--torque`, `--torque-range`, else the config's range.
fn torques(a: &StaticArgs, m: &model::PairModel) -> Result<Vec<f64>> {
    let torques =
        match &a.torque {
            Some(t) => vec![quantity("torque", t, Dimension::Torque)?],
            None => match &a.torque_range {
                Some(_) => range_or("torque-range", &a.torque_range, Dimension::Torque, vec![])?,
                None => m.config.operating.torque_range_nm.clone().ok_or_else(|| {
                    m.config.missing("operating.torque_range", "a torque or a torque range", "--torque or --torque-range")
                })?,
            },
        };
    if let Some(&t) = torques.iter().find(|&&t| t < 0.0) {
        torque_sign("--torque-range", t, &format!("{t} N·m"))?;
    }
    Ok(torques)
}

pub fn run(a: StaticArgs) -> Result<()> {
    let mut m = a.model.load()?;
    if let Some(e) = a.contact_extent {
        m.config.contact.extent = e;
    }
    let torques = torques(&a, &m)?;
    let speed = a.speed.map(|s| quantity("speed", &s, Dimension::AngularSpeed)).transpose()?;
    check_operating(
        &m.config.pair,
        &torques,
        speed.as_slice(),
        (if a.torque.is_some() { "--torque" } else { "--torque-range" }, "--speed"),
    )?;
    let designs = m.designs(&a.relief)?;
    let o = &a.output;
    // Every input is read: refuse a bad --out before computing, creating nothing.
    o.out.iter().try_for_each(|d| gearopt::report::check_output_dir(d, o.force))?;
    let (reference, source) = if a.torque.is_some() { (torques[0], "--torque") } else { m.config.reference_torque_nm() };
    // a progress bar when the contact solutions will take over ~2 s (sliced faces)
    let per_design = model::static_design_solutions(torques.len()) + if o.out.is_some() { model::STATIC_FIGURE_SOLUTIONS } else { 0 };
    // + 1: the pair's reference mesh of the geometry keys
    let bar = static_bar(&m, designs.len() * per_design + 1, o.json);
    let results: Vec<_> = designs.iter().map(|d| model::static_design_with(&m, d, &torques, reference, &bar)).collect();
    let mut v = m.geometry_json_at(speed, &m.reference_mesh(&bar));
    v["designs"] = serde_json::to_value(&results)?;
    // the torque of each design's mesh_stiffness_mean_N_per_m (the geometry keys above
    // keep the pair's own reference_torque_Nm)
    v["designs_reference_torque_Nm"] = reference.into();
    v["designs_reference_torque_source"] = source.into();
    if let Some(dir) = &o.out {
        let staged = gearopt::report::StagedDir::create(dir, o.force)?;
        let written = model::write_static_figures_with(&m, &designs, &results, staged.path(), reference, &bar)?;
        let files: Vec<_> = written.iter().map(|f| dir.join(f.strip_prefix(staged.path()).unwrap_or(f))).collect();
        v["figures"] = serde_json::to_value(&files)?;
        gearopt::report::write_atomic(&staged.path().join("summary.json"), serde_json::to_string_pretty(&v)?.as_bytes())?;
        staged.commit()?;
    } else {
        v["figures"] = serde_json::json!([]);
    }
    bar.finish();
    if o.json {
        return emit_json(&v);
    }
    emit(&m.static_text(&results))?;
    emit(&format!("  reference torque (mean mesh stiffness) {} from {source}\n", m.pair().display_units.torque_text(reference, 2)))?;
    emit(&super::assumed_text(&m.config))?;
    o.out.iter().try_for_each(|f| emit(&format!("wrote {}\n", f.display())))
}
