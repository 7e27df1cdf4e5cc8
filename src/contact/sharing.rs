//! Load sharing between the tooth pairs (and face-width slices) in mesh at one position.
//!
//! Contact problem (e.g. Conry & Seireg 1971; the seed's static FE/CM analysis in its
//! simplest, uncoupled form): slice j has compliance c_j = 1/k_j and initial separation
//! e_j (profile modification). The loaded approach δ (the static transmission error
//! along the LOA) and the slice loads p_j satisfy
//!
//!   c_j p_j + e_j = δ  for p_j > 0,   c_j p_j + e_j ≥ δ  for p_j = 0,   Σ p_j = W,  p ≥ 0,
//!
//! the KKT conditions of the convex QP   min ½ pᵀ C p + eᵀ p  s.t.  Σp = W, p ≥ 0,
//! whose equality multiplier is −δ. [`solve_qp`] solves the QP with Clarabel (any
//! symmetric positive definite C, so coupled slice compliances fit the same code);
//! [`solve_exact`] solves the diagonal case exactly: δ is the root of the piecewise
//! linear, increasing Σ k_j (δ − e_j)₊ = W ("water filling").

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus, ZeroConeT};

/// Result of one load-sharing solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Sharing {
    /// Loaded approach δ (m).
    pub approach_m: f64,
    /// Slice loads p_j (N), same order as the input.
    pub loads_n: Vec<f64>,
    /// Whether the solver reported success.
    pub solved: bool,
}

/// Exact solution for uncoupled slices with stiffness `k` (N/m) and separation `e` (m).
/// With W = 0 the approach is the smallest separation and all loads are 0.
pub fn solve_exact(k: &[f64], e: &[f64], w: f64) -> Sharing {
    let (mut order, mut loads) = (Vec::new(), Vec::new());
    let (approach_m, solved) = solve_exact_into(k, e, w, &mut order, &mut loads);
    Sharing { approach_m, loads_n: loads, solved }
}

/// [`solve_exact`] into caller-owned buffers (the static sweep reuses them at every mesh
/// position): `order` is scratch, `loads` receives the slice loads; returns (δ, solved).
pub(crate) fn solve_exact_into(k: &[f64], e: &[f64], w: f64, order: &mut Vec<usize>, loads: &mut Vec<f64>) -> (f64, bool) {
    let n = k.len();
    order.clear();
    order.extend((0..n).filter(|&j| k[j] > 0.0));
    order.sort_by(|&a, &b| e[a].total_cmp(&e[b]));
    loads.clear();
    if order.is_empty() {
        loads.resize(n, 0.0);
        return (f64::NAN, false);
    }
    // Add slices in order of separation until the next one would not be touched.
    let (mut sum_k, mut sum_ke) = (0.0, 0.0);
    let mut delta = e[order[0]];
    for (idx, &j) in order.iter().enumerate() {
        sum_k += k[j];
        sum_ke += k[j] * e[j];
        delta = (w + sum_ke) / sum_k;
        match order.get(idx + 1) {
            Some(&next) if e[next] < delta => continue,
            _ => break,
        }
    }
    loads.extend((0..n).map(|j| if k[j] > 0.0 { (k[j] * (delta - e[j])).max(0.0) } else { 0.0 }));
    (delta, true)
}

/// QP solution with Clarabel for a symmetric positive definite compliance matrix
/// `compliance[i][j]` (m/N), separations `e` (m) and total load `w` (N).
///
/// Scaling (crates.md): loads in units of W, compliance in units of 1/k_ref with
/// k_ref = 1/mean(diag C), so the data are O(1). W = 0 is delegated to the exact
/// rule (δ = min e), where the QP's multiplier is not unique.
pub fn solve_qp(compliance: &[Vec<f64>], e: &[f64], w: f64) -> Sharing {
    let n = e.len();
    if w <= 0.0 || n == 0 {
        let k: Vec<f64> = (0..n).map(|j| 1.0 / compliance[j][j]).collect();
        return solve_exact(&k, e, 0.0);
    }
    let c_ref = (0..n).map(|j| compliance[j][j]).sum::<f64>() / n as f64;
    // Upper-triangular P in CSC, column by column.
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for j in 0..n {
        for (i, row) in compliance.iter().enumerate().take(j + 1) {
            let v = row[j] / c_ref;
            if v != 0.0 {
                rowval.push(i);
                nzval.push(v);
            }
        }
        colptr.push(rowval.len());
    }
    let p = CscMatrix::new(n, n, colptr, rowval, nzval);
    let q: Vec<f64> = e.iter().map(|ej| ej / (c_ref * w)).collect();
    // Rows: [1 … 1] p̂ + s₀ = 1 (zero cone); −I p̂ + s = 0 (nonnegative cone).
    let (mut colptr, mut rowval, mut nzval) = (vec![0usize], Vec::new(), Vec::new());
    for j in 0..n {
        rowval.extend([0, 1 + j]);
        nzval.extend([1.0, -1.0]);
        colptr.push(rowval.len());
    }
    let a = CscMatrix::new(n + 1, n, colptr, rowval, nzval);
    let mut b = vec![0.0; n + 1];
    b[0] = 1.0;
    let cones = [ZeroConeT(1), NonnegativeConeT(n)];
    let settings = match DefaultSettingsBuilder::default()
        .verbose(false)
        .tol_gap_abs(1e-13)
        .tol_gap_rel(1e-13)
        .tol_feas(1e-13)
        .max_iter(200)
        .build()
    {
        Ok(s) => s,
        Err(_) => return Sharing { approach_m: f64::NAN, loads_n: vec![0.0; n], solved: false },
    };
    let Ok(mut solver) = DefaultSolver::new(&p, &q, &a, &b, &cones, settings) else {
        return Sharing { approach_m: f64::NAN, loads_n: vec![0.0; n], solved: false };
    };
    solver.solve();
    let sol = &solver.solution;
    let solved = matches!(sol.status, SolverStatus::Solved | SolverStatus::AlmostSolved);
    let loads: Vec<f64> = sol.x.iter().map(|x| x.max(0.0) * w).collect();
    // Approach = −(equality multiplier), rescaled: δ̂ = δ/(c_ref W).
    let approach = -sol.z[0] * c_ref * w;
    Sharing { approach_m: approach, loads_n: loads, solved }
}

/// Exact solution of the same contact problem for a dense compliance matrix by a primal
/// active-set (principal pivoting) method, the classical LTCA algorithm (Conry & Seireg
/// 1971 solve it as a simplex; this is the Kostreva/Murty form): with the active set A,
/// solve [C_AA −1; 1ᵀ 0] [p_A; δ] = [−e_A; W] directly; drop the most negative p, add the
/// most penetrating inactive slice, repeat. `start` is an initial active set (e.g. the
/// previous mesh position's). `None` when it does not settle within 4n + 20 pivots or a
/// system is singular: the caller then uses [`solve_qp`]. The result satisfies the KKT
/// conditions to round-off (loads ≥ −1e-12 W, gaps ≥ −1e-12 of the approach scale).
pub fn solve_active_set(compliance: &[Vec<f64>], e: &[f64], w: f64, start: Option<&[bool]>) -> Option<Sharing> {
    let n = e.len();
    if w <= 0.0 || n == 0 {
        return None;
    }
    let emin = e.iter().copied().fold(f64::INFINITY, f64::min);
    let mut active: Vec<bool> = match start {
        Some(a) if a.len() == n && a.iter().any(|&x| x) => a.to_vec(),
        _ => e.iter().map(|&x| x <= emin).collect(),
    };
    let scale = w * (0..n).map(|j| compliance[j][j]).fold(0.0, f64::max);
    for _ in 0..4 * n + 20 {
        let idx: Vec<usize> = (0..n).filter(|&j| active[j]).collect();
        let m = idx.len();
        let mut a = nalgebra::DMatrix::<f64>::zeros(m + 1, m + 1);
        let mut rhs = nalgebra::DVector::<f64>::zeros(m + 1);
        for (r, &i) in idx.iter().enumerate() {
            for (c, &j) in idx.iter().enumerate() {
                a[(r, c)] = compliance[i][j];
            }
            a[(r, m)] = -1.0;
            a[(m, r)] = 1.0;
            rhs[r] = -e[i];
        }
        rhs[m] = w;
        let x = a.lu().solve(&rhs)?;
        let delta = x[m];
        let (worst, pmin) = (0..m).map(|r| (r, x[r])).fold((0, f64::INFINITY), |b, v| if v.1 < b.1 { v } else { b });
        if pmin < -1e-12 * w {
            active[idx[worst]] = false;
            continue;
        }
        let mut loads = vec![0.0; n];
        for (r, &i) in idx.iter().enumerate() {
            loads[i] = x[r].max(0.0);
        }
        let gap = |j: usize| (0..n).map(|l| compliance[j][l] * loads[l]).sum::<f64>() + e[j] - delta;
        let (enter, gmin) =
            (0..n).filter(|&j| !active[j]).map(|j| (j, gap(j))).fold((n, f64::INFINITY), |b, v| if v.1 < b.1 { v } else { b });
        if enter < n && gmin < -1e-12 * scale {
            active[enter] = true;
            continue;
        }
        return Some(Sharing { approach_m: delta, loads_n: loads, solved: true });
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_stiffness_pairs_share_equally() {
        let s = solve_exact(&[1e8, 1e8], &[0.0, 0.0], 1000.0);
        assert!((s.approach_m - 5e-6).abs() < 1e-15);
        assert!(s.loads_n.iter().all(|&p| (p - 500.0).abs() < 1e-9), "{:?}", s.loads_n);
    }

    #[test]
    fn separated_pair_carries_nothing_until_touched() {
        let s = solve_exact(&[1e8, 1e8], &[0.0, 20e-6], 1000.0);
        assert_eq!(s.loads_n[1], 0.0);
        assert!((s.approach_m - 1e-5).abs() < 1e-15);
    }

    #[test]
    fn active_set_matches_the_qp_on_a_coupled_problem() {
        // a tridiagonal (Pasternak-like) stiffness, inverted: dense compliance
        let n = 6;
        let k = nalgebra::DMatrix::from_fn(n, n, |i, j| match (i as i64 - j as i64).abs() {
            0 => 3e7,
            1 => -1e7,
            _ => 0.0,
        });
        let c = k.try_inverse().unwrap();
        let c: Vec<Vec<f64>> = (0..n).map(|i| (0..n).map(|j| c[(i, j)]).collect()).collect();
        let e = [0.0, 1e-6, 3e-6, 6e-6, 10e-6, 15e-6];
        for w in [100.0, 1000.0, 5000.0] {
            let qp = solve_qp(&c, &e, w);
            let aset = solve_active_set(&c, &e, w, None).expect("settles");
            assert!(qp.solved);
            assert!(((aset.approach_m - qp.approach_m) / qp.approach_m).abs() < 1e-8, "{} {}", aset.approach_m, qp.approach_m);
            for j in 0..n {
                assert!((aset.loads_n[j] - qp.loads_n[j]).abs() < 1e-7 * w, "W {w} slice {j}: {} vs {}", aset.loads_n[j], qp.loads_n[j]);
            }
            if w == 100.0 {
                assert!(aset.loads_n.contains(&0.0), "light load: some slice must stay separated");
            }
        }
    }

    #[test]
    fn qp_matches_exact_on_diagonal_problem() {
        let k = [1.2e8, 0.7e8, 0.9e8];
        let e = [3e-6, 0.0, 9e-6];
        let w = 2500.0;
        let ex = solve_exact(&k, &e, w);
        let c: Vec<Vec<f64>> = (0..3).map(|i| (0..3).map(|j| if i == j { 1.0 / k[i] } else { 0.0 }).collect()).collect();
        let qp = solve_qp(&c, &e, w);
        assert!(qp.solved);
        assert!(((qp.approach_m - ex.approach_m) / ex.approach_m).abs() < 1e-9, "{} {}", qp.approach_m, ex.approach_m);
        for j in 0..3 {
            assert!((qp.loads_n[j] - ex.loads_n[j]).abs() < 1e-9 * w);
        }
    }
}
