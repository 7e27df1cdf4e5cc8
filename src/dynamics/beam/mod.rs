//! Beam-element shafts for the gear supports (issue 24, item 2): Timoshenko shaft elements
//! built from the shaft sections, the gear as a disk at its node, bearings as springs and
//! dampers at their nodes, an optional housing mass, and a Craig–Bampton reduction to the
//! gear node for the 6-DOF mesh model.
//!
//! # Model (one bending plane)
//!
//! DOFs per node: deflection w (m) and section rotation θ (rad); node i has w at 2i and θ at
//! 2i + 1, housing masses follow the shaft DOFs. The equations of motion are
//! M ü + C u̇ + K u = f with
//! - M, K: the Timoshenko elements of [`element`] (Przemieniecki 1968; Friswell et al. 2010,
//!   §5.4.4), shear coefficient κ of [`ShearCoefficient`], plus the disks (mass on w,
//!   diametral inertia on θ);
//! - bearing i between shaft node n and ground (or housing h): k_i, c_i on (w_n − w_h);
//! - housing h: mass m_h on w_h, mount k_h, c_h to ground (support-model spec layout (c)).
//!
//! The planes along (LOA) and off (OLOA) the line of action are uncoupled and are built as two
//! models with their own bearing stiffnesses: the shaft is axisymmetric, rolling bearings have
//! no cross-coupled stiffness, and gyroscopic moments Ω J_p θ̇ are neglected (the gear's tilt θ
//! is zero at mid-span of a symmetric shaft, and the spin speed of the rig, 510 rad/s, is far
//! below the support modes, so the whirl splitting is small; a spinning rotor model needs the
//! gyroscopic matrix of Friswell et al. eq. 5.122 to couple the planes).
//!
//! Bearing force (the sign of the seed, force on the shaft): F_i = −k_i (w_n − w_h) −
//! c_i (ẇ_n − ẇ_h); the force into ground is F_i (no housing) or the housing mount's
//! −k_h w_h − c_h ẇ_h. [`ForceRecovery`] writes them as F = −(S u + D u̇).

pub mod dynamic;
mod element;
mod model;
pub mod modes;
pub(crate) mod pass;
mod reduce;

pub use dynamic::{BeamSupports, GearOnShaft, ReducedPlane};
pub use element::ElementProperties;
pub use model::{Bearing, Disk, ForceRecovery, HousingMass, Modes, PlaneModel};
pub use reduce::{CbConvergence, CraigBampton};

use super::support::ShaftSection;

/// Errors of the beam model: bad input (the field named, with its allowed range) or a
/// singular system.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BeamError {
    /// An input value outside its range.
    #[error("beam shaft: {field} {message}")]
    Invalid {
        /// The offending field, named as in the support's config section (`section[1].outer_diameter`).
        field: String,
        /// What is allowed, and what was given.
        message: String,
    },
    /// The system matrix could not be factorised (no support, or a frequency on a mode of an
    /// undamped model).
    #[error("beam shaft: {0}")]
    Singular(String),
}

fn invalid(field: impl Into<String>, message: impl Into<String>) -> BeamError {
    BeamError::Invalid { field: field.into(), message: message.into() }
}

/// Shaft material (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaftMaterial {
    /// Young's modulus E (Pa), > 0.
    pub youngs_modulus_pa: f64,
    /// Poisson's ratio ν, within (0, 0.5); G = E/(2(1 + ν)).
    pub poisson: f64,
    /// Density ρ (kg/m³), > 0.
    pub density_kg_m3: f64,
}

/// Shear coefficient κ of a circular section, ratio m = d_i/d_o.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShearCoefficient {
    /// Cowper (1966), J. Appl. Mech. 33, 335–340: solid 6(1 + ν)/(7 + 6ν) (0.886 at ν = 0.3),
    /// hollow 6(1 + ν)(1 + m²)²/((7 + 6ν)(1 + m²)² + (20 + 12ν)m²). The one of
    /// `dynamics::support` and of the issue-24 table.
    Cowper,
    /// Hutchinson (2001), J. Appl. Mech. 68, 87–92, solid circle: 6(1 + ν)²/(7 + 12ν + 4ν²)
    /// (0.925 at ν = 0.3); solid sections only.
    Hutchinson,
}

impl ShearCoefficient {
    /// κ for a section of diameter ratio m = d_i/d_o at Poisson's ratio ν.
    pub fn kappa(self, poisson: f64, diameter_ratio: f64) -> f64 {
        let (nu, m2) = (poisson, diameter_ratio * diameter_ratio);
        match self {
            Self::Cowper => {
                let s = (1.0 + m2).powi(2);
                6.0 * (1.0 + nu) * s / ((7.0 + 6.0 * nu) * s + (20.0 + 12.0 * nu) * m2)
            }
            Self::Hutchinson => 6.0 * (1.0 + nu).powi(2) / (7.0 + 12.0 * nu + 4.0 * nu * nu),
        }
    }
}

/// Beam theory of the elements: Timoshenko (shear and rotary inertia) or the Euler–Bernoulli
/// limit (both off).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BeamTheory {
    /// Shear deformation on (Φ = 12EI/(κGAL²)) or off (Φ = 0).
    pub shear: bool,
    /// Rotary inertia ρI of the sections on or off.
    pub rotary_inertia: bool,
    /// κ used when `shear` is on.
    pub shear_coefficient: ShearCoefficient,
}

impl BeamTheory {
    /// Shear and rotary inertia, Cowper's κ.
    pub const TIMOSHENKO: Self = Self { shear: true, rotary_inertia: true, shear_coefficient: ShearCoefficient::Cowper };
    /// Shear and rotary inertia off.
    pub const EULER_BERNOULLI: Self = Self { shear: false, rotary_inertia: false, shear_coefficient: ShearCoefficient::Cowper };
}

/// Most elements a shaft may have (the matrices are dense: 2 DOF per node).
pub const MAX_ELEMENTS: usize = 2000;

/// A meshed shaft: nodes along the axis (x = 0 at the first section's start) and the
/// element properties between them.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamShaft {
    /// Axial node positions (m), increasing, first 0.
    pub node_x_m: Vec<f64>,
    /// Elements, element e between nodes e and e + 1.
    pub elements: Vec<ElementProperties>,
    /// Material.
    pub material: ShaftMaterial,
    /// Polar inertia of the shaft about its axis, Σ ρ π (d_o⁴ − d_i⁴)/32 L (kg m²): what
    /// turns with the gear and belongs in its torsional inertia.
    pub polar_inertia_kg_m2: f64,
}

fn check_positive(field: &str, v: f64, unit: &str) -> Result<(), BeamError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(invalid(field, format!("must be finite and > 0 {unit}, got {v}")))
    }
}

fn check_sections(sections: &[ShaftSection], material: &ShaftMaterial) -> Result<(), BeamError> {
    if sections.is_empty() {
        return Err(invalid("section", "needs at least one shaft section"));
    }
    for (i, s) in sections.iter().enumerate() {
        check_positive(&format!("section[{i}].length"), s.length_m, "m")?;
        check_positive(&format!("section[{i}].outer_diameter"), s.outer_diameter_m, "m")?;
        let di = s.inner_diameter_m;
        if !(di.is_finite() && di >= 0.0 && di < s.outer_diameter_m) {
            return Err(invalid(
                format!("section[{i}].inner_diameter"),
                format!("must be within [0, {} m) (the outer diameter), got {di} m", s.outer_diameter_m),
            ));
        }
    }
    check_positive("youngs_modulus", material.youngs_modulus_pa, "Pa")?;
    check_positive("density", material.density_kg_m3, "kg/m^3")?;
    let nu = material.poisson;
    if !(nu.is_finite() && nu > 0.0 && nu < 0.5) {
        return Err(invalid("poisson", format!("must be within (0, 0.5), got {nu}")));
    }
    Ok(())
}

impl BeamShaft {
    /// Meshes `sections` (in order from x = 0) with at least `elements_per_m` elements per
    /// metre (each interval between section ends and `stations_m` is split into
    /// ⌈length · elements_per_m⌉ equal elements, at least one), with a node at every section
    /// end and at every station (gear, bearings), 0 ≤ station ≤ total length.
    pub fn new(
        sections: &[ShaftSection],
        material: ShaftMaterial,
        theory: BeamTheory,
        elements_per_m: f64,
        stations_m: &[f64],
    ) -> Result<Self, BeamError> {
        check_sections(sections, &material)?;
        check_positive("elements_per_m", elements_per_m, "1/m")?;
        let total: f64 = sections.iter().map(|s| s.length_m).sum();
        let mut cuts = vec![0.0];
        let mut end = 0.0;
        for s in sections {
            end += s.length_m;
            cuts.push(end);
        }
        for (i, &x) in stations_m.iter().enumerate() {
            if !(x.is_finite() && (0.0..=total * (1.0 + 1e-12)).contains(&x)) {
                return Err(invalid(format!("station[{i}]"), format!("must be within [0, {total} m] (the shaft), got {x} m")));
            }
            cuts.push(x.min(total));
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|x, y| (*x - *y).abs() <= 1e-9 * total);
        let count: usize = cuts.windows(2).map(|w| ((w[1] - w[0]) * elements_per_m - 1e-9).ceil().max(1.0) as usize).sum();
        if count > MAX_ELEMENTS {
            return Err(invalid("elements_per_m", format!("gives {count} elements; at most {MAX_ELEMENTS} are allowed")));
        }
        let mut shaft = Self { node_x_m: vec![0.0], elements: Vec::with_capacity(count), material, polar_inertia_kg_m2: 0.0 };
        for w in cuts.windows(2) {
            let n = ((w[1] - w[0]) * elements_per_m - 1e-9).ceil().max(1.0) as usize;
            let section = section_at(sections, 0.5 * (w[0] + w[1]));
            let h = (w[1] - w[0]) / n as f64;
            for j in 1..=n {
                shaft.elements.push(properties(section, &material, theory, h));
                shaft.node_x_m.push(if j == n { w[1] } else { w[0] + j as f64 * h });
            }
            let (d_o, d_i) = (section.outer_diameter_m, section.inner_diameter_m);
            shaft.polar_inertia_kg_m2 += material.density_kg_m3 * std::f64::consts::PI * (d_o.powi(4) - d_i.powi(4)) / 32.0 * (w[1] - w[0]);
        }
        Ok(shaft)
    }

    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.node_x_m.len()
    }

    /// Shaft length (m).
    pub fn length_m(&self) -> f64 {
        *self.node_x_m.last().unwrap_or(&0.0)
    }

    /// Shaft mass Σ ρ A L (kg).
    pub fn mass_kg(&self) -> f64 {
        self.elements.iter().map(|e| e.rho_a_kg_m * e.length_m).sum()
    }

    /// The node at axial position `x_m` (within 1e-9 of the length), or an error naming `field`.
    pub fn node_at(&self, x_m: f64, field: &str) -> Result<usize, BeamError> {
        let tol = 1e-9 * self.length_m();
        self.node_x_m
            .iter()
            .position(|&x| (x - x_m).abs() <= tol)
            .ok_or_else(|| invalid(field, format!("{x_m} m is not a node of the shaft; pass it as a station")))
    }
}

/// The section containing `x` (the last one at the end).
fn section_at(sections: &[ShaftSection], x: f64) -> &ShaftSection {
    let mut end = 0.0;
    for s in sections {
        end += s.length_m;
        if x < end {
            return s;
        }
    }
    &sections[sections.len() - 1]
}

/// Element properties of a `section` piece of length `h` under `theory`.
fn properties(section: &ShaftSection, m: &ShaftMaterial, theory: BeamTheory, h: f64) -> ElementProperties {
    let (d_o, d_i) = (section.outer_diameter_m, section.inner_diameter_m);
    let area = std::f64::consts::PI / 4.0 * (d_o * d_o - d_i * d_i);
    let second = std::f64::consts::PI / 64.0 * (d_o.powi(4) - d_i.powi(4));
    let g = m.youngs_modulus_pa / (2.0 * (1.0 + m.poisson));
    let kappa = theory.shear_coefficient.kappa(m.poisson, d_i / d_o);
    ElementProperties {
        length_m: h,
        ei_n_m2: m.youngs_modulus_pa * second,
        kappa_ga_n: if theory.shear { kappa * g * area } else { f64::INFINITY },
        rho_a_kg_m: m.density_kg_m3 * area,
        rho_i_kg_m: if theory.rotary_inertia { m.density_kg_m3 * second } else { 0.0 },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn steel() -> ShaftMaterial {
        ShaftMaterial { youngs_modulus_pa: 2.0e11, poisson: 0.3, density_kg_m3: 7850.0 }
    }

    #[test]
    fn shear_coefficients_are_the_published_values() {
        assert!((ShearCoefficient::Cowper.kappa(0.3, 0.0) - 0.8864).abs() < 1e-4);
        assert!((ShearCoefficient::Hutchinson.kappa(0.3, 0.0) - 0.9252).abs() < 1e-4);
        // Cowper's thin-walled tube limit m → 1: 2(1 + ν)/(4 + 3ν)
        let thin = ShearCoefficient::Cowper.kappa(0.3, 1.0 - 1e-9);
        assert!((thin - 2.6 / 4.9).abs() < 1e-6, "{thin}");
    }

    #[test]
    fn mesh_puts_nodes_on_section_ends_and_stations_and_keeps_the_mass() {
        let s = |l: f64, d: f64| ShaftSection { length_m: l, outer_diameter_m: d, inner_diameter_m: 0.0 };
        let sections = [s(0.07, 0.025), s(0.01, 0.04), s(0.07, 0.025)];
        let shaft = BeamShaft::new(&sections, steel(), BeamTheory::TIMOSHENKO, 100.0, &[0.075]).expect("valid");
        for x in [0.0, 0.07, 0.075, 0.08, 0.15] {
            assert!(shaft.node_at(x, "x").is_ok(), "{x}");
        }
        assert!(shaft.node_at(0.0301, "x").is_err());
        let exact: f64 = sections.iter().map(|q| 7850.0 * std::f64::consts::PI / 4.0 * q.outer_diameter_m.powi(2) * q.length_m).sum();
        assert!((shaft.mass_kg() / exact - 1.0).abs() < 1e-12);
        assert!(shaft.elements.iter().all(|e| e.length_m <= 0.01 + 1e-12));
    }

    #[test]
    fn bad_sections_name_the_field_and_the_range() {
        let bad = [ShaftSection { length_m: 0.1, outer_diameter_m: 0.02, inner_diameter_m: 0.03 }];
        match BeamShaft::new(&bad, steel(), BeamTheory::TIMOSHENKO, 100.0, &[]) {
            Err(BeamError::Invalid { field, message }) => {
                assert_eq!(field, "section[0].inner_diameter");
                assert!(message.contains("[0, 0.02 m)"), "{message}");
            }
            other => panic!("expected an error, got {other:?}"),
        }
        let ok = [ShaftSection { length_m: 0.1, outer_diameter_m: 0.02, inner_diameter_m: 0.0 }];
        assert!(BeamShaft::new(&ok, steel(), BeamTheory::TIMOSHENKO, 100.0, &[0.2]).is_err());
        assert!(BeamShaft::new(&ok, steel(), BeamTheory::TIMOSHENKO, 1e9, &[]).is_err());
    }
}
