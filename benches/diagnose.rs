//! Diagnosis benchmark: a 6-run set (3 torques × 2 speeds, DTE + pinion bearing forces,
//! 32 mesh cycles at 100 kHz, 2 % noise, hidden Coulomb friction μ = 0.05), full workflow
//! (baseline, calibration, five candidates, second round). Target ≤ 60 s wall.
//! And the two 3-run example sets of tests/data/measurements (independent model), the
//! whole `diagnose` as the binary runs it (issue 13 target: ≤ 5 s each on 2 cores).
//! And a 3-run set with unequal per-gear tip reliefs (pinion 9 µm / 4.6 mm, gear 11 µm /
//! 4.0 mm; 3 operating points, 16 mesh cycles, 2 % noise): the whole workflow including
//! the shared-vs-per-gear and shape selection (issue 16 target: ≤ 5 s on 2 cores).
//! And five runs with the tooth channels (issue 25 item 5, target ≤ 10 s), and the oracle
//! set p01.
//! Needs `[[bench]] name = "diagnose" harness = false` in Cargo.toml.

#[path = "../tests/diagnose_support/mod.rs"]
mod support;

use gearopt::diagnose::candidates::{SlidingFriction, TipReliefPerGear};
use gearopt::diagnose::export::export_dataset;
use gearopt::diagnose::{diagnose_dataset, DiagnoseOptions, Effect, Shape};
use gearopt::dynamics::friction::FrictionKind;
use support::*;

fn main() {
    divan::main();
}

fn six_runs() -> Vec<(f64, f64)> {
    vec![(30.0, rpm(3000.0)), (60.0, rpm(3000.0)), (90.0, rpm(3000.0)), (30.0, rpm(6000.0)), (60.0, rpm(6000.0)), (90.0, rpm(6000.0))]
}

#[divan::bench(sample_count = 3)]
fn diagnose_6_runs(bencher: divan::Bencher) {
    let model = nasa();
    let mut o = export_opts(11);
    o.cycles = 32;
    let ds = export_dataset(&model, &six_runs(), &[Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.05))], &o)
        .expect("export");
    let opts = DiagnoseOptions::default();
    bencher.bench_local(|| diagnose_dataset(&ds, &model, &opts).expect("diagnose"));
}

fn example(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/measurements").join(name)
}

#[divan::bench(sample_count = 3)]
fn diagnose_example_baseline(bencher: divan::Bencher) {
    let dir = example("example-baseline");
    bencher.bench_local(|| gearopt::diagnose::diagnose(&dir, None, None, false).expect("diagnose"));
}

#[divan::bench(sample_count = 3)]
fn diagnose_example_friction(bencher: divan::Bencher) {
    let dir = example("example-friction");
    bencher.bench_local(|| gearopt::diagnose::diagnose(&dir, None, None, false).expect("diagnose"));
}

#[divan::bench(sample_count = 3)]
fn diagnose_3_runs_per_gear_relief(bencher: divan::Bencher) {
    let model = nasa();
    let hidden = Effect::TipReliefPerGear(TipReliefPerGear {
        pinion_amount_m: 9e-6,
        pinion_length_m: 4.6e-3,
        gear_amount_m: 11e-6,
        gear_length_m: 4.0e-3,
        shape: Shape::Linear,
    });
    let ds = export_dataset(&model, &ops(), &[hidden], &export_opts(1602)).expect("export");
    let opts = DiagnoseOptions::default();
    bencher.bench_local(|| diagnose_dataset(&ds, &model, &opts).expect("diagnose"));
}

/// Five runs with the instrumented-tooth channels (issue 25 item 5, target ≤ 10 s): hidden
/// Coulomb friction μ = 0.055 at 800–6000 rpm (the first hidden case), DTE, the
/// pinion bearing forces and the tooth load and friction force, 32 mesh cycles at 100 kHz,
/// 2 % noise.
#[divan::bench(sample_count = 3)]
fn diagnose_5_runs_tooth_channels(bencher: divan::Bencher) {
    use gearopt::measure::Channel;
    let model = nasa();
    let runs = vec![(20.0, rpm(800.0)), (35.0, rpm(2000.0)), (50.0, rpm(3000.0)), (70.0, rpm(4875.0)), (90.0, rpm(6000.0))];
    let mut o = export_opts(25);
    o.cycles = 32;
    o.channels = vec![Channel::Dte, Channel::BearingLoa, Channel::BearingOloa, Channel::NormalLoadTooth, Channel::FrictionForceTooth];
    let ds =
        export_dataset(&model, &runs, &[Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.055))], &o).expect("export");
    let opts = DiagnoseOptions::default();
    bencher.bench_local(|| diagnose_dataset(&ds, &model, &opts).expect("diagnose"));
}

/// The oracle set p01 (independent model: Coulomb μ 0.035, three runs with the tooth
/// channels), the whole `diagnose` as the binary runs it.
#[divan::bench(sample_count = 3)]
fn diagnose_oracle_p01(bencher: divan::Bencher) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/oracle-sets/p01-coulomb-tooth");
    let config = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml");
    bencher.bench_local(|| gearopt::diagnose::diagnose(&dir, Some(&config), None, false).expect("diagnose"));
}
