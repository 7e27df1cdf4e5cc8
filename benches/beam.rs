//! One periodic steady state at 4875 rpm on the rig config `configs/nasa-28t-rig.toml` with
//! its beam-element shafts (`rig.support_layout = "beam"`, docs/shafts.md) and with the same
//! shafts as lumped springs (`"lumped"`): default settings of `gearopt simulate`, the
//! config's friction law, the perfect involute at the config's torque (400 lb-in); the mesh
//! stiffness profile is built outside the timed loop (as in `steady_state`).
//!
//! Target (issue 24): the beam steady state takes ≤ 2 × the lumped one. NOT MET. Measured
//! (release, 2 shared cores, divan, 200 samples, fastest / median): at load 7–8 beam 2.405 ms
//! / 8.52 ms, lumped 185.6 / 194.5 µs (13×); after the OLOA transition matrices by their RK4
//! step matrices (`dynamics::beam::pass`), at load 11.8, beam 1.428 / 1.565 ms, lumped
//! 178.9 / 183.7 µs (8.0×). The beam layout takes 514 RK4 steps per mesh cycle against 258
//! (the RK4 trace bound of its 33.7 kHz reduced modes; the 258-step grid moves the force
//! ratios by 2e-7, beyond their pins) and its monodromy has N (N + 1) = 342 entries against
//! 42; docs/shafts.md §5 has the figures and what would close the gap.
//!
//! Run with `cargo bench --bench beam` from the crate root.

use gearopt::config::Config;
use gearopt::contact::MeshStiffnessProfile;
use gearopt::dynamics::{simulate, DynamicSettings, OperatingPoint};
use gearopt::geometry::relief::Classical;
use gearopt::model::PairModel;
use gearopt::study::{FrictionChoice, Problem};
use std::path::Path;

fn main() {
    divan::main();
}

const LAYOUTS: [&str; 2] = ["lumped", "beam"];

fn setup(layout: &str) -> (Problem, MeshStiffnessProfile, OperatingPoint) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml");
    let text = std::fs::read_to_string(&path).expect("shipped config");
    let text = text.replace("support_layout = \"beam\"", &format!("support_layout = \"{layout}\""));
    let model = PairModel::new(Config::from_str(&text, &path).expect("valid config"), None).expect("model");
    let design = model.classical(Classical::None);
    let op = OperatingPoint {
        torque_nm: model.config.operating.torque_nm.expect("the config gives operating.torque"),
        speed_rad_s: 4875.0 * std::f64::consts::PI / 30.0,
    };
    let problem = Problem::with_choice(model, &FrictionChoice::default(), DynamicSettings::default()).expect("config friction");
    let mesh = problem.mesh_profile(&design, op.torque_nm);
    (problem, mesh, op)
}

/// Lumped vs beam supports, 4875 rpm.
#[divan::bench(args = LAYOUTS, sample_count = 200)]
fn steady_state_4875_rpm(bencher: divan::Bencher, layout: &str) {
    let (problem, mesh, op) = setup(layout);
    let sol = simulate(&problem.plant, &mesh, &op).expect("valid inputs");
    assert!(sol.status.is_converged(), "{layout}: {:?}", sol.status);
    assert_eq!(problem.plant.rig.beam.is_some(), layout == "beam");
    bencher.bench_local(|| simulate(&problem.plant, divan::black_box(&mesh), &op).expect("valid inputs"));
}
