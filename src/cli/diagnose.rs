//! `gearopt diagnose`: model-vs-measurement diagnosis of a measurement set.

use super::args::OutputArgs;
use super::{emit, emit_json, Bar};
use crate::Outcome;
use anyhow::{Context, Result};
use std::path::PathBuf;

#[derive(clap::Args)]
#[command(mut_arg("out", |a| a.help("Report folder (SVG/PNG, report.md, index.html, summary.json)")))]
#[command(mut_arg("force", |a| a.help("Replace an existing report folder")))]
#[command(mut_arg("json", |a| a.help("Print the summary as JSON")))]
pub struct DiagnoseArgs {
    /// The dataset folder (with dataset.toml).
    pub dataset: PathBuf,
    /// Gear-pair config (default: the dataset's gear_pair).
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Single-pair stiffness table (CSV `s_m,k_N_per_m`), replacing the compliance model.
    #[arg(long)]
    pub stiffness_table: Option<PathBuf>,
    /// The ordered relief (a relief file, with `amount_tolerance`/`length_tolerance` if the
    /// drawing gives them): the nominal model, and the report compares the as-built relief
    /// with it.
    #[arg(long, value_name = "FILE")]
    pub relief: Option<PathBuf>,
    /// The known friction, part of the nominal model: `mu=0.05[,model=coulomb|smooth,phi=2000]`.
    #[arg(long, value_name = "SPEC")]
    pub friction: Option<String>,
    #[command(flatten)]
    pub output: OutputArgs,
}

/// The summary on stdout; [`Outcome::Unexplained`] when an unexplained residual remains
/// (README, "Diagnose").
pub fn run(a: DiagnoseArgs) -> Result<Outcome> {
    // `--friction` is a sliding_friction effect (the parser's keys and ranges); the pinion's
    // tooth count only sizes a spacing error, which this effect is not
    let friction = a
        .friction
        .as_deref()
        .map(|f| gearopt::diagnose::parse_effect(&format!("sliding_friction:{f}"), 0).with_context(|| format!("--friction {f}")))
        .transpose()?;
    let opts =
        gearopt::diagnose::DiagnoseOptions { stiffness_table: a.stiffness_table, relief_order: a.relief, friction, ..Default::default() };
    let bar = Bar::new(!a.output.json, "{spinner} diagnose {bar:40} {pos}/{len} fits {elapsed_precise}");
    let summary =
        gearopt::diagnose::diagnose_with_progress(&a.dataset, a.config.as_deref(), a.output.out.as_deref(), a.output.force, &opts, &bar)?;
    // The measurement reader's warnings (ignored columns, keys, …) reach the console too.
    super::args::warn_all(&summary.warnings);
    if a.output.json {
        emit_json(&summary)?;
    } else {
        emit(&console_text(&summary))?;
        a.output.out.iter().try_for_each(|dir| emit(&format!("report: {}\n", dir.join("index.html").display())))?;
    }
    Ok(if summary.unexplained.remains { Outcome::Unexplained } else { Outcome::Done })
}

/// A parameter in the unit a person reads: lengths (`_m`) in µm below 1 mm, else mm;
/// the smooth law's φ in 1/m; scales, ratios and μ as numbers.
fn readable(name: &str, v: f64) -> (String, String) {
    if name == "phi_per_m" {
        return ("φ (smooth-law sharpness)".into(), format!("{v:.0} 1/m"));
    }
    match name.strip_suffix("_m") {
        Some(base) if v.abs() < 1e-3 => (base.replace('_', " "), format!("{:.2} µm", v * 1e6)),
        Some(base) => (base.replace('_', " "), format!("{:.3} mm", v * 1e3)),
        None if name == "mu" => ("μ".into(), format!("{v:.4}")),
        None => (name.replace('_', " "), format!("{v:.4}")),
    }
}

/// The console summary: the calibration, each named effect with its parameters in µm, mm
/// or as numbers with their 95 % intervals, the friction law, the gaps and the verdict in
/// one sentence.
fn console_text(s: &gearopt::diagnose::DiagnosisSummary) -> String {
    let mut out = format!("{}\n", s.calibration.text);
    if s.effects.is_empty() {
        out.push_str("named effects: none\n");
    }
    for e in &s.effects {
        let label =
            s.parameters.get(&e.name).and_then(|p| p.get("model")).and_then(|m| m.as_str()).map_or(String::new(), |m| format!(" ({m})"));
        let params: Vec<String> = e
            .parameters
            .iter()
            .map(|p| {
                let (name, value) = readable(&p.name, p.value);
                let iv = s.intervals.get(&e.name).and_then(|m| m.get(&p.name));
                let range = iv.and_then(|iv| Some((iv.get("lo")?.as_f64()?, iv.get("hi")?.as_f64()?)));
                match range {
                    Some((lo, hi)) => format!("{name} {value} (95 % interval {} … {})", readable(&p.name, lo).1, readable(&p.name, hi).1),
                    None => format!("{name} {value}"),
                }
            })
            .collect();
        out.push_str(&format!(
            "named: {}{label}: {}\n",
            e.name,
            if params.is_empty() { "no fitted parameter".into() } else { params.join(", ") }
        ));
    }
    if let Some(l) = &s.friction_law {
        let runner =
            l.runner_up.as_ref().zip(l.runner_up_delta_bic).map_or(String::new(), |(r, d)| format!(" (runner-up {r}, ΔBIC {d:.1})"));
        out.push_str(&format!("friction law: {}{runner}\n", l.chosen));
    }
    if let Some(o) = &s.relief_order {
        out.push_str(&format!("as built against the order ({}):\n", o.design));
        for c in &o.checks {
            out.push_str(&format!("  {}\n", c.text));
        }
    }
    out.push_str(&format!(
        "gap (RMS residual / RMS signal): nominal {:.4} → calibrated {:.4} → final {:.4}\n",
        s.gap_before, s.gap_calibrated, s.gap_after
    ));
    out.push_str(&format!("{}\n", s.adequacy.sentence));
    out
}
