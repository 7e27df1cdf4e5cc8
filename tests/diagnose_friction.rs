//! Hidden sliding friction (Coulomb, μ ∈ [0.03, 0.08]) is named, μ within 15 %, gap ÷ ≥ 5.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::SlidingFriction;
use gearopt::diagnose::Effect;
use gearopt::dynamics::friction::FrictionKind;

#[test]
fn hidden_sliding_friction_is_found() {
    let d = draws(
        "sliding_friction",
        10,
        &ops(),
        |r| Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, uniform(r, 0.03, 0.08))),
        |d, e| match e {
            Effect::SlidingFriction(SlidingFriction { mu, .. }) => vec![rel(param(d, "sliding_friction", "mu").unwrap_or(f64::NAN), *mu)],
            _ => unreachable!(),
        },
    );
    assert_criteria("sliding_friction", &d);
}
