//! Periodic steady state: fixed-step RK4 over one mesh period, the monodromy matrix of the
//! linear formulation, shooting for the separation formulation, and the output pass.

use super::excitation::KinematicError;
use super::system::{Coefs, Forces, Params, Stage, Step};
use super::{SolveMethod, SteadyStatus};
use nalgebra::{SMatrix, SVector};

type M6 = SMatrix<f64, 6, 6>;
type V6 = SVector<f64, 6>;

/// One classical RK4 step with the stage coefficients at t0 (`sa`), t0 + h/2 (`sm`) and
/// t0 + h (`sb`), all one-sided limits inside the step.
#[inline(always)]
fn rk4<S, const N: usize>(y: &[f64; N], h: f64, sa: &S, sm: &S, sb: &S, f: &impl Fn(&S, &[f64; N]) -> [f64; N]) -> [f64; N] {
    let axpy = |a: f64, k: &[f64; N]| -> [f64; N] {
        let mut o = *y;
        for i in 0..N {
            o[i] += a * k[i];
        }
        o
    };
    let k1 = f(sa, y);
    let k2 = f(sm, &axpy(0.5 * h, &k1));
    let k3 = f(sm, &axpy(0.5 * h, &k2));
    let k4 = f(sb, &axpy(h, &k3));
    let mut o = *y;
    let h6 = h / 6.0;
    for i in 0..N {
        o[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
    o
}

/// Stage coefficients of every step (t0, midpoint, end), evaluated once per solve.
/// The end stage of a step is reused as the start of the next one when both steps have
/// the same contact flags and pitch sides (no jump at the boundary).
pub(crate) fn stages(co: &Coefs, steps: &[Step]) -> Vec<[Stage; 3]> {
    let mut out: Vec<[Stage; 3]> = Vec::with_capacity(steps.len());
    for (j, s) in steps.iter().enumerate() {
        let start = match (j.checked_sub(1).map(|i| &steps[i]), out.last()) {
            (Some(prev), Some(last)) if prev.contact == s.contact && prev.side == s.side => last[2],
            _ => co.stage(s, s.t0),
        };
        out.push([start, co.stage(s, s.t0 + 0.5 * s.h), co.stage(s, s.t0 + s.h)]);
    }
    out
}

/// The stages of `st` with the damping of `co`'s formulation (c_i = ρ_c k_c for separation).
pub(crate) fn with_formulation(co: &Coefs, st: &[[Stage; 3]]) -> Vec<[Stage; 3]> {
    let rho = co.p.rho_c;
    let sep = co.formulation == super::Formulation::Separation;
    st.iter()
        .map(|s3| {
            s3.map(|mut s| {
                for c in s.pair.iter_mut() {
                    c.c = rho * if sep { c.k_c } else { c.k_eff };
                }
                s
            })
        })
        .collect()
}

const NC: usize = 7;

/// Monodromy of the linear 6-state subsystem z = (u, x_p, x_g, u̇, ẋ_p, ẋ_g):
/// integrates Φ (6 columns, Φ(0) = I) and the particular response p for a₀ = 1 from
/// z = 0 (7th column) over one period. Returns (Φ(T), p(T)).
pub(crate) fn monodromy(p: &Params, steps: &[Step], st: &[[Stage; 3]]) -> (M6, V6) {
    let mut m = [0.0; 6 * NC];
    for i in 0..6 {
        m[i * NC + i] = 1.0;
    }
    let f = |s: &Stage, y: &[f64; 6 * NC]| -> [f64; 6 * NC] {
        let mut d = [0.0; 6 * NC];
        for c in 0..NC {
            let delta = y[c] + y[NC + c] - y[2 * NC + c];
            let dd = y[3 * NC + c] + y[4 * NC + c] - y[5 * NC + c];
            let sn = s.ks * delta + s.cs * dd;
            d[c] = y[3 * NC + c];
            d[NC + c] = y[4 * NC + c];
            d[2 * NC + c] = y[5 * NC + c];
            d[3 * NC + c] = -s.ku * delta - s.cu * dd;
            d[4 * NC + c] = -(p.kpx * y[NC + c] + p.cpx * y[4 * NC + c] + sn) * p.inv_mp;
            d[5 * NC + c] = (sn - p.kgx * y[2 * NC + c] - p.cgx * y[5 * NC + c]) * p.inv_mg;
        }
        d[3 * NC + 6] += 1.0;
        d
    };
    for (step, s) in steps.iter().zip(st) {
        m = rk4(&m, step.h, &s[0], &s[1], &s[2], &f);
    }
    let phi = M6::from_fn(|r, c| m[r * NC + c]);
    let part = V6::from_fn(|r, _| m[r * NC + 6]);
    (phi, part)
}

/// Sums of the pair forces needed by the equations of motion.
struct Sums {
    sn: f64,
    sf: f64,
    sfxp: f64,
    sfxg: f64,
    /// Σ F_i (X_pi/r_bp − X_gi/r_bg), integrand of M̄.
    mterm: f64,
    /// Σ |F_i v_si|, friction power.
    power: f64,
}

fn sums(p: &Params, s: &Stage, fo: &Forces) -> Sums {
    let mut o = Sums { sn: 0.0, sf: 0.0, sfxp: 0.0, sfxg: 0.0, mterm: 0.0, power: 0.0 };
    for i in 0..2 {
        let c = &s.pair[i];
        if !c.active {
            continue;
        }
        o.sn += fo.n[i];
        o.sf += fo.f[i];
        o.sfxp += fo.f[i] * c.xp;
        o.sfxg += fo.f[i] * c.xg;
        o.mterm += fo.f[i] * (c.xp / p.rbp - c.xg / p.rbg);
        o.power += (fo.f[i] * c.vs).abs();
    }
    o
}

#[inline(always)]
fn z_deriv(p: &Params, z: &[f64], a0: f64, q: &Sums, d: &mut [f64]) {
    d[0] = z[3];
    d[1] = z[4];
    d[2] = z[5];
    d[3] = a0 - p.inv_me * q.sn - p.rbp_over_jp * q.sfxp - p.rbg_over_jg * q.sfxg;
    d[4] = -(p.kpx * z[1] + p.cpx * z[4] + q.sn) * p.inv_mp;
    d[5] = (q.sn - p.kgx * z[2] - p.cgx * z[5]) * p.inv_mg;
}

/// Period map of the (possibly nonlinear) 6-state subsystem with forcing a₀:
/// returns z(T) and M̄ = ⟨ΣF_i (X_pi/r_bp − X_gi/r_bg)⟩ over the period.
pub(crate) fn period_map(co: &Coefs, steps: &[Step], st: &[[Stage; 3]], z0: &[f64; 6], a0: f64) -> ([f64; 6], f64) {
    let p = co.p;
    let f = |s: &Stage, y: &[f64; 7]| -> [f64; 7] {
        let delta = y[0] + y[1] - y[2];
        let dd = y[3] + y[4] - y[5];
        let fo = co.forces(s, delta, dd);
        let q = sums(p, s, &fo);
        let mut d = [0.0; 7];
        z_deriv(p, y, a0, &q, &mut d);
        d[6] = q.mterm;
        d
    };
    let mut y = [z0[0], z0[1], z0[2], z0[3], z0[4], z0[5], 0.0];
    for (step, s) in steps.iter().zip(st) {
        y = rk4(&y, step.h, &s[0], &s[1], &s[2], &f);
    }
    ([y[0], y[1], y[2], y[3], y[4], y[5]], y[6] / p.period)
}

/// Stage coefficients with the kinematic error ε_i, ε̇_i of the pairs at the stage time.
#[derive(Clone, Copy)]
pub(crate) struct XStage<'a> {
    pub s: &'a Stage,
    pub e: [f64; 2],
    pub de: [f64; 2],
}

/// The three stages of a step within mesh cycle `cycle`, with ε.
#[inline(always)]
fn xstages<'a>(ke: &KinematicError, cycle: usize, j: usize, s: &'a [Stage; 3]) -> [XStage<'a>; 3] {
    let x = |k: usize| {
        let (e, de) = ke.at_step(cycle, j, k);
        XStage { s: &s[k], e, de }
    };
    [x(0), x(1), x(2)]
}

/// Map over the excitation period (`ke.cycles` mesh cycles) of the 6-state subsystem with
/// forcing a₀ and the kinematic error: returns z(P t_c) and the mean of
/// ΣF_i (X_pi/r_bp − X_gi/r_bg) over the P cycles.
pub(crate) fn excited_map(co: &Coefs, steps: &[Step], st: &[[Stage; 3]], ke: &KinematicError, z0: &[f64; 6], a0: f64) -> ([f64; 6], f64) {
    let p = co.p;
    let f = |x: &XStage, y: &[f64; 7]| -> [f64; 7] {
        let delta = y[0] + y[1] - y[2];
        let dd = y[3] + y[4] - y[5];
        let fo = co.forces_ex(x.s, delta, dd, &x.e, &x.de);
        let q = sums(p, x.s, &fo);
        let mut d = [0.0; 7];
        z_deriv(p, y, a0, &q, &mut d);
        d[6] = q.mterm;
        d
    };
    let mut y = [z0[0], z0[1], z0[2], z0[3], z0[4], z0[5], 0.0];
    for c in 0..ke.cycles {
        for (j, (step, s)) in steps.iter().zip(st).enumerate() {
            let [xa, xm, xb] = xstages(ke, c, j, s);
            y = rk4(&y, step.h, &xa, &xm, &xb, &f);
        }
    }
    ([y[0], y[1], y[2], y[3], y[4], y[5]], y[6] / (p.period * ke.cycles as f64))
}

/// One output sample (right limits at a uniform output time).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample {
    pub z: [f64; 6],
    /// Particular OLOA response (y_p, ẏ_p, y_g, ẏ_g) from y(0) = 0.
    pub ypart: [f64; 4],
    /// OLOA transition matrices Φ_p, Φ_g (2×2 row-major each).
    pub phi: [f64; 8],
    pub forces: Forces,
    pub vs: [f64; 2],
    pub active: [bool; 2],
    pub n_static: [f64; 2],
    pub k_sum: f64,
}

/// Result of the output pass over one period.
pub(crate) struct Pass {
    pub samples: Vec<Sample>,
    /// Full state at T: z (0..6), y particular (6..10), Φ_y (10..18), quadratures (18..21).
    pub end: [f64; 21],
    /// Period integrals: ∫M-term, ∫Σ|F v_s|, ∫ΣF X_p.
    pub q: [f64; 3],
}

/// Integrates z from z0, the OLOA oscillators from rest together with their transition
/// matrices, and the quadratures, sampling at the uniform output times.
pub(crate) fn output_pass(co: &Coefs, steps: &[Step], st: &[[Stage; 3]], z0: &[f64; 6], a0: f64, n_out: usize) -> Pass {
    output_pass_ex(co, steps, st, &KinematicError::none(), z0, a0, n_out)
}

/// As [`output_pass`] over the `ke.cycles` mesh cycles of the excitation period, with the
/// kinematic error; `n_out` samples per mesh cycle.
pub(crate) fn output_pass_ex(
    co: &Coefs,
    steps: &[Step],
    st: &[[Stage; 3]],
    ke: &KinematicError,
    z0: &[f64; 6],
    a0: f64,
    n_out: usize,
) -> Pass {
    let p = co.p;
    let (wp, wg) = (p.kpy * p.inv_mpy, p.kgy * p.inv_mgy);
    let (dp, dg) = (p.cpy * p.inv_mpy, p.cgy * p.inv_mgy);
    let f = |x: &XStage, y: &[f64; 21]| -> [f64; 21] {
        let delta = y[0] + y[1] - y[2];
        let dd = y[3] + y[4] - y[5];
        let fo = co.forces_ex(x.s, delta, dd, &x.e, &x.de);
        let q = sums(p, x.s, &fo);
        let mut d = [0.0; 21];
        z_deriv(p, y, a0, &q, &mut d[..6]);
        d[6] = y[7];
        d[7] = (q.sf - p.kpy * y[6] - p.cpy * y[7]) * p.inv_mpy;
        d[8] = y[9];
        d[9] = (-q.sf - p.kgy * y[8] - p.cgy * y[9]) * p.inv_mgy;
        // Φ' = A Φ with A = [[0, 1], [−k/m, −c/m]], Φ row-major [a b; c d]
        d[10] = y[12];
        d[11] = y[13];
        d[12] = -wp * y[10] - dp * y[12];
        d[13] = -wp * y[11] - dp * y[13];
        d[14] = y[16];
        d[15] = y[17];
        d[16] = -wg * y[14] - dg * y[16];
        d[17] = -wg * y[15] - dg * y[17];
        d[18] = q.mterm;
        d[19] = q.power;
        d[20] = q.sfxp;
        d
    };
    let mut y = [0.0; 21];
    y[..6].copy_from_slice(z0);
    y[10] = 1.0;
    y[13] = 1.0;
    y[14] = 1.0;
    y[17] = 1.0;
    let mut samples = Vec::with_capacity(n_out * ke.cycles);
    for (c, (j, (step, s))) in (0..ke.cycles).flat_map(|c| steps.iter().zip(st).enumerate().map(move |x| (c, x))) {
        let [xa, xm, xb] = xstages(ke, c, j, s);
        if step.sample.is_some() {
            let sa = xa.s;
            let fo = co.forces_ex(sa, y[0] + y[1] - y[2], y[3] + y[4] - y[5], &xa.e, &xa.de);
            let mut z = [0.0; 6];
            z.copy_from_slice(&y[..6]);
            let mut ypart = [0.0; 4];
            ypart.copy_from_slice(&y[6..10]);
            let mut phi = [0.0; 8];
            phi.copy_from_slice(&y[10..18]);
            samples.push(Sample {
                z,
                ypart,
                phi,
                forces: fo,
                vs: [sa.pair[0].vs, sa.pair[1].vs],
                active: [sa.pair[0].active, sa.pair[1].active],
                n_static: [sa.pair[0].n_static, sa.pair[1].n_static],
                k_sum: sa.k_sum,
            });
        }
        y = rk4(&y, step.h, &xa, &xm, &xb, &f);
    }
    Pass { samples, end: y, q: [y[18], y[19], y[20]] }
}

/// Largest modulus of the eigenvalues (Floquet multipliers) of a 6×6 matrix.
pub(crate) fn max_multiplier(m: &M6) -> f64 {
    let ev = m.complex_eigenvalues();
    ev.iter().map(|c| c.norm()).fold(0.0, f64::max)
}

/// 1-norm condition number of a matrix from its inverse.
fn cond1(a: &M6, inv: &M6) -> f64 {
    let n1 = |m: &M6| (0..6).map(|c| m.column(c).abs().sum()).fold(0.0, f64::max);
    n1(a) * n1(inv)
}

/// Periodic solution of the linear subsystem for a₀ = 1: x0 = (I − Φ)⁻¹ p(T).
pub(crate) enum LinearStart {
    Ok { z0: [f64; 6], max_multiplier: f64 },
    Resonant { condition: f64 },
}

pub(crate) fn linear_start(phi: &M6, part: &V6, condition_limit: f64) -> LinearStart {
    let a = M6::identity() - phi;
    let inv = a.lu().try_inverse();
    let Some(inv) = inv else {
        return LinearStart::Resonant { condition: f64::INFINITY };
    };
    let condition = cond1(&a, &inv);
    if !condition.is_finite() || condition > condition_limit {
        return LinearStart::Resonant { condition };
    }
    let x = inv * part;
    let mut z0 = [0.0; 6];
    for i in 0..6 {
        z0[i] = x[i];
    }
    LinearStart::Ok { z0, max_multiplier: max_multiplier(phi) }
}

/// Outcome of the nonlinear steady-state search.
pub(crate) struct Shoot {
    pub z0: [f64; 6],
    pub a0: f64,
    pub status: SteadyStatus,
    pub method: SolveMethod,
    pub iterations: usize,
    pub max_multiplier: f64,
}

fn finite(z: &[f64; 6]) -> bool {
    z.iter().all(|v| v.is_finite())
}

/// A period map (z₀, a₀) ↦ (z(T), M̄).
pub(crate) type PeriodMap<'a> = dyn Fn(&[f64; 6], f64) -> ([f64; 6], f64) + 'a;

/// Finite-difference Jacobian of the period map at (z, a0) with base value pz.
fn fd_jacobian(p: &Params, map: &PeriodMap, z: &[f64; 6], pz: &[f64; 6], a0: f64) -> M6 {
    let (d0, om) = p.scales();
    let mut j = M6::zeros();
    for c in 0..6 {
        let scale = if c < 3 { d0 } else { d0 * om };
        let h = 1e-6 * scale + 1e-7 * z[c].abs();
        let mut zc = *z;
        zc[c] += h;
        let (pc, _) = map(&zc, a0);
        for r in 0..6 {
            j[(r, c)] = (pc[r] - pz[r]) / h;
        }
    }
    j
}

/// Relative periodicity defect ‖P(z) − z‖/‖z‖ (weighted norm).
fn defect(p: &Params, z: &[f64; 6], pz: &[f64; 6]) -> f64 {
    let mut r = [0.0; 6];
    for i in 0..6 {
        r[i] = pz[i] - z[i];
    }
    p.wnorm(&r) / p.wnorm(z).max(f64::MIN_POSITIVE)
}

/// Newton shooting on the period map with a finite-difference Jacobian, the forcing a₀
/// updated from M̄ at each iterate; falls back to long integration with a convergence check.
pub(crate) fn shoot(co: &Coefs, steps: &[Step], st: &[[Stage; 3]], z_start: [f64; 6], a0_start: f64) -> Shoot {
    shoot_map(co.p, &|z: &[f64; 6], a0: f64| period_map(co, steps, st, z, a0), z_start, a0_start, co.p.tol.integration_periods)
}

/// [`shoot`] on an arbitrary period map (e.g. over the excitation period); the fallback
/// integrates at most `max_periods` periods.
pub(crate) fn shoot_map(p: &Params, map: &PeriodMap, z_start: [f64; 6], a0_start: f64, max_periods: usize) -> Shoot {
    let tol = &p.tol;
    let mut z = z_start;
    let mut a0 = a0_start;
    for it in 0..tol.newton_iterations {
        let (pz, mbar) = map(&z, a0);
        if !finite(&pz) {
            break;
        }
        let res = defect(p, &z, &pz);
        let a0_new = p.a0_from_mbar(mbar);
        let jac = fd_jacobian(p, map, &z, &pz, a0);
        if res < tol.newton_tolerance && ((a0_new - a0) / a0).abs() < tol.forcing_tolerance {
            let mm = max_multiplier(&jac);
            if mm < 1.0 + tol.stability_margin {
                return Shoot {
                    z0: z,
                    a0,
                    status: SteadyStatus::Converged,
                    method: SolveMethod::Shooting,
                    iterations: it,
                    max_multiplier: mm,
                };
            }
            break; // an unstable periodic orbit: not the state the rig settles to
        }
        let a = jac - M6::identity();
        let r = V6::from_fn(|i, _| pz[i] - z[i]);
        let Some(dz) = a.lu().solve(&(-r)) else { break };
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..8 {
            let mut zt = z;
            for i in 0..6 {
                zt[i] += alpha * dz[i];
            }
            let (pzt, _) = map(&zt, a0);
            if finite(&pzt) && defect(p, &zt, &pzt) < res {
                z = zt;
                accepted = true;
                break;
            }
            alpha *= 0.5;
        }
        a0 = a0_new;
        if !accepted && res > tol.newton_tolerance {
            break;
        }
    }
    integrate_to_steady(p, map, z_start, a0_start, max_periods)
}

/// Fallback: integrate period after period until the periodicity defect is below
/// `integration_tolerance`
/// (at most `max_periods` periods).
fn integrate_to_steady(p: &Params, map: &PeriodMap, z_start: [f64; 6], a0_start: f64, max_periods: usize) -> Shoot {
    let mut z = z_start;
    let mut a0 = a0_start;
    let mut res = f64::INFINITY;
    for it in 0..max_periods {
        let (pz, mbar) = map(&z, a0);
        if !finite(&pz) {
            return Shoot {
                z0: z,
                a0,
                status: SteadyStatus::NonFinite,
                method: SolveMethod::Integration,
                iterations: it,
                max_multiplier: f64::NAN,
            };
        }
        res = defect(p, &z, &pz);
        z = pz;
        a0 = p.a0_from_mbar(mbar);
        if res < p.tol.integration_tolerance {
            let (pz2, _) = map(&z, a0);
            let jac = fd_jacobian(p, map, &z, &pz2, a0);
            return Shoot {
                z0: z,
                a0,
                status: SteadyStatus::Converged,
                method: SolveMethod::Integration,
                iterations: it + 1,
                max_multiplier: max_multiplier(&jac),
            };
        }
    }
    Shoot {
        z0: z,
        a0,
        status: SteadyStatus::NoPeriodicSolution { residual: res },
        method: SolveMethod::Integration,
        iterations: max_periods,
        max_multiplier: f64::NAN,
    }
}
