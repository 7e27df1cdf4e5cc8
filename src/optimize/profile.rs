//! The manufacturing-ready recommendation: the profile chart (K-chart) of each gear's tip
//! relief, the start-of-modification diameter and roll angle, the amount at the tip, the
//! tolerance band and the recommendation rounded to the objective's `[manufacturing]`
//! resolution. Written as `profile-chart.csv`, `.svg` and `.png`.
//!
//! Geometry (all through [`GearPair`]'s own conversions): a pinion relief of roll length L
//! starts at the LOA position s = Z − L (it acts towards D, the pinion tip), a gear relief
//! at s = L (towards A, the gear tip). The roll angle is ξ_p = (L_XA + s)/r_bp,
//! ξ_g = (L_YA − s)/r_bg, the diameter of that involute point d = 2 r_b √(1 + ξ²). The
//! deviation from the involute is the relief separation of the tooth (along the profile
//! normal, which is the line of action): 0 before the start,
//! −Δ·(u/L)^n after it, u = r_b |ξ − ξ_start| (n = 1 linear, 2 parabolic). K-chart
//! convention (ISO 21771 / ISO 1328-1 profile diagrams): material removed is negative.
//! The tolerance band is the envelope of the four designs amount ± tolerance × start ±
//! roll-length tolerance.

use crate::geometry::relief::{ReliefDesign, Shape, ToothRelief};
use crate::geometry::GearPair;
use crate::objective::Manufacturing;
use crate::report::{Grid, LinePlot, Series};
use crate::units::{us, DisplayUnits};
use serde::Serialize;

/// Points of each curve of the chart, from the start of active profile to the tip.
const CHART_POINTS: usize = 121;

/// The rounded recommendation for one gear.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RoundedTooth {
    /// Amount at the tip, rounded to `amount_resolution_m` (m).
    pub amount_m: f64,
    /// Start-of-modification diameter, rounded to `diameter_resolution_m` (m).
    pub start_diameter_m: f64,
    /// The roll length along the LOA that the rounded diameter gives (m).
    pub length_m: f64,
    /// Roll angle of the rounded start (deg).
    pub start_roll_angle_deg: f64,
}

/// One gear's manufacturing data.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToothProfile {
    /// `pinion` or `gear`.
    pub gear: &'static str,
    /// Relief shape (`linear`, `parabolic`).
    pub shape: Shape,
    /// Amount at the tip (m).
    pub amount_m: f64,
    /// Roll length along the LOA from the tip (m).
    pub length_m: f64,
    /// Start-of-modification diameter (m).
    pub start_diameter_m: f64,
    /// Roll angle of the start of modification (rad).
    pub start_roll_angle_rad: f64,
    /// Roll angle of the start of modification (deg).
    pub start_roll_angle_deg: f64,
    /// Diameter of the end of active profile (the tip contact point) (m).
    pub tip_diameter_m: f64,
    /// Roll angle at the end of active profile (deg).
    pub tip_roll_angle_deg: f64,
    /// Diameter of the start of active profile (m).
    pub sap_diameter_m: f64,
    /// Roll angle at the start of active profile (deg).
    pub sap_roll_angle_deg: f64,
    /// ± amount tolerance of the band (m).
    pub amount_tolerance_m: f64,
    /// ± roll-length tolerance of the band (m).
    pub length_tolerance_m: f64,
    /// Start-of-modification diameter over the band: (smallest, largest) (m).
    pub start_diameter_band_m: (f64, f64),
    /// The recommendation rounded to the manufacturing resolution.
    pub rounded: RoundedTooth,
}

/// The profile chart of a design: one entry per relieved gear, and the resolution used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProfileChart {
    /// Name of the design charted.
    pub design: String,
    /// Amount resolution (m).
    pub amount_resolution_m: f64,
    /// Diameter resolution (m).
    pub diameter_resolution_m: f64,
    /// The relieved gears.
    pub teeth: Vec<ToothProfile>,
}

/// LOA position of a gear's relief start and its roll-angle/diameter conversions.
struct Side<'p> {
    pair: &'p GearPair,
    pinion: bool,
}

impl Side<'_> {
    /// LOA position of the start of a relief of roll length `l`.
    fn start_s(&self, l: f64) -> f64 {
        if self.pinion {
            self.pair.path_length_m - l
        } else {
            l
        }
    }
    /// Roll length of a relief starting at position s.
    fn length_of(&self, s: f64) -> f64 {
        if self.pinion {
            self.pair.path_length_m - s
        } else {
            s
        }
    }
    fn roll(&self, s: f64) -> f64 {
        if self.pinion {
            self.pair.pinion_roll_angle(s)
        } else {
            self.pair.gear_roll_angle(s)
        }
    }
    fn radius(&self, s: f64) -> f64 {
        if self.pinion {
            self.pair.pinion_radius_at(s)
        } else {
            self.pair.gear_radius_at(s)
        }
    }
    fn s_at_radius(&self, r: f64) -> f64 {
        if self.pinion {
            self.pair.pinion_s_at_radius(r)
        } else {
            self.pair.gear_s_at_radius(r)
        }
    }
    /// LOA positions of the start (SAP) and end (tip) of this gear's active profile.
    fn active(&self) -> (f64, f64) {
        if self.pinion {
            (0.0, self.pair.path_length_m)
        } else {
            (self.pair.path_length_m, 0.0)
        }
    }
    /// Deviation from the involute (m, negative = removed) at s of relief `r`.
    fn deviation(&self, r: &ToothRelief, s: f64) -> f64 {
        let u = if self.pinion { s - self.start_s(r.length_m) } else { self.start_s(r.length_m) - s };
        0.0 - r.at(u) // 0 − x: no "-0" in the CSV
    }
}

/// `x` rounded to the nearest multiple of `step` (a manufacturing resolution).
pub(crate) fn round_to(x: f64, step: f64) -> f64 {
    (x / step).round() * step
}

/// The manufacturing data of one gear's relief.
pub fn tooth_profile(pair: &GearPair, pinion: bool, r: &ToothRelief, m: &Manufacturing) -> ToothProfile {
    let side = Side { pair, pinion };
    let s0 = side.start_s(r.length_m);
    let (sap, tip) = side.active();
    let d_at = |l: f64| 2.0 * side.radius(side.start_s(l.clamp(0.0, pair.path_length_m)));
    let (d1, d2) = (d_at(r.length_m - m.length_tolerance_m), d_at(r.length_m + m.length_tolerance_m));
    let d_round = round_to(2.0 * side.radius(s0), m.diameter_resolution_m);
    let s_round = side.s_at_radius(d_round / 2.0);
    ToothProfile {
        gear: if pinion { "pinion" } else { "gear" },
        shape: r.shape,
        amount_m: r.amount_m,
        length_m: r.length_m,
        start_diameter_m: 2.0 * side.radius(s0),
        start_roll_angle_rad: side.roll(s0),
        start_roll_angle_deg: side.roll(s0).to_degrees(),
        tip_diameter_m: 2.0 * side.radius(tip),
        tip_roll_angle_deg: side.roll(tip).to_degrees(),
        sap_diameter_m: 2.0 * side.radius(sap),
        sap_roll_angle_deg: side.roll(sap).to_degrees(),
        amount_tolerance_m: m.amount_tolerance_m,
        length_tolerance_m: m.length_tolerance_m,
        start_diameter_band_m: (d1.min(d2), d1.max(d2)),
        rounded: RoundedTooth {
            amount_m: round_to(r.amount_m, m.amount_resolution_m),
            start_diameter_m: d_round,
            length_m: side.length_of(s_round),
            start_roll_angle_deg: side.roll(s_round).to_degrees(),
        },
    }
}

/// The profile chart of `design` (relieved gears only).
pub fn profile_chart(pair: &GearPair, design: &ReliefDesign, m: &Manufacturing) -> ProfileChart {
    let teeth = [(true, design.pinion), (false, design.gear)]
        .into_iter()
        .filter_map(|(p, r)| r.filter(|r| r.amount_m > 0.0 && r.length_m > 0.0).map(|r| tooth_profile(pair, p, &r, m)))
        .collect();
    ProfileChart {
        design: design.name.clone(),
        amount_resolution_m: m.amount_resolution_m,
        diameter_resolution_m: m.diameter_resolution_m,
        teeth,
    }
}

/// One sample of a K-chart curve (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartSample {
    /// Roll angle ξ of the involute point (rad).
    pub roll_angle_rad: f64,
    /// Diameter of the involute point (m).
    pub diameter_m: f64,
    /// Deviation of the design from the involute (m, negative = removed).
    pub deviation_m: f64,
    /// Lower and upper edge of the tolerance band (m).
    pub band_m: (f64, f64),
}

/// The relief of one tooth and the four corners of its tolerance band.
fn band_corners(pair: &GearPair, t: &ToothProfile) -> (ToothRelief, Vec<ToothRelief>) {
    let shape = t.shape;
    let r = ToothRelief { amount_m: t.amount_m, length_m: t.length_m, shape };
    let corners = [-1.0, 1.0]
        .iter()
        .flat_map(|&a| [-1.0, 1.0].map(|l| (a, l)))
        .map(|(a, l)| ToothRelief {
            amount_m: (r.amount_m + a * t.amount_tolerance_m).max(0.0),
            length_m: (r.length_m + l * t.length_tolerance_m).clamp(0.0, pair.path_length_m),
            shape,
        })
        .collect();
    (r, corners)
}

/// The sample of tooth `t` at LOA position `s`.
fn sample_at(side: &Side<'_>, r: &ToothRelief, corners: &[ToothRelief], s: f64) -> ChartSample {
    let dev: Vec<f64> = corners.iter().map(|c| side.deviation(c, s)).collect();
    let lo = dev.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = dev.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    ChartSample { roll_angle_rad: side.roll(s), diameter_m: 2.0 * side.radius(s), deviation_m: side.deviation(r, s), band_m: (lo, hi) }
}

/// The K-chart samples of one gear, from the start of active profile to the tip (SI, not
/// rounded: the curves of the figure).
pub fn chart_samples(pair: &GearPair, t: &ToothProfile) -> Vec<ChartSample> {
    let side = Side { pair, pinion: t.gear == "pinion" };
    let (r, corners) = band_corners(pair, t);
    let (sap, tip) = side.active();
    (0..CHART_POINTS).map(|i| sample_at(&side, &r, &corners, sap + (tip - sap) * i as f64 / (CHART_POINTS - 1) as f64)).collect()
}

/// Decimals that show a multiple of `step` exactly (0.1 → 1, 0.05 → 2, 1 → 0).
fn decimals_of(step: f64) -> usize {
    (0..=6).find(|&d| ((step * 10f64.powi(d)) - (step * 10f64.powi(d)).round()).abs() < 1e-6).unwrap_or(6) as usize
}

/// Rows of the CSV at most (a finer diameter resolution is sampled at a multiple of it).
const CSV_MAX_ROWS: usize = 2000;

/// `profile-chart.csv`: per gear, one row per diameter on the `[manufacturing]`
/// diameter grid from the start of active profile to the tip: roll angle (deg, 0.01°),
/// diameter (mm), deviation from the involute and the tolerance band (µm, negative =
/// removed), the diameters rounded to `diameter_resolution`, the deviations to
/// `amount_resolution`.
pub fn chart_csv(pair: &GearPair, chart: &ProfileChart) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["design", "gear", "roll_angle_deg", "diameter_mm", "deviation_um", "band_lower_um", "band_upper_um"])?;
    let (dr, ar) = (chart.diameter_resolution_m, chart.amount_resolution_m);
    for t in &chart.teeth {
        let side = Side { pair, pinion: t.gear == "pinion" };
        let (r, corners) = band_corners(pair, t);
        let (d0, d1) = (t.sap_diameter_m.min(t.tip_diameter_m), t.sap_diameter_m.max(t.tip_diameter_m));
        let (k0, k1) = ((d0 / dr - 1e-9).ceil() as i64, (d1 / dr + 1e-9).floor() as i64);
        let stride = ((k1 - k0 + 1).max(1) as usize).div_ceil(CSV_MAX_ROWS).max(1) as i64;
        let (dd, da) = (decimals_of(dr * 1e3), decimals_of(ar * 1e6));
        let um = |v: f64| format!("{:.da$}", 0.0 + round_to(v, ar) * 1e6);
        let mut k = k0;
        while k <= k1 {
            let d = k as f64 * dr;
            let c = sample_at(&side, &r, &corners, side.s_at_radius(d / 2.0));
            let row = [
                chart.design.clone(),
                t.gear.to_string(),
                format!("{:.2}", c.roll_angle_rad.to_degrees()),
                format!("{:.dd$}", d * 1e3),
                um(c.deviation_m),
                um(c.band_m.0),
                um(c.band_m.1),
            ];
            w.write_record(row)?;
            k += stride;
        }
    }
    w.into_inner().map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))
}

/// Lengths of a chart in the pair's units: diameters (mm or in) and deviations (µm or µin).
struct ChartUnits(DisplayUnits);

impl ChartUnits {
    fn big(&self, m: f64) -> f64 {
        self.0.big(m)
    }
    fn big_unit(&self) -> &'static str {
        self.0.big_unit()
    }
    /// A diameter or length with its unit (mm: 3 decimals, in: 4).
    fn show(&self, m: f64) -> String {
        match self.0 {
            DisplayUnits::Si => format!("{:.3} mm", self.big(m)),
            DisplayUnits::Us => format!("{:.4} in", self.big(m)),
        }
    }
    fn small(&self, m: f64) -> String {
        match self.0 {
            DisplayUnits::Si => format!("{:.1} µm", m * 1e6),
            DisplayUnits::Us => format!("{:.0} µin", m / us::M_PER_UIN),
        }
    }
}

/// `linear` or `parabolic`.
fn shape_name(s: Shape) -> &'static str {
    match s {
        Shape::Linear => "linear",
        Shape::Parabolic => "parabolic",
    }
}

/// The title block of a K-chart: the pair and, per gear, what the grinding shop needs.
fn title_block(pair: &GearPair, chart: &ProfileChart, u: &ChartUnits) -> Vec<String> {
    let mut lines = vec![format!(
        "{}: module {}, z = {}/{}, pressure angle {:.2}°, face width {}; deviation from the involute, material removed negative (ISO 21771, ISO 1328-1)",
        pair.name,
        u.show(pair.module_m),
        pair.pinion.teeth,
        pair.gear.teeth,
        pair.pressure_angle_rad.to_degrees(),
        u.show(pair.face_width_m)
    )];
    for t in &chart.teeth {
        let z = if t.gear == "pinion" { pair.pinion.teeth } else { pair.gear.teeth };
        lines.push(format!(
            "{} (z = {z}, tip diameter {}): {} tip relief {} ± {} at the tip, roll length {} ± {}",
            t.gear,
            u.show(t.tip_diameter_m),
            shape_name(t.shape),
            u.small(t.amount_m),
            u.small(t.amount_tolerance_m),
            u.show(t.length_m),
            u.show(t.length_tolerance_m)
        ));
        lines.push(format!(
            "    start of modification: diameter {} (band {} … {}), roll angle {:.2}°; rounded for the shop: {} at the tip from diameter {} (roll angle {:.2}°)",
            u.show(t.start_diameter_m),
            u.show(t.start_diameter_band_m.0),
            u.show(t.start_diameter_band_m.1),
            t.start_roll_angle_deg,
            u.small(t.rounded.amount_m),
            u.show(t.rounded.start_diameter_m),
            t.rounded.start_roll_angle_deg
        ));
    }
    lines
}

/// A step of 1, 2, 5 or 10 (× 10ᵏ) giving 4…8 intervals over `span`, and the range
/// `[lo, hi]` widened to multiples of it (the ticks fall on round values).
fn round_range(lo: f64, hi: f64) -> (f64, f64) {
    let span = (hi - lo).abs().max(1e-12);
    let p = 10f64.powf((span / 6.0).log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0].into_iter().map(|f| f * p).find(|s| span / s <= 8.0).unwrap_or(10.0 * p);
    ((lo.min(hi) / step).floor() * step, (lo.max(hi) / step).ceil() * step)
}

/// The K-chart of a design, the one layout of the optimize and the diagnose report: a
/// title block (pair, module, teeth; per gear the amount at the tip with its tolerance,
/// the start-of-modification diameter and roll angle, the shape), then per gear the
/// deviation against roll angle (deg) and against diameter, with the tolerance band and
/// the start of modification as a legend entry (no label over the curve). Lengths in the
/// pair's units ([`GearPair::display_units`]); laid out for its own size
/// ([`Grid::size`], used by [`crate::report::save_figure_default`]).
pub fn chart_figure(pair: &GearPair, chart: &ProfileChart) -> Grid {
    chart_figure_with_band(pair, chart, "tolerance band")
}

/// [`chart_figure`] with the band's legend entry named `band` (the diagnose report's
/// band is the 95 % interval of the diagnosed relief, not a drawing tolerance).
pub fn chart_figure_with_band(pair: &GearPair, chart: &ProfileChart, band: &str) -> Grid {
    let u = ChartUnits(pair.display_units);
    let (dev_unit, dev) = match pair.display_units {
        DisplayUnits::Si => ("µm", 1e6),
        DisplayUnits::Us => ("µin", 1.0 / us::M_PER_UIN),
    };
    let title = format!("Profile chart (K-chart) of the {} design, {}", chart.design, pair.name);
    let mut g = Grid::new(title, 2).with_size(1400, 300 + 440 * chart.teeth.len().max(1) as u32);
    for l in title_block(pair, chart, &u) {
        g = g.with_header_line(l);
    }
    for t in &chart.teeth {
        let s = chart_samples(pair, t);
        let col = |f: &dyn Fn(&ChartSample) -> f64| s.iter().map(f).collect::<Vec<f64>>();
        let (y, lo, hi) = (col(&|c| c.deviation_m * dev), col(&|c| c.band_m.0 * dev), col(&|c| c.band_m.1 * dev));
        let y_min = lo.iter().cloned().fold(0.0, f64::min);
        let panel = |x: Vec<f64>, xlabel: String, start: f64, what: &str| {
            let (x0, x1) = round_range(x[0], x[x.len() - 1]);
            LinePlot::new(
                format!("{} (z = {}): deviation vs {what}", t.gear, if t.gear == "pinion" { pair.pinion.teeth } else { pair.gear.teeth }),
                xlabel,
                format!("deviation from involute ({dev_unit})"),
            )
            .with_x_range(x0, x1)
            .with_series(Series::line("design", x.clone(), y.clone()).with_color(0))
            .with_series(Series::line(band, x.clone(), lo.clone()).with_color(1).dashed())
            .with_series(Series::line("", x, hi.clone()).with_color(1).dashed())
            .with_series(Series::line("start of modification", vec![start, start], vec![y_min, 0.0]).with_color(2).dotted())
        };
        let big = u.big_unit();
        g = g
            .with_panel(panel(col(&|c| c.roll_angle_rad.to_degrees()), "roll angle ξ (deg)".into(), t.start_roll_angle_deg, "roll angle"))
            .with_panel(panel(col(&|c| u.big(c.diameter_m)), format!("diameter ({big})"), u.big(t.start_diameter_m), "diameter"));
    }
    g
}
