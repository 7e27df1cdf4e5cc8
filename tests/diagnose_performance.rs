//! Performance: diagnosing a 6-run set (3 torques × 2 speeds, 32 mesh cycles at 100 kHz,
//! DTE + pinion bearing forces, hidden friction) takes ≤ 60 s wall (release build; the
//! test is ignored in debug builds, run it with `cargo test --release --test
//! diagnose_performance -- --nocapture`). Same case as `benches/diagnose.rs`.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::export::export_dataset;
use gearopt::diagnose::{diagnose_dataset, DiagnoseOptions, Effect};

#[test]
#[cfg_attr(debug_assertions, ignore)]
fn six_run_set_is_diagnosed_within_60_s() {
    let model = nasa();
    let runs =
        vec![(30.0, rpm(3000.0)), (60.0, rpm(3000.0)), (90.0, rpm(3000.0)), (30.0, rpm(6000.0)), (60.0, rpm(6000.0)), (90.0, rpm(6000.0))];
    let mut o = export_opts(11);
    o.cycles = 32;
    let ds = export_dataset(&model, &runs, &[Effect::SlidingFriction { model: "coulomb".into(), mu: 0.05 }], &o).expect("export");
    let t = std::time::Instant::now();
    let d = diagnose_dataset(&ds, &model, &DiagnoseOptions::default()).expect("diagnose");
    let secs = t.elapsed().as_secs_f64();
    println!("6-run diagnosis: {secs:.1} s wall on {} threads; named {:?}", rayon::current_num_threads(), d.summary.named_effects);
    assert_eq!(d.summary.named_effects, vec!["sliding_friction".to_string()]);
    assert!(secs <= 60.0, "{secs:.1} s > 60 s");
}
