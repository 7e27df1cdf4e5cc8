//! Figures of dynamic results, reusable by `gearopt simulate --out`, `gearopt sweep`
//! and `gearopt paper`.
//!
//! * [`write_simulation_figures`]: time histories of one or more solutions over their
//!   output window (seed Figs. 9 and 10): per-pair and combined normal loads and friction
//!   forces, DTE, pinion LOA and OLOA bearing forces.
//! * [`write_sweep_figures`]: p-p metrics vs torque for several designs (seed Figs.
//!   11–16, plus p-p DTE).
//!
//! Files are `stem.svg` + `stem.png` via [`crate::report::save_figure`]; the stems are
//! named after the seed's figures. Axes are in [`Units::Us`] (the paper's lb, lb-in, µin)
//! or [`Units::Si`]; the figure note gives the conversion.

use crate::dynamics::{DynamicSolution, DynamicsError, SweepPoint};
use crate::metrics::DynamicMetrics;
use crate::report::{save_figure, Figure, Grid, LinePlot, LineStyle, ReportError, Series};
use crate::units::us::{M_PER_UIN, NM_PER_LBIN, N_PER_LBF};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Units of the figure axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Units {
    /// The paper's units: lb, lb-in, µin.
    Us,
    /// SI: N, N·m, µm.
    Si,
}

impl Units {
    /// Force (N) in display units.
    pub fn force(self, n: f64) -> f64 {
        match self {
            Units::Us => n / N_PER_LBF,
            Units::Si => n,
        }
    }
    /// Force unit label.
    pub fn force_unit(self) -> &'static str {
        match self {
            Units::Us => "lb",
            Units::Si => "N",
        }
    }
    /// Small length (m) in display units (µin or µm).
    pub fn length(self, m: f64) -> f64 {
        match self {
            Units::Us => m / M_PER_UIN,
            Units::Si => m * 1e6,
        }
    }
    /// Small length unit label.
    pub fn length_unit(self) -> &'static str {
        match self {
            Units::Us => "µin",
            Units::Si => "µm",
        }
    }
    /// Torque (N·m) in display units.
    pub fn torque(self, nm: f64) -> f64 {
        match self {
            Units::Us => nm / NM_PER_LBIN,
            Units::Si => nm,
        }
    }
    /// Torque unit label.
    pub fn torque_unit(self) -> &'static str {
        match self {
            Units::Us => "lb-in",
            Units::Si => "N·m",
        }
    }
    /// Conversion note for the figure.
    pub fn note(self) -> String {
        match self {
            Units::Us => format!("SI: 1 lb = {:.4} N, 1 lb-in = {:.4} N·m, 1 µin = {:.4} µm", N_PER_LBF, NM_PER_LBIN, M_PER_UIN * 1e6),
            Units::Si => {
                format!("US: 1 N = {:.4} lb, 1 N·m = {:.3} lb-in, 1 µm = {:.2} µin", 1.0 / N_PER_LBF, 1.0 / NM_PER_LBIN, 1e-6 / M_PER_UIN)
            }
        }
    }
    fn conv_force(self, v: &[f64]) -> Vec<f64> {
        v.iter().map(|&x| self.force(x)).collect()
    }
    fn conv_length(self, v: &[f64]) -> Vec<f64> {
        v.iter().map(|&x| self.length(x)).collect()
    }
}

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
    if sol.time_s.is_empty() {
        Some(format!("no periodic solution: {:?}", sol.status))
    } else if !sol.status.is_converged() {
        Some(format!("steady state not stable: {:?}", sol.status))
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
    units: Units,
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

/// Metrics of a [`crate::dynamics::sweep_metrics`] result, NaN for an error or a
/// steady state that is not stable (so the figures skip it).
pub fn metrics_or_nan(points: &[Result<SweepPoint, DynamicsError>]) -> Vec<DynamicMetrics> {
    points
        .iter()
        .map(|p| match p {
            Ok(p) if p.status.is_converged() => p.metrics.clone(),
            _ => DynamicMetrics::nan(),
        })
        .collect()
}

fn pp_plot(
    title: &str,
    y_label: String,
    torques: &[f64],
    curves: &[SweepCurve],
    units: Units,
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
/// `fig14-bearing-oloa-pp` (F_pby), `fig15-oloa-over-loa` (F_pby/F_pbx), `fig16-force-ratios`
/// (F_pbx/ΣN and F_pby/ΣF) and `sweep-dte-pp` (DTE). `torques_nm` must have one value per
/// metric of each curve (shorter curves are truncated). Returns the files written.
pub fn write_sweep_figures(
    dir: &Path,
    torques_nm: &[f64],
    curves: &[SweepCurve],
    units: Units,
    context: &str,
) -> Result<Vec<PathBuf>, ReportError> {
    let fu = units.force_unit();
    let n = units.note();
    let curves: Vec<SweepCurve> =
        curves.iter().map(|c| SweepCurve { name: c.name, metrics: &c.metrics[..c.metrics.len().min(torques_nm.len())] }).collect();
    let t = &torques_nm[..torques_nm.len().min(curves.iter().map(|c| c.metrics.len()).max().unwrap_or(0))];
    let mut files = Vec::new();
    let mut save = |p: LinePlot, stem: &str| -> Result<(), ReportError> {
        files.extend(save_figure(&Figure::Line(p), &dir.join(stem), (900, 600))?);
        Ok(())
    };
    let f = |m: &DynamicMetrics| units.force(m.normal_load_total.pp);
    save(
        pp_plot(
            &format!("combined dynamic normal load ΣN, p-p (seed Fig. 11), {context}"),
            format!("p-p ΣN ({fu})"),
            t,
            &curves,
            units,
            &f,
        )
        .with_note(n.clone()),
        "fig11-normal-load-pp",
    )?;
    let f = |m: &DynamicMetrics| units.force(m.friction_force_total.pp);
    save(
        pp_plot(
            &format!("combined dynamic friction force ΣF, p-p (seed Fig. 12), {context}"),
            format!("p-p ΣF ({fu})"),
            t,
            &curves,
            units,
            &f,
        )
        .with_note(n.clone()),
        "fig12-friction-pp",
    )?;
    let f = |m: &DynamicMetrics| units.force(m.bearing_pinion_loa.pp);
    save(
        pp_plot(
            &format!("pinion LOA bearing force F_pbx, p-p (seed Fig. 13), {context}"),
            format!("p-p F_pbx ({fu})"),
            t,
            &curves,
            units,
            &f,
        )
        .with_note(n.clone()),
        "fig13-bearing-loa-pp",
    )?;
    let f = |m: &DynamicMetrics| units.force(m.bearing_pinion_oloa.pp);
    save(
        pp_plot(
            &format!("pinion OLOA bearing force F_pby, p-p (seed Fig. 14), {context}"),
            format!("p-p F_pby ({fu})"),
            t,
            &curves,
            units,
            &f,
        )
        .with_note(n.clone()),
        "fig14-bearing-oloa-pp",
    )?;
    let f = |m: &DynamicMetrics| ratio_of(m.bearing_pinion_oloa.pp, m.bearing_pinion_loa.pp);
    save(
        pp_plot(
            &format!("pinion bearing force ratio F_pby/F_pbx, p-p (seed Fig. 15), {context}"),
            "p-p F_pby / p-p F_pbx".into(),
            t,
            &curves,
            units,
            &f,
        )
        .with_note(n.clone()),
        "fig15-oloa-over-loa",
    )?;
    let f = |m: &DynamicMetrics| units.length(m.dte.pp);
    save(
        pp_plot(
            &format!("dynamic transmission error, p-p, {context}"),
            format!("p-p DTE ({})", units.length_unit()),
            t,
            &curves,
            units,
            &f,
        )
        .with_note(n.clone()),
        "sweep-dte-pp",
    )?;
    let fa = |m: &DynamicMetrics| ratio_of(m.bearing_pinion_loa.pp, m.normal_load_total.pp);
    let fb = |m: &DynamicMetrics| ratio_of(m.bearing_pinion_oloa.pp, m.friction_force_total.pp);
    let a = pp_plot("(a) p-p F_pbx / p-p ΣN", "ratio".into(), t, &curves, units, &fa);
    let b = pp_plot("(b) p-p F_pby / p-p ΣF", "ratio".into(), t, &curves, units, &fb).with_note(n);
    // consistent scales (as the seed): same y range on both panels
    let all: Vec<f64> = a.series.iter().chain(&b.series).flat_map(|s| s.y.iter().copied()).filter(|v| v.is_finite()).collect();
    let hi = all.iter().copied().fold(0.0f64, f64::max);
    let (a, b) = if hi > 0.0 { (a.with_y_range(0.0, 1.05 * hi), b.with_y_range(0.0, 1.05 * hi)) } else { (a, b) };
    let g = Grid::new(format!("pinion bearing force ratios (seed Fig. 16), {context}"), 2).with_panel(a).with_panel(b);
    files.extend(save_figure(&Figure::Grid(g), &dir.join("fig16-force-ratios"), (1300, 560))?);
    Ok(files)
}
