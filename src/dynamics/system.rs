//! System parameters, the time grid of one mesh period and the time-varying mesh
//! coefficients evaluated on it (one-sided limits inside each step).
//!
//! Pair slots ([`SLOTS`]): at mesh phase τ slot i holds the tooth pair at s = τ + m_i λ,
//! m = [1, 0, −1, 2] (pair #0, pair #1, the pair approaching A, the pair past 2λ), the
//! candidates of the static model (`contact::statics`). With contact on A–D only slots 0
//! and 1 exist (0 ≤ s ≤ Z, the seed's two pairs); with extended contact (the profile
//! carries a [`crate::contact::profile::CornerGrid`]) every slot is a candidate over the
//! grid's range [−λ/2, Z + λ/2] and takes its stiffness, separation and friction arms from
//! that grid (module docs of [`super`]).

use super::beam::dynamic::{BeamParams, Block};
use super::beam::BeamSupports;
use super::corner::{check_corner, corner_coefs, corner_integral_outside, peak_stiffness_corner};
use super::friction::{ContactKinematics, FrictionModel};
use super::{DynamicSettings, DynamicsError, Formulation, OperatingPoint, Plant, SolverTolerances};
use crate::contact::MeshStiffnessProfile;
use crate::geometry::GearPair;
use crate::units::rad_s_to_rpm;

/// Lumped parameters of the 6-DOF model, SI.
#[derive(Debug, Clone)]
pub(crate) struct Params {
    pub rbp: f64,
    pub rbg: f64,
    pub inv_me: f64,
    pub rbp_over_jp: f64,
    pub rbg_over_jg: f64,
    /// 1/m of the pinion and gear along the LOA (gear mass + participating support mass).
    pub inv_mp: f64,
    pub inv_mg: f64,
    /// 1/m of the pinion and gear off the LOA.
    pub inv_mpy: f64,
    pub inv_mgy: f64,
    pub kpx: f64,
    pub kgx: f64,
    pub kpy: f64,
    pub kgy: f64,
    pub cpx: f64,
    pub cgx: f64,
    pub cpy: f64,
    pub cgy: f64,
    pub lambda: f64,
    pub z: f64,
    pub l_ap: f64,
    pub l_xa: f64,
    pub l_ya: f64,
    pub omega_p: f64,
    pub omega_g: f64,
    pub face: f64,
    pub e_star: f64,
    /// Mesh period t_c (s).
    pub period: f64,
    /// Pinion torque T_p (N·m).
    pub torque: f64,
    /// W = T_p / r_bp (N).
    pub w: f64,
    /// Mesh damping per unit stiffness: c_i = rho_c · k_i, rho_c = 2ζ_m √(k̄ m_e)/k̄ (s).
    pub rho_c: f64,
    /// k̄: period mean of Σ k_eff (N/m).
    pub k_mean: f64,
    /// Upper bound of the highest natural frequency (rad/s), sets the step size.
    pub omega_max: f64,
    /// Solver tolerances of the run.
    pub tol: SolverTolerances,
    /// Output samples per mesh period ([`super::DynamicSettings::samples_per_mode_period`]).
    pub samples_per_cycle: usize,
    /// Housing DOFs of both gears, if modelled.
    pub housing: Option<HousingParams>,
    /// (lowest, highest) natural frequency of the mean-stiffness system (Hz); None when
    /// no mode can be computed.
    pub mode_range_hz: Option<(f64, f64)>,
    /// The reduced beam supports (layout `beam`; then `housing` is `None`: a housing is
    /// part of the beam planes).
    pub beam: Option<BeamParams>,
    /// Pair slots in use: 2 (contact on A–D) or [`SLOTS`] (extended contact).
    pub slots: usize,
    /// Range of s where a slot is a candidate (m from A): [0, Z], or the corner grid's.
    pub s_range: (f64, f64),
}

/// Pair slots of the extended-contact dynamics (module docs).
pub(crate) const SLOTS: usize = 4;

/// Offset m_i of slot i: the slot holds the pair at s = τ + m_i λ.
pub(crate) const OFFSETS: [f64; SLOTS] = [1.0, 0.0, -1.0, 2.0];

/// Polar inertias J_p, J_g, the torsional mass m_e = J_p J_g/(J_p r_bg² + J_g r_bp²) and the
/// beam blocks of the rig's layout: with beam shafts their polar inertia turns with the gears
/// (docs/shafts.md); the lumped layout keeps the pair's values bit for bit.
fn torsion(pair: &GearPair, rig: &super::Rig) -> Result<(f64, f64, f64, Option<BeamParams>), DynamicsError> {
    let jp = check_pos("pinion.inertia_kg_m2", pair.pinion.inertia_kg_m2)?;
    let jg = check_pos("gear.inertia_kg_m2", pair.gear.inertia_kg_m2)?;
    let Some(b) = &rig.beam else {
        return Ok((jp, jg, pair.equivalent_mass_kg(), None));
    };
    let (jp, jg) = (jp + b.added_polar_inertia_kg_m2[0], jg + b.added_polar_inertia_kg_m2[1]);
    let me = jp * jg / (jp * pair.gear.base_radius_m.powi(2) + jg * pair.pinion.base_radius_m.powi(2));
    Ok((jp, jg, me, Some(beam_params(rig, b)?)))
}

/// The beam supports as the solver uses them, checked against the rig's lumped springs (a
/// rig whose springs were changed after the beam was built would silently keep the old shafts).
fn beam_params(rig: &super::Rig, b: &BeamSupports) -> Result<BeamParams, DynamicsError> {
    let k = [rig.k_pinion_loa, rig.k_pinion_oloa, rig.k_gear_loa, rig.k_gear_oloa];
    let names = ["rig.k_pinion_loa", "rig.k_pinion_oloa", "rig.k_gear_loa", "rig.k_gear_oloa"];
    for i in 0..4 {
        if k[i] != b.built_for_k_n_per_m[i] {
            return Err(invalid(names[i], format!(
                "{} N/m differs from the {} N/m of the beam supports: with rig.support_layout = \"beam\" the bearing springs are those of [rig.*_support]",
                k[i], b.built_for_k_n_per_m[i]
            )));
        }
    }
    let mut blocks = [None; 4];
    for (i, plane) in b.planes.iter().enumerate() {
        blocks[i] = Block::new(plane, rig.bearing_damping_ratio);
    }
    match blocks {
        [Some(a), Some(b2), Some(c), Some(d)] => Ok(BeamParams { blocks: [a, b2, c, d], modes: b.planes[0].size - 1 }),
        _ => Err(invalid("rig.support_layout", "a reduced beam mass matrix is singular")),
    }
}

/// Housing masses, mount stiffnesses and dampers, each ordered
/// [pinion LOA, pinion OLOA, gear LOA, gear OLOA] (`docs/model.md`, "Housing").
#[derive(Debug, Clone, Copy)]
pub(crate) struct HousingParams {
    /// 1/m_h (1/kg).
    pub inv_m: [f64; 4],
    /// k_h (N/m).
    pub k: [f64; 4],
    /// c_h = 2ζ_h √(k_h m_h) (N·s/m).
    pub c: [f64; 4],
}

impl HousingParams {
    /// From the rig's housings (both or neither, checked by the config).
    fn of(rig: &super::Rig) -> Result<Option<HousingParams>, DynamicsError> {
        let (hp, hg) = match (&rig.pinion_housing, &rig.gear_housing) {
            (None, None) => return Ok(None),
            (Some(a), Some(b)) => (a, b),
            _ => return Err(invalid("rig.gear_housing", "housing DOFs need a housing for both gears or for neither")),
        };
        let mut out = HousingParams { inv_m: [0.0; 4], k: [0.0; 4], c: [0.0; 4] };
        for (g, (who, h)) in [("pinion", hp), ("gear", hg)].into_iter().enumerate() {
            h.validate().map_err(|(f, m)| invalid(&format!("rig.{who}_support.housing.{f}"), m))?;
            for (d, dir) in [super::support::Direction::Loa, super::support::Direction::Oloa].into_iter().enumerate() {
                let k = h.stiffness(dir);
                out.inv_m[2 * g + d] = 1.0 / h.mass_kg;
                out.k[2 * g + d] = k;
                out.c[2 * g + d] = 2.0 * h.damping_ratio * (k * h.mass_kg).sqrt();
            }
        }
        Ok(Some(out))
    }
}

fn invalid(field: &str, message: impl Into<String>) -> DynamicsError {
    DynamicsError::Invalid { field: field.to_string(), message: message.into() }
}

/// Largest number of RK4 steps in one mesh period (memory ≈ 0.7 kB per step).
pub(crate) const MAX_STEPS_PER_PERIOD: f64 = 1.0e6;

/// Largest number of output samples of one steady state, `output_cycles` × samples per
/// mesh period (the series hold ≈ 30 columns of 8 bytes: 4e6 samples ≈ 1 GB).
pub const MAX_OUTPUT_SAMPLES: f64 = 4.0e6;

/// A Σk peak above this multiple of its period mean is a spike of the stiffness input,
/// not a mesh (a real spur mesh varies by less than 2 : 1 over the period).
const STIFFNESS_SPIKE_RATIO: f64 = 100.0;

/// The work budget of one steady state, checked before anything is allocated. The error
/// names the input that causes the excess: the asked resolution (`settings.steps_per_cycle`),
/// the record length (`settings.output_cycles`), a spike in the stiffness input, or the
/// speed (RK4 must resolve the fastest mode, so steps per period grow like 1/Ω_p).
fn check_work(settings: &DynamicSettings, samples: usize, steps_needed: f64, spike: f64, omega_p: f64) -> Result<(), DynamicsError> {
    let explicit = settings.samples_per_mode_period == 0;
    if !(steps_needed.is_finite() && steps_needed <= MAX_STEPS_PER_PERIOD) {
        if explicit && samples as f64 > 0.5 * MAX_STEPS_PER_PERIOD {
            return Err(invalid("settings.steps_per_cycle", format!(
                "{samples} samples per mesh period need {steps_needed:.3e} RK4 steps (limit {MAX_STEPS_PER_PERIOD:.0e}): ask for fewer steps per cycle"
            )));
        }
        if spike > STIFFNESS_SPIKE_RATIO {
            return Err(invalid("mesh.k_eff_n_per_m", format!(
                "the mesh stiffness peaks at {spike:.3e} × its period mean, which needs {steps_needed:.3e} RK4 steps per mesh period (limit {MAX_STEPS_PER_PERIOD:.0e}): check the stiffness table"
            )));
        }
        let min_rpm = rad_s_to_rpm(omega_p) * steps_needed / MAX_STEPS_PER_PERIOD;
        return Err(invalid("operating.speed_rad_s", format!(
            "{:.4} rpm needs {steps_needed:.3e} RK4 steps per mesh period (limit {MAX_STEPS_PER_PERIOD:.0e}) to resolve the fastest mode; use ≥ {min_rpm:.3} rpm (quasi-static: use the static model)",
            rad_s_to_rpm(omega_p)
        )));
    }
    let out = settings.output_cycles as f64 * samples as f64;
    if out > MAX_OUTPUT_SAMPLES {
        let why = if explicit { "" } else { " (the default resolution is raised to resolve the fastest mode)" };
        return Err(invalid("settings.output_cycles", format!(
            "{} cycles × {samples} samples per cycle{why} = {out:.3e} output samples, above the limit {MAX_OUTPUT_SAMPLES:.0e}: ask for fewer cycles or steps per cycle",
            settings.output_cycles
        )));
    }
    Ok(())
}

fn check_pos(field: &str, v: f64) -> Result<f64, DynamicsError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(field, format!("must be finite and > 0, got {v}")))
    }
}

/// Validates the profile against the pair: same path length, finite, k ≥ 0.
fn check_mesh(pair: &GearPair, mesh: &MeshStiffnessProfile) -> Result<(), DynamicsError> {
    let n = mesh.s_m.len();
    if n < 2 {
        return Err(invalid("mesh.s_m", format!("needs at least 2 grid points, got {n}")));
    }
    for (name, v) in [
        ("mesh.k_eff_n_per_m", &mesh.k_eff_n_per_m),
        ("mesh.k_contact_n_per_m", &mesh.k_contact_n_per_m),
        ("mesh.separation_m", &mesh.separation_m),
        ("mesh.static_load_n", &mesh.static_load_n),
    ] {
        if v.len() != n {
            return Err(invalid(name, format!("has {} values for {n} grid points", v.len())));
        }
        if v.iter().any(|x| !x.is_finite()) {
            return Err(invalid(name, "holds non-finite values"));
        }
    }
    if mesh.k_eff_n_per_m.iter().chain(&mesh.k_contact_n_per_m).any(|&k| k < 0.0) {
        return Err(invalid("mesh.k_eff_n_per_m", "stiffness must be ≥ 0"));
    }
    let z = pair.path_length_m;
    let same_path = (mesh.path_length_m - z).abs() <= 1e-6 * z; // false for NaN
    if !same_path {
        return Err(invalid(
            "mesh.path_length_m",
            format!(
                "{:.9e} m does not match the pair's path of contact Z = {z:.9e} m (profile built for another pair?)",
                mesh.path_length_m
            ),
        ));
    }
    let h = mesh.s_m[1] - mesh.s_m[0];
    if !(mesh.s_m[0] == 0.0 && h > 0.0) {
        return Err(invalid("mesh.s_m", "grid must be uniform and start at 0"));
    }
    mesh.corner.as_ref().map_or(Ok(()), |g| check_corner(pair, g, h))
}

/// Exact ∫₀^Z of the piecewise-linear interpolant of `values` (constant beyond the last grid point).
fn integral(mesh: &MeshStiffnessProfile, values: &[f64]) -> f64 {
    let s = &mesh.s_m;
    let mut acc = 0.0;
    for j in 0..s.len() - 1 {
        acc += 0.5 * (values[j] + values[j + 1]) * (s[j + 1] - s[j]);
    }
    let last = s.len() - 1;
    acc + values[last] * (mesh.path_length_m - s[last]).max(0.0)
}

/// Output samples per mesh period: the smallest multiple of `steps_per_cycle` that gives
/// `samples_per_mode_period` samples per period of the highest natural frequency of the
/// system frozen at mesh stiffness `k_mesh` (all of `steps_per_cycle` when that is 0 or the
/// modes are not computable).
fn samples_per_cycle(modes: &Modes, k_mesh: f64, period: f64, settings: &super::DynamicSettings) -> usize {
    let base = settings.steps_per_cycle;
    if settings.samples_per_mode_period == 0 {
        return base;
    }
    let f_max = modes.frequencies_hz(k_mesh).into_iter().fold(0.0, f64::max);
    let needed = settings.samples_per_mode_period as f64 * f_max * period;
    if !(needed.is_finite() && needed > base as f64) {
        return base;
    }
    // bounded: the caller refuses more than MAX_STEPS_PER_PERIOD steps
    let mult = (needed / base as f64).ceil().min(MAX_STEPS_PER_PERIOD);
    base * mult as usize
}

/// Whose natural frequencies set the time resolution: the lumped system
/// ([`super::modal::natural_frequencies_hz`]) or the beam-supported one
/// ([`super::beam::dynamic::natural_frequencies_hz`], torsional mass `me`).
struct Modes<'a> {
    pair: &'a GearPair,
    rig: &'a super::Rig,
    me: f64,
}

impl Modes<'_> {
    /// Natural frequencies (Hz) at mesh stiffness `k`.
    fn frequencies_hz(&self, k: f64) -> Vec<f64> {
        match &self.rig.beam {
            Some(b) => super::beam::dynamic::natural_frequencies_hz(b, self.me, k),
            None => super::modal::natural_frequencies_hz(self.pair, self.rig, k),
        }
    }
}

/// [`omega_bound`] of the beam layout: the trace of M⁻¹K of the coupled LOA system,
/// Σ tr(A_p) + Σ tr(A_g) + k2 (1/m_e + (M_p⁻¹)₀₀ + (M_g⁻¹)₀₀), and of each OLOA plane.
fn omega_bound_beam(b: &BeamParams, me: f64, k2: f64) -> f64 {
    let n = b.modes + 1;
    let tr = |blk: &Block| (0..n).map(|j| blk.a[j][j]).sum::<f64>();
    let [pl, py, gl, gy] = &b.blocks;
    let loa = tr(pl) + tr(gl) + k2 * (1.0 / me + pl.input[0] + gl.input[0]);
    loa.max(tr(py)).max(tr(gy)).sqrt()
}

/// Upper bound of the highest natural frequency (rad/s): λ_max of M⁻¹K ≤ its trace (K ≥ 0)
/// per uncoupled block; supports `k` and masses `m` ordered [p LOA, p OLOA, g LOA, g OLOA],
/// mesh stiffness `k2` on (u, x_p, x_g), the housing rows (k_sb + k_h)/m_h when modelled.
fn omega_bound(k: [f64; 4], m: [f64; 4], me: f64, k2: f64, housing: Option<&HousingParams>) -> f64 {
    let [kpx, kpy, kgx, kgy] = k;
    let [mpx, mpy, mgx, mgy] = m;
    let mut trace = kpx / mpx + kgx / mgx + k2 * (1.0 / me + 1.0 / mpx + 1.0 / mgx);
    let (mut tpy, mut tgy) = (kpy / mpy, kgy / mgy);
    if let Some(h) = housing {
        trace += (kpx + h.k[0]) * h.inv_m[0] + (kgx + h.k[2]) * h.inv_m[2];
        tpy += (kpy + h.k[1]) * h.inv_m[1];
        tgy += (kgy + h.k[3]) * h.inv_m[3];
    }
    trace.max(tpy).max(tgy).sqrt()
}

/// (lowest, highest) natural frequency at mesh stiffness `k` (Hz); None without modes.
fn mode_range(modes: &Modes, k: f64) -> Option<(f64, f64)> {
    let f = modes.frequencies_hz(k);
    let lo = f.iter().copied().min_by(f64::total_cmp)?;
    Some((lo, f.iter().copied().fold(0.0, f64::max)))
}

/// The solver settings within their ranges (steps and output cycles, RK4 stability).
fn check_settings(settings: &DynamicSettings) -> Result<(), DynamicsError> {
    if settings.steps_per_cycle < 16 || settings.steps_per_cycle > 1 << 20 {
        return Err(invalid("settings.steps_per_cycle", format!("must be within 16…1048576, got {}", settings.steps_per_cycle)));
    }
    if settings.output_cycles < 2 || settings.output_cycles > 100_000 {
        return Err(invalid("settings.output_cycles", format!("must be within 2…100000, got {}", settings.output_cycles)));
    }
    if !(settings.max_omega_h.is_finite() && settings.max_omega_h > 0.0 && settings.max_omega_h <= 2.5) {
        return Err(invalid("settings.max_omega_h", format!("must be within (0, 2.5] (RK4 stability), got {}", settings.max_omega_h)));
    }
    Ok(())
}

/// Largest Σk over the period on the profile grid (both stiffness columns, for either
/// formulation), N/m.
fn peak_stiffness(mesh: &MeshStiffnessProfile, lambda: f64) -> f64 {
    let mut k2: f64 = 0.0;
    for &s in mesh.s_m.iter().filter(|&&s| s <= lambda) {
        let (a, b) = (interp_k(mesh, s), interp_k(mesh, s + lambda));
        k2 = k2.max(a[0] + b[0]).max(a[1] + b[1]);
    }
    k2
}

/// k̄ = (1/λ) ∫ k_eff ds over A–D (σ < 2: the period mean of Σ k_eff), with extended
/// contact plus the corner grid outside A–D (every slot).
fn mean_stiffness(mesh: &MeshStiffnessProfile, z: f64, lambda: f64) -> f64 {
    match &mesh.corner {
        Some(g) => (integral(mesh, &mesh.k_eff_n_per_m) + corner_integral_outside(g, z)) / lambda,
        None => integral(mesh, &mesh.k_eff_n_per_m) / lambda,
    }
}

impl Params {
    /// Validates all inputs and derives the lumped parameters.
    pub fn new(plant: &Plant, mesh: &MeshStiffnessProfile, op: &OperatingPoint) -> Result<Params, DynamicsError> {
        let (pair, rig, friction, settings) = (&plant.pair, &plant.rig, &plant.friction, &plant.settings);
        let torque = check_pos("operating.torque_nm", op.torque_nm)?;
        let omega_p = check_pos("operating.speed_rad_s", op.speed_rad_s)?;
        check_settings(settings)?;
        friction.validate()?;
        let kpx = check_pos("rig.k_pinion_loa", rig.k_pinion_loa)?;
        let kpy = check_pos("rig.k_pinion_oloa", rig.k_pinion_oloa)?;
        let kgx = check_pos("rig.k_gear_loa", rig.k_gear_loa)?;
        let kgy = check_pos("rig.k_gear_oloa", rig.k_gear_oloa)?;
        let zb = rig.bearing_damping_ratio;
        let zm = rig.mesh_damping_ratio;
        if !(zb.is_finite() && zb >= 0.0) {
            return Err(invalid("rig.bearing_damping_ratio", format!("must be finite and ≥ 0, got {zb}")));
        }
        if !(zm.is_finite() && zm >= 0.0) {
            return Err(invalid("rig.mesh_damping_ratio", format!("must be finite and ≥ 0, got {zm}")));
        }
        let sigma = pair.contact_ratio;
        if !(1.0..2.0).contains(&sigma) {
            return Err(invalid("pair.contact_ratio", format!("the dynamic model needs 1 ≤ σ < 2, got {sigma}")));
        }
        check_mesh(pair, mesh)?;
        let mp = check_pos("pinion.mass_kg", pair.pinion.mass_kg)?;
        let mg = check_pos("gear.mass_kg", pair.gear.mass_kg)?;
        // translational masses per direction: the gear plus the support's participating mass
        let sm = rig.support_mass_kg;
        if let Some(v) = sm.iter().find(|v| !(v.is_finite() && **v >= 0.0)) {
            return Err(invalid("rig.support_mass_kg", format!("must be finite and ≥ 0, got {v}")));
        }
        let (mpx, mpy, mgx, mgy) = (mp + sm[0], mp + sm[1], mg + sm[2], mg + sm[3]);
        let (jp, jg, me, beam) = torsion(pair, rig)?;
        let rbp = pair.pinion.base_radius_m;
        let rbg = pair.gear.base_radius_m;
        let lambda = pair.base_pitch_m;
        let z = pair.path_length_m;
        // k̄ = (1/λ) ∫₀^λ Σ_i k_eff(τ + (1−i)λ) dτ = (1/λ) ∫₀^Z k_eff(s) ds (σ < 2).
        let k_mean = mean_stiffness(mesh, z, lambda);
        if !(k_mean.is_finite() && k_mean > 0.0) {
            return Err(invalid("mesh.k_eff_n_per_m", "mean mesh stiffness is zero"));
        }
        let rho_c = 2.0 * zm * (k_mean * me).sqrt() / k_mean;
        let k2 = mesh.corner.as_ref().map_or_else(|| peak_stiffness(mesh, lambda), |g| peak_stiffness_corner(g, lambda));
        let housing = if beam.is_some() { None } else { HousingParams::of(rig)? };
        let omega_max = match &beam {
            Some(b) => omega_bound_beam(b, me, k2),
            None => omega_bound([kpx, kpy, kgx, kgy], [mpx, mpy, mgx, mgy], me, k2, housing.as_ref()),
        };
        let modes = Modes { pair, rig, me };
        let period = pair.mesh_period_s(omega_p);
        // RK4 resolves the fastest mode (ω_max h ≤ max_omega_h), so the steps per mesh
        // period grow like 1/Ω_p; refuse speeds that would need more than MAX_STEPS.
        // the highest natural frequency at the stiffest instant of the period (Σk = k2)
        let samples_per_cycle = samples_per_cycle(&modes, k2, period, settings);
        let steps_needed = period * omega_max / settings.max_omega_h + samples_per_cycle as f64;
        check_work(settings, samples_per_cycle, steps_needed, k2 / k_mean, omega_p)?;
        Ok(Params {
            rbp,
            rbg,
            inv_me: 1.0 / me,
            rbp_over_jp: rbp / jp,
            rbg_over_jg: rbg / jg,
            inv_mp: 1.0 / mpx,
            inv_mg: 1.0 / mgx,
            inv_mpy: 1.0 / mpy,
            inv_mgy: 1.0 / mgy,
            kpx,
            kgx,
            kpy,
            kgy,
            cpx: 2.0 * zb * (kpx * mpx).sqrt(),
            cgx: 2.0 * zb * (kgx * mgx).sqrt(),
            cpy: 2.0 * zb * (kpy * mpy).sqrt(),
            cgy: 2.0 * zb * (kgy * mgy).sqrt(),
            lambda,
            z,
            l_ap: pair.l_ap_m,
            l_xa: pair.l_xa_m,
            l_ya: pair.l_ya_m,
            omega_p,
            omega_g: omega_p / pair.ratio(),
            face: pair.face_width_m,
            e_star: pair.e_star_pa(),
            period,
            torque,
            w: torque / rbp,
            rho_c,
            k_mean,
            omega_max,
            tol: settings.tolerances,
            samples_per_cycle,
            housing,
            mode_range_hz: mode_range(&modes, k_mean),
            beam,
            slots: if mesh.corner.is_some() { SLOTS } else { 2 },
            s_range: mesh.corner.as_ref().map_or((0.0, z), |g| (g.start_m, g.end_m())),
        })
    }

    /// Rigid-body forcing of ü for a gear torque that makes the mean rigid-body
    /// acceleration vanish, given the period mean M̄ = ⟨ΣF_i (X_pi/r_bp − X_gi/r_bg)⟩:
    /// a₀ = r_bp T_p/J_p + r_bg T_g/J_g with T_g = r_bg (T_p/r_bp − M̄), i.e.
    /// a₀ = W/m_e − (r_bg²/J_g) M̄.
    pub fn a0_from_mbar(&self, mbar: f64) -> f64 {
        self.w * self.inv_me - self.rbg * self.rbg_over_jg * mbar
    }

    /// Gear torque T_g for a given M̄ (see [`Params::a0_from_mbar`]).
    pub fn gear_torque(&self, mbar: f64) -> f64 {
        self.rbg * (self.w - mbar)
    }

    /// Position scale of the state (static deflection W/k̄, m) and the velocity-to-position
    /// scale (the mesh angular frequency 2π/t_c).
    pub fn scales(&self) -> (f64, f64) {
        (self.w / self.k_mean, 2.0 * std::f64::consts::PI / self.period)
    }

    /// Weighted norm of an LOA state (positions, then as many velocities): positions as
    /// they are, velocities divided by 2π/t_c.
    pub fn wnorm(&self, z: &[f64]) -> f64 {
        let (_, om) = self.scales();
        let d = z.len() / 2;
        let sq = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>();
        (sq(&z[..d]) + sq(&z[d..]) / (om * om)).sqrt()
    }
}

/// One integration step [t0, t0 + h] of the period grid.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Step {
    pub t0: f64,
    pub h: f64,
    /// Output sample index at t0, if t0 is a uniform output time.
    pub sample: Option<usize>,
    /// Pair slot i a candidate during the step (decided at the step midpoint).
    pub contact: [bool; SLOTS],
    /// Side of the pitch point of pair slot i during the step (±1).
    pub side: [f64; SLOTS],
    /// Region of pair slot i during the step: −1 before A, 0 on A–D, 1 after D (always 0
    /// with contact on A–D); the stage coefficients are its one-sided limits.
    pub region: [i8; SLOTS],
}

/// Builds the steps of one mesh period: `n_out` uniform intervals, the meshing events
/// (pair #0 exit at τ = Z − λ = s_B, the pitch point of either pair) inserted as
/// boundaries, every segment split into equal sub-steps with ω_max h ≤ `max_omega_h`.
pub(crate) fn build_steps(p: &Params, n_out: usize, max_omega_h: f64) -> Vec<Step> {
    let t_of_tau = |tau: f64| tau / p.lambda * p.period;
    let mut events = vec![t_of_tau(p.z - p.lambda)];
    for i in 0..2 {
        // pair i passes P at τ = L_AP − (1 − i)λ
        let tau = p.l_ap - (1 - i) as f64 * p.lambda;
        if tau > 0.0 && tau < p.lambda {
            events.push(t_of_tau(tau));
        }
    }
    let dt = p.period / n_out as f64;
    let snap = 1e-9 * dt;
    // (time, sample index)
    let mut bounds: Vec<(f64, Option<usize>)> = (0..=n_out).map(|k| (k as f64 * dt, if k < n_out { Some(k) } else { None })).collect();
    bounds[n_out].0 = p.period;
    for &te in &events {
        let k = (te / dt).round();
        if (te - k * dt).abs() > snap && te > 0.0 && te < p.period {
            bounds.push((te, None));
        }
    }
    bounds.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut steps = Vec::with_capacity(bounds.len() + 8);
    for w in bounds.windows(2) {
        let (ta, sample) = w[0];
        let len = w[1].0 - ta;
        if len <= 0.0 {
            continue;
        }
        let m = ((len * p.omega_max / max_omega_h).ceil() as usize).max(1);
        let h = len / m as f64;
        for j in 0..m {
            let t0 = ta + j as f64 * h;
            let tau_mid = (t0 + 0.5 * h) / p.period * p.lambda;
            let mut contact = [false; SLOTS];
            let mut side = [1.0; SLOTS];
            let mut region = [0; SLOTS];
            for i in 0..p.slots {
                let s = tau_mid + OFFSETS[i] * p.lambda;
                contact[i] = (p.s_range.0..=p.s_range.1).contains(&s);
                side[i] = if s < p.l_ap { -1.0 } else { 1.0 };
                region[i] = if s < 0.0 {
                    -1
                } else if s > p.z {
                    1
                } else {
                    0
                };
            }
            steps.push(Step { t0, h, sample: if j == 0 { sample } else { None }, contact, side, region });
        }
    }
    steps
}

/// (k_eff, k_c) at s with one index computation: [`MeshStiffnessProfile::interp`] of both
/// columns, value for value (0 outside [0, Z]).
fn interp_k(mesh: &MeshStiffnessProfile, s: f64) -> [f64; 2] {
    let n = mesh.s_m.len();
    if n == 0 || s < 0.0 || s > mesh.path_length_m {
        return [0.0; 2];
    }
    let h = if n > 1 { mesh.s_m[1] - mesh.s_m[0] } else { 1.0 };
    let u = s / h;
    let j = (u as usize).min(n - 1); // u ≥ 0: truncation is the floor
    let cols = [&mesh.k_eff_n_per_m, &mesh.k_contact_n_per_m];
    if j + 1 >= n {
        return cols.map(|c| c[n - 1]);
    }
    let w = u - j as f64;
    let lerp = |c: &[f64]| c[j] * (1.0 - w) + c[j + 1] * w;
    [lerp(cols[0]), lerp(cols[1])]
}

/// (k_eff, k_c, e) at s ∈ [0, Z] with one index computation; the same piecewise-linear
/// interpolation as [`MeshStiffnessProfile::interp`] (uniform grid from 0, constant beyond
/// the last grid point).
fn interp3(mesh: &MeshStiffnessProfile, s: f64) -> [f64; 3] {
    let n = mesh.s_m.len();
    let h = mesh.s_m[1] - mesh.s_m[0];
    let u = s / h;
    // `as` saturates: the floor for u ≥ 0, 0 for u < 0 and NaN (as floor().max(0.0) gives)
    let j = (u as usize).min(n - 1);
    let cols = [&mesh.k_eff_n_per_m, &mesh.k_contact_n_per_m, &mesh.separation_m];
    if j + 1 >= n {
        return cols.map(|c| c[n - 1]);
    }
    let w = u - j as f64;
    let lerp = |c: &[f64]| c[j] * (1.0 - w) + c[j + 1] * w;
    [lerp(cols[0]), lerp(cols[1]), lerp(cols[2])]
}

/// Mesh coefficients of one pair at one stage time.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct PairCoef {
    pub active: bool,
    pub k_eff: f64,
    pub k_c: f64,
    pub e: f64,
    /// Mesh damping coefficient of the pair (N·s/m) for the formulation.
    pub c: f64,
    /// Moment arms X_p, X_g (m).
    pub xp: f64,
    pub xg: f64,
    /// Signed distance from P (m), on the step's side.
    pub x_from_pitch: f64,
    /// Sliding velocity v_s = Ω_p X_p − Ω_g X_g (m/s).
    pub vs: f64,
    /// μ at the static load (linear formulation) or for a load-independent model.
    pub mu_static: f64,
    /// Static load at the operating torque N_i^static = k_eff W/Σk_eff (N).
    pub n_static: f64,
}

/// All coefficients at one stage time; the aggregates are for the linear formulation:
/// ΣN = ks δ + cs δ̇, ü = a₀ − ku δ − cu δ̇, ΣF = kf δ + cf δ̇.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Stage {
    pub pair: [PairCoef; SLOTS],
    pub ks: f64,
    pub cs: f64,
    pub ku: f64,
    pub cu: f64,
    /// Σ k_eff (for the STE).
    pub k_sum: f64,
}

/// Evaluator of stage coefficients.
pub(crate) struct Coefs<'a> {
    pub p: &'a Params,
    pub mesh: &'a MeshStiffnessProfile,
    pub friction: &'a FrictionModel,
    pub formulation: Formulation,
    /// μ depends on the normal load (models II, III).
    pub load_dependent: bool,
}

impl Coefs<'_> {
    /// Contact kinematics of a pair with the given normal load.
    pub fn kinematics(&self, c: &PairCoef, load: f64) -> ContactKinematics {
        ContactKinematics {
            x_from_pitch_m: c.x_from_pitch,
            rho_p_m: c.xp,
            rho_g_m: c.xg,
            omega_p_rad_s: self.p.omega_p,
            omega_g_rad_s: self.p.omega_g,
            normal_load_N: load,
            face_width_m: self.p.face,
            e_star_Pa: self.p.e_star,
        }
    }

    /// Coefficients at time `t` (within the period) inside `step` (one-sided limits),
    /// written into `st` (every field overwritten): the stage table of a solve is filled
    /// in place, without a copy per stage.
    pub fn stage_into(&self, step: &Step, t: f64, st: &mut Stage) {
        let p = self.p;
        let tau = t / p.period * p.lambda;
        let pc = &mut st.pair;
        for (i, coef) in pc.iter_mut().enumerate() {
            if !step.contact[i] {
                *coef = PairCoef::default();
                continue;
            }
            let s = (tau + OFFSETS[i] * p.lambda).clamp(p.s_range.0, p.s_range.1);
            let mut x = s - p.l_ap;
            if x * step.side[i] <= 0.0 {
                x = step.side[i] * 1e-12 * p.lambda; // one-sided limit at P
            }
            let [k_eff, k_c, e, xp, xg] = match (&self.mesh.corner, step.region[i]) {
                (Some(g), r) if r != 0 => corner_coefs(g, if r < 0 { s.min(0.0) } else { s.max(p.z) }, p.z, r),
                _ => {
                    let s = s.clamp(0.0, p.z);
                    let [k_eff, k_c, e] = interp3(self.mesh, s);
                    [k_eff, k_c, e, p.l_xa + s, p.l_ya - s]
                }
            };
            let c = p.rho_c * if self.formulation == Formulation::Linear { k_eff } else { k_c };
            *coef = PairCoef {
                active: true,
                k_eff,
                k_c,
                e,
                c,
                xp,
                xg,
                x_from_pitch: x,
                vs: p.omega_p * xp - p.omega_g * xg,
                mu_static: 0.0,
                n_static: 0.0,
            };
        }
        let k_sum = if p.slots > 2 { pc.iter().map(|c| c.k_eff).sum() } else { pc[0].k_eff + pc[1].k_eff };
        let delta_static = if k_sum > 0.0 { p.w / k_sum } else { 0.0 };
        let (mut ks, mut cs, mut ku, mut cu) = (0.0, 0.0, 0.0, 0.0);
        for c in pc.iter_mut().filter(|c| c.active) {
            c.n_static = c.k_eff * delta_static;
            c.mu_static = self.friction.mu(&self.kinematics(c, c.n_static));
            ks += c.k_eff;
            cs += c.c;
            let arm = p.rbp_over_jp * c.xp + p.rbg_over_jg * c.xg;
            ku += c.k_eff * (p.inv_me + c.mu_static * arm);
            cu += c.c * (p.inv_me + c.mu_static * arm);
        }
        st.k_sum = k_sum;
        st.ks = ks;
        st.cs = cs;
        st.ku = ku;
        st.cu = cu;
    }

    /// Normal loads, friction coefficients and friction forces of the pairs for state
    /// (δ, δ̇) at a stage, in the solver's formulation.
    pub fn forces(&self, st: &Stage, delta: f64, ddelta: f64) -> Forces {
        self.forces_ex(st, delta, ddelta, &[0.0; 2], &[0.0; 2])
    }

    /// As [`Coefs::forces`] with the kinematic transmission error ε_i (and its rate) of
    /// pairs #0 and #1: N_i = k_i (δ − ε_i) + c_i (δ̇ − ε̇_i) (linear), N_i = max(0, k_c (δ − e − ε_i)
    /// + c_i (δ̇ − ε̇_i)) (separation). With ε = 0 the result is bit-identical to `forces`.
    ///
    /// The outer slots of extended contact take ε = 0 (excitation with extended contact is
    /// refused by [`super::simulate_excited`]).
    #[inline(always)]
    pub fn forces_ex(&self, st: &Stage, delta: f64, ddelta: f64, eps: &[f64; 2], deps: &[f64; 2]) -> Forces {
        let mut f = Forces::default();
        for (i, c) in st.pair.iter().enumerate().filter(|(_, c)| c.active) {
            let (d, dd) = if i < 2 { (delta - eps[i], ddelta - deps[i]) } else { (delta, ddelta) };
            let (n, mu) = match self.formulation {
                Formulation::Linear => (c.k_eff * d + c.c * dd, c.mu_static),
                Formulation::Separation => {
                    let n = (c.k_c * (d - c.e) + c.c * dd).max(0.0);
                    let mu = if self.load_dependent { self.friction.mu(&self.kinematics(c, n)) } else { c.mu_static };
                    (n, mu)
                }
            };
            f.n[i] = n;
            f.mu[i] = mu;
            f.f[i] = mu * n;
        }
        f
    }
}

/// Pair forces at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Forces {
    pub n: [f64; SLOTS],
    pub mu: [f64; SLOTS],
    pub f: [f64; SLOTS],
}
