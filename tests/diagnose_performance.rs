//! A 6-run set (3 torques × 2 speeds, 32 mesh cycles at 100 kHz, DTE + pinion bearing
//! forces, 2 % noise, hidden Coulomb friction μ = 0.05): the whole workflow names sliding
//! friction alone. Its wall time (target ≤ 60 s; 1.1 s measured, release) is measured by
//! `benches/diagnose.rs` (`diagnose_6_runs`, the same case), not by this test.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::SlidingFriction;
use gearopt::diagnose::export::export_dataset;
use gearopt::diagnose::{diagnose_dataset, DiagnoseOptions, Effect};
use gearopt::dynamics::friction::FrictionKind;

#[test]
fn six_run_set_names_the_hidden_friction() {
    let model = nasa();
    let runs =
        vec![(30.0, rpm(3000.0)), (60.0, rpm(3000.0)), (90.0, rpm(3000.0)), (30.0, rpm(6000.0)), (60.0, rpm(6000.0)), (90.0, rpm(6000.0))];
    let mut o = export_opts(11);
    o.cycles = 32;
    let ds =
        export_dataset(&model, &runs, &[Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.05))], &o).expect("export");
    let d = diagnose_dataset(&ds, &model, &DiagnoseOptions::default()).expect("diagnose");
    assert_eq!(d.summary.named_effects, vec!["sliding_friction".to_string()]);
    let mu = d.summary.intervals["sliding_friction"]["mu"]["value"].as_f64().expect("μ");
    assert!((mu - 0.05).abs() < 0.0025, "μ {mu} (hidden 0.05)");
}
