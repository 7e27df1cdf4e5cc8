//! The beam-element supports in the dynamic model (issue 24 item 2, `docs/shafts.md`): each
//! gear's shaft, per bending plane (LOA, OLOA), meshed with Timoshenko elements, the gear a
//! disk at its node, the bearings springs and dampers at theirs (an optional housing mass
//! under both), reduced by Craig–Bampton to the gear's deflection q₀ = x (or y) plus `m`
//! fixed-interface modes, M_r q̈ + C_r q̇ + K_r q = e₀ f.
//!
//! - Mesh: [`ELEMENTS_PER_M`], 8 elements per inch.
//! - Bearing dampers: c_i = 2 ζ_b k_i/ω₁, ω₁ the first mode of the plane that a force at the
//!   gear excites (stiffness-proportional, the bearing-damper analogue of the lumped
//!   c = 2 ζ_b √(k_sb m); in the rigid-shaft limit Σc_i = 2 ζ_b √((k₁ + k₂)(m + m_s)), the
//!   lumped value). Housing mount: c_h = 2 ζ_h √(k_h m_h), as the lumped housing.
//! - Convergence criterion: the smallest `m` (the lowest fixed-interface modes a force at the
//!   gear can reach, [`CraigBampton::coupled_modes`]) for which, in every plane, both the force
//!   into ground and the gear's driving-point receptance at f_m, 2 f_m and 3 f_m (the mesh
//!   orders at the config's operating speed) are within [`TOLERANCE`] of the full model's; all
//!   planes then use that `m` (more modes never hurt), at most [`MAX_MODES`].
//! - Bearing force: the spring and damper reactions into ground, F = −(s·q + d·q̇) summed over
//!   the bearings (rigid housing) or the housing mount.
//! - Torsion: the shaft's polar inertia outside the gear's face is added to the gear's
//!   (the shaft inside the face is the gear's core, part of its solid-disk inertia).

use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use super::{BeamError, BeamTheory, Bearing, CraigBampton, HousingMass, PlaneModel};
use crate::dynamics::support::{Direction, Housing, ShaftSupport};

/// Most fixed-interface modes per plane the dynamic model carries (state sizes are compiled
/// for 1…3).
pub const MAX_MODES: usize = 3;
/// Largest reduced size: the gear's deflection, a housing and [`MAX_MODES`] modes.
pub const MAX_SIZE: usize = MAX_MODES + 2;
/// Relative tolerance of the reduction (issue 24: 0.5 %).
pub const TOLERANCE: f64 = 0.005;
/// Elements per metre: 8 per inch (the Timoshenko figures move by < 1e-3 from 8 to
/// 32 per inch, `tests/beam_dynamics.rs`; the dense eigensolutions cost ∝ elements³).
pub const ELEMENTS_PER_M: f64 = 8.0 / 0.0254;

/// A small dense matrix of the reduced model (row-major, only the leading `n` × `n` used).
pub type Small = [[f64; MAX_SIZE]; MAX_SIZE];

/// One reduced plane of one gear: coordinates q = [gear deflection, (housing deflection,)
/// η₁ … η_m].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReducedPlane {
    /// Reduced size n = 1 + m (2 + m with a housing).
    pub size: usize,
    /// M_r (kg).
    pub mass: Small,
    /// K_r (N/m).
    pub stiffness: Small,
    /// C_r of the bearing dampers per unit ζ_b (c_i = 2 k_i/ω₁), N s/m.
    pub bearing_damping_per_zeta: Small,
    /// C_r of the housing mount damper (N s/m); zero without housing.
    pub housing_damping: Small,
    /// Force into ground F = −(s·q + ζ_b d_b·q̇ + d_h·q̇): s.
    pub ground_stiffness: [f64; MAX_SIZE],
    /// d_b (per unit ζ_b).
    pub ground_damping_per_zeta: [f64; MAX_SIZE],
    /// d_h.
    pub ground_damping_housing: [f64; MAX_SIZE],
    /// First mode a force at the gear excites (Hz, undamped; from the 20-mode Craig–Bampton
    /// reduction of the plane, an upper bound of the full model's within about 1e-6).
    pub first_mode_hz: f64,
    /// The first two such modes (Hz; the same reduction, within about 1e-5 of the full model).
    pub excited_modes_hz: Vec<f64>,
    /// Fixed-interface frequencies of the kept modes (Hz).
    pub fixed_interface_hz: Vec<f64>,
    /// Largest relative error of the ground force and of the receptance at the mesh orders.
    pub reduction_error: f64,
    /// The same error with 1, 2, … modes.
    pub errors_by_modes: Vec<f64>,
}

/// The beam supports of both gears (layout `beam`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BeamSupports {
    /// Fixed-interface modes per plane, m.
    pub modes: usize,
    /// Planes: pinion LOA, pinion OLOA, gear LOA, gear OLOA.
    pub planes: [ReducedPlane; 4],
    /// Shaft polar inertia added to the pinion's and the gear's (kg m²).
    pub added_polar_inertia_kg_m2: [f64; 2],
    /// Lumped-equivalent bearing stiffnesses of the rig when built (pinion LOA, OLOA, gear
    /// LOA, OLOA; N/m): a rig whose lumped springs were changed afterwards no longer matches.
    pub built_for_k_n_per_m: [f64; 4],
    /// The frequencies of interest of the convergence check (Hz).
    pub check_frequencies_hz: [f64; 3],
}

/// One gear's data for the beam build.
pub struct GearOnShaft<'a> {
    /// Its shaft support.
    pub support: &'a ShaftSupport,
    /// Its housing, if modelled.
    pub housing: Option<&'a Housing>,
    /// Gear (disk) mass (kg).
    pub mass_kg: f64,
    /// Diametral inertia of the disk (kg m²).
    pub diametral_inertia_kg_m2: f64,
    /// Face width (m).
    pub face_width_m: f64,
}

fn dir(plane: usize) -> Direction {
    if plane.is_multiple_of(2) {
        Direction::Loa
    } else {
        Direction::Oloa
    }
}

/// The plane's undamped-bearing model (the housing with its mount damper ζ_h), its gear DOF,
/// and the Craig–Bampton reduction of it to the gear (and housing) with the lowest
/// `4 MAX_MODES + 8` fixed-interface modes: one dense eigensolution (the interior's). The
/// reduction's T depends on K and M only, so the dampers set later reuse it.
fn undamped(g: &GearOnShaft, d: Direction) -> Result<(PlaneModel, usize, CraigBampton), BeamError> {
    let gear = (g.mass_kg, g.diametral_inertia_kg_m2);
    let (bare, node) = PlaneModel::from_support(g.support, d, gear, BeamTheory::TIMOSHENKO, ELEMENTS_PER_M, [0.0; 2])?;
    let w = PlaneModel::w(node);
    let model = match g.housing {
        Some(h) => housed(&bare, h, d, h.damping_ratio)?,
        None => bare,
    };
    // a housing stays a boundary coordinate: its mount force k_h x_h through a stiff mount
    // converges slowly over truncated modes (the mode-displacement problem), so x_h is kept
    let boundary: Vec<usize> = if g.housing.is_some() { vec![w, model.housing_dof(0)] } else { vec![w] };
    let cb = CraigBampton::new(&model, &boundary, (4 * MAX_MODES + 8).min(model.dofs() - boundary.len()))?;
    Ok((model, w, cb))
}

/// The modes (Hz) a force at the gear excites, from the reduced model `cb` (boundary 0 the
/// gear): a Rayleigh–Ritz model on the static constraint modes and the lowest
/// `4 MAX_MODES + 8` fixed-interface modes, an upper bound of the full model's modes
/// (`tests/beam_shaft.rs`: 1.1e-6 above the full eigensolution's first mode on the rig,
/// 7e-6 above its second).
fn excited_modes(cb: &CraigBampton) -> Result<Vec<f64>, BeamError> {
    Ok(cb.modes()?.excited_by(0, 1e-6))
}

/// The plane's model with bearing dampers c_i = `zeta` × 2k_i/ω₁ (and the housing mount's
/// damper `zeta_h` × 2√(k_h m_h)).
fn damped(g: &GearOnShaft, d: Direction, model: &PlaneModel, w1: f64, zeta: f64, zeta_h: f64) -> Result<PlaneModel, BeamError> {
    let bearings: Vec<Bearing> =
        model.bearings.iter().map(|b| Bearing { damping_n_s_per_m: zeta * 2.0 * b.stiffness_n_per_m / w1, housing: None, ..*b }).collect();
    let bare = PlaneModel::new(model.shaft.clone(), model.disks.clone(), bearings, vec![])?;
    match g.housing {
        Some(h) => housed(&bare, h, d, zeta_h),
        None => Ok(bare),
    }
}

/// `model` with its bearings on one housing mass (mount k_h, c_h = 2ζ_h √(k_h m_h)); the
/// bearing dampers as they are.
fn housed(model: &PlaneModel, h: &Housing, d: Direction, zeta_h: f64) -> Result<PlaneModel, BeamError> {
    let k = h.stiffness(d);
    let mass = HousingMass { mass_kg: h.mass_kg, stiffness_n_per_m: k, damping_n_s_per_m: 2.0 * zeta_h * (k * h.mass_kg).sqrt() };
    let bearings = model.bearings.iter().map(|b| Bearing { housing: Some(0), ..*b }).collect();
    PlaneModel::new(model.shaft.clone(), model.disks.clone(), bearings, vec![mass])
}

/// (ground force, gear receptance) of a unit force at the gear at one frequency.
type Reference = (Complex<f64>, Complex<f64>);

/// The full model's (ground force, gear receptance) at `freqs` for a unit force at `w`.
fn references(model: &PlaneModel, w: usize, freqs: &[f64]) -> Result<Vec<Reference>, BeamError> {
    let rec = model.force_recovery();
    freqs
        .iter()
        .map(|&f| {
            let u = model.harmonic(&model.point_load(w, 1.0), f)?;
            Ok((rec.ground(&u, 2.0 * std::f64::consts::PI * f), u[w]))
        })
        .collect()
}

/// Largest relative error of `cb`'s ground force and receptance against `reference`.
fn reduction_error(cb: &CraigBampton, freqs: &[f64], reference: &[Reference]) -> Result<f64, BeamError> {
    let mut e = 0.0_f64;
    for (&f, &(g, x)) in freqs.iter().zip(reference) {
        let q = cb.harmonic_unit(0, f)?;
        let omega = 2.0 * std::f64::consts::PI * f;
        e = e.max((cb.forces.ground(&q, omega) - g).norm() / g.norm()).max((q[0] - x).norm() / x.norm());
    }
    Ok(e)
}

fn small(a: &DMatrix<f64>) -> Small {
    let mut o = [[0.0; MAX_SIZE]; MAX_SIZE];
    for (r, row) in o.iter_mut().enumerate().take(a.nrows()) {
        for (c, v) in row.iter_mut().enumerate().take(a.ncols()) {
            *v = a[(r, c)];
        }
    }
    o
}

/// Σ over the ground rows of a recovery matrix (times T).
fn ground_row(m: &DMatrix<f64>, to_ground: &[bool]) -> [f64; MAX_SIZE] {
    let mut o = [0.0; MAX_SIZE];
    for (r, _) in to_ground.iter().enumerate().filter(|(_, g)| **g) {
        for (c, v) in o.iter_mut().enumerate().take(m.ncols()) {
            *v += m[(r, c)];
        }
    }
    o
}

/// One plane: the full model once, its Craig–Bampton reduction with the lowest coupled
/// fixed-interface modes, and the errors at `freqs` of keeping 1 … [`MAX_MODES`] of them.
struct PlaneReduction {
    cb: CraigBampton,
    /// The bearing dampers per unit ζ_b, C and the ground rows D of the full model.
    unit: PlaneModel,
    model: PlaneModel,
    excited: Vec<f64>,
    /// reduction error with m = 1 … MAX_MODES modes
    errors: Vec<f64>,
}

impl PlaneReduction {
    fn new(g: &GearOnShaft, d: Direction, zeta_b: f64, freqs: &[f64]) -> Result<Self, BeamError> {
        let (undamped_model, w, all) = undamped(g, d)?;
        let excited = excited_modes(&all)?;
        let w1 = 2.0 * std::f64::consts::PI * excited.first().copied().ok_or_else(|| BeamError::Singular("no support mode".into()))?;
        let model = damped(g, d, &undamped_model, w1, zeta_b, g.housing.map_or(0.0, |h| h.damping_ratio))?;
        let unit = damped(g, d, &undamped_model, w1, 1.0, 0.0)?;
        let all = all.with_damping(&model)?;
        let coupled = all.coupled_modes();
        let keep: Vec<usize> = coupled.into_iter().take(MAX_MODES).collect();
        let cb = all.subset(&keep)?;
        let reference = references(&model, w, freqs)?;
        let errors = (1..=keep.len())
            .map(|m| reduction_error(&cb.subset(&(0..m).collect::<Vec<_>>())?, freqs, &reference))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(PlaneReduction { cb, unit, model, excited, errors })
    }

    /// The plane with `m` modes.
    fn reduced(&self, m: usize, zeta_b: f64) -> Result<ReducedPlane, BeamError> {
        let cb = self.cb.subset(&(0..m.min(self.errors.len())).collect::<Vec<_>>())?;
        let t = &cb.transform;
        let project = |c: &DMatrix<f64>| t.transpose() * c * t;
        let (rec_unit, rec) = (self.unit.force_recovery(), self.model.force_recovery());
        let c_b = project(&self.unit.damping);
        let c_h = project(&self.model.damping) - &c_b * zeta_b;
        let d_b = &rec_unit.damping * t;
        let d_h = &rec.damping * t - &d_b * zeta_b;
        let gk = &rec.stiffness * t;
        Ok(ReducedPlane {
            size: cb.size(),
            mass: small(&cb.mass),
            stiffness: small(&cb.stiffness),
            bearing_damping_per_zeta: small(&c_b),
            housing_damping: small(&c_h),
            ground_stiffness: ground_row(&gk, &rec.to_ground),
            ground_damping_per_zeta: ground_row(&d_b, &rec.to_ground),
            ground_damping_housing: ground_row(&d_h, &rec.to_ground),
            first_mode_hz: self.excited[0],
            excited_modes_hz: self.excited.iter().take(2).copied().collect(),
            fixed_interface_hz: cb.fixed_interface_hz.clone(),
            reduction_error: self.errors.get(m.max(1) - 1).copied().unwrap_or(f64::NAN),
            errors_by_modes: self.errors.clone(),
        })
    }
}

/// Shaft polar inertia outside the gear's face (kg m²).
fn added_polar_inertia(g: &GearOnShaft) -> f64 {
    let s = g.support;
    let (a, half) = (s.gear_position_m(), 0.5 * g.face_width_m);
    let mut x0 = 0.0;
    let mut j = 0.0;
    for sec in &s.sections {
        let x1 = x0 + sec.length_m;
        let overlap = (x1.min(a + half) - x0.max(a - half)).max(0.0);
        let jp = s.density_kg_m3 * std::f64::consts::PI * (sec.outer_diameter_m.powi(4) - sec.inner_diameter_m.powi(4)) / 32.0;
        j += jp * (sec.length_m - overlap);
        x0 = x1;
    }
    j
}

impl BeamSupports {
    /// Builds and reduces the four planes; `mesh_frequency_hz` sets the check frequencies
    /// f_m, 2 f_m, 3 f_m; `zeta_b` the bearing damping ratio of the build (the dampers scale
    /// with the rig's ratio at run time); `lumped_k` the rig's lumped-equivalent springs.
    pub fn build(gears: [GearOnShaft; 2], zeta_b: f64, mesh_frequency_hz: f64, lumped_k: [f64; 4]) -> Result<Self, BeamError> {
        if !(mesh_frequency_hz.is_finite() && mesh_frequency_hz > 0.0) {
            return Err(super::invalid("mesh_frequency", format!("must be finite and > 0 Hz, got {mesh_frequency_hz}")));
        }
        let freqs = [1.0, 2.0, 3.0].map(|k| k * mesh_frequency_hz);
        let same = gears[1].support == gears[0].support
            && gears[1].mass_kg == gears[0].mass_kg
            && gears[1].housing == gears[0].housing
            && gears[1].diametral_inertia_kg_m2 == gears[0].diametral_inertia_kg_m2;
        // identical supports reduce once
        let planes: Vec<PlaneReduction> =
            (0..if same { 2 } else { 4 }).map(|p| PlaneReduction::new(&gears[p / 2], dir(p), zeta_b, &freqs)).collect::<Result<_, _>>()?;
        // the smallest m meeting the tolerance in every plane
        let fits = |m: usize| planes.iter().all(|p| p.errors.get(m - 1).is_some_and(|&e| e < TOLERANCE));
        let modes = (1..=MAX_MODES).find(|&m| fits(m)).unwrap_or(MAX_MODES);
        let r = |p: usize| planes[if same { p % 2 } else { p }].reduced(modes, zeta_b);
        let (p0, p1, g0, g1) = (r(0)?, r(1)?, r(2)?, r(3)?);
        Ok(BeamSupports {
            modes,
            planes: [p0, p1, g0, g1],
            added_polar_inertia_kg_m2: [added_polar_inertia(&gears[0]), added_polar_inertia(&gears[1])],
            built_for_k_n_per_m: lumped_k,
            check_frequencies_hz: freqs,
        })
    }
}

/// One reduced plane as the solver uses it, at the rig's bearing damping ratio:
/// q̈ = input·f − A q − B q̇ (A = M_r⁻¹K_r, B = M_r⁻¹C_r, input = M_r⁻¹e₀), the force into
/// ground −(s·q + d·q̇) and the damping matrix C_r (dissipation q̇ᵀC_r q̇).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Block {
    pub a: Small,
    pub b: Small,
    pub input: [f64; MAX_SIZE],
    pub c: Small,
    pub s: [f64; MAX_SIZE],
    pub d: [f64; MAX_SIZE],
}

impl Block {
    /// The solver's block of `plane` with bearing damping ratio `zeta_b`.
    pub(crate) fn new(plane: &ReducedPlane, zeta_b: f64) -> Option<Block> {
        let n = plane.size;
        let m = DMatrix::from_fn(n, n, |r, c| plane.mass[r][c]);
        let inv = m.try_inverse()?;
        let c = DMatrix::from_fn(n, n, |r, k| zeta_b * plane.bearing_damping_per_zeta[r][k] + plane.housing_damping[r][k]);
        let k = DMatrix::from_fn(n, n, |r, c| plane.stiffness[r][c]);
        let mut d = [0.0; MAX_SIZE];
        for (j, v) in d.iter_mut().enumerate() {
            *v = zeta_b * plane.ground_damping_per_zeta[j] + plane.ground_damping_housing[j];
        }
        let mut input = [0.0; MAX_SIZE];
        for (j, v) in input.iter_mut().enumerate().take(n) {
            *v = inv[(j, 0)];
        }
        Some(Block { a: small(&(&inv * k)), b: small(&(&inv * &c)), input, c: small(&c), s: plane.ground_stiffness, d })
    }

    /// Accelerations of the n = 1 + m coordinates for positions `q`, rates `v`, force `f`.
    #[inline(always)]
    pub(crate) fn acc<const S: usize>(&self, q: &[f64; S], v: &[f64; S], f: f64) -> [f64; S] {
        let mut o = [0.0; S];
        for (j, out) in o.iter_mut().enumerate() {
            let mut x = self.input[j] * f;
            for k in 0..S {
                x -= self.a[j][k] * q[k] + self.b[j][k] * v[k];
            }
            *out = x;
        }
        o
    }

    /// Force into ground (the seed's sign, on the gear body): −(s·q + d·q̇).
    #[inline(always)]
    pub(crate) fn ground<const S: usize>(&self, q: &[f64; S], v: &[f64; S]) -> f64 {
        let mut x = 0.0;
        for k in 0..S {
            x -= self.s[k] * q[k] + self.d[k] * v[k];
        }
        x
    }

    /// Power dissipated by the dampers, q̇ᵀ C_r q̇ (W).
    pub(crate) fn dissipation<const S: usize>(&self, v: &[f64; S]) -> f64 {
        let mut x = 0.0;
        for j in 0..S {
            for k in 0..S {
                x += v[j] * self.c[j][k] * v[k];
            }
        }
        x
    }
}

/// The coupled LOA system of both gears with the torsional coordinate u (mass m_e) and a mesh
/// spring `k_mesh` on δ = u + x_p − x_g, and the OLOA planes: the undamped natural
/// frequencies (Hz) up to the reduction's cut-off, 3 × its highest check frequency (3 f_m):
/// above it the reduced model's modes stand for the static part of the truncated ones (their
/// frequencies are not the shaft's), so they set no output resolution; the RK4 step still
/// resolves them (the trace bound of the solver).
pub(crate) fn natural_frequencies_hz(b: &BeamSupports, me: f64, k_mesh: f64) -> Vec<f64> {
    let n = b.planes[0].size;
    let dim = 1 + 2 * n;
    let (mut m, mut k) = (DMatrix::zeros(dim, dim), DMatrix::zeros(dim, dim));
    m[(0, 0)] = me;
    for (g, plane) in [&b.planes[0], &b.planes[2]].into_iter().enumerate() {
        let o = 1 + g * n;
        for r in 0..n {
            for c in 0..n {
                m[(o + r, o + c)] = plane.mass[r][c];
                k[(o + r, o + c)] = plane.stiffness[r][c];
            }
        }
    }
    let d = [(0, 1.0), (1, 1.0), (1 + n, -1.0)];
    for &(i, a) in &d {
        for &(j, c) in &d {
            k[(i, j)] += k_mesh * a * c;
        }
    }
    let mut f = super::model::generalized_modes(&k, &m).map(|x| x.frequencies_hz).unwrap_or_default();
    for plane in [&b.planes[1], &b.planes[3]] {
        let mm = DMatrix::from_fn(n, n, |r, c| plane.mass[r][c]);
        let kk = DMatrix::from_fn(n, n, |r, c| plane.stiffness[r][c]);
        f.extend(super::model::generalized_modes(&kk, &mm).map(|x| x.frequencies_hz).unwrap_or_default());
    }
    let cutoff = 3.0 * b.check_frequencies_hz.iter().copied().fold(0.0, f64::max);
    f.retain(|&x| x <= cutoff);
    f
}

/// The beam supports as the solver uses them: blocks pinion LOA, pinion OLOA, gear LOA,
/// gear OLOA, each with `modes` coordinates besides the gear's deflection (e = n − 1: the
/// fixed-interface modes, and the housing).
///
/// State layout (`solver`): LOA positions [u, x_p, x_g, e of the pinion, e of the gear] then
/// their rates (N = 2(3 + 2e)); each OLOA chain [y, ẏ, q₁, q̇₁, …] (Y = 2(1 + e)).
#[derive(Debug, Clone, Copy)]
pub(crate) struct BeamParams {
    pub blocks: [Block; 4],
    pub modes: usize,
}

/// Position index of coordinate j of gear g's LOA block (j = 0: x_p or x_g).
#[inline(always)]
fn loa_index(g: usize, m: usize, j: usize) -> usize {
    if j == 0 {
        1 + g
    } else {
        2 + g * m + j
    }
}

/// Gear g's LOA block coordinates and rates from the state.
#[inline(always)]
fn loa_block<const N: usize, const S: usize>(z: &[f64; N], g: usize) -> ([f64; S], [f64; S]) {
    let (h, m) = (N / 2, S - 1);
    (std::array::from_fn(|j| z[loa_index(g, m, j)]), std::array::from_fn(|j| z[h + loa_index(g, m, j)]))
}

fn loa_acc_s<const N: usize, const S: usize>(b: &BeamParams, z: &[f64; N], sn: f64, d: &mut [f64; N]) {
    let (h, m) = (N / 2, S - 1);
    for (g, f) in [(0, -sn), (1, sn)] {
        let (q, v) = loa_block::<N, S>(z, g);
        let a = b.blocks[2 * g].acc(&q, &v, f);
        for (j, x) in a.into_iter().enumerate() {
            d[h + loa_index(g, m, j)] = x;
        }
    }
}

/// The LOA support rows of `d` (accelerations of x_p, x_g and the modes) for the mesh force
/// ΣN = `sn` (−ΣN on the pinion, +ΣN on the gear, eqs. 6–7).
#[inline(always)]
pub(crate) fn loa_acc<const N: usize>(b: &BeamParams, z: &[f64; N], sn: f64, d: &mut [f64; N]) {
    match (N - 6) / 4 {
        1 => loa_acc_s::<N, 2>(b, z, sn, d),
        2 => loa_acc_s::<N, 3>(b, z, sn, d),
        3 => loa_acc_s::<N, 4>(b, z, sn, d),
        _ => loa_acc_s::<N, 5>(b, z, sn, d),
    }
}

fn oloa_rhs_s<const Y: usize, const S: usize>(b: &BeamParams, g: usize, y: &[f64; Y], f: f64) -> [f64; Y] {
    let q: [f64; S] = std::array::from_fn(|j| y[2 * j]);
    let v: [f64; S] = std::array::from_fn(|j| y[2 * j + 1]);
    let a = b.blocks[2 * g + 1].acc(&q, &v, f);
    let mut d = [0.0; Y];
    for j in 0..S {
        d[2 * j] = v[j];
        d[2 * j + 1] = a[j];
    }
    d
}

/// Rates of gear g's OLOA chain driven by the force `f` on the gear (eqs. 8–9).
#[inline(always)]
pub(crate) fn oloa_rhs<const Y: usize>(b: &BeamParams, g: usize, y: &[f64; Y], f: f64) -> [f64; Y] {
    match Y / 2 {
        2 => oloa_rhs_s::<Y, 2>(b, g, y, f),
        3 => oloa_rhs_s::<Y, 3>(b, g, y, f),
        4 => oloa_rhs_s::<Y, 4>(b, g, y, f),
        _ => oloa_rhs_s::<Y, 5>(b, g, y, f),
    }
}

fn loa_forces_s<const N: usize, const S: usize>(b: &BeamParams, z: &[f64; N]) -> (f64, f64) {
    let ((qp, vp), (qg, vg)) = (loa_block::<N, S>(z, 0), loa_block::<N, S>(z, 1));
    (b.blocks[0].ground(&qp, &vp), b.blocks[2].ground(&qg, &vg))
}

/// Forces into ground along the LOA (pinion, gear): the bearing spring and damper reactions.
pub(crate) fn loa_forces<const N: usize>(b: &BeamParams, z: &[f64; N]) -> (f64, f64) {
    match (N - 6) / 4 {
        1 => loa_forces_s::<N, 2>(b, z),
        2 => loa_forces_s::<N, 3>(b, z),
        3 => loa_forces_s::<N, 4>(b, z),
        _ => loa_forces_s::<N, 5>(b, z),
    }
}

fn chain<const Y: usize, const S: usize>(y: &[f64; Y]) -> ([f64; S], [f64; S]) {
    (std::array::from_fn(|j| y[2 * j]), std::array::from_fn(|j| y[2 * j + 1]))
}

/// Force into ground off the LOA of gear g's chain state.
pub(crate) fn oloa_force<const Y: usize>(b: &BeamParams, g: usize, y: &[f64; Y]) -> f64 {
    let blk = &b.blocks[2 * g + 1];
    match Y / 2 {
        2 => {
            let (q, v) = chain::<Y, 2>(y);
            blk.ground(&q, &v)
        }
        3 => {
            let (q, v) = chain::<Y, 3>(y);
            blk.ground(&q, &v)
        }
        4 => {
            let (q, v) = chain::<Y, 4>(y);
            blk.ground(&q, &v)
        }
        _ => {
            let (q, v) = chain::<Y, 5>(y);
            blk.ground(&q, &v)
        }
    }
}

fn loa_dissipation_s<const N: usize, const S: usize>(b: &BeamParams, z: &[f64; N]) -> f64 {
    let ((_, vp), (_, vg)) = (loa_block::<N, S>(z, 0), loa_block::<N, S>(z, 1));
    b.blocks[0].dissipation(&vp) + b.blocks[2].dissipation(&vg)
}

/// Power of the LOA bearing (and housing) dampers of both gears (W).
pub(crate) fn loa_dissipation<const N: usize>(b: &BeamParams, z: &[f64; N]) -> f64 {
    match (N - 6) / 4 {
        1 => loa_dissipation_s::<N, 2>(b, z),
        2 => loa_dissipation_s::<N, 3>(b, z),
        3 => loa_dissipation_s::<N, 4>(b, z),
        _ => loa_dissipation_s::<N, 5>(b, z),
    }
}

/// Power of gear g's OLOA dampers (W).
pub(crate) fn oloa_dissipation<const Y: usize>(b: &BeamParams, g: usize, y: &[f64; Y]) -> f64 {
    let blk = &b.blocks[2 * g + 1];
    match Y / 2 {
        2 => blk.dissipation(&chain::<Y, 2>(y).1),
        3 => blk.dissipation(&chain::<Y, 3>(y).1),
        4 => blk.dissipation(&chain::<Y, 4>(y).1),
        _ => blk.dissipation(&chain::<Y, 5>(y).1),
    }
}

/// The beam layout's monodromy block (docs of `solver::monodromy`): Φ (N columns, Φ(0) = I)
/// and the particular response for a₀ = 1, row-major N × (N + 1).
///
/// The same classical RK4 as `solver::rk4` on the same right-hand side (`solver::loa_rhs`
/// with the beam rows, [`loa_acc`]), element for element in the same order of operations, so
/// the result is bit for bit the generic column-wise one (unit test); only the bookkeeping
/// differs: the position rows' slopes are the stage rates (no copies), the stages live in
/// fixed buffers in place (no per-stage arrays of N (N + 1) values returned and copied), and
/// every expression runs across the N + 1 columns innermost (vectorised).
pub(crate) fn monodromy<const N: usize, const NN: usize>(
    p: &crate::dynamics::system::Params,
    b: &BeamParams,
    steps: &[crate::dynamics::system::Step],
    st: &[[crate::dynamics::system::Stage; 3]],
) -> [f64; NN] {
    let _ = p;
    match (N - 6) / 4 {
        1 => monodromy_s::<N, NN, 2, 5, 11>(b, steps, st),
        2 => monodromy_s::<N, NN, 3, 7, 15>(b, steps, st),
        3 => monodromy_s::<N, NN, 4, 9, 19>(b, steps, st),
        _ => monodromy_s::<N, NN, 5, 11, 23>(b, steps, st),
    }
}

/// Half a monodromy block: H rows (positions or rates) of NC columns.
type Half<const H: usize, const NC: usize> = [[f64; NC]; H];

/// out = x + a y, element by element (`RkState::axpy`).
#[inline(always)]
fn axpy<const H: usize, const NC: usize>(out: &mut Half<H, NC>, x: &Half<H, NC>, a: f64, y: &Half<H, NC>) {
    for r in 0..H {
        for c in 0..NC {
            out[r][c] = x[r][c] + a * y[r][c];
        }
    }
}

/// x ← x + h6 (k1 + 2 (k2 + k3) + k4), element by element (`RkState::rk_sum`).
#[inline(always)]
fn rk_sum<const H: usize, const NC: usize>(x: &mut Half<H, NC>, h6: f64, k: [&Half<H, NC>; 4]) {
    for r in 0..H {
        for c in 0..NC {
            x[r][c] += h6 * (k[0][r][c] + 2.0 * (k[1][r][c] + k[2][r][c]) + k[3][r][c]);
        }
    }
}

/// The rate slopes of the monodromy block at stage `s` for positions `q` and rates `v`
/// (`solver::loa_rhs` with [`loa_acc`], column by column; the last column is driven by
/// a₀ = 1).
#[inline(always)]
fn slopes<const S: usize, const H: usize, const NC: usize>(
    b: &BeamParams,
    rows: &[[usize; S]; 2],
    s: &crate::dynamics::system::Stage,
    q: &Half<H, NC>,
    v: &Half<H, NC>,
    out: &mut Half<H, NC>,
) {
    let mut sn = [0.0; NC];
    for c in 0..NC {
        let delta = q[0][c] + q[1][c] - q[2][c];
        let dd = v[0][c] + v[1][c] - v[2][c];
        sn[c] = s.ks * delta + s.cs * dd;
        out[0][c] = -s.ku * delta - s.cu * dd + if c == NC - 1 { 1.0 } else { 0.0 };
    }
    for (g, sign) in [(0, -1.0), (1, 1.0)] {
        let blk = &b.blocks[2 * g];
        for j in 0..S {
            let mut acc = [0.0; NC];
            for c in 0..NC {
                acc[c] = blk.input[j] * (sign * sn[c]);
            }
            for (k, &rk) in rows[g].iter().enumerate() {
                let (a, bb) = (blk.a[j][k], blk.b[j][k]);
                for c in 0..NC {
                    acc[c] -= a * q[rk][c] + bb * v[rk][c];
                }
            }
            out[rows[g][j]] = acc;
        }
    }
}

fn monodromy_s<const N: usize, const NN: usize, const S: usize, const H: usize, const NC: usize>(
    b: &BeamParams,
    steps: &[crate::dynamics::system::Step],
    st: &[[crate::dynamics::system::Stage; 3]],
) -> [f64; NN] {
    assert!(2 * H == N && NC == N + 1 && NN == N * NC && S == (N - 2) / 4, "monodromy block sizes");
    let m = S - 1;
    let rows: [[usize; S]; 2] = [std::array::from_fn(|j| loa_index(0, m, j)), std::array::from_fn(|j| loa_index(1, m, j))];
    let (mut q, mut v): (Half<H, NC>, Half<H, NC>) = ([[0.0; NC]; H], [[0.0; NC]; H]);
    for i in 0..N {
        if i < H {
            q[i][i] = 1.0;
        } else {
            v[i - H][i] = 1.0;
        }
    }
    let z = [[0.0; NC]; H];
    let (mut qs, mut v2, mut v3, mut v4) = (z, z, z, z);
    let (mut k1, mut k2, mut k3, mut k4) = (z, z, z, z);
    for (step, s) in steps.iter().zip(st) {
        let h = step.h;
        let a = 0.5 * h;
        slopes(b, &rows, &s[0], &q, &v, &mut k1);
        axpy(&mut qs, &q, a, &v);
        axpy(&mut v2, &v, a, &k1);
        slopes(b, &rows, &s[1], &qs, &v2, &mut k2);
        axpy(&mut qs, &q, a, &v2);
        axpy(&mut v3, &v, a, &k2);
        slopes(b, &rows, &s[1], &qs, &v3, &mut k3);
        axpy(&mut qs, &q, h, &v3);
        axpy(&mut v4, &v, h, &k3);
        slopes(b, &rows, &s[2], &qs, &v4, &mut k4);
        let h6 = h / 6.0;
        rk_sum(&mut q, h6, [&v, &v2, &v3, &v4]);
        rk_sum(&mut v, h6, [&k1, &k2, &k3, &k4]);
    }
    let mut y = [0.0; NN];
    for r in 0..N {
        let row = if r < H { &q[r] } else { &v[r - H] };
        y[r * NC..(r + 1) * NC].copy_from_slice(row);
    }
    y
}

#[cfg(test)]
mod tests {
    use crate::dynamics::system::{build_steps, Coefs, Params};
    use crate::dynamics::{friction::FrictionModel, DynamicSettings, Formulation, OperatingPoint, Plant};

    #[test]
    fn the_in_place_beam_monodromy_is_the_generic_rk4_bit_for_bit() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml");
        let c = crate::config::Config::load(&path).unwrap();
        let pair = &c.pair;
        let mesh =
            crate::contact::MeshStiffnessProfile::constant(4e8, pair.path_length_m, pair.base_pitch_m, 64, 45.0, pair.pinion.base_radius_m);
        let friction = FrictionModel::Coulomb { mu_avg: 0.04 };
        let plant = Plant::new(pair, &c.rig, &friction, &DynamicSettings::default());
        let p = Params::new(&plant, &mesh, &OperatingPoint { torque_nm: 45.0, speed_rad_s: 510.0 }).unwrap();
        assert_eq!(p.beam.map(|b| b.modes), Some(3));
        let steps = build_steps(&p, p.samples_per_cycle, plant.settings.max_omega_h);
        let co = Coefs { p: &p, mesh: &mesh, friction: &friction, formulation: Formulation::Linear, load_dependent: false };
        let st = crate::dynamics::solver::stages(&co, &steps);
        assert_eq!(crate::dynamics::solver::beam_monodromy_difference::<18, 342>(&p, &steps, &st), 0.0);
    }
}
