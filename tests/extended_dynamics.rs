//! Extended (corner) contact in the dynamics (issue 24 item 3; docs/contact.md §1,
//! module docs of `gearopt::dynamics`).
//!
//! - `extent = "path"`: every output of a steady state is byte-identical to the dynamics
//!   before extended contact entered it (a golden written by the code of main b25ed59).
//! - Quasi-static limit: at low speed the dynamic pair loads are the extended static loads.
//! - The dynamic contact starts before A and ends after D where the static model says.
//! - At vanishing load extended contact is the path model.
//! - The energy balance closes with extended contact (corner friction arms).

use gearopt::config::Config;
use gearopt::contact::extended::corner_contact;
use gearopt::contact::StaticSolution;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::{power_balance, DynamicSettings, DynamicSolution, Formulation, OperatingPoint};
use gearopt::geometry::relief::Classical;
use gearopt::model::PairModel;
use gearopt::study::{FrictionChoice, Problem};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A shipped config with `[contact] extent = "{extent}"` when given (the config's own
/// `extent` line replaced, or the section appended).
fn config(name: &str, extent: Option<&str>) -> Config {
    let path = root().join("configs").join(name);
    let mut text = std::fs::read_to_string(&path).expect("config");
    if let Some(e) = extent {
        match text.find("\nextent = \"") {
            Some(i) => {
                let end = i + 1 + text[i + 1..].find('\n').expect("line end");
                text.replace_range(i + 1..end, &format!("extent = \"{e}\""));
            }
            None => text.push_str(&format!("\n[contact]\nextent = \"{e}\"\n")),
        }
    }
    Config::from_str(&text, &path).expect("valid config")
}

/// The short runs of the golden: (label, config, design, formulation), at the config's
/// operating point (400 lb-in, 4875 rpm) with its friction law.
const GOLDEN_CASES: [(&str, &str, Classical, Formulation); 4] = [
    ("nasa-28t involute linear", "nasa-28t.toml", Classical::None, Formulation::Linear),
    ("nasa-28t long separation", "nasa-28t.toml", Classical::Long, Formulation::Separation),
    ("nasa-28t-rig involute separation", "nasa-28t-rig.toml", Classical::None, Formulation::Separation),
    ("nasa-28t-rig long linear", "nasa-28t-rig.toml", Classical::Long, Formulation::Linear),
];

/// The JSON of one short steady state (32 samples per mesh period, 2 periods).
fn short_run_json(cfg: Config, design: Classical, formulation: Formulation) -> String {
    let model = PairModel::new(cfg, None).expect("model");
    let design = model.classical(design);
    let c = &model.config;
    let op = OperatingPoint { torque_nm: c.operating.torque_nm.expect("torque"), speed_rad_s: c.operating.speed_rad_s.expect("speed") };
    let settings = DynamicSettings { steps_per_cycle: 32, samples_per_mode_period: 0, formulation, ..DynamicSettings::default() };
    let problem = Problem::with_choice(model, &FrictionChoice::default(), settings).expect("friction");
    let sol = problem.simulate(&design, &op).expect("valid");
    serde_json::to_string(&sol).expect("json")
}

fn golden_path() -> PathBuf {
    root().join("tests/data/extended-dynamics/path-golden.json")
}

/// `extent = "path"` (set explicitly, whatever the shipped config says): the serialised
/// steady states are byte-identical to the golden written before extended contact
/// entered the dynamics. Its two beam-rig rows were re-blessed once since: the beam output
/// pass takes the OLOA planes' transition matrices as exact RK4 step matrices
/// (`dynamics/beam/pass.rs`), which moved those rows by at most 3.2e-13 of each series'
/// largest value (round-off; the NASA rows are unchanged). `GEAROPT_BLESS=1` rewrites the golden (only ever from the
/// code the golden is meant to freeze).
#[test]
fn path_extent_outputs_are_byte_identical_to_the_golden() {
    let mut out = String::from("{\n");
    for (i, (label, name, design, formulation)) in GOLDEN_CASES.iter().enumerate() {
        let mut cfg = config(name, Some("path"));
        // the golden's k(s) was integrated with 400 panels (the default until the
        // convergence criterion of tests/compliance_convergence.rs chose 64; the change
        // moves the outputs by < 1e-8 relative, the golden freezes them to the byte)
        cfg.statics.integration_points = 400;
        let json = short_run_json(cfg, *design, *formulation);
        out.push_str(&format!("{:?}: {json}{}\n", label, if i + 1 < GOLDEN_CASES.len() { "," } else { "" }));
    }
    out.push_str("}\n");
    let path = golden_path();
    if std::env::var("GEAROPT_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(&path, &out).expect("write golden");
        return;
    }
    let golden = std::fs::read_to_string(&path).expect("golden");
    let (a, b): (Vec<&str>, Vec<&str>) = (golden.lines().collect(), out.lines().collect());
    assert_eq!(a.len(), b.len(), "number of cases");
    for (x, y) in a.iter().zip(&b) {
        assert!(x == y, "differs from the golden: {}", &y[..y.len().min(80)]);
    }
}

/// rad/s of `rpm`.
fn rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// N·m per lb-in.
const LBIN: f64 = 0.112_984_829;

/// The config's torque (400 lb-in, N·m).
fn torque(m: &PairModel) -> f64 {
    m.config.operating.torque_nm.expect("torque")
}

/// The problem of `model` with Coulomb friction `mu` (0: none) and `settings`.
fn problem(model: PairModel, mu: f64, settings: DynamicSettings) -> Problem {
    let friction = if mu == 0.0 { FrictionModel::None } else { FrictionModel::Coulomb { mu_avg: mu } };
    Problem::new(model, friction, settings)
}

/// 256 samples per mesh period, exactly the static model's positions (sample j at τ = jλ/256).
fn aligned(formulation: Formulation) -> DynamicSettings {
    DynamicSettings { steps_per_cycle: 256, samples_per_mode_period: 0, formulation, ..DynamicSettings::default() }
}

/// (s, load) of one tooth pair through the mesh from the first mesh period of a dynamic
/// solution: slot loads at s = τ_j + mλ, m = 1, 0, −1, 2, sorted by s.
fn dynamic_single_pair_load(sol: &DynamicSolution, lambda: f64) -> Vec<(f64, f64)> {
    let n = sol.samples_per_cycle;
    let mut pts = Vec::with_capacity(4 * n);
    for j in 0..n {
        let tau = lambda * j as f64 / n as f64;
        pts.push((tau + lambda, sol.normal_load_n[0][j]));
        pts.push((tau, sol.normal_load_n[1][j]));
        if !sol.outer_normal_load_n[0].is_empty() {
            pts.push((tau - lambda, sol.outer_normal_load_n[0][j]));
            pts.push((tau + 2.0 * lambda, sol.outer_normal_load_n[1][j]));
        }
    }
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    pts
}

/// First and last s with a load above `floor` (N).
fn loaded_range(pts: &[(f64, f64)], floor: f64) -> (f64, f64) {
    let first = pts.iter().find(|p| p.1 > floor).expect("loaded").0;
    let last = pts.iter().rev().find(|p| p.1 > floor).expect("loaded").0;
    (first, last)
}

/// Largest |dynamic − static| pair load over the period (N), every candidate pair.
fn max_load_difference(sol: &DynamicSolution, st: &StaticSolution) -> f64 {
    let mut d: f64 = 0.0;
    for j in 0..st.phase_m.len() {
        for c in 0..2 {
            d = d.max((sol.normal_load_n[c][j] - st.pair_load_n[c][j]).abs());
            d = d.max((sol.outer_normal_load_n[c][j] - st.outer_pair_load_n[c][j]).abs());
        }
    }
    d
}

/// The extended static solution of the involute at the config's torque.
fn static_solution(model: &PairModel, design: &gearopt::geometry::relief::ReliefDesign, t: f64) -> StaticSolution {
    let k = |s: f64| model.k(s);
    model.static_model(design, &k).solve(t)
}

/// Quasi-static limit: at low speed the dynamic pair loads of every candidate pair (the
/// corner contacts before A and after D included) equal the extended static loads, in both
/// formulations, on the involute and the long relief of nasa-28t at 400 lb-in, μ = 0 (the
/// static model has no friction). What remains is the dynamic response to the kinks of
/// the load sharing (with extended contact k_eff and k_c are continuous, so no jump rings
/// the rig): a kink in δ(s) of slope change Δ excites the lowest modes by about
/// V Δ/ω₁, V = r_bp Ω_p the LOA speed, so the difference falls in proportion to the speed.
/// Measured max |N_dyn − N_static|/W at 40 → 10 rpm: involute 1.2e-3 → 2.0e-4 (linear),
/// 2.7e-3 → 2.4e-4 (separation); long relief 4.6e-4 → 5.8e-5 (linear), 4.1e-4 → 1.9e-4
/// (separation, whose pair loads kink where the relief separates). The ringing's phase at
/// the sampled instants makes the decrease irregular (2–11×). Asserted: < 5e-4 W at 10 rpm
/// (f_m = 4.7 Hz) and at least 1.5× smaller than at 40 rpm. A jump in k (contact on A–D)
/// would leave a ringing of the size of the jump at any speed.
#[test]
fn at_low_speed_the_dynamic_pair_loads_equal_the_extended_static_loads() {
    let mut failures = vec![];
    for design in [Classical::None, Classical::Long] {
        for formulation in [Formulation::Linear, Formulation::Separation] {
            let model = PairModel::new(config("nasa-28t.toml", Some("extended")), None).expect("model");
            let (t, lambda) = (torque(&model), model.pair().base_pitch_m);
            let w = t / model.pair().pinion.base_radius_m;
            let d = model.classical(design);
            let st = static_solution(&model, &d, t);
            let pb = problem(model, 0.0, aligned(formulation));
            let mut errs = vec![];
            for rpm in [40.0, 10.0] {
                let sol = pb.simulate(&d, &OperatingPoint { torque_nm: t, speed_rad_s: rad_s(rpm) }).expect("valid");
                assert!(sol.status.is_converged(), "{design:?} {formulation:?} {rpm} rpm: {:?}", sol.status);
                errs.push(max_load_difference(&sol, &st) / w);
                if rpm == 10.0 && design == Classical::None {
                    // corner contact is there: loads before A and past D
                    let (a, b) = loaded_range(&dynamic_single_pair_load(&sol, lambda), 1e-6 * w);
                    assert!(a < 0.0 && b > pb.pair().path_length_m, "{a} {b}");
                }
            }
            eprintln!("{design:?} {formulation:?}: max |N_dyn − N_static|/W at 40, 10 rpm: {errs:?}");
            if !(errs[1] < 5e-4 && errs[1] < errs[0] / 1.5) {
                failures.push(format!("{design:?} {formulation:?}: {errs:?}"));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:?}");
}

/// The dynamic contact extent at the config's torque (400 lb-in) and low speed (30 rpm,
/// separation formulation: the contact start and end follow from the dynamics, not from
/// k_eff) starts before A and ends after D where the static model says:
/// `contact_start_m`, `contact_end_m` within one sample spacing λ/256 (the static values are
/// the zero of the load extrapolated within that spacing).
#[test]
fn the_dynamic_contact_extent_matches_the_static_one() {
    let model = PairModel::new(config("nasa-28t.toml", Some("extended")), None).expect("model");
    let (t, lambda, z) = (torque(&model), model.pair().base_pitch_m, model.pair().path_length_m);
    let w = t / model.pair().pinion.base_radius_m;
    let d = model.classical(Classical::None);
    let st = static_solution(&model, &d, t);
    let pb = problem(model, 0.0, aligned(Formulation::Separation));
    let sol = pb.simulate(&d, &OperatingPoint { torque_nm: t, speed_rad_s: rad_s(30.0) }).expect("valid");
    let (a, b) = loaded_range(&dynamic_single_pair_load(&sol, lambda), 1e-9 * w);
    let h = lambda / 256.0;
    eprintln!("dynamic contact {a:.4e} … {:.4e} (after D) m; static {:.4e} … {:.4e} m", b - z, st.contact_start_m, st.contact_end_m - z);
    assert!(st.contact_start_m < -0.5e-3 && st.contact_end_m > z + 0.5e-3, "{} {}", st.contact_start_m, st.contact_end_m);
    assert!(
        (a - st.contact_start_m).abs() <= h && (b - st.contact_end_m).abs() <= h,
        "{a} {b} vs {} {}",
        st.contact_start_m,
        st.contact_end_m
    );
}

/// Limit: at vanishing load the corner contact vanishes and extended = path. The corner
/// contact reaches √(δ/c) outside A and D (g ≈ c s², c ≈ 26 µm/mm² on the NASA pair), so
/// the difference of the linear steady states (DTE, involute, μ = 0.04, 4875 rpm) falls
/// with the load, from 13 % of the DTE at 400 lb-in, and vanishes exactly (bit for bit) once
/// no grid point outside A–D carries static load (0.005 lb-in: δ ≈ 0.1 nm below the gap
/// 0.3 nm of the first grid point 3.4 µm past D). Between 0.4 and 0.05 lb-in the decrease is
/// slow: only that one grid point is loaded (the grid resolves the corner in steps of λ/256).
#[test]
fn at_vanishing_load_extended_contact_is_the_path_model() {
    let settings = DynamicSettings { formulation: Formulation::Linear, ..DynamicSettings::default() };
    let run = |extent: &str, t: f64| {
        let model = PairModel::new(config("nasa-28t.toml", Some(extent)), None).expect("model");
        let d = model.classical(Classical::None);
        let pb = problem(model, 0.04, settings);
        pb.simulate(&d, &OperatingPoint { torque_nm: t, speed_rad_s: rad_s(4875.0) }).expect("valid")
    };
    let rel = |a: &[f64], b: &[f64]| {
        let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs())) / scale
    };
    let mut diffs = vec![];
    for t in [400.0, 40.0, 4.0, 0.4, 0.05] {
        let (e, p) = (run("extended", t * LBIN), run("path", t * LBIN));
        diffs.push(rel(&e.dte_m, &p.dte_m));
        eprintln!(
            "{t} lb-in: max |DTE_ext − DTE_path| / max DTE {:.3e}, p-p DTE {:.4e} vs {:.4e} m",
            diffs.last().unwrap(),
            e.metrics.dte.pp,
            p.metrics.dte.pp
        );
    }
    assert!(diffs[0] > 0.05, "extended contact changes the DTE at 400 lb-in: {diffs:?}");
    assert!(diffs.windows(2).all(|d| d[1] < d[0]), "falls with the load: {diffs:?}");
    let small = 0.005 * LBIN;
    let (e, p) = (run("extended", small), run("path", small));
    assert!(e.outer_normal_load_n.iter().flatten().all(|&v| v == 0.0));
    assert_eq!((&e.dte_m, &e.normal_load_n, &e.friction_force_n), (&p.dte_m, &p.normal_load_n, &p.friction_force_n));
    assert_eq!((&e.bearing_pinion_loa_n, &e.bearing_pinion_oloa_n), (&p.bearing_pinion_loa_n, &p.bearing_pinion_oloa_n));
}

/// Energy balance with extended contact (corner friction arms, outer pairs): the vibratory
/// balance closes within 1e-5 of the damping loss and the whole balance within 1e-5 of the
/// loss, on both NASA configs, both formulations, involute and long relief, μ = 0.04, and
/// the rigid-body identity T_p Ω_p − T_g Ω_g = ⟨ΣF v_s⟩ holds (the corner arms enter M̄ and
/// v_s consistently).
#[test]
fn energy_balance_closes_with_extended_contact() {
    for name in ["nasa-28t.toml", "nasa-28t-rig.toml"] {
        for design in [Classical::None, Classical::Long] {
            for formulation in [Formulation::Linear, Formulation::Separation] {
                let model = PairModel::new(config(name, Some("extended")), None).expect("model");
                let t = torque(&model);
                let d = model.classical(design);
                let mesh = model.mesh_profile(&d, t);
                assert!(mesh.corner.is_some());
                let settings = DynamicSettings { formulation, ..DynamicSettings::default() };
                let pb = problem(model, 0.04, settings);
                let op = OperatingPoint { torque_nm: t, speed_rad_s: rad_s(4875.0) };
                let b = power_balance(&pb.plant, &mesh, &op).expect("valid");
                let case = format!("{name} {design:?} {formulation:?}");
                assert!(b.status.is_converged(), "{case}: {:?}", b.status);
                let (input, loss) = b.totals();
                eprintln!("{case}: vibratory {:.3e}, whole {:.3e}", b.vibratory_error(), (input - loss) / loss);
                assert!(b.vibratory_error().abs() < 1e-5, "{case}: {b:?}");
                assert!((input - loss).abs() < 1e-5 * loss, "{case}: {input} vs {loss}");
                assert!((b.input_rigid_w - b.friction_rigid_w).abs() < 1e-9 * t * op.speed_rad_s, "{case}: {b:?}");
            }
        }
    }
}

/// Friction at the corners: the moment arms are continuous at A and D (the corner contact
/// point tends to A, D on the LOA), the sliding velocity v_s = Ω_p X_p − Ω_g X_g is
/// negative before A and positive after D (so μ v_s ≥ 0 with μ signed by s − L_AP), and
/// the dynamic solution uses them: the outer pairs' sliding velocity.
#[test]
fn corner_friction_arms_are_continuous_and_slide_the_right_way() {
    let model = PairModel::new(config("nasa-28t.toml", Some("extended")), None).expect("model");
    let pair = model.pair().clone();
    let (z, ratio) = (pair.path_length_m, pair.ratio());
    for (s, xp, xg) in [(-1e-7, pair.l_xa_m, pair.l_ya_m), (z + 1e-7, pair.l_xa_m + z, pair.l_ya_m - z)] {
        let c = corner_contact(&pair, s).expect("corner");
        // the arms move by O(|ds|) = 1e-7 m from their A and D values
        assert!((c.pinion_arm_m - xp).abs() < 1e-6 && (c.gear_arm_m - xg).abs() < 1e-6, "{s}: {c:?} vs {xp} {xg}");
        assert!(c.normal_tilt_rad < 1e-4);
    }
    for k in 1..=20 {
        let ds = k as f64 * 1e-4;
        let (a, d) = (corner_contact(&pair, -ds).unwrap(), corner_contact(&pair, z + ds).unwrap());
        assert!(a.pinion_arm_m - a.gear_arm_m * (1.0 / ratio) < 0.0, "v_s before A at {ds}: {a:?}");
        assert!(d.pinion_arm_m - d.gear_arm_m * (1.0 / ratio) > 0.0, "v_s after D at {ds}: {d:?}");
    }
    let c = corner_contact(&pair, -1e-3).unwrap();
    eprintln!(
        "1 mm before A: X_p {:.4e} (L_XA {:.4e}), X_g {:.4e} (L_YA {:.4e}), tilt {:.3}°",
        c.pinion_arm_m,
        pair.l_xa_m,
        c.gear_arm_m,
        pair.l_ya_m,
        c.normal_tilt_rad.to_degrees()
    );
    let c = corner_contact(&pair, z + 1e-3).unwrap();
    eprintln!(
        "1 mm after D: X_p {:.4e} (L_XD {:.4e}), X_g {:.4e} (L_YD {:.4e}), tilt {:.3}°",
        c.pinion_arm_m,
        pair.l_xa_m + z,
        c.gear_arm_m,
        pair.l_ya_m - z,
        c.normal_tilt_rad.to_degrees()
    );
}
