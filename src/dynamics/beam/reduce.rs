//! Craig–Bampton reduction of a [`PlaneModel`] to boundary DOFs (the gear node's w, and θ if
//! wanted) plus fixed-interface modes (Craig & Bampton 1968, "Coupling of substructures for
//! dynamic analyses", AIAA J. 6(7), 1313–1319).
//!
//! # Method
//!
//! Partition u = [u_B; u_I]. Constraint modes Ψ = −K_II⁻¹ K_IB (static shapes of unit boundary
//! displacements), fixed-interface modes Φ_k: the n lowest of K_II φ = ω² M_II φ, mass-
//! normalised. With q = [u_B; η], u = T q, T = | I 0 | / | Ψ Φ_k |, and
//! M_r = Tᵀ M T, K_r = Tᵀ K T, C_r = Tᵀ C T. The boundary coordinates stay physical: q₀ is the
//! gear's deflection, so the mesh force enters the reduced model at q₀ only. Support forces
//! recover as F = −(S T q + D T q̇) ([`ForceRecovery`] with S T, D T).
//!
//! # Convergence criterion ([`CraigBampton::converged`])
//!
//! Keep every fixed-interface mode below the cut-off 3 f_max (f_max the highest frequency of
//! interest, e.g. 3 f_m) that a boundary force can excite, then add such modes one at a time until, at every frequency of interest,
//! both the force into ground and the gear's driving-point receptance for a unit force at the
//! first boundary DOF differ from the full model's by less than the tolerance (relative;
//! 0.5 % is the issue-24 default). The full model is small (2 DOF per node), so the check
//! against it is exact and cheap.

use nalgebra::{Complex, DMatrix, DVector};

use super::model::{generalized_modes, harmonic_solve, ForceRecovery, PlaneModel};
use super::{invalid, BeamError};

/// A Craig–Bampton reduced model of one plane.
#[derive(Debug, Clone)]
pub struct CraigBampton {
    /// Full-model DOF index of each boundary coordinate q₀ … q_{b−1}.
    pub boundary: Vec<usize>,
    /// Fixed-interface natural frequencies of the kept modes (Hz, ascending).
    pub fixed_interface_hz: Vec<f64>,
    /// u = T q (full DOFs × reduced coordinates).
    pub transform: DMatrix<f64>,
    /// M_r = Tᵀ M T.
    pub mass: DMatrix<f64>,
    /// K_r = Tᵀ K T.
    pub stiffness: DMatrix<f64>,
    /// C_r = Tᵀ C T.
    pub damping: DMatrix<f64>,
    /// Support forces F = −(S_r q + D_r q̇), rows as [`PlaneModel::force_recovery`].
    pub forces: ForceRecovery,
}

/// How [`CraigBampton::converged`] stopped.
#[derive(Debug, Clone, PartialEq)]
pub struct CbConvergence {
    /// The cut-off 3 f_max (Hz) below which all fixed-interface modes are kept.
    pub cutoff_hz: f64,
    /// Fixed-interface modes kept.
    pub modes: usize,
    /// Fixed-interface modes left out because no boundary force reaches them.
    pub uncoupled: usize,
    /// Largest relative error, over the frequencies of interest, of the force into ground.
    pub ground_force_error: f64,
    /// Largest relative error of the driving-point receptance at the first boundary DOF.
    pub receptance_error: f64,
}

impl CraigBampton {
    /// Reduces `model` to the `boundary` DOFs (distinct, in the order given) plus its
    /// `modes` lowest fixed-interface modes.
    pub fn new(model: &PlaneModel, boundary: &[usize], modes: usize) -> Result<Self, BeamError> {
        Self::with_modes(model, boundary, &(0..modes).collect::<Vec<_>>())
    }

    /// As [`Self::new`] with the fixed-interface modes of the given indices (0 = lowest),
    /// ascending.
    pub fn with_modes(model: &PlaneModel, boundary: &[usize], selected: &[usize]) -> Result<Self, BeamError> {
        let n = model.dofs();
        let mut is_b = vec![false; n];
        for (i, &b) in boundary.iter().enumerate() {
            if b >= n || is_b[b] {
                return Err(invalid(format!("boundary[{i}]"), format!("must be a distinct DOF within 0..{n}, got {b}")));
            }
            is_b[b] = true;
        }
        let interior: Vec<usize> = (0..n).filter(|&i| !is_b[i]).collect();
        if boundary.is_empty() || selected.windows(2).any(|w| w[1] <= w[0]) || selected.iter().any(|&j| j >= interior.len()) {
            return Err(invalid(
                "modes",
                format!("needs ≥ 1 boundary DOF and ascending fixed-interface modes within 0..{}, got {selected:?}", interior.len()),
            ));
        }
        let modes = selected.len();
        let pick = |a: &DMatrix<f64>, r: &[usize], c: &[usize]| DMatrix::from_fn(r.len(), c.len(), |i, j| a[(r[i], c[j])]);
        let (kii, mii) = (pick(&model.stiffness, &interior, &interior), pick(&model.mass, &interior, &interior));
        let kib = pick(&model.stiffness, &interior, boundary);
        let psi =
            -kii.clone().lu().solve(&kib).ok_or_else(|| BeamError::Singular("K_II is singular: the interior is not supported".into()))?;
        let fixed = generalized_modes(&kii, &mii)?;
        let nb = boundary.len();
        let mut t = DMatrix::zeros(n, nb + modes);
        for (j, &b) in boundary.iter().enumerate() {
            t[(b, j)] = 1.0;
        }
        for (r, &i) in interior.iter().enumerate() {
            for j in 0..nb {
                t[(i, j)] = psi[(r, j)];
            }
            for (j, &sel) in selected.iter().enumerate() {
                t[(i, nb + j)] = fixed.shapes[(r, sel)];
            }
        }
        let project = |a: &DMatrix<f64>| {
            let p = t.transpose() * a * &t;
            0.5 * (&p + p.transpose())
        };
        let full = model.force_recovery();
        let forces = ForceRecovery { stiffness: &full.stiffness * &t, damping: &full.damping * &t, to_ground: full.to_ground };
        Ok(Self {
            boundary: boundary.to_vec(),
            fixed_interface_hz: selected.iter().map(|&j| fixed.frequencies_hz[j]).collect(),
            mass: project(&model.mass),
            stiffness: project(&model.stiffness),
            damping: project(&model.damping),
            transform: t,
            forces,
        })
    }

    /// The same reduction (the same T) of `model`, a model with this one's K and M and other
    /// dampers: C_r = Tᵀ C T and the force recovery of `model`'s supports.
    pub fn with_damping(&self, model: &PlaneModel) -> Result<Self, BeamError> {
        let t = &self.transform;
        if model.dofs() != t.nrows() {
            return Err(invalid("model", format!("has {} DOFs, the reduction {}", model.dofs(), t.nrows())));
        }
        let p = t.transpose() * &model.damping * t;
        let full = model.force_recovery();
        let forces = ForceRecovery { stiffness: &full.stiffness * t, damping: &full.damping * t, to_ground: full.to_ground };
        Ok(Self { damping: 0.5 * (&p + p.transpose()), forces, ..self.clone() })
    }

    /// Number of reduced coordinates (boundary + modal).
    pub fn size(&self) -> usize {
        self.mass.nrows()
    }

    /// Natural frequencies (Hz) and modes of the reduced model.
    pub fn modes(&self) -> Result<super::Modes, BeamError> {
        generalized_modes(&self.stiffness, &self.mass)
    }

    /// Complex amplitudes of q for a unit harmonic force on boundary coordinate `j`.
    pub fn harmonic_unit(&self, j: usize, frequency_hz: f64) -> Result<DVector<Complex<f64>>, BeamError> {
        let mut f = DVector::zeros(self.size());
        f[j] = 1.0;
        harmonic_solve(&self.mass, &self.stiffness, &self.damping, &f, frequency_hz)
    }

    /// |force into ground| for a unit harmonic force on boundary coordinate `j`.
    pub fn transmissibility(&self, j: usize, frequency_hz: f64) -> Result<f64, BeamError> {
        let q = self.harmonic_unit(j, frequency_hz)?;
        Ok(self.forces.ground(&q, 2.0 * std::f64::consts::PI * frequency_hz).norm())
    }

    /// The smallest reduction meeting the criterion of the module doc at `frequencies_hz`
    /// (none on an undamped mode) with relative `tolerance` (e.g. 0.005). Fixed-interface
    /// modes that no boundary force can reach ([`Self::coupled_modes`]) are left out.
    pub fn converged(
        model: &PlaneModel,
        boundary: &[usize],
        frequencies_hz: &[f64],
        tolerance: f64,
    ) -> Result<(Self, CbConvergence), BeamError> {
        let f_max = frequencies_hz.iter().copied().fold(0.0, f64::max);
        if !(f_max > 0.0 && tolerance > 0.0 && !boundary.is_empty()) {
            return Err(invalid("frequencies", "needs a boundary DOF, a frequency > 0 Hz and a tolerance > 0"));
        }
        let cutoff_hz = 3.0 * f_max;
        let omega = |f: f64| 2.0 * std::f64::consts::PI * f;
        let reference = frequencies_hz
            .iter()
            .map(|&f| {
                let u = model.harmonic(&model.point_load(boundary[0], 1.0), f)?;
                Ok((model.force_recovery().ground(&u, omega(f)), u[boundary[0]]))
            })
            .collect::<Result<Vec<_>, BeamError>>()?;
        let interior = model.dofs() - boundary.len();
        let below = Self::new(model, boundary, interior)?.fixed_interface_hz.iter().filter(|&&f| f <= cutoff_hz).count();
        for lowest in below..=interior {
            // the coupling is judged within the lowest modes only: far up the spectrum, nearly
            // degenerate pairs come out of the eigensolver mixed and coupled
            let selected = Self::new(model, boundary, lowest)?.coupled_modes();
            let cb = Self::with_modes(model, boundary, &selected)?;
            let (mut ef, mut er) = (0.0_f64, 0.0_f64);
            for (&f, &(g, x)) in frequencies_hz.iter().zip(&reference) {
                let q = cb.harmonic_unit(0, f)?;
                ef = ef.max((cb.forces.ground(&q, omega(f)) - g).norm() / g.norm());
                er = er.max((q[0] - x).norm() / x.norm());
            }
            if ef.max(er) < tolerance || lowest == interior {
                let modes = selected.len();
                let conv = CbConvergence { cutoff_hz, modes, uncoupled: lowest - modes, ground_force_error: ef, receptance_error: er };
                return Ok((cb, conv));
            }
        }
        Err(BeamError::Singular("no fixed-interface mode to add".into()))
    }

    /// Indices of the kept fixed-interface modes that a force on the boundary can excite:
    /// those linked to a boundary coordinate, directly or through other such modes, by a
    /// relative entry above 1e-9 of M_r or C_r (K_r has none by construction). The others
    /// (e.g. the modes antisymmetric about a mid-span gear of a symmetric shaft) never move
    /// and leave the boundary response unchanged.
    pub fn coupled_modes(&self) -> Vec<usize> {
        let (nb, n) = (self.boundary.len(), self.size());
        let c_scale = self.damping.amax();
        let linked = |i: usize, j: usize| {
            let m = self.mass[(i, j)].abs() > 1e-9 * (self.mass[(i, i)] * self.mass[(j, j)]).sqrt();
            m || (c_scale > 0.0 && self.damping[(i, j)].abs() > 1e-9 * c_scale)
        };
        let mut reached: Vec<bool> = (0..n).map(|i| i < nb).collect();
        let mut grew = true;
        while grew {
            grew = false;
            for j in nb..n {
                if !reached[j] && (0..n).any(|i| reached[i] && linked(i, j)) {
                    reached[j] = true;
                    grew = true;
                }
            }
        }
        (nb..n).filter(|&j| reached[j]).map(|j| j - nb).collect()
    }
}

impl CraigBampton {
    /// The reduction keeping only the boundary coordinates and the kept fixed-interface modes
    /// `keep` (indices into this reduction's modes, ascending): the columns of T, so M_r, K_r,
    /// C_r and the force recovery are the sub-blocks of this one's (exactly what
    /// [`Self::with_modes`] would build from the same modes, without a new eigensolution).
    pub fn subset(&self, keep: &[usize]) -> Result<Self, BeamError> {
        let nb = self.boundary.len();
        let modes = self.size() - nb;
        if keep.windows(2).any(|w| w[1] <= w[0]) || keep.iter().any(|&j| j >= modes) {
            return Err(invalid("modes", format!("must be ascending within 0..{modes}, got {keep:?}")));
        }
        let cols: Vec<usize> = (0..nb).chain(keep.iter().map(|&j| nb + j)).collect();
        let pick = |a: &DMatrix<f64>| DMatrix::from_fn(cols.len(), cols.len(), |i, j| a[(cols[i], cols[j])]);
        let pick_cols = |a: &DMatrix<f64>| DMatrix::from_fn(a.nrows(), cols.len(), |i, j| a[(i, cols[j])]);
        Ok(Self {
            boundary: self.boundary.clone(),
            fixed_interface_hz: keep.iter().map(|&j| self.fixed_interface_hz[j]).collect(),
            transform: pick_cols(&self.transform),
            mass: pick(&self.mass),
            stiffness: pick(&self.stiffness),
            damping: pick(&self.damping),
            forces: ForceRecovery {
                stiffness: pick_cols(&self.forces.stiffness),
                damping: pick_cols(&self.forces.damping),
                to_ground: self.forces.to_ground.clone(),
            },
        })
    }
}
