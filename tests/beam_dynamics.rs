//! Beam-element shafts in the dynamic model (issue 24 item 2, docs/shafts.md): `simulate` on
//! the rig transmits the beam model's force ratio (not the lumped one), the rigid-shaft limit
//! of the beam layout is the lumped springs, and the layout is parsed with errors that name it.
//! (The energy balance of the beam layout, with and without housing, is checked by
//! `tests/energy_balance.rs`, which runs the rig config.)

use gearopt::config::Config;
use gearopt::dynamics::beam::{BeamTheory, PlaneModel};
use gearopt::dynamics::support::Direction;
use gearopt::dynamics::{simulate, DynamicSettings, DynamicSolution, OperatingPoint};
use gearopt::geometry::relief::Classical;
use gearopt::model::PairModel;
use gearopt::study::{FrictionChoice, Problem};
use std::path::Path;

const RIG: &str = "configs/nasa-28t-rig.toml";

fn rig_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(RIG)).expect("rig config")
}

/// The rig config with `support_layout` set to `layout`, and `edit` applied to its text.
fn rig_with(layout: &str, edit: impl Fn(String) -> String) -> Config {
    let t = edit(rig_text().replace("support_layout = \"beam\"", &format!("support_layout = \"{layout}\"")));
    Config::from_str(&t, &Path::new(env!("CARGO_MANIFEST_DIR")).join(RIG)).expect("valid rig config")
}

/// `simulate` of the involute at the config's operating point (400 lb-in, 4875 rpm).
fn run(config: Config) -> DynamicSolution {
    run_with(config, DynamicSettings::default())
}

/// As [`run`] with `settings`.
fn run_with(config: Config, settings: DynamicSettings) -> DynamicSolution {
    let model = PairModel::new(config, None).expect("model");
    let design = model.classical(Classical::None);
    let c = &model.config;
    let op = OperatingPoint { torque_nm: c.operating.torque_nm.expect("torque"), speed_rad_s: c.operating.speed_rad_s.expect("speed") };
    let problem = Problem::with_choice(model, &FrictionChoice::default(), settings).expect("friction");
    let mesh = problem.mesh_profile(&design, op.torque_nm);
    simulate(&problem.plant, &mesh, &op).expect("valid")
}

/// Pinion bearing force over mesh force at mesh order `h` (1-based): LOA against ΣN, OLOA
/// against ΣF.
fn ratios_at(s: &DynamicSolution, h: usize) -> (f64, f64) {
    let m = &s.metrics;
    let r = |a: &[f64], b: &[f64]| a[h - 1] / b[h - 1];
    (
        r(&m.bearing_pinion_loa.harmonics, &m.normal_load_total.harmonics),
        r(&m.bearing_pinion_oloa.harmonics, &m.friction_force_total.harmonics),
    )
}

fn ratios(s: &DynamicSolution) -> (f64, f64) {
    ratios_at(s, 1)
}

/// |force into ground / force at the gear| of the full (unreduced) beam plane at
/// `frequency_hz`, 16 elements per inch, with the bearing dampers of the beam layout
/// (c_i = 2 ζ_b k_i/ω₁, docs/shafts.md): the reference the reduced model must reproduce.
fn full_model_ratio(c: &Config, d: Direction, frequency_hz: f64) -> f64 {
    let support = c.rig.pinion_support.as_ref().expect("shaft support");
    let g = &c.pair.pinion;
    let (r, ri, b) = (g.pitch_radius_m, g.bore_radius_m, c.pair.face_width_m);
    let disk = (g.mass_kg, g.mass_kg * ((r * r + ri * ri) / 4.0 + b * b / 12.0));
    let per_m = 16.0 / 0.0254;
    let (bare, node) = PlaneModel::from_support(support, d, disk, BeamTheory::TIMOSHENKO, per_m, [0.0; 2]).expect("model");
    let w1 = 2.0 * std::f64::consts::PI * bare.modes().expect("modes").excited_by(PlaneModel::w(node), 1e-6)[0];
    let k = match d {
        Direction::Loa => support.bearing_loa_n_per_m,
        Direction::Oloa => support.bearing_oloa_n_per_m,
    };
    let damp = k.map(|k| 2.0 * c.rig.bearing_damping_ratio * k / w1);
    let (model, node) = PlaneModel::from_support(support, d, disk, BeamTheory::TIMOSHENKO, per_m, damp).expect("model");
    model.transmissibility(PlaneModel::w(node), frequency_hz).expect("off resonance")
}

#[test]
fn simulate_on_the_rig_transmits_the_beam_force_ratio() {
    // The supports are linear time-invariant, so at every mesh order the pinion's bearing
    // force is the support's transmissibility times the mesh force on it: ΣN along the LOA,
    // ΣF off it. `simulate` must therefore report, at f_m, |T(f_m)| of the beam shaft (issue
    // 24 table, Timoshenko: 0.736 LOA, 0.532 OLOA, undamped) where the lumped layout gives
    // k/(k − mω²) (0.534, 0.364).
    let beam = rig_with("beam", |t| t);
    let f_m = 1.0 / beam.pair.mesh_period_s(beam.operating.speed_rad_s.expect("speed"));
    let full = [full_model_ratio(&beam, Direction::Loa, f_m), full_model_ratio(&beam, Direction::Oloa, f_m)];
    let (sb, sl) = (run(beam), run(rig_with("lumped", |t| t)));
    assert!(sb.status.is_converged() && sl.status.is_converged(), "{:?} {:?}", sb.status, sl.status);
    let (b, l) = (ratios(&sb), ratios(&sl));
    println!(
        "samples / RK4 steps per mesh period: beam {} / {}, lumped {} / {}",
        sb.samples_per_cycle, sb.integration_steps_per_cycle, sl.samples_per_cycle, sl.integration_steps_per_cycle
    );
    println!(
        "bearing/mesh force at f_m: beam LOA {:.12} OLOA {:.12} (full beam model {:.4} {:.4}); lumped {:.4} {:.4}",
        b.0, b.1, full[0], full[1], l.0, l.1
    );
    // the reduction's tolerance (0.5 %) plus the RK4 discretisation of the steady state
    assert!((b.0 / full[0] - 1.0).abs() < 0.006, "LOA: simulate {} vs the beam model {}", b.0, full[0]);
    assert!((b.1 / full[1] - 1.0).abs() < 0.006, "OLOA: simulate {} vs the beam model {}", b.1, full[1]);
    // unchanged by the speed-ups (docs/shafts.md §5: the in-place monodromy is the generic RK4
    // bit for bit; ω₁ of the bearing dampers now comes from the reduced model, 1.1e-6 above
    // the full eigensolution, which moves these by 4e-9): the values before, 1e-8 relative
    assert!((b.0 / 0.736727936315 - 1.0).abs() < 1e-8 && (b.1 / 0.535469303135 - 1.0).abs() < 1e-8, "{b:?}");
    // the Timoshenko column (undamped) within 3 %, and far from the lumped values
    assert!((b.0 / 0.736 - 1.0).abs() < 0.03 && (b.1 / 0.532 - 1.0).abs() < 0.03, "{b:?}");
    assert!((l.0 / 0.534 - 1.0).abs() < 0.01 && (l.1 / 0.364 - 1.0).abs() < 0.01, "lumped today: {l:?}");
    // the mean bearing force carries the mean mesh load in both layouts (statics; the means
    // of the samples of a ΣN with jumps agree to the sampling error, 3e-4 here)
    for s in [&sb, &sl] {
        let m = &s.metrics;
        assert!((m.bearing_pinion_loa.mean / m.normal_load_total.mean - 1.0).abs() < 1e-3, "{m:?}");
    }
}

/// The rig with both shafts' Young's modulus × `scale`.
fn stiff(layout: &str, scale: f64) -> Config {
    rig_with(layout, |t| {
        t.replace("youngs_modulus = \"30e6 psi\"            # steel", &format!("youngs_modulus = \"{}e6 psi\" # steel", 30.0 * scale))
    })
}

#[test]
fn rigid_shaft_limit_equals_the_lumped_springs() {
    // E → ∞: the beam shaft is a rigid body (gear + shaft mass) on the two bearings in
    // parallel, with Σc_i = 2ζ_b √((k₁ + k₂)(m + m_s)); the lumped layout tends to the same
    // spring k_sb → k₁ + k₂, mass m + m_se → m + m_s and damper. The support's force ratios
    // then agree, and their gap closes like the shaft compliance, ∝ 1/E. Compared at 2 f_m:
    // the rigid body's LOA mode, √((k₁ + k₂)/(m + m_s))/2π = 2282 Hz, sits on f_m = 2275 Hz,
    // where the ratio's slope would amplify any gap a hundredfold. Both layouts on the same
    // 4096 samples per mesh period (the harmonics of the sampled ΣN, with its jumps, alias
    // by a few 1e-3 at the default 256).
    let s = DynamicSettings { steps_per_cycle: 4096, samples_per_mode_period: 0, ..DynamicSettings::default() };
    let gap = |scale: f64| {
        let (b, l) = (ratios_at(&run_with(stiff("beam", scale), s), 2), ratios_at(&run_with(stiff("lumped", scale), s), 2));
        println!("E × {scale}: beam {b:?}, lumped {l:?}");
        [(b.0 / l.0 - 1.0).abs(), (b.1 / l.1 - 1.0).abs()]
    };
    // (k_s/k_b ≈ 0.3 on the rig: E × 100 still leaves a few per cent of shaft compliance)
    let (g1, g100, g1e4) = (gap(1.0), gap(100.0), gap(1e4));
    for d in 0..2 {
        assert!(g1[d] > 0.2, "direction {d}: the real shaft is not rigid, gap {}", g1[d]);
        assert!(
            g100[d] < g1[d] / 30.0 && g1e4[d] < g100[d] / 30.0,
            "direction {d}: gaps {} {} {} at E × 1, 100, 1e4",
            g1[d],
            g100[d],
            g1e4[d]
        );
        assert!(g1e4[d] < 1e-3, "direction {d}: gap {} at E × 1e4", g1e4[d]);
    }
}

#[test]
fn the_layout_is_parsed_once_with_errors_naming_the_field() {
    let path = Path::new("rig.toml");
    let bad = rig_text().replace("support_layout = \"beam\"", "support_layout = \"beams\"");
    let e = Config::from_str(&bad, path).expect_err("unknown layout").to_string();
    assert!(e.contains("rig.support_layout") && e.contains("allowed: lumped, beam"), "{e}");
    // the beam layout needs shafts: the seed config's lumped springs have none
    let seed = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml")).expect("seed");
    let seed = seed.replacen("[rig]\n", "[rig]\nsupport_layout = \"beam\"\n", 1);
    let e = Config::from_str(&seed, path).expect_err("no shafts").to_string();
    assert!(e.contains("rig.support_layout") && e.contains("[rig.pinion_support]"), "{e}");
    let lumped = rig_with("lumped", |t| t);
    assert!(lumped.rig.beam.is_none());
    let beam = rig_with("beam", |t| t).rig.beam.expect("beam supports");
    // the stated criterion: the fewest modes within 0.5 % in every plane
    assert!(
        beam.planes.iter().all(|p| p.reduction_error < 0.005),
        "{:?}",
        beam.planes.iter().map(|p| p.reduction_error).collect::<Vec<_>>()
    );
    let fewer = beam.modes - 1;
    assert!(fewer == 0 || beam.planes.iter().any(|p| p.errors_by_modes[fewer - 1] >= 0.005));
}

#[test]
fn with_beam_shafts_a_zero_kinematic_error_is_simulate_and_runout_is_periodic() {
    use gearopt::dynamics::{simulate_excited, Excitation};
    let model = PairModel::new(rig_with("beam", |t| t), None).expect("model");
    let design = model.classical(Classical::None);
    let op =
        OperatingPoint { torque_nm: model.config.operating.torque_nm.expect("torque"), speed_rad_s: 4875.0 * std::f64::consts::PI / 30.0 };
    let problem = Problem::with_choice(model, &FrictionChoice::default(), DynamicSettings::default()).expect("friction");
    let mesh = problem.mesh_profile(&design, op.torque_nm);
    let plain = simulate(&problem.plant, &mesh, &op).expect("valid");
    let runout = |e: f64| Excitation::Eccentricity { pinion_m: e, pinion_phase_rad: 0.3, gear_m: 0.0, gear_phase_rad: 0.0 };
    let zero = simulate_excited(&problem.plant, &mesh, &op, &[runout(0.0)]).expect("valid");
    assert!(zero.status.is_converged(), "{:?}", zero.status);
    let n = plain.samples_per_cycle;
    // tiled over the revolution: every mesh cycle of the excited run is the plain one
    let scale = plain.bearing_pinion_loa_n.iter().fold(0.0_f64, |a, v| a.max(v.abs()));
    for (j, v) in zero.bearing_pinion_loa_n.iter().enumerate() {
        assert!((v - plain.bearing_pinion_loa_n[j % n]).abs() < 1e-9 * scale, "sample {j}");
    }
    let excited = simulate_excited(&problem.plant, &mesh, &op, &[runout(5e-6)]).expect("valid");
    assert!(excited.status.is_converged() && excited.periodic_residual < 1e-6, "{:?} {}", excited.status, excited.periodic_residual);
}

#[test]
fn the_force_ratios_converge_under_rk4_step_refinement() {
    // The same 256 output samples per mesh period, the RK4 step refined through
    // `max_omega_h` (ω_max h ≤ max_omega_h, ω_max the solver's trace bound of the highest
    // natural frequency; 1.0 gives one step per output interval, 258 per period, the count an
    // exact largest-eigenvalue bound would give at the default 0.5). The ratios converge like
    // h⁴ towards the finest; the default grid (514 steps) is within 2e-8 of it, the 258-step one
    // ~2e-7 off along the LOA (so the exact bound was not taken: docs/shafts.md §5). Evidence
    // for the value pinned in `simulate_on_the_rig_transmits_the_beam_force_ratio`.
    let run_at = |w: f64| {
        let s = run_with(rig_with("beam", |t| t), DynamicSettings { max_omega_h: w, ..DynamicSettings::default() });
        assert!(s.status.is_converged(), "{:?}", s.status);
        (s.integration_steps_per_cycle, ratios(&s))
    };
    let runs: Vec<(usize, (f64, f64))> = [1.0, 0.5, 0.25, 0.125, 0.0625].into_iter().map(run_at).collect();
    let (_, best) = runs[runs.len() - 1];
    for (steps, r) in &runs {
        println!(
            "{steps:5} RK4 steps per mesh period: LOA {:.12} ({:+.2e}), OLOA {:.12} ({:+.2e}) relative to the finest",
            r.0,
            r.0 / best.0 - 1.0,
            r.1,
            r.1 / best.1 - 1.0
        );
    }
    // the error to the finest falls with every refinement, by at least (h_i/h_j)⁴/2 (4th order),
    // down to the round-off floor of the periodic solve (~2e-11 off the LOA)
    let e = |x: &(usize, (f64, f64))| ((x.1 .0 / best.0 - 1.0).abs(), (x.1 .1 / best.1 - 1.0).abs());
    for w in runs[..runs.len() - 1].windows(2) {
        let (a, b) = (e(&w[0]), e(&w[1]));
        let gain = (w[1].0 as f64 / w[0].0 as f64).powi(4) / 2.0;
        assert!(b.0 <= a.0 / gain + 5e-11 && b.1 <= a.1 / gain + 5e-11, "{runs:?}");
    }
    let default = runs.iter().find(|r| r.0 == 514).expect("the default grid: 514 steps");
    assert!(e(default).0 < 2e-8 && e(default).1 < 2e-8, "{runs:?}");
}
