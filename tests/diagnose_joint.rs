//! Joint search when greedy fails (issue 13, item 3), case 5 of the issue: one record
//! (60 N·m, 4500 rpm; 16 mesh cycles, 2 % noise, DTE and pinion bearing forces) with
//! Coulomb friction μ = 0.06 and a 20 µm / 4 mm tip relief of both gears. The diagnosis
//! must name both (relief within 10 %, μ within 10 %) or say "unexplained residual" with
//! no effect named: never "no further effect needed" with a residual above the model-form
//! tolerance (the issue measured 0.70 against an explained level of 0.03).
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::{SlidingFriction, TipRelief};
use gearopt::diagnose::{Effect, GearSide, ModelVariant, Shape};
use gearopt::dynamics::friction::FrictionKind;

#[test]
fn friction_and_relief_in_one_record_are_both_named_or_unexplained() {
    let model = nasa();
    let v = ModelVariant::nominal()
        .with(Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.06)))
        .with(Effect::TipRelief(TipRelief { amount_m: 20e-6, length_m: 4e-3, side: GearSide::Both, shape: Shape::Linear }));
    let d = run(&model, &[(60.0, rpm(4500.0))], &v, 1305);
    let s = &d.summary;
    println!(
        "named {:?} params {:?} κ {:.4} gap {:.4} → {:.4} ({:.1} s)",
        s.named_effects, s.parameters, s.calibration.mesh_stiffness_scale, s.gap_before, s.gap_after, s.elapsed_s
    );
    for e in &s.evidence {
        println!("    {e}");
    }
    if s.unexplained.remains {
        assert!(s.named_effects.is_empty(), "an unexplained residual pinned on {:?}", s.named_effects);
        return;
    }
    // explained (or within the model-form tolerance): then both are named, and right
    let mut named = s.named_effects.clone();
    named.sort();
    assert_eq!(named, vec!["sliding_friction".to_string(), "tip_relief".to_string()], "{}", s.unexplained.text);
    let mu = param(&d, "sliding_friction", "mu").unwrap();
    assert!(rel(mu, 0.06) < 0.10, "μ {mu}");
    assert!(rel(param(&d, "tip_relief", "amount_m").unwrap(), 20e-6) < 0.10);
    assert!(rel(param(&d, "tip_relief", "length_m").unwrap(), 4e-3) < 0.10);
}
