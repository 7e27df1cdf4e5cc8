//! Diagnosis report: per-channel gaps and their localisation (mesh harmonics, parts of
//! the mesh cycle, shaft orders, operating points), figures (SVG + PNG), `report.md`,
//! `index.html` and `summary.json`, written atomically into one folder.

use super::compare::{is_tooth, ChannelData, ChannelFit, RunData};
use super::fit::Evaluation;
use super::{ChannelGap, DiagnoseError, Diagnosis, DiagnosisSummary};
use crate::model::PairModel;
use crate::report::{save_figure, save_figure_default, write_atomic, Grid, LinePlot, Page, Series, StagedDir};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Amplitudes of the mesh harmonics h = 1…B/2−1 of a bin series (NaN bins as 0).
pub fn bin_harmonics(r: &[f64]) -> Vec<f64> {
    let b = r.len();
    let hmax = (b / 2).saturating_sub(1);
    (1..=hmax)
        .map(|h| {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, &v) in r.iter().enumerate() {
                if v.is_finite() {
                    let a = -2.0 * PI * h as f64 * (j as f64 + 0.5) / b as f64;
                    re += v * a.cos();
                    im += v * a.sin();
                }
            }
            2.0 * (re * re + im * im).sqrt() / b as f64
        })
        .collect()
}

/// Amplitudes of the residual at shaft orders k = 1…3 z_p (excluding mesh orders), by a
/// least-squares-free DFT over the whole record; empty when the record is shorter than
/// one revolution.
pub fn shaft_orders(run: &RunData, t: &[f64], r: &[f64]) -> Vec<(f64, f64)> {
    let z = run.teeth as usize;
    if run.record_cycles < z as f64 || t.len() < 16 {
        return vec![];
    }
    let rev = run.mesh_period_s * z as f64;
    // use an integer number of revolutions
    let revs = (run.record_cycles / z as f64).floor();
    let tmax = revs * rev;
    let idx: Vec<usize> = (0..t.len()).filter(|&k| t[k] < tmax).collect();
    let n = idx.len().max(1) as f64;
    let mut out: Vec<(f64, f64)> = (1..=3 * z)
        .filter(|k| k % z != 0)
        .map(|k| {
            let (mut re, mut im) = (0.0, 0.0);
            for &j in &idx {
                let a = -2.0 * PI * k as f64 * t[j] / rev;
                re += r[j] * a.cos();
                im += r[j] * a.sin();
            }
            (k as f64, 2.0 * (re * re + im * im).sqrt() / n)
        })
        .collect();
    out.sort_by(|a, b| b.1.total_cmp(&a.1));
    out.truncate(5);
    out
}

/// RMS residual per part of the mesh cycle: A–B (double contact; the other pair C–D),
/// B–P and P–C (single contact).
pub fn cycle_parts(model: &PairModel, residual_bins: &[f64], phase: f64) -> Vec<(String, f64)> {
    let p = model.pair();
    let lambda = p.base_pitch_m;
    let sb = p.s_b() / lambda;
    let sp = p.s_p() / lambda;
    let names = ["A-B double contact (other pair C-D)", "B-P single contact", "P-C single contact"];
    let mut acc = [(0.0, 0usize); 3];
    let b = residual_bins.len();
    for (j, &v) in residual_bins.iter().enumerate() {
        if !v.is_finite() {
            continue;
        }
        let tau = ((j as f64 + 0.5) / b as f64 + phase).rem_euclid(1.0);
        let part = if tau < sb {
            0
        } else if tau < sp {
            1
        } else {
            2
        };
        acc[part].0 += v * v;
        acc[part].1 += 1;
    }
    names.iter().zip(acc).map(|(n, (s, c))| (n.to_string(), if c > 0 { (s / c as f64).sqrt() } else { 0.0 })).collect()
}

/// Residual bins on one mesh cycle: in revolution mode the revolution-synchronous bins are
/// averaged over the z_p cycles (mesh harmonics and cycle parts refer to the mesh cycle).
pub fn mesh_folded(r: &RunData, v: &[f64]) -> Vec<f64> {
    let bpc = r.bins_per_cycle.max(1);
    if !r.revolution || v.len() != bpc * r.teeth as usize {
        return v.to_vec();
    }
    let mut s = vec![0.0; bpc];
    let mut c = vec![0usize; bpc];
    for (k, x) in v.iter().enumerate() {
        if x.is_finite() {
            s[k % bpc] += x;
            c[k % bpc] += 1;
        }
    }
    s.iter().zip(&c).map(|(a, &n)| if n > 0 { a / n as f64 } else { f64::NAN }).collect()
}

/// Per-channel gaps and localisation.
pub fn channel_gaps(runs: &[RunData], base: &Evaluation, cal: &Evaluation, fin: &Evaluation, model: &PairModel) -> Vec<ChannelGap> {
    let mut out = Vec::new();
    for (i, r) in runs.iter().enumerate() {
        for (j, cd) in r.channels.iter().enumerate() {
            let b = &base.fits[i].channels[j];
            let folded = mesh_folded(r, &b.residual_bins);
            let mut top: Vec<(usize, f64)> = if is_tooth(cd.channel) || b.residual_bins.is_empty() {
                vec![]
            } else {
                bin_harmonics(&folded).into_iter().enumerate().map(|(h, a)| (h + 1, a)).collect()
            };
            top.sort_by(|a, b| b.1.total_cmp(&a.1));
            top.truncate(4);
            let parts = if is_tooth(cd.channel) || b.residual_bins.is_empty() {
                vec![]
            } else {
                cycle_parts(model, &folded, base.fits[i].phase_cycles)
            };
            out.push(ChannelGap {
                run: r.file.clone(),
                torque_nm: r.torque_nm,
                speed_rpm: r.speed_rpm,
                channel: cd.channel.column().to_string(),
                gap_before: b.gap,
                gap_calibrated: cal.fits[i].channels[j].gap,
                gap_after: fin.fits[i].channels[j].gap,
                noise_floor: b.noise_floor,
                noise_sigma: cd.sigma,
                top_harmonics: top,
                cycle_parts: parts,
                shaft_orders: shaft_orders(r, &cd.t, &b.residual_samples),
            });
        }
    }
    out
}

/// Evidence in words from the baseline residual.
pub fn evidence_lines(runs: &[RunData], base: &Evaluation, gaps: &[ChannelGap]) -> Vec<String> {
    let mut v = Vec::new();
    if let Some(worst) = gaps.iter().max_by(|a, b| a.gap_before.total_cmp(&b.gap_before)) {
        let mut s = format!(
            "largest baseline gap: {} of {} ({:.0} N·m, {:.0} rpm): {:.3} (noise floor {:.3})",
            worst.channel, worst.run, worst.torque_nm, worst.speed_rpm, worst.gap_before, worst.noise_floor
        );
        if let Some((h, a)) = worst.top_harmonics.first() {
            s.push_str(&format!("; strongest residual at mesh harmonic {h} ({a:.3e})"));
        }
        if let Some((n, a)) = worst.cycle_parts.iter().max_by(|a, b| a.1.total_cmp(&b.1)) {
            s.push_str(&format!("; residual concentrated in {n} (RMS {a:.3e})"));
        }
        v.push(s);
    }
    // by channel, averaged over runs
    let mut chans: Vec<String> = gaps.iter().map(|g| g.channel.clone()).collect();
    chans.sort();
    chans.dedup();
    for c in chans {
        let g: Vec<&ChannelGap> = gaps.iter().filter(|g| g.channel == c).collect();
        let by_op: Vec<String> = g.iter().map(|g| format!("{:.0} N·m/{:.0} rpm: {:.3}", g.torque_nm, g.speed_rpm, g.gap_before)).collect();
        v.push(format!("baseline gap of {c} by operating point: {}", by_op.join(", ")));
    }
    let _ = (runs, base);
    v
}

fn fmt(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-2 && x.abs() < 1e4 {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

/// Column headers.
fn header(names: &[&str]) -> Vec<String> {
    names.iter().map(|x| x.to_string()).collect()
}

/// `items` formatted with `f`, joined by "; ".
fn joined<T>(items: &[T], f: impl Fn(&T) -> String) -> String {
    items.iter().map(f).collect::<Vec<_>>().join("; ")
}

/// The calibration (first: a scale outside its band is a model-form discrepancy).
fn calibration_section(page: Page, s: &DiagnosisSummary) -> Page {
    let mut page = page.heading(2, "Calibration").paragraph(s.calibration.text.clone());
    for d in &s.calibration.discrepancies {
        page = page.paragraph(format!("**Model-form discrepancy `{}`: {:.4}** (band {}…{}).", d.name, d.value, d.band.0, d.band.1));
    }
    page
}

/// The goodness of fit, the friction law and the intervals.
fn fit_section(page: Page, s: &DiagnosisSummary) -> Page {
    let u = &s.unexplained;
    let mut page = page.heading(2, "Goodness of fit").paragraph(u.text.clone());
    if !u.partial_fits.is_empty() {
        page = page.paragraph(format!(
            "Not named (they reduce the residual but leave it unexplained): {}.",
            joined(&u.partial_fits, |(n, g)| format!("{n} (gap {})", fmt(*g)))
        ));
    }
    if let Some(l) = &s.friction_law {
        let rows = l
            .laws
            .iter()
            .map(|f| {
                vec![
                    f.law.clone(),
                    joined(&f.parameters, |(n, v)| format!("{n}={}", fmt(*v))),
                    fmt(f.mesh_stiffness_scale),
                    fmt(f.bic),
                    fmt(f.delta_bic),
                ]
            })
            .collect();
        page = page
            .heading(2, "Friction law")
            .paragraph(format!("Chosen by BIC: {}.", l.chosen))
            .table(header(&["law", "parameters (SI)", "κ", "BIC", "ΔBIC"]), rows);
    }
    let mut rows = Vec::new();
    for (effect, m) in &s.intervals {
        for (p, v) in m.as_object().into_iter().flatten() {
            let g = |k: &str| v.get(k).and_then(|x| x.as_f64()).map_or("n/a".into(), fmt);
            rows.push(vec![effect.clone(), p.clone(), g("value"), g("lo"), g("hi"), g("inflation")]);
        }
    }
    if !rows.is_empty() {
        page = page.heading(2, "95 % intervals").table(header(&["effect", "parameter (SI)", "value", "low", "high", "inflation"]), rows);
    }
    page
}

/// The named effects with their parameters, and the calibration.
fn result_section(page: Page, s: &DiagnosisSummary) -> Page {
    let mut page = page.heading(2, "Result");
    if s.named_effects.is_empty() && s.unexplained.remains {
        page = page.paragraph("No effect is named: an unexplained residual remains (see Goodness of fit).");
    } else if s.named_effects.is_empty() {
        page = page.paragraph("No effect is needed: the calibrated nominal model explains the data (see Goodness of fit).");
    } else {
        page = page.paragraph(format!("Named effect(s): {}.", s.named_effects.join(", ")));
    }
    let mut rows = Vec::new();
    for e in &s.effects {
        for p in &e.parameters {
            rows.push(vec![e.name.clone(), p.name.clone(), fmt(p.value), p.std_error.map_or("n/a".into(), fmt), fmt(e.delta_bic)]);
        }
        if e.parameters.is_empty() {
            rows.push(vec![e.name.clone(), "-".into(), "-".into(), "-".into(), fmt(e.delta_bic)]);
        }
    }
    if !rows.is_empty() {
        page = page.table(header(&["effect", "parameter (SI)", "value", "std. uncertainty", "BIC decrease"]), rows);
    }
    let page = page.paragraph(format!(
        "Calibration (not an effect): mesh-stiffness scale {:.4}; a DC offset per channel. Overall gap: nominal {:.4}, calibrated {:.4}, final {:.4}.",
        s.calibration.mesh_stiffness_scale, s.gap_before, s.gap_calibrated, s.gap_after
    ));
    fit_section(page, s)
}

/// The gap per run and channel, the evidence and the localisation of the residual.
fn gap_section(page: Page, s: &DiagnosisSummary) -> Page {
    let mut page = page.heading(2, "Gap per channel");
    let rows: Vec<Vec<String>> = s
        .per_channel
        .iter()
        .map(|g| {
            vec![
                g.run.clone(),
                format!("{:.1}", g.torque_nm),
                format!("{:.0}", g.speed_rpm),
                g.channel.clone(),
                fmt(g.gap_before),
                fmt(g.gap_calibrated),
                fmt(g.gap_after),
                fmt(g.noise_floor),
            ]
        })
        .collect();
    page = page
        .table(header(&["run", "torque N·m", "speed rpm", "channel", "gap nominal", "gap calibrated", "gap final", "noise floor"]), rows);
    page = page.heading(2, "Evidence");
    for e in &s.evidence {
        page = page.paragraph(e.clone());
    }
    let rows: Vec<Vec<String>> = s
        .per_channel
        .iter()
        .map(|g| {
            vec![
                format!("{} {}", g.run, g.channel),
                joined(&g.top_harmonics, |(h, a)| format!("{h}: {}", fmt(*a))),
                joined(&g.cycle_parts, |(n, a)| format!("{n}: {}", fmt(*a))),
                if g.shaft_orders.is_empty() {
                    "record < 1 rev".into()
                } else {
                    joined(&g.shaft_orders, |(k, a)| format!("{k:.0}: {}", fmt(*a)))
                },
            ]
        })
        .collect();
    page.table(header(&["run / channel", "top residual mesh harmonics", "residual RMS by part of mesh cycle", "top shaft orders"]), rows)
}

/// Every candidate of every round.
fn candidates_section(page: Page, s: &DiagnosisSummary) -> Page {
    let rows: Vec<Vec<String>> = s
        .candidates
        .iter()
        .map(|c| {
            vec![
                c.round.to_string(),
                c.name.clone(),
                c.parameters.iter().map(|(n, v)| format!("{n}={}", fmt(*v))).collect::<Vec<_>>().join(", "),
                fmt(c.mesh_stiffness_scale),
                fmt(c.delta_bic),
                fmt(c.gap),
            ]
        })
        .collect();
    page.heading(2, "Candidates").table(header(&["round", "candidate", "parameters", "κ", "BIC decrease", "gap"]), rows)
}

/// Mesh cycles an overlay shows (issue 11 item 8: 2–3 mesh cycles).
pub const OVERLAY_CYCLES: f64 = 3.0;
/// Width of an overlay's zoom (mesh cycles), centred on the largest baseline residual.
pub const ZOOM_CYCLES: f64 = 0.5;

/// The factor and unit a channel is drawn in: lengths in µm, forces in N.
fn display_unit(cd: &ChannelData) -> (f64, &'static str) {
    if cd.channel.unit() == "m" {
        (1e6, "µm")
    } else {
        (1.0, "N")
    }
}

/// One channel's synchronous averages laid out over mesh cycles: x (mesh cycles from the
/// record start), measured, baseline, final and baseline residual (display units), and
/// the shown window. The bins are one period of the average (one mesh cycle, or one
/// revolution in revolution mode and for a one-tooth channel), so they are repeated: a
/// mesh-cycle average three times, a revolution twice so that a window may cross its end.
struct Overlay {
    x: Vec<f64>,
    series: [Vec<f64>; 4],
    window: (f64, f64),
}

fn overlay_data(r: &RunData, cd: &ChannelData, b: &ChannelFit, f: &ChannelFit) -> Overlay {
    let per_cycle = if is_tooth(cd.channel) { r.mesh_bins } else { r.bins_per_cycle.max(1) };
    let span = cd.nbins as f64 / per_cycle as f64;
    let reps = if span < OVERLAY_CYCLES { (OVERLAY_CYCLES / span).ceil() as usize } else { 2 };
    let (k, _) = display_unit(cd);
    let tile = |v: &[f64]| -> Vec<f64> { (0..reps).flat_map(|_| v.iter().map(|y| y * k)).collect() };
    let x: Vec<f64> =
        (0..reps).flat_map(|rep| (0..cd.nbins).map(move |j| (j as f64 + 0.5) / per_cycle as f64 + rep as f64 * span)).collect();
    let measured = tile(&cd.avg);
    // a one-tooth channel: the window is centred on the tooth's largest load in the
    // first revolution (its passage); the others start at the record start
    let window = if is_tooth(cd.channel) {
        let peak = (0..cd.nbins).filter(|&j| measured[j].is_finite()).max_by(|&i, &j| measured[i].abs().total_cmp(&measured[j].abs()));
        let c = peak.map_or(OVERLAY_CYCLES / 2.0, |j| x[j]).max(OVERLAY_CYCLES / 2.0);
        (c - OVERLAY_CYCLES / 2.0, c + OVERLAY_CYCLES / 2.0)
    } else {
        (0.0, OVERLAY_CYCLES)
    };
    Overlay { x, series: [measured, tile(&b.model_bins), tile(&f.model_bins), tile(&b.residual_bins)], window }
}

/// The overlay panels of one channel: measured synchronous average vs the baseline and
/// final models over [`OVERLAY_CYCLES`] mesh cycles, and a [`ZOOM_CYCLES`] zoom on the
/// largest baseline residual in that window.
pub fn overlay_panels(r: &RunData, cd: &ChannelData, b: &ChannelFit, f: &ChannelFit) -> [LinePlot; 2] {
    let o = overlay_data(r, cd, b, f);
    let (_, unit) = display_unit(cd);
    let [m, base, fin, res] = &o.series;
    let (lo, hi) = o.window;
    let inside = |j: &usize| o.x[*j] >= lo && o.x[*j] <= hi && res[*j].is_finite();
    let worst = (0..o.x.len()).filter(inside).max_by(|&i, &j| res[i].abs().total_cmp(&res[j].abs()));
    let c = worst.map_or(0.5 * (lo + hi), |j| o.x[j]).clamp(lo + ZOOM_CYCLES / 2.0, hi - ZOOM_CYCLES / 2.0);
    let plot = |title: String| {
        LinePlot::new(title, "time from record start (mesh cycles)", format!("{} ({unit})", cd.channel.column()))
            .with_series(Series::scatter("measured", o.x.clone(), m.clone()))
            .with_series(Series::line("baseline", o.x.clone(), base.clone()).dashed())
            .with_series(Series::line("final", o.x.clone(), fin.clone()))
    };
    [
        plot(format!("{}: {OVERLAY_CYCLES} mesh cycles", cd.channel.column())).with_x_range(lo, hi),
        plot(format!("{}: zoom at the largest baseline residual ({c:.2} cycles)", cd.channel.column()))
            .with_x_range(c - ZOOM_CYCLES / 2.0, c + ZOOM_CYCLES / 2.0),
    ]
}

/// Residual amplitude against shaft order k (pinion revolutions⁻¹) of one residual: a
/// DFT of the residual samples over a whole number of revolutions, k = 1…3.5 z_p, when the
/// record covers one (every order resolved); else the harmonics of the synchronous
/// average's residual bins, whose period is one mesh cycle (orders h z_p) or one
/// revolution (orders h), up to 3.5 z_p. Amplitude of k: 2 |Σ r_j e^{−i2πk t_j/T_rev}| / n.
fn order_spectrum(r: &RunData, cd: &ChannelData, fit: &ChannelFit) -> (Vec<f64>, Vec<f64>) {
    let z = r.teeth as usize;
    let rev = r.mesh_period_s * z as f64;
    let revs = (r.record_cycles / z as f64).floor();
    let (t, y) = (&cd.t, &fit.residual_samples);
    if revs >= 1.0 && t.len() == y.len() && t.len() >= 16 {
        let idx: Vec<usize> = (0..t.len()).filter(|&j| t[j] < revs * rev && y[j].is_finite()).collect();
        let n = idx.len().max(1) as f64;
        let amp = |k: usize| {
            let (re, im) = idx.iter().fold((0.0, 0.0), |(re, im), &j| {
                let a = -2.0 * PI * k as f64 * t[j] / rev;
                (re + y[j] * a.cos(), im + y[j] * a.sin())
            });
            2.0 * (re * re + im * im).sqrt() / n
        };
        return (1..=3 * z + z / 2).map(|k| (k as f64, amp(k))).unzip();
    }
    let order_of_h = (r.bins_per_cycle.max(1) * z) as f64 / cd.nbins.max(1) as f64;
    let top = (3 * z + z / 2) as f64;
    bin_harmonics(&fit.residual_bins)
        .into_iter()
        .enumerate()
        .map(|(h, a)| ((h + 1) as f64 * order_of_h, a))
        .take_while(|(k, _)| *k <= top)
        .unzip()
}

/// Residual amplitude against shaft order before and after, with the noise level and the
/// mesh orders k z_p marked; `None` for a one-tooth channel or without residuals. The
/// noise level is the RMS amplitude of white noise of the channel's σ (the goodness-of-fit
/// noise estimate, `noise_sigma`) over n samples,
/// 2σ/√n (E|Σ σ ε_j e^{iθ_j}|² = nσ²).
pub fn spectrum_plot(r: &RunData, cd: &ChannelData, b: &ChannelFit, f: &ChannelFit) -> Option<LinePlot> {
    if is_tooth(cd.channel) || b.residual_bins.is_empty() || f.residual_bins.is_empty() {
        return None;
    }
    let (k, unit) = display_unit(cd);
    let scaled = |(x, y): (Vec<f64>, Vec<f64>)| (x, y.into_iter().map(|v| v * k).collect::<Vec<f64>>());
    let (ob, ab) = scaled(order_spectrum(r, cd, b));
    let (of, af) = scaled(order_spectrum(r, cd, f));
    let floor = vec![k * 2.0 * cd.noise_sigma / (cd.y.len().max(1) as f64).sqrt(); ob.len()];
    let mut p = LinePlot::new(
        format!("{}: residual spectrum", cd.channel.column()),
        "shaft order (per pinion revolution)",
        format!("residual amplitude ({unit})"),
    )
    .with_series(Series::line("baseline", ob.clone(), ab).with_markers())
    .with_series(Series::line("final", of, af).with_markers())
    .with_series(Series::line("noise level", ob.clone(), floor).dotted())
    .with_log_y();
    let top = ob.iter().copied().fold(0.0, f64::max);
    let z = r.teeth as f64;
    for m in (1..=3).map(|m| m as f64).take_while(|m| m * z <= top + 0.5) {
        p = p.with_vline(m * z, format!("mesh order {m}"));
    }
    Some(p)
}

/// The overlay figure of run `i`: per channel the [`overlay_panels`] side by side.
pub fn overlay_figure(d: &Diagnosis, i: usize) -> Grid {
    let r = &d.runs[i];
    let mut g = Grid::new(format!("{}: measured vs baseline vs final model (synchronous average)", r.file), 2);
    for (j, cd) in r.channels.iter().enumerate() {
        let [main, zoom] = overlay_panels(r, cd, &d.baseline.fits[i].channels[j], &d.final_eval.fits[i].channels[j]);
        g = g.with_panel(main).with_panel(zoom);
    }
    g
}

/// The residual-spectrum figure of run `i` (one panel per channel with a spectrum).
pub fn spectrum_figure(d: &Diagnosis, i: usize) -> Grid {
    let r = &d.runs[i];
    let mut spec = Grid::new(format!("{}: residual against shaft order", r.file), 2);
    for (j, cd) in r.channels.iter().enumerate() {
        if let Some(p) = spectrum_plot(r, cd, &d.baseline.fits[i].channels[j], &d.final_eval.fits[i].channels[j]) {
            spec = spec.with_panel(p);
        }
    }
    spec
}

/// The overlay and residual-spectrum figures of every run, saved into `dir`.
fn run_figures(mut page: Page, d: &Diagnosis, dir: &Path, files: &mut Vec<PathBuf>) -> Result<Page, DiagnoseError> {
    for (i, r) in d.runs.iter().enumerate() {
        let g = overlay_figure(d, i);
        let height = (300 * g.panels.len().div_ceil(2)).max(600) as u32;
        let stem = format!("overlay-run-{:02}", i + 1);
        files.extend(save_figure(&g.into(), &dir.join(&stem), (1200, height))?);
        page = page.figure(
            &stem,
            &format!(
                "{}: measured synchronous average vs baseline and final model over {OVERLAY_CYCLES} mesh cycles (left) and a {ZOOM_CYCLES}-cycle zoom on the largest baseline residual (right); lengths in µm, forces in N",
                r.file
            ),
        );
        let spec = spectrum_figure(d, i);
        if !spec.panels.is_empty() {
            let stem = format!("residual-spectrum-run-{:02}", i + 1);
            files.extend(save_figure(&spec.into(), &dir.join(&stem), (1200, 800))?);
            page = page.figure(&stem, &format!("{}: residual amplitude against shaft order, before and after, mesh orders marked", r.file));
        }
    }
    Ok(page)
}

/// The gap chart (nominal, calibrated, final, noise floor per run and channel).
fn gap_figure(page: Page, s: &DiagnosisSummary, dir: &Path, files: &mut Vec<PathBuf>) -> Result<Page, DiagnoseError> {
    let idx: Vec<f64> = (0..s.per_channel.len()).map(|i| i as f64 + 1.0).collect();
    // the axes name what the points are: runs × channels, the channels in the same order
    // in every run; a vertical line where each run starts
    let first = s.per_channel.first().map(|g| g.run.clone()).unwrap_or_default();
    let channels: Vec<&str> = s.per_channel.iter().take_while(|g| g.run == first).map(|g| g.channel.as_str()).collect();
    let x_label = format!("run × channel (per run: {})", channels.join(", "));
    let mut gp = LinePlot::new("Gap per run and channel", x_label, "gap = RMS residual / RMS signal (log scale)");
    for (i, g) in s.per_channel.iter().enumerate() {
        if i == 0 || s.per_channel[i - 1].run != g.run {
            gp = gp.with_vline(i as f64 + 0.5, format!("{} ({:.0} N·m, {:.0} rpm)", g.run, g.torque_nm, g.speed_rpm));
        }
    }
    let gp = gp
        .with_series(Series::line("nominal", idx.clone(), s.per_channel.iter().map(|g| g.gap_before).collect()).with_markers())
        .with_series(
            Series::line("calibrated", idx.clone(), s.per_channel.iter().map(|g| g.gap_calibrated).collect()).with_markers().dashed(),
        )
        .with_series(Series::line("final", idx.clone(), s.per_channel.iter().map(|g| g.gap_after).collect()).with_markers())
        .with_series(Series::line("noise floor", idx, s.per_channel.iter().map(|g| g.noise_floor).collect()).dotted())
        .with_log_y();
    files.extend(save_figure(&gp.into(), &dir.join("gaps"), (900, 600))?);
    Ok(page.figure("gaps", "Gap before (nominal), after calibration and after the named effects"))
}

/// The tip relief: shared or per gear (both fits, ΔBIC), the shape, and the profile chart
/// per gear (the optimizer's K-chart, [`crate::optimize::profile`]) as CSV, SVG and PNG.
fn relief_section(page: Page, d: &Diagnosis, model: &PairModel, dir: &Path, files: &mut Vec<PathBuf>) -> Result<Page, DiagnoseError> {
    let Some(r) = &d.summary.relief else { return Ok(page) };
    let fit_row = |f: &super::relief::ReliefFit| {
        vec![f.model.clone(), joined(&f.parameters, |(n, v)| format!("{n}={}", fmt(*v))), fmt(f.chi2), fmt(f.bic), fmt(f.gap)]
    };
    let rows: Vec<Vec<String>> = r.shared.iter().chain(r.per_gear.iter()).map(fit_row).collect();
    let mut page = page
        .heading(2, "Tip relief")
        .paragraph(format!("{} (round {}).", r.text, r.round))
        .table(header(&["relief model", "parameters (SI)", "χ²", "BIC", "gap"]), rows);
    if let Some(sh) = &r.shape {
        page = page.paragraph(format!("{}.", sh.text));
    }
    let Some(chart) = r.profile_chart.as_ref().filter(|c| !c.teeth.is_empty()) else { return Ok(page) };
    let pair = model.pair();
    let rows = chart
        .teeth
        .iter()
        .map(|t| {
            vec![
                t.gear.to_string(),
                format!("{:?}", t.shape).to_lowercase(),
                format!("{:.2} ± {:.2}", t.amount_m * 1e6, t.amount_tolerance_m * 1e6),
                format!("{:.3} ± {:.3}", t.length_m * 1e3, t.length_tolerance_m * 1e3),
                format!("{:.3}", t.start_diameter_m * 1e3),
                format!("{:.2}", t.start_roll_angle_deg),
            ]
        })
        .collect();
    page = page.table(
        header(&[
            "gear",
            "shape",
            "amount at the tip (µm, ± 95 %)",
            "roll length (mm, ± 95 %)",
            "start diameter (mm)",
            "start roll angle (deg)",
        ]),
        rows,
    );
    let csv = crate::optimize::profile::chart_csv(pair, chart)
        .map_err(|e| DiagnoseError::Invalid { field: "relief.profile_chart".into(), message: e.to_string() })?;
    let path = dir.join("relief-profile-chart.csv");
    write_atomic(&path, &csv)?;
    files.push(path);
    // the optimizer's layout and size (title block, two panels per gear), its band the 95 % interval
    let fig = crate::optimize::profile::chart_figure_with_band(pair, chart, "95 % interval");
    files.extend(save_figure_default(&fig.into(), &dir.join("relief-profile-chart"))?);
    Ok(page.figure(
        "relief-profile-chart",
        "Diagnosed tip relief per gear as a profile chart (same chart as the optimizer's recommendation); the dashed band is the 95 % interval of the diagnosed amount and length",
    ))
}

/// The as-built relief against the order (`--relief FILE`): per gear and quantity the
/// ordered and measured values with the 95 % interval, the tolerance and the verdict.
fn order_section(page: Page, s: &DiagnosisSummary) -> Page {
    let Some(o) = &s.relief_order else { return page };
    let show = |q: &str, x: f64| if q == "amount" { format!("{:.2}", x * 1e6) } else { format!("{:.3}", x * 1e3) };
    let rows = o
        .checks
        .iter()
        .map(|c| {
            vec![
                c.gear.clone(),
                format!("{} ({})", c.quantity, if c.quantity == "amount" { "µm" } else { "mm" }),
                show(&c.quantity, c.ordered_m),
                show(&c.quantity, c.measured_m),
                format!("{} … {}", show(&c.quantity, c.interval_m.0), show(&c.quantity, c.interval_m.1)),
                c.tolerance_m.map_or("none given".into(), |t| format!("± {}", show(&c.quantity, t))),
                c.verdict.clone(),
            ]
        })
        .collect();
    let mut page = page
        .heading(2, format!("As built against the order ({})", o.design))
        .table(header(&["gear", "quantity", "ordered", "measured", "95 % interval", "drawing tolerance", "verdict"]), rows);
    for c in &o.checks {
        page = page.paragraph(format!("{}.", c.text));
    }
    page
}

/// Writes the report into `out` (atomically) and returns the files.
pub fn write_report(d: &Diagnosis, model: &PairModel, out: &Path, force: bool) -> Result<Vec<PathBuf>, DiagnoseError> {
    let staged = StagedDir::create(out, force)?;
    let dir = staged.path().to_path_buf();
    let mut files: Vec<PathBuf> = Vec::new();
    let s = &d.summary;
    let page = Page::new(format!("Diagnosis of {}", s.dataset));
    let page = relief_section(result_section(calibration_section(page, s), s), d, model, &dir, &mut files)?;
    let page = order_section(page, s);
    let page = candidates_section(gap_section(page, s), s);
    let page = run_figures(page.heading(2, "Figures"), d, &dir, &mut files)?;
    let page = gap_figure(page, s, &dir, &mut files)?.assumed(&s.assumed);
    let (md, html) = page.save(&dir)?;
    files.push(md);
    files.push(html);
    let report_md = dir.join("report.md");
    write_atomic(&report_md, page.to_markdown().as_bytes())?;
    files.push(report_md);
    let mut summary = s.clone();
    let final_dir = staged.final_path().to_path_buf();
    let rel: Vec<PathBuf> = files.iter().filter_map(|f| f.file_name().map(|n| final_dir.join(n))).collect();
    summary.files = rel.clone();
    summary.files.push(final_dir.join("summary.json"));
    let json =
        serde_json::to_string_pretty(&summary).map_err(|e| DiagnoseError::Invalid { field: "summary".into(), message: e.to_string() })?;
    write_atomic(&dir.join("summary.json"), json.as_bytes())?;
    staged.commit()?;
    Ok(summary.files)
}
