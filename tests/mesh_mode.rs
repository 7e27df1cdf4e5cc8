//! The mesh mode is identified by its strain energy in the mesh spring, not by its index
//! (issue 24, item 5): on the rig's soft shaft-bearing supports the lowest LOA mode is a
//! support mode and the mesh mode lies above it; on the stiff supports of the plain NASA
//! config the lowest LOA mode is the mesh mode.

use gearopt::dynamics::modal::{mean_mesh_stiffness, mesh_mode, natural_modes, Mode};
use gearopt::geometry::relief::ReliefDesign;
use gearopt::model::PairModel;
use gearopt::units::us::NM_PER_LBIN;
use std::path::Path;

fn modes(config: &str) -> Vec<Mode> {
    let model = PairModel::load(Path::new(config), None).expect("shipped config");
    let pair = model.pair();
    let k = mean_mesh_stiffness(&model.mesh_profile(&ReliefDesign::none(), 400.0 * NM_PER_LBIN), pair.base_pitch_m);
    natural_modes(pair, &model.config.rig, k)
}

#[test]
fn on_the_rig_the_mesh_mode_is_not_the_lowest_loa_mode() {
    let m = modes("configs/nasa-28t-rig.toml");
    let mesh = mesh_mode(&m).expect("a mesh mode");
    let loa1 = m.iter().find(|x| x.name == "LOA-1").expect("LOA-1");
    println!(
        "rig: mesh mode {} at {:.0} Hz (mesh energy {:.3}); LOA-1 {:.0} Hz ({:.3})",
        mesh.name, mesh.frequency_hz, mesh.mesh_energy_fraction, loa1.frequency_hz, loa1.mesh_energy_fraction
    );
    assert!(mesh.name != "LOA-1", "{m:?}");
    assert!(mesh.mesh_energy_fraction > 0.5 && loa1.mesh_energy_fraction < 0.5, "{m:?}");
    assert!(mesh.frequency_hz > 2.0 * loa1.frequency_hz, "{m:?}");
}

#[test]
fn on_stiff_supports_the_mesh_mode_is_dominated_by_the_mesh_spring() {
    let m = modes("configs/nasa-28t.toml");
    let mesh = mesh_mode(&m).expect("a mesh mode");
    println!("nasa-28t: mesh mode {} at {:.0} Hz (mesh energy {:.3})", mesh.name, mesh.frequency_hz, mesh.mesh_energy_fraction);
    assert!(mesh.mesh_energy_fraction > 0.5, "{m:?}");
}

// ---- the modes of the model actually integrated with beam-element shafts (docs/shafts.md) ----

use gearopt::config::Config;
use gearopt::dynamics::beam::{modes::torsional_mass_kg, BeamTheory, PlaneModel};
use gearopt::dynamics::modal::modal_analysis;
use gearopt::dynamics::support::Direction;
use nalgebra::{DMatrix, SymmetricEigen};

const RIG: &str = "configs/nasa-28t-rig.toml";

/// The rig config with `support_layout` set to `layout` and the shafts' Young's modulus × `scale`.
fn rig(layout: &str, scale: f64) -> Config {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(RIG);
    let t = std::fs::read_to_string(&path).expect("rig config");
    let t = t
        .replace("support_layout = \"beam\"", &format!("support_layout = \"{layout}\""))
        .replace("youngs_modulus = \"30e6 psi\"            # steel", &format!("youngs_modulus = \"{}e6 psi\" # steel", 30.0 * scale));
    Config::from_str(&t, &path).expect("valid rig config")
}

fn near(modes: &[Mode], prefix: &str, f_hz: f64, rel: f64) -> bool {
    modes.iter().any(|m| m.name.starts_with(prefix) && (m.frequency_hz / f_hz - 1.0).abs() < rel)
}

#[test]
fn the_beam_rig_reports_the_craig_bampton_modes_of_its_shafts() {
    let c = rig("beam", 1.0);
    let b = c.rig.beam.as_ref().expect("beam layout");
    let a = modal_analysis(&c.pair, &c.rig, 0.0);
    assert!(a.dofs.iter().any(|d| d == "eta_xp1") && a.dofs.iter().any(|d| d == "eta_yg3"), "{:?}", a.dofs);
    let modes: Vec<Mode> = natural_modes(&c.pair, &c.rig, 0.0);
    // no mesh spring: u is free (0 Hz) and the LOA and OLOA modes are the shafts' own, each
    // support mode twice (pinion and gear shafts are identical on the rig)
    println!("{:?}", modes.iter().map(|m| format!("{} {:.1}", m.name, m.frequency_hz)).collect::<Vec<_>>());
    assert!(modes.iter().any(|m| m.name == "LOA-1" && m.frequency_hz < 1.0), "{modes:?}");
    // issue 24's table (Timoshenko, 16/32 elements per inch): first support modes 1331 / 1165 Hz,
    // second excited modes 6636 / 5563 Hz, LOA / OLOA; within 3 %
    for (prefix, f) in [("LOA", 1331.0), ("LOA", 6636.0), ("OLOA-pinion", 1165.0), ("OLOA-gear", 5563.0)] {
        assert!(near(&modes, prefix, f, 0.03), "{prefix} {f} Hz: {modes:?}");
    }
    // and the reduced model's modes are those of the full (unreduced) beam model, k = 0
    reduced_modes_are_the_full_models(&c, 0.0);
    // every reported mode lies below the reduction's cut-off, 3 × 3 f_m
    let cutoff = 3.0 * b.check_frequencies_hz[2];
    assert!(modes.iter().all(|m| m.frequency_hz <= cutoff));
}

#[test]
fn with_rigid_shafts_the_beam_modes_are_the_lumped_ones() {
    // E × 1e4: the shaft is a rigid body (gear + shaft mass) on its bearings in parallel, the
    // lumped layout's spring k_sb → k₁ + k₂ and mass m + m_se → m + m_s; the beam layout adds
    // the shafts' polar inertia to the gears' (docs/shafts.md, "Torsion"), so the lumped modes
    // are taken with the same inertia
    let (beam, mut lumped) = (rig("beam", 1e4), rig("lumped", 1e4));
    let added = beam.rig.beam.as_ref().expect("beam").added_polar_inertia_kg_m2;
    lumped.pair.pinion.inertia_kg_m2 += added[0];
    lumped.pair.gear.inertia_kg_m2 += added[1];
    let k = 4.0e8;
    let (b, l) = (natural_modes(&beam.pair, &beam.rig, k), natural_modes(&lumped.pair, &lumped.rig, k));
    println!("beam {b:?}\nlumped {l:?}");
    for y in &l {
        let x = b.iter().find(|x| x.name == y.name).expect("the beam layout has every lumped mode");
        assert!((x.frequency_hz / y.frequency_hz - 1.0).abs() < 1e-3, "{x:?} {y:?}");
        assert!((x.mesh_energy_fraction - y.mesh_energy_fraction).abs() < 1e-3, "{x:?} {y:?}");
    }
    // what the beam has beyond them: the rigid shaft's rocking on its bearings (3196 Hz OLOA),
    // antisymmetric about the mid-span gear, so the gear does not move in it (kept by the
    // reduction only through round-off couplings of the 1e4-stiff shaft)
    let shapes = modal_analysis(&beam.pair, &beam.rig, k);
    for m in shapes.modes.iter().filter(|m| !l.iter().any(|y| y.name == m.name)) {
        let gear_dofs = ["x_p", "x_g", "y_p", "y_g"].map(|d| shapes.dofs.iter().position(|x| x == d).expect("dof"));
        let at_gear = gear_dofs.iter().map(|&i| m.shape[i].abs()).fold(0.0, f64::max);
        assert!(at_gear < 1e-6 && m.mesh_energy_fraction < 1e-9, "{} at {} Hz moves the gear by {at_gear}", m.name, m.frequency_Hz);
    }
    assert_eq!(mesh_mode(&b).map(|m| &m.name), mesh_mode(&l).map(|m| &m.name));
}

/// The full (unreduced) beam plane of gear `g` (0 pinion, 1 gear) in direction `d`: the
/// dynamic model's mesh (8 elements per inch, `docs/shafts.md` §2), Timoshenko, the gear a
/// disk of the config's mass and blank inertia m((r² + r_i²)/4 + b²/12), rigid housing.
fn full_plane(c: &Config, g: usize, d: Direction) -> (PlaneModel, usize) {
    let (support, gear) = if g == 0 { (&c.rig.pinion_support, &c.pair.pinion) } else { (&c.rig.gear_support, &c.pair.gear) };
    let (r, ri, b) = (gear.pitch_radius_m, gear.bore_radius_m, c.pair.face_width_m);
    let disk = (gear.mass_kg, gear.mass_kg * ((r * r + ri * ri) / 4.0 + b * b / 12.0));
    let support = support.as_ref().expect("shaft support");
    let (m, node) = PlaneModel::from_support(support, d, disk, BeamTheory::TIMOSHENKO, 8.0 / 0.0254, [0.0; 2]).expect("beam plane");
    (m, PlaneModel::w(node))
}

/// Natural frequencies (Hz) of K φ = ω² M φ (Cholesky of M) whose mode moves one of the
/// `dofs` (|φ_i|² ≥ 1e-9 of the largest over all modes: a symmetric shaft's antisymmetric
/// modes leave a mid-span gear still and no force at the gear can excite them).
fn coupled_frequencies(k: &DMatrix<f64>, m: &DMatrix<f64>, dofs: &[usize]) -> Vec<f64> {
    let n = m.nrows();
    let l = m.clone().cholesky().expect("M positive definite").l();
    let linv = l.solve_lower_triangular(&DMatrix::identity(n, n)).expect("factor");
    let a = &linv * k * linv.transpose();
    let eig = SymmetricEigen::new(0.5 * (&a + a.transpose()));
    let shapes = linv.transpose() * &eig.eigenvectors;
    let weight: Vec<f64> = (0..n).map(|c| dofs.iter().map(|&i| shapes[(i, c)].powi(2)).sum()).collect();
    let max = weight.iter().copied().fold(0.0, f64::max);
    let mut f: Vec<f64> =
        (0..n).filter(|&c| weight[c] >= 1e-9 * max).map(|c| eig.eigenvalues[c].max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect();
    f.sort_by(f64::total_cmp);
    f
}

/// The full model's LOA system: u (torsional mass m_e with the shafts' polar inertia), both
/// full LOA planes, and the mesh spring `k` on δ = u + w_p − w_g; and each full OLOA plane
/// alone. Its modes that move the gears (or u), by block: LOA, OLOA pinion, OLOA gear.
fn full_model_modes(c: &Config, k: f64) -> [Vec<f64>; 3] {
    let b = c.rig.beam.as_ref().expect("beam layout");
    let ((pl, wp), (gl, wg)) = (full_plane(c, 0, Direction::Loa), full_plane(c, 1, Direction::Loa));
    let (np, ng) = (pl.dofs(), gl.dofs());
    let dim = 1 + np + ng;
    let (mut m, mut kk) = (DMatrix::zeros(dim, dim), DMatrix::zeros(dim, dim));
    m[(0, 0)] = torsional_mass_kg(&c.pair, b);
    m.view_mut((1, 1), (np, np)).copy_from(&pl.mass);
    kk.view_mut((1, 1), (np, np)).copy_from(&pl.stiffness);
    m.view_mut((1 + np, 1 + np), (ng, ng)).copy_from(&gl.mass);
    kk.view_mut((1 + np, 1 + np), (ng, ng)).copy_from(&gl.stiffness);
    let v = [(0, 1.0), (1 + wp, 1.0), (1 + np + wg, -1.0)];
    for &(i, a) in &v {
        for &(j, e) in &v {
            kk[(i, j)] += k * a * e;
        }
    }
    let loa = coupled_frequencies(&kk, &m, &[0, 1 + wp, 1 + np + wg]);
    let oloa = |g: usize| {
        let (plane, w) = full_plane(c, g, Direction::Oloa);
        coupled_frequencies(&plane.stiffness, &plane.mass, &[w])
    };
    [loa, oloa(0), oloa(1)]
}

/// Every mode `natural_modes` reports below 3 f_m (the highest mesh order the reduction is
/// checked at) is a mode of the full beam model within 0.1 %, and every full-model mode that
/// moves a gear below 0.9 × 3 f_m is reported (the margin keeps a mode near the limit from
/// falling on either side).
fn reduced_modes_are_the_full_models(c: &Config, k: f64) {
    let b = c.rig.beam.as_ref().expect("beam layout");
    let f_lim = b.check_frequencies_hz[2];
    let reduced = natural_modes(&c.pair, &c.rig, k);
    let full = full_model_modes(c, k);
    let below = |v: &Vec<f64>| v.iter().copied().filter(|&f| f < f_lim).collect::<Vec<_>>();
    println!("k = {k:e} N/m: full model below {f_lim:.0} Hz {:?}", full.each_ref().map(below));
    let rel = |a: f64, e: f64| (a / e - 1.0).abs();
    for (prefix, full) in [("LOA", &full[0]), ("OLOA-pinion", &full[1]), ("OLOA-gear", &full[2])] {
        let mine: Vec<f64> = reduced
            .iter()
            .filter(|m| m.name.starts_with(&format!("{prefix}-")) || m.name == prefix)
            .map(|m| m.frequency_hz)
            .filter(|&f| f > 1.0 && f < f_lim)
            .collect();
        println!("  {prefix}: reduced {mine:?}");
        assert!(!mine.is_empty(), "{prefix}: no mode below {f_lim} Hz");
        for &f in &mine {
            let e = full.iter().map(|&x| rel(f, x)).fold(f64::INFINITY, f64::min);
            assert!(e < 1e-3, "{prefix} {f} Hz is {e:e} off the nearest full-model mode: {full:?}");
        }
        for &x in full.iter().filter(|&&x| x > 1.0 && x < 0.9 * f_lim) {
            assert!(mine.iter().any(|&f| rel(f, x) < 1e-3), "{prefix}: the full model's {x} Hz is not reported: {mine:?}");
        }
    }
}

#[test]
fn with_the_mesh_spring_the_beam_modes_are_the_full_beam_models() {
    // the reduced LOA system coupled by the mean mesh stiffness (the one `gearopt modes`
    // reports) against the full beam planes coupled by the same spring: the mesh mode and the
    // support modes it mixes with
    let c = rig("beam", 1.0);
    let model = PairModel::new(c, None).expect("model");
    let k = mean_mesh_stiffness(&model.mesh_profile(&ReliefDesign::none(), 400.0 * NM_PER_LBIN), model.pair().base_pitch_m);
    reduced_modes_are_the_full_models(&model.config, k);
    let m = natural_modes(model.pair(), &model.config.rig, k);
    let mesh = mesh_mode(&m).expect("a mesh mode");
    let full = &full_model_modes(&model.config, k)[0];
    assert!(full.iter().any(|&x| (mesh.frequency_hz / x - 1.0).abs() < 1e-3), "mesh mode {mesh:?} vs {full:?}");
}
