//! Natural modes of the beam-supported mean-stiffness system, the model the dynamics
//! integrates with `rig.support_layout = "beam"` (`docs/shafts.md` §3), for `gearopt modes`
//! and [`crate::dynamics::modal::natural_modes`].
//!
//! LOA: q = (u, q_p, q_g) with q_p = [x_p, (x_hp,) η_p1 … η_pm] the pinion's reduced LOA plane
//! (Craig–Bampton, [`super::ReducedPlane`]) and likewise q_g, u = r_bp θ_p − r_bg θ_g with the
//! torsional mass m_e of the gears plus the shafts' polar inertia ([`torsional_mass_kg`]):
//!
//! M = diag(m_e, M_p, M_g), K = k̄ v vᵀ + diag(0, K_p, K_g), v = e_u + e_xp − e_xg
//! (δ = u + x_p − x_g), K φ = ω² M φ (the undamped system at the period-mean mesh stiffness
//! k̄, μ = 0, as the lumped analysis of `modal`). OLOA: each gear's reduced plane alone,
//! K_r φ = ω² M_r φ (no feedback into the mesh). Mesh strain-energy fraction
//! k̄ δ²/(φᵀ K φ); the dominant DOF holds the largest share φ_i (M φ)_i of the kinetic energy.
//!
//! Modes above the reduction's cut-off 3 × its highest check frequency (9 f_m at
//! `operating.speed`) are not reported: there the reduced model's modes stand for the static
//! part of the truncated fixed-interface modes and are not the shaft's (the same cut-off sets
//! the dynamics' output resolution, [`super::dynamic::natural_frequencies_hz`]).

use nalgebra::DMatrix;

use super::model::generalized_modes;
use super::{BeamSupports, ReducedPlane};
use crate::dynamics::modal::{ModalAnalysis, ModeShape};
use crate::geometry::GearPair;

/// Torsional mass m_e = J_p J_g/(J_p r_bg² + J_g r_bp²) (kg) with the shafts' polar inertia
/// added to the gears' (`docs/shafts.md`, "Torsion").
pub fn torsional_mass_kg(pair: &GearPair, b: &BeamSupports) -> f64 {
    let jp = pair.pinion.inertia_kg_m2 + b.added_polar_inertia_kg_m2[0];
    let jg = pair.gear.inertia_kg_m2 + b.added_polar_inertia_kg_m2[1];
    jp * jg / (jp * pair.gear.base_radius_m.powi(2) + jg * pair.pinion.base_radius_m.powi(2))
}

/// Coordinate names of gear `g`'s (0 pinion, 1 gear) plane: LOA (`x`) or OLOA (`y`).
fn plane_names(b: &BeamSupports, plane: &ReducedPlane, g: usize, axis: char) -> Vec<String> {
    let who = ["p", "g"][g];
    // the plane keeps its own number of modes (fewer than b.modes when no count meets the
    // tolerance with fewer coupled modes), so the housing coordinate is there when the size
    // leaves room for it
    let kept = plane.fixed_interface_hz.len();
    let mut names = vec![format!("{axis}_{who}")];
    if plane.size == kept + 2 {
        names.push(format!("{axis}_h{who}"));
    }
    names.extend((1..=kept).map(|j| format!("eta_{axis}{who}{j}")));
    debug_assert_eq!(names.len(), plane.size, "one name per reduced coordinate ({kept} modes kept of {})", b.modes);
    names
}

fn matrices(plane: &ReducedPlane) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = plane.size;
    (DMatrix::from_fn(n, n, |r, c| plane.mass[r][c]), DMatrix::from_fn(n, n, |r, c| plane.stiffness[r][c]))
}

/// One uncoupled block: global DOF indices, M, K, and the mesh spring's δ = vᵀ q (LOA only).
struct Block {
    dofs: Vec<usize>,
    m: DMatrix<f64>,
    k: DMatrix<f64>,
    v: Option<Vec<f64>>,
}

/// The LOA block of both gears with the mesh spring `k_mean` and the two OLOA blocks, and
/// the global DOF names (`u`, the pinion's LOA plane, the gear's, then the OLOA planes).
fn blocks(pair: &GearPair, b: &BeamSupports, k_mean: f64) -> (Vec<String>, Vec<Block>) {
    let [pl, py, gl, gy] = &b.planes;
    let mut names = vec!["u".to_string()];
    names.extend(plane_names(b, pl, 0, 'x'));
    names.extend(plane_names(b, gl, 1, 'x'));
    let dim = names.len();
    let (mut m, mut k) = (DMatrix::zeros(dim, dim), DMatrix::zeros(dim, dim));
    m[(0, 0)] = torsional_mass_kg(pair, b);
    for (o, plane) in [(1, pl), (1 + pl.size, gl)] {
        let (mp, kp) = matrices(plane);
        m.view_mut((o, o), (plane.size, plane.size)).copy_from(&mp);
        k.view_mut((o, o), (plane.size, plane.size)).copy_from(&kp);
    }
    let mut v = vec![0.0; dim];
    (v[0], v[1], v[1 + pl.size]) = (1.0, 1.0, -1.0);
    for i in 0..dim {
        for j in 0..dim {
            k[(i, j)] += k_mean * v[i] * v[j];
        }
    }
    let mut out = vec![Block { dofs: (0..dim).collect(), m, k, v: Some(v) }];
    for (g, plane) in [py, gy].into_iter().enumerate() {
        let first = names.len();
        names.extend(plane_names(b, plane, g, 'y'));
        let (m, k) = matrices(plane);
        out.push(Block { dofs: (first..first + plane.size).collect(), m, k, v: None });
    }
    (names, out)
}

/// Name of mode `c` (0-based, ascending) of block `bi` (0 LOA, 1 pinion OLOA, 2 gear OLOA),
/// as the lumped analysis names them.
fn mode_name(bi: usize, c: usize) -> String {
    match (bi, c) {
        (0, _) => format!("LOA-{}", c + 1),
        (_, 0) => format!("OLOA-{}", ["pinion", "gear"][bi - 1]),
        _ => format!("OLOA-{}-{}", ["pinion", "gear"][bi - 1], c + 1),
    }
}

/// The mode of column `c` of `shapes` in block `blk`, as a [`ModeShape`] over `names`.
fn shape(blk: &Block, names: &[String], shapes: &DMatrix<f64>, c: usize, name: String, f_hz: f64, k_mean: f64) -> ModeShape {
    let col = shapes.column(c).into_owned();
    let strain = (col.transpose() * &blk.k * &col)[(0, 0)];
    let frac = match &blk.v {
        Some(v) => {
            let delta: f64 = v.iter().zip(col.iter()).map(|(a, b)| a * b).sum();
            // a mode without strain energy (k = 0, a rigid-body mode) has none in the mesh either
            if strain > 0.0 {
                (k_mean * delta * delta / strain).clamp(0.0, 1.0)
            } else {
                0.0
            }
        }
        None => 0.0,
    };
    let mc = &blk.m * &col;
    let n = col.len();
    let dom = (0..n).max_by(|&i, &j| (col[i] * mc[i]).total_cmp(&(col[j] * mc[j]))).unwrap_or(0);
    let big = (0..n).max_by(|&i, &j| col[i].abs().total_cmp(&col[j].abs())).unwrap_or(0);
    let scale = if col[big] != 0.0 { 1.0 / col[big] } else { 1.0 };
    let mut out = vec![0.0; names.len()];
    for (r, &g) in blk.dofs.iter().enumerate() {
        out[g] = col[r] * scale;
    }
    ModeShape { name, frequency_Hz: f_hz, mesh_energy_fraction: frac, dominant_dof: names[blk.dofs[dom]].clone(), shape: out }
}

/// Natural modes and shapes of the beam-supported mean-stiffness system with mesh stiffness
/// `k_mean` (N/m), up to the reduction's cut-off (module doc). A block whose eigenproblem
/// fails (a non-positive-definite mass) gives no modes.
pub fn modal_analysis(pair: &GearPair, b: &BeamSupports, k_mean: f64) -> ModalAnalysis {
    let (names, blocks) = blocks(pair, b, k_mean);
    let cutoff = cutoff_hz(b);
    let mut modes = vec![];
    for (bi, blk) in blocks.iter().enumerate() {
        let Ok(sol) = generalized_modes(&blk.k, &blk.m) else { continue };
        for (c, &f) in sol.frequencies_hz.iter().enumerate().filter(|(_, &f)| f <= cutoff) {
            modes.push(shape(blk, &names, &sol.shapes, c, mode_name(bi, c), f, k_mean));
        }
    }
    ModalAnalysis { dofs: names, mean_mesh_stiffness_N_per_m: k_mean, modes }
}

/// The reduction's cut-off: 3 × its highest check frequency (Hz).
pub(crate) fn cutoff_hz(b: &BeamSupports) -> f64 {
    3.0 * b.check_frequencies_hz.iter().copied().fold(0.0, f64::max)
}
