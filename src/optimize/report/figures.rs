//! The figures of the optimizer report: landscape, convergence, metrics against torque,
//! Harris map, Pareto front and the face load of the recommended design.

use super::*;

/// `face-load.csv`: slice centre (m from mid-face), slice load (N), line load (N/m).
pub(super) fn face_load_csv(f: &FaceLoadOut) -> Result<Vec<u8>, csv::Error> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["y_m", "slice_load_N", "line_load_N_per_m"])?;
    for ((y, p), q) in f.load.y_m.iter().zip(&f.load.slice_load_n).zip(&f.load.line_load_n_per_m) {
        w.write_record([format!("{y:.9e}"), format!("{p:.9e}"), format!("{q:.9e}")])?;
    }
    w.into_inner().map_err(|e| csv::Error::from(std::io::Error::other(e.to_string())))
}

/// Write `face-load.csv` and the `face-load` figure; returns the figure's (stem, caption).
pub(super) fn write_face_load_figure(f: &FaceLoadOut, dir: &Path, u: DisplayUnits) -> Result<(String, String), ReportError> {
    let csv = face_load_csv(f).map_err(|e| ReportError::Render { path: dir.join("face-load.csv"), message: e.to_string() })?;
    write_atomic(&dir.join("face-load.csv"), &csv)?;
    let l = &f.load;
    let total: f64 = l.slice_load_n.iter().sum();
    let title =
        format!("face load of the {} design at the design load T_p = {}, pair at the pitch point", f.design, u.torque_text(l.torque_nm, 1));
    let label = format!("{}, K_Hβ = {:.3}", f.design, l.face_load_factor);
    crate::contact::figures::write_face_load(dir, &[(label, l.y_m.clone(), l.line_load_n_per_m.clone())], &title)?;
    let caption = format!(
        "Face load distribution of the {} design at the design load (relief.peak_torque = {}) with the config's misalignment (and with `contact.support_misalignment` the supports' γ' W at this load): line load per slice across the face of the pair at the pitch point ({} slices, {} loaded), K_Hβ = max/mean line load = {:.4}; the slices carry {} of the mesh load W = T/r_bp = {} (all pairs at this position: {}). Data: face-load.csv (SI).",
        f.design,
        u.torque_text(l.torque_nm, 2),
        l.y_m.len(),
        l.loaded_slices,
        l.face_load_factor,
        u.force_text(total, 2),
        u.force_text(l.mesh_load_n, 2),
        u.force_text(l.position_load_n, 2)
    );
    Ok(("face-load".into(), caption))
}

/// Torques of the report's sweeps: the map torques without 0, at most 20 points.
pub(super) fn sweep_torques(ev: &Evaluator) -> Vec<f64> {
    let t: Vec<f64> = ev.map_torques().into_iter().filter(|&t| t > 0.0).collect();
    let step = t.len().div_ceil(20);
    t.into_iter().step_by(step.max(1)).collect()
}

/// A metric against torque over a duty cycle's speeds: at each torque (in the order of
/// `points`) the speed-weighted mean Σ w_s f(T, ω_s) / Σ w_s over `speeds` = `(ω_s, w_s)`
/// (one speed: its value). A point missing or not finite at one speed makes a gap.
pub fn speed_weighted(points: &[PointResult], speeds: &[(f64, f64)], f: &dyn Fn(&PointResult) -> f64) -> (Vec<f64>, Vec<f64>) {
    let mut torques: Vec<f64> = Vec::new();
    for p in points {
        if !torques.contains(&p.torque_nm) {
            torques.push(p.torque_nm);
        }
    }
    let wsum: f64 = speeds.iter().map(|s| s.1).sum();
    let at = |t: f64| -> f64 {
        let mut sum = 0.0;
        for &(w, weight) in speeds {
            match points.iter().find(|p| p.torque_nm == t && p.speed_rad_s == w) {
                Some(p) if f(p).is_finite() => sum += weight * f(p),
                _ => return f64::NAN,
            }
        }
        sum / wsum
    };
    let y = torques.iter().map(|&t| at(t)).collect();
    (torques, y)
}

/// The speeds of a figure title: one speed, or the duty cycle's set and its weighting.
pub(super) fn speeds_title(speeds: &[(f64, f64)]) -> String {
    match speeds {
        [(w, _)] => format!("at {:.0} rpm", rad_s_to_rpm(*w)),
        _ => {
            let rpm: Vec<f64> = speeds.iter().map(|(w, _)| rad_s_to_rpm(*w)).collect();
            let (lo, hi) = (rpm.iter().cloned().fold(f64::INFINITY, f64::min), rpm.iter().cloned().fold(0.0, f64::max));
            format!("over {} speeds, {lo:.0}–{hi:.0} rpm", speeds.len())
        }
    }
}

/// The speeds and weights of a speed-weighted figure, for its caption (empty for one speed).
pub(super) fn speeds_caption(speeds: &[(f64, f64)]) -> String {
    if speeds.len() < 2 {
        return String::new();
    }
    let rpm: Vec<String> = speeds.iter().map(|(w, s)| format!("{:.0} rpm × {s:.2}", rad_s_to_rpm(*w))).collect();
    format!("; at each torque the speed-weighted mean over {}", rpm.join(", "))
}

pub(super) fn style(i: usize, name: &str, s: Series) -> Series {
    let s = s.with_color(i);
    match name {
        "none" => s.dotted(),
        "optimum" => s.with_markers(),
        "ste-only" => s.dash_dot(),
        _ => s.dashed(),
    }
}

/// A scatter of many points as several series of ≤ 60 points (the line plot thins
/// the markers of dense series); only the first carries the legend label.
pub(super) fn scatter_all(mut p: LinePlot, label: &str, x: Vec<f64>, y: Vec<f64>, color: usize) -> LinePlot {
    for (i, (cx, cy)) in x.chunks(60).zip(y.chunks(60)).enumerate() {
        let l = if i == 0 { label } else { "" };
        p = p.with_series(Series::scatter(l, cx.to_vec(), cy.to_vec()).with_color(color));
    }
    p
}

/// Pareto front (lower-left) of `(x, y)` points: indices sorted by x.
pub fn pareto_front(pts: &[(f64, f64)]) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..pts.len()).filter(|&i| pts[i].0.is_finite() && pts[i].1.is_finite()).collect();
    idx.sort_by(|&a, &b| pts[a].0.total_cmp(&pts[b].0).then(pts[a].1.total_cmp(&pts[b].1)).then(a.cmp(&b)));
    let mut front = Vec::new();
    let mut best_y = f64::INFINITY;
    for i in idx {
        if pts[i].1 < best_y {
            best_y = pts[i].1;
            front.push(i);
        }
    }
    front
}

/// A figure to save: the figure, its file stem and its caption.
pub type FigureOut = (Figure, &'static str, String);

/// Draws and saves the report's figures; returns the stem and caption of each, in order.
pub(super) fn figures(
    ev: &Evaluator,
    result: &OptimizeResult,
    summary: &Summary,
    evals: &[Evaluation],
    dir: &Path,
) -> Result<Vec<(String, String)>, ReportError> {
    let mut out = Vec::new();
    let mut save = |(fig, stem, caption): FigureOut| -> Result<(), ReportError> {
        save_figure_default(&fig, &dir.join(stem))?;
        out.push((stem.to_string(), caption));
        Ok(())
    };
    let designs: Vec<ReliefDesign> = evals.iter().map(|e| e.design.clone()).collect();
    let u = units(ev);
    for f in landscape(ev, result, &designs) {
        save(f)?;
    }
    save(convergence(result))?;
    save(vs_torque(ev, &designs))?;
    save(harris(ev, &designs))?;
    if let Some(f) = pareto(result, evals, u) {
        save(f)?;
    }
    let chart = &summary.manufacturing.chart;
    if !chart.teeth.is_empty() {
        let caption = format!(
            "Profile chart (K-chart) of the {} design: deviation from the involute vs roll angle and vs diameter per gear, start of modification marked, tolerance band dashed.",
            chart.design
        );
        save((chart_figure(ev.model.pair(), chart).into(), "profile-chart", caption))?;
    }
    Ok(out)
}

/// Cells per axis of the interpolated landscape.
pub const LANDSCAPE_CELLS: usize = 81;

/// J of one record for the maps: the objective of a feasible evaluation, else NaN.
pub(super) fn map_value(e: &Evaluation) -> f64 {
    if e.status == Status::Ok {
        e.objective
    } else {
        f64::NAN
    }
}

/// J over (amount, length) from every evaluation `(a_m, l_m, J)` (J NaN: infeasible or
/// not evaluable), interpolated onto a [`LANDSCAPE_CELLS`]² grid over the bounds by
/// Sibson's natural-neighbour interpolation (Sibson 1981, "A brief description of natural
/// neighbour interpolation"; the `spade` crate) of the feasible evaluations, in
/// coordinates scaled to the unit square. A cell whose nearest evaluation is infeasible or
/// not evaluable stays NaN (grey). Returns the cell centres (µm, mm) and `z[i_l][i_a]`.
pub fn interpolated_landscape(
    evaluations: &[(f64, f64, f64)],
    (alo, ahi): (f64, f64),
    (llo, lhi): (f64, f64),
) -> (Vec<f64>, Vec<f64>, Vec<Vec<f64>>) {
    use spade::{DelaunayTriangulation, HasPosition, Point2, Triangulation};
    struct Site {
        at: Point2<f64>,
        j: f64,
    }
    impl HasPosition for Site {
        type Scalar = f64;
        fn position(&self) -> Point2<f64> {
            self.at
        }
    }
    let unit = |a: f64, l: f64| Point2::new((a - alo) / (ahi - alo), (l - llo) / (lhi - llo));
    let (mut all, mut feasible) = (DelaunayTriangulation::<Site>::new(), DelaunayTriangulation::<Site>::new());
    for &(a, l, j) in evaluations.iter().filter(|e| e.0.is_finite() && e.1.is_finite()) {
        // an insertion fails only for a non-finite or huge coordinate (filtered above)
        let _ = all.insert(Site { at: unit(a, l), j });
        if j.is_finite() {
            let _ = feasible.insert(Site { at: unit(a, l), j });
        }
    }
    let n = LANDSCAPE_CELLS;
    let centre = |lo: f64, hi: f64, k: usize| lo + (hi - lo) * k as f64 / (n - 1) as f64;
    let nn = feasible.natural_neighbor();
    let z = (0..n)
        .map(|il| {
            (0..n)
                .map(|ia| {
                    // cell centres on the bounds, pulled inside by 1e-9 of the box: the
                    // evaluated bounds lie on the hull only to rounding
                    let u = unit(centre(alo, ahi, ia), centre(llo, lhi, il));
                    let q = Point2::new(u.x.clamp(1e-9, 1.0 - 1e-9), u.y.clamp(1e-9, 1.0 - 1e-9));
                    match all.nearest_neighbor(q) {
                        // outside the hull of the feasible evaluations natural-neighbour
                        // interpolation declines: the nearest feasible value stands in
                        Some(v) if v.data().j.is_finite() => nn
                            .interpolate(|s| s.data().j, q)
                            .or_else(|| feasible.nearest_neighbor(q).map(|s| s.data().j))
                            .unwrap_or(f64::NAN),
                        _ => f64::NAN,
                    }
                })
                .collect()
        })
        .collect();
    ((0..n).map(|k| centre(alo, ahi, k) * 1e6).collect(), (0..n).map(|k| centre(llo, lhi, k) * 1e3).collect(), z)
}

/// Marks the designs inside the map's box; returns the map and the designs outside it.
pub(super) fn mark_designs(
    mut hm: HeatMap,
    designs: &[ReliefDesign],
    at: &dyn Fn(&ReliefDesign) -> (f64, f64),
    u: DisplayUnits,
) -> (HeatMap, Vec<String>) {
    let (alo, ahi) = (hm.x[0], hm.x[hm.x.len() - 1]);
    let (llo, lhi) = (hm.y[0], hm.y[hm.y.len() - 1]);
    let mut outside = Vec::new();
    for d in designs {
        let (a, l) = at(d);
        if (alo..=ahi).contains(&a) && (llo..=lhi).contains(&l) {
            hm = hm.with_marker(a, l, d.name.clone());
        } else if d.name != "none" {
            outside.push(format!(
                "{} ({a:.p$} {}, {l:.q$} {})",
                d.name,
                u.length_unit(),
                u.big_unit(),
                p = u.small_decimals(1),
                q = u.big_decimals(2)
            ));
        }
    }
    (hm, outside)
}

/// Figure 1, the landscape. Pinion and gear relieved together: J over (amount, length)
/// interpolated from every evaluation ([`interpolated_landscape`]), the evaluations
/// dotted. Separate coupling: the slices of [`landscape_slices`].
pub fn landscape(ev: &Evaluator, result: &OptimizeResult, designs: &[ReliefDesign]) -> Vec<FigureOut> {
    if ev.spec.coupling == crate::objective::Coupling::Separate {
        return landscape_slices(ev, result, designs);
    }
    let b = ev.spec.bounds;
    let pts: Vec<(f64, f64, f64)> = result.records.iter().map(|r| (r.x[0], r.x[1], map_value(&r.eval))).collect();
    let (x, y, z) = interpolated_landscape(&pts, b.amount_m, b.length_m);
    let u = units(ev);
    let (x, y) = if u == DisplayUnits::Si {
        (x, y)
    } else {
        (x.iter().map(|a| u.length(a * 1e-6)).collect(), y.iter().map(|l| u.big(l * 1e-3)).collect())
    };
    let hm = HeatMap::new(
        format!("Objective J over relief amount and length ({})", ev.spec.name),
        format!("relief amount ({})", u.length_unit()),
        format!("relief roll length ({})", u.big_unit()),
        "objective J (–)",
        x,
        y,
        z,
    )
    .with_points(pts.iter().map(|p| (u.length(p.0), u.big(p.1))).collect(), "evaluated designs");
    let (hm, outside) = mark_designs(hm, designs, &|d| (u.length(mean_amount(d)), u.big(mean_length(d))), u);
    let mut cap = format!(
        "Objective J interpolated (natural neighbour, {n} × {n} cells) from all {} evaluations (dots: the {}-point grid, the random samples and the Nelder–Mead steps; grey: nearest evaluation infeasible or not evaluable), with the optimum and the classical designs marked",
        pts.len(),
        ev.spec.optimizer.grid * ev.spec.optimizer.grid,
        n = LANDSCAPE_CELLS
    );
    if !outside.is_empty() {
        cap.push_str(&format!("; outside the box: {}", outside.join(", ")));
    }
    if let Some((c0, c1)) = b.crowning_m {
        cap.push_str(&format!(
            "; the lead crowning is a design variable ({}): the evaluations at every crowning are projected onto the amount–length plane",
            u.small_range_text(c0, Some(c1), 2)
        ));
    }
    vec![(hm.into(), "landscape", cap + ".")]
}

/// Separate coupling: J over one gear's (amount, length) with the other gear's relief held
/// at the optimum's, for the pinion and for the gear: two slices through the optimum of
/// the 4-variable problem, each evaluated afresh on the objective's `grid` × `grid` points.
pub(super) fn landscape_slices(ev: &Evaluator, result: &OptimizeResult, designs: &[ReliefDesign]) -> Vec<FigureOut> {
    use rayon::prelude::*;
    let best = &result.best().x;
    let (amounts, lengths) = &result.grid_axes;
    let u = units(ev);
    let mut out = Vec::new();
    for (k, who, stem) in [(0, "pinion", "landscape-pinion"), (2, "gear", "landscape-gear")] {
        let xs: Vec<Vec<f64>> = lengths
            .iter()
            .flat_map(|&l| {
                amounts.iter().map(move |&a| {
                    let mut x = best.clone();
                    x[k] = a;
                    x[k + 1] = l;
                    x
                })
            })
            .collect();
        let j: Vec<f64> = xs.par_iter().map(|x| map_value(&ev.evaluate(&ev.design("slice", x)))).collect();
        let z: Vec<Vec<f64>> = j.chunks(amounts.len()).map(|c| c.to_vec()).collect();
        let other = if k == 0 { "gear" } else { "pinion" };
        let (ua, ul) = (u.length_unit(), u.big_unit());
        let held = format!("{} {ua} / {} {ul}", u.small_cell(best[2 - k], 1), u.mm_cell(best[3 - k], 2));
        let hm = HeatMap::new(
            format!("J over the {who}'s relief, {other} at the optimum's {held} ({})", ev.spec.name),
            format!("{who} relief amount ({ua})"),
            format!("{who} relief roll length ({ul})"),
            "objective J (–)",
            amounts.iter().map(|&a| u.length(a)).collect(),
            lengths.iter().map(|&l| u.big(l)).collect(),
            z,
        );
        let tooth = |d: &ReliefDesign| if k == 0 { d.pinion } else { d.gear };
        let (hm, outside) = mark_designs(hm, designs, &|d| tooth(d).map_or((0.0, 0.0), |r| (u.length(r.amount_m), u.big(r.length_m))), u);
        let mut cap = format!(
            "Slice through the optimum: J over the {who}'s relief amount and length on a {} × {} grid ({} fresh evaluations), the {other}'s relief held at the optimum's {held} (grey: infeasible or not evaluable); designs marked at their {who} relief",
            amounts.len(),
            lengths.len(),
            xs.len()
        );
        if !outside.is_empty() {
            cap.push_str(&format!("; outside the box: {}", outside.join(", ")));
        }
        out.push((hm.into(), stem, cap + "."));
    }
    out
}

/// 2. Convergence: the objective of every feasible evaluation and the best so far.
pub fn convergence(result: &OptimizeResult) -> FigureOut {
    let bsf = result.best_so_far();
    let xs: Vec<f64> = (1..=bsf.len()).map(|i| i as f64).collect();
    let (fx, fy): (Vec<f64>, Vec<f64>) =
        result.records.iter().filter(|r| r.eval.status == Status::Ok).map(|r| ((r.index + 1) as f64, r.eval.cost)).unzip();
    let ngrid = result.records.iter().filter(|r| r.stage == crate::optimize::Stage::Grid).count() as f64;
    let conv = scatter_all(LinePlot::new("Convergence", "evaluation (–)", "objective J (–)"), "evaluated designs (feasible)", fx, fy, 7)
        .with_series(Series::line(format!("best so far (final J = {:.4})", result.best().eval.cost), xs, bsf).with_color(0))
        .with_vline(ngrid + 0.5, "end of global grid");
    let conv = if result.best().eval.cost > 0.0 { conv.with_log_y() } else { conv };
    (
        conv.into(),
        "convergence",
        format!(
            "Objective of every feasible evaluation and the best so far; {} evaluations, Nelder–Mead after the grid.",
            result.records.len()
        ),
    )
}

/// 3. Metrics vs torque: p-p bearing forces, STE and DTE of every design, speed-weighted over the duty cycle's speeds ([`speed_weighted`]).
pub fn vs_torque(ev: &Evaluator, designs: &[ReliefDesign]) -> FigureOut {
    let torques = sweep_torques(ev);
    let (s, w) = ev.speeds();
    let speeds: Vec<(f64, f64)> = s.into_iter().zip(w).collect();
    let sweeps: Vec<Result<Vec<PointResult>, String>> = designs.iter().map(|d| ev.points(d, &torques, true)).collect();
    let u = units(ev);
    let tlabel = format!("pinion torque ({})", u.torque_unit());
    let panel = |title: &str, ylabel: &str, f: &dyn Fn(&PointResult) -> f64| {
        let mut p = LinePlot::new(title, &tlabel, ylabel);
        for (i, (d, s)) in designs.iter().zip(&sweeps).enumerate() {
            if let Ok(pts) = s {
                let (x, y) = speed_weighted(pts, &speeds, f);
                let x = x.iter().map(|&t| u.torque(t)).collect();
                p = p.with_series(style(i, &d.name, Series::line(d.name.clone(), x, y)));
            }
        }
        p.with_vline(u.torque(ev.spec.largest_duty_torque_nm()), "largest duty-cycle torque")
    };
    let (fl, sl) = (u.force_unit(), u.length_unit());
    let grid = Grid::new(format!("p-p responses vs torque {} ({} friction)", speeds_title(&speeds), ev.friction.name()), 2)
        .with_panel(panel("p-p LOA bearing force", &format!("p-p F_LOA ({fl})"), &|p| u.force(Metric::LoaPp.at(p))))
        .with_panel(panel("p-p OLOA bearing force", &format!("p-p F_OLOA ({fl})"), &|p| u.force(Metric::OloaPp.at(p))))
        .with_panel(panel("p-p static transmission error", &format!("p-p STE ({sl})"), &|p| u.length(Metric::StePp.at(p))))
        .with_panel(panel("p-p dynamic transmission error", &format!("p-p DTE ({sl})"), &|p| u.length(Metric::DtePp.at(p))));
    let failed: Vec<String> =
        designs.iter().zip(&sweeps).filter_map(|(d, s)| s.as_ref().err().map(|e| format!("{}: {e}", d.name))).collect();
    let mut cap = "p-p pinion bearing forces along and off the line of action, p-p STE and p-p DTE vs pinion torque for the perfect involute, the classical short, medium and long reliefs, the STE-only optimum and the optimum".to_string()
        + &speeds_caption(&speeds);
    if !failed.is_empty() {
        cap.push_str(&format!(" (not drawn: {})", failed.join("; ")));
    }
    (grid.into(), "vs_torque", cap + ".")
}

/// 4. Harris map: p-p STE vs torque (static model) of every design.
pub(super) fn harris(ev: &Evaluator, designs: &[ReliefDesign]) -> FigureOut {
    let model = ev.model;
    let k = |s: f64| model.k(s);
    let ht: Vec<f64> = ev.map_torques();
    let u = units(ev);
    let xt: Vec<f64> = ht.iter().map(|&t| u.torque(t)).collect();
    let mut harris = LinePlot::new("Harris map", format!("pinion torque ({})", u.torque_unit()), format!("p-p STE ({})", u.length_unit()));
    for (i, d) in designs.iter().enumerate() {
        let y: Vec<f64> = model.static_model(d, &k).harris(&ht).iter().map(|&v| u.length(v)).collect();
        let s = Series::line(d.name.clone(), xt.clone(), y).with_color(i);
        harris = harris.with_series(if d.name == "optimum" { s } else { s.dashed() });
    }
    let harris = harris
        .with_vline(u.torque(model.config.relief_peak_torque_nm), "design load (relief.peak_torque)")
        .with_vline(u.torque(ev.spec.largest_duty_torque_nm()), "largest duty-cycle torque");
    (
        harris.into(),
        "harris",
        "Harris map (p-p STE vs torque, static model) of the optimum (solid) and of the classical designs (dashed).".into(),
    )
}

/// 5. Pareto front of duty-cycle mean p-p STE vs p-p OLOA bearing force (none if no OLOA value is finite).
pub(super) fn pareto(result: &OptimizeResult, evals: &[Evaluation], u: DisplayUnits) -> Option<FigureOut> {
    let pts: Vec<(f64, f64)> = result
        .records
        .iter()
        .map(|r| {
            if r.eval.status == Status::Ok {
                (u.length(r.eval.term(Metric::StePp).mean_si), u.force(r.eval.term(Metric::OloaPp).mean_si))
            } else {
                (f64::NAN, f64::NAN)
            }
        })
        .collect();
    if !pts.iter().any(|p| p.1.is_finite()) {
        return None;
    }
    let front = pareto_front(&pts);
    let (ax, ay): (Vec<f64>, Vec<f64>) = pts.iter().filter(|p| p.0.is_finite() && p.1.is_finite()).cloned().unzip();
    let (px, py): (Vec<f64>, Vec<f64>) = front.iter().map(|&i| pts[i]).unzip();
    let pf = LinePlot::new(
        "Pareto front: p-p STE vs p-p OLOA bearing force",
        format!("duty-cycle mean p-p STE ({})", u.length_unit()),
        format!("duty-cycle mean p-p OLOA bearing force ({})", u.force_unit()),
    );
    let mut pf = scatter_all(pf, "evaluations", ax, ay, 7).with_series(Series::line("non-dominated", px, py).with_color(0).with_markers());
    for (i, e) in evals.iter().enumerate() {
        if e.status == Status::Ok && e.term(Metric::OloaPp).mean_si.is_finite() {
            pf = pf.with_series(
                Series::scatter(
                    e.design.name.clone(),
                    vec![u.length(e.term(Metric::StePp).mean_si)],
                    vec![u.force(e.term(Metric::OloaPp).mean_si)],
                )
                .with_color(i + 1),
            );
        }
    }
    Some((pf.into(), "pareto", "Duty-cycle mean p-p STE vs p-p OLOA bearing force of every feasible evaluation, the non-dominated front, the classical designs and the optimum.".into()))
}

pub(super) fn mean_length(d: &ReliefDesign) -> f64 {
    let l: Vec<f64> = [d.pinion, d.gear].iter().flatten().map(|r| r.length_m).collect();
    if l.is_empty() {
        0.0
    } else {
        l.iter().sum::<f64>() / l.len() as f64
    }
}
