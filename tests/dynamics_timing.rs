//! Timing of one steady-state evaluation (run with `--release -- --ignored --nocapture`).

mod dynamics_support;
use dynamics_support::*;
use gearopt::dynamics::{simulate, sweep_metrics, DynamicSettings, Formulation, SweepCase};

#[test]
#[ignore = "timing, run in release"]
fn timing_of_one_evaluation_and_a_sweep() {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 256);
    for (name, fr, f) in [
        ("model IV linear", smooth(0.04, 5e3), Formulation::Linear),
        ("coulomb linear", coulomb(0.04), Formulation::Linear),
        ("coulomb separation", coulomb(0.04), Formulation::Separation),
    ] {
        if std::env::var("TIMING_CASE").is_ok_and(|c| !name.starts_with(c.as_str())) {
            continue;
        }
        let s = DynamicSettings { formulation: f, ..settings(256) };
        let n = 2000;
        let t = std::time::Instant::now();
        for _ in 0..n {
            std::hint::black_box(simulate(&cfg.pair, &cfg.rig, std::hint::black_box(&mesh), &fr, &o, &s).unwrap());
        }
        println!("{name}: {:?} per evaluation", t.elapsed() / n);
    }
    if std::env::var("TIMING_CASE").is_ok() {
        return;
    }
    let designs = [(0.0, 1e-3), (10e-6, 2.0e-3), (20e-6, 3.5e-3), (25e-6, 5.0e-3)];
    let meshes: Vec<_> = designs
        .iter()
        .flat_map(|&(a, l)| (1..=41).map(move |i| (a, l, i as f64 * 25.0)))
        .map(|(a, l, t)| relief_profile(&cfg.pair, t * LBIN, 256, a, l))
        .collect();
    let cases: Vec<SweepCase> = meshes.iter().map(|m| SweepCase { mesh: m, op: op(m.torque_nm / LBIN, 4875.0) }).collect();
    let t = std::time::Instant::now();
    let r = sweep_metrics(&cfg.pair, &cfg.rig, &coulomb(0.04), &cases, &settings(256), None);
    println!("sweep 4 × 41: {:?} ({} ok)", t.elapsed(), r.iter().filter(|x| x.is_ok()).count());
}
