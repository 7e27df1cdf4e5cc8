//! The optimizer's results object ([`Summary`]) and its report folder: figures (SVG +
//! PNG), `summary.json`, `evaluations.csv`, `report.md` and a self-contained
//! `index.html`, written into a [`StagedDir`] so the folder appears whole or not at all.

use super::profile::{chart_csv, chart_figure, profile_chart, round_to, ProfileChart};
use super::{write_log_csv, OptimizeResult};
use crate::geometry::relief::{Classical, ReliefDesign, ToothRelief};
use crate::model::PairModel;
use crate::objective::{mean_amount, ConstraintCheck, Evaluation, Evaluator, Metric, Reference, Status};
use crate::report::{save_figure_default, write_atomic, Figure, Grid, HeatMap, LinePlot, Page, ReportError, Series, StagedDir};
use crate::study::PointResult;
use crate::units::{rad_s_to_rpm, DisplayUnits};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

mod figures;
mod text;
mod types;

pub use figures::*;
use text::*;
pub use types::*;

/// The name of a relief shape as the files write it (`linear`, `parabolic`).
pub(crate) fn shape_name(s: crate::geometry::relief::Shape) -> &'static str {
    match s {
        crate::geometry::relief::Shape::Linear => "linear",
        crate::geometry::relief::Shape::Parabolic => "parabolic",
    }
}

/// The units the config is written in: its report's text and figures follow them (issue 26
/// item 6); the JSON and CSV files stay SI.
fn units(ev: &Evaluator) -> DisplayUnits {
    ev.model.config.units
}

fn f(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "–".into()
    }
}

fn design_table(summary: &Summary, ev: &Evaluator) -> (Vec<String>, Vec<Vec<String>>) {
    let u = units(ev);
    let (a, l, n) = (u.length_unit(), u.big_unit(), u.force_unit());
    let mut headers: Vec<String> =
        vec!["design".into(), format!("amount p/g ({a})"), format!("length p/g ({l})"), "start roll angle p/g (deg)".into()];
    for t in &ev.spec.terms {
        headers.push(format!("{} / ref (w = {})", t.metric.name(), t.weight));
    }
    headers.extend([
        format!("mean p-p LOA ({n})"),
        format!("mean p-p OLOA ({n})"),
        format!("mean p-p STE ({a})"),
        format!("p-p STE at largest duty torque ({a})"),
        format!("p-p STE at design load ({a})"),
        format!("mean p-p DTE ({a})"),
        "friction loss (W)".into(),
        "objective J".into(),
        "worst J (band)".into(),
        "status".into(),
    ]);
    let rows = summary
        .designs
        .iter()
        .map(|r| {
            let pg = |g: &dyn Fn(&ToothOut) -> String, none: &str| {
                let v = |t: &Option<ToothOut>| t.as_ref().map_or(none.into(), g);
                format!("{} / {}", v(&r.design.pinion), v(&r.design.gear))
            };
            let mut row = vec![
                if r.recommended { format!("{} (recommended)", r.design.name) } else { r.design.name.clone() },
                pg(&|t| u.small_cell(t.amount_m, 2), "0"),
                pg(&|t| u.mm_cell(t.length_m, 3), "0"),
                pg(&|t| f(t.start_roll_angle_deg, 2), "–"),
            ];
            for t in &ev.spec.terms {
                row.push(f(r.terms.get(t.metric.name()).copied().unwrap_or(f64::NAN), 4));
            }
            let m = |k: &str| r.means_si.get(k).copied().unwrap_or(f64::NAN);
            row.extend([
                u.force_cell(m("loa_pp"), 1),
                u.force_cell(m("oloa_pp"), 1),
                u.small_cell(m("ste_pp"), 3),
                u.small_cell(r.ste_pp_at_peak_m, 3),
                u.small_cell(r.ste_pp_at_design_load_m, 3),
                u.small_cell(m("dte_pp"), 3),
                f(m("power_loss"), 2),
                f(r.objective, 4),
                f(r.worst_objective, 4),
                r.status.clone(),
            ]);
            row
        })
        .collect();
    (headers, rows)
}

/// Write the report folder: figures, `summary.json`, `evaluations.csv`, `report.md`,
/// `index.html`; all into `staged` (commit is the caller's).
pub fn write_report(
    ev: &Evaluator,
    result: &OptimizeResult,
    summary: &Summary,
    evals: &[Evaluation],
    staged: &StagedDir,
) -> Result<Vec<PathBuf>, ReportError> {
    let dir = staged.path();
    let mut figs = figures(ev, result, summary, evals, dir)?;
    if let Some(f) = &summary.face_load {
        figs.push(write_face_load_figure(f, dir, units(ev))?);
    }
    write_data_files(ev, result, summary, dir)?;
    let page = report_page(ev, summary, &figs);
    let html = page.to_html(dir)?;
    write_atomic(&dir.join("report.md"), page.to_markdown().as_bytes())?;
    write_atomic(&dir.join("index.html"), html.as_bytes())?;
    let mut files = vec![
        dir.join("summary.json"),
        dir.join("evaluations.csv"),
        dir.join("profile-chart.csv"),
        dir.join("report.md"),
        dir.join("index.html"),
    ];
    if summary.face_load.is_some() {
        files.push(dir.join("face-load.csv"));
    }
    for (stem, _) in &figs {
        files.push(dir.join(format!("{stem}.svg")));
        files.push(dir.join(format!("{stem}.png")));
    }
    Ok(files)
}

/// `profile-chart.csv`, `summary.json` and `evaluations.csv` into `dir`.
fn write_data_files(ev: &Evaluator, result: &OptimizeResult, summary: &Summary, dir: &Path) -> Result<(), ReportError> {
    let pcsv = chart_csv(ev.model.pair(), &summary.manufacturing.chart)
        .map_err(|e| ReportError::Render { path: dir.join("profile-chart.csv"), message: e.to_string() })?;
    write_atomic(&dir.join("profile-chart.csv"), &pcsv)?;
    let json = serde_json::to_string_pretty(summary)
        .map_err(|e| ReportError::Render { path: dir.join("summary.json"), message: e.to_string() })?;
    write_atomic(&dir.join("summary.json"), (json + "\n").as_bytes())?;
    let csv = write_log_csv(result).map_err(|e| ReportError::Render { path: dir.join("evaluations.csv"), message: e.to_string() })?;
    write_atomic(&dir.join("evaluations.csv"), &csv)?;
    Ok(())
}

/// The report page (`report.md`, `index.html`) with the figures `figs` (stem, caption).
fn report_page(ev: &Evaluator, summary: &Summary, figs: &[(String, String)]) -> Page {
    let spec = &ev.spec;
    let model = ev.model;
    let (speeds, sw) = ev.speeds();
    let mut page = Page::new(format!("Tip-relief optimization: {} on {}", spec.name, model.config.name));
    if !summary.any_feasible {
        page = page.heading(2, "No feasible design").paragraph(summary.recommendation.clone());
    }
    page = page
        .paragraph(format!(
            "{} Pair `{}` ({}), objective file `{}`, friction model {}, relief shape {} ({} pinion and gear), {} evaluations of {} static + dynamic analyses each.",
            spec.description.clone().unwrap_or_default(),
            model.config.name,
            model.config.path.display(),
            spec.path.display(),
            ev.friction.name(),
            shape_name(spec.shape),
            match spec.coupling { crate::objective::Coupling::Together => "same relief on", crate::objective::Coupling::Separate => "separate reliefs of" },
            summary.evaluations,
            summary.analyses_per_evaluation
        ))
        .heading(2, if summary.any_feasible { "Recommendation" } else { "Least-violating design" })
        .paragraph(summary.recommendation.clone())
        .assumed(&summary.assumed);
    if let Some(r) = &summary.near_optimal {
        page = region_section(page, r, &summary.optimum_at_bound, units(ev));
    }
    if !summary.constraints.is_empty() {
        page = page.heading(2, "Constraints").table(
            vec!["constraint".into(), "quantity".into(), "comparison (SI)".into()],
            summary.constraints.iter().map(|c| vec![c.key.clone(), c.quantity.clone(), c.comparison()]).collect(),
        );
    }
    let u = units(ev);
    let (mh, mrows) = manufacturing_table(&summary.manufacturing, u);
    page = page.heading(2, "Manufacturing recommendation").table(mh, mrows).paragraph(manufacturing_text(ev, &summary.manufacturing));
    page = page.heading(2, "Designs");
    let (h, rows) = design_table(summary, ev);
    page = page.table(h, rows).paragraph(format!(
        "Amounts at the tip, roll lengths along the line of action from the tip, start roll angle of the relief on each gear. {} Means are duty-cycle weighted; forces are the pinion bearing's; STE from the static model.",
        summary.normalisation
    ));
    // the torques in both systems, the config's first
    let (si, us) = (|t: f64| f(t, 2), |t: f64| f(DisplayUnits::Us.torque(t), 0));
    type Cell<'a> = &'a dyn Fn(f64) -> String;
    let (cols, first, second): (Vec<String>, Cell, Cell) = match u {
        DisplayUnits::Si => (vec!["pinion torque (N·m)".into(), "pinion torque (lb-in)".into()], &si, &us),
        DisplayUnits::Us => (vec!["pinion torque (lb-in)".into(), "pinion torque (N·m)".into()], &us, &si),
    };
    page = page.heading(2, "Duty cycle").table(
        cols.into_iter().chain(["weight (–)".to_string()]).collect(),
        spec.torques_nm.iter().zip(&spec.torque_weights).map(|(t, w)| vec![first(*t), second(*t), f(*w, 4)]).collect(),
    );
    page = page.paragraph(format!(
        "Speeds: {}. Design box: amount {}, length {}{}.{}",
        speeds.iter().zip(&sw).map(|(s, w)| format!("{:.0} rpm (weight {:.3})", rad_s_to_rpm(*s), w)).collect::<Vec<_>>().join(", "),
        u.small_range_text(spec.bounds.amount_m.0, Some(spec.bounds.amount_m.1), 2),
        u.mm_range_text(spec.bounds.length_m.0, Some(spec.bounds.length_m.1), 3),
        spec.bounds
            .crowning_m
            .map_or(String::new(), |(c0, c1)| format!(", lead crowning {} (both gears)", u.small_range_text(c0, Some(c1), 2))),
        spec.robust.map_or(String::new(), |r| format!(" Robustness: {}.", band_text(&r, u)))
    ));
    if !summary.band_spread.is_empty() {
        page = page.heading(2, "Spread over the tolerance band").table(
            ["quantity", "nominal", "smallest over the band", "largest over the band"].iter().map(|s| s.to_string()).collect(),
            summary.band_spread.iter().map(|b| vec![b.quantity.clone(), f(b.nominal, 4), f(b.min, 4), f(b.max, 4)]).collect(),
        );
        page = page.paragraph(format!(
            "The {} design with pinion and gear deviating independently over the band ({}). Terms are duty-cycle means in the unit shown; constraints are checked at every band point.",
            summary.recommended.clone().or(summary.least_violating.clone()).unwrap_or_default(),
            spec.robust.map_or(String::new(), |r| band_text(&r, u))
        ));
    }
    page = page.heading(2, "Defaults and warnings").paragraph(defaults_text(summary, spec));
    page = page.heading(2, "Figures");
    for (stem, cap) in figs {
        page = page.figure(stem, cap);
    }
    page.heading(2, "Files").paragraph(
        "summary.json (this report's numbers in SI; its text fields in the config's units), evaluations.csv (every evaluation: design in µm and mm, every term normalised and as a duty-cycle mean in SI units, objective, cost, status), profile-chart.csv (the K-chart per gear: roll angle, diameter, deviation from the involute and tolerance band, SI), and the figures as SVG and PNG.",
    )
}

/// The near-optimal regions as a table (report section "Near-optimal region").
fn region_section(page: Page, r: &crate::optimize::NearOptimal, at_bound: &[String], u: DisplayUnits) -> Page {
    let (a, l) = (format!("amount ({})", u.length_unit()), format!("roll length ({})", u.big_unit()));
    let headers = ["within", "J up to", &a, &l, "designs", "islands", "bounds reached"];
    let rows = r
        .regions
        .iter()
        .map(|g| {
            vec![
                format!("{:.0} % of J*", 100.0 * g.tolerance),
                format!("{:.5}", g.threshold),
                format!("{} … {}", u.small_cell(g.amount_m.0, 2), u.small_cell(g.amount_m.1, 2)),
                format!("{} … {}", u.mm_cell(g.length_m.0, 3), u.mm_cell(g.length_m.1, 3)),
                g.designs.to_string(),
                g.islands.to_string(),
                if g.bounds_reached.is_empty() { "none".into() } else { g.bounds_reached.join(", ") },
            ]
        })
        .collect();
    page.heading(2, "Near-optimal region").table(headers.iter().map(|h| h.to_string()).collect(), rows).paragraph(format!(
        "Every design evaluated with J ≤ (1 + δ) J*, J* = {:.5} at {} over {} (design bounds the optimum sits on: {}). The ranges are the envelopes of those designs on a lattice of {} × {} ({} lattice designs{}); a region that is a curved valley does not fill its envelope. The recommended design, {} over {} (J = {:.5}), is the 1 % design furthest from the region's boundary and the design bounds ({:.2} manufacturing tolerances).",
        r.best_objective,
        u.small_text(r.best_amount_m, 2),
        u.mm_text(r.best_length_m, 3),
        if at_bound.is_empty() { "none".into() } else { at_bound.join(", ") },
        u.small_text(r.step_m.0, 2),
        u.mm_text(r.step_m.1, 3),
        r.lattice_designs,
        if r.complete { ", every region bracketed" } else { ", stopped at the design budget" },
        u.small_text(r.pick.amount_m, 2),
        u.mm_text(r.pick.length_m, 3),
        r.pick.objective,
        r.pick.clearance
    ))
}

/// One row of the band spread: a quantity at the nominal design and its range over the band.
#[derive(Debug, Clone, Serialize)]
pub struct BandSpread {
    /// What (with its unit).
    pub quantity: String,
    /// Value at the nominal design.
    pub nominal: f64,
    /// Smallest over the band.
    pub min: f64,
    /// Largest over the band.
    pub max: f64,
}

/// The spread of J, of every weighted term (normalised) and of every metric (display unit)
/// over the tolerance band of evaluation `e` (empty without a band).
fn band_spread(ev: &Evaluator, e: &Evaluation) -> Vec<BandSpread> {
    if e.band.is_empty() {
        return Vec::new();
    }
    let range = |f: &dyn Fn(&crate::objective::BandSample) -> f64| {
        e.band.iter().map(f).filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)))
    };
    let (lo, hi) = range(&|b| if b.objective < crate::objective::FAILED_COST { b.objective } else { f64::NAN });
    let mut v = vec![BandSpread { quantity: "objective J (–)".into(), nominal: e.nominal_objective, min: lo, max: hi }];
    for t in &ev.spec.terms {
        let i = t.metric.index();
        let (lo, hi) = range(&|b| b.terms[i].normalised);
        v.push(BandSpread { quantity: format!("{} / reference (–)", t.metric.name()), nominal: e.terms[i].normalised, min: lo, max: hi });
    }
    for m in Metric::ALL {
        let (i, k) = (m.index(), m.display_factor());
        let (lo, hi) = range(&|b| b.terms[i].mean_si * k);
        if e.terms[i].mean_si.is_finite() {
            v.push(BandSpread { quantity: format!("mean {}", m.label()), nominal: e.terms[i].mean_si * k, min: lo, max: hi });
        }
    }
    for (i, c) in ev.spec.constraints.iter().enumerate() {
        let (lo, hi) = range(&|b| b.constraints[i]);
        let nominal = ev.constraint_value(c, &e.design, &e.points);
        v.push(BandSpread { quantity: format!("{} ({}, {})", c.key, c.describe(&ev.spec), c.unit()), nominal, min: lo, max: hi });
    }
    v
}
