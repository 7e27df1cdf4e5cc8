//! Convergence of the fixed-step RK4 periodic solver.

mod dynamics_support;
use dynamics_support::*;
use gearopt::dynamics::{simulate, DynamicSettings, DynamicSolution, Formulation, Plant};
use gearopt::metrics::peak_to_peak;

fn solve(n: usize, max_omega_h: f64, friction: &gearopt::dynamics::friction::FrictionModel, profile_n: usize) -> DynamicSolution {
    let cfg = nasa();
    let o = op(400.0, 4875.0);
    let mesh = table_profile(&cfg.pair, o.torque_nm, profile_n);
    let s = DynamicSettings {
        steps_per_cycle: n,
        output_cycles: 2,
        formulation: Formulation::Linear,
        max_omega_h,
        samples_per_mode_period: 0,
        ..Default::default()
    };
    simulate(&Plant::new(&cfg.pair, &cfg.rig, friction, &s), &mesh, &o).unwrap()
}

/// Max |DTE_n − DTE_ref| over the samples common to all grids (every n_min-th of a period).
fn error(a: &DynamicSolution, r: &DynamicSolution, n_min: usize) -> f64 {
    let (na, nr) = (a.samples_per_cycle, r.samples_per_cycle);
    (0..n_min).map(|j| (a.dte_m[j * na / n_min] - r.dte_m[j * nr / n_min]).abs()).fold(0.0, f64::max)
}

#[test]
fn rk4_converges_with_fourth_order_on_a_smooth_case() {
    // model IV friction (smooth), profile kinks on every grid (profile 64 positions per cycle),
    // no automatic sub-steps: h halves exactly
    let fr = smooth(0.04, 5e3);
    let reference = solve(4096, 2.5, &fr, 64);
    let e: Vec<f64> = [128, 256, 512].iter().map(|&n| error(&solve(n, 2.5, &fr, 64), &reference, 128)).collect();
    let r1 = e[0] / e[1];
    let r2 = e[1] / e[2];
    println!("errors {e:?}, ratios {r1:.2} {r2:.2}");
    assert!(r1 > 11.0 && r1 < 22.0, "error ratio {r1} (expected ≈ 16)");
    assert!(r2 > 11.0 && r2 < 22.0, "error ratio {r2} (expected ≈ 16)");
    let pp = reference.metrics.dte.pp;
    assert!(e[1] < 1e-3 * pp);
}

#[test]
fn coulomb_jumps_on_step_boundaries_keep_fourth_order() {
    let fr = coulomb(0.04);
    let reference = solve(4096, 2.5, &fr, 64);
    let e: Vec<f64> = [128, 256, 512].iter().map(|&n| error(&solve(n, 2.5, &fr, 64), &reference, 128)).collect();
    let r = e[1] / e[2];
    assert!(r > 11.0 && r < 22.0, "error ratio {r} (expected ≈ 16), errors {e:?}");
}

#[test]
fn halving_the_step_changes_pp_values_by_less_than_a_tenth_of_a_percent() {
    for fr in [coulomb(0.04), smooth(0.04, 5e3)] {
        let a = solve(256, 0.5, &fr, 256);
        let b = solve(512, 0.5, &fr, 256);
        let pairs = [
            ("dte", &a.dte_m, &b.dte_m),
            ("ΣN", &a.normal_load_total_n, &b.normal_load_total_n),
            ("ΣF", &a.friction_force_total_n, &b.friction_force_total_n),
            ("F_pbx", &a.bearing_pinion_loa_n, &b.bearing_pinion_loa_n),
            ("F_pby", &a.bearing_pinion_oloa_n, &b.bearing_pinion_oloa_n),
            ("F_gbx", &a.bearing_gear_loa_n, &b.bearing_gear_loa_n),
            ("F_gby", &a.bearing_gear_oloa_n, &b.bearing_gear_oloa_n),
        ];
        for (name, x, y) in pairs {
            // same sample times (every second sample of the finer run): integration accuracy
            // only, not the resolution of the sampling
            let y: Vec<f64> = y.iter().step_by(2).cloned().collect();
            let (pa, pb) = (peak_to_peak(x), peak_to_peak(&y));
            assert!(rel(pa, pb) < 1e-3, "{}: {name} p-p {pa} (256) vs {pb} (512)", fr.name());
        }
        assert!(rel(a.metrics.friction_power_w, b.metrics.friction_power_w) < 1e-4);
    }
}
