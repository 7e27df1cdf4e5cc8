//! Natural frequencies and mode shapes of the mean-stiffness (linear time-invariant)
//! system and the speeds at which a mesh harmonic meets one of them.
//!
//! With the time-varying mesh stiffness replaced by its period mean
//! k̄ = (1/λ)∫₀^Z k_eff(s) ds (the same mean the dynamics uses for its damping) and μ = 0,
//! c = 0, the LOA subsystem in q = (u = r_bp θ_p − r_bg θ_g, x_p, x_g[, x_hp, x_hg]) is
//! M q̈ + K q = 0 with M = diag(m_e, m_p, m_g[, m_hp, m_hg]) and
//! K = k̄ v vᵀ + K_support, v = (1, 1, −1[, 0, 0]) (δ = u + x_p − x_g); K_support holds
//! k_px on x_p (rigid housing) or the chain [[k_px, −k_px], [−k_px, k_px + k_hp]] on
//! (x_p, x_hp), likewise for the gear (layout (c) of the support-model spec). The OLOA
//! chains (y_p[, y_hp]) and (y_g[, y_hg]) are uncoupled from it and from each other. Each
//! block is solved as the symmetric problem M^{-1/2} K M^{-1/2} φ = ω² φ (nalgebra
//! `SymmetricEigen`), q = M^{-1/2} φ.
//!
//! With beam-element shafts the blocks are the Craig–Bampton reduced planes of the shafts
//! ([`super::beam::modes`], `docs/shafts.md`): the modes of the model the dynamics integrates.
//!
//! A resonance of mesh harmonic n with mode f_j happens at the pinion speed where
//! n · f_mesh = f_j, f_mesh = z_p Ω_p/(2π), i.e. Ω_p = 2π f_j/(n z_p).

use super::Rig;
use crate::contact::MeshStiffnessProfile;
use crate::geometry::GearPair;
use nalgebra::{DMatrix, SymmetricEigen};
use serde::Serialize;

/// One natural mode of the mean-stiffness system.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    /// Short name, e.g. `LOA-1` (lowest LOA/torsional mode), `OLOA-pinion`.
    pub name: String,
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Share of the modal strain energy stored in the mesh spring (0…1): ≈ 1 for the
    /// "mesh mode" that the mesh excitation drives hardest.
    pub mesh_energy_fraction: f64,
}

/// One mode with its shape over all DOFs of the assembled system.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeShape {
    /// Short name, as [`Mode::name`].
    pub name: String,
    /// Natural frequency (Hz).
    pub frequency_Hz: f64,
    /// Share of the modal strain energy in the mesh spring (0…1).
    pub mesh_energy_fraction: f64,
    /// The DOF holding the largest share of the modal kinetic energy m_i q_i².
    pub dominant_dof: String,
    /// Physical mode shape q over [`ModalAnalysis::dofs`] (m per unit), scaled so that the
    /// largest |q_i| is 1 and positive.
    pub shape: Vec<f64>,
}

/// Natural modes and shapes of the assembled mean-stiffness system.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModalAnalysis {
    /// DOF names of the shape components, in this order: `u` (r_bp θ_p − r_bg θ_g, m),
    /// `x_p`, `x_g` (LOA), [`x_hp`, `x_hg` (housings, LOA)], `y_p`, [`y_hp`], `y_g`,
    /// [`y_hg`] (OLOA); the bracketed ones with housing DOFs only.
    pub dofs: Vec<String>,
    /// Mean mesh stiffness k̄ used (N/m).
    pub mean_mesh_stiffness_N_per_m: f64,
    /// LOA modes ascending, then the pinion's and the gear's OLOA modes ascending.
    pub modes: Vec<ModeShape>,
}

/// A speed at which a mesh harmonic coincides with a natural frequency.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Resonance {
    /// Mode name.
    pub mode: String,
    /// Mesh harmonic n (n · f_mesh = f_mode).
    pub harmonic: u32,
    /// Natural frequency (Hz).
    pub frequency_hz: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
}

/// Period-mean mesh stiffness k̄ = (1/λ) ∫₀^Z k_eff(s) ds of a profile (N/m), trapezoidal.
pub fn mean_mesh_stiffness(mesh: &MeshStiffnessProfile, base_pitch_m: f64) -> f64 {
    let s = &mesh.s_m;
    let k = &mesh.k_eff_n_per_m;
    let n = s.len().min(k.len());
    let mut acc = 0.0;
    for j in 1..n {
        acc += 0.5 * (k[j] + k[j - 1]) * (s[j] - s[j - 1]);
    }
    if base_pitch_m > 0.0 {
        acc / base_pitch_m
    } else {
        f64::NAN
    }
}

/// One uncoupled block of M q̈ + K q = 0: DOF indices into the global list, masses, K.
struct Block {
    dofs: Vec<usize>,
    mass: Vec<f64>,
    k: DMatrix<f64>,
}

impl Block {
    /// Adds a support spring `k` between local DOF `i` and (if given) local DOF `j`.
    fn spring(&mut self, i: usize, j: Option<usize>, k: f64) {
        self.k[(i, i)] += k;
        if let Some(j) = j {
            self.k[(j, j)] += k;
            self.k[(i, j)] -= k;
            self.k[(j, i)] -= k;
        }
    }

    /// The mass-normalised stiffness M^-1/2 K M^-1/2; None for a non-finite or non-positive input.
    fn normalised(&self) -> Option<DMatrix<f64>> {
        let n = self.mass.len();
        if !self.mass.iter().all(|m| m.is_finite() && *m > 0.0) || !self.k.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(DMatrix::from_fn(n, n, |i, j| self.k[(i, j)] / (self.mass[i] * self.mass[j]).sqrt()))
    }

    /// (ω² ascending, physical shapes q as columns); None for a non-finite or non-positive input.
    fn solve(&self) -> Option<(Vec<f64>, DMatrix<f64>)> {
        let n = self.mass.len();
        let eig = SymmetricEigen::new(self.normalised()?);
        let mut idx: Vec<usize> = (0..n).collect();
        idx.sort_by(|&i, &j| eig.eigenvalues[i].total_cmp(&eig.eigenvalues[j]));
        let vals = idx.iter().map(|&i| eig.eigenvalues[i]).collect();
        let q = DMatrix::from_fn(n, n, |r, c| eig.eigenvectors[(r, idx[c])] / self.mass[r].sqrt());
        Some((vals, q))
    }
}

/// Translational masses (kg) [pinion LOA, pinion OLOA, gear LOA, gear OLOA]: gear plus the
/// support's participating mass.
fn gear_masses(pair: &GearPair, rig: &Rig) -> [f64; 4] {
    let sm = rig.support_mass_kg;
    let (mp, mg) = (pair.pinion.mass_kg, pair.gear.mass_kg);
    [mp + sm[0], mp + sm[1], mg + sm[2], mg + sm[3]]
}

/// The blocks of the assembled system and the global DOF names.
fn blocks(pair: &GearPair, rig: &Rig, k_mean: f64) -> (Vec<String>, Vec<Block>) {
    let m = gear_masses(pair, rig);
    let hous = match (&rig.pinion_housing, &rig.gear_housing) {
        (Some(a), Some(b)) => Some([a, b]),
        _ => None,
    };
    let mut names: Vec<&str> = vec!["u", "x_p", "x_g"];
    if hous.is_some() {
        names.extend(["x_hp", "x_hg"]);
    }
    let nl = names.len();
    let mut loa = Block { dofs: (0..nl).collect(), mass: vec![pair.equivalent_mass_kg(), m[0], m[2]], k: DMatrix::zeros(nl, nl) };
    let v = [1.0, 1.0, -1.0];
    for i in 0..3 {
        for j in 0..3 {
            loa.k[(i, j)] = k_mean * v[i] * v[j];
        }
    }
    let mut out = vec![];
    let kx = [rig.k_pinion_loa, rig.k_gear_loa];
    let ky = [rig.k_pinion_oloa, rig.k_gear_oloa];
    let mut oloa = vec![];
    for g in 0..2 {
        let y = names.len();
        names.push(["y_p", "y_g"][g]);
        let mut b = Block { dofs: vec![y], mass: vec![m[2 * g + 1]], k: DMatrix::zeros(1, 1) };
        if let Some(h) = hous {
            let h = h[g];
            loa.mass.push(h.mass_kg);
            loa.spring(1 + g, Some(3 + g), kx[g]);
            loa.spring(3 + g, None, h.stiffness_loa_n_per_m);
            names.push(["y_hp", "y_hg"][g]);
            b = Block { dofs: vec![y, y + 1], mass: vec![m[2 * g + 1], h.mass_kg], k: DMatrix::zeros(2, 2) };
            b.spring(0, Some(1), ky[g]);
            b.spring(1, None, h.stiffness_oloa_n_per_m);
        } else {
            loa.spring(1 + g, None, kx[g]);
            b.spring(0, None, ky[g]);
        }
        oloa.push(b);
    }
    out.push(loa);
    out.extend(oloa);
    (names.into_iter().map(String::from).collect(), out)
}

/// Natural modes and mode shapes of the mean-stiffness system with mesh stiffness
/// `k_mean` (N/m), housing DOFs included when the rig has them (module docs). A block
/// with a non-physical input (non-positive mass, non-finite stiffness) gives no modes.
///
/// With beam-element shafts (`rig.support_layout = "beam"`) these are the modes of the model
/// the dynamics integrates: the reduced beam planes of [`super::beam::modes`].
pub fn modal_analysis(pair: &GearPair, rig: &Rig, k_mean: f64) -> ModalAnalysis {
    if let Some(b) = &rig.beam {
        return super::beam::modes::modal_analysis(pair, b, k_mean);
    }
    let (dofs, blocks) = blocks(pair, rig, k_mean);
    let mut modes = vec![];
    for (bi, b) in blocks.iter().enumerate() {
        let Some((vals, q)) = b.solve() else { continue };
        let n = b.mass.len();
        for c in 0..n {
            let col: Vec<f64> = (0..n).map(|r| q[(r, c)]).collect();
            let strain: f64 = (0..n).map(|i| (0..n).map(|j| col[i] * b.k[(i, j)] * col[j]).sum::<f64>()).sum();
            let frac = if bi == 0 {
                let delta = col[0] + col[1] - col[2];
                if strain > 0.0 {
                    (k_mean * delta * delta / strain).clamp(0.0, 1.0)
                } else {
                    f64::NAN
                }
            } else {
                0.0
            };
            let ke: Vec<f64> = (0..n).map(|r| b.mass[r] * col[r] * col[r]).collect();
            let dom = (0..n).max_by(|&i, &j| ke[i].total_cmp(&ke[j])).unwrap_or(0);
            let big = (0..n).max_by(|&i, &j| col[i].abs().total_cmp(&col[j].abs())).unwrap_or(0);
            let scale = if col[big] != 0.0 { 1.0 / col[big] } else { 1.0 };
            let mut shape = vec![0.0; dofs.len()];
            for (r, &g) in b.dofs.iter().enumerate() {
                shape[g] = col[r] * scale;
            }
            let name = match bi {
                0 => format!("LOA-{}", c + 1),
                _ => {
                    let who = if bi == 1 { "pinion" } else { "gear" };
                    if c == 0 {
                        format!("OLOA-{who}")
                    } else {
                        format!("OLOA-{who}-{}", c + 1)
                    }
                }
            };
            modes.push(ModeShape {
                name,
                frequency_Hz: vals[c].max(0.0).sqrt() / (2.0 * std::f64::consts::PI),
                mesh_energy_fraction: frac,
                dominant_dof: dofs[b.dofs[dom]].clone(),
                shape,
            });
        }
    }
    ModalAnalysis { dofs, mean_mesh_stiffness_N_per_m: k_mean, modes }
}

/// Natural modes of the mean-stiffness system with mesh stiffness `k_mean` (N/m): the LOA
/// modes (three, five with housings; ascending) and the OLOA modes of pinion and gear;
/// translational masses include the supports' participating masses
/// ([`Rig::support_mass_kg`]). Frequencies and names of [`modal_analysis`].
pub fn natural_modes(pair: &GearPair, rig: &Rig, k_mean: f64) -> Vec<Mode> {
    modal_analysis(pair, rig, k_mean)
        .modes
        .into_iter()
        .map(|m| Mode { name: m.name, frequency_hz: m.frequency_Hz, mesh_energy_fraction: m.mesh_energy_fraction })
        .collect()
}

/// The mesh mode: the mode that stores the largest share of its strain energy in the mesh
/// spring ([`Mode::mesh_energy_fraction`]), the one the mesh excitation drives hardest.
/// Identified by that energy, never by its index: with soft supports the lowest LOA mode is
/// a support mode and the mesh mode is a higher one. `None` without a mode of finite,
/// positive mesh energy.
pub fn mesh_mode(modes: &[Mode]) -> Option<&Mode> {
    modes.iter().filter(|m| m.mesh_energy_fraction.is_finite() && m.mesh_energy_fraction > 0.0).fold(None, |best: Option<&Mode>, m| {
        match best {
            Some(b) if b.mesh_energy_fraction >= m.mesh_energy_fraction => Some(b),
            _ => Some(m),
        }
    })
}

/// The natural frequencies (Hz) of [`natural_modes`], in no particular order, without
/// shapes or names: eigenvalues only (nalgebra `symmetric_eigenvalues`), for the solver's
/// per-run checks (the time resolution and the zero-frequency status).
pub(crate) fn natural_frequencies_hz(pair: &GearPair, rig: &Rig, k_mean: f64) -> Vec<f64> {
    let (_, blocks) = blocks(pair, rig, k_mean);
    let omega2 = blocks.iter().filter_map(|b| b.normalised()).flat_map(|a| a.symmetric_eigenvalues().iter().copied().collect::<Vec<_>>());
    omega2.map(|w2| w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI)).collect()
}

/// Mesh orders drawn and listed by [`ModesReport`] (f = k z_p n/60, k = 1, 2, 3).
pub const CAMPBELL_ORDERS: u32 = 3;

/// The result of `gearopt modes`: modes and shapes of the mean-stiffness system, the mesh
/// frequency at the operating speed and the speeds where mesh orders 1…3 cross a mode.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModesReport {
    /// Config name.
    pub name: String,
    /// Pinion teeth z_p.
    pub pinion_teeth: u32,
    /// Operating pinion speed (rpm).
    pub speed_rpm: f64,
    /// Mesh frequency z_p n/60 at the operating speed (Hz).
    pub mesh_frequency_Hz: f64,
    /// Upper end of the speed axis of the Campbell diagram (rpm).
    pub max_speed_rpm: f64,
    /// Modes and shapes.
    pub analysis: ModalAnalysis,
    /// Crossings of mesh orders 1…3 with the modes within 0…`max_speed_rpm`, by speed.
    pub crossings: Vec<Resonance>,
}

impl ModesReport {
    /// Modes of `pair` on `rig` with mean mesh stiffness `k_mean` (N/m) at pinion speed
    /// `speed_rpm`; crossings up to `max_speed_rpm`.
    pub fn new(name: &str, pair: &GearPair, rig: &Rig, k_mean: f64, speed_rpm: f64, max_speed_rpm: f64) -> ModesReport {
        let analysis = modal_analysis(pair, rig, k_mean);
        let z = pair.pinion.teeth;
        let modes = natural_modes(pair, rig, k_mean);
        ModesReport {
            name: name.to_string(),
            pinion_teeth: z,
            speed_rpm,
            mesh_frequency_Hz: z as f64 * speed_rpm / 60.0,
            max_speed_rpm,
            crossings: resonances(&modes, z, CAMPBELL_ORDERS, 0.0, max_speed_rpm),
            analysis,
        }
    }

    /// `modes.csv`: one row per mode: name, frequency_Hz, ratio to the mesh frequency,
    /// dominant DOF, mesh energy fraction, then the shape components (`shape_<dof>_1`).
    pub fn to_csv(&self) -> String {
        let mut s = String::from("mode,frequency_Hz,ratio_to_mesh_frequency_1,dominant_dof,mesh_energy_fraction_1");
        for d in &self.analysis.dofs {
            s += &format!(",shape_{d}_1");
        }
        s.push('\n');
        for m in &self.analysis.modes {
            s += &format!(
                "{},{:.9e},{:.9e},{},{:.6e}",
                m.name,
                m.frequency_Hz,
                m.frequency_Hz / self.mesh_frequency_Hz,
                m.dominant_dof,
                m.mesh_energy_fraction
            );
            for v in &m.shape {
                s += &format!(",{v:.9e}");
            }
            s.push('\n');
        }
        s
    }

    /// A text table for the terminal (units in the header).
    pub fn text(&self) -> String {
        let mut s = format!(
            "{}: natural modes of the mean-stiffness system (k̄ = {:.4e} N/m), mesh frequency {:.1} Hz at {:.0} rpm\n",
            self.name, self.analysis.mean_mesh_stiffness_N_per_m, self.mesh_frequency_Hz, self.speed_rpm
        );
        s += &format!(
            "{:<16} {:>12} {:>10} {:>8} {:>8}  shape [{}]\n",
            "mode",
            "f [Hz]",
            "f/f_mesh",
            "dominant",
            "mesh E",
            self.analysis.dofs.join(", ")
        );
        for m in &self.analysis.modes {
            let shape: Vec<String> = m.shape.iter().map(|v| format!("{v:+.3}")).collect();
            s += &format!(
                "{:<16} {:>12.1} {:>10.3} {:>8} {:>8.3}  [{}]\n",
                m.name,
                m.frequency_Hz,
                m.frequency_Hz / self.mesh_frequency_Hz,
                m.dominant_dof,
                m.mesh_energy_fraction,
                shape.join(", ")
            );
        }
        for c in &self.crossings {
            s += &format!("  order {} meets {} ({:.0} Hz) at {:.0} rpm\n", c.harmonic, c.mode, c.frequency_hz, c.speed_rpm);
        }
        s
    }
}

/// Pinion speed (rpm) at which mesh harmonic `n` equals `f_hz`.
pub fn resonance_speed_rpm(f_hz: f64, harmonic: u32, pinion_teeth: u32) -> f64 {
    60.0 * f_hz / (harmonic as f64 * pinion_teeth as f64)
}

/// All speeds within `[lo_rpm, hi_rpm]` at which mesh harmonics 1…`max_harmonic` meet a mode.
pub fn resonances(modes: &[Mode], pinion_teeth: u32, max_harmonic: u32, lo_rpm: f64, hi_rpm: f64) -> Vec<Resonance> {
    let mut out = Vec::new();
    for m in modes {
        for n in 1..=max_harmonic {
            let rpm = resonance_speed_rpm(m.frequency_hz, n, pinion_teeth);
            if rpm.is_finite() && rpm >= lo_rpm && rpm <= hi_rpm {
                out.push(Resonance { mode: m.name.clone(), harmonic: n, frequency_hz: m.frequency_hz, speed_rpm: rpm });
            }
        }
    }
    out.sort_by(|a, b| a.speed_rpm.total_cmp(&b.speed_rpm));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mode(name: &str, f: f64, e: f64) -> Mode {
        Mode { name: name.into(), frequency_hz: f, mesh_energy_fraction: e }
    }

    #[test]
    fn mesh_mode_is_the_one_of_most_mesh_energy_not_the_first() {
        let modes =
            [mode("LOA-1", 1181.0, 0.02), mode("LOA-2", 1400.0, 0.05), mode("LOA-3", 6446.0, 0.93), mode("OLOA-pinion", 1175.0, 0.0)];
        assert_eq!(mesh_mode(&modes).map(|m| m.name.as_str()), Some("LOA-3"));
        assert!(mesh_mode(&[mode("OLOA-pinion", 1175.0, 0.0), mode("LOA-1", 1.0, f64::NAN)]).is_none());
    }

    #[test]
    fn resonance_speed_formula() {
        // 28 teeth, 2275 Hz mesh at 4875 rpm
        assert!((resonance_speed_rpm(2275.0, 1, 28) - 4875.0).abs() < 1e-9);
        assert!((resonance_speed_rpm(3.0 * 2275.0, 3, 28) - 4875.0).abs() < 1e-9);
    }
}
