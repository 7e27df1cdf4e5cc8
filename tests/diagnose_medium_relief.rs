//! The classical `medium` relief at 4875 rpm (issue 13): a set exported as
//! `gearopt simulate --config configs/nasa-28t.toml --relief medium --torque 400lbin
//! --speed 4875rpm --export-measurement DIR --noise 0.01 --seed 3` makes it, i.e. the
//! relief of both gears (19.32 µm over 4.007 mm) *and the config's friction* (Coulomb,
//! μ = 0.04, `[friction]` of nasa-28t), 32 mesh cycles, DTE and pinion bearing forces,
//! 1 % noise. Diagnosed against the same config it must name `tip_relief` with amount
//! and length within 10 %, and the Coulomb law with μ within 5 %, on one run (400 lb-in)
//! and on three (200/400/700 lb-in).
//!
//! The greedy search alone failed here (an unexplained residual and no effect named): the
//! first round's relief took up part of the friction's signature (8–11 µm at a mesh-
//! stiffness scale near its bound 1.6 on one run), and friction on top of it explained
//! nothing more. The joint search ([`gearopt::diagnose::joint`]) fits relief and
//! friction together.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::{SlidingFriction, TipRelief};
use gearopt::diagnose::export::{export_dataset, ExportOptions};
use gearopt::diagnose::{diagnose_dataset, DiagnoseOptions, Diagnosis, Effect, GearSide};
use gearopt::dynamics::friction::FrictionKind;
use gearopt::geometry::relief::Classical;

use gearopt::units::us::NM_PER_LBIN;

fn medium(ops: &[(f64, f64)]) -> (Diagnosis, f64, f64) {
    let model = nasa();
    let design = model.classical(Classical::Medium);
    let r = design.pinion.expect("medium relief of the pinion");
    let (amount, length) = (r.amount_m, r.length_m);
    assert!((amount - 19.32e-6).abs() < 0.02e-6 && (length - 4.007e-3).abs() < 0.002e-3, "medium relief {amount} m / {length} m");
    let mu = model.config.friction.as_ref().map(|f| f.mu).expect("the config's friction");
    let effects = [
        Effect::TipRelief(TipRelief { amount_m: amount, length_m: length, side: GearSide::Both, shape: r.shape }),
        Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, mu)),
    ];
    let opts = ExportOptions { noise_rel: 0.01, seed: 3, ..ExportOptions::default() };
    let ds = export_dataset(&model, ops, &effects, &opts).expect("export");
    let d = diagnose_dataset(&ds, &model, &DiagnoseOptions::default()).expect("diagnose");
    print_summary("medium relief", &d);
    (d, amount, length)
}

fn check(d: &Diagnosis, amount: f64, length: f64) {
    assert!(d.summary.named_effects.iter().any(|n| n == "tip_relief"), "named {:?}", d.summary.named_effects);
    let a = param(d, "tip_relief", "amount_m").unwrap();
    let l = param(d, "tip_relief", "length_m").unwrap();
    assert!(rel(a, amount) < 0.10, "amount {a} vs {amount}");
    assert!(rel(l, length) < 0.10, "length {l} vs {length}");
    assert!(!d.summary.unexplained.remains, "{}", d.summary.unexplained.text);
    // the data's friction law is Coulomb μ = 0.04 (before the laws were compared again on
    // the refitted relief, the three-run set reported smooth μ 0.0407 at χ²/ν 2.1)
    let law = d.summary.friction_law.as_ref().expect("friction named");
    assert_eq!(law.chosen, "coulomb", "law {:?} (runner-up {:?}, ΔBIC {:?})", law.chosen, law.runner_up, law.runner_up_delta_bic);
    let mu = param(d, "sliding_friction", "mu").unwrap();
    assert!(rel(mu, 0.04) < 0.05, "μ {mu} vs 0.04");
}

#[test]
fn medium_relief_at_4875_rpm_is_named_on_one_run() {
    let (d, a, l) = medium(&[(400.0 * NM_PER_LBIN, rpm(4875.0))]);
    check(&d, a, l);
}

#[test]
fn medium_relief_at_4875_rpm_is_named_on_three_runs() {
    let (d, a, l) = medium(&[(200.0 * NM_PER_LBIN, rpm(4875.0)), (400.0 * NM_PER_LBIN, rpm(4875.0)), (700.0 * NM_PER_LBIN, rpm(4875.0))]);
    check(&d, a, l);
}
