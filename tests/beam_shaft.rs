//! Beam-element shafts (`dynamics::beam`, issue 24 item 2): closed-form statics, textbook and
//! Timoshenko eigenvalues, convergence under refinement, the issue's table on the rig's
//! shafts, the rigid-shaft limit against the lumped springs, housings, and the Craig–Bampton
//! reduction against the full model.

use gearopt::dynamics::beam::{
    BeamShaft, BeamTheory, Bearing, CraigBampton, Disk, HousingMass, PlaneModel, ShaftMaterial, ShearCoefficient,
};
use gearopt::dynamics::support::{Direction, ShaftSection, ShaftSupport};
use std::f64::consts::PI;

const INCH: f64 = 0.0254;
const RIG: &str = "configs/nasa-28t-rig.toml";

fn steel(e_scale: f64) -> ShaftMaterial {
    ShaftMaterial { youngs_modulus_pa: 2.0e11 * e_scale, poisson: 0.3, density_kg_m3: 7850.0 }
}

fn solid(l: f64, d: f64) -> ShaftSection {
    ShaftSection { length_m: l, outer_diameter_m: d, inner_diameter_m: 0.0 }
}

/// Uniform shaft of length `l`, Ø `d`, `elements` elements, nodes also at `stations`.
fn uniform(l: f64, d: f64, elements: usize, theory: BeamTheory, stations: &[f64]) -> BeamShaft {
    BeamShaft::new(&[solid(l, d)], steel(1.0), theory, elements as f64 / l, stations).expect("valid shaft")
}

fn bearing(node: usize, k: f64) -> Bearing {
    Bearing { node, stiffness_n_per_m: k, damping_n_s_per_m: 0.0, housing: None }
}

/// EI, κGA of a solid Ø d steel section (Cowper's κ).
fn section_stiffness(d: f64) -> (f64, f64) {
    let m = steel(1.0);
    let (a, i) = (PI * d * d / 4.0, PI * d.powi(4) / 64.0);
    let g = m.youngs_modulus_pa / (2.0 * (1.0 + m.poisson));
    (m.youngs_modulus_pa * i, ShearCoefficient::Cowper.kappa(m.poisson, 0.0) * g * a)
}

#[test]
fn simply_supported_point_load_deflects_by_pa2b2_over_3eil_plus_shear() {
    // off-centre load a = L/3; the bearing springs move the chord, the shaft bends on top:
    // δ − chord = P a²b²/(3EIL) (+ P ab/(κGAL) with shear), exact at the nodes
    let (l, d, p) = (0.15, 0.025, 1000.0);
    let (a, b) = (l / 3.0, 2.0 * l / 3.0);
    let (ei, kga) = section_stiffness(d);
    for (theory, shear) in [(BeamTheory::EULER_BERNOULLI, 0.0), (BeamTheory::TIMOSHENKO, p * a * b / (kga * l))] {
        let shaft = uniform(l, d, 12, theory, &[a]);
        let (g, end) = (shaft.node_at(a, "a").expect("node"), shaft.nodes() - 1);
        let model = PlaneModel::new(shaft, vec![], vec![bearing(0, 1e8), bearing(end, 2e8)], vec![]).expect("model");
        let u = model.static_deflection(&model.point_load(PlaneModel::w(g), p)).expect("solve");
        let (w0, wl) = (u[PlaneModel::w(0)], u[PlaneModel::w(end)]);
        let bending = u[PlaneModel::w(g)] - (w0 + (wl - w0) * a / l);
        let exact = p * a * a * b * b / (3.0 * ei * l) + shear;
        assert!((bending / exact - 1.0).abs() < 1e-9, "{theory:?}: {bending} vs {exact} m");
        // the bearing reactions carry the load by the lever rule: R1 = P b/L, R2 = P a/L
        assert!((1e8 * w0 / (p * b / l) - 1.0).abs() < 1e-9 && (2e8 * wl / (p * a / l) - 1.0).abs() < 1e-9);
    }
}

#[test]
fn overhung_tip_deflection_matches_roark() {
    // Roark, Formulas for Stress and Strain, table 8.1 (overhanging beam, load at the tip):
    // tip deflection P c²(L + c)/(3EI) on rigid supports; shear adds P c(L + c)/(κGAL)
    let (l, c, d, p) = (0.12, 0.04, 0.025, 500.0);
    let (ei, kga) = section_stiffness(d);
    for (theory, shear) in [(BeamTheory::EULER_BERNOULLI, 0.0), (BeamTheory::TIMOSHENKO, p * c * (l + c) / (kga * l))] {
        let shaft = uniform(l + c, d, 16, theory, &[l]);
        let (nb, tip) = (shaft.node_at(l, "span").expect("node"), shaft.nodes() - 1);
        let model = PlaneModel::new(shaft, vec![], vec![bearing(0, 5e7), bearing(nb, 8e7)], vec![]).expect("model");
        let u = model.static_deflection(&model.point_load(PlaneModel::w(tip), p)).expect("solve");
        let (w0, wl) = (u[PlaneModel::w(0)], u[PlaneModel::w(nb)]);
        let bending = u[PlaneModel::w(tip)] - (w0 + (wl - w0) * (l + c) / l);
        let exact = p * c * c * (l + c) / (3.0 * ei) + shear;
        assert!((bending / exact - 1.0).abs() < 1e-9, "{theory:?}: {bending} vs {exact} m");
        // overhung reactions: R1 = −P c/L, R2 = P (L + c)/L
        assert!((5e7 * w0 / (-p * c / l) - 1.0).abs() < 1e-9 && (8e7 * wl / (p * (l + c) / l) - 1.0).abs() < 1e-9);
    }
}

/// Simply supported (pin) shaft of `elements` elements: bearings `pin` times the shaft's
/// centre stiffness 48EI/L³ at both ends (their compliance lowers mode n by ≈ 1e-8 n⁴). First `count` natural frequencies (Hz).
fn pinned_frequencies(l: f64, d: f64, elements: usize, theory: BeamTheory, count: usize) -> Vec<f64> {
    let (ei, _) = section_stiffness(d);
    let pin = 1e8 * 48.0 * ei / l.powi(3);
    let shaft = uniform(l, d, elements, theory, &[]);
    let end = shaft.nodes() - 1;
    let model = PlaneModel::new(shaft, vec![], vec![bearing(0, pin), bearing(end, pin)], vec![]).expect("model");
    model.modes().expect("modes").frequencies_hz[..count].to_vec()
}

/// Timoshenko's simply supported beam, mode n (k = nπ/L, w = W sin kx, ψ = Ψ cos kx):
/// (ρAω² − κGAk²)(ρIω² − EIk² − κGA) = (κGAk)², lower root (Hz).
fn timoshenko_pinned_hz(l: f64, d: f64, n: usize) -> f64 {
    let (ei, kga) = section_stiffness(d);
    let (ra, ri) = (7850.0 * PI * d * d / 4.0, 7850.0 * PI * d.powi(4) / 64.0);
    let k = n as f64 * PI / l;
    let (a, b, c) = (ra * ri, -(ra * (ei * k * k + kga) + ri * kga * k * k), kga * ei * k.powi(4));
    let w2 = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    w2.sqrt() / (2.0 * PI)
}

#[test]
fn bernoulli_limit_matches_the_simply_supported_textbook_eigenvalues() {
    // ω_n = (nπ/L)² √(EI/ρA) (e.g. Rao, Mechanical Vibrations, §8.5); pins are 1e8 × 48EI/L³
    let (l, d) = (0.15, 0.025);
    let f = pinned_frequencies(l, d, 48, BeamTheory::EULER_BERNOULLI, 3);
    for (n, fe) in f.iter().enumerate() {
        let exact = euler_pinned_hz(l, d, n + 1);
        assert!((fe / exact - 1.0).abs() < 1e-5, "mode {}: {fe} vs {exact} Hz", n + 1);
    }
}

#[test]
fn timoshenko_elements_converge_to_timoshenko_beam_theory() {
    // a stubby shaft (L/d = 6) where shear and rotary inertia lower the modes by 3–20 %
    let (l, d) = (0.15, 0.025);
    let f = pinned_frequencies(l, d, 128, BeamTheory::TIMOSHENKO, 3);
    for (n, fe) in f.iter().enumerate() {
        let exact = timoshenko_pinned_hz(l, d, n + 1);
        assert!((fe / exact - 1.0).abs() < 1e-4, "mode {}: {fe} vs {exact} Hz", n + 1);
    }
    let eb = pinned_frequencies(l, d, 64, BeamTheory::EULER_BERNOULLI, 3);
    assert!(f.iter().zip(&eb).all(|(t, e)| t < e), "shear and rotary inertia soften: {f:?} vs {eb:?}");
}

#[test]
fn frequencies_converge_monotonically_under_refinement() {
    // conforming elements, consistent mass, nested meshes: Rayleigh–Ritz upper bounds that
    // fall under refinement. Observed order p = log₂((f_N − f_2N)/(f_2N − f_4N)): Hermite
    // cubics (Euler–Bernoulli) give p = 4; the Timoshenko element interpolates w as
    // (cubic + Φ · linear)/(1 + Φ), Φ = 12EI/(κGAh²) ≫ 1 on a fine mesh, so its mass is that
    // of linear w and p → 2. Richardson extrapolation with the observed p must land on the
    // closed form.
    let (l, d) = (0.15, 0.025);
    // (Euler–Bernoulli from 4 elements: at 128 the pins' round-off, ~1e-8, exceeds its error)
    let cases = [(BeamTheory::EULER_BERNOULLI, [4, 8, 16, 32], 3.7..4.3), (BeamTheory::TIMOSHENKO, [16, 32, 64, 128], 1.8..2.3)];
    for (theory, meshes, orders) in cases {
        let f: Vec<Vec<f64>> = meshes.iter().map(|&n| pinned_frequencies(l, d, n, theory, 3)).collect();
        for mode in 0..3 {
            let s: Vec<f64> = f.iter().map(|v| v[mode]).collect();
            assert!(s.windows(2).all(|w| w[1] < w[0]), "{theory:?} mode {mode}: not monotone {s:?}");
            let p = ((s[1] - s[2]) / (s[2] - s[3])).log2();
            assert!(orders.contains(&p), "{theory:?} mode {}: observed order {p}", mode + 1);
            let richardson = s[3] - (s[2] - s[3]) / (2f64.powf(p) - 1.0);
            let exact = if theory.shear { timoshenko_pinned_hz(l, d, mode + 1) } else { euler_pinned_hz(l, d, mode + 1) };
            assert!((richardson / exact - 1.0).abs() < 2e-6, "{theory:?} mode {}: {richardson} vs {exact}", mode + 1);
            // the Timoshenko finest mesh is still 1e-6 … 6e-5 off; extrapolation gains tenfold
            let gain = (richardson / exact - 1.0).abs() < 0.1 * (s[3] / exact - 1.0);
            assert!(gain || !theory.shear, "{theory:?} mode {}: {richardson} vs {exact}, finest {}", mode + 1, s[3]);
        }
    }
}

/// ω_n = (nπ/L)² √(EI/ρA) (Hz).
fn euler_pinned_hz(l: f64, d: f64, n: usize) -> f64 {
    let (ei, _) = section_stiffness(d);
    ((n as f64) * PI / l).powi(2) * (ei / (7850.0 * PI * d * d / 4.0)).sqrt() / (2.0 * PI)
}

/// The rig's pinion support and the gear disk: mass of the config (the annulus between the
/// pitch radius and the bore) and its diametral inertia m((r_o² + r_i²)/4 + b²/12) with
/// r_o the pitch radius, r_i the bore radius and b the face width (the blank the config's
/// mass describes; the shaft seat inside the bore is part of the beam).
fn rig() -> (ShaftSupport, f64, f64) {
    let path = std::path::Path::new(RIG);
    let text = std::fs::read_to_string(path).expect("read the rig config");
    let config = gearopt::config::Config::from_str(&text, path).expect("rig config");
    let support = config.rig.pinion_support.clone().expect("the rig has a shaft support");
    let g = &config.pair.pinion;
    let (ro, ri, b) = (g.pitch_radius_m, g.bore_radius_m, config.pair.face_width_m);
    (support, g.mass_kg, g.mass_kg * ((ro * ro + ri * ri) / 4.0 + b * b / 12.0))
}

/// First two modes a force at the gear excites (Hz) and the force-into-ground / gear-force
/// ratio at f_m = 2275 Hz and 2 f_m, rig shaft in direction `d`.
fn rig_figures(theory: BeamTheory, d: Direction, per_inch: f64) -> [f64; 4] {
    let (support, m, id) = rig();
    let (model, gear) = PlaneModel::from_support(&support, d, (m, id), theory, per_inch / INCH, [0.0; 2]).expect("model");
    let excited = model.modes().expect("modes").excited_by(PlaneModel::w(gear), 1e-6);
    let t = |f: f64| model.transmissibility(PlaneModel::w(gear), f).expect("off resonance");
    [excited[0], excited[1], t(2275.0), t(4550.0)]
}

/// Issue 24, "Why §2" (also support-model spec §7): (first mode, second mode excited at the
/// gear, ratio at f_m, ratio at 2 f_m) per direction.
const TABLE_EULER: [[f64; 4]; 2] = [[1359.0, 7048.0, 0.774, 0.343], [1182.0, 5900.0, 0.543, 0.366]];
const TABLE_TIMOSHENKO: [[f64; 4]; 2] = [[1331.0, 6636.0, 0.736, 0.366], [1165.0, 5563.0, 0.532, 0.440]];

#[test]
fn rig_shafts_reproduce_the_issue_table() {
    // the issue's mesh, 16 elements per inch (96 on the 6 in shaft); Cowper's κ = 0.886
    for (theory, table, tolerance) in [(BeamTheory::EULER_BERNOULLI, TABLE_EULER, 0.01), (BeamTheory::TIMOSHENKO, TABLE_TIMOSHENKO, 0.03)] {
        for (d, row) in [Direction::Loa, Direction::Oloa].into_iter().zip(table) {
            let ours = rig_figures(theory, d, 16.0);
            let fine = rig_figures(theory, d, 32.0);
            for (q, ((&a, &b), &f)) in ours.iter().zip(&row).zip(&fine).enumerate() {
                assert!((a / b - 1.0).abs() < tolerance, "shear {} {d:?} quantity {q}: {a} vs the table's {b}", theory.shear);
                // converged at 16 per inch: doubling the elements moves nothing by 1e-4
                assert!((a / f - 1.0).abs() < 1e-4, "shear {} {d:?} quantity {q}: {a} at 16/in, {f} at 32/in", theory.shear);
            }
        }
    }
}

#[test]
fn beam_static_stiffness_at_the_gear_equals_the_castigliano_support() {
    // `ShaftSupport::lumped` integrates m²/EI + v²/κGA on the stepped shaft and adds the
    // bearings in series; the Timoshenko elements are exact in statics, so they must agree
    for gear_in in [3.0, 2.0] {
        let (mut support, m, id) = rig();
        support.sections[0].length_m = (gear_in - 0.125) * INCH;
        support.sections[2].length_m = (6.0 - gear_in - 0.125) * INCH;
        support.mounting = gearopt::dynamics::support::Mounting::Straddle { gear_position_m: gear_in * INCH };
        for d in [Direction::Loa, Direction::Oloa] {
            let (model, g) = PlaneModel::from_support(&support, d, (m, id), BeamTheory::TIMOSHENKO, 16.0 / INCH, [0.0; 2]).expect("model");
            let u = model.static_deflection(&model.point_load(PlaneModel::w(g), 1.0)).expect("solve");
            let k_sb = support.lumped(d).stiffness_n_per_m;
            assert!(
                (u[PlaneModel::w(g)] * k_sb - 1.0).abs() < 1e-9,
                "gear at {gear_in} in {d:?}: {} vs {}",
                1.0 / u[PlaneModel::w(g)],
                k_sb
            );
            let tilt = u[PlaneModel::theta(g)];
            assert!((tilt / support.slope_compliance(d) - 1.0).abs() < 1e-9 || gear_in == 3.0 && tilt.abs() < 1e-15);
        }
    }
}

#[test]
fn rigid_shaft_limit_equals_the_lumped_springs() {
    // E → ∞: the shaft is a rigid body (mass m_s + m_g) on the two bearings in parallel;
    // the lumped layout of `dynamics::support` has k_sb → 1/(R1²/k1 + R2²/k2) = k1 + k2 at
    // mid-span and m_se → m_s, so f₁ → √((k1 + k2)/(m_g + m_s))/2π and the force ratio
    // → |k/(k − m ω²)|. The approach is O(k_b/k_s), i.e. ∝ 1/E.
    let (base, m, id) = rig();
    let error = |scale: f64, d: Direction| -> [f64; 3] {
        let mut support = base.clone();
        support.youngs_modulus_pa *= scale;
        let (model, g) = PlaneModel::from_support(&support, d, (m, id), BeamTheory::TIMOSHENKO, 8.0 / INCH, [0.0; 2]).expect("model");
        let lumped = support.lumped(d);
        let me = m + lumped.participating_mass_kg;
        let k: f64 = match d {
            Direction::Loa => base.bearing_loa_n_per_m.iter().sum(),
            Direction::Oloa => base.bearing_oloa_n_per_m.iter().sum(),
        };
        let rigid = (k / (m + support.shaft_mass_kg())).sqrt() / (2.0 * PI);
        let lumped_hz = (lumped.stiffness_n_per_m / me).sqrt() / (2.0 * PI);
        let f1 = model.modes().expect("modes").frequencies_hz[0];
        // at 2 f_m: the rigid body's mode (≈ 2.3 kHz LOA) sits next to f_m, where the ratio's
        // slope amplifies the O(1/E) gap fifteenfold
        let w = 2.0 * PI * 4550.0;
        let ratio = (k / (k - (m + support.shaft_mass_kg()) * w * w)).abs();
        let t = model.transmissibility(PlaneModel::w(g), 4550.0).expect("off resonance");
        [f1 / rigid - 1.0, lumped_hz / rigid - 1.0, t / ratio - 1.0].map(f64::abs)
    };
    for d in [Direction::Loa, Direction::Oloa] {
        let (soft, stiff) = (error(1e3, d), error(1e6, d));
        for q in 0..3 {
            assert!(stiff[q] < 1e-5, "{d:?} quantity {q}: {} off the rigid body at E × 1e6", stiff[q]);
            assert!(soft[q] > 300.0 * stiff[q], "{d:?} quantity {q}: {} at 1e3, {} at 1e6 (∝ 1/E)", soft[q], stiff[q]);
        }
    }
}

#[test]
fn rigid_off_centre_shaft_is_the_two_dof_rigid_body_on_its_bearings() {
    // w(x) = w₀ + θ x: M = [[m, S], [S, I₀]], K = [[k1 + k2, k2 L], [k2 L, k2 L²]] with
    // m, S = Σ m x, I₀ = Σ (m x² + diametral inertia) of shaft and gear about bearing 1
    let (l, d, xg, mg, ig, k1, k2) = (0.15, 0.025, 0.05, 0.3, 2e-4, 6e7, 9e7);
    let mut material = steel(1e6);
    material.density_kg_m3 = 7850.0;
    let shaft = BeamShaft::new(&[solid(l, d)], material, BeamTheory::TIMOSHENKO, 200.0, &[xg]).expect("shaft");
    let g = shaft.node_at(xg, "gear").expect("node");
    let end = shaft.nodes() - 1;
    let disk = Disk { node: g, mass_kg: mg, diametral_inertia_kg_m2: ig };
    let model = PlaneModel::new(shaft, vec![disk], vec![bearing(0, k1), bearing(end, k2)], vec![]).expect("model");
    let (ms, rho_i) = (7850.0 * PI * d * d / 4.0 * l, 7850.0 * PI * d.powi(4) / 64.0);
    let mass = ms + mg;
    let s = ms * l / 2.0 + mg * xg;
    let i0 = ms * l * l / 3.0 + rho_i * l + mg * xg * xg + ig;
    // 2×2 generalised eigenvalues: det(K − λM) = 0
    let (ka, kb, kc) = (k1 + k2, k2 * l, k2 * l * l);
    let (a, b, c) = (mass * i0 - s * s, -(ka * i0 + kc * mass - 2.0 * kb * s), ka * kc - kb * kb);
    let root = (b * b - 4.0 * a * c).sqrt();
    let exact = [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)].map(|l2| l2.sqrt() / (2.0 * PI));
    let f = model.modes().expect("modes").frequencies_hz;
    for r in 0..2 {
        assert!((f[r] / exact[r] - 1.0).abs() < 1e-5, "rigid mode {}: {} vs {} Hz", r + 1, f[r], exact[r]);
    }
}

#[test]
fn housing_in_series_carries_the_load_to_ground() {
    // one housing mass under both bearings: statics give x_h = F/k_h and a gear deflection
    // 1/k_sb + 1/k_h; the mount carries the whole load; k_h → ∞ recovers the rigid housing
    let (support, m, id) = rig();
    let (rigid, g) =
        PlaneModel::from_support(&support, Direction::Loa, (m, id), BeamTheory::TIMOSHENKO, 16.0 / INCH, [0.0; 2]).expect("model");
    let with_housing = |k_h: f64| {
        let h = HousingMass { mass_kg: 2.0, stiffness_n_per_m: k_h, damping_n_s_per_m: 0.0 };
        let bearings = rigid.bearings.iter().map(|b| Bearing { housing: Some(0), ..*b }).collect();
        PlaneModel::new(rigid.shaft.clone(), rigid.disks.clone(), bearings, vec![h]).expect("model")
    };
    let model = with_housing(1e8);
    let u = model.static_deflection(&model.point_load(PlaneModel::w(g), 1.0)).expect("solve");
    let k_sb = support.lumped(Direction::Loa).stiffness_n_per_m;
    assert!((u[model.housing_dof(0)] * 1e8 - 1.0).abs() < 1e-9);
    assert!((u[PlaneModel::w(g)] / (1.0 / k_sb + 1e-8) - 1.0).abs() < 1e-9);
    let rec = model.force_recovery();
    let uc = u.map(|v| nalgebra::Complex::new(v, 0.0));
    let ground = rec.ground(&uc, 0.0);
    assert!((ground.re + 1.0).abs() < 1e-9 && ground.im == 0.0, "the mount pushes back with −F: {ground}");
    let f_rigid = rigid.modes().expect("modes").excited_by(PlaneModel::w(g), 1e-6);
    let gap = |k_h: f64| {
        let f = with_housing(k_h).modes().expect("modes").excited_by(PlaneModel::w(g), 1e-6);
        (f[0] / f_rigid[0] - 1.0).abs()
    };
    let (soft, stiff) = (gap(1e11), gap(1e13));
    assert!(stiff < 1e-4 && soft > 50.0 * stiff, "k_h → ∞: {soft} at 1e11, {stiff} at 1e13 N/m");
}

#[test]
fn craig_bampton_reproduces_the_full_model_below_its_cutoff() {
    // bearing dampers c = β k, β = 1e-5 s (Friswell et al.'s range, as in ROSS) so that the
    // FRF is finite everywhere; boundary: the gear's w; frequencies of interest f_m, 2f_m, 3f_m
    let (support, m, id) = rig();
    let f_m = 2275.0;
    for d in [Direction::Loa, Direction::Oloa] {
        let k = match d {
            Direction::Loa => support.bearing_loa_n_per_m,
            Direction::Oloa => support.bearing_oloa_n_per_m,
        };
        let c = k.map(|k| 1e-5 * k);
        let (model, g) = PlaneModel::from_support(&support, d, (m, id), BeamTheory::TIMOSHENKO, 16.0 / INCH, c).expect("model");
        let (cb, conv) = CraigBampton::converged(&model, &[PlaneModel::w(g)], &[f_m, 2.0 * f_m, 3.0 * f_m], 0.005).expect("cb");
        println!("{d:?}: {conv:?}, {} reduced coordinates of {}", cb.size(), model.dofs());
        assert!(conv.ground_force_error < 0.005 && conv.receptance_error < 0.005);
        // worth it: the 194-DOF plane shrinks to the gear's w and a handful of modes (the
        // modes antisymmetric about the mid-span gear drop out)
        assert!(cb.size() <= 6, "{d:?}: {} reduced coordinates", cb.size());
        // the modes a gear force excites below 3 f_m, and the FRF on a 50 Hz grid up to 3 f_m
        let full = model.modes().expect("modes");
        let reduced = cb.modes().expect("modes").excited_by(0, 1e-6);
        let excited: Vec<f64> = full.excited_by(PlaneModel::w(g), 1e-6).into_iter().take_while(|&f| f < 3.0 * f_m).collect();
        assert!(excited.len() >= 2, "{d:?}: {excited:?}");
        for (r, f) in excited.iter().enumerate() {
            assert!((reduced[r] / f - 1.0).abs() < 0.005, "{d:?} excited mode {}: {} vs {f} Hz", r + 1, reduced[r]);
        }
        // the modes left out are exactly those the gear cannot excite: keeping every
        // fixed-interface mode below the cut-off gives back all full-model modes below 3 f_m
        let below = CraigBampton::new(&model, &[PlaneModel::w(g)], conv.modes + conv.uncoupled).expect("cb");
        let all = below.modes().expect("modes").frequencies_hz;
        for (r, f) in full.frequencies_hz.iter().take_while(|&&f| f < 3.0 * f_m).enumerate() {
            assert!((all[r] / f - 1.0).abs() < 0.005, "{d:?} mode {}: {} vs {f} Hz", r + 1, all[r]);
        }
        let mut worst = 0.0_f64;
        for i in 1..=(3.0 * f_m / 50.0) as usize {
            let f = 50.0 * i as f64;
            let (tf, tr) = (model.transmissibility(PlaneModel::w(g), f).expect("full"), cb.transmissibility(0, f).expect("reduced"));
            worst = worst.max((tr / tf - 1.0).abs());
        }
        println!("{d:?}: worst FRF error on the grid {worst:e}");
        assert!(worst < 0.005, "{d:?}: bearing-force FRF off by {worst}");
    }
}

#[test]
fn bad_attachments_name_the_field_and_the_range() {
    let shaft = uniform(0.15, 0.025, 10, BeamTheory::TIMOSHENKO, &[]);
    let err = PlaneModel::new(shaft.clone(), vec![], vec![bearing(0, 1e8), bearing(11, 1e8)], vec![]).expect_err("node 11 of 0..11");
    assert_eq!(err.to_string(), "beam shaft: bearing[1].node must be within 0..11, got 11");
    let err = PlaneModel::new(shaft, vec![], vec![bearing(0, -1.0)], vec![]).expect_err("negative stiffness");
    assert_eq!(err.to_string(), "beam shaft: bearing[0].stiffness must be finite and > 0 N/m, got -1");
}

#[test]
fn craig_bampton_holds_for_an_off_centre_gear_on_a_housing() {
    // gear at a third of the span (every mode couples), one damped housing under both bearings
    let (mut support, m, id) = rig();
    support.sections[0].length_m = 1.875 * INCH;
    support.sections[2].length_m = 3.875 * INCH;
    support.mounting = gearopt::dynamics::support::Mounting::Straddle { gear_position_m: 2.0 * INCH };
    let c = support.bearing_loa_n_per_m.map(|k| 1e-5 * k);
    let (rigid, g) = PlaneModel::from_support(&support, Direction::Loa, (m, id), BeamTheory::TIMOSHENKO, 16.0 / INCH, c).expect("model");
    let h = HousingMass { mass_kg: 3.0, stiffness_n_per_m: 3e8, damping_n_s_per_m: 2.0 * 0.02 * (3e8f64 * 3.0).sqrt() };
    let bearings = rigid.bearings.iter().map(|b| Bearing { housing: Some(0), ..*b }).collect();
    let model = PlaneModel::new(rigid.shaft.clone(), rigid.disks.clone(), bearings, vec![h]).expect("model");
    let f_m = 2275.0;
    let (cb, conv) = CraigBampton::converged(&model, &[PlaneModel::w(g)], &[f_m, 2.0 * f_m, 3.0 * f_m], 0.005).expect("cb");
    assert_eq!(conv.uncoupled, 0, "an off-centre gear reaches every mode");
    let mut worst = 0.0_f64;
    for i in 1..=(3.0 * f_m / 50.0) as usize {
        let f = 50.0 * i as f64;
        let (tf, tr) = (model.transmissibility(PlaneModel::w(g), f).expect("full"), cb.transmissibility(0, f).expect("reduced"));
        worst = worst.max((tr / tf - 1.0).abs());
    }
    println!("off-centre on a housing: {conv:?}, {} coordinates, worst grid error {worst:e}", cb.size());
    assert!(worst < 0.005, "bearing-force FRF off by {worst}");
}

#[test]
fn the_dynamic_models_mesh_is_converged() {
    // the mesh of `simulate`'s beam supports (dynamics::beam::dynamic::ELEMENTS_PER_M) against
    // 32 elements per inch: the first two modes a gear force excites and the bearing-force
    // ratio at f_m and 2 f_m (2275 Hz at 4875 rpm) within 2e-4 (1.2e-4 worst); the ratio at 3 f_m, 2.5 %
    // above the second mode (6656 Hz) and so ~40 × as sensitive to it, within the
    // reduction's 0.5 %. Half the density (4 per inch, an 8 × cheaper eigensolution) would
    // miss that (1.1 %): 8 per inch is the coarsest mesh that holds it.
    let used = gearopt::dynamics::beam::dynamic::ELEMENTS_PER_M * INCH;
    let (support, m, id) = rig();
    let figures = |d: Direction, per_inch: f64| {
        let (model, gear) =
            PlaneModel::from_support(&support, d, (m, id), BeamTheory::TIMOSHENKO, per_inch / INCH, [0.0; 2]).expect("model");
        let excited = model.modes().expect("modes").excited_by(PlaneModel::w(gear), 1e-6);
        let t = |f: f64| model.transmissibility(PlaneModel::w(gear), f).expect("off resonance");
        [excited[0], excited[1], t(2275.0), t(4550.0), t(6825.0)]
    };
    for d in [Direction::Loa, Direction::Oloa] {
        let fine = figures(d, 32.0);
        let errors = |per_inch: f64| -> Vec<f64> { figures(d, per_inch).iter().zip(&fine).map(|(a, b)| (a / b - 1.0).abs()).collect() };
        let (ours, half) = (errors(used), errors(used / 2.0));
        let (ours_e, half_e): (Vec<String>, Vec<String>) =
            (ours.iter().map(|e| format!("{e:.1e}")).collect(), half.iter().map(|e| format!("{e:.1e}")).collect());
        println!("{d:?}: relative change from 32/in at {used}/in {ours_e:?}, at {}/in {half_e:?}", used / 2.0);
        assert!(ours[..4].iter().all(|&e| e < 2e-4) && ours[4] < 0.005, "{d:?}: {ours:?}");
        assert!(d == Direction::Oloa || half[4] > 0.005, "{d:?}: a coarser mesh would do: {half:?}");
    }
}

#[test]
fn the_reduced_model_gives_the_full_models_excited_modes() {
    // the beam build takes ω₁ (the bearing dampers' scale) and the reported support modes
    // from the reduction to the gear's w with 20 fixed-interface modes (a Rayleigh–Ritz
    // model, an upper bound), not from a second eigensolution of the full plane: 1.1e-6
    // above the full model's first mode on the rig, 1e-5 asserted
    let (support, m, id) = rig();
    for d in [Direction::Loa, Direction::Oloa] {
        let (model, g) = PlaneModel::from_support(&support, d, (m, id), BeamTheory::TIMOSHENKO, 8.0 / INCH, [0.0; 2]).expect("model");
        let full = model.modes().expect("modes").excited_by(PlaneModel::w(g), 1e-6);
        let cb = CraigBampton::new(&model, &[PlaneModel::w(g)], 20).expect("cb");
        let reduced = cb.modes().expect("modes").excited_by(0, 1e-6);
        for r in 0..2 {
            let e = reduced[r] / full[r] - 1.0;
            println!("{d:?} mode {}: {} vs {} Hz ({e:.1e})", r + 1, reduced[r], full[r]);
            assert!((0.0..1e-5).contains(&e), "{d:?} mode {}: {} vs {} Hz", r + 1, reduced[r], full[r]);
        }
    }
}
