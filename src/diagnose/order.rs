//! The as-built relief against the order (`diagnose --relief FILE`, issue 25 item 3).
//!
//! The ordered relief (a relief file, [`crate::model::load_ordered_relief`]) is part of
//! the nominal model (with `--friction`, the known friction too): the search then looks
//! for what differs from the order. After the diagnosis, the relief of each gear is fitted
//! on top of the final model (the per-gear relief of the order's shape, from the order's
//! amount and roll length, jointly with the mesh-stiffness calibration), with its 95 %
//! profile-likelihood intervals ([`super::interval`]). Each quantity q (amount at the tip,
//! roll length) is then compared with the order:
//!
//! - deviation Δq = q_measured − q_ordered, with the interval of q;
//! - **in tolerance** when |Δq| ≤ the drawing tolerance T (the relief file's
//!   `amount_tolerance` / `length_tolerance`, ± values), **out of tolerance** otherwise,
//!   and whether the 95 % interval lies inside [q_ordered − T, q_ordered + T], outside it,
//!   or reaches across its edge (the data then do not settle the verdict);
//! - without a tolerance in the file: "no tolerance given", and the interval's position
//!   relative to the ordered value (does it contain it).

use super::candidates::{Candidate, Effect, FromStarts, GearSide, TipReliefPerGear};
use super::fit::{fit_candidate, Problem};
use super::interval::{intervals, Interval};
use super::variant::ModelVariant;
use super::DiagnoseError;
use crate::geometry::relief::{ReliefDesign, Shape};
use crate::model::{OrderedRelief, ReliefTolerance};
use serde::Serialize;

/// One quantity of one gear's relief against the order.
#[derive(Debug, Clone, Serialize)]
pub struct QuantityCheck {
    /// `pinion` or `gear`.
    pub gear: String,
    /// `amount` (at the tip) or `length` (roll length along the LOA).
    pub quantity: String,
    /// Ordered value (m).
    pub ordered_m: f64,
    /// Measured (diagnosed) value (m).
    pub measured_m: f64,
    /// 95 % interval of the measured value (m).
    pub interval_m: (f64, f64),
    /// Drawing tolerance ± (m), when the relief file gives one.
    pub tolerance_m: Option<f64>,
    /// `in tolerance`, `out of tolerance` or `no tolerance given`.
    pub verdict: String,
    /// The sentence of the report.
    pub text: String,
}

/// The comparison of the as-built relief with the order (`summary.json` key `relief_order`).
#[derive(Debug, Clone, Serialize)]
pub struct OrderReport {
    /// The relief file's design name.
    pub design: String,
    /// Per gear and quantity.
    pub checks: Vec<QuantityCheck>,
    /// True when every quantity with a tolerance is in tolerance.
    pub all_in_tolerance: bool,
}

/// The ordered relief as the per-gear relief effect of the nominal model (a gear without
/// relief in the order: amount and length 0). Both gears must share one shape.
pub fn ordered_effect(d: &ReliefDesign) -> Result<TipReliefPerGear, DiagnoseError> {
    let shapes: Vec<Shape> = [d.pinion, d.gear].iter().flatten().filter(|t| t.amount_m > 0.0).map(|t| t.shape).collect();
    if shapes.windows(2).any(|w| w[0] != w[1]) {
        return Err(DiagnoseError::Invalid {
            field: "relief".into(),
            message: "the ordered relief gives the two gears different shapes; diagnose compares one shape for both".into(),
        });
    }
    let t = |r: Option<crate::geometry::relief::ToothRelief>| r.map_or((0.0, 0.0), |r| (r.amount_m, r.length_m));
    let ((pa, pl), (ga, gl)) = (t(d.pinion), t(d.gear));
    Ok(TipReliefPerGear {
        pinion_amount_m: pa,
        pinion_length_m: pl,
        gear_amount_m: ga,
        gear_length_m: gl,
        shape: shapes.first().copied().unwrap_or(Shape::Linear),
    })
}

/// The verdict and sentence of one quantity.
fn check(gear: &str, quantity: &str, ordered: f64, iv: &Interval, tol: Option<f64>) -> QuantityCheck {
    let (m, lo, hi) = (iv.value, iv.lo, iv.hi);
    let show = |x: f64| if quantity == "amount" { format!("{:.2} µm", x * 1e6) } else { format!("{:.3} mm", x * 1e3) };
    let head = format!(
        "{gear} relief {quantity}: measured {} (95 % interval {} … {}), ordered {}, deviation {}{}",
        show(m),
        show(lo),
        show(hi),
        show(ordered),
        if m >= ordered { "+" } else { "−" },
        show((m - ordered).abs())
    );
    let (verdict, text) = match tol {
        None => {
            let contains = lo <= ordered && ordered <= hi;
            let what = if contains { "contains the ordered value" } else { "excludes the ordered value" };
            ("no tolerance given".to_string(), format!("{head}: no tolerance given in the relief file; the interval {what}"))
        }
        Some(t) => {
            let (a, b) = (ordered - t, ordered + t);
            let inside = (m - ordered).abs() <= t;
            let settled = if lo >= a && hi <= b {
                "the whole 95 % interval lies inside the tolerance band"
            } else if hi < a || lo > b {
                "the whole 95 % interval lies outside the tolerance band"
            } else {
                "the 95 % interval reaches across the band's edge (the data do not settle it)"
            };
            let v = if inside { "in tolerance" } else { "out of tolerance" };
            (v.to_string(), format!("{head}: {v} (± {}; {settled})", show(t)))
        }
    };
    QuantityCheck {
        gear: gear.into(),
        quantity: quantity.into(),
        ordered_m: ordered,
        measured_m: m,
        interval_m: (lo, hi),
        tolerance_m: tol,
        verdict,
        text,
    }
}

/// Fits the per-gear relief of the order's shape on top of `v` (from the order) with its
/// intervals and compares it with the order. `None` when the relief cannot be fitted or
/// has no interval (not identifiable from these data).
pub fn compare(
    problem: &Problem<'_>,
    v: &ModelVariant,
    order: &OrderedRelief,
    calibrate: bool,
    k_base: usize,
    iters: u64,
) -> Option<OrderReport> {
    let o = ordered_effect(&order.design).ok()?;
    let start = vec![o.pinion_amount_m, o.pinion_length_m, o.gear_amount_m, o.gear_length_m];
    let registered: &dyn Candidate = super::candidates::tip_relief::shaped_candidate(true, o.shape);
    // from the order, and from the relief the diagnosis named (if any): the as-built
    // relief may lie far from the order
    let named: Option<Vec<f64>> = v.effects.iter().find_map(|e| match e {
        Effect::TipRelief(r) => {
            let on = |g: GearSide| if r.side == GearSide::Both || r.side == g { r.amount_m } else { 0.0 };
            Some(vec![on(GearSide::Pinion), r.length_m, on(GearSide::Gear), r.length_m])
        }
        Effect::TipReliefPerGear(r) => Some(vec![r.pinion_amount_m, r.pinion_length_m, r.gear_amount_m, r.gear_length_m]),
        _ => None,
    });
    let c = FromStarts { inner: registered, starts: std::iter::once(start).chain(named).collect() };
    // k_base: the parameters of the model without any relief fit (the caller leaves out a
    // named relief's; the ordered relief of the nominal model has none)
    let fitted = fit_candidate(problem, v, &c, calibrate, k_base, iters)?;
    let (_, iv) = intervals(problem, &fitted.variant, registered, calibrate, k_base + 4)?;
    let at = |name: &str| iv.iter().find(|i| i.parameter == name);
    let mut checks = Vec::new();
    for (gear, tol, amount, length) in
        [("pinion", order.pinion, o.pinion_amount_m, o.pinion_length_m), ("gear", order.gear, o.gear_amount_m, o.gear_length_m)]
    {
        let ReliefTolerance { amount_m: ta, length_m: tl } = tol;
        if amount <= 0.0 && ta.is_none() {
            continue; // no relief ordered on this gear and no tolerance to check
        }
        checks.push(check(gear, "amount", amount, at(&format!("{gear}_amount_m"))?, ta));
        checks.push(check(gear, "length", length, at(&format!("{gear}_length_m"))?, tl));
    }
    let all_in_tolerance = checks.iter().all(|c| c.verdict != "out of tolerance");
    Some(OrderReport { design: order.design.name.clone(), checks, all_in_tolerance })
}

/// The nominal model of a diagnosis: the ordered relief and the known friction.
pub fn nominal(order: Option<&OrderedRelief>, friction: Option<&Effect>) -> Result<ModelVariant, DiagnoseError> {
    let mut v = ModelVariant::nominal();
    if let Some(o) = order {
        v = v.with(Effect::TipReliefPerGear(ordered_effect(&o.design)?));
    }
    if let Some(f) = friction {
        v = v.with(f.clone());
    }
    Ok(v)
}
