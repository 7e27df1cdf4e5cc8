//! Evaluation of one relief design over the duty cycle: static model and dynamics at
//! every operating point (rayon over torques, results in order), normalised terms,
//! constraints, robustness band, penalties.

use super::spec::{Constraint, ConstraintMetric, Coupling, LoadSelector, Metric, ObjectiveSpec, Reference, RobustMode};
use crate::analysis::PairModel;
use crate::dynamics::friction::FrictionModel;
use crate::dynamics::{self, OperatingPoint};
use crate::error::{Error, Result};
use crate::geometry::relief::{ReliefDesign, ToothRelief};
use rayon::prelude::*;
use serde::Serialize;

/// Cost of a design the model cannot evaluate (finite, so Nelder–Mead never sees NaN).
pub const FAILED_COST: f64 = 1e4;
/// Base cost of an infeasible design (added to the summed relative violations).
pub const INFEASIBLE_COST: f64 = 1e3;

/// Metrics of one design at one operating point (SI units; NaN = not computed).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointMetrics {
    /// Pinion torque (N·m).
    pub torque_nm: f64,
    /// Pinion speed (rad/s).
    pub speed_rad_s: f64,
    /// Duty-cycle weight (sums to 1 over the run's points).
    pub weight: f64,
    /// p-p STE of the static model (m).
    pub ste_pp_m: f64,
    /// p-p DTE (m).
    pub dte_pp_m: f64,
    /// p-p pinion bearing force along the LOA (N).
    pub loa_pp_n: f64,
    /// p-p pinion bearing force off the LOA (N).
    pub oloa_pp_n: f64,
    /// Mean friction power loss (W).
    pub power_loss_w: f64,
    /// Dynamic contact was lost somewhere in the period (informative).
    pub contact_lost: bool,
}

impl PointMetrics {
    /// The value of `m` (SI); `relief_amount` is not a point metric (NaN).
    pub fn get(&self, m: Metric) -> f64 {
        match m {
            Metric::LoaPp => self.loa_pp_n,
            Metric::OloaPp => self.oloa_pp_n,
            Metric::StePp => self.ste_pp_m,
            Metric::DtePp => self.dte_pp_m,
            Metric::PowerLoss => self.power_loss_w,
            Metric::ReliefAmount => f64::NAN,
        }
    }
}

/// Outcome of an evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", content = "message", rename_all = "kebab-case")]
pub enum Status {
    /// Evaluated and feasible.
    Ok,
    /// Evaluated, violates a constraint.
    Infeasible(String),
    /// Not evaluable (invalid design, no stable periodic solution): penalised.
    Failed(String),
}

impl Status {
    /// Short text for logs.
    pub fn text(&self) -> String {
        match self {
            Status::Ok => "ok".into(),
            Status::Infeasible(m) => format!("infeasible: {m}"),
            Status::Failed(m) => format!("failed: {m}"),
        }
    }
}

/// One term of an evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TermValue {
    /// Metric.
    pub metric: Metric,
    /// Duty-cycle mean of metric/reference (dimensionless; NaN if not computed).
    pub normalised: f64,
    /// Duty-cycle mean of the metric (SI; NaN if not computed).
    pub mean_si: f64,
}

/// A design evaluated over the duty cycle.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// The design.
    pub design: ReliefDesign,
    /// Every metric as a term (in [`Metric::ALL`] order), whether weighted or not.
    pub terms: Vec<TermValue>,
    /// Objective J (robust aggregate if a band is set; NaN if failed).
    pub objective: f64,
    /// J at the nominal design.
    pub nominal_objective: f64,
    /// Largest J over the tolerance band (= nominal without a band).
    pub worst_objective: f64,
    /// Summed relative constraint violation (0 = feasible).
    pub violation: f64,
    /// What the optimizer minimises: J, or a penalty (module docs).
    pub cost: f64,
    /// Outcome.
    pub status: Status,
    /// Nominal metrics at each operating point.
    pub points: Vec<PointMetrics>,
}

impl Evaluation {
    /// The term of `m`.
    pub fn term(&self, m: Metric) -> TermValue {
        self.terms[m.index()]
    }
}

/// Evaluates designs for one pair and one objective; holds everything that does not
/// depend on the design (the pair model with its stiffness, the friction model, the
/// operating points and the perfect involute's reference metrics).
pub struct Evaluator<'a> {
    /// The pair.
    pub model: &'a PairModel,
    /// The objective.
    pub spec: &'a ObjectiveSpec,
    /// Friction model of the run.
    pub friction: FrictionModel,
    /// Compute the dynamic metrics at every evaluation (even when no term needs them).
    pub all_metrics: bool,
    speeds: Vec<(f64, f64)>,
    reference: Vec<PointMetrics>,
}

impl<'a> Evaluator<'a> {
    /// Validate the objective against the pair and compute the involute references.
    pub fn new(model: &'a PairModel, spec: &'a ObjectiveSpec, all_metrics: bool) -> Result<Evaluator<'a>> {
        spec.check_against(model.pair())?;
        let friction = spec.friction_model(&model.config)?;
        let (s, w) = spec.speeds(&model.config);
        let mut ev = Evaluator { model, spec, friction, all_metrics, speeds: s.into_iter().zip(w).collect(), reference: Vec::new() };
        let none = ReliefDesign::none();
        ev.reference = ev.points(&none, &spec.torques_nm, &spec.torque_weights, true).map_err(|m| {
            Error::invalid("objective", format!("the perfect involute (the reference of every term) cannot be evaluated: {m}"))
        })?;
        Ok(ev)
    }

    /// The perfect involute's metrics at the run's operating points.
    pub fn reference(&self) -> &[PointMetrics] {
        &self.reference
    }

    fn dynamic(&self) -> bool {
        self.all_metrics || self.spec.needs_dynamics()
    }

    /// The design of design-variable vector `x` (m): `[a, L]` (together) or
    /// `[a_p, L_p, a_g, L_g]` (separate).
    pub fn design(&self, name: &str, x: &[f64]) -> ReliefDesign {
        let shape = self.spec.shape;
        let t = |a: f64, l: f64| Some(ToothRelief { amount_m: a, length_m: l, shape });
        match (self.spec.coupling, x) {
            (Coupling::Separate, [ap, lp, ag, lg, ..]) => ReliefDesign { name: name.into(), pinion: t(*ap, *lp), gear: t(*ag, *lg) },
            (_, [a, l, ..]) => ReliefDesign { name: name.into(), pinion: t(*a, *l), gear: t(*a, *l) },
            _ => ReliefDesign::none(),
        }
    }

    /// Metrics of `design` at `torques` (× the run's speeds), in order. `dynamic` forces
    /// the dynamic metrics; otherwise they are computed when the objective needs them.
    pub fn points(
        &self,
        design: &ReliefDesign,
        torques: &[f64],
        weights: &[f64],
        dynamic: bool,
    ) -> std::result::Result<Vec<PointMetrics>, String> {
        let model = self.model;
        let pair = model.pair();
        design.validate(pair).map_err(|e| e.to_string())?;
        let dynamic = dynamic || self.dynamic();
        let k = |s: f64| model.k(s);
        let sm = model.static_model(design, &k);
        let per_torque: Vec<std::result::Result<Vec<PointMetrics>, String>> = torques
            .par_iter()
            .zip(weights.par_iter())
            .map(|(&t, &tw)| {
                let sol = sm.solve(t);
                if !sol.solved || !sol.ste_pp_m.is_finite() {
                    return Err(format!("static contact not solved at {t:.3} N·m"));
                }
                let profile = if dynamic { Some(sm.mesh_profile(t)) } else { None };
                self.speeds
                    .iter()
                    .map(|&(w, sw)| {
                        let mut p = PointMetrics {
                            torque_nm: t,
                            speed_rad_s: w,
                            weight: tw * sw,
                            ste_pp_m: sol.ste_pp_m,
                            dte_pp_m: f64::NAN,
                            loa_pp_n: f64::NAN,
                            oloa_pp_n: f64::NAN,
                            power_loss_w: f64::NAN,
                            contact_lost: false,
                        };
                        if let Some(prof) = &profile {
                            let op = OperatingPoint { torque_nm: t, speed_rad_s: w };
                            let s = dynamics::simulate(pair, &model.config.rig, prof, &self.friction, &op, &self.spec.dynamics)
                                .map_err(|e| format!("dynamics at {t:.3} N·m, {w:.2} rad/s: {e}"))?;
                            if !s.status.is_converged() {
                                return Err(format!("no stable periodic solution at {t:.3} N·m, {w:.2} rad/s: {:?}", s.status));
                            }
                            let m = &s.metrics;
                            p.dte_pp_m = m.dte.pp;
                            p.loa_pp_n = m.bearing_pinion_loa.pp;
                            p.oloa_pp_n = m.bearing_pinion_oloa.pp;
                            p.power_loss_w = m.friction_power_w;
                            p.contact_lost = s.contact_lost;
                            if ![p.dte_pp_m, p.loa_pp_n, p.oloa_pp_n, p.power_loss_w].iter().all(|v| v.is_finite()) {
                                return Err(format!("non-finite dynamic metrics at {t:.3} N·m, {w:.2} rad/s"));
                            }
                        }
                        Ok(p)
                    })
                    .collect()
            })
            .collect();
        let mut out = Vec::with_capacity(torques.len() * self.speeds.len());
        for r in per_torque {
            out.extend(r?);
        }
        Ok(out)
    }

    /// Reference value r_t at point `j` of the run.
    fn reference_value(&self, metric: Metric, reference: Reference, j: usize) -> f64 {
        let p = &self.reference[j];
        let w = p.torque_nm / self.model.pair().pinion.base_radius_m;
        let input = p.torque_nm * p.speed_rad_s;
        let floor = match metric {
            Metric::LoaPp | Metric::OloaPp => 1e-6 * w,
            Metric::StePp | Metric::DtePp | Metric::ReliefAmount => 1e-9,
            Metric::PowerLoss => 1e-6 * input,
        };
        let r = match reference {
            Reference::Involute => p.get(metric),
            Reference::MeanLoad => w,
            Reference::InputPower => input,
            Reference::Bound => self.spec.bounds.amount_m.1,
        };
        if r.is_finite() {
            r.max(floor)
        } else {
            floor
        }
    }

    /// Every metric as a duty-cycle mean, normalised by its (term's or default) reference.
    fn terms(&self, design: &ReliefDesign, points: &[PointMetrics]) -> Vec<TermValue> {
        Metric::ALL
            .iter()
            .map(|&m| {
                let reference = self.spec.terms.iter().find(|t| t.metric == m).map(|t| t.reference).unwrap_or(match m {
                    Metric::ReliefAmount => Reference::Bound,
                    _ => Reference::Involute,
                });
                if m == Metric::ReliefAmount {
                    let a = mean_amount(design);
                    return TermValue { metric: m, normalised: a / self.reference_value(m, reference, 0), mean_si: a };
                }
                let (mut n, mut s) = (0.0, 0.0);
                for (j, p) in points.iter().enumerate() {
                    n += p.weight * p.get(m) / self.reference_value(m, reference, j);
                    s += p.weight * p.get(m);
                }
                TermValue { metric: m, normalised: n, mean_si: s }
            })
            .collect()
    }

    fn objective_of(&self, terms: &[TermValue]) -> f64 {
        self.spec.terms.iter().map(|t| t.weight * terms[t.metric.index()].normalised).sum()
    }

    /// J of a design, or the failure message.
    fn nominal(&self, design: &ReliefDesign) -> std::result::Result<(Vec<PointMetrics>, Vec<TermValue>, f64), String> {
        let points = self.points(design, &self.spec.torques_nm, &self.spec.torque_weights, false)?;
        let terms = self.terms(design, &points);
        let j = self.objective_of(&terms);
        if !j.is_finite() {
            return Err("non-finite objective".into());
        }
        Ok((points, terms, j))
    }

    /// The design of `x` moved by (Δamount, Δlength) on both gears, clipped to the tooth.
    pub fn perturbed(&self, design: &ReliefDesign, da: f64, dl: f64) -> ReliefDesign {
        let pair = self.model.pair();
        let max_p = pair.path_length_m - pair.s_p();
        let max_g = pair.s_p();
        let f = |r: Option<ToothRelief>, max_len: f64| {
            r.map(|r| ToothRelief { amount_m: (r.amount_m + da).max(0.0), length_m: (r.length_m + dl).clamp(0.0, max_len), ..r })
        };
        ReliefDesign { name: design.name.clone(), pinion: f(design.pinion, max_p), gear: f(design.gear, max_g) }
    }

    /// Evaluate a design: nominal, tolerance band (if any), constraints, cost.
    pub fn evaluate(&self, design: &ReliefDesign) -> Evaluation {
        let nan_terms: Vec<TermValue> =
            Metric::ALL.iter().map(|&m| TermValue { metric: m, normalised: f64::NAN, mean_si: f64::NAN }).collect();
        let failed = |msg: String| Evaluation {
            design: design.clone(),
            terms: nan_terms.clone(),
            objective: f64::NAN,
            nominal_objective: f64::NAN,
            worst_objective: f64::NAN,
            violation: 0.0,
            cost: FAILED_COST,
            status: Status::Failed(msg),
            points: Vec::new(),
        };
        let (points, terms, j) = match self.nominal(design) {
            Ok(v) => v,
            Err(m) => return failed(m),
        };
        let (objective, worst) = match &self.spec.robust {
            None => (j, j),
            Some(rb) => {
                let offsets = rb.offsets();
                let band: Vec<f64> = offsets
                    .par_iter()
                    .map(|&(da, dl)| {
                        if da == 0.0 && dl == 0.0 {
                            return j;
                        }
                        self.nominal(&self.perturbed(design, da, dl)).map(|v| v.2).unwrap_or(FAILED_COST)
                    })
                    .collect();
                let worst = band.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
                let mean = band.iter().sum::<f64>() / band.len() as f64;
                (if rb.mode == RobustMode::Worst { worst } else { mean }, worst)
            }
        };
        let (violation, which) = self.violation(design, &points);
        let (cost, status) = if objective >= FAILED_COST {
            (FAILED_COST, Status::Failed("a point of the tolerance band cannot be evaluated".into()))
        } else if violation > 0.0 {
            (INFEASIBLE_COST + violation.min(INFEASIBLE_COST), Status::Infeasible(which.join(", ")))
        } else {
            (objective, Status::Ok)
        };
        Evaluation {
            design: design.clone(),
            terms,
            objective,
            nominal_objective: j,
            worst_objective: worst,
            violation,
            cost,
            status,
            points,
        }
    }

    /// Value of a constraint's quantity (SI).
    pub fn constraint_value(&self, c: &Constraint, design: &ReliefDesign, points: &[PointMetrics]) -> f64 {
        let both = |f: fn(&ToothRelief) -> f64| [design.pinion, design.gear].iter().flatten().map(f).fold(0.0, f64::max);
        match c.metric {
            ConstraintMetric::Amount => both(|r| r.amount_m),
            ConstraintMetric::Length => both(|r| r.length_m),
            ConstraintMetric::Metric(Metric::ReliefAmount) => mean_amount(design),
            ConstraintMetric::Metric(m) => {
                let peak = self.spec.peak_torque_nm();
                points
                    .iter()
                    .filter(|p| match c.load {
                        LoadSelector::All => true,
                        LoadSelector::Peak => p.torque_nm == peak,
                        LoadSelector::Torque(t) => (p.torque_nm - t).abs() <= 1e-9 * t.max(1.0),
                    })
                    .map(|p| p.get(m))
                    .fold(f64::NEG_INFINITY, f64::max)
            }
        }
    }

    fn violation(&self, design: &ReliefDesign, points: &[PointMetrics]) -> (f64, Vec<String>) {
        let mut total = 0.0;
        let mut which = Vec::new();
        for c in &self.spec.constraints {
            let v = self.constraint_value(c, design, points);
            let scale = match c.metric {
                ConstraintMetric::Metric(Metric::LoaPp | Metric::OloaPp | Metric::PowerLoss) => c.max.max(1e-3),
                _ => c.max.max(1e-9),
            };
            let viol = if v.is_finite() { ((v - c.max) / scale).max(0.0) } else { 1.0 };
            if viol > 0.0 {
                total += viol;
                which.push(format!("{} ({:.4e} > {:.4e})", c.key, v, c.max));
            }
        }
        (total, which)
    }
}

/// Mean relief amount of the relieved gears (m).
pub fn mean_amount(d: &ReliefDesign) -> f64 {
    let a: Vec<f64> = [d.pinion, d.gear].iter().flatten().map(|r| r.amount_m).collect();
    if a.is_empty() {
        0.0
    } else {
        a.iter().sum::<f64>() / a.len() as f64
    }
}
