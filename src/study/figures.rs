//! Figures of dynamic results, the one writer used by `gearopt simulate --out`,
//! `gearopt sweep` (through [`crate::study::Study::write_figures`]) and `gearopt paper`.
//!
//! * [`write_simulation_figures`]: time histories of one or more solutions over their
//!   output window (seed Figs. 9 and 10): per-pair and combined normal loads and friction
//!   forces, DTE, pinion LOA and OLOA bearing forces.
//! * [`write_sweep_figures`]: p-p metrics vs torque for several designs (seed Figs.
//!   11–16, plus p-p DTE).
//!
//! Files are `stem.svg` + `stem.png` via [`crate::report::save_figure`]; the stems are
//! named after the seed's figures. Axes are in [`DisplayUnits::Us`] (the paper's lb, lb-in, µin)
//! or [`DisplayUnits::Si`] ([`crate::units::DisplayUnits`]); the figure note gives the conversion.

use super::Study;
use crate::dynamics::DynamicSolution;
use crate::metrics::DynamicMetrics;
use crate::report::{save_figure, Figure, Grid, LinePlot, LineStyle, ReportError, Series};
use crate::units::{rad_s_to_rpm, DisplayUnits};
use std::path::{Path, PathBuf};

/// Line styles cycled over designs (the seed's key: solid, dashed, dash-dot, dotted).
pub const STYLES: [LineStyle; 4] = [LineStyle::Solid, LineStyle::Dashed, LineStyle::DashDot, LineStyle::Dotted];

/// Normalised time t/t_c of a solution's samples.
pub fn normalised_time(sol: &DynamicSolution) -> Vec<f64> {
    let tc = sol.mesh_period_s;
    sol.time_s.iter().map(|t| if tc > 0.0 { t / tc } else { f64::NAN }).collect()
}

/// Figure height for a grid of `rows` rows.
fn grid_size(width: u32, rows: usize, row_px: u32) -> (u32, u32) {
    (width, (80 + row_px * rows.max(1) as u32).clamp(300, 11_000))
}

fn status_note(sol: &DynamicSolution) -> Option<String> {
    if sol.time_s.is_empty() || !sol.status.is_converged() {
        Some(super::status_text(&sol.status))
    } else if sol.contact_lost {
        Some(format!("linear model predicts tension over {:.0} % of the period", 100.0 * sol.contact_loss_fraction))
    } else {
        None
    }
}

/// Write the time-history figures of `runs` (label, solution) into `dir`:
/// `fig09-tooth-loads` (for each run: normal loads N_0, N_1, ΣN and friction forces
/// F_0, F_1, ΣF over the output window) and `fig10-dte-bearing-forces` (DTE, pinion LOA
/// and OLOA bearing forces, one curve per run). `context` is appended to the titles
/// (e.g. "400 lb-in, 4875 rpm, Coulomb μ = 0.04"). Returns the files written (SVG, PNG).
pub fn write_simulation_figures(
    dir: &Path,
    runs: &[(&str, &DynamicSolution)],
    units: DisplayUnits,
    context: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    let fu = units.force_unit();
    let mut files = Vec::new();
    let mut g9 = Grid::new(format!("dynamic normal loads N_i and friction forces F_i (seed Fig. 9), {context}"), 2);
    for (name, sol) in runs {
        let t = normalised_time(sol);
        let mut pn = LinePlot::new(format!("{name}: normal load"), "t/t_c", format!("N ({fu})"))
            .with_series(Series::line("ΣN", t.clone(), units.conv_force(&sol.normal_load_total_n)).with_color(0))
            .with_series(Series::line("pair #0", t.clone(), units.conv_force(&sol.normal_load_n[0])).dotted().with_color(1))
            .with_series(Series::line("pair #1", t.clone(), units.conv_force(&sol.normal_load_n[1])).dashed().with_color(2));
        let mut pf = LinePlot::new(format!("{name}: friction force on the pinion"), "t/t_c", format!("F ({fu})"))
            .with_series(Series::line("ΣF", t.clone(), units.conv_force(&sol.friction_force_total_n)).with_color(0))
            .with_series(Series::line("pair #0", t.clone(), units.conv_force(&sol.friction_force_n[0])).dotted().with_color(1))
            .with_series(Series::line("pair #1", t, units.conv_force(&sol.friction_force_n[1])).dashed().with_color(2));
        let note = match status_note(sol) {
            Some(s) => format!("{s}; {}", units.note()),
            None => units.note(),
        };
        pn = pn.with_note(note.clone());
        pf = pf.with_note(note);
        g9 = g9.with_panel(pn).with_panel(pf);
    }
    files.extend(save_figure(&Figure::Grid(g9), &dir.join("fig09-tooth-loads"), grid_size(1200, runs.len(), 330))?);

    let lu = units.length_unit();
    let mut dte = LinePlot::new("dynamic transmission error δ(t)", "t/t_c", format!("DTE ({lu})"));
    let mut loa = LinePlot::new("pinion bearing force along the LOA, F_pbx", "t/t_c", format!("F_pbx ({fu})"));
    let mut oloa = LinePlot::new("pinion bearing force off the LOA, F_pby", "t/t_c", format!("F_pby ({fu})")).with_note(units.note());
    for (i, (name, sol)) in runs.iter().enumerate() {
        let t = normalised_time(sol);
        let style = STYLES[i % STYLES.len()];
        dte = dte.with_series(Series::line(*name, t.clone(), units.conv_length(&sol.dte_m)).with_style(style).with_color(i));
        loa = loa.with_series(Series::line(*name, t.clone(), units.conv_force(&sol.bearing_pinion_loa_n)).with_style(style).with_color(i));
        oloa = oloa.with_series(Series::line(*name, t, units.conv_force(&sol.bearing_pinion_oloa_n)).with_style(style).with_color(i));
    }
    let g10 =
        Grid::new(format!("DTE and pinion bearing forces (seed Fig. 10), {context}"), 1).with_panel(dte).with_panel(loa).with_panel(oloa);
    files.extend(save_figure(&Figure::Grid(g10), &dir.join("fig10-dte-bearing-forces"), (1000, 1100))?);
    Ok(files)
}

/// One design's metrics over the torque grid of [`write_sweep_figures`].
#[derive(Debug, Clone, Copy)]
pub struct SweepCurve<'a> {
    /// Design (curve) name.
    pub name: &'a str,
    /// Metrics at each torque (NaN metrics for a failed point).
    pub metrics: &'a [DynamicMetrics],
}

fn pp_plot(
    title: &str,
    y_label: String,
    torques: &[f64],
    curves: &[SweepCurve],
    units: DisplayUnits,
    f: &dyn Fn(&DynamicMetrics) -> f64,
) -> LinePlot {
    let x: Vec<f64> = torques.iter().map(|&t| units.torque(t)).collect();
    let mut p = LinePlot::new(title, format!("pinion torque T_p ({})", units.torque_unit()), y_label);
    for (i, c) in curves.iter().enumerate() {
        let y: Vec<f64> = c.metrics.iter().map(f).collect();
        p = p.with_series(Series::line(c.name, x.clone(), y).with_markers().with_color(i));
    }
    p
}

fn ratio_of(a: f64, b: f64) -> f64 {
    if b.is_finite() && b != 0.0 {
        a / b
    } else {
        f64::NAN
    }
}

/// Write the p-p-vs-torque figures of a sweep into `dir` (one curve per design):
/// `fig11-normal-load-pp` (ΣN), `fig12-friction-pp` (ΣF), `fig13-bearing-loa-pp` (F_pbx),
/// `fig14-bearing-oloa-pp` (F_pby), `fig15-oloa-over-loa` (F_pby/F_pbx), `sweep-dte-pp`
/// (DTE) and `fig16-force-ratios` (F_pbx/ΣN and F_pby/ΣF), each stem followed by
/// `suffix` (e.g. `-4875rpm` for one speed of a multi-speed sweep, or empty).
/// `torques_nm` must have one value per metric of each curve (shorter curves are
/// truncated). Returns the files written.
pub fn write_sweep_figures(
    dir: &Path,
    torques_nm: &[f64],
    curves: &[SweepCurve],
    units: DisplayUnits,
    context: &str,
    suffix: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    let (fu, lu) = (units.force_unit(), units.length_unit());
    let n = units.note();
    let curves: Vec<SweepCurve> =
        curves.iter().map(|c| SweepCurve { name: c.name, metrics: &c.metrics[..c.metrics.len().min(torques_nm.len())] }).collect();
    let t = &torques_nm[..torques_nm.len().min(curves.iter().map(|c| c.metrics.len()).max().unwrap_or(0))];
    type Panel<'f> = (String, String, &'static str, Box<dyn Fn(&DynamicMetrics) -> f64 + 'f>);
    let panels: [Panel; 6] = [
        (
            "combined dynamic normal load ΣN, p-p (seed Fig. 11)".into(),
            format!("p-p ΣN ({fu})"),
            "fig11-normal-load-pp",
            Box::new(|m| units.force(m.normal_load_total.pp)),
        ),
        (
            "combined dynamic friction force ΣF, p-p (seed Fig. 12)".into(),
            format!("p-p ΣF ({fu})"),
            "fig12-friction-pp",
            Box::new(|m| units.force(m.friction_force_total.pp)),
        ),
        (
            "pinion LOA bearing force F_pbx, p-p (seed Fig. 13)".into(),
            format!("p-p F_pbx ({fu})"),
            "fig13-bearing-loa-pp",
            Box::new(|m| units.force(m.bearing_pinion_loa.pp)),
        ),
        (
            "pinion OLOA bearing force F_pby, p-p (seed Fig. 14)".into(),
            format!("p-p F_pby ({fu})"),
            "fig14-bearing-oloa-pp",
            Box::new(|m| units.force(m.bearing_pinion_oloa.pp)),
        ),
        (
            "pinion bearing force ratio F_pby/F_pbx, p-p (seed Fig. 15)".into(),
            "p-p F_pby / p-p F_pbx".into(),
            "fig15-oloa-over-loa",
            Box::new(|m| ratio_of(m.bearing_pinion_oloa.pp, m.bearing_pinion_loa.pp)),
        ),
        ("dynamic transmission error, p-p".into(), format!("p-p DTE ({lu})"), "sweep-dte-pp", Box::new(|m| units.length(m.dte.pp))),
    ];
    let mut files = Vec::new();
    for (title, y, stem, f) in &panels {
        let p = pp_plot(&format!("{title}, {context}"), y.clone(), t, &curves, units, f.as_ref()).with_note(n.clone());
        files.extend(save_figure(&Figure::Line(p), &dir.join(format!("{stem}{suffix}")), (900, 600))?);
    }
    let fa = |m: &DynamicMetrics| ratio_of(m.bearing_pinion_loa.pp, m.normal_load_total.pp);
    let fb = |m: &DynamicMetrics| ratio_of(m.bearing_pinion_oloa.pp, m.friction_force_total.pp);
    let a = pp_plot("(a) p-p F_pbx / p-p ΣN", "ratio".into(), t, &curves, units, &fa);
    let b = pp_plot("(b) p-p F_pby / p-p ΣF", "ratio".into(), t, &curves, units, &fb).with_note(n);
    // consistent scales (as the seed): same y range on both panels
    let all: Vec<f64> = a.series.iter().chain(&b.series).flat_map(|s| s.y.iter().copied()).filter(|v| v.is_finite()).collect();
    let hi = all.iter().copied().fold(0.0f64, f64::max);
    let (a, b) = if hi > 0.0 { (a.with_y_range(0.0, 1.05 * hi), b.with_y_range(0.0, 1.05 * hi)) } else { (a, b) };
    let g = Grid::new(format!("pinion bearing force ratios (seed Fig. 16), {context}"), 2).with_panel(a).with_panel(b);
    files.extend(save_figure(&Figure::Grid(g), &dir.join(format!("fig16-force-ratios{suffix}")), (1300, 560))?);
    Ok(files)
}

/// (file stem, title, y label, value of the metrics) of a speed figure.
type SpeedFigure<'a> = (&'a str, &'a str, &'a str, &'a dyn Fn(&DynamicMetrics) -> f64);

/// Torques drawn as separate curves against speed; more give a torque × speed map only.
const MAX_SPEED_CURVES: usize = 10;

/// The speed figures of a multi-speed study (nothing for a single speed), from converged
/// points only (a point without a stable steady state is a gap): `sweep-speed-dte` and
/// `sweep-speed-bearing-oloa`, one panel per design with one curve per torque (up to
/// [`MAX_SPEED_CURVES`] torques), and `sweep-speed-map-{design}`, p-p DTE over torque ×
/// speed, when there are several torques.
pub fn write_speed_figure(dir: &Path, study: &Study) -> Result<Vec<PathBuf>, ReportError> {
    if study.speeds_rad_s.len() < 2 {
        return Ok(vec![]);
    }
    let rpm: Vec<f64> = study.speeds_rad_s.iter().map(|&w| rad_s_to_rpm(w)).collect();
    let value = |d: usize, t: usize, f: &dyn Fn(&DynamicMetrics) -> f64| -> Vec<f64> {
        study.speed_curve(d, t).iter().map(|p| f(&p.converged_metrics())).collect()
    };
    let mut files = Vec::new();
    let figures: [SpeedFigure; 2] = [
        ("sweep-speed-dte", "p-p DTE vs speed", "p-p DTE (µm)", &|m| m.dte.pp * 1e6),
        ("sweep-speed-bearing-oloa", "p-p pinion OLOA bearing force F_pby vs speed", "p-p F_pby (N)", &|m| m.bearing_pinion_oloa.pp),
    ];
    if study.torques_nm.len() <= MAX_SPEED_CURVES {
        for (stem, title, y_label, f) in figures {
            let mut g = Grid::new(format!("{title}, one curve per pinion torque"), 2.min(study.designs.len()));
            for (d, design) in study.designs.iter().enumerate() {
                let mut p = LinePlot::new(design.name.clone(), "pinion speed (rpm)", y_label);
                for (t, &tq) in study.torques_nm.iter().enumerate() {
                    p = p.with_series(Series::line(format!("{tq:.1} N·m"), rpm.clone(), value(d, t, f)).with_color(t));
                }
                g = g.with_panel(p);
            }
            let rows = study.designs.len().div_ceil(2) as u32;
            files.extend(save_figure(&Figure::Grid(g), &dir.join(stem), (1200, 120 + 420 * rows))?);
        }
    }
    if study.torques_nm.len() >= 2 {
        for (d, design) in study.designs.iter().enumerate() {
            let z: Vec<Vec<f64>> = (0..study.torques_nm.len()).map(|t| value(d, t, &|m| m.dte.pp * 1e6)).collect();
            let map = crate::report::HeatMap::new(
                format!("p-p DTE over torque and speed, {} design", design.name),
                "pinion speed (rpm)",
                "pinion torque (N·m)",
                "p-p DTE (µm)",
                rpm.clone(),
                study.torques_nm.clone(),
                z,
            );
            files.extend(save_figure(&Figure::Heat(map), &dir.join(format!("sweep-speed-map-{}", design.name)), (900, 600))?);
        }
    }
    Ok(files)
}

impl Study {
    /// The sweep figures of the study: Figs. 11–16 and p-p DTE vs torque at each of the
    /// first three speeds (stems suffixed with the speed, e.g. `fig14-bearing-oloa-pp-4875rpm`),
    /// and the speed figures when there are several speeds. Axes in the config's units; a point without a
    /// stable steady state is a gap, not a value.
    pub fn write_figures(&self, dir: &Path) -> Result<Vec<PathBuf>, ReportError> {
        let mut files = Vec::new();
        let names: Vec<&str> = self.designs.iter().map(|d| d.name.as_str()).collect();
        for s in 0..self.speeds_rad_s.len().min(3) {
            let metrics: Vec<Vec<DynamicMetrics>> =
                (0..names.len()).map(|d| self.torque_curve(d, s).iter().map(|p| p.converged_metrics()).collect()).collect();
            let curves: Vec<SweepCurve> = names.iter().zip(&metrics).map(|(n, m)| SweepCurve { name: n, metrics: m }).collect();
            let rpm = rad_s_to_rpm(self.speeds_rad_s[s]);
            let context = format!("{rpm:.0} rpm, {} friction", self.friction.name());
            files.extend(write_sweep_figures(dir, &self.torques_nm, &curves, self.units, &context, &format!("-{rpm:.0}rpm"))?);
        }
        files.extend(write_speed_figure(dir, self)?);
        Ok(files)
    }
}
