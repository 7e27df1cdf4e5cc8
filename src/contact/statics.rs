//! Static transmission error over a mesh cycle, per-pair loads and the effective
//! stiffness of seed eq. 14, k_i = N_i/δ; Harris maps (p-p STE over a torque range).
//!
//! At mesh phase τ ∈ [0, λ) pair #1 sits at s = τ (it entered at A at τ = 0) and
//! pair #0 at s = τ + λ (it is at C at τ = 0), the seed's labelling (Fig. 1a). With
//! [`ContactExtent::PathOfContact`] a pair is in mesh while 0 ≤ s ≤ Z. With
//! [`ContactExtent::Extended`] the pairs at s = τ − λ (approaching A) and s = τ + 2λ
//! (past D), and pair #0 past D, are candidates for corner contact with the gap and
//! stiffness of [`super::extended`]. Each pair is cut into `slices` face-width slices:
//! separation e(s) + e_lead(y_j) and compliance [(1 − φ) C̃ + φ N I]/k(s) of
//! [`super::face`] (structural part coupled, local Hertz part per slice; independent
//! slices of stiffness k(s)/slices without a face model).
//!
//! The loaded contact starts where the first pair picks up load and ends where the last
//! drops it: `contact_start_m` / `contact_end_m` (s from A; < 0 before A, > Z after D),
//! found from the per-pair loads sampled at s = τ + mλ, the zero of the load extrapolated
//! linearly from the first (last) two loaded samples, within the sample spacing λ/n.

use super::extended::{corner_contact, ContactExtent};
use super::face::FaceWidth;
use super::profile::{CornerGrid, MeshStiffnessProfile};
use super::sharing::{solve_active_set, solve_exact_into, solve_qp, Sharing};
use crate::geometry::relief::ReliefDesign;
use crate::geometry::GearPair;
use serde::Serialize;

/// Which load-sharing solver to use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Solver {
    /// Exact water-filling for uncoupled slices (default for one slice).
    Exact,
    /// Clarabel QP (general; used for coupled slices when `Exact` is asked).
    Qp,
    /// Exact active-set pivoting on the dense problem (default for several slices), with
    /// the Clarabel QP as its fallback ([`super::sharing::solve_active_set`]).
    ActiveSet,
}

/// The static model of one pair and one relief design.
pub struct StaticModel<'a> {
    /// The pair.
    pub pair: &'a GearPair,
    /// Single-pair stiffness k(s) along the path (N/m), whole face width.
    pub stiffness: &'a (dyn Fn(f64) -> f64 + Sync),
    /// Relief design (separations).
    pub relief: &'a ReliefDesign,
    /// Mesh positions per cycle.
    pub positions: usize,
    /// Face-width slices.
    pub slices: usize,
    /// Solver choice.
    pub solver: Solver,
    /// Where pairs may carry load.
    pub extent: ContactExtent,
    /// Lead modifications, misalignment and slice coupling (`None`: a uniform face of
    /// independent slices).
    pub face: Option<&'a FaceWidth>,
}

/// Static solution at one torque over one mesh cycle.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StaticSolution {
    /// Pinion torque (N·m).
    pub torque_nm: f64,
    /// Mesh phase τ of each position (m of LOA travel from pair #1 at A).
    pub phase_m: Vec<f64>,
    /// STE δ(τ), loaded approach along the LOA (m).
    pub ste_m: Vec<f64>,
    /// Loads of pair #0 and pair #1 (N), including pair #0's corner contact past D.
    pub pair_load_n: [Vec<f64>; 2],
    /// Corner-contact loads of the pair approaching A (s = τ − λ) and of the pair past D
    /// (s = τ + 2λ) (N, torque-equivalent W_i = N_n h_p/r_bp); 0 with contact on A–D only.
    pub outer_pair_load_n: [Vec<f64>; 2],
    /// Effective stiffness k_i = N_i/δ of pair #0 and #1 (N/m), seed eq. 14.
    pub pair_k_eff_n_per_m: [Vec<f64>; 2],
    /// Combined mesh stiffness ΣN_i/δ (N/m).
    pub mesh_k_n_per_m: Vec<f64>,
    /// p-p STE (m).
    pub ste_pp_m: f64,
    /// Start of the loaded contact (m from A along the LOA; < 0 before A).
    pub contact_start_m: f64,
    /// End of the loaded contact (m from A along the LOA; > Z after D).
    pub contact_end_m: f64,
    /// Every position solved (QP status); false means some position failed.
    pub solved: bool,
}

/// Offsets m (in base pitches) of the candidate pairs at phase τ, s = τ + mλ: pair #0,
/// pair #1, then (extended contact) the approaching and the leaving pair.
const OFFSETS: [f64; 4] = [1.0, 0.0, -1.0, 2.0];

/// The loads of every candidate pair at one mesh position.
#[derive(Debug, Clone, PartialEq)]
pub struct PositionSolution {
    /// Loaded approach δ (m).
    pub approach_m: f64,
    /// Kinematic position s of each candidate pair (m from A), in [`OFFSETS`] order.
    pub s_m: Vec<f64>,
    /// Slice loads of each candidate pair (N), slice order across the face (−b/2 → b/2).
    pub slice_load_n: Vec<Vec<f64>>,
    /// The solver reported success.
    pub solved: bool,
}

/// Scratch of one position solve, reused across the positions of a sweep.
#[derive(Default)]
struct PositionWork {
    /// Candidates in use ([`OFFSETS`] prefix).
    candidates: usize,
    /// Kinematic position s of each candidate (m from A).
    s_m: [f64; 4],
    /// (stiffness, profile separation) of each candidate ([`StaticModel::pair_state`]).
    state: [(f64, f64); 4],
    /// Slice stiffnesses, separations (candidate-major) and each candidate's φ.
    k: Vec<f64>,
    e: Vec<f64>,
    phi: Vec<f64>,
    /// Slice loads (N), candidate-major.
    loads: Vec<f64>,
    /// Scratch of the exact solver.
    order: Vec<usize>,
    /// Loaded approach δ (m) and the solver's success.
    approach_m: f64,
    solved: bool,
}

impl StaticSolution {
    /// The load of one tooth pair through the mesh, (s from A in m, load in N) in order of
    /// s: pair #1 at s = τ, pair #0 at τ + λ and, with extended contact, the outer pairs at
    /// τ − λ and τ + 2λ (uniform spacing λ/n over [−λ, 3λ), or [0, 2λ) on A–D only).
    pub fn single_pair_load(&self, base_pitch_m: f64) -> (Vec<f64>, Vec<f64>) {
        let mut pts: Vec<(f64, f64)> = Vec::with_capacity(4 * self.phase_m.len());
        let outer = self.outer_pair_load_n.iter().any(|v| v.iter().any(|&l| l > 0.0));
        for (i, &tau) in self.phase_m.iter().enumerate() {
            pts.push((tau, self.pair_load_n[1][i]));
            pts.push((tau + base_pitch_m, self.pair_load_n[0][i]));
            if outer {
                pts.push((tau - base_pitch_m, self.outer_pair_load_n[0][i]));
                pts.push((tau + 2.0 * base_pitch_m, self.outer_pair_load_n[1][i]));
            }
        }
        pts.sort_by(|a, b| a.0.total_cmp(&b.0));
        pts.into_iter().unzip()
    }
}

/// The face's part of a position solve at one load ([`StaticModel::face_at`]).
struct FaceAt {
    /// Lead separation of each slice (m).
    lead: Vec<f64>,
    /// The slices of a pair are coupled.
    coupled: bool,
    /// Unit compliance C̃ of the coupled slices; `None` uncoupled or not factorisable.
    unit: Option<Vec<Vec<f64>>>,
}

impl StaticModel<'_> {
    fn candidates(&self) -> usize {
        match self.extent {
            ContactExtent::PathOfContact => 2,
            ContactExtent::Extended => 4,
        }
    }

    /// Stiffness (N/m, whole face), profile separation (m) and local (Hertz) fraction φ of
    /// the compliance ([`FaceWidth::local_fraction`]) of a pair at kinematic position s;
    /// stiffness 0 when it cannot carry load there.
    fn pair_state(&self, s: f64) -> (f64, f64, f64) {
        let z = self.pair.path_length_m;
        let phi = |k: f64| self.face.map_or(0.0, |f| f.local_fraction(k));
        if (0.0..=z * (1.0 + 1e-12)).contains(&s) {
            let k = (self.stiffness)(s.min(z));
            return (k, self.relief.separation(self.pair, s), phi(k));
        }
        if self.extent == ContactExtent::Extended {
            if let Some(c) = corner_contact(self.pair, s) {
                let end = s.clamp(0.0, z);
                let k = (self.stiffness)(end);
                return (k * c.stiffness_factor, c.gap_m + self.relief.separation(self.pair, end), phi(k));
            }
        }
        (0.0, 0.0, 0.0)
    }

    /// What the face contributes at LOA load `w` (N), the same at every mesh position: the
    /// lead separation of each slice and, for coupled slices, the unit compliance C̃.
    fn face_at(&self, w: f64) -> FaceAt {
        let ns = self.slices.max(1);
        let lead = self.face.map_or_else(|| vec![0.0; ns], |f| f.with_crowning(self.relief.crowning_m).at_load(w).separations(ns));
        let coupled = self.face.is_some_and(|f| f.coupled(ns));
        let unit = if coupled { self.face.and_then(|f| f.unit_compliance(ns)) } else { None };
        FaceAt { lead, coupled, unit }
    }

    /// Solve one mesh position τ (m) at LOA load `w` (N).
    pub fn solve_position(&self, tau: f64, w: f64) -> PositionSolution {
        self.solve_position_with(tau, w, &self.face_at(w))
    }

    /// [`StaticModel::solve_position`] with the face's part at this load already built.
    fn solve_position_with(&self, tau: f64, w: f64, face: &FaceAt) -> PositionSolution {
        let mut work = PositionWork::default();
        self.solve_into(tau, w, face, &mut work);
        let ns = self.slices.max(1);
        PositionSolution {
            approach_m: work.approach_m,
            s_m: work.s_m[..work.candidates].to_vec(),
            slice_load_n: work.loads.chunks(ns).map(<[f64]>::to_vec).collect(),
            solved: work.solved,
        }
    }

    /// Solve one mesh position into `work` (its buffers are reused from position to
    /// position: the sweep of [`StaticModel::solve_observed`] allocates nothing per
    /// position on the exact path). The pair states of the candidates stay in `work`.
    fn solve_into(&self, tau: f64, w: f64, face: &FaceAt, work: &mut PositionWork) {
        let ns = self.slices.max(1);
        let lambda = self.pair.base_pitch_m;
        let nc = self.candidates();
        let (lead, coupled) = (&face.lead, face.coupled);
        work.candidates = nc;
        work.k.clear();
        work.e.clear();
        work.phi.clear();
        let mut physical = true;
        for (c, m) in OFFSETS[..nc].iter().enumerate() {
            let s = tau + m * lambda;
            let (ks, es, ph) = self.pair_state(s);
            work.s_m[c] = s;
            work.state[c] = (ks, es);
            // the local part of a loaded pair's compliance must be a fraction 0 ≤ φ < 1 of it
            physical &= !coupled || ks <= 0.0 || (0.0..1.0).contains(&ph);
            work.phi.push(ph);
            for l in lead {
                work.k.push(ks / ns as f64);
                work.e.push(es + l);
            }
        }
        let unit = if physical { face.unit.as_deref() } else { None };
        let (approach, solved) = if coupled && unit.is_none() {
            work.loads.clear();
            work.loads.resize(work.k.len(), 0.0);
            (f64::NAN, false)
        } else if self.solver == Solver::Exact && !coupled {
            solve_exact_into(&work.k, &work.e, w, &mut work.order, &mut work.loads)
        } else {
            let sh = self.solve_qp_blocks(&work.k, &work.e, w, ns, unit.map(|u| (u, work.phi.as_slice())));
            work.loads = sh.loads_n;
            (sh.approach_m, sh.solved)
        };
        work.approach_m = approach;
        work.solved = solved;
    }

    /// The QP over the loaded slices: block-diagonal compliance, one block per pair:
    /// [(1 − φ_p) C̃ + φ_p N I]/k_p with `coupled` = (C̃, φ per pair) (module docs of
    /// [`super::face`]), else diagonal 1/k_j.
    fn solve_qp_blocks(&self, k: &[f64], e: &[f64], w: f64, ns: usize, coupled: Option<(&[Vec<f64>], &[f64])>) -> Sharing {
        let idx: Vec<usize> = (0..k.len()).filter(|&j| k[j] > 0.0).collect();
        let c: Vec<Vec<f64>> = idx
            .iter()
            .map(|&i| {
                idx.iter()
                    .map(|&j| match coupled {
                        Some((u, phi)) if i / ns == j / ns => {
                            let local = if i == j { phi[i / ns] * ns as f64 } else { 0.0 };
                            ((1.0 - phi[i / ns]) * u[i % ns][j % ns] + local) / (k[i] * ns as f64)
                        }
                        None if i == j => 1.0 / k[i],
                        _ => 0.0,
                    })
                    .collect()
            })
            .collect();
        let ee: Vec<f64> = idx.iter().map(|&j| e[j]).collect();
        let fast = if self.solver == Solver::ActiveSet { solve_active_set(&c, &ee, w, None) } else { None };
        let sub = fast.unwrap_or_else(|| solve_qp(&c, &ee, w));
        let mut loads = vec![0.0; k.len()];
        for (a, &j) in idx.iter().enumerate() {
            loads[j] = sub.loads_n[a];
        }
        Sharing { approach_m: sub.approach_m, loads_n: loads, solved: sub.solved }
    }

    /// Solve one torque over one mesh cycle.
    pub fn solve(&self, torque_nm: f64) -> StaticSolution {
        self.solve_observed(torque_nm, &|| {})
    }

    /// As [`StaticModel::solve`], calling `tick` after each mesh position (the progress of
    /// a long solution: with sliced faces one position is a QP, `config::MAX_STATIC_WORK`).
    pub fn solve_observed(&self, torque_nm: f64, tick: &(dyn Fn() + Sync)) -> StaticSolution {
        let n = self.positions.max(2);
        let w = torque_nm / self.pair.pinion.base_radius_m;
        let lambda = self.pair.base_pitch_m;
        let mut out = StaticSolution {
            torque_nm,
            phase_m: Vec::with_capacity(n),
            ste_m: Vec::with_capacity(n),
            pair_load_n: [Vec::with_capacity(n), Vec::with_capacity(n)],
            outer_pair_load_n: [Vec::with_capacity(n), Vec::with_capacity(n)],
            pair_k_eff_n_per_m: [Vec::with_capacity(n), Vec::with_capacity(n)],
            mesh_k_n_per_m: Vec::with_capacity(n),
            ste_pp_m: 0.0,
            contact_start_m: f64::NAN,
            contact_end_m: f64::NAN,
            solved: true,
        };
        // (s, pair load, slack e_min − δ) of every candidate at every position
        let mut samples = Vec::with_capacity(4 * n);
        let face = self.face_at(w);
        let ns = self.slices.max(1);
        let mut work = PositionWork::default();
        for step in 0..n {
            let tau = lambda * step as f64 / n as f64;
            self.solve_into(tau, w, &face, &mut work);
            out.solved &= work.solved;
            let delta = work.approach_m;
            let mut total = 0.0;
            for c in 0..work.candidates {
                let load: f64 = work.loads[c * ns..(c + 1) * ns].iter().sum();
                total += load;
                let (ks, es) = work.state[c];
                // slack of the pair's least separated slice (the lead separations' minimum is 0)
                samples.push((work.s_m[c], load, if ks > 0.0 { es - delta } else { f64::INFINITY }));
                if c < 2 {
                    out.pair_load_n[c].push(load);
                    out.pair_k_eff_n_per_m[c].push(if delta > 0.0 && load > 0.0 { load / delta } else { 0.0 });
                } else {
                    out.outer_pair_load_n[c - 2].push(load);
                }
            }
            if work.candidates == 2 {
                out.outer_pair_load_n.iter_mut().for_each(|v| v.push(0.0));
            }
            out.phase_m.push(tau);
            out.ste_m.push(delta);
            out.mesh_k_n_per_m.push(if delta > 0.0 { total / delta } else { 0.0 });
            tick();
        }
        out.ste_pp_m =
            out.ste_m.iter().cloned().fold(f64::NEG_INFINITY, f64::max) - out.ste_m.iter().cloned().fold(f64::INFINITY, f64::min);
        let mut samples = sorted_by_position(samples, self.candidates());
        let (start, end) = contact_extent(&mut samples, w, self.extent, self.pair.path_length_m);
        out.contact_start_m = start;
        out.contact_end_m = end;
        out
    }

    /// Per-pair profile along the path for the dynamics (seed eq. 14), at `torque_nm`.
    pub fn mesh_profile(&self, torque_nm: f64) -> MeshStiffnessProfile {
        self.mesh_profile_observed(torque_nm, &|| {})
    }

    /// As [`StaticModel::mesh_profile`], calling `tick` after each mesh position.
    pub fn mesh_profile_observed(&self, torque_nm: f64, tick: &(dyn Fn() + Sync)) -> MeshStiffnessProfile {
        self.profile_of(&self.solve_observed(torque_nm, tick))
    }

    /// The per-pair profile along the path (seed eq. 14) of an existing solution `sol` of
    /// this model (the pair loads of one mesh cycle unrolled over A–D).
    pub fn profile_of(&self, sol: &StaticSolution) -> MeshStiffnessProfile {
        let torque_nm = sol.torque_nm;
        let n = sol.phase_m.len();
        let h = self.pair.base_pitch_m / n as f64;
        let count = (self.pair.path_length_m / h + 1e-9).floor() as usize + 1;
        let mut prof = MeshStiffnessProfile {
            s_m: Vec::with_capacity(count),
            path_length_m: self.pair.path_length_m,
            k_eff_n_per_m: Vec::with_capacity(count),
            k_contact_n_per_m: Vec::with_capacity(count),
            separation_m: Vec::with_capacity(count),
            static_load_n: Vec::with_capacity(count),
            torque_nm,
            corner: None,
        };
        for j in 0..count {
            let s = j as f64 * h;
            // s < λ: pair #1 at τ = s; s ≥ λ: pair #0 at τ = s − λ.
            let (pi, idx) = if j < n { (1, j) } else { (0, j - n) };
            prof.s_m.push(s);
            prof.k_eff_n_per_m.push(sol.pair_k_eff_n_per_m[pi][idx]);
            prof.static_load_n.push(sol.pair_load_n[pi][idx]);
            prof.k_contact_n_per_m.push((self.stiffness)(s));
            prof.separation_m.push(self.relief.separation(self.pair, s));
        }
        if self.extent == ContactExtent::Extended {
            prof.corner = Some(self.corner_grid(sol));
        }
        prof
    }

    /// The mesh quantities of one tooth pair on the uniform grid s_j = j λ/n over the whole
    /// candidate range of extended contact, [−λ/2, Z + λ/2] (docs/contact.md §1): the load
    /// of the candidate at s = τ + mλ (m = −1, 0, 1, 2) of the solution's position τ,
    /// k_eff = W_i/δ, the stiffness and separation of [`StaticModel::pair_state`] and the
    /// friction moment arms of [`corner_contact`] outside A–D.
    fn corner_grid(&self, sol: &StaticSolution) -> CornerGrid {
        let n = sol.phase_m.len() as i64;
        let (lambda, z) = (self.pair.base_pitch_m, self.pair.path_length_m);
        let h = lambda / n as f64;
        let reach = super::extended::EXTENSION_BASE_PITCHES * lambda;
        let (lo, hi) = (-((reach / h + 1e-9).floor() as i64), ((z + reach) / h + 1e-9).floor() as i64);
        let mut g = CornerGrid {
            start_m: lo as f64 * h,
            step_m: h,
            k_eff_n_per_m: vec![],
            k_contact_n_per_m: vec![],
            separation_m: vec![],
            static_load_n: vec![],
            pinion_arm_m: vec![],
            gear_arm_m: vec![],
        };
        for j in lo..=hi {
            let s = j as f64 * h;
            let (m, idx) = (j.div_euclid(n), j.rem_euclid(n) as usize);
            let load = match m {
                -1 => sol.outer_pair_load_n[0][idx],
                0 => sol.pair_load_n[1][idx],
                1 => sol.pair_load_n[0][idx],
                _ => sol.outer_pair_load_n[1][idx],
            };
            let delta = sol.ste_m[idx];
            let (k, e, _) = self.pair_state(s);
            let (xp, xg) = match corner_contact(self.pair, s) {
                Some(c) => (c.pinion_arm_m, c.gear_arm_m),
                None => (self.pair.l_xa_m + s, self.pair.l_ya_m - s),
            };
            g.k_eff_n_per_m.push(if delta > 0.0 && load > 0.0 { load / delta } else { 0.0 });
            g.k_contact_n_per_m.push(k);
            g.separation_m.push(e);
            g.static_load_n.push(load);
            g.pinion_arm_m.push(xp);
            g.gear_arm_m.push(xg);
        }
        g
    }

    /// Harris map: p-p STE (m) at each torque (N·m).
    pub fn harris(&self, torques_nm: &[f64]) -> Vec<f64> {
        torques_nm.iter().map(|&t| self.solve(t).ste_pp_m).collect()
    }
}

/// The samples (s, …) of a sweep, `nc` candidates per position (position-major), in the
/// order of a stable sort by s: each candidate's samples are already in order of s (s =
/// τ + mλ grows with τ), so the runs are merged, ties in the order of the input (what the
/// stable sort does); the sort itself when a run is out of order.
fn sorted_by_position(samples: Vec<(f64, f64, f64)>, nc: usize) -> Vec<(f64, f64, f64)> {
    let nc = nc.max(1);
    let run_sorted = |c: usize| samples[c..].iter().step_by(nc).is_sorted_by(|a, b| a.0.total_cmp(&b.0).is_le());
    if !samples.len().is_multiple_of(nc) || !(0..nc.min(samples.len())).all(run_sorted) {
        let mut v = samples;
        v.sort_by(|a, b| a.0.total_cmp(&b.0));
        return v;
    }
    let rows = samples.len() / nc;
    let mut head = vec![0usize; nc];
    let mut out = Vec::with_capacity(samples.len());
    for _ in 0..samples.len() {
        // the head with the least s; on a tie the earlier input (row, then candidate)
        let mut best: Option<(usize, usize)> = None;
        for (c, &r) in head.iter().enumerate() {
            if r >= rows {
                continue;
            }
            let better = match best {
                None => true,
                Some((bc, br)) => {
                    let (x, y) = (samples[r * nc + c].0, samples[br * nc + bc].0);
                    x.total_cmp(&y).then((r * nc + c).cmp(&(br * nc + bc))).is_lt()
                }
            };
            if better {
                best = Some((c, r));
            }
        }
        let Some((c, r)) = best else { break };
        out.push(samples[r * nc + c]);
        head[c] += 1;
    }
    out
}

/// Start and end of the loaded contact from the samples (s, pair load, e − δ): the first
/// and last loaded sample, moved to the zero of the load extrapolated linearly from the
/// two outermost loaded samples (within one sample spacing; on A–D only for
/// [`ContactExtent::PathOfContact`]). At zero load a pair is "in contact" where its
/// separation equals the approach (within 1 pm).
fn contact_extent(samples: &mut [(f64, f64, f64)], w: f64, extent: ContactExtent, z: f64) -> (f64, f64) {
    if !samples.is_sorted_by(|a, b| a.0.total_cmp(&b.0).is_le()) {
        samples.sort_by(|a, b| a.0.total_cmp(&b.0));
    }
    let loaded = |x: &(f64, f64, f64)| if w > 0.0 { x.1 > 1e-9 * w } else { x.2 <= 1e-12 };
    let (Some(first), Some(last)) = (samples.iter().position(loaded), samples.iter().rposition(loaded)) else {
        return (f64::NAN, f64::NAN);
    };
    let zero = |a: usize, b: usize| {
        let ((s0, l0, _), (s1, l1, _)) = (samples[a], samples[b]);
        if w > 0.0 && l1 != l0 {
            s0 - l0 * (s1 - s0) / (l1 - l0)
        } else {
            s0
        }
    };
    let mut start = samples[first].0;
    if first > 0 && first + 1 < samples.len() && loaded(&samples[first + 1]) {
        start = zero(first, first + 1).clamp(samples[first - 1].0, start);
    }
    let mut end = samples[last].0;
    if last + 1 < samples.len() && last > 0 && loaded(&samples[last - 1]) {
        end = zero(last, last - 1).clamp(end, samples[last + 1].0);
    }
    match extent {
        ContactExtent::PathOfContact => (start.max(0.0), end.min(z)),
        ContactExtent::Extended => (start, end),
    }
}

#[cfg(test)]
mod tests {
    use super::sorted_by_position;

    /// The merge of the candidates' runs is the stable sort by s, ties included, and an
    /// out-of-order run falls back to the sort.
    #[test]
    fn merged_runs_are_the_stable_sort() {
        let stable = |v: &[(f64, f64, f64)]| {
            let mut w = v.to_vec();
            w.sort_by(|a, b| a.0.total_cmp(&b.0));
            w
        };
        let bits = |v: &[(f64, f64, f64)]| v.iter().map(|x| (x.0.to_bits(), x.1.to_bits())).collect::<Vec<_>>();
        for nc in [1usize, 2, 4] {
            let n = 37;
            // candidate m at s = τ + mλ, with ties between candidates (λ a multiple of the step)
            let v: Vec<(f64, f64, f64)> =
                (0..n).flat_map(|i| (0..nc).map(move |c| (i as f64 * 0.25 + [1.0, 0.0, -1.0, 2.0][c], (i * nc + c) as f64, 0.0))).collect();
            assert_eq!(bits(&sorted_by_position(v.clone(), nc)), bits(&stable(&v)), "nc = {nc}");
        }
        let mut v: Vec<(f64, f64, f64)> = (0..20).map(|i| (i as f64, i as f64, 0.0)).collect();
        v.swap(2, 6); // run 0 out of order with nc = 2
        assert_eq!(bits(&sorted_by_position(v.clone(), 2)), bits(&stable(&v)));
    }
}
