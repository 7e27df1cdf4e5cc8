//! Convergence of the analytical single-pair stiffness k(s) and of what the static model
//! makes of it (the mesh stiffness and the STE) in the number of Gauss–Legendre panels of
//! the potential-energy integrals (`static.integration_points`, src/compliance/energy.rs).
//!
//! Composite 3-point Gauss–Legendre on a smooth integrand converges as h⁶ (h the panel
//! width); the integrands (the fillet trochoid and the involute, both analytic on their
//! sections) are smooth, so the error falls by ≈ 2⁶ = 64 per doubling until it reaches the
//! rounding floor of the trochoid's central-difference derivative (step 1e-7 rad: ≈ 1e-9
//! relative). The criterion of the default panel count (docs/config.md): on every shipped
//! config, k(s) at every tabulated position, the mesh stiffness ΣN_i/δ and the STE of the
//! static solution at the relief peak torque (no relief and the Harris-tuned long relief,
//! whose amount is itself found from k), and the tuned long-relief amount, all agree with
//! a 6400-panel reference to `TOL` = 1e-6 relative (the reports print 6 significant
//! figures at most, e.g. `%.4e`).

use gearopt::compliance::ToothProfile;
use gearopt::config::Config;
use gearopt::geometry::relief::{Classical, ReliefDesign};
use gearopt::model::{tooth_blank, PairModel};
use std::path::PathBuf;

const TOL: f64 = 1e-6;
const REFERENCE_PANELS: usize = 6400;
const CONFIGS: [&str; 3] = ["configs/nasa-28t.toml", "configs/m4-z21-37.toml", "configs/fzg-c.toml"];

fn config(name: &str) -> Config {
    Config::load(&PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(name)).expect("shipped config")
}

/// What a panel count changes: k at the tabulated positions (N/m), and for no relief and
/// the tuned long relief at the peak torque the mesh stiffness (N/m) and STE (m) at every
/// static position, and the long relief's amount (m).
struct Outputs {
    k: Vec<f64>,
    mesh_k: Vec<Vec<f64>>,
    ste: Vec<Vec<f64>>,
    amount_m: f64,
}

fn outputs(mut cfg: Config, panels: usize) -> Outputs {
    cfg.statics.integration_points = panels;
    let torque = cfg.relief_peak_torque_nm;
    let model = PairModel::new(cfg, None).expect("valid pair");
    let long = model.classical(Classical::Long);
    let k = |s: f64| model.k(s);
    let (mut mesh_k, mut ste) = (Vec::new(), Vec::new());
    for design in [ReliefDesign::none(), long.clone()] {
        let sol = model.static_model(&design, &k).solve(torque);
        assert!(sol.solved, "static solution of {} panels", panels);
        mesh_k.push(sol.mesh_k_n_per_m);
        ste.push(sol.ste_m);
    }
    Outputs {
        k: model.stiffness.k_N_per_m.clone(),
        mesh_k,
        ste,
        amount_m: long.pinion.as_ref().expect("long relief on the pinion").amount_m,
    }
}

/// Largest |a − b| / max|b| over paired series (relative to the series' scale, so an STE
/// crossing zero is not divided by a tiny value).
fn rel(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter().zip(b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs() / scale))
}

/// The largest relative difference of every output of `a` from the reference `r`.
fn error(a: &Outputs, r: &Outputs) -> f64 {
    let mut e = rel(&a.k, &r.k);
    for (x, y) in a.mesh_k.iter().zip(&r.mesh_k).chain(a.ste.iter().zip(&r.ste)) {
        e = e.max(rel(x, y));
    }
    e.max((a.amount_m / r.amount_m - 1.0).abs())
}

/// The shipped default meets the criterion on every shipped config, and it is not met
/// trivially: the error falls under refinement (by more than 2 per doubling from 2 panels
/// on while above 1e-8), so the comparison does measure the quadrature. The observed
/// order is 4–6 on the NASA and m4 pairs and 1.5–2 on FZG C, whose pinion's form circle
/// is 2.6 µm above its base circle, where the involute integrand (dβ/dr = −tan α_r / r)
/// behaves as √(r − r_b) (the distances are printed).
#[test]
fn default_panel_count_is_converged_to_1e_6() {
    for name in CONFIGS {
        let cfg = config(name);
        let default = cfg.statics.integration_points;
        let pair = &cfg.pair;
        for (gear, blank) in [("pinion", tooth_blank(pair, &pair.pinion)), ("gear", tooth_blank(pair, &pair.gear))] {
            let prof = ToothProfile::new(&blank, gear).expect("valid tooth");
            let (rf, rb) = (prof.form_radius_m(), prof.base_radius_m());
            println!(
                "{name} {gear}: form radius − base radius {:.3e} m ({:.2e} of the involute height)",
                rf - rb,
                (rf - rb) / (prof.tip_radius_m() - rf)
            );
        }
        let reference = outputs(cfg.clone(), REFERENCE_PANELS);
        let mut errors = Vec::new();
        for n in [1, 2, 4, 8, 16, 32, 64, 128, 400] {
            errors.push((n, error(&outputs(cfg.clone(), n), &reference)));
        }
        let at_default = error(&outputs(cfg.clone(), default), &reference);
        let table: Vec<String> = errors.iter().map(|(n, e)| format!("{n}: {e:.2e}")).collect();
        println!("{name}: relative error vs {REFERENCE_PANELS} panels: {}; default {default} panels: {at_default:.2e}", table.join(", "));
        assert!(at_default < TOL, "{name}: {default} panels (static.integration_points default) differ by {at_default:.2e} > {TOL:e}");
        let (_, coarse) = errors[0];
        assert!(coarse > 100.0 * TOL, "{name}: even 1 panel is within {coarse:.2e}: the comparison does not measure the quadrature");
        for w in errors.windows(2) {
            let ((n0, e0), (n1, e1)) = (w[0], w[1]);
            if n0 >= 2 && e0 > 1e-8 {
                assert!(e1 < e0 / 2.0, "{name}: {n0} → {n1} panels: error {e0:.2e} → {e1:.2e}, not converging");
            }
        }
    }
}
