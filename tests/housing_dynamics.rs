//! Housing DOFs (support-model spec layout (c)): the stiff-housing limit reproduces the
//! rigid-housing model, the modal frequencies match an independent eigen-solution and the
//! two-mass closed form, the mean force into ground carries the mesh load, μ = 0 leaves the
//! OLOA chain (housing included) at rest, a zero-frequency mode is a status, and bad
//! housing input is an error naming the field.

mod dynamics_support;
use dynamics_support::*;
use gearopt::config::Config;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::modal::{mean_mesh_stiffness, modal_analysis};
use gearopt::dynamics::{simulate, Plant, SteadyStatus};
use std::f64::consts::PI;
use std::path::Path;

fn rig_config_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml")).unwrap()
}

/// The shipped rig config with a `[rig.pinion_support.housing]` section (inherited by the gear).
fn with_housing(body: &str) -> String {
    let t = rig_config_text();
    let at = "[[rig.pinion_support.section]]";
    assert!(t.contains(at));
    t.replacen(at, &format!("[rig.pinion_support.housing]\n{body}\n\n{at}"), 1)
}

fn housing(mass: &str, k: &str, zeta: f64) -> Config {
    let body = format!("mass = \"{mass}\"\nstiffness_loa = \"{k}\"\nstiffness_oloa = \"{k}\"\ndamping_ratio = {zeta}");
    Config::from_str(&with_housing(&body), Path::new("housing.toml")).expect("valid housing")
}

/// As [`housing`] with the lumped support layout: the lumped modal analysis (with
/// `support_layout = "beam"` the rig reports its beam modes, tests/mesh_mode.rs).
fn lumped_housing(mass: &str, k: &str, zeta: f64) -> Config {
    let body = format!("mass = \"{mass}\"\nstiffness_loa = \"{k}\"\nstiffness_oloa = \"{k}\"\ndamping_ratio = {zeta}");
    let text = with_housing(&body).replace("support_layout = \"beam\"", "support_layout = \"lumped\"");
    Config::from_str(&text, Path::new("housing.toml")).expect("valid housing")
}

fn rig() -> Config {
    Config::from_str(&rig_config_text(), Path::new("rig.toml")).unwrap()
}

#[test]
fn a_stiff_housing_reproduces_the_rigid_housing_numbers() {
    let base = rig();
    // k_h = 1e13 N/m ≫ k_sb ≈ 4e7 N/m: the housing deflection is O(k_sb/k_h) = 4e-6 of the bearing's
    let stiff = housing("0.05 kg", "1e13 N/m", 0.02);
    assert!(stiff.rig.gear_housing.is_some(), "the gear inherits the pinion's housing");
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&base.pair, o.torque_nm, 256);
    let run = |c: &Config| simulate(&Plant::new(&c.pair, &c.rig, &coulomb(0.04), &settings(1024)), &mesh, &o).unwrap();
    let (a, b) = (run(&base), run(&stiff));
    assert!(a.status.is_converged() && b.status.is_converged(), "{:?} {:?}", a.status, b.status);
    for (x, y, what) in [
        (a.metrics.dte.pp, b.metrics.dte.pp, "p-p DTE"),
        (a.metrics.bearing_pinion_loa.pp, b.metrics.bearing_pinion_loa.pp, "p-p F_LOA"),
        (a.metrics.bearing_pinion_oloa.pp, b.metrics.bearing_pinion_oloa.pp, "p-p F_OLOA"),
        (a.metrics.bearing_gear_oloa.pp, b.metrics.bearing_gear_oloa.pp, "p-p gear F_OLOA"),
        (a.metrics.bearing_pinion_loa.mean, b.metrics.bearing_pinion_loa.mean, "mean F_LOA"),
    ] {
        assert!(rel(y, x) < 1e-3, "{what}: housing {y} vs rigid {x} (rel {:.2e})", rel(y, x));
    }
}

/// The assembled mean-stiffness matrices, built here from the config independently of
/// `dynamics::modal`: DOFs (u, x_p, x_g, x_hp, x_hg), (y_p, y_hp), (y_g, y_hg).
fn independent_matrices(c: &Config, k_mesh: f64) -> (nalgebra::DMatrix<f64>, [f64; 9]) {
    use nalgebra::DMatrix;
    let (p, r) = (&c.pair, &c.rig);
    let (hp, hg) = (r.pinion_housing.unwrap(), r.gear_housing.unwrap());
    let sm = r.support_mass_kg;
    let m = [
        p.equivalent_mass_kg(),
        p.pinion.mass_kg + sm[0],
        p.gear.mass_kg + sm[2],
        hp.mass_kg,
        hg.mass_kg,
        p.pinion.mass_kg + sm[1],
        hp.mass_kg,
        p.gear.mass_kg + sm[3],
        hg.mass_kg,
    ];
    let mut k = DMatrix::<f64>::zeros(9, 9);
    let v = [1.0, 1.0, -1.0];
    for i in 0..3 {
        for j in 0..3 {
            k[(i, j)] += k_mesh * v[i] * v[j];
        }
    }
    let mut spring = |i: usize, j: usize, s: f64| {
        k[(i, i)] += s;
        k[(j, j)] += s;
        k[(i, j)] -= s;
        k[(j, i)] -= s;
    };
    spring(1, 3, r.k_pinion_loa);
    spring(2, 4, r.k_gear_loa);
    spring(5, 6, r.k_pinion_oloa);
    spring(7, 8, r.k_gear_oloa);
    k[(3, 3)] += hp.stiffness_loa_n_per_m;
    k[(4, 4)] += hg.stiffness_loa_n_per_m;
    k[(6, 6)] += hp.stiffness_oloa_n_per_m;
    k[(8, 8)] += hg.stiffness_oloa_n_per_m;
    (k, m)
}

fn independent_frequencies(c: &Config, k_mesh: f64) -> Vec<f64> {
    use nalgebra::{DMatrix, SymmetricEigen};
    let (k, m) = independent_matrices(c, k_mesh);
    let a = DMatrix::from_fn(9, 9, |i, j| k[(i, j)] / (m[i] * m[j]).sqrt());
    let mut f: Vec<f64> = SymmetricEigen::new(a).eigenvalues.iter().map(|l| l.max(0.0).sqrt() / (2.0 * PI)).collect();
    f.sort_by(f64::total_cmp);
    f
}

#[test]
fn modal_frequencies_with_housing_match_an_eigen_solution_of_the_assembled_matrices() {
    let c = lumped_housing("5 kg", "1e8 N/m", 0.02);
    let mesh = table_profile(&c.pair, 400.0 * LBIN, 256);
    let k = mean_mesh_stiffness(&mesh, c.pair.base_pitch_m);
    let ma = modal_analysis(&c.pair, &c.rig, k);
    assert_eq!(ma.dofs.len(), 9);
    assert_eq!(ma.modes.len(), 9);
    let mut got: Vec<f64> = ma.modes.iter().map(|m| m.frequency_Hz).collect();
    got.sort_by(f64::total_cmp);
    let want = independent_frequencies(&c, k);
    for (g, w) in got.iter().zip(&want) {
        assert!((g - w).abs() <= 1e-9 * w, "{g} vs {w} Hz");
    }
    // shapes (same DOF order as the independent matrices): K q = ω² M q, largest component +1
    let (kk, mm) = independent_matrices(&c, k);
    assert_eq!(ma.dofs, ["u", "x_p", "x_g", "x_hp", "x_hg", "y_p", "y_hp", "y_g", "y_hg"]);
    for m in &ma.modes {
        let q = nalgebra::DVector::from_column_slice(&m.shape);
        let w2 = (2.0 * PI * m.frequency_Hz).powi(2);
        let kq = &kk * &q;
        let res = (0..9).map(|i| (kq[i] - w2 * mm[i] * q[i]).powi(2)).sum::<f64>().sqrt();
        assert!(res <= 1e-8 * kq.norm(), "{}: residual {res:.3e} of |Kq| {:.3e}", m.name, kq.norm());
        let big = m.shape.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!((big - 1.0).abs() < 1e-12 && m.shape.contains(&1.0), "{}: {:?}", m.name, m.shape);
    }
    assert!(ma.modes.iter().any(|m| m.dominant_dof == "x_hp" || m.dominant_dof == "x_hg"));
}

#[test]
fn the_oloa_chain_gear_on_bearing_on_housing_has_the_two_mass_frequencies() {
    // torsion decoupled: off the LOA the pinion, its support k_sb and the housing m_h, k_h
    // form a 2-DOF chain: m_e m_h ω⁴ − [m_e (k_sb + k_h) + m_h k_sb] ω² + k_sb k_h = 0
    let c = lumped_housing("3 kg", "2e8 N/m", 0.0);
    let k = mean_mesh_stiffness(&table_profile(&c.pair, 400.0 * LBIN, 256), c.pair.base_pitch_m);
    let ma = modal_analysis(&c.pair, &c.rig, k);
    let (r, h) = (&c.rig, c.rig.pinion_housing.unwrap());
    let (me, mh, ksb, kh) = (c.pair.pinion.mass_kg + r.support_mass_kg[1], h.mass_kg, r.k_pinion_oloa, h.stiffness_oloa_n_per_m);
    let (a, b, cc) = (me * mh, me * (ksb + kh) + mh * ksb, ksb * kh);
    let disc = (b * b - 4.0 * a * cc).sqrt();
    let w2 = [(b - disc) / (2.0 * a), (b + disc) / (2.0 * a)];
    for (name, w2) in [("OLOA-pinion", w2[0]), ("OLOA-pinion-2", w2[1])] {
        let f = w2.sqrt() / (2.0 * PI);
        let got = ma.modes.iter().find(|m| m.name == name).unwrap().frequency_Hz;
        assert!((got - f).abs() <= 1e-9 * f, "{name}: {got} vs {f} Hz");
    }
}

#[test]
fn the_mean_force_into_ground_is_the_mean_transmitted_load() {
    let c = housing("5 kg", "1e8 N/m", 0.02);
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&c.pair, o.torque_nm, 256);
    let s = simulate(&Plant::new(&c.pair, &c.rig, &coulomb(0.04), &settings(1024)), &mesh, &o).unwrap();
    assert!(s.status.is_converged(), "{:?}", s.status);
    // docs/model.md: ⟨F_pbx⟩ = ⟨ΣN⟩ = W − ⟨ΣF_i X_pi⟩/r_bp; OLOA: ⟨F_pby⟩ = ⟨ΣF⟩ (through the housing to ground)
    let w = o.torque_nm / c.pair.pinion.base_radius_m;
    let expect = w - s.mean_friction_torque_pinion_nm / c.pair.pinion.base_radius_m;
    let m = &s.metrics;
    assert!(rel(m.bearing_pinion_loa.mean, expect) < 1e-3, "{} vs {expect}", m.bearing_pinion_loa.mean);
    assert!(rel(m.bearing_pinion_loa.mean, m.normal_load_total.mean) < 1e-3);
    assert!(rel(-m.bearing_gear_loa.mean, m.normal_load_total.mean) < 1e-3);
    // ⟨ΣF⟩ is a small difference of ± parts (μ changes sign at the pitch point); the sampled
    // means of the jumping ΣF differ by O(p-p/samples), so compare on the p-p scale
    let tol = 1e-3 * m.friction_force_total.pp;
    assert!(
        (m.bearing_pinion_oloa.mean + m.friction_force_total.mean).abs() < tol,
        "{} vs {}",
        m.bearing_pinion_oloa.mean,
        m.friction_force_total.mean
    );
    assert!((m.bearing_gear_oloa.mean - m.friction_force_total.mean).abs() < tol);
    // μ = 0: nothing drives the OLOA chains, housing included
    let s0 = simulate(&Plant::new(&c.pair, &c.rig, &FrictionModel::None, &settings(1024)), &mesh, &o).unwrap();
    assert!(s0.metrics.bearing_pinion_oloa.pp.abs() < 1e-9 * w && s0.metrics.bearing_gear_oloa.pp.abs() < 1e-9 * w);
    assert!(rel(s0.metrics.bearing_pinion_loa.mean, w) < 1e-3);
}

#[test]
fn a_housing_too_soft_for_a_steady_state_is_a_status() {
    // k_h = 1e-6 N/m: the housing mode at ~1e-4 Hz is a rigid-body drift next to the 6 kHz mesh mode
    let c = housing("5 kg", "1e-6 N/m", 0.02);
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&c.pair, o.torque_nm, 256);
    let s = simulate(&Plant::new(&c.pair, &c.rig, &coulomb(0.04), &settings(256)), &mesh, &o).unwrap();
    match &s.status {
        SteadyStatus::ZeroFrequencyMode { frequency_hz, .. } => assert!(*frequency_hz < 1e-3, "{frequency_hz}"),
        other => panic!("expected a zero-frequency status, got {other:?}"),
    }
    assert!(s.time_s.is_empty() && s.metrics.dte.pp.is_nan());
}

#[test]
fn bad_housing_values_name_the_file_the_field_and_the_range() {
    let good = "mass = \"5 kg\"\nstiffness_loa = \"1e8 N/m\"\nstiffness_oloa = \"5.7e5 lb/in\"\ndamping_ratio = 0.02";
    Config::from_str(&with_housing(good), Path::new("h.toml")).expect("lb/in accepted");
    let cases = [
        (good.replace("mass = \"5 kg\"\n", ""), "rig.pinion_support.housing.mass", "missing"),
        (good.replace("5 kg", "-5 kg"), "rig.pinion_support.housing.mass", "> 0"),
        (good.replace("1e8 N/m", "0 N/m"), "rig.pinion_support.housing.stiffness_loa", "> 0"),
        (good.replace("1e8 N/m", "inf N/m"), "rig.pinion_support.housing.stiffness_loa", "finite"),
        (good.replace("5.7e5 lb/in", "NaN lb/in"), "rig.pinion_support.housing.stiffness_oloa", ""),
        (good.replace("0.02", "-0.1"), "rig.pinion_support.housing.damping_ratio", "0…1"),
        (good.replace("0.02", "nan"), "rig.pinion_support.housing.damping_ratio", "0…1"),
        (good.replace("mass", "masse"), "masse", "unknown field"),
    ];
    for (body, field, words) in cases {
        let e = Config::from_str(&with_housing(&body), Path::new("bad-housing.toml")).expect_err(field).to_string();
        assert!(e.contains("bad-housing.toml") && e.contains(field) && e.contains(words), "{field}: {e}");
    }
    // a gear on its own support without a housing while the pinion has one
    let t = with_housing(good).replace(
        "# rig.gear_support: not given",
        "[rig.gear_support]\nspan = \"6 in\"\ngear_position = \"3 in\"\nyoungs_modulus = \"30e6 psi\"\npoisson = 0.3\ndensity = \"7850 kg/m^3\"\nbearing_stiffness_loa = [\"9.14e7 N/m\", \"9.14e7 N/m\"]\nbearing_stiffness_oloa = [\"4.69e7 N/m\", \"4.69e7 N/m\"]\n[[rig.gear_support.section]]\nlength = \"6 in\"\nouter_diameter = \"1 in\"\n#",
    );
    let e = Config::from_str(&t, Path::new("one-housing.toml")).expect_err("one housing").to_string();
    assert!(e.contains("rig.gear_support.housing") && e.contains("both"), "{e}");
}

#[test]
fn with_housing_a_zero_kinematic_error_is_simulate_and_runout_gives_a_periodic_state() {
    use gearopt::dynamics::Excitation;
    let c = housing("5 kg", "1e8 N/m", 0.02);
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&c.pair, o.torque_nm, 256);
    let plant = Plant::new(&c.pair, &c.rig, &coulomb(0.04), &settings(256));
    let a = simulate(&plant, &mesh, &o).unwrap();
    let zero = Plant {
        excitation: vec![Excitation::Eccentricity { pinion_m: 0.0, pinion_phase_rad: 1.0, gear_m: 0.0, gear_phase_rad: 0.0 }],
        ..plant.clone()
    };
    let b = simulate(&zero, &mesh, &o).unwrap();
    assert!(a.status.is_converged() && b.status.is_converged());
    for (x, y) in [
        (a.metrics.dte.pp, b.metrics.dte.pp),
        (a.metrics.bearing_pinion_loa.pp, b.metrics.bearing_pinion_loa.pp),
        (a.metrics.bearing_gear_oloa.pp, b.metrics.bearing_gear_oloa.pp),
    ] {
        assert!(rel(y, x) < 1e-9, "{x} vs {y}");
    }
    let runout = Plant {
        excitation: vec![Excitation::Eccentricity { pinion_m: 5e-6, pinion_phase_rad: 0.3, gear_m: 0.0, gear_phase_rad: 0.0 }],
        ..plant
    };
    let r = simulate(&runout, &mesh, &o).unwrap();
    assert!(r.status.is_converged() && r.periodic_residual < 1e-8, "{:?} {}", r.status, r.periodic_residual);
    assert!(r.metrics.dte.pp > a.metrics.dte.pp, "runout adds a once-per-revolution DTE");
}
