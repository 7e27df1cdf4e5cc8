//! The shaft–bearing support inside the dynamic model and the config: the lumped limit
//! reproduces the seed's springs, mean bearing forces balance the mesh load, errors name
//! the field, and the shipped rig estimate puts the support modes below the mesh frequency.

mod dynamics_support;
use dynamics_support::*;
use gearopt::config::Config;
use gearopt::dynamics::{simulate, Plant};
use std::path::Path;

fn rig_text(support: &str) -> String {
    let base = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml")).unwrap();
    let i = base.find("[rig]").unwrap();
    let j = base.find("[lubricant]").unwrap();
    format!("{}[rig]\nbearing_damping_ratio = 0.02\nmesh_damping_ratio = 0.07\n{support}\n{}", &base[..i], &base[j..])
}

/// A support that is the seed's lumped spring k in disguise: a rigid, (almost) massless
/// shaft at mid-span on two bearings of k/2 each.
const LUMPED_IN_DISGUISE: &str = r#"
[rig.pinion_support]
span = "6 in"
gear_position = "3 in"
youngs_modulus = "1e30 Pa"
poisson = 0.3
density = "1e-30 kg/m^3"
bearing_stiffness_loa = ["10e6 lb/in", "10e6 lb/in"]
bearing_stiffness_oloa = ["10e6 lb/in", "10e6 lb/in"]
[[rig.pinion_support.section]]
length = "6 in"
outer_diameter = "1 in"
"#;

#[test]
fn a_rigid_massless_shaft_on_half_springs_is_the_lumped_model() {
    let lumped = nasa();
    let support = Config::from_str(&rig_text(LUMPED_IN_DISGUISE), Path::new("disguise.toml")).expect("valid support");
    let r = &support.rig;
    assert!((r.k_pinion_loa / lumped.rig.k_pinion_loa - 1.0).abs() < 1e-12, "{} vs {}", r.k_pinion_loa, lumped.rig.k_pinion_loa);
    assert!((r.k_gear_oloa / lumped.rig.k_gear_oloa - 1.0).abs() < 1e-12);
    assert!(r.support_mass_kg.iter().all(|m| *m < 1e-20));
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&lumped.pair, o.torque_nm, 256);
    let a = simulate(&Plant::new(&lumped.pair, &lumped.rig, &coulomb(0.04), &settings(256)), &mesh, &o).unwrap();
    let b = simulate(&Plant::new(&support.pair, &support.rig, &coulomb(0.04), &settings(256)), &mesh, &o).unwrap();
    for (x, y, what) in [
        (a.metrics.bearing_pinion_loa.pp, b.metrics.bearing_pinion_loa.pp, "F_LOA"),
        (a.metrics.bearing_pinion_oloa.pp, b.metrics.bearing_pinion_oloa.pp, "F_OLOA"),
        (a.metrics.dte.pp, b.metrics.dte.pp, "DTE"),
    ] {
        assert!((x - y).abs() <= 1e-9 * x.abs(), "{what}: {x} vs {y}");
    }
}

#[test]
fn on_the_rig_supports_the_mean_bearing_force_carries_the_mesh_load() {
    let rig = Config::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml")).expect("shipped rig config");
    assert!(rig.rig.pinion_support.is_some() && rig.rig.gear_support.is_some());
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&rig.pair, o.torque_nm, 256);
    let s =
        simulate(&Plant::new(&rig.pair, &rig.rig, &gearopt::dynamics::friction::FrictionModel::None, &settings(256)), &mesh, &o).unwrap();
    assert!(s.status.is_converged());
    let w = o.torque_nm / rig.pair.pinion.base_radius_m;
    assert!((s.metrics.bearing_pinion_loa.mean / w - 1.0).abs() < 5e-3, "{} vs W = {w}", s.metrics.bearing_pinion_loa.mean);
    // no friction: nothing drives the OLOA supports
    assert!(s.metrics.bearing_pinion_oloa.pp.abs() < 1e-9 * w);
}

#[test]
fn the_rig_estimate_puts_the_support_modes_below_the_mesh_frequency() {
    // the reason for the support model (issue 10): the lumped 20e6 lb/in springs put the
    // bearing modes at 7.4 × f_mesh; a 1 in shaft over 6 in brings them below it
    let rig = Config::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml")).unwrap();
    let f_mesh = 28.0 * 4875.0 / 60.0;
    let r = &rig.rig;
    let f_oloa = (r.k_pinion_oloa / (rig.pair.pinion.mass_kg + r.support_mass_kg[1])).sqrt() / (2.0 * std::f64::consts::PI);
    assert!(f_oloa < f_mesh, "OLOA support mode {f_oloa:.0} Hz vs f_mesh {f_mesh:.0} Hz");
    assert!(f_oloa > 0.2 * f_mesh, "{f_oloa:.0} Hz");
}

#[test]
fn bad_supports_are_errors_naming_file_and_field() {
    let cases = [
        (
            LUMPED_IN_DISGUISE.replace(r#"gear_position = "3 in""#, r#"gear_position = "7 in""#),
            "rig.pinion_support.gear_position",
            "outside the bearing span",
        ),
        (LUMPED_IN_DISGUISE.replace(r#"length = "6 in""#, r#"length = "-6 in""#), "rig.pinion_support.section[0].length", ""),
        (LUMPED_IN_DISGUISE.replace(r#"length = "6 in""#, r#"length = "5 in""#), "rig.pinion_support.section", "cover the shaft"),
        (
            LUMPED_IN_DISGUISE.replace(r#"["10e6 lb/in", "10e6 lb/in"]"#, r#"["10e6 lb/in", "0 lb/in"]"#),
            "rig.pinion_support.bearing_stiffness_loa[1]",
            "",
        ),
        (LUMPED_IN_DISGUISE.replace(r#"gear_position = "3 in""#, ""), "rig.pinion_support.gear_position", "exactly one"),
        (format!("bearing_stiffness_loa = \"20e6 lb/in\"\n{LUMPED_IN_DISGUISE}"), "rig.bearing_stiffness_loa", "not both"),
        (String::new(), "rig.bearing_stiffness_loa", "missing"),
    ];
    for (support, field, words) in cases {
        let e = Config::from_str(&rig_text(&support), Path::new("bad-rig.toml")).expect_err(field).to_string();
        assert!(e.contains("bad-rig.toml") && e.contains(field) && e.contains(words), "{field}: {e}");
    }
}

#[test]
fn natural_modes_match_an_eigen_solution_of_the_mean_stiffness_matrices() {
    use gearopt::model::PairModel;
    use nalgebra::{Matrix3, SymmetricEigen};
    // the lumped layout's analysis (with `support_layout = "beam"` the rig reports its beam modes, tests/mesh_mode.rs)
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml");
    let text = std::fs::read_to_string(&path).unwrap().replace("support_layout = \"beam\"", "support_layout = \"lumped\"");
    let m = PairModel::new(Config::from_str(&text, &path).unwrap(), None).unwrap();
    let modes = m.natural_modes();
    let prof = m.mesh_profile(&gearopt::geometry::relief::ReliefDesign::none(), m.config.operating.torque_nm.expect("operating.torque"));
    let k = gearopt::dynamics::modal::mean_mesh_stiffness(&prof, m.pair().base_pitch_m);
    let (p, r) = (m.pair(), &m.config.rig);
    let mass = [p.equivalent_mass_kg(), p.pinion.mass_kg + r.support_mass_kg[0], p.gear.mass_kg + r.support_mass_kg[2]];
    let v = [1.0, 1.0, -1.0];
    let kk = Matrix3::from_fn(|i, j| {
        let support = [0.0, r.k_pinion_loa, r.k_gear_loa];
        k * v[i] * v[j] + if i == j { support[i] } else { 0.0 }
    });
    let a = Matrix3::from_fn(|i, j| kk[(i, j)] / (mass[i] * mass[j]).sqrt());
    let mut f: Vec<f64> = SymmetricEigen::new(a).eigenvalues.iter().map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
    f.sort_by(f64::total_cmp);
    for (i, fi) in f.iter().enumerate() {
        let got = modes.iter().find(|x| x.name == format!("LOA-{}", i + 1)).unwrap().frequency_hz;
        assert!((got - fi).abs() <= 1e-9 * fi, "LOA-{}: {got} vs {fi}", i + 1);
    }
    let f_oloa = (r.k_pinion_oloa / (p.pinion.mass_kg + r.support_mass_kg[1])).sqrt() / (2.0 * std::f64::consts::PI);
    let got = modes.iter().find(|x| x.name == "OLOA-pinion").unwrap().frequency_hz;
    assert!((got - f_oloa).abs() <= 1e-12 * f_oloa);
}

/// Default settings resolve the fastest mode at every speed: against a 4× refined
/// solution (explicit resolution) the p-p DTE and bearing forces agree within 0.5 % from
/// 300 to 20000 rpm on both NASA configs. ΣN carries the stiffness jumps of the linear
/// formulation (N_i = k_i δ jumps at a meshing event); its p-p is read off uniform samples,
/// which miss the one-sided value at the event by up to ≈ 1 % at 300 rpm on the rig
/// (measured 0.87 %), so it is held to 1 %.
#[test]
fn default_resolution_is_converged_at_every_speed() {
    use gearopt::dynamics::DynamicSettings;
    use gearopt::geometry::relief::Classical;
    use gearopt::model::PairModel;
    use gearopt::study::Problem;
    for cfg in ["configs/nasa-28t.toml", "configs/nasa-28t-rig.toml"] {
        let m = PairModel::load(
            &Path::new(env!("CARGO_MANIFEST_DIR")).join(cfg),
            Some(&Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/stiffness/nasa-28t-single-pair.csv")),
        )
        .unwrap();
        let design = m.classical(Classical::Long);
        for rpm in [300.0, 800.0, 4875.0, 20000.0] {
            let o = op(700.0, rpm);
            let coarse = Problem::new(m.clone(), coulomb(0.04), DynamicSettings::default());
            let a = coarse.simulate(&design, &o).unwrap();
            let fine = DynamicSettings { steps_per_cycle: 4 * a.samples_per_cycle, samples_per_mode_period: 0, ..Default::default() };
            let b = Problem::new(m.clone(), coulomb(0.04), fine).simulate(&design, &o).unwrap();
            let (x, y) = (&a.metrics, &b.metrics);
            for (what, u, v, tol) in [
                ("DTE", x.dte.pp, y.dte.pp, 5e-3),
                ("F_LOA", x.bearing_pinion_loa.pp, y.bearing_pinion_loa.pp, 5e-3),
                ("F_OLOA", x.bearing_pinion_oloa.pp, y.bearing_pinion_oloa.pp, 5e-3),
                ("ΣN", x.normal_load_total.pp, y.normal_load_total.pp, 1e-2),
            ] {
                assert!((u / v - 1.0).abs() < tol, "{cfg} {rpm} rpm {what}: {u} vs refined {v} ({} samples)", a.samples_per_cycle);
            }
        }
    }
}
