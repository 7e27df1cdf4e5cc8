//! Single-pair mesh stiffness of the NASA 28/28 pair (seed Table 1) and the FZG type C
//! pair: against ISO 6336-1, convergence, shape along the path, each term, bore effect,
//! and against the externally supplied NASA table.
//!
//! Stated assumptions for the inputs (not given by the sources):
//! * NASA: cutter tip radius ρ_fP = 0.3 m; the given root diameter 3.139 in fixes the
//!   cutter dedendum (1.444 m); profile shift x = 0 (the thickness 0.191 in < 0.19635 in
//!   is backlash thinning); bore radius 0.75 in (docs/model.md).
//! * FZG C: standard basic rack h_fP = 1.25 m, ρ_fP = 0.25 m, no backlash thinning,
//!   root radius r + x m − 1.25 m; bore radius 15 mm (30 mm shaft diameter) for both
//!   gears, h_f = r_f/r_int = 2.08 / 3.27. (A 30 mm bore *radius* would leave a 1.2 mm
//!   pinion rim, h_f = 1.04, far outside the proportions Sainsot fitted.)
//! * ISO C_B: basic rack h_fP = 1.25 m for both pairs (gives the spec's 8.0e7 N/m for
//!   NASA); the value with the NASA cutter dedendum is printed as well.

use std::f64::consts::PI;
use std::path::PathBuf;

use gearopt::compliance::*;

const IN: f64 = 0.0254;

fn nasa_blank() -> ToothBlank {
    let m = IN / 8.0;
    ToothBlank {
        teeth: 28,
        module_m: m,
        pressure_angle_rad: 20f64.to_radians(),
        profile_shift: 0.0,
        tip_radius_m: 0.5 * 3.738 * IN,
        root_radius_m: 0.5 * 3.139 * IN,
        cutter_tip_radius_m: 0.3 * m,
        tooth_thickness_pitch_m: 0.191 * IN,
        bore_radius_m: 0.75 * IN,
        youngs_modulus_Pa: 207e9,
        poisson: 0.3,
    }
}

fn nasa() -> (ToothBlank, ToothBlank, ContactPath) {
    let p = nasa_blank();
    let path = ContactPath::from_centre_distance(&p, &p, 3.5 * IN, 0.25 * IN).unwrap();
    (p, p, path)
}

fn fzg_blank(z: u32, x: f64, da: f64) -> ToothBlank {
    let m = 4.5e-3;
    let a = 20f64.to_radians();
    ToothBlank {
        teeth: z,
        module_m: m,
        pressure_angle_rad: a,
        profile_shift: x,
        tip_radius_m: 0.5 * da,
        root_radius_m: 0.5 * m * z as f64 + x * m - 1.25 * m,
        cutter_tip_radius_m: 0.25 * m,
        tooth_thickness_pitch_m: ToothBlank::standard_tooth_thickness(m, x, a),
        bore_radius_m: 15e-3,
        youngs_modulus_Pa: 206e9,
        poisson: 0.3,
    }
}

fn fzg() -> (ToothBlank, ToothBlank, ContactPath) {
    let p = fzg_blank(16, 0.1817, 82.46e-3);
    let g = fzg_blank(24, 0.1715, 118.36e-3);
    let a = p.pressure_angle_rad;
    let inv_w = involute(a) + 2.0 * a.tan() * (p.profile_shift + g.profile_shift) / 40.0;
    let aw = inverse_involute(inv_w);
    // The zero-backlash centre distance of this α_w is the FZG C 91.5 mm.
    let a_w = 0.5 * 4.5e-3 * 40.0 * a.cos() / aw.cos();
    assert!((a_w - 91.5e-3).abs() < 0.05e-3, "centre distance {a_w}");
    let path = ContactPath::from_operating_pressure_angle(&p, &g, aw, 14e-3).unwrap();
    (p, g, path)
}

fn iso(p: &ToothBlank, g: &ToothBlank, path: &ContactPath) -> f64 {
    iso6336_single_stiffness(p, g, path.face_width_m, 1.25 * p.module_m)
}

fn report(name: &str, p: &ToothBlank, g: &ToothBlank, path: &ContactPath) -> SinglePairStiffness {
    let k = analytical(p, g, path, 201, 100).unwrap();
    let c = iso(p, g, path);
    let eps = path.contact_ratio(p.teeth);
    println!(
        "{name}: Z = {:.4} mm, eps = {eps:.4}, k_max = {:.4e}, k_min = {:.4e} N/m, argmax s/Z = {:.3}, \
         ISO c'b = {c:.4e} N/m (c_ga b = {:.4e}), k_max/c'b = {:.3}",
        path.path_length_m * 1e3,
        k.max(),
        k.min(),
        k.argmax_s() / path.path_length_m,
        iso6336_mesh_stiffness(c, eps),
        k.max() / c
    );
    let sp = path.pitch_point_m();
    let bd = breakdown_at(p, g, path, sp, 100).unwrap();
    println!(
        "{name} at P (s = {:.3} mm): hertz {:.3e}; pinion b/s/a/f {:.3e}/{:.3e}/{:.3e}/{:.3e}; \
         gear b/s/a/f {:.3e}/{:.3e}/{:.3e}/{:.3e} m/N; k = {:.4e} N/m",
        sp * 1e3,
        bd.hertz,
        bd.pinion.bending,
        bd.pinion.shear,
        bd.pinion.axial,
        bd.pinion.foundation,
        bd.gear.bending,
        bd.gear.shear,
        bd.gear.axial,
        bd.gear.foundation,
        bd.stiffness()
    );
    k
}

#[test]
fn nasa_geometry_matches_seed() {
    let (p, _, path) = nasa();
    assert!((path.path_length_m - 14.715e-3).abs() < 0.01e-3, "Z = {}", path.path_length_m);
    assert!((path.contact_ratio(p.teeth) - 1.570).abs() < 0.005);
    let c = iso(&p, &p, &path);
    assert!((c / 8.0e7 - 1.0).abs() < 0.02, "ISO c'b = {c}");
    let cm = iso6336_mesh_stiffness(c, path.contact_ratio(p.teeth));
    assert!((cm / 1.14e8 - 1.0).abs() < 0.02, "ISO c_ga b = {cm}");
}

#[test]
fn max_stiffness_within_iso_band() {
    for (name, (p, g, path)) in [("NASA", nasa()), ("FZG C", fzg())] {
        let k = report(name, &p, &g, &path);
        let r = k.max() / iso(&p, &g, &path);
        println!("{name}: k_max / ISO c'b = {r:.3}");
        assert!(r > 0.6 && r < 1.1, "{name}: ratio {r}");
        if name == "NASA" {
            let c_cutter = iso6336_single_stiffness(&p, &g, path.face_width_m, p.rack_dedendum_m());
            println!("NASA: ISO c'b with the cutter dedendum {:.3} m: {c_cutter:.4e} N/m", p.rack_dedendum_m() / p.module_m);
        }
    }
}

#[test]
fn converged_in_points_and_integration() {
    for (name, (p, g, path)) in [("NASA", nasa()), ("FZG C", fzg())] {
        let a = analytical(&p, &g, &path, 101, 50).unwrap();
        let b = analytical(&p, &g, &path, 201, 100).unwrap();
        let d = (a.max() / b.max() - 1.0).abs();
        println!("{name}: max change on doubling = {d:.2e}");
        assert!(d < 1e-3, "{name}: {d}");
        // Also pointwise at the ends (fillet integrals most sensitive there).
        for s in [0.0, path.path_length_m] {
            let d = (a.at(s) / b.at(s) - 1.0).abs();
            assert!(d < 1e-3, "{name} at {s}: {d}");
        }
    }
}

#[test]
fn positive_and_peaked_near_middle() {
    for (name, (p, g, path)) in [("NASA", nasa()), ("FZG C", fzg())] {
        let k = analytical(&p, &g, &path, 201, 60).unwrap();
        assert!(k.k_N_per_m.iter().all(|&v| v.is_finite() && v > 0.0));
        let z = path.path_length_m;
        let sm = k.argmax_s() / z;
        assert!(sm > 0.3 && sm < 0.7, "{name}: peak at s/Z = {sm}");
        // Softer at both ends than at the peak, by a visible margin.
        assert!(k.at(0.0) < 0.9 * k.max() && k.at(z) < 0.9 * k.max(), "{name}");
        assert!(k.min() > 0.3 * k.max(), "{name}");
        // Endpoints of the table are A and D.
        assert_eq!(k.s_m[0], 0.0);
        assert!((k.s_m[200] - z).abs() < 1e-15);
    }
}

#[test]
fn each_term_positive_and_hertz_constant() {
    for (name, (p, g, path)) in [("NASA", nasa()), ("FZG C", fzg())] {
        let mut hertz = None;
        for i in 0..=10 {
            let s = path.path_length_m * i as f64 / 10.0;
            let bd = breakdown_at(&p, &g, &path, s, 60).unwrap();
            for t in [bd.pinion, bd.gear] {
                for v in [t.bending, t.shear, t.axial, t.foundation] {
                    assert!(v.is_finite() && v > 0.0, "{name} at {s}: {bd:?}");
                }
            }
            assert!(bd.hertz > 0.0);
            let h = *hertz.get_or_insert(bd.hertz);
            assert_eq!(h, bd.hertz, "{name}: Hertz term depends on position");
            // Bending of the pinion grows as the load climbs its tooth (A → D).
            let _ = i;
        }
        let a = breakdown_at(&p, &g, &path, 0.0, 60).unwrap();
        let d = breakdown_at(&p, &g, &path, path.path_length_m, 60).unwrap();
        assert!(d.pinion.bending > a.pinion.bending && a.gear.bending > d.gear.bending, "{name}");
        let kh = PI * p.youngs_modulus_Pa * path.face_width_m / (4.0 * (1.0 - p.poisson * p.poisson));
        if p.youngs_modulus_Pa == g.youngs_modulus_Pa {
            assert!((a.hertz * kh - 1.0).abs() < 1e-12);
        }
    }
}

/// Sainsot et al. (2004) hold the bore fixed: a larger bore (thinner rim between bore
/// and root, h_f = r_f/r_int closer to 1) means less material loaded in series, so the
/// foundation term and the pair get *stiffer*. Their formula does not model a thin rim
/// bending as a ring (the usual "thin rim softens"), which needs a rim/web model.
#[test]
fn bore_radius_effect() {
    for (name, (p, g, path)) in [("NASA", nasa()), ("FZG C", fzg())] {
        let base = analytical(&p, &g, &path, 51, 60).unwrap();
        let (mut p2, mut g2) = (p, g);
        p2.bore_radius_m = 0.8 * p.root_radius_m;
        g2.bore_radius_m = 0.8 * g.root_radius_m;
        let thin = analytical(&p2, &g2, &path, 51, 60).unwrap();
        let (mut p3, mut g3) = (p, g);
        p3.bore_radius_m = 0.25 * p.root_radius_m;
        g3.bore_radius_m = 0.25 * g.root_radius_m;
        let thick = analytical(&p3, &g3, &path, 51, 60).unwrap();
        println!(
            "{name}: k_max thick body (r_int = 0.25 r_f) {:.4e}, given bore {:.4e}, thin rim (0.8 r_f) {:.4e} N/m",
            thick.max(),
            base.max(),
            thin.max()
        );
        assert!(thin.max() > base.max() && base.max() > thick.max(), "{name}");
        // The foundation term alone carries the whole effect.
        let s = path.pitch_point_m();
        let a = breakdown_at(&p, &g, &path, s, 60).unwrap();
        let b = breakdown_at(&p2, &g2, &path, s, 60).unwrap();
        assert_eq!(a.pinion.bending, b.pinion.bending);
        assert!(b.pinion.foundation < a.pinion.foundation);
    }
}

#[test]
fn compare_with_supplied_nasa_table() {
    let (p, g, path) = nasa();
    let file = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/stiffness/nasa-28t-single-pair.csv");
    let t = read_table(&file, path.path_length_m).unwrap();
    let k = analytical(&p, &g, &path, 201, 100).unwrap();
    let r_max = k.max() / t.max();
    let r_min = k.min() / t.min();
    let mut r_lo = f64::INFINITY;
    let mut r_hi = 0.0f64;
    for &s in &t.s_m {
        let r = k.at(s) / t.at(s);
        r_lo = r_lo.min(r);
        r_hi = r_hi.max(r);
    }
    println!(
        "NASA vs table: table max {:.4e} min {:.4e}; ours/table: max {r_max:.3}, min {r_min:.3}, pointwise {r_lo:.3}..{r_hi:.3}; \
         table max / ISO c'b = {:.3}",
        t.max(),
        t.min(),
        t.max() / iso(&p, &g, &path)
    );
    // The table is softer by design (its README: the real rack-cut fillet gives 20–40 %
    // stiffer). Allow 1.0–1.6 on the peak: stiffer than the table, but not by more than
    // the documented 40 % plus margin for ρ_fP and θ_f conventions.
    assert!(r_max > 1.0 && r_max < 1.6, "ratio {r_max}");
    assert!(r_lo > 0.9 && r_hi < 1.8, "pointwise {r_lo}..{r_hi}");
}

#[test]
fn invalid_inputs_are_errors_not_panics() {
    let (p, g, path) = nasa();
    let msg = |r: Result<SinglePairStiffness, ComplianceError>| r.unwrap_err().to_string();
    assert!(msg(analytical(&p, &g, &path, 1, 50)).contains("n_points"));
    assert!(msg(analytical(&p, &g, &path, 11, 0)).contains("n_integration"));
    let mut bad = p;
    bad.youngs_modulus_Pa = f64::NAN;
    assert!(msg(analytical(&bad, &g, &path, 11, 10)).contains("youngs_modulus_Pa"));
    let mut bad = g;
    bad.bore_radius_m = g.root_radius_m * 1.1;
    let m = msg(analytical(&p, &bad, &path, 11, 10));
    assert!(m.contains("gear blank") && m.contains("bore_radius_m"), "{m}");
    let mut bad = p;
    bad.cutter_tip_radius_m = 0.6 * p.module_m;
    let m = msg(analytical(&bad, &g, &path, 11, 10));
    assert!(m.contains("pinion") && m.contains("overlap"), "{m}");
    let mut bp = path;
    bp.base_radius_p_m *= 1.01;
    assert!(msg(analytical(&p, &g, &bp, 11, 10)).contains("base_radius_p_m"));
    // Contact starting below the pinion's form circle (interference).
    let mut bp = path;
    bp.l_xa_m = 1e-3;
    bp.path_length_m = 1e-3;
    assert!(msg(analytical(&p, &g, &bp, 11, 10)).contains("form radius"));
    assert!(breakdown_at(&p, &g, &path, -1.0, 10).unwrap_err().to_string().contains("s_m"));
    assert!(breakdown_at(&p, &g, &path, f64::NAN, 10).is_err());
    // ISO functions return NaN rather than panic on nonsense.
    assert!(iso6336_single_stiffness(&p, &g, -1.0, 1.25 * p.module_m).is_nan());
    assert!(iso6336_mesh_stiffness(8e7, f64::NAN).is_nan());
}

#[test]
fn fzg_geometry() {
    let (p, g, path) = fzg();
    let eps = path.contact_ratio(p.teeth);
    println!(
        "FZG C: d_f = {:.3}/{:.3} mm, Z = {:.3} mm, eps = {eps:.3}, alpha_w = {:.3} deg",
        2e3 * p.root_radius_m,
        2e3 * g.root_radius_m,
        path.path_length_m * 1e3,
        (path.l_xy_m / (path.base_radius_p_m + path.base_radius_g_m)).atan().to_degrees()
    );
    assert!(eps > 1.40 && eps < 1.48, "{eps}");
    // Both teeth generate without undercut and carry contact on their involutes.
    assert!(breakdown_at(&p, &g, &path, 0.0, 10).is_ok());
    assert!(breakdown_at(&p, &g, &path, path.path_length_m, 10).is_ok());
}

/// Each tooth's bending, shear and axial compliances from the per-tooth tabulated
/// integrals ([`ToothIntegrals`], what `analytical` uses) at positions A, P, D and
/// between, against (a) the direct quadrature refined 50× (the converged integral:
/// < 1e-4 required) and (b) the direct quadrature at the same panel count (the same
/// integral on a different panel layout: the involute panels span form to tip circle,
/// not form circle to contact; both converged, so they agree below the 6 significant
/// figures the reports print, < 1e-6).
#[test]
fn tabulated_integrals_match_direct_and_refined_quadrature() {
    let (n, n_ref) = (400, 20_000);
    for (name, (p, g, path)) in [("NASA", nasa()), ("FZG C", fzg())] {
        let b = path.face_width_m;
        let (pp, gp) = (ToothProfile::new(&p, "pinion").unwrap(), ToothProfile::new(&g, "gear").unwrap());
        let (ip, ig) = (ToothIntegrals::new(&pp, n), ToothIntegrals::new(&gp, n));
        let z = path.path_length_m;
        let (mut same, mut refined) = (0.0f64, 0.0f64);
        for s in [0.0, 0.13 * z, path.pitch_point_m(), 0.71 * z, z] {
            for (prof, integ, roll) in [(&pp, &ip, path.pinion_roll_m(s)), (&gp, &ig, path.gear_roll_m(s))] {
                let load = LoadPoint::new(prof, roll).unwrap();
                let (kb, ks, ka) = integ.compliances(prof, &load, b);
                for (fast, k) in [(kb, 0), (ks, 1), (ka, 2)] {
                    let direct = |m: usize| match k {
                        0 => bending_compliance(prof, &load, b, m),
                        1 => shear_compliance(prof, &load, b, m),
                        _ => axial_compliance(prof, &load, b, m),
                    };
                    assert!(fast.is_finite() && fast > 0.0, "{name} s = {s}: term {k} = {fast}");
                    same = same.max((fast / direct(n) - 1.0).abs());
                    refined = refined.max((fast / direct(n_ref) - 1.0).abs());
                }
            }
        }
        println!("{name}: tabulated vs direct ({n} panels) {same:.2e}, vs refined ({n_ref} panels) {refined:.2e}");
        assert!(same < 1e-6, "{name}: tabulated vs direct quadrature {same}");
        assert!(refined < 1e-4, "{name}: tabulated vs refined quadrature {refined}");
    }
}
