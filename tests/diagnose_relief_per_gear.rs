//! The tip relief of each gear (issue 16), on data exported by gearopt (2 % noise, random
//! phase origin, 3 operating points, DTE and pinion bearing forces):
//!
//! * a pinion-only relief (15 µm over 4.5 mm, gear unmodified) is named
//!   `tip_relief_per_gear`: pinion amount and length within 10 %, gear amount < 1 µm;
//! * an unequal pair (pinion 9 µm / 4.6 mm, gear 11 µm / 4.0 mm) is named per gear, all
//!   four parameters within 10 %;
//! * an equal pair (12 µm / 3.5 mm on both) selects the shared model (ΔBIC ≤ 0 for the
//!   per-gear one), its parameters within 10 %;
//! * a relief with Coulomb friction (pinion-only 15 µm / 4.5 mm, μ = 0.05): relief within
//!   10 %, μ within 5 %.
//!
//! The examples are those of the issue (measured there on an independent model).
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::{SlidingFriction, TipRelief, TipReliefPerGear};
use gearopt::diagnose::{Diagnosis, Effect, GearSide, ModelVariant, Shape};
use gearopt::dynamics::friction::FrictionKind;

fn show(label: &str, d: &Diagnosis) {
    print_summary(label, d);
    for c in d.summary.candidates.iter().filter(|c| c.name.starts_with("tip_relief")) {
        println!("    r{} {} {:?} κ {:.4} ΔBIC {:.1} gap {:.4}", c.round, c.name, c.parameters, c.mesh_stiffness_scale, c.delta_bic, c.gap);
    }
}

fn p(d: &Diagnosis, name: &str) -> f64 {
    param(d, "tip_relief_per_gear", name).unwrap_or(f64::NAN)
}

fn pinion_only() -> Effect {
    Effect::TipRelief(TipRelief { amount_m: 15e-6, length_m: 4.5e-3, side: GearSide::Pinion, shape: Shape::Linear })
}

#[test]
fn pinion_only_relief_is_found_on_the_pinion() {
    let model = nasa();
    let d = run(&model, &ops(), &ModelVariant::nominal().with(pinion_only()), 1601);
    show("pinion only", &d);
    assert_eq!(d.summary.named_effects, vec!["tip_relief_per_gear".to_string()]);
    assert!(rel(p(&d, "pinion_amount_m"), 15e-6) < 0.10, "pinion amount {}", p(&d, "pinion_amount_m"));
    assert!(rel(p(&d, "pinion_length_m"), 4.5e-3) < 0.10, "pinion length {}", p(&d, "pinion_length_m"));
    assert!(p(&d, "gear_amount_m") < 1e-6, "gear amount {}", p(&d, "gear_amount_m"));
    let r = d.summary.relief.as_ref().expect("relief report");
    assert!(r.delta_bic_per_gear_over_shared.unwrap() > 10.0, "{}", r.text);
    // the profile chart charts the pinion's relief
    let chart = r.profile_chart.as_ref().expect("profile chart");
    let t = chart.teeth.iter().find(|t| t.gear == "pinion").expect("pinion in the chart");
    assert!(rel(t.amount_m, 15e-6) < 0.10 && t.start_diameter_m > 0.0);
    // the report carries the chart (CSV, SVG, PNG) and the relief key
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("report");
    let files = gearopt::diagnose::report::write_report(&d, &model, &out, false).expect("report");
    for f in ["relief-profile-chart.csv", "relief-profile-chart.svg", "relief-profile-chart.png"] {
        assert!(files.iter().any(|p| p.ends_with(f)) && out.join(f).is_file(), "{f} missing: {files:?}");
    }
    let csv = std::fs::read_to_string(out.join("relief-profile-chart.csv")).unwrap();
    assert!(csv.lines().any(|l| l.contains(",pinion,")), "no pinion rows");
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("Tip relief") && md.contains("tip_relief_per_gear"), "report.md lacks the relief section");
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(json["relief"]["chosen"], "tip_relief_per_gear");
}

#[test]
fn unequal_reliefs_are_found_per_gear() {
    let model = nasa();
    let hidden = Effect::TipReliefPerGear(TipReliefPerGear {
        pinion_amount_m: 9e-6,
        pinion_length_m: 4.6e-3,
        gear_amount_m: 11e-6,
        gear_length_m: 4.0e-3,
        shape: Shape::Linear,
    });
    let d = run(&model, &ops(), &ModelVariant::nominal().with(hidden), 1602);
    show("unequal", &d);
    assert_eq!(d.summary.named_effects, vec!["tip_relief_per_gear".to_string()]);
    for (name, truth) in [("pinion_amount_m", 9e-6), ("pinion_length_m", 4.6e-3), ("gear_amount_m", 11e-6), ("gear_length_m", 4.0e-3)] {
        assert!(rel(p(&d, name), truth) < 0.10, "{name}: {} vs {truth}", p(&d, name));
    }
}

#[test]
fn equal_reliefs_select_the_shared_model() {
    let model = nasa();
    let hidden = Effect::TipRelief(TipRelief { amount_m: 12e-6, length_m: 3.5e-3, side: GearSide::Both, shape: Shape::Linear });
    let d = run(&model, &ops(), &ModelVariant::nominal().with(hidden), 1603);
    show("equal", &d);
    assert_eq!(d.summary.named_effects, vec!["tip_relief".to_string()]);
    let r = d.summary.relief.as_ref().expect("relief report");
    assert!(r.per_gear.is_some() && r.delta_bic_per_gear_over_shared.unwrap() < 0.0, "{}", r.text);
    assert!(rel(param(&d, "tip_relief", "amount_m").unwrap(), 12e-6) < 0.10);
    assert!(rel(param(&d, "tip_relief", "length_m").unwrap(), 3.5e-3) < 0.10);
}

#[test]
fn relief_with_coulomb_friction_recovers_both() {
    let model = nasa();
    let v = ModelVariant::nominal().with(Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.05))).with(pinion_only());
    let d = run(&model, &ops(), &v, 1604);
    show("relief + friction", &d);
    let mut named = d.summary.named_effects.clone();
    named.sort();
    assert_eq!(named, vec!["sliding_friction".to_string(), "tip_relief_per_gear".to_string()]);
    assert_eq!(d.summary.friction_law.as_ref().map(|l| l.chosen.as_str()), Some("coulomb"));
    let mu = param(&d, "sliding_friction", "mu").unwrap();
    assert!(rel(mu, 0.05) < 0.05, "μ {mu}");
    assert!(rel(p(&d, "pinion_amount_m"), 15e-6) < 0.10, "pinion amount {}", p(&d, "pinion_amount_m"));
    assert!(rel(p(&d, "pinion_length_m"), 4.5e-3) < 0.10, "pinion length {}", p(&d, "pinion_length_m"));
    assert!(p(&d, "gear_amount_m") < 1e-6, "gear amount {}", p(&d, "gear_amount_m"));
}
