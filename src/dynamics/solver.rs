//! Periodic steady state: fixed-step RK4 over one mesh period, the monodromy matrix of the
//! linear formulation, shooting for the separation formulation, and the output pass.
//!
//! State sizes are const generics: the LOA subsystem has `N` = 6 states (u, x_p, x_g and
//! their rates) or 10 with the housing DOFs (x_hp, x_hg after x_g, rates in the same
//! order); each gear's OLOA chain has `Y` = 2 states (y, ẏ) or 4 (y, ẏ, y_h, ẏ_h). Without
//! housing every expression is the one of the 6-DOF model, term for term.

use super::excitation::KinematicError;
pub(crate) use super::stages::{stages, with_formulation};
use super::system::{Coefs, Forces, Params, Stage, Step, SLOTS};
use super::{SolveMethod, SteadyStatus};
use nalgebra::{DMatrix, SMatrix, SVector};

/// A state the RK4 integrator combines element by element (f64 and nested fixed arrays
/// and pairs of them).
pub(crate) trait RkState: Copy {
    /// self + a k.
    fn axpy(&self, a: f64, k: &Self) -> Self;
    /// self + h6 (k1 + 2 (k2 + k3) + k4).
    fn rk_sum(&self, h6: f64, k: [&Self; 4]) -> Self;
}

impl RkState for f64 {
    #[inline(always)]
    fn axpy(&self, a: f64, k: &Self) -> Self {
        self + a * k
    }
    #[inline(always)]
    fn rk_sum(&self, h6: f64, k: [&Self; 4]) -> Self {
        self + h6 * (k[0] + 2.0 * (k[1] + k[2]) + k[3])
    }
}

impl<T: RkState, const M: usize> RkState for [T; M] {
    #[inline(always)]
    fn axpy(&self, a: f64, k: &Self) -> Self {
        let mut o = *self;
        for i in 0..M {
            o[i] = self[i].axpy(a, &k[i]);
        }
        o
    }
    #[inline(always)]
    fn rk_sum(&self, h6: f64, k: [&Self; 4]) -> Self {
        let mut o = *self;
        for i in 0..M {
            o[i] = self[i].rk_sum(h6, [&k[0][i], &k[1][i], &k[2][i], &k[3][i]]);
        }
        o
    }
}

impl<A: RkState, B: RkState> RkState for (A, B) {
    #[inline(always)]
    fn axpy(&self, a: f64, k: &Self) -> Self {
        (self.0.axpy(a, &k.0), self.1.axpy(a, &k.1))
    }
    #[inline(always)]
    fn rk_sum(&self, h6: f64, k: [&Self; 4]) -> Self {
        (self.0.rk_sum(h6, [&k[0].0, &k[1].0, &k[2].0, &k[3].0]), self.1.rk_sum(h6, [&k[0].1, &k[1].1, &k[2].1, &k[3].1]))
    }
}

/// One classical RK4 step with the stage coefficients at t0 (`sa`), t0 + h/2 (`sm`) and
/// t0 + h (`sb`), all one-sided limits inside the step.
#[inline(always)]
pub(crate) fn rk4<S, Y: RkState>(y: &Y, h: f64, sa: &S, sm: &S, sb: &S, f: &impl Fn(&S, &Y) -> Y) -> Y {
    let k1 = f(sa, y);
    let k2 = f(sm, &y.axpy(0.5 * h, &k1));
    let k3 = f(sm, &y.axpy(0.5 * h, &k2));
    let k4 = f(sb, &y.axpy(h, &k3));
    y.rk_sum(h / 6.0, [&k1, &k2, &k3, &k4])
}

/// Right-hand side of the LOA subsystem (docs/model.md, eqs. 6–7 and "Housing"): q̇ = v,
/// ü = `u_acc`, and the support rows for ΣN = `sn`:
/// m_p ẍ_p = −k_px (x_p − x_hp) − c_px (ẋ_p − ẋ_hp) − ΣN, m_g ẍ_g = ΣN − k_gx (x_g − x_hg) − …,
/// m_hp ẍ_hp = k_px (x_p − x_hp) + c_px (ẋ_p − ẋ_hp) − k_hp x_hp − c_hp ẋ_hp, likewise for
/// the gear; x_h ≡ 0 without housing (N = 6).
#[inline(always)]
fn loa_rhs<const N: usize>(p: &Params, z: &[f64; N], sn: f64, u_acc: f64) -> [f64; N] {
    let mut d = [0.0; N];
    let h = N / 2;
    d[..h].copy_from_slice(&z[h..]);
    d[h] = u_acc;
    if let Some(b) = &p.beam {
        super::beam::dynamic::loa_acc(b, z, sn, &mut d);
        return d;
    }
    match &p.housing {
        Some(hs) if N == 10 => {
            let fp = p.kpx * (z[1] - z[3]) + p.cpx * (z[6] - z[8]);
            let fg = p.kgx * (z[2] - z[4]) + p.cgx * (z[7] - z[9]);
            d[6] = -(fp + sn) * p.inv_mp;
            d[7] = (sn - fg) * p.inv_mg;
            d[8] = (fp - hs.k[0] * z[3] - hs.c[0] * z[8]) * hs.inv_m[0];
            d[9] = (fg - hs.k[2] * z[4] - hs.c[2] * z[9]) * hs.inv_m[2];
        }
        _ => {
            d[4] = -(p.kpx * z[1] + p.cpx * z[4] + sn) * p.inv_mp;
            d[5] = (sn - p.kgx * z[2] - p.cgx * z[5]) * p.inv_mg;
        }
    }
    d
}

/// (k, c, 1/m) of gear `g`'s OLOA support (0 pinion, 1 gear) and of its housing mount.
#[inline(always)]
pub(crate) fn oloa_coef(p: &Params, g: usize) -> ([f64; 3], [f64; 3]) {
    let s = if g == 0 { [p.kpy, p.cpy, p.inv_mpy] } else { [p.kgy, p.cgy, p.inv_mgy] };
    let h = p.housing.map_or([0.0; 3], |h| [h.k[2 * g + 1], h.c[2 * g + 1], h.inv_m[2 * g + 1]]);
    (s, h)
}

/// Right-hand side of gear `g`'s OLOA chain driven by the force `f` on the gear (eqs. 8–9):
/// Y = 2, (y, ẏ): m ÿ = f − k y − c ẏ; Y = 4, (y, ẏ, y_h, ẏ_h): the gear on k, c to the
/// housing mass m_h on k_h, c_h to ground.
#[inline(always)]
pub(crate) fn oloa_rhs<const Y: usize>(p: &Params, g: usize, y: &[f64; Y], f: f64) -> [f64; Y] {
    if let Some(b) = &p.beam {
        return super::beam::dynamic::oloa_rhs(b, g, y, f);
    }
    let ([k, c, im], [kh, ch, imh]) = oloa_coef(p, g);
    let mut d = [0.0; Y];
    d[0] = y[1];
    if Y == 4 {
        let fb = k * (y[0] - y[2]) + c * (y[1] - y[3]);
        d[1] = (f - fb) * im;
        d[2] = y[3];
        d[3] = (fb - kh * y[2] - ch * y[3]) * imh;
    } else {
        d[1] = (f - k * y[0] - c * y[1]) * im;
    }
    d
}

/// Free response of gear `g`'s OLOA chain (a column of its transition matrix).
#[inline(always)]
fn oloa_free<const Y: usize>(p: &Params, g: usize, y: &[f64; Y]) -> [f64; Y] {
    if Y == 2 && p.beam.is_none() {
        let ([k, c, im], _) = oloa_coef(p, g);
        let (w, dmp) = (k * im, c * im);
        let mut d = [0.0; Y];
        d[0] = y[1];
        d[1] = -w * y[0] - dmp * y[1];
        d
    } else {
        oloa_rhs(p, g, y, 0.0)
    }
}

/// Force into the supporting structure per gear along the LOA (pinion, gear), on the
/// gear body's sign convention: −k x − c ẋ of the bearing (no housing) or
/// F_gnd = −k_h x_h − c_h ẋ_h of the housing mount.
#[inline(always)]
pub(crate) fn loa_support_forces<const N: usize>(p: &Params, z: &[f64; N]) -> (f64, f64) {
    if let Some(b) = &p.beam {
        return super::beam::dynamic::loa_forces(b, z);
    }
    match &p.housing {
        Some(h) if N == 10 => (-h.c[0] * z[8] - h.k[0] * z[3], -h.c[2] * z[9] - h.k[2] * z[4]),
        _ => (-p.cpx * z[4] - p.kpx * z[1], -p.cgx * z[5] - p.kgx * z[2]),
    }
}

/// As [`loa_support_forces`] off the LOA for gear `g`'s chain state.
#[inline(always)]
pub(crate) fn oloa_support_force<const Y: usize>(p: &Params, g: usize, y: &[f64; Y]) -> f64 {
    if let Some(b) = &p.beam {
        return super::beam::dynamic::oloa_force(b, g, y);
    }
    let ([k, c, _], [kh, ch, _]) = oloa_coef(p, g);
    if Y == 4 {
        -ch * y[3] - kh * y[2]
    } else {
        -c * y[1] - k * y[0]
    }
}

/// Monodromy of the linear LOA subsystem (N states): integrates Φ (N columns, Φ(0) = I)
/// and the particular response p for a₀ = 1 from z = 0 over one period, as one flat
/// row-major N × (N + 1) block (`NN` = N (N + 1): the layout the RK4 loop vectorises).
/// Returns (Φ(T), p(T)).
pub(crate) fn monodromy<const N: usize, const NN: usize>(
    p: &Params,
    steps: &[Step],
    st: &[[Stage; 3]],
) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
    assert_eq!(NN, N * (N + 1), "monodromy block size");
    if N == 6 {
        let (phi, part) = monodromy6(p, steps, st);
        return (SMatrix::from_column_slice(phi.as_slice()), SVector::from_column_slice(part.as_slice()));
    }
    if let Some(b) = &p.beam {
        let m = super::beam::dynamic::monodromy::<N, NN>(p, b, steps, st);
        return (SMatrix::from_fn(|r, c| m[r * (N + 1) + c]), SVector::from_fn(|r, _| m[r * (N + 1) + N]));
    }
    monodromy_columns::<N, NN>(p, steps, st)
}

/// The monodromy block integrated column by column through [`loa_rhs`] (any N).
fn monodromy_columns<const N: usize, const NN: usize>(
    p: &Params,
    steps: &[Step],
    st: &[[Stage; 3]],
) -> (SMatrix<f64, N, N>, SVector<f64, N>) {
    let (h, nc) = (N / 2, N + 1);
    let f = |s: &Stage, y: &[f64; NN]| -> [f64; NN] {
        let mut d = [0.0; NN];
        for c in 0..nc {
            let z: [f64; N] = std::array::from_fn(|r| y[r * nc + c]);
            let delta = z[0] + z[1] - z[2];
            let dd = z[h] + z[h + 1] - z[h + 2];
            let sn = s.ks * delta + s.cs * dd;
            let mut ua = -s.ku * delta - s.cu * dd;
            if c == N {
                ua += 1.0;
            }
            for (r, v) in loa_rhs(p, &z, sn, ua).into_iter().enumerate() {
                d[r * nc + c] = v;
            }
        }
        d
    };
    let mut m = [0.0; NN];
    for i in 0..N {
        m[i * nc + i] = 1.0;
    }
    for (step, s) in steps.iter().zip(st) {
        m = rk4(&m, step.h, &s[0], &s[1], &s[2], &f);
    }
    (SMatrix::from_fn(|r, c| m[r * nc + c]), SVector::from_fn(|r, _| m[r * nc + N]))
}

/// The 6-state monodromy (no housing) with every row written across the 7 columns, so the
/// column loop vectorises (about 3× faster than [`monodromy_columns`], measured at 300 rpm);
/// the expressions are those of [`loa_rhs`] for N = 6, term for term (unit test).
fn monodromy6(p: &Params, steps: &[Step], st: &[[Stage; 3]]) -> (SMatrix<f64, 6, 6>, SVector<f64, 6>) {
    const NC: usize = 7;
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
    (SMatrix::from_fn(|r, c| m[r * NC + c]), SVector::from_fn(|r, _| m[r * NC + 6]))
}

/// Test hook: the beam layout's row-major monodromy against the generic column-wise one
/// (largest relative difference).
#[cfg(test)]
pub(crate) fn beam_monodromy_difference<const N: usize, const NN: usize>(p: &Params, steps: &[Step], st: &[[Stage; 3]]) -> f64 {
    let (a, b) = monodromy::<N, NN>(p, steps, st);
    let (c, d) = monodromy_columns::<N, NN>(p, steps, st);
    let scale = a.amax().max(b.amax());
    ((a - c).amax().max((b - d).amax())) / scale
}

/// Test hook: the generic column-wise monodromy equals the 6-state one bit for bit.
#[cfg(test)]
pub(crate) fn monodromy_paths_agree(p: &Params, steps: &[Step], st: &[[Stage; 3]]) -> bool {
    let (a, b) = monodromy6(p, steps, st);
    let (c, d) = monodromy_columns::<6, 42>(p, steps, st);
    a.as_slice() == c.as_slice() && b.as_slice() == d.as_slice()
}

/// The linear formulation over one mesh period, per unit forcing a₀ = 1 (docs/model.md,
/// "Solution"): the RK4 steps, the stage coefficients, the monodromy Φ(T) and the periodic
/// start z_unit = (I − Φ)⁻¹ p(T) with its largest Floquet multiplier. Every steady state
/// (plain, excited, power balance) starts here.
pub(crate) struct LinearPeriod<'a, const N: usize> {
    pub steps: Vec<Step>,
    pub lin: Coefs<'a>,
    pub st: Vec<[Stage; 3]>,
    pub phi: SMatrix<f64, N, N>,
    pub z_unit: [f64; N],
    pub mult: f64,
}

impl<'a, const N: usize> LinearPeriod<'a, N> {
    /// Steps, stages and monodromy of `p` with `mesh` and `friction`; Err((status, number
    /// of steps)) when I − Φ is singular or ill-conditioned ([`SteadyStatus::Resonant`]).
    pub fn new<const NN: usize>(
        p: &'a Params,
        mesh: &'a crate::contact::MeshStiffnessProfile,
        friction: &'a crate::dynamics::friction::FrictionModel,
        max_omega_h: f64,
    ) -> Result<Self, (SteadyStatus, usize)> {
        use crate::dynamics::friction::FrictionModel as F;
        let steps = super::system::build_steps(p, p.samples_per_cycle, max_omega_h);
        let load_dependent = matches!(friction, F::BenedictKelley { .. } | F::XuKahraman { .. });
        let lin = Coefs { p, mesh, friction, formulation: super::Formulation::Linear, load_dependent };
        let st = stages(&lin, &steps);
        let (phi, part) = monodromy::<N, NN>(p, &steps, &st);
        match linear_start(&phi, &part, p.tol.condition_limit) {
            LinearStart::Ok { z0, max_multiplier } => Ok(LinearPeriod { steps, lin, st, phi, z_unit: z0, mult: max_multiplier }),
            LinearStart::Resonant { condition } => Err((SteadyStatus::Resonant { condition }, steps.len())),
        }
    }

    /// Hands the stage table back for the next solve on this thread (what is left of the
    /// period is dropped).
    pub fn recycle(self) {
        super::stages::recycle_stage_table(self.st);
    }

    /// Status of the linear periodic solution: unstable when a Floquet multiplier is ≥ 1.
    pub fn status(&self) -> SteadyStatus {
        if self.mult >= 1.0 {
            SteadyStatus::Unstable { max_multiplier: self.mult }
        } else {
            SteadyStatus::Converged
        }
    }

    /// The coefficients and stages of the separation formulation on the same steps.
    pub fn separation(&self) -> (Coefs<'a>, Vec<[Stage; 3]>) {
        let sep = Coefs { formulation: super::Formulation::Separation, ..self.lin };
        let st = with_formulation(&sep, &self.st);
        (sep, st)
    }
}

/// Sums of the pair forces needed by the equations of motion.
pub(crate) struct Sums {
    pub sn: f64,
    pub sf: f64,
    pub sfxp: f64,
    pub sfxg: f64,
    /// Σ F_i (X_pi/r_bp − X_gi/r_bg), integrand of M̄.
    pub mterm: f64,
    /// Σ |F_i v_si|, friction power.
    pub power: f64,
}

pub(crate) fn sums(p: &Params, s: &Stage, fo: &Forces) -> Sums {
    let mut o = Sums { sn: 0.0, sf: 0.0, sfxp: 0.0, sfxg: 0.0, mterm: 0.0, power: 0.0 };
    for i in 0..SLOTS {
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

/// Right-hand side of the LOA subsystem with the pair forces of the formulation.
#[inline(always)]
pub(crate) fn z_deriv<const N: usize>(p: &Params, z: &[f64; N], a0: f64, q: &Sums) -> [f64; N] {
    let ua = a0 - p.inv_me * q.sn - p.rbp_over_jp * q.sfxp - p.rbg_over_jg * q.sfxg;
    loa_rhs(p, z, q.sn, ua)
}

/// (δ, δ̇) of an LOA state.
#[inline(always)]
pub(crate) fn dte<const N: usize>(z: &[f64; N]) -> (f64, f64) {
    let h = N / 2;
    (z[0] + z[1] - z[2], z[h] + z[h + 1] - z[h + 2])
}

/// Period map of the (possibly nonlinear) LOA subsystem with forcing a₀:
/// returns z(T) and M̄ = ⟨ΣF_i (X_pi/r_bp − X_gi/r_bg)⟩ over the period.
pub(crate) fn period_map<const N: usize>(co: &Coefs, steps: &[Step], st: &[[Stage; 3]], z0: &[f64; N], a0: f64) -> ([f64; N], f64) {
    let p = co.p;
    let f = |s: &Stage, y: &([f64; N], f64)| -> ([f64; N], f64) {
        let (delta, dd) = dte(&y.0);
        let fo = co.forces(s, delta, dd);
        let q = sums(p, s, &fo);
        (z_deriv(p, &y.0, a0, &q), q.mterm)
    };
    let mut y = (*z0, 0.0);
    for (step, s) in steps.iter().zip(st) {
        y = rk4(&y, step.h, &s[0], &s[1], &s[2], &f);
    }
    (y.0, y.1 / p.period)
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
pub(crate) fn xstages<'a>(ke: &KinematicError, cycle: usize, j: usize, s: &'a [Stage; 3]) -> [XStage<'a>; 3] {
    let x = |k: usize| {
        let (e, de) = ke.at_step(cycle, j, k);
        XStage { s: &s[k], e, de }
    };
    [x(0), x(1), x(2)]
}

/// Map over the excitation period (`ke.cycles` mesh cycles) of the LOA subsystem with
/// forcing a₀ and the kinematic error: returns z(P t_c) and the mean of
/// ΣF_i (X_pi/r_bp − X_gi/r_bg) over the P cycles.
pub(crate) fn excited_map<const N: usize>(
    co: &Coefs,
    steps: &[Step],
    st: &[[Stage; 3]],
    ke: &KinematicError,
    z0: &[f64; N],
    a0: f64,
) -> ([f64; N], f64) {
    let p = co.p;
    let f = |x: &XStage, y: &([f64; N], f64)| -> ([f64; N], f64) {
        let (delta, dd) = dte(&y.0);
        let fo = co.forces_ex(x.s, delta, dd, &x.e, &x.de);
        let q = sums(p, x.s, &fo);
        (z_deriv(p, &y.0, a0, &q), q.mterm)
    };
    let mut y = (*z0, 0.0);
    for c in 0..ke.cycles {
        for (j, (step, s)) in steps.iter().zip(st).enumerate() {
            let [xa, xm, xb] = xstages(ke, c, j, s);
            y = rk4(&y, step.h, &xa, &xm, &xb, &f);
        }
    }
    (y.0, y.1 / (p.period * ke.cycles as f64))
}

/// OLOA chains of both gears: particular response from rest, and the transition matrices
/// (columns: free responses from the unit states).
pub(crate) type Oloa<const Y: usize> = ([[f64; Y]; 2], [[[f64; Y]; Y]; 2]);

/// One output sample (right limits at a uniform output time).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Sample<const N: usize, const Y: usize> {
    pub z: [f64; N],
    /// Particular OLOA response of each gear's chain from rest, and the chains' transition
    /// matrices Φ_y(t) (column-major).
    pub y: Oloa<Y>,
    pub forces: Forces,
    pub vs: [f64; SLOTS],
    pub active: [bool; SLOTS],
    pub n_static: [f64; SLOTS],
    pub k_sum: f64,
}

/// Result of the output pass over one period.
pub(crate) struct Pass<const N: usize, const Y: usize> {
    pub samples: Vec<Sample<N, Y>>,
    /// State at the end: z, the OLOA particular responses and transition matrices.
    pub end: ([f64; N], Oloa<Y>),
    /// Period integrals: ∫M-term, ∫Σ|F v_s|, ∫ΣF X_p.
    pub q: [f64; 3],
}

/// Integrates z from z0, the OLOA oscillators from rest together with their transition
/// matrices, and the quadratures, sampling at the uniform output times.
pub(crate) fn output_pass<const N: usize, const Y: usize>(
    co: &Coefs,
    steps: &[Step],
    st: &[[Stage; 3]],
    z0: &[f64; N],
    a0: f64,
    n_out: usize,
) -> Pass<N, Y> {
    output_pass_ex(co, steps, st, &KinematicError::none(), z0, a0, n_out)
}

type PassState<const N: usize, const Y: usize> = (([f64; N], [f64; 3]), Oloa<Y>);

/// As [`output_pass`] over the `ke.cycles` mesh cycles of the excitation period, with the
/// kinematic error; `n_out` samples per mesh cycle.
pub(crate) fn output_pass_ex<const N: usize, const Y: usize>(
    co: &Coefs,
    steps: &[Step],
    st: &[[Stage; 3]],
    ke: &KinematicError,
    z0: &[f64; N],
    a0: f64,
    n_out: usize,
) -> Pass<N, Y> {
    if co.p.beam.is_some() {
        // the same RK4, Φ_y by its step matrices (docs/shafts.md §5)
        return super::beam::pass::output_pass_ex(co, steps, st, ke, z0, a0, n_out);
    }
    output_pass_rk4(co, steps, st, ke, z0, a0, n_out)
}

/// [`output_pass_ex`] with Φ_y integrated column by column (any layout).
pub(crate) fn output_pass_rk4<const N: usize, const Y: usize>(
    co: &Coefs,
    steps: &[Step],
    st: &[[Stage; 3]],
    ke: &KinematicError,
    z0: &[f64; N],
    a0: f64,
    n_out: usize,
) -> Pass<N, Y> {
    let p = co.p;
    let f = |x: &XStage, y: &PassState<N, Y>| -> PassState<N, Y> {
        let (delta, dd) = dte(&y.0 .0);
        let fo = co.forces_ex(x.s, delta, dd, &x.e, &x.de);
        let q = sums(p, x.s, &fo);
        let (yp, phi) = &y.1;
        let dy = [oloa_rhs(p, 0, &yp[0], q.sf), oloa_rhs(p, 1, &yp[1], -q.sf)];
        let dphi = [phi[0].map(|c| oloa_free(p, 0, &c)), phi[1].map(|c| oloa_free(p, 1, &c))];
        ((z_deriv(p, &y.0 .0, a0, &q), [q.mterm, q.power, q.sfxp]), (dy, dphi))
    };
    let mut eye = [[0.0; Y]; Y];
    for (i, c) in eye.iter_mut().enumerate() {
        c[i] = 1.0;
    }
    let mut y: PassState<N, Y> = ((*z0, [0.0; 3]), ([[0.0; Y]; 2], [eye, eye]));
    let mut samples = Vec::with_capacity(n_out * ke.cycles);
    for (c, (j, (step, s))) in (0..ke.cycles).flat_map(|c| steps.iter().zip(st).enumerate().map(move |x| (c, x))) {
        let [xa, xm, xb] = xstages(ke, c, j, s);
        if step.sample.is_some() {
            let sa = xa.s;
            let (delta, dd) = dte(&y.0 .0);
            let fo = co.forces_ex(sa, delta, dd, &xa.e, &xa.de);
            samples.push(Sample {
                z: y.0 .0,
                y: y.1,
                forces: fo,
                vs: sa.pair.map(|c| c.vs),
                active: sa.pair.map(|c| c.active),
                n_static: sa.pair.map(|c| c.n_static),
                k_sum: sa.k_sum,
            });
        }
        y = rk4(&y, step.h, &xa, &xm, &xb, &f);
    }
    Pass { samples, end: (y.0 .0, y.1), q: y.0 .1 }
}

/// A dynamically sized copy (nalgebra's decompositions of generic static sizes need typenum bounds).
pub(crate) fn dynamic<const N: usize, const M: usize>(m: &SMatrix<f64, N, M>) -> DMatrix<f64> {
    DMatrix::from_column_slice(N, M, m.as_slice())
}

/// Largest modulus of the eigenvalues (Floquet multipliers) of a square matrix.
pub(crate) fn max_multiplier<const N: usize>(m: &SMatrix<f64, N, N>) -> f64 {
    let ev = dynamic(m).complex_eigenvalues();
    ev.iter().map(|c| c.norm()).fold(0.0, f64::max)
}

/// 1-norm condition number of a matrix from its inverse.
fn cond1<const N: usize>(a: &SMatrix<f64, N, N>, inv: &SMatrix<f64, N, N>) -> f64 {
    let n1 = |m: &SMatrix<f64, N, N>| (0..N).map(|c| m.column(c).abs().sum()).fold(0.0, f64::max);
    n1(a) * n1(inv)
}

/// Periodic solution of the linear subsystem for a₀ = 1: x0 = (I − Φ)⁻¹ p(T).
pub(crate) enum LinearStart<const N: usize> {
    Ok { z0: [f64; N], max_multiplier: f64 },
    Resonant { condition: f64 },
}

pub(crate) fn linear_start<const N: usize>(phi: &SMatrix<f64, N, N>, part: &SVector<f64, N>, condition_limit: f64) -> LinearStart<N> {
    let a = SMatrix::<f64, N, N>::identity() - phi;
    // nalgebra's LU needs a typenum dimension for static sizes: factor the dynamic copy
    let inv = dynamic(&a).lu().try_inverse().map(|m| SMatrix::<f64, N, N>::from_column_slice(m.as_slice()));
    let Some(inv) = inv else {
        return LinearStart::Resonant { condition: f64::INFINITY };
    };
    let condition = cond1(&a, &inv);
    if !condition.is_finite() || condition > condition_limit {
        return LinearStart::Resonant { condition };
    }
    let x = inv * part;
    let mut z0 = [0.0; N];
    for i in 0..N {
        z0[i] = x[i];
    }
    LinearStart::Ok { z0, max_multiplier: max_multiplier(phi) }
}

/// Outcome of the nonlinear steady-state search.
pub(crate) struct Shoot<const N: usize> {
    pub z0: [f64; N],
    pub a0: f64,
    pub status: SteadyStatus,
    pub method: SolveMethod,
    pub iterations: usize,
    pub max_multiplier: f64,
}

fn finite(z: &[f64]) -> bool {
    z.iter().all(|v| v.is_finite())
}

/// A period map (z₀, a₀) ↦ (z(T), M̄).
pub(crate) type PeriodMap<'a, const N: usize> = dyn Fn(&[f64; N], f64) -> ([f64; N], f64) + 'a;

/// Finite-difference Jacobian of the period map at (z, a0) with base value pz.
fn fd_jacobian<const N: usize>(p: &Params, map: &PeriodMap<N>, z: &[f64; N], pz: &[f64; N], a0: f64) -> SMatrix<f64, N, N> {
    let (d0, om) = p.scales();
    let mut j = SMatrix::<f64, N, N>::zeros();
    for c in 0..N {
        let scale = if c < N / 2 { d0 } else { d0 * om };
        let h = 1e-6 * scale + 1e-7 * z[c].abs();
        let mut zc = *z;
        zc[c] += h;
        let (pc, _) = map(&zc, a0);
        for r in 0..N {
            j[(r, c)] = (pc[r] - pz[r]) / h;
        }
    }
    j
}

/// Relative periodicity defect ‖P(z) − z‖/‖z‖ (weighted norm).
fn defect<const N: usize>(p: &Params, z: &[f64; N], pz: &[f64; N]) -> f64 {
    let mut r = [0.0; N];
    for i in 0..N {
        r[i] = pz[i] - z[i];
    }
    p.wnorm(&r) / p.wnorm(z).max(f64::MIN_POSITIVE)
}

/// Newton shooting on the period map with a finite-difference Jacobian, the forcing a₀
/// updated from M̄ at each iterate; falls back to long integration with a convergence check.
pub(crate) fn shoot<const N: usize>(co: &Coefs, steps: &[Step], st: &[[Stage; 3]], z_start: [f64; N], a0_start: f64) -> Shoot<N> {
    shoot_map(co.p, &|z: &[f64; N], a0: f64| period_map(co, steps, st, z, a0), z_start, a0_start, co.p.tol.integration_periods)
}

/// [`shoot`] on an arbitrary period map (e.g. over the excitation period); the fallback
/// integrates at most `max_periods` periods.
pub(crate) fn shoot_map<const N: usize>(p: &Params, map: &PeriodMap<N>, z_start: [f64; N], a0_start: f64, max_periods: usize) -> Shoot<N> {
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
        let a = jac - SMatrix::<f64, N, N>::identity();
        let r = SVector::<f64, N>::from_fn(|i, _| pz[i] - z[i]);
        let Some(dz) = dynamic(&a).lu().solve(&DMatrix::from_column_slice(N, 1, (-r).as_slice())) else { break };
        let mut alpha = 1.0;
        let mut accepted = false;
        for _ in 0..8 {
            let mut zt = z;
            for i in 0..N {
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
fn integrate_to_steady<const N: usize>(p: &Params, map: &PeriodMap<N>, z_start: [f64; N], a0_start: f64, max_periods: usize) -> Shoot<N> {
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

#[cfg(test)]
mod tests {
    use super::super::system::{build_steps, Coefs, Params};
    use super::super::{friction::FrictionModel, DynamicSettings, Formulation, OperatingPoint, Plant};

    #[test]
    fn the_6_state_monodromy_is_the_generic_one_bit_for_bit() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml");
        let c = crate::config::Config::load(&path).unwrap();
        let pair = &c.pair;
        let mesh =
            crate::contact::MeshStiffnessProfile::constant(4e8, pair.path_length_m, pair.base_pitch_m, 64, 45.0, pair.pinion.base_radius_m);
        let friction = FrictionModel::Coulomb { mu_avg: 0.04 };
        let plant = Plant::new(pair, &c.rig, &friction, &DynamicSettings { samples_per_mode_period: 0, ..DynamicSettings::default() });
        let op = OperatingPoint { torque_nm: 45.0, speed_rad_s: 500.0 };
        let p = Params::new(&plant, &mesh, &op).unwrap();
        let steps = build_steps(&p, p.samples_per_cycle, plant.settings.max_omega_h);
        let co = Coefs { p: &p, mesh: &mesh, friction: &friction, formulation: Formulation::Linear, load_dependent: false };
        let st = super::stages(&co, &steps);
        assert!(super::monodromy_paths_agree(&p, &steps, &st));
    }

    #[test]
    fn the_beam_monodromy_is_the_generic_one() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml");
        let c = crate::config::Config::load(&path).unwrap();
        let pair = &c.pair;
        let mesh =
            crate::contact::MeshStiffnessProfile::constant(4e8, pair.path_length_m, pair.base_pitch_m, 64, 45.0, pair.pinion.base_radius_m);
        let friction = FrictionModel::Coulomb { mu_avg: 0.04 };
        let plant = Plant::new(pair, &c.rig, &friction, &DynamicSettings::default());
        let p = Params::new(&plant, &mesh, &OperatingPoint { torque_nm: 45.0, speed_rad_s: 510.0 }).unwrap();
        assert_eq!(p.beam.map(|b| b.modes), Some(3), "the rig's beam layout: 3 modes per plane");
        let steps = build_steps(&p, p.samples_per_cycle, plant.settings.max_omega_h);
        let co = Coefs { p: &p, mesh: &mesh, friction: &friction, formulation: Formulation::Linear, load_dependent: false };
        let st = super::stages(&co, &steps);
        let d = super::beam_monodromy_difference::<18, 342>(&p, &steps, &st);
        assert!(d < 1e-12, "{d:e}");
    }
}
