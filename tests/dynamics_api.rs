//! Tooth load series and serialisation (the study runner's determinism: tests/study_runner.rs).

mod dynamics_support;
use dynamics_support::*;
use gearopt::dynamics::{simulate, tooth_load_series, DynamicSettings, Plant};

#[test]
fn tooth_series_follows_one_tooth_through_pair_1_then_pair_0() {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 256);
    let s = DynamicSettings { output_cycles: 4, ..settings(256) };
    let sol = simulate(&Plant::new(&cfg.pair, &cfg.rig, &coulomb(0.04), &s), &mesh, &o).unwrap();
    let n = sol.samples_per_cycle;
    let t = tooth_load_series(&sol, cfg.pair.pinion.teeth, 1);
    assert_eq!(t.normal_load_n.len(), 4 * n);
    for j in 0..n {
        assert_eq!(t.normal_load_n[j], 0.0); // cycle 0: not yet in mesh
        assert_eq!(t.normal_load_n[n + j], sol.normal_load_n[1][n + j]);
        assert_eq!(t.normal_load_n[2 * n + j], sol.normal_load_n[0][2 * n + j]);
        assert_eq!(t.normal_load_n[3 * n + j], 0.0);
        assert_eq!(t.friction_force_n[n + j], sol.friction_force_n[1][n + j]);
    }
    // continuous across the relabelling at C (pair #1 at s = λ⁻ becomes pair #0 at λ)
    let jump = (t.normal_load_n[2 * n] - t.normal_load_n[2 * n - 1]).abs();
    let typical = (t.normal_load_n[2 * n - 1] - t.normal_load_n[2 * n - 2]).abs();
    assert!(jump < 3.0 * typical + 1.0, "jump {jump} vs step {typical}");
    // the tooth carries load from entry at A to exit at D: σ·n samples
    let loaded = t.normal_load_n.iter().filter(|&&v| v > 0.0).count();
    let expected = cfg.pair.contact_ratio * n as f64;
    assert!((loaded as f64 - expected).abs() <= 2.0, "{loaded} loaded samples vs σ n = {expected}");
}

#[test]
fn solution_serialises_to_json() {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 256);
    let sol = simulate(&Plant::new(&cfg.pair, &cfg.rig, &coulomb(0.04), &settings(64)), &mesh, &o).unwrap();
    let v = serde_json::to_value(&sol).unwrap();
    assert_eq!(v["status"]["kind"], "converged");
    assert_eq!(v["formulation"], "linear");
    assert_eq!(v["dte_m"].as_array().unwrap().len(), 128);
    assert!(v["metrics"]["dte"]["harmonics"].as_array().unwrap().len() == 5);
}
