//! Bad input is an error naming the field; never a panic.

mod dynamics_support;
use dynamics_support::*;
use gearopt::dynamics::friction::{FrictionError, FrictionModel};
use gearopt::dynamics::{simulate, DynamicSettings, DynamicsError, Formulation, OperatingPoint, Plant};

fn check(o: OperatingPoint, fr: FrictionModel, s: DynamicSettings, field: &str) {
    let cfg = nasa();
    let mesh = table_profile(&cfg.pair, 45.0, 256);
    let e = simulate(&Plant::new(&cfg.pair, &cfg.rig, &fr, &s), &mesh, &o).expect_err("must be rejected");
    let msg = e.to_string();
    assert!(msg.contains(field), "message `{msg}` does not name `{field}`");
}

#[test]
fn non_positive_speed_or_torque_is_rejected_naming_the_field() {
    let good = op(400.0, 4875.0);
    for v in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        check(OperatingPoint { speed_rad_s: v, ..good }, coulomb(0.04), settings(256), "speed_rad_s");
        check(OperatingPoint { torque_nm: v, ..good }, coulomb(0.04), settings(256), "torque_nm");
    }
}

#[test]
fn too_few_steps_or_cycles_are_rejected() {
    let good = op(400.0, 4875.0);
    check(good, coulomb(0.04), settings(8), "steps_per_cycle");
    check(good, coulomb(0.04), DynamicSettings { output_cycles: 1, ..settings(256) }, "output_cycles");
    check(good, coulomb(0.04), DynamicSettings { max_omega_h: 3.0, ..settings(256) }, "max_omega_h");
}

#[test]
fn negative_friction_coefficient_is_rejected() {
    let cfg = nasa();
    let mesh = table_profile(&cfg.pair, 45.0, 256);
    let e = simulate(&Plant::new(&cfg.pair, &cfg.rig, &coulomb(-0.1), &settings(256)), &mesh, &op(400.0, 4875.0)).unwrap_err();
    assert_eq!(e, DynamicsError::Friction(FrictionError::InvalidMu(-0.1)));
    assert!(e.to_string().contains("friction.mu"));
    check(op(400.0, 4875.0), smooth(0.04, -1.0), settings(256), "friction.phi");
}

#[test]
fn profile_of_another_pair_and_bad_rig_are_rejected() {
    let mut cfg = nasa();
    let mut mesh = table_profile(&cfg.pair, 45.0, 256);
    mesh.path_length_m *= 1.01;
    let e = simulate(&Plant::new(&cfg.pair, &cfg.rig, &coulomb(0.04), &settings(256)), &mesh, &op(400.0, 4875.0)).unwrap_err();
    assert!(e.to_string().contains("mesh.path_length_m"));
    let mesh = table_profile(&cfg.pair, 45.0, 256);
    cfg.rig.k_pinion_loa = 0.0;
    let e = simulate(&Plant::new(&cfg.pair, &cfg.rig, &coulomb(0.04), &settings(256)), &mesh, &op(400.0, 4875.0)).unwrap_err();
    assert!(e.to_string().contains("rig.k_pinion_loa"));
}

#[test]
fn formulation_parses_from_its_names() {
    assert_eq!("linear".parse::<Formulation>().unwrap(), Formulation::Linear);
    assert_eq!("separation".parse::<Formulation>().unwrap(), Formulation::Separation);
    let e = "nonlinear".parse::<Formulation>().unwrap_err();
    assert!(e.to_string().contains("linear, separation"));
    assert_eq!(Formulation::Separation.to_string(), "separation");
}
