//! Noise-only data names no effect; two hidden effects at once are both found; the
//! mesh-stiffness calibration takes up a stiffness (model-form) difference without naming
//! an effect and does not swallow a real hidden friction effect.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::{SlidingFriction, TipRelief};
use gearopt::diagnose::{Calibration, Effect, GearSide, ModelVariant, Shape};
use gearopt::dynamics::friction::FrictionKind;

#[test]
fn noise_only_names_no_effect() {
    let model = nasa();
    for i in 0..4 {
        let d = run(&model, &ops(), &ModelVariant::nominal(), 500 + i);
        println!(
            "noise-only {i}: named {:?} gap {:.4} → {:.4}; {:?}",
            d.summary.named_effects,
            d.summary.gap_before,
            d.summary.gap_after,
            d.summary.evidence.first()
        );
        assert!(d.summary.named_effects.is_empty(), "draw {i}: named {:?}", d.summary.named_effects);
    }
}

#[test]
fn friction_and_tip_relief_are_both_found() {
    let model = nasa();
    let v = ModelVariant::nominal()
        .with(Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.05)))
        .with(Effect::TipRelief(TipRelief { amount_m: 15e-6, length_m: 3.5e-3, side: GearSide::Both, shape: Shape::Linear }));
    let d = run(&model, &ops(), &v, 901);
    println!(
        "two effects: named {:?} params {:?} gap {:.4} → {:.4}",
        d.summary.named_effects, d.summary.parameters, d.summary.gap_before, d.summary.gap_after
    );
    print_summary("two effects", &d);
    let mut named = d.summary.named_effects.clone();
    named.sort();
    assert_eq!(named, vec!["sliding_friction".to_string(), "tip_relief".to_string()]);
    assert!(rel(param(&d, "sliding_friction", "mu").unwrap(), 0.05) < 0.15);
    assert!(rel(param(&d, "tip_relief", "amount_m").unwrap(), 15e-6) < 0.15);
    assert!(rel(param(&d, "tip_relief", "length_m").unwrap(), 3.5e-3) < 0.15);
    assert!(d.summary.gap_before > 5.0 * d.summary.gap_after);
}

#[test]
fn calibration_takes_a_stiffness_difference_but_not_friction() {
    let model = nasa();
    // a 15 % softer mesh (a model-form difference): calibration, no effect
    let soft = ModelVariant { calibration: Calibration { mesh_stiffness_scale: 0.85 }, effects: vec![] };
    let d = run(&model, &ops(), &soft, 902);
    println!(
        "soft: named {:?} κ {:.4} gap {:.4} → {:.4}",
        d.summary.named_effects, d.summary.calibration.mesh_stiffness_scale, d.summary.gap_before, d.summary.gap_after
    );
    assert!(d.summary.named_effects.is_empty());
    assert!(rel(d.summary.calibration.mesh_stiffness_scale, 0.85) < 0.02);
    // the same difference plus hidden friction: friction is still named and fitted
    let both = ModelVariant { effects: vec![Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.04))], ..soft };
    let d = run(&model, &ops(), &both, 903);
    println!(
        "soft+friction: named {:?} params {:?} κ {:.4}",
        d.summary.named_effects, d.summary.parameters, d.summary.calibration.mesh_stiffness_scale
    );
    assert_eq!(d.summary.named_effects, vec!["sliding_friction".to_string()]);
    assert!(rel(param(&d, "sliding_friction", "mu").unwrap(), 0.04) < 0.15);
    assert!(rel(d.summary.calibration.mesh_stiffness_scale, 0.85) < 0.02);
}
