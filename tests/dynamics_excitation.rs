//! Kinematic transmission-error excitation (spacing errors, runout) on the NASA pair.

mod dynamics_support;
use dynamics_support::*;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::{
    excitation_period_cycles, kinematic_error_series, pair_teeth, simulate, simulate_excited, tooth_load_series, DynamicSettings,
    DynamicSolution, DynamicsError, Excitation, Formulation, OperatingPoint, Plant, SteadyStatus,
};
use std::f64::consts::PI;

const Z: usize = 28;

fn fields(s: &DynamicSolution) -> Vec<(&'static str, &Vec<f64>)> {
    vec![
        ("dte", &s.dte_m),
        ("ste", &s.ste_m),
        ("n0", &s.normal_load_n[0]),
        ("n1", &s.normal_load_n[1]),
        ("f0", &s.friction_force_n[0]),
        ("f1", &s.friction_force_n[1]),
        ("mu0", &s.mu[0]),
        ("vs1", &s.sliding_velocity_m_s[1]),
        ("sn", &s.normal_load_total_n),
        ("sf", &s.friction_force_total_n),
        ("xp", &s.x_pinion_m),
        ("xg", &s.x_gear_m),
        ("yp", &s.y_pinion_m),
        ("yg", &s.y_gear_m),
        ("bpx", &s.bearing_pinion_loa_n),
        ("bpy", &s.bearing_pinion_oloa_n),
        ("bgx", &s.bearing_gear_loa_n),
        ("bgy", &s.bearing_gear_oloa_n),
    ]
}

fn maxabs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, &x| a.max(x.abs()))
}

/// Complex DFT coefficient (amplitude, phase of a sine) of order `k` over the whole series.
fn order(x: &[f64], k: usize) -> (f64, f64) {
    let n = x.len() as f64;
    let (mut re, mut im) = (0.0, 0.0);
    for (j, &v) in x.iter().enumerate() {
        let a = 2.0 * PI * k as f64 * j as f64 / n;
        re += v * a.cos();
        im += v * a.sin();
    }
    let (c, s) = (2.0 * re / n, 2.0 * im / n); // x ≈ c cos + s sin = A sin(θ + φ)
    ((c * c + s * s).sqrt(), c.atan2(s))
}

fn excited(
    mesh: &gearopt::contact::MeshStiffnessProfile,
    o: &OperatingPoint,
    fr: &FrictionModel,
    s: &DynamicSettings,
    exc: &[Excitation],
) -> DynamicSolution {
    let cfg = nasa();
    simulate_excited(&Plant::new(&cfg.pair, &cfg.rig, fr, s), mesh, o, exc).expect("valid input")
}

#[test]
fn zero_excitation_is_simulate_tiled_over_the_revolution() {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = relief_profile(&cfg.pair, o.torque_nm, 256, 10e-6, 2.0e-3);
    let zeros = [
        Excitation::SpacingError { pinion_m: vec![0.0; Z], gear_m: vec![] },
        Excitation::Eccentricity { pinion_m: 0.0, pinion_phase_rad: 1.0, gear_m: 0.0, gear_phase_rad: 0.0 },
    ];
    for (fr, f, tol) in [
        (FrictionModel::None, Formulation::Linear, 1e-9),
        (coulomb(0.04), Formulation::Linear, 1e-9),
        (smooth(0.05, 5e3), Formulation::Linear, 1e-9),
        (coulomb(0.04), Formulation::Separation, 1e-7),
    ] {
        let s = DynamicSettings { formulation: f, ..settings(256) };
        let base = simulate(&Plant::new(&cfg.pair, &cfg.rig, &fr, &s), &mesh, &o).unwrap();
        assert_eq!(base.status, SteadyStatus::Converged);
        for exc in [&[][..], &zeros[..]] {
            let sol = excited(&mesh, &o, &fr, &s, exc);
            assert_eq!(sol.status, SteadyStatus::Converged);
            let n = sol.samples_per_cycle;
            assert_eq!(sol.time_s.len(), Z * n, "output over one revolution");
            assert!((sol.time_s[Z * n - 1] - (Z * n - 1) as f64 * sol.mesh_period_s / n as f64).abs() < 1e-15);
            for ((name, a), (_, b)) in fields(&sol).into_iter().zip(fields(&base)) {
                let scale = maxabs(b).max(1e-300);
                for j in 0..a.len() {
                    let d = (a[j] - b[j % n]).abs();
                    assert!(d <= tol * scale, "{f} {name}[{j}]: {} vs {} (scale {scale})", a[j], b[j % n]);
                }
            }
            assert!(rel(sol.gear_torque_nm, base.gear_torque_nm) < tol);
            assert!((sol.mean_friction_torque_pinion_nm - base.mean_friction_torque_pinion_nm).abs() <= tol * o.torque_nm);
            assert!(rel(sol.metrics.dte.pp, base.metrics.dte.pp) < 1e3 * tol);
            assert!((sol.metrics.mesh_efficiency - base.metrics.mesh_efficiency).abs() < tol);
            assert_eq!(sol.contact_lost, base.contact_lost);
            assert!(sol.periodic_residual < 1e-8, "residual {}", sol.periodic_residual);
        }
    }
}

#[test]
fn low_speed_runout_is_followed_by_the_mesh() {
    // quasi-static: Σ k_i (δ − ε) = W ⇒ δ = STE + ε, for the unmodified involute (jumps in k)
    let cfg = nasa();
    let o = op(400.0, 10.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 256);
    let (ep, php, eg, phg) = (5e-6, 0.3, 3e-6, 1.2);
    let exc = [Excitation::Eccentricity { pinion_m: ep, pinion_phase_rad: php, gear_m: eg, gear_phase_rad: phg }];
    let sol = excited(&mesh, &o, &FrictionModel::None, &settings(256), &exc);
    assert_eq!(sol.status, SteadyStatus::Converged);
    assert!(sol.periodic_residual < 1e-8);
    // 1:1 pair: both runouts at the shaft order; expected phasor sum
    let (re, im) = (ep * php.cos() + eg * phg.cos(), ep * php.sin() + eg * phg.sin());
    let (amp, phase) = ((re * re + im * im).sqrt(), im.atan2(re));
    let (a1, p1) = order(&sol.dte_m, 1);
    assert!(rel(a1, amp) < 0.02, "once-per-rev DTE {a1:e} vs ε amplitude {amp:e}");
    assert!((p1 - phase).abs() < 0.02, "phase {p1} vs {phase}");
    let d: Vec<f64> = sol.dte_m.iter().zip(&sol.ste_m).map(|(a, b)| a - b).collect();
    let (a1, _) = order(&d, 1);
    assert!(rel(a1, amp) < 0.02);
    // the unexcited STE has no shaft order
    assert!(order(&sol.ste_m, 1).0 < 1e-3 * amp);
    // pointwise away from the ~1 ms ringing after each stiffness jump
    let eps = kinematic_error_series(&cfg.pair, o.speed_rad_s, &exc, sol.samples_per_cycle, Z).unwrap();
    let n = sol.samples_per_cycle;
    let dt = sol.mesh_period_s / n as f64;
    let t_exit = cfg.pair.s_b() / cfg.pair.base_pitch_m * sol.mesh_period_s;
    let mut checked = 0;
    for j in 0..Z * n {
        let t = (j % n) as f64 * dt;
        if t < 2e-3 || (t >= t_exit && t < t_exit + 2e-3) {
            continue;
        }
        checked += 1;
        assert!((d[j] - eps[0][j]).abs() < 0.02 * amp, "sample {j}: DTE − STE {:e} vs ε {:e}", d[j], eps[0][j]);
    }
    assert!(checked > Z * n / 2);
    // a rigid runout changes neither the mean transmitted load nor its mesh-order content
    let w = o.torque_nm / cfg.pair.pinion.base_radius_m;
    let b = simulate(&Plant::new(&cfg.pair, &cfg.rig, &FrictionModel::None, &settings(256)), &mesh, &o).unwrap();
    assert!(rel(sol.metrics.normal_load_total.mean, w) < 1e-2);
    assert!(rel(sol.metrics.normal_load_total.mean, b.metrics.normal_load_total.mean) < 1e-6);
    assert!(rel(sol.metrics.normal_load_total.harmonics[0], b.metrics.normal_load_total.harmonics[0]) < 1e-2);
}

#[test]
fn spacing_error_on_one_tooth_acts_only_while_it_is_in_mesh() {
    let cfg = nasa();
    let o = op(400.0, 10.0);
    // relief that unloads the pair ends: k_eff continuous, quasi-static everywhere
    let mesh = relief_profile(&cfg.pair, o.torque_nm, 256, 25e-6, 4.5e-3);
    let (tooth, e) = (5usize, 4e-6);
    let mut ep = vec![0.0; Z];
    ep[tooth] = e;
    let exc = [Excitation::SpacingError { pinion_m: ep, gear_m: vec![] }];
    let s = settings(256);
    let base = simulate(&Plant::new(&cfg.pair, &cfg.rig, &FrictionModel::None, &s), &mesh, &o).unwrap();
    let sol = excited(&mesh, &o, &FrictionModel::None, &s, &exc);
    assert_eq!(sol.status, SteadyStatus::Converged);
    assert!(sol.periodic_residual < 1e-8, "residual {}", sol.periodic_residual);
    let n = sol.samples_per_cycle;
    let (lambda, sb) = (cfg.pair.base_pitch_m, cfg.pair.s_b());
    let mut inside = 0;
    for j in 0..Z * n {
        let (c, tau) = (j / n, (j % n) as f64 / n as f64 * lambda);
        let dd = sol.dte_m[j] - base.dte_m[j % n];
        // tooth 5 is pair #1 in cycle 5 and pair #0 in cycle 6 until it leaves at τ = s_B
        let k_of = |s: f64| mesh.interp(&mesh.k_eff_n_per_m, s);
        let (k0, k1) = (k_of(tau + lambda), k_of(tau));
        let k_tooth = if c == tooth {
            k1
        } else if c == tooth + 1 && tau < sb {
            k0
        } else {
            0.0
        };
        let ksum = k1 + if tau <= sb { k0 } else { 0.0 };
        // quasi-static: δ = (W + k_j ε)/Σk ⇒ Δδ = k_j ε/Σk
        let expect = k_tooth * e / ksum;
        assert!((dd - expect).abs() < 0.02 * e, "sample {j} (cycle {c}): ΔDTE {dd:e} vs quasi-static {expect:e}");
        let in_mesh = c == tooth || (c == tooth + 1 && tau <= sb);
        if !in_mesh {
            assert!(dd.abs() < 1e-3 * e, "sample {j} (cycle {c}): the error acts out of mesh, ΔDTE {dd:e}");
        } else if expect > 0.1 * e {
            inside += 1;
        }
    }
    assert!(inside > n / 2, "the error must show while the tooth is in mesh");
    // the recessed tooth carries less load than a perfect one: quasi-statically
    // ΔN_j = k_j (Δδ − ε) = −k_j ε (1 − k_j/Σk), zero in single contact
    let t_err = tooth_load_series(&sol, Z as u32, tooth);
    let t_ok = tooth_load_series(&base, Z as u32, 0);
    let (mut d_sum, mut expect_sum) = (0.0, 0.0);
    for j in tooth * n..(tooth + 2) * n {
        let (c, tau) = (j / n, (j % n) as f64 / n as f64 * lambda);
        let k_of = |s: f64| mesh.interp(&mesh.k_eff_n_per_m, s);
        let (k0, k1) = (k_of(tau + lambda), k_of(tau));
        let ksum = k1 + if tau <= sb { k0 } else { 0.0 };
        let kj = if c == tooth {
            k1
        } else if tau <= sb {
            k0
        } else {
            0.0
        };
        let dn = t_err.normal_load_n[j] - t_ok.normal_load_n[j - tooth * n];
        let expect = -kj * e * (1.0 - kj / ksum);
        assert!(dn <= 1e-3 * (k0 + k1) * e, "sample {j}: recessed tooth load up by {dn}");
        assert!((dn - expect).abs() < 0.03 * (k0 + k1) * e, "sample {j}: ΔN {dn} vs quasi-static {expect}");
        d_sum += dn;
        expect_sum += expect;
    }
    assert!(expect_sum < 0.0 && rel(d_sum, expect_sum) < 0.03, "ΣΔN {d_sum} vs {expect_sum}");
    // a period of one revolution: the same tooth re-meshes after 28 cycles
    assert_eq!(pair_teeth(&cfg.pair, tooth, 1), (tooth, tooth));
    assert_eq!(pair_teeth(&cfg.pair, tooth + 1, 0), (tooth, tooth));
    assert_eq!(pair_teeth(&cfg.pair, tooth + Z, 1), (tooth, tooth));
}

fn errors_at_speed() -> Vec<Excitation> {
    let ep: Vec<f64> = (0..Z).map(|j| 3e-6 * (1.7 * j as f64).sin()).collect();
    let eg: Vec<f64> = (0..Z).map(|j| 2e-6 * (0.9 * j as f64 + 0.4).cos()).collect();
    vec![
        Excitation::SpacingError { pinion_m: ep, gear_m: eg },
        Excitation::Eccentricity { pinion_m: 4e-6, pinion_phase_rad: 0.5, gear_m: 2e-6, gear_phase_rad: -1.0 },
    ]
}

#[test]
fn excited_steady_state_is_periodic_and_frictionless_oloa_stays_zero() {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let exc = errors_at_speed();
    let mesh = relief_profile(&cfg.pair, o.torque_nm, 256, 10e-6, 2.0e-3);
    for f in [Formulation::Linear, Formulation::Separation] {
        let s = DynamicSettings { formulation: f, ..settings(256) };
        for fr in [coulomb(0.04), smooth(0.05, 5e3)] {
            let sol = excited(&mesh, &o, &fr, &s, &exc);
            assert_eq!(sol.status, SteadyStatus::Converged, "{f}");
            assert!(sol.periodic_residual < 1e-8, "{f}: residual {}", sol.periodic_residual);
            assert!(sol.max_multiplier < 1.0);
            assert!(sol.metrics.bearing_pinion_oloa.pp > 10.0);
            // a revolution-periodic response, not a mesh-periodic one
            let n = sol.samples_per_cycle;
            assert!((0..n).any(|j| (sol.dte_m[j] - sol.dte_m[j + n]).abs() > 1e-3 * sol.metrics.dte.pp));
        }
        let sol = excited(&mesh, &o, &FrictionModel::None, &s, &exc);
        assert_eq!(sol.status, SteadyStatus::Converged);
        for v in [&sol.y_pinion_m, &sol.y_gear_m, &sol.bearing_pinion_oloa_n, &sol.bearing_gear_oloa_n, &sol.friction_force_total_n] {
            assert_eq!(v.len(), Z * n_of(&sol));
            assert!(v.iter().all(|&x| x == 0.0), "OLOA quantity not exactly zero with μ = 0");
        }
        assert!(sol.metrics.bearing_pinion_loa.pp > 10.0);
    }
}

fn n_of(s: &DynamicSolution) -> usize {
    s.samples_per_cycle
}

#[test]
fn shooting_over_the_revolution_agrees_with_the_monodromy_power() {
    // unmodified involute, small errors, no contact loss: the separation formulation
    // (Newton shooting on the nonlinear revolution map) is the linear one (k_c = k_eff)
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 256);
    let exc: Vec<Excitation> = errors_at_speed();
    let lin = excited(&mesh, &o, &coulomb(0.04), &settings(256), &exc);
    let sep = excited(&mesh, &o, &coulomb(0.04), &DynamicSettings { formulation: Formulation::Separation, ..settings(256) }, &exc);
    assert!(!lin.contact_lost && !sep.contact_lost);
    assert_eq!(sep.status, SteadyStatus::Converged);
    for ((name, a), (_, b)) in fields(&sep).into_iter().zip(fields(&lin)) {
        let scale = maxabs(b).max(1e-300);
        for j in 0..a.len() {
            assert!((a[j] - b[j]).abs() < 1e-6 * scale, "{name}[{j}]: separation {} vs linear {}", a[j], b[j]);
        }
    }
}

#[test]
fn linear_response_is_affine_in_the_error() {
    let cfg = nasa();
    let o = op(300.0, 6000.0);
    let mesh = relief_profile(&cfg.pair, o.torque_nm, 256, 20e-6, 3.5e-3);
    let fr = coulomb(0.05);
    let s = settings(128);
    let e1 = errors_at_speed();
    let e2: Vec<Excitation> = e1.iter().chain(e1.iter()).cloned().collect(); // summed: 2ε
    let r0 = excited(&mesh, &o, &fr, &s, &[]);
    let r1 = excited(&mesh, &o, &fr, &s, &e1);
    let r2 = excited(&mesh, &o, &fr, &s, &e2);
    for (((name, a0), (_, a1)), (_, a2)) in fields(&r0).into_iter().zip(fields(&r1)).zip(fields(&r2)) {
        let scale = maxabs(a1).max(1e-300);
        for j in 0..a0.len() {
            let d = a2[j] - 2.0 * a1[j] + a0[j];
            assert!(d.abs() < 1e-8 * scale, "{name}[{j}]: not affine, {d:e}");
        }
    }
    assert!((r2.gear_torque_nm - 2.0 * r1.gear_torque_nm + r0.gear_torque_nm).abs() < 1e-9 * o.torque_nm);
}

#[test]
fn output_length_is_a_multiple_of_the_revolution() {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 64);
    let exc = errors_at_speed();
    let s = DynamicSettings { output_cycles: 30, ..settings(64) };
    let sol = excited(&mesh, &o, &FrictionModel::None, &s, &exc);
    assert_eq!(sol.time_s.len(), 2 * Z * 64);
    assert_eq!(sol.dte_m[17], sol.dte_m[Z * 64 + 17]);
    let e = kinematic_error_series(&cfg.pair, o.speed_rad_s, &exc, 64, 2 * Z).unwrap();
    assert_eq!(e[0].len(), 2 * Z * 64);
    // pair #0 of cycle c + 1 is pair #1 of cycle c: the same tooth pair keeps its spacing error
    if let Excitation::SpacingError { pinion_m, gear_m } = &exc[0] {
        let only = [Excitation::SpacingError { pinion_m: pinion_m.clone(), gear_m: gear_m.clone() }];
        let e = kinematic_error_series(&cfg.pair, o.speed_rad_s, &only, 64, Z).unwrap();
        for c in 0..Z {
            let j = c * 64;
            assert_eq!(e[1][j], pinion_m[c] + gear_m[c]);
            assert_eq!(e[0][j], pinion_m[(c + Z - 1) % Z] + gear_m[(c + Z - 1) % Z]);
        }
    }
}

#[test]
fn bad_excitation_input_names_the_field() {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 64);
    let s = settings(64);
    let field = |r: Result<DynamicSolution, DynamicsError>| match r {
        Err(DynamicsError::Invalid { field, message }) => {
            assert!(!message.is_empty());
            field
        }
        other => panic!("expected an input error, got {:?}", other.map(|s| s.status)),
    };
    let run = |pair: &gearopt::geometry::GearPair, exc: &[Excitation]| {
        simulate_excited(&Plant::new(pair, &cfg.rig, &FrictionModel::None, &s), &mesh, &o, exc)
    };
    assert_eq!(field(run(&cfg.pair, &[Excitation::SpacingError { pinion_m: vec![1e-6; 27], gear_m: vec![] }])), "excitation[0].pinion_m");
    let exc = [
        Excitation::Eccentricity { pinion_m: 0.0, pinion_phase_rad: 0.0, gear_m: 0.0, gear_phase_rad: 0.0 },
        Excitation::SpacingError { pinion_m: vec![], gear_m: vec![f64::NAN; Z] },
    ];
    assert_eq!(field(run(&cfg.pair, &exc)), "excitation[1].gear_m[0]");
    let exc = [Excitation::Eccentricity { pinion_m: 5.0, pinion_phase_rad: 0.0, gear_m: 0.0, gear_phase_rad: 0.0 }];
    assert_eq!(field(run(&cfg.pair, &exc)), "excitation[0].pinion_m", "5 m of runout (µm given as m?)");
    let exc = [Excitation::Eccentricity { pinion_m: 1e-6, pinion_phase_rad: f64::INFINITY, gear_m: 0.0, gear_phase_rad: 0.0 }];
    assert_eq!(field(run(&cfg.pair, &exc)), "excitation[0].pinion_phase_rad");
    // non-integer ratio: the hunting period is not supported
    let mut odd = cfg.pair.clone();
    odd.gear.teeth = 29;
    assert!(excitation_period_cycles(&odd).is_err());
    assert_eq!(field(run(&odd, &[])), "pair.gear.teeth");
    odd.gear.teeth = 56;
    assert_eq!(excitation_period_cycles(&odd).unwrap(), 56);
    assert_eq!(excitation_period_cycles(&cfg.pair).unwrap(), Z);
}

#[test]
fn excitation_serde_round_trip() {
    let exc = errors_at_speed();
    let json = serde_json::to_string(&exc).unwrap();
    assert!(json.contains("\"kind\":\"spacing_error\"") && json.contains("\"kind\":\"eccentricity\""));
    let back: Vec<Excitation> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, exc);
    let partial: Excitation = serde_json::from_str(r#"{"kind":"eccentricity","pinion_m":1e-5}"#).unwrap();
    assert_eq!(partial, Excitation::Eccentricity { pinion_m: 1e-5, pinion_phase_rad: 0.0, gear_m: 0.0, gear_phase_rad: 0.0 });
}
