//! Issue 12: a static contact solution that takes seconds reports its progress through the
//! `study::Progress` observer (the library prints nothing; the binary shows a bar when the
//! estimated time is over ~2 s).

use gearopt::diagnose::candidates::SlidingFriction;
use gearopt::dynamics::friction::FrictionKind;
use gearopt::model::{self, PairModel};
use gearopt::study::Progress;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};

#[derive(Default)]
struct Count {
    started: AtomicU64,
    advanced: AtomicU64,
}

impl Progress for Count {
    fn start(&self, total: u64) {
        self.started.store(total, Ordering::SeqCst);
    }
    fn advance(&self) {
        self.advanced.fetch_add(1, Ordering::SeqCst);
    }
}

fn nasa_with_static(block: &str) -> PairModel {
    let text = std::fs::read_to_string("configs/nasa-28t.toml").expect("read");
    let text = text.replace("[static]\npositions_per_cycle = 256\nface_slices = 1", block);
    assert!(text.contains(block), "the [static] block was replaced");
    let cfg = gearopt::config::Config::from_str(&text, Path::new("configs/nasa-28t.toml")).expect("config");
    PairModel::new(cfg, None).expect("model")
}

#[test]
fn every_mesh_position_of_every_static_solution_advances_the_observer() {
    let m = nasa_with_static("[static]\npositions_per_cycle = 64\nface_slices = 3");
    let design = m.classical(gearopt::geometry::relief::Classical::Medium);
    let torques = [20.0, 40.0, 60.0];
    let count = Count::default();
    let r = model::static_design_with(&m, &design, &torques, 45.0, &count);
    assert!(r.solved);
    let solutions = model::static_design_solutions(torques.len());
    assert_eq!(count.advanced.load(Ordering::SeqCst), (solutions * 64) as u64);
    // the caller starts the observer with the units static_work counts
    let (units, _) = model::static_work(&m, solutions);
    assert_eq!(units, count.advanced.load(Ordering::SeqCst));
    assert_eq!(count.started.load(Ordering::SeqCst), 0, "static_design_with leaves start to its caller");
    // the same numbers without an observer
    let plain = model::static_design(&m, &design, &torques, 45.0);
    assert_eq!(plain.ste_pp_m, r.ste_pp_m);
}

#[test]
fn the_estimate_shows_a_bar_near_the_work_budget_and_none_for_the_default_resolution() {
    // 640 positions × 200 slices, just inside the budget (655 × 200 measured 5.0 s, config::MAX_STATIC_WORK)
    let heavy = nasa_with_static("[static]\npositions_per_cycle = 640\nface_slices = 200");
    let (_, s) = model::static_work(&heavy, 1);
    assert!((4.0..6.0).contains(&s), "one solution near the budget: {s} s");
    // the default (256 positions, one slice, closed form): 4 designs × 42 torques ≈ 0.2 s
    let light = nasa_with_static("[static]\npositions_per_cycle = 256\nface_slices = 1");
    let (_, s) = model::static_work(&light, 4 * 42);
    assert!(s < 2.0, "no bar for the default static run: {s} s");
}

#[test]
fn the_reference_mesh_and_a_simulation_report_the_progress_of_their_static_solution() {
    // `geometry`, `modes` and `simulate` solve one static contact on a sliced face
    // (≈ 5 s at the budget): each advances the observer once per mesh position, and the
    // observed result is the unobserved one.
    let m = nasa_with_static("[static]\npositions_per_cycle = 64\nface_slices = 3");
    let (units, _) = model::static_work(&m, 1);
    let count = Count::default();
    let r = m.reference_mesh(&count);
    assert_eq!(count.advanced.load(Ordering::SeqCst), units);
    assert_eq!(m.geometry_json_at(None, &r), m.geometry_json(None));
    assert_eq!(m.natural_modes_at(&r), m.natural_modes());

    let count = Count::default();
    let design = m.classical(gearopt::geometry::relief::Classical::Medium);
    let observed = m.mesh_profile_observed(&design, 60.0, &count);
    assert_eq!(count.advanced.load(Ordering::SeqCst), units);
    assert_eq!(observed, m.mesh_profile(&design, 60.0));
}

#[test]
fn the_measurement_exporter_reports_the_progress_of_each_runs_static_solution() {
    // `simulate --export-measurement` solves the exported variant's static contact once per
    // run inside the exporter: the observer advances once per mesh position of each, and
    // the observed set is the unobserved one (same seed).
    use gearopt::diagnose::{export_dataset, export_dataset_observed, Effect, ExportOptions};
    let m = nasa_with_static("[static]\npositions_per_cycle = 64\nface_slices = 3");
    let runs = [(60.0, 500.0), (80.0, 500.0)];
    let effects = [Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.05))];
    let opts = ExportOptions { cycles: 8, steps_per_cycle: 64, seed: 3, ..Default::default() };
    let count = Count::default();
    let observed = export_dataset_observed(&m, &runs, &effects, &opts, &count).expect("export");
    let (units, _) = model::static_work(&m, runs.len());
    assert_eq!(count.advanced.load(Ordering::SeqCst), units);
    assert_eq!(observed, export_dataset(&m, &runs, &effects, &opts).expect("export"));
}
