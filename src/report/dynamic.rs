//! Figures of a dynamic sweep over designs, torques and speeds (`gearopt sweep`); the
//! single-run figures of `simulate --out` are the paper's (`paper::figures`).

use super::{save_figure, save_figure_default, Figure, Grid, LinePlot, ReportError, Series};
use crate::analysis::SweepRow;
use std::path::{Path, PathBuf};

/// p-p metrics vs torque per design (seed Figs. 11–16) and, when the sweep has several
/// speeds, p-p DTE vs speed. Files `sweep-*.{svg,png}`.
pub fn write_sweep_figures(dir: &Path, rows: &[SweepRow]) -> Result<Vec<PathBuf>, ReportError> {
    let mut designs: Vec<&str> = Vec::new();
    for r in rows {
        if !designs.contains(&r.design.as_str()) {
            designs.push(&r.design);
        }
    }
    let mut speeds: Vec<f64> = rows.iter().map(|r| r.speed_rpm).collect();
    speeds.sort_by(f64::total_cmp);
    speeds.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut files = Vec::new();
    type Metric = (&'static str, &'static str, fn(&SweepRow) -> f64);
    let metrics: [Metric; 6] = [
        ("p-p ΣN (seed Fig. 11)", "p-p ΣN (N)", |r| r.normal_load_pp_n),
        ("p-p ΣF (seed Fig. 12)", "p-p ΣF (N)", |r| r.friction_force_pp_n),
        ("p-p LOA bearing force (seed Fig. 13)", "p-p F_LOA (N)", |r| r.bearing_loa_pp_n),
        ("p-p OLOA bearing force (seed Fig. 14)", "p-p F_OLOA (N)", |r| r.bearing_oloa_pp_n),
        ("F_OLOA/F_LOA (seed Fig. 15)", "p-p ratio (–)", |r| r.bearing_oloa_pp_n / r.bearing_loa_pp_n),
        ("p-p DTE", "p-p DTE (µm)", |r| r.dte_pp_m * 1e6),
    ];
    for &speed in speeds.iter().take(3) {
        let mut g = Grid::new(format!("dynamic sweep at {speed:.0} rpm"), 2);
        for (title, y, f) in metrics {
            let mut p = LinePlot::new(title, "pinion torque T_p (N·m)", y);
            for d in &designs {
                let sel: Vec<&SweepRow> = rows.iter().filter(|r| r.design == *d && (r.speed_rpm - speed).abs() < 1e-9).collect();
                p = p.with_series(
                    Series::line(*d, sel.iter().map(|r| r.torque_nm).collect(), sel.iter().map(|r| f(r)).collect()).with_markers(),
                );
            }
            g = g.with_panel(p);
        }
        files.extend(save_figure(&Figure::Grid(g), &dir.join(format!("sweep-torque-{speed:.0}rpm")), (1200, 1200))?);
    }
    if speeds.len() > 1 {
        let mut torques: Vec<f64> = rows.iter().map(|r| r.torque_nm).collect();
        torques.sort_by(f64::total_cmp);
        torques.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let t0 = torques[torques.len() / 2];
        let mut p = LinePlot::new(format!("p-p DTE vs speed at {t0:.1} N·m"), "pinion speed (rpm)", "p-p DTE (µm)");
        for d in &designs {
            let sel: Vec<&SweepRow> = rows.iter().filter(|r| r.design == *d && (r.torque_nm - t0).abs() < 1e-9).collect();
            p = p.with_series(Series::line(*d, sel.iter().map(|r| r.speed_rpm).collect(), sel.iter().map(|r| r.dte_pp_m * 1e6).collect()));
        }
        files.extend(save_figure_default(&Figure::Line(p), &dir.join("sweep-speed-dte"))?);
    }
    Ok(files)
}
