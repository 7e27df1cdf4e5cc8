//! Physics checks of the linear (paper) formulation on the NASA pair.

mod dynamics_support;
use dynamics_support::*;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::{simulate, DynamicSolution, Plant, SteadyStatus};
use gearopt::metrics::{mean, peak_to_peak};

fn run(torque_lbin: f64, speed_rpm: f64, friction: &FrictionModel) -> DynamicSolution {
    let cfg = nasa();
    let o = op(torque_lbin, speed_rpm);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 256);
    simulate(&Plant::new(&cfg.pair, &cfg.rig, friction, &settings(256)), &mesh, &o).expect("valid input")
}

#[test]
fn frictionless_mesh_has_exactly_zero_oloa_motion_and_bearing_forces() {
    let sol = run(400.0, 4875.0, &FrictionModel::None);
    assert_eq!(sol.status, SteadyStatus::Converged);
    for v in [&sol.y_pinion_m, &sol.y_gear_m, &sol.bearing_pinion_oloa_n, &sol.bearing_gear_oloa_n, &sol.friction_force_total_n] {
        assert!(!v.is_empty());
        assert!(v.iter().all(|&x| x == 0.0), "OLOA quantity not exactly zero");
    }
    // while the LOA side is loaded and fluctuating
    assert!(sol.metrics.bearing_pinion_loa.pp > 10.0);
    // and with friction the OLOA side moves
    let f = run(400.0, 4875.0, &coulomb(0.04));
    assert!(f.metrics.bearing_pinion_oloa.pp > 10.0);
}

#[test]
fn periodic_steady_state_is_exact() {
    for fr in [FrictionModel::None, coulomb(0.04), smooth(0.04, 5e3)] {
        let sol = run(400.0, 4875.0, &fr);
        assert_eq!(sol.status, SteadyStatus::Converged);
        assert!(sol.periodic_residual < 1e-8, "residual {}", sol.periodic_residual);
        assert!(sol.max_multiplier < 1.0);
        let n = sol.samples_per_cycle;
        // the two output cycles are the same periodic orbit
        assert_eq!(sol.time_s.len(), 2 * n);
        assert_eq!(sol.dte_m[3], sol.dte_m[n + 3]);
    }
}

#[test]
fn low_speed_dte_equals_ste() {
    let cfg = nasa();
    let o = op(400.0, 10.0);
    let w = o.torque_nm / cfg.pair.pinion.base_radius_m;
    // tip relief that unloads the pair ends: k(t) continuous, no stiffness jumps
    let relief = relief_profile(&cfg.pair, o.torque_nm, 256, 25e-6, 4.5e-3);
    let sol = simulate(&Plant::new(&cfg.pair, &cfg.rig, &FrictionModel::None, &settings(256)), &relief, &o).unwrap();
    assert_eq!(sol.status, SteadyStatus::Converged);
    let (dte, ste) = (&sol.metrics.dte, &sol.metrics.ste);
    assert!(rel(dte.pp, ste.pp) < 0.01, "p-p DTE {} vs STE {}", dte.pp, ste.pp);
    assert!(rel(dte.mean, ste.mean) < 0.01, "mean DTE {} vs STE {}", dte.mean, ste.mean);
    assert!(rel(sol.metrics.normal_load_total.mean, w) < 1e-3);
    // the static load sharing is reproduced pair by pair
    let n = sol.samples_per_cycle;
    for j in 0..n {
        let tau = j as f64 / n as f64 * cfg.pair.base_pitch_m;
        let stat = [relief.static_load(tau + cfg.pair.base_pitch_m), relief.static_load(tau)];
        for (i, st) in stat.iter().enumerate() {
            assert!((sol.normal_load_n[i][j] - st).abs() < 0.01 * w, "sample {j} pair {i}: {} vs static {st}", sol.normal_load_n[i][j],);
        }
    }
    // unmodified involute: the stiffness jumps at pair entry / exit ring for ~1 ms even at
    // 10 rpm; away from them the response is quasi-static
    let inv = table_profile(&cfg.pair, o.torque_nm, 256);
    let sol = simulate(&Plant::new(&cfg.pair, &cfg.rig, &FrictionModel::None, &settings(256)), &inv, &o).unwrap();
    assert!(rel(sol.metrics.dte.mean, sol.metrics.ste.mean) < 0.01);
    let dt = sol.mesh_period_s / n as f64;
    let t_exit = cfg.pair.s_b() / cfg.pair.base_pitch_m * sol.mesh_period_s;
    let settled: Vec<usize> = (0..n)
        .filter(|&j| {
            let t = j as f64 * dt;
            t > 2e-3 && !(t >= t_exit && t < t_exit + 2e-3)
        })
        .collect();
    let d: Vec<f64> = settled.iter().map(|&j| sol.dte_m[j]).collect();
    let s: Vec<f64> = settled.iter().map(|&j| sol.ste_m[j]).collect();
    assert!(rel(peak_to_peak(&d), peak_to_peak(&s)) < 0.01);
    for (a, b) in d.iter().zip(&s) {
        assert!(rel(*a, *b) < 0.01, "quasi-static DTE {a} vs STE {b}");
    }
}

#[test]
fn mean_loa_bearing_force_is_transmitted_load_without_friction() {
    let sol = run(400.0, 4875.0, &FrictionModel::None);
    let w = sol.operating.torque_nm / nasa().pair.pinion.base_radius_m;
    let m = sol.metrics.bearing_pinion_loa.mean;
    assert!(rel(m, w) < 0.005, "mean F_pbx {m} vs W {w}");
    // action = reaction on average at the gear bearing (force of its bearing on the gear is −W)
    assert!(rel(-sol.metrics.bearing_gear_loa.mean, w) < 0.005);
}

#[test]
fn friction_lowers_mean_loa_bearing_force_by_mean_friction_torque() {
    let cfg = nasa();
    let rbp = cfg.pair.pinion.base_radius_m;
    let sol = run(400.0, 4875.0, &coulomb(0.04));
    let w = sol.operating.torque_nm / rbp;
    let m = sol.metrics.bearing_pinion_loa.mean;
    let expected = w - sol.mean_friction_torque_pinion_nm / rbp;
    assert!(m < w * (1.0 - 1e-3), "friction must lower the mean LOA bearing force: {m} vs W {w}");
    assert!(rel(m, expected) < 2e-4, "mean F_pbx {m} vs W − ⟨ΣF X_p⟩/r_bp = {expected}");
    // independent sample estimate of ⟨ΣF_i X_pi⟩ from the series and the geometry
    let pair = &cfg.pair;
    let n = sol.samples_per_cycle;
    let mut acc = 0.0;
    for j in 0..n {
        let tau = j as f64 / n as f64 * pair.base_pitch_m;
        let xp = [pair.rho_p(tau + pair.base_pitch_m), pair.rho_p(tau)];
        acc += sol.friction_force_n[0][j] * xp[0] + sol.friction_force_n[1][j] * xp[1];
    }
    let sample = acc / n as f64;
    assert!(rel(sample, sol.mean_friction_torque_pinion_nm) < 0.02, "sample ⟨ΣF X_p⟩ {sample} vs {}", sol.mean_friction_torque_pinion_nm);
}

#[test]
fn friction_power_is_dissipated_and_equals_mean_of_mu_n_vs() {
    let cfg = nasa();
    let lub = cfg.lubricant.as_ref().unwrap();
    let lubricant = *lub;
    let models = [
        coulomb(0.04),
        smooth(0.04, 5e3),
        FrictionModel::from_name("benedict-kelley", 0.0, 1.0, Some(lubricant)).unwrap(),
        FrictionModel::from_name("xu-kahraman", 0.0, 1.0, Some(lubricant)).unwrap(),
    ];
    for fr in &models {
        let sol = run(400.0, 4875.0, fr);
        let p = sol.metrics.friction_power_w;
        assert!(p > 0.0, "{}: friction power {p}", fr.name());
        let n = sol.time_s.len();
        let mut acc = 0.0;
        for j in 0..n {
            for i in 0..2 {
                let f = sol.mu[i][j] * sol.normal_load_n[i][j];
                assert!((f - sol.friction_force_n[i][j]).abs() <= 1e-9 * f.abs().max(1.0));
                // signed power μ N v_s is itself ≥ 0: friction opposes sliding
                assert!(f * sol.sliding_velocity_m_s[i][j] >= -1e-9, "{}: friction does work", fr.name());
                acc += (f * sol.sliding_velocity_m_s[i][j]).abs();
            }
        }
        let sample = acc / n as f64;
        assert!(rel(p, sample) < 0.01, "{}: P {p} vs sample mean {sample}", fr.name());
        let eff = sol.metrics.mesh_efficiency;
        assert!(eff > 0.98 && eff < 1.0, "{}: efficiency {eff}", fr.name());
    }
}

#[test]
fn friction_force_pp_is_set_by_the_reversal_at_the_pitch_point() {
    let cfg = nasa();
    let pair = &cfg.pair;
    let mu = 0.04;
    for torque in [100.0, 400.0, 700.0] {
        let sol = run(torque, 4875.0, &coulomb(mu));
        let n = sol.samples_per_cycle;
        // pair #1 passes P at τ = L_AP; single contact there for the NASA pair (L_AP > s_B)
        assert!(pair.l_ap_m > pair.s_b());
        let kp = pair.l_ap_m / pair.base_pitch_m * n as f64;
        let (kb, ka) = (kp.floor() as usize, kp.floor() as usize + 1);
        let sn = &sol.normal_load_total_n;
        let sf = &sol.friction_force_total_n;
        assert!(sf[kb] < 0.0 && sf[ka] > 0.0, "friction must reverse at P");
        let pp = peak_to_peak(sf);
        let lower = mu * (sn[kb] + sn[ka]);
        let upper = 2.0 * mu * sn.iter().cloned().fold(0.0, f64::max);
        assert!(pp >= lower * (1.0 - 1e-9) && pp <= upper, "{torque} lb-in: pp ΣF {pp} not within [{lower}, {upper}]");
        // so the ΣF fluctuation is of the order of 2 μ W
        let w = sol.operating.torque_nm / pair.pinion.base_radius_m;
        assert!(pp > 1.2 * mu * w, "pp ΣF {pp} vs 2μW {}", 2.0 * mu * w);
    }
}

/// Reference: 1-DOF torsional LTV model m_e ü + c(t) u̇ + k(t) u = W (μ = 0), integrated
/// with RK4 through many periods, the event at pair #0's exit as a step boundary.
fn torsional_reference(torque_lbin: f64, speed_rpm: f64, n_out: usize) -> Vec<f64> {
    let cfg = nasa();
    let pair = &cfg.pair;
    let o = op(torque_lbin, speed_rpm);
    let mesh = table_profile(pair, o.torque_nm, 256);
    let lambda = pair.base_pitch_m;
    let t = pair.mesh_period_s(o.speed_rad_s);
    let me = pair.equivalent_mass_kg();
    let w = o.torque_nm / pair.pinion.base_radius_m;
    let ksum = |tau: f64, pair0: bool| mesh.k_eff(tau) + if pair0 { mesh.k_eff((tau + lambda).min(pair.path_length_m)) } else { 0.0 };
    // k̄ by a fine midpoint rule
    let m = 200_000;
    let kbar: f64 = (0..m)
        .map(|j| {
            let tau = (j as f64 + 0.5) / m as f64 * lambda;
            ksum(tau, tau < pair.s_b())
        })
        .sum::<f64>()
        / m as f64;
    let rho = 2.0 * cfg.rig.mesh_damping_ratio * (kbar * me).sqrt() / kbar;
    let f = |tau: f64, pair0: bool, y: [f64; 2]| {
        let k = ksum(tau, pair0);
        [y[1], (w - k * y[0] - rho * k * y[1]) / me]
    };
    let tb = pair.s_b() / lambda * t;
    let sub = 64; // sub-steps per output interval
    let h = t / (n_out * sub) as f64;
    let mut y = [w / kbar, 0.0];
    let mut out = vec![0.0; n_out];
    for _period in 0..80 {
        let mut tt = 0.0;
        for o in out.iter_mut() {
            *o = y[0];
            for _ in 0..sub {
                // split the step at t_B if it straddles it
                let mut segs = vec![(tt, tt + h)];
                if tt < tb && tt + h > tb {
                    segs = vec![(tt, tb), (tb, tt + h)];
                }
                for (a, b) in segs {
                    let hh = b - a;
                    let pair0 = 0.5 * (a + b) < tb;
                    let tau = |x: f64| x / t * lambda;
                    let k1 = f(tau(a), pair0, y);
                    let k2 = f(tau(a + hh / 2.0), pair0, [y[0] + hh / 2.0 * k1[0], y[1] + hh / 2.0 * k1[1]]);
                    let k3 = f(tau(a + hh / 2.0), pair0, [y[0] + hh / 2.0 * k2[0], y[1] + hh / 2.0 * k2[1]]);
                    let k4 = f(tau(b), pair0, [y[0] + hh * k3[0], y[1] + hh * k3[1]]);
                    for i in 0..2 {
                        y[i] += hh / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                    }
                }
                tt += h;
            }
        }
    }
    out
}

#[test]
fn very_stiff_bearings_reduce_to_the_torsional_model() {
    let mut cfg = nasa();
    for k in [&mut cfg.rig.k_pinion_loa, &mut cfg.rig.k_pinion_oloa, &mut cfg.rig.k_gear_loa, &mut cfg.rig.k_gear_oloa] {
        *k *= 1e4;
    }
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, 256);
    let sol = simulate(&Plant::new(&cfg.pair, &cfg.rig, &FrictionModel::None, &settings(256)), &mesh, &o).unwrap();
    assert_eq!(sol.status, SteadyStatus::Converged);
    let reference = torsional_reference(400.0, 4875.0, 256);
    let dte = &sol.dte_m[..256];
    let (pp, pp_ref) = (peak_to_peak(dte), peak_to_peak(&reference));
    assert!(rel(pp, pp_ref) < 0.005, "p-p DTE {pp} vs torsional {pp_ref}");
    assert!(rel(mean(dte), mean(&reference)) < 0.005);
    let max_dev = dte.iter().zip(&reference).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(max_dev < 0.01 * pp_ref, "max deviation {max_dev} vs p-p {pp_ref}");
    // and with the default bearings the translational DOFs do matter
    let soft = run(400.0, 4875.0, &FrictionModel::None);
    assert!(rel(soft.metrics.dte.pp, pp_ref) > 0.01);
}
