//! The text of the optimizer report: recommendation, ranking, metrics, checks, manufacturing.

use super::*;

/// The manufacturing section of the report: one row per relieved gear.
pub(super) fn manufacturing_table(m: &ManufacturingOut, u: DisplayUnits) -> (Vec<String>, Vec<Vec<String>>) {
    let (a, l) = (u.length_unit(), u.big_unit());
    let h = [
        "gear".to_string(),
        "shape".into(),
        format!("amount at tip ({a})"),
        format!("start-of-modification diameter ({l})"),
        "start roll angle (deg)".into(),
        format!("roll length ({l})"),
        "tip diameter / roll angle".into(),
        "tolerance (amount, length)".into(),
        format!("start diameter over the band ({l})"),
        "to the shop (rounded)".into(),
    ];
    let rows = m
        .chart
        .teeth
        .iter()
        .map(|t| {
            vec![
                t.gear.to_string(),
                shape_name(t.shape).to_string(),
                u.small_cell(t.amount_m, 2),
                u.mm_cell(t.start_diameter_m, 3),
                f(t.start_roll_angle_deg, 2),
                u.mm_cell(t.length_m, 3),
                format!("{} {l} / {} deg", u.mm_cell(t.tip_diameter_m, 3), f(t.tip_roll_angle_deg, 2)),
                format!("±{}, ±{}", u.small_text(t.amount_tolerance_m, 1), u.mm_text(t.length_tolerance_m, 2)),
                format!("{} … {}", u.mm_cell(t.start_diameter_band_m.0, 2), u.mm_cell(t.start_diameter_band_m.1, 2)),
                format!(
                    "{} at the tip from d = {} ({} deg)",
                    u.small_text(t.rounded.amount_m, decimals(m.chart.amount_resolution_m * 1e6)),
                    shop_diameter(t.rounded.start_diameter_m, decimals(m.chart.diameter_resolution_m * 1e3), u),
                    f(t.rounded.start_roll_angle_deg, 2)
                ),
            ]
        })
        .collect();
    (h.to_vec(), rows)
}

/// A rounded diameter for the shop: `90.1 mm`, or `3.547 in (90.1 mm)` with two decimals
/// more in inches than in mm, so the inch value keeps the mm resolution (0.1 mm ≈ 0.004 in).
fn shop_diameter(m: f64, decimals: usize, u: DisplayUnits) -> String {
    match u {
        DisplayUnits::Si => u.mm_text(m, decimals),
        DisplayUnits::Us => format!("{:.p$} in ({:.decimals$} mm)", u.big(m), m * 1e3, p = decimals + 2),
    }
}

/// Decimals that show a resolution of `step` (in display units): 1 → 0, 0.1 → 1, 0.05 → 2.
pub(super) fn decimals(step: f64) -> usize {
    (0..6).find(|&d| (step * 10f64.powi(d as i32)).fract().abs() < 1e-9 || (step * 10f64.powi(d as i32)).fract() > 1.0 - 1e-9).unwrap_or(6)
}

/// The paragraph under the manufacturing table.
pub(super) fn manufacturing_text(ev: &Evaluator, m: &ManufacturingOut) -> String {
    let mut s = if m.recommended {
        format!("The recommended {} design as a grinding instruction.", m.chart.design)
    } else {
        format!("NOT A RECOMMENDATION: no design is feasible; this is the least-violating design ({}), for reference only.", m.chart.design)
    };
    s.push_str(&format!(
        " Rounded to {} in amount and {} in start-of-modification diameter (objective [manufacturing]); the rounded design has J = {} ({}). The tolerance band (dashed in profile-chart) is the envelope of amount ± tolerance and roll length ± tolerance. Deviation from the involute is negative where material is removed; the roll angle is measured from the base circle.",
        units(ev).small_text(m.chart.amount_resolution_m, decimals(m.chart.amount_resolution_m * 1e6)),
        shop_diameter(m.chart.diameter_resolution_m, decimals(m.chart.diameter_resolution_m * 1e3), units(ev)),
        f(m.rounded_objective, 4),
        m.rounded_status
    ));
    if ev.spec.shape != ev.model.config.relief_shape {
        s.push_str(&format!(
            " Note: this run's relief shape is {}, while the classical comparison designs (short, medium, long) are {} (the config's relief.shape).",
            shape_name(ev.spec.shape),
            shape_name(ev.model.config.relief_shape)
        ));
    }
    s
}

/// Why nothing is recommended: the least-violating design and how far each constraint is missed.
pub(super) fn infeasible_text(
    evals: &[Evaluation],
    lv: Option<usize>,
    checks: &[ConstraintCheck],
    evaluations: usize,
    u: DisplayUnits,
) -> String {
    let mut s = format!(
        "No feasible design: none of the {evaluations} designs the optimizer evaluated, nor the classical and STE-only designs, satisfies the constraints, so nothing is recommended."
    );
    match lv {
        Some(i) => {
            let e = &evals[i];
            s.push_str(&format!(
                " The least-violating design is {} ({}; summed relative violation {:.4}); its constraints: ",
                e.design.name,
                describe(&e.design, u),
                e.violation
            ));
            s.push_str(&checks.iter().map(ConstraintCheck::line).collect::<Vec<_>>().join("; "));
            s.push_str(". Relax a constraint or widen the design box.");
        }
        None => s.push_str(" No comparison design could be evaluated at all."),
    }
    s
}

pub(super) fn normalisation_text(ev: &Evaluator) -> String {
    let wd = ev.design_load_force_n();
    let parts: Vec<String> = ev
        .spec
        .terms
        .iter()
        .map(|t| {
            let r = match t.reference {
                Reference::DesignLoad => {
                    format!(
                        "the mean normal load at the design load, W_d = {} (the same for every point and every μ)",
                        units(ev).force_text(wd, 1)
                    )
                }
                Reference::Involute => "the perfect involute's value at the same torque and speed".into(),
                Reference::MeanLoad => "the mean normal load W = T/r_bp".into(),
                Reference::InputPower => "the input power T·Ω".into(),
                Reference::Bound => "the upper bound of the relief amount".into(),
            };
            format!("{} (weight {}) is divided by {r}", t.metric.name(), t.weight)
        })
        .collect();
    let mut s = format!("J = Σ weight × duty-cycle mean of (metric / reference): {}.", parts.join("; "));
    let involute: f64 = ev.spec.terms.iter().filter(|t| t.reference == Reference::Involute).map(|t| t.weight).sum();
    if involute > 0.0 {
        s.push_str(&format!(" The perfect involute's involute-normalised terms sum to {involute:.3}."));
    }
    if ev.spec.terms.iter().any(|t| t.reference == Reference::DesignLoad) {
        s.push_str(" Force terms divided by W_d add in newtons: J × W_d is the weighted duty-cycle mean p-p bearing force.");
    }
    s
}

/// The recommendation paragraph: the recommended design against the best classical relief,
/// the perfect involute and the STE-only optimum, its robustness, constraints and the designs not eligible.
pub(super) fn recommendation(
    ev: &Evaluator,
    evals: &[Evaluation],
    rows: &[DesignRow],
    rec: usize,
    region: Option<&crate::optimize::NearOptimal>,
) -> String {
    let classical_best = (1..evals.len() - 1)
        .filter(|&i| evals[i].status == Status::Ok && Classical::from_name(&evals[i].design.name).is_some())
        .min_by(|&a, &b| evals[a].cost.total_cmp(&evals[b].cost));
    let mut s = ranking_text(evals, rows, rec, classical_best, units(ev));
    if let Some(r) = region {
        s.push_str(&region_text(r, &evals[evals.len() - 1], units(ev)));
    }
    s.push_str(&worth_text(ev, evals, rec));
    s.push_str(&metrics_text(ev, evals, rows, rec));
    if let Some(i) = evals.iter().position(|e| e.design.name == "ste-only").filter(|&i| i != rec) {
        s.push_str(&ste_only_text(ev, evals, rows, rec, i));
    }
    s.push_str(&checks_text(ev, evals, rec, classical_best));
    s
}

/// The friction of the run in words: `μ_avg = 0.04` for the laws with a μ_avg, else the law's name.
pub(super) fn mu_text(ev: &Evaluator) -> String {
    use crate::dynamics::friction::FrictionModel as F;
    match ev.friction {
        F::Coulomb { mu_avg } | F::Smooth { mu_avg, .. } => format!("μ_avg = {mu_avg}"),
        F::None => "μ = 0 (no friction)".into(),
        ref other => format!("the {} friction law", other.name()),
    }
}

/// One region in words: `amount 2.1–6.3 µm, roll length 5.9–7.0 mm (14 lattice designs)`.
pub(crate) fn region_range_text(r: &crate::optimize::Region, u: DisplayUnits) -> String {
    let islands = if r.islands > 1 { format!(" in {} separate islands", r.islands) } else { String::new() };
    let bounds =
        if r.bounds_reached.is_empty() { String::new() } else { format!(", reaching the bound {}", r.bounds_reached.join(" and ")) };
    format!(
        "amount {}, roll length {} ({} designs{islands}{bounds})",
        u.small_range_text(r.amount_m.0, Some(r.amount_m.1), 2),
        u.mm_range_text(r.length_m.0, Some(r.length_m.1), 3),
        r.designs
    )
}

/// The near-optimal regions, the bounds the optimum sits on and why the recommended design was picked.
fn region_text(r: &crate::optimize::NearOptimal, opt: &Evaluation, u: DisplayUnits) -> String {
    let mut s = format!("The landscape is flat near the optimum ({}, J* = {:.5}): ", describe(&opt.design, u), r.best_objective);
    let parts: Vec<String> =
        r.regions.iter().map(|g| format!("within {:.0} % of J* lie {}", 100.0 * g.tolerance, region_range_text(g, u))).collect();
    s.push_str(&parts.join("; "));
    s.push_str(&format!(
        " (envelopes of the designs evaluated on a {} × {} lattice{}).",
        u.small_text(r.step_m.0, 2),
        u.mm_text(r.step_m.1, 3),
        if r.complete { "" } else { ", stopped at its design budget: the regions may be larger" }
    ));
    if !r.best_at_bound.is_empty() {
        s.push_str(&format!(
            " The optimum sits on the design bound {}: the objective still falls towards it, so the argmin is the bound, not an interior optimum.",
            r.best_at_bound.join(" and ")
        ));
    }
    s.push_str(&format!(
        " The recommended design is the one of the 1 % region furthest from its boundary and from the bounds: {:.2} manufacturing tolerances (±{}, ±{}) from the nearest design outside the region or bound, J = {:.5} ({:+.2} % of J*). ",
        r.pick.clearance,
        u.small_text(r.tolerance_m.0, 2),
        u.mm_text(r.tolerance_m.1, 2),
        r.pick.objective,
        100.0 * (r.pick.objective / r.best_objective - 1.0)
    ));
    if r.pick.clearance < 1.0 {
        s.push_str("The 1 % region is narrower than the manufacturing tolerance band: a design held to that band can leave it, so hold the tolerance tighter where the region is narrow or accept the loss shown by the 5 % region. ");
    }
    s
}

/// What the relief is worth: the recommended design's duty-mean total p-p bearing force
/// (LOA + OLOA) against the perfect involute's, at the run's friction.
fn worth_text(ev: &Evaluator, evals: &[Evaluation], rec: usize) -> String {
    let total = |e: &Evaluation| e.term(Metric::LoaPp).mean_si + e.term(Metric::OloaPp).mean_si;
    let (r, none) = (total(&evals[rec]), total(&evals[0]));
    if !(r.is_finite() && none.is_finite() && none > 0.0) {
        return String::new();
    }
    format!(
        "At {} the relief is worth {:.1} % of the bearing force: duty-cycle mean p-p LOA + OLOA pinion bearing force {} against the perfect involute's {}. ",
        mu_text(ev),
        100.0 * (1.0 - r / none),
        units(ev).force_text(r, 1),
        units(ev).force_text(none, 1)
    )
}

/// A relief design in words: amount and roll length, once if both gears are equal; the
/// lead crowning when the design sets it.
pub(super) fn describe(d: &ReliefDesign, u: DisplayUnits) -> String {
    let crowning = d.crowning_m.map_or(String::new(), |c| format!(", lead crowning {} on both gears", u.small_text(c, 2)));
    describe_relief(d, u) + &crowning
}

pub(super) fn describe_relief(d: &ReliefDesign, u: DisplayUnits) -> String {
    let relief = |t: ToothRelief| u.relief_text(t.amount_m, t.length_m, (2, 3));
    match (d.pinion, d.gear) {
        (Some(p), Some(g)) if (p.amount_m - g.amount_m).abs() < 1e-12 && (p.length_m - g.length_m).abs() < 1e-12 => {
            format!("{} of roll length on both gears", relief(p))
        }
        (Some(p), Some(g)) => format!("pinion {}, gear {}", relief(p), relief(g)),
        _ => "no relief".into(),
    }
}

/// A signed percentage with one decimal (`+4.2`), `–` when not finite.
fn signed(x: f64) -> String {
    if x.is_finite() {
        format!("{x:+.1}")
    } else {
        "–".into()
    }
}

/// Duty-cycle mean (SI) of metric `k` of an evaluation.
pub(super) fn mean_si(e: &Evaluation, k: Metric) -> f64 {
    e.term(k).mean_si
}

/// The recommended design and its objective, relative to the best classical relief and the perfect involute.
pub(super) fn ranking_text(evals: &[Evaluation], rows: &[DesignRow], rec: usize, classical_best: Option<usize>, u: DisplayUnits) -> String {
    let r = &evals[rec];
    let none = &evals[0];
    let mut s = format!("Recommended: the {} design ({}), objective J = {:.5}", rows[rec].design.name, describe(&r.design, u), r.objective);
    if let Some(c) = classical_best {
        let e = &evals[c];
        if c != rec {
            s.push_str(&format!(
                ", {:.1} % below the best classical relief ({}, J = {:.5})",
                100.0 * (e.objective - r.objective) / e.objective.abs().max(1e-12),
                e.design.name,
                e.objective
            ));
        } else {
            s.push_str(" — the classical design is not improved on by the optimizer within its budget");
        }
    }
    if none.status == Status::Ok && rec != 0 {
        s.push_str(&format!(
            " and {:.1} % below the perfect involute (J = {:.5})",
            100.0 * (none.objective - r.objective) / none.objective.abs().max(1e-12),
            none.objective
        ));
    }
    s.push_str(". ");
    s
}

/// The recommended design's mean bearing forces and p-p STE against the perfect involute.
pub(super) fn metrics_text(ev: &Evaluator, evals: &[Evaluation], rows: &[DesignRow], rec: usize) -> String {
    let (r, none, m, u) = (&evals[rec], &evals[0], mean_si, units(ev));
    let (n, a) = (|x: f64| u.force_text(x, 1), |x: f64| u.small_text(x, 2));
    let mut s = String::new();
    if r.points.iter().any(|p| Metric::LoaPp.at(p).is_finite()) {
        s.push_str(&format!(
            "Over the duty cycle its mean p-p LOA bearing force is {} (involute {}), mean p-p OLOA bearing force {} (involute {}), ",
            n(m(r, Metric::LoaPp)),
            n(m(none, Metric::LoaPp)),
            n(m(r, Metric::OloaPp)),
            n(m(none, Metric::OloaPp))
        ));
    }
    s.push_str(&format!(
        "mean p-p STE {} (involute {}), p-p STE at the duty cycle's largest torque {} {}.",
        a(m(r, Metric::StePp)),
        a(m(none, Metric::StePp)),
        u.torque_text(ev.spec.largest_duty_torque_nm(), 1),
        a(rows[rec].ste_pp_at_peak_m)
    ));
    s
}

/// The recommended design against the STE-only optimum (evaluation `i`): bearing forces, p-p STE at the design load and J.
pub(super) fn ste_only_text(ev: &Evaluator, evals: &[Evaluation], rows: &[DesignRow], rec: usize, i: usize) -> String {
    let (r, so, m, u) = (&evals[rec], &evals[i], mean_si, units(ev));
    let (n, a) = (|x: f64| u.force_text(x, 1), |x: f64| u.small_text(x, 2));
    let pct = |a: f64, b: f64| 100.0 * (a / b - 1.0);
    let design_load = ev.model.config.relief_peak_torque_nm;
    let ste_r = rows[rec].ste_pp_at_design_load_m;
    let ste_s = rows[i].ste_pp_at_design_load_m;
    let mut s = format!(
        " Against the STE-only optimum ({}), the classical design for minimum p-p STE at {},",
        describe(&so.design, u),
        u.torque_text(design_load, 1)
    );
    if m(r, Metric::OloaPp).is_finite() {
        s.push_str(&format!(
            " the mean p-p OLOA bearing force is {} vs {} ({} %), the mean p-p LOA bearing force {} vs {} ({} %),",
            n(m(r, Metric::OloaPp)),
            n(m(so, Metric::OloaPp)),
            signed(pct(m(r, Metric::OloaPp), m(so, Metric::OloaPp))),
            n(m(r, Metric::LoaPp)),
            n(m(so, Metric::LoaPp)),
            signed(pct(m(r, Metric::LoaPp), m(so, Metric::LoaPp)))
        ));
    }
    s.push_str(&format!(
        " and the p-p STE at {} is {} vs {} ({} %); objective J {} vs {}.",
        u.torque_text(design_load, 1),
        a(ste_r),
        a(ste_s),
        signed(pct(ste_r, ste_s)),
        f(r.objective, 5),
        f(so.objective, 5)
    ));
    s
}

/// The worst case over the manufacturing band, the constraint values and the designs not eligible.
pub(super) fn checks_text(ev: &Evaluator, evals: &[Evaluation], rec: usize, classical_best: Option<usize>) -> String {
    let r = &evals[rec];
    let mut s = String::new();
    if let Some(rb) = ev.spec.robust {
        s.push_str(&format!(
            " Over the manufacturing band ({}) its worst case is J = {}, against {} for the best classical design.",
            band_text(&rb, units(ev)),
            f(r.worst_objective, 5),
            classical_best.map_or("– (no feasible classical design)".into(), |c| f(evals[c].worst_objective, 5))
        ));
    }
    if ev.spec.shape != ev.model.config.relief_shape {
        let name = shape_name;
        s.push_str(&format!(
            " The run's relief shape is {}; the classical designs (short, medium, long) are {}, the config's relief.shape.",
            name(ev.spec.shape),
            name(ev.model.config.relief_shape)
        ));
    }
    if !ev.spec.constraints.is_empty() {
        let active: Vec<String> = ev.checks_over_band(r).iter().map(ConstraintCheck::line).collect();
        s.push_str(&format!(" Constraints: {}.", active.join("; ")));
    }
    let worse: Vec<String> = evals
        .iter()
        .enumerate()
        .filter(|(i, e)| *i != rec && e.status != Status::Ok)
        .map(|(_, e)| format!("{} ({})", e.design.name, e.status.text()))
        .collect();
    if !worse.is_empty() {
        s.push_str(&format!(" Not eligible: {}.", worse.join(", ")));
    }
    s
}

/// Every default the run used and every warning, as one paragraph of the report.
pub(super) fn defaults_text(summary: &Summary, spec: &crate::objective::ObjectiveSpec) -> String {
    let mut items: Vec<String> = summary.warnings.iter().map(|w| format!("Warning: {w}.")).collect();
    if summary.defaults.is_empty() {
        items.push("The objective file sets every key; no default of it is used.".into());
    } else {
        items.push(format!("Defaults of the objective file used: {}.", summary.defaults.join("; ")));
    }
    if let Some(d) = spec.design_load_nm {
        items.push(format!(
            "Design load (the config's relief.peak_torque, the load of the classical designs and of every percent load): {}; the duty cycle's largest torque: {}.",
            summary.display_units.torque_text(d, 4),
            summary.display_units.torque_text(spec.largest_duty_torque_nm(), 4)
        ));
    }
    items.join(" ")
}

/// The tolerance band in words: tolerances, independence, grid or Monte Carlo, aggregation.
pub(super) fn band_text(r: &crate::objective::Robustness, u: DisplayUnits) -> String {
    use crate::objective::Sampling;
    let how = match r.sampling {
        Sampling::Grid => format!("a {}⁴ grid", r.points),
        Sampling::MonteCarlo { samples, distribution, seed } => {
            let d = match distribution {
                crate::objective::Distribution::Uniform => "uniform",
                crate::objective::Distribution::Normal => "normal",
            };
            format!("{samples} seeded Monte Carlo draws ({d}, seed {seed})")
        }
    };
    let misalignment = if r.misalignment_tolerance_rad > 0.0 {
        format!(
            " and ±{:.4} mrad of shaft misalignment in the plane of action about the config's ({} band points in all)",
            r.misalignment_tolerance_rad * 1e3,
            r.band_points().len()
        )
    } else {
        String::new()
    };
    format!(
        "±{} in amount and ±{} in roll length, pinion and gear independently, on {how}{misalignment}; the objective is the {} case",
        u.small_text(r.amount_tolerance_m, 2),
        u.mm_text(r.length_tolerance_m, 2),
        match r.mode {
            crate::objective::RobustMode::Worst => "worst",
            crate::objective::RobustMode::Mean => "mean",
        }
    )
}
