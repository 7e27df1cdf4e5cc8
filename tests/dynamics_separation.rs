//! The separation (contact-loss) formulation against the linear one.

mod dynamics_support;
use dynamics_support::*;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::{simulate, DynamicSettings, DynamicSolution, Formulation, Plant, SteadyStatus};

fn solve(
    mesh: &gearopt::contact::MeshStiffnessProfile,
    torque_lbin: f64,
    rpm_: f64,
    fr: &FrictionModel,
    f: Formulation,
) -> DynamicSolution {
    let cfg = nasa();
    let s = DynamicSettings { formulation: f, ..settings(256) };
    simulate(&Plant::new(&cfg.pair, &cfg.rig, fr, &s), mesh, &op(torque_lbin, rpm_)).unwrap()
}

#[test]
fn separation_agrees_with_linear_while_contact_is_kept() {
    let cfg = nasa();
    for fr in [coulomb(0.04), smooth(0.04, 5e3)] {
        let mesh = table_profile(&cfg.pair, 400.0 * LBIN, 256);
        let lin = solve(&mesh, 400.0, 4875.0, &fr, Formulation::Linear);
        let sep = solve(&mesh, 400.0, 4875.0, &fr, Formulation::Separation);
        assert!(!lin.contact_lost && !sep.contact_lost);
        assert_eq!(sep.status, SteadyStatus::Converged);
        assert!(sep.periodic_residual < 1e-8, "residual {}", sep.periodic_residual);
        for (a, b) in [
            (lin.metrics.dte.pp, sep.metrics.dte.pp),
            (lin.metrics.normal_load_total.pp, sep.metrics.normal_load_total.pp),
            (lin.metrics.friction_force_total.pp, sep.metrics.friction_force_total.pp),
            (lin.metrics.bearing_pinion_oloa.pp, sep.metrics.bearing_pinion_oloa.pp),
        ] {
            assert!(rel(b, a) < 0.01, "separation {b} vs linear {a}");
        }
    }
}

#[test]
fn both_formulations_give_the_static_loads_at_the_mean_torque() {
    let cfg = nasa();
    let pair = &cfg.pair;
    let w = 400.0 * LBIN / pair.pinion.base_radius_m;
    let mesh = relief_profile(pair, 400.0 * LBIN, 256, 25e-6, 4.5e-3);
    let fr = FrictionModel::None;
    let lin = solve(&mesh, 400.0, 10.0, &fr, Formulation::Linear);
    let sep = solve(&mesh, 400.0, 10.0, &fr, Formulation::Separation);
    assert_eq!(sep.status, SteadyStatus::Converged);
    let n = lin.samples_per_cycle;
    for j in 0..n {
        let tau = j as f64 / n as f64 * pair.base_pitch_m;
        let stat = [mesh.static_load(tau + pair.base_pitch_m), mesh.static_load(tau)];
        for (i, st) in stat.iter().enumerate() {
            assert!((lin.normal_load_n[i][j] - st).abs() < 0.01 * w, "linear, sample {j}");
            assert!((sep.normal_load_n[i][j] - st).abs() < 0.01 * w, "separation, sample {j}: {} vs {st}", sep.normal_load_n[i][j],);
        }
    }
}

#[test]
fn light_load_near_resonance_loses_contact_and_says_so() {
    let cfg = nasa();
    let mesh = table_profile(&cfg.pair, 50.0 * LBIN, 256);
    let fr = coulomb(0.04);
    // quasi-static: contact kept
    let slow = solve(&mesh, 50.0, 1000.0, &fr, Formulation::Separation);
    assert!(!slow.contact_lost);
    let mut found = None;
    let mut speed = 2000.0;
    while speed <= 14000.0 {
        let sep = solve(&mesh, 50.0, speed, &fr, Formulation::Separation);
        if sep.contact_lost {
            found = Some((speed, sep));
            break;
        }
        speed += 250.0;
    }
    let (speed, sep) = found.expect("no contact loss found at 50 lb-in up to 14000 rpm");
    println!("contact lost at {speed} rpm, fraction {}, status {:?}", sep.contact_loss_fraction, sep.status);
    assert!(sep.contact_loss_fraction > 0.0);
    if sep.status.is_converged() {
        let min_n = sep.normal_load_total_n.iter().cloned().fold(f64::INFINITY, f64::min);
        let unloaded =
            (0..sep.samples_per_cycle).any(|j| sep.normal_load_n.iter().any(|v| v[j] == 0.0) || sep.normal_load_total_n[j] == 0.0);
        assert!(min_n >= 0.0 && unloaded, "only compressive loads, some pair unloaded");
        // the linear model predicts tension there
        let lin = solve(&mesh, 50.0, speed, &fr, Formulation::Linear);
        assert!(lin.contact_lost);
        assert!(lin.normal_load_n.iter().flatten().any(|&v| v < 0.0));
    } else {
        assert!(matches!(sep.status, SteadyStatus::NoPeriodicSolution { .. }));
    }
}
