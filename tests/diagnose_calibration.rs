//! Calibration is reported, not hidden (issue 13, item 4), and the friction law is named
//! (item 2).
//!
//! Data made with a 0.8× softer mesh stiffness than gearopt's own (the calibration scale
//! applied at export: the model-form difference of a softer stiffness table) and smooth
//! friction μ = 0.035 (the config's φ): the calibration does not swallow the friction —
//! friction is named, with the smooth law — and the scale, outside the ±10 % band, is the
//! first line of the report and of the JSON as the model-form discrepancy
//! `mesh_stiffness`.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::SlidingFriction;
use gearopt::diagnose::{Calibration, Effect, ModelVariant};
use gearopt::dynamics::friction::FrictionKind;

#[test]
fn softer_stiffness_and_smooth_friction_friction_named_and_discrepancy_reported() {
    let model = nasa();
    let v = ModelVariant {
        calibration: Calibration { mesh_stiffness_scale: 0.8 },
        effects: vec![Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Smooth, 0.035))],
    };
    let d = run(&model, &ops(), &v, 1414);
    let s = &d.summary;
    println!("named {:?} params {:?}; {}; law {:?}", s.named_effects, s.parameters, s.calibration.text, s.friction_law);
    for e in &s.evidence {
        println!("  {e}");
    }
    assert_eq!(s.named_effects, vec!["sliding_friction".to_string()]);
    assert!(rel(s.calibration.mesh_stiffness_scale, 0.8) < 0.02, "κ {}", s.calibration.mesh_stiffness_scale);
    let disc = &s.calibration.discrepancies;
    assert_eq!(disc.len(), 1);
    assert_eq!(disc[0].name, "mesh_stiffness");
    assert!(rel(disc[0].value, 0.8) < 0.02);
    let law = s.friction_law.as_ref().expect("friction_law");
    assert_eq!(law.chosen, "smooth", "{law:?}");
    assert!(law.runner_up_delta_bic.unwrap() > 0.0);
    assert!(rel(param(&d, "sliding_friction", "mu").unwrap(), 0.035) < 0.15);
    // first in the JSON and in the report text
    let json = serde_json::to_string(s).unwrap();
    assert!(json.starts_with("{\"calibration\":"), "{}", &json[..60]);
    for k in ["calibration", "unexplained", "friction_law", "intervals"] {
        assert!(serde_json::from_str::<serde_json::Value>(&json).unwrap().get(k).is_some(), "{k}");
    }
    assert!(s.evidence[0].contains("mesh_stiffness"), "{}", s.evidence[0]);
}

/// Within the band the scale is a calibration, not a discrepancy; Coulomb data choose
/// the Coulomb law.
#[test]
fn coulomb_friction_within_the_band_chooses_coulomb() {
    let model = nasa();
    let v = ModelVariant {
        calibration: Calibration { mesh_stiffness_scale: 0.95 },
        effects: vec![Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.05))],
    };
    let d = run(&model, &ops(), &v, 1515);
    let s = &d.summary;
    println!("named {:?} params {:?}; {}; law {:?}", s.named_effects, s.parameters, s.calibration.text, s.friction_law);
    assert_eq!(s.named_effects, vec!["sliding_friction".to_string()]);
    assert!(s.calibration.discrepancies.is_empty());
    let law = s.friction_law.as_ref().expect("friction_law");
    assert_eq!(law.chosen, "coulomb", "{law:?}");
    assert_eq!(law.laws.len(), 4);
    assert!(law.runner_up_delta_bic.unwrap() > 2.0, "{law:?}");
}
