//! One periodic steady state (seed eqs. 1–13) with the default settings of `gearopt
//! simulate`, as a user gets it: `DynamicSettings::default()` (the time resolution follows
//! the fastest mode of the assembled system), the config's friction law, the perfect
//! involute at the config's operating torque (400 lb-in), on the seed config
//! `configs/nasa-28t.toml` and the rig config `configs/nasa-28t-rig.toml`.
//!
//! Targets (issue 10): ≤ 150 µs at 4875 rpm, ≤ 3 ms at 300 rpm. The mesh stiffness
//! profile (the static model, eq. 14) is built once outside the timed loop: it does not
//! depend on speed and the study runner builds it once per design and torque.
//!
//! The default resolution gives 256 samples (258 RK4 steps) per mesh cycle at 4875 rpm on
//! both configs, and 4096 (4098) on the seed config and 1792 (1794) on the rig config at
//! 300 rpm, where the mesh period is 16 × longer and the fastest mode is unchanged.
//!
//! Since issue 24 the rig config runs its beam-element shafts (`rig.support_layout =
//! "beam"`, 18 LOA states): about 8 × the lumped time at 4875 rpm (1.37 ms against
//! 166.7 µs fastest at load 11.8; `benches/beam.rs`, docs/shafts.md §5), outside the
//! issue-10 targets, which hold for the lumped layout.
//!
//! Run with `cargo bench --bench steady_state` from the crate root.

use gearopt::contact::MeshStiffnessProfile;
use gearopt::dynamics::{simulate, DynamicSettings, OperatingPoint};
use gearopt::geometry::relief::Classical;
use gearopt::model::PairModel;
use gearopt::study::{FrictionChoice, Problem};
use std::path::Path;

fn main() {
    divan::main();
}

const CONFIGS: [&str; 2] = ["configs/nasa-28t.toml", "configs/nasa-28t-rig.toml"];

fn setup(config: &str, rpm: f64) -> (Problem, MeshStiffnessProfile, OperatingPoint) {
    let model = PairModel::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join(config), None).expect("shipped config");
    let design = model.classical(Classical::None);
    let op = OperatingPoint {
        torque_nm: model.config.operating.torque_nm.expect("the config gives operating.torque"),
        speed_rad_s: rpm * std::f64::consts::PI / 30.0,
    };
    let problem = Problem::with_choice(model, &FrictionChoice::default(), DynamicSettings::default()).expect("config friction");
    let mesh = problem.mesh_profile(&design, op.torque_nm);
    (problem, mesh, op)
}

fn bench_at(bencher: divan::Bencher, config: &str, rpm: f64) {
    let (problem, mesh, op) = setup(config, rpm);
    let sol = simulate(&problem.plant, &mesh, &op).expect("valid inputs");
    assert!(sol.status.is_converged(), "{config} at {rpm} rpm: {:?}", sol.status);
    bencher.bench_local(|| simulate(&problem.plant, divan::black_box(&mesh), &op).expect("valid inputs"));
}

/// Target ≤ 150 µs.
#[divan::bench(args = CONFIGS, sample_count = 200)]
fn steady_state_4875_rpm(bencher: divan::Bencher, config: &str) {
    bench_at(bencher, config, 4875.0);
}

/// Target ≤ 3 ms.
#[divan::bench(args = CONFIGS, sample_count = 50)]
fn steady_state_300_rpm(bencher: divan::Bencher, config: &str) {
    bench_at(bencher, config, 300.0);
}
