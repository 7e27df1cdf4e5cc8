//! Building a [`DynamicSolution`] from the output pass of the periodic steady state: the
//! periodic OLOA chains y₀ = (I − Φ)⁻¹ y_T, the periodicity residual, the output series
//! (loads, displacements, bearing forces, seed eqs. 1–13) and their metrics.

use super::solver::{self, Pass};
use super::system::{Params, SLOTS};
use super::{DynamicSettings, DynamicSolution, Formulation, OperatingPoint, SolveMethod, SteadyStatus};
use crate::metrics::{DynamicMetrics, SignalStats};

/// Shared data for building a [`DynamicSolution`].
pub(super) struct Base<'a> {
    pub(super) p: &'a Params,
    pub(super) op: OperatingPoint,
    pub(super) settings: &'a DynamicSettings,
    pub(super) n_steps: usize,
    /// Mesh cycles covered by the output pass (the steady-state period).
    pub(super) pass_cycles: usize,
    /// Mesh cycles in the output series (a multiple of `pass_cycles`).
    pub(super) out_cycles: usize,
}

/// y₀ = (I − Φ)⁻¹ y_T for one 2×2 oscillator (None if singular).
fn periodic_2x2(phi: &[f64], yt: [f64; 2]) -> Option<[f64; 2]> {
    let (a, b, c, d) = (1.0 - phi[0], -phi[1], -phi[2], 1.0 - phi[3]);
    let det = a * d - b * c;
    let scale = (a.abs() + b.abs()) * (c.abs() + d.abs());
    if !(det.is_finite() && det.abs() > 1e-13 * scale) {
        return None;
    }
    Some([(d * yt[0] - b * yt[1]) / det, (-c * yt[0] + a * yt[1]) / det])
}

/// Periodic start y₀ = (I − Φ)⁻¹ y_T of one OLOA chain, Φ column-major (None if singular
/// or ill-conditioned beyond `condition_limit`).
fn periodic_chain<const Y: usize>(phi: &[[f64; Y]; Y], yt: [f64; Y], condition_limit: f64) -> Option<[f64; Y]> {
    if Y == 2 {
        let r = periodic_2x2(&[phi[0][0], phi[1][0], phi[0][1], phi[1][1]], [yt[0], yt[1]])?;
        let mut o = [0.0; Y];
        o[..2].copy_from_slice(&r);
        return Some(o);
    }
    let a = nalgebra::SMatrix::<f64, Y, Y>::from_fn(|r, c| f64::from(u8::from(r == c)) - phi[c][r]);
    let a = solver::dynamic(&a);
    let inv = a.clone().lu().try_inverse()?;
    let n1 = |m: &nalgebra::DMatrix<f64>| (0..Y).map(|c| m.column(c).abs().sum()).fold(0.0, f64::max);
    let condition = n1(&a) * n1(&inv);
    if condition.is_nan() || condition > condition_limit {
        return None;
    }
    let x = inv * nalgebra::DVector::from_column_slice(&yt);
    Some(std::array::from_fn(|i| x[i]))
}

/// Φ y with Φ column-major.
fn mat_y<const Y: usize>(phi: &[[f64; Y]; Y], y: [f64; Y]) -> [f64; Y] {
    let mut o = [0.0; Y];
    for (r, v) in o.iter_mut().enumerate() {
        *v = phi[0][r] * y[0];
        for c in 1..Y {
            *v += phi[c][r] * y[c];
        }
    }
    o
}

impl Base<'_> {
    pub(super) fn failed(&self, status: SteadyStatus, method: SolveMethod, iterations: usize, max_multiplier: f64) -> DynamicSolution {
        let p = self.p;
        DynamicSolution {
            status,
            formulation: self.settings.formulation,
            method,
            iterations,
            max_multiplier,
            operating: self.op,
            gear_torque_nm: f64::NAN,
            mesh_period_s: p.period,
            samples_per_cycle: p.samples_per_cycle,
            integration_steps_per_cycle: self.n_steps,
            time_s: vec![],
            dte_m: vec![],
            ste_m: vec![],
            normal_load_n: [vec![], vec![]],
            friction_force_n: [vec![], vec![]],
            mu: [vec![], vec![]],
            sliding_velocity_m_s: [vec![], vec![]],
            outer_normal_load_n: [vec![], vec![]],
            outer_friction_force_n: [vec![], vec![]],
            outer_mu: [vec![], vec![]],
            outer_sliding_velocity_m_s: [vec![], vec![]],
            normal_load_total_n: vec![],
            friction_force_total_n: vec![],
            x_pinion_m: vec![],
            x_gear_m: vec![],
            y_pinion_m: vec![],
            y_gear_m: vec![],
            bearing_pinion_loa_n: vec![],
            bearing_pinion_oloa_n: vec![],
            bearing_gear_loa_n: vec![],
            bearing_gear_oloa_n: vec![],
            mean_friction_torque_pinion_nm: f64::NAN,
            metrics: DynamicMetrics::nan(),
            periodic_residual: f64::NAN,
            contact_lost: false,
            contact_loss_fraction: f64::NAN,
        }
    }

    /// Builds the solution from an output pass started at `z0`; every load and displacement
    /// of the pass is multiplied by `scale` (the linear pass runs with a₀ = 1).
    #[allow(clippy::too_many_arguments)]
    pub(super) fn assemble<const N: usize, const Y: usize>(
        &self,
        pass: &Pass<N, Y>,
        z0: &[f64; N],
        scale: f64,
        mut status: SteadyStatus,
        method: SolveMethod,
        iterations: usize,
        max_multiplier: f64,
        formulation: Formulation,
    ) -> DynamicSolution {
        let p = self.p;
        let n = p.samples_per_cycle;
        let cycles = self.out_cycles / self.pass_cycles;
        let n_pass = n * self.pass_cycles;
        let t_pass = p.period * self.pass_cycles as f64;
        let (zend, (ypart, phiy)) = &pass.end;
        // periodic OLOA chains
        let yt = ypart.map(|y| y.map(|v| v * scale));
        let (y0p, y0g) =
            match (periodic_chain(&phiy[0], yt[0], p.tol.condition_limit), periodic_chain(&phiy[1], yt[1], p.tol.condition_limit)) {
                (Some(a), Some(b)) => (a, b),
                _ => return self.failed(SteadyStatus::Resonant { condition: f64::INFINITY }, method, iterations, max_multiplier),
            };
        let periodic_residual = periodic_residual(p, (zend, z0, scale), phiy, &yt, [y0p, y0g]);
        let total = n * self.out_cycles;
        let dt = p.period / n as f64;
        let (mut out, lost) = series_of(p, pass, scale, [y0p, y0g], total);
        if p.slots == 2 {
            // contact on A–D: no outer pairs (their series stay empty, not serialised)
            out.n[2..].iter_mut().chain(&mut out.f[2..]).chain(&mut out.mu[2..]).chain(&mut out.vs[2..]).for_each(Vec::clear);
        }
        if out.dte.len() != n_pass {
            return self.failed(SteadyStatus::NonFinite, method, iterations, max_multiplier);
        }
        let finite = out.dte.iter().chain(&out.bpy).chain(&out.bgy).all(|v| v.is_finite()) && periodic_residual.is_finite();
        if !finite {
            status = SteadyStatus::NonFinite;
        }
        let friction_power_w = pass.q[1] * scale / t_pass;
        let mbar = pass.q[0] * scale / t_pass;
        let metrics = metrics_of(p, &out, friction_power_w);
        out.tile(cycles);
        let time_s: Vec<f64> = (0..total).map(|j| j as f64 * dt).collect();
        DynamicSolution {
            status,
            formulation,
            method,
            iterations,
            max_multiplier,
            operating: self.op,
            gear_torque_nm: p.gear_torque(mbar),
            mesh_period_s: p.period,
            samples_per_cycle: n,
            integration_steps_per_cycle: self.n_steps,
            time_s,
            dte_m: out.dte,
            ste_m: out.ste,
            normal_load_n: two(&mut out.n, 0),
            friction_force_n: two(&mut out.f, 0),
            mu: two(&mut out.mu, 0),
            sliding_velocity_m_s: two(&mut out.vs, 0),
            outer_normal_load_n: two(&mut out.n, 2),
            outer_friction_force_n: two(&mut out.f, 2),
            outer_mu: two(&mut out.mu, 2),
            outer_sliding_velocity_m_s: two(&mut out.vs, 2),
            normal_load_total_n: out.sn,
            friction_force_total_n: out.sf,
            x_pinion_m: out.xp,
            x_gear_m: out.xg,
            y_pinion_m: out.yp,
            y_gear_m: out.yg,
            bearing_pinion_loa_n: out.bpx,
            bearing_pinion_oloa_n: out.bpy,
            bearing_gear_loa_n: out.bgx,
            bearing_gear_oloa_n: out.bgy,
            mean_friction_torque_pinion_nm: pass.q[2] * scale / t_pass,
            metrics,
            periodic_residual,
            contact_lost: lost > 0,
            contact_loss_fraction: lost as f64 / n_pass as f64,
        }
    }
}

/// Slots `from` and `from + 1` of a per-slot series, moved out.
fn two(v: &mut [Vec<f64>; SLOTS], from: usize) -> [Vec<f64>; 2] {
    [std::mem::take(&mut v[from]), std::mem::take(&mut v[from + 1])]
}

/// Periodicity residual of the full state over one output pass (positions in m,
/// velocities / (2π/t_c)): the LOA/torsional state `z` from `z0` to `zend` (both × `scale`)
/// and each OLOA chain from its periodic start y₀ to Φ y₀ + y_T.
fn periodic_residual<const N: usize, const Y: usize>(
    p: &Params,
    (zend, z0, scale): (&[f64; N], &[f64; N], f64),
    phiy: &[[[f64; Y]; Y]; 2],
    yt: &[[f64; Y]; 2],
    y0s: [[f64; Y]; 2],
) -> f64 {
    let (_, om) = p.scales();
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..N {
        let w = if i < N / 2 { 1.0 } else { 1.0 / (om * om) };
        num += w * (zend[i] - z0[i]).powi(2) * scale * scale;
        den += w * (z0[i] * scale).powi(2);
    }
    for (g, y0) in y0s.iter().enumerate() {
        let a = mat_y(&phiy[g], *y0);
        for i in 0..Y {
            // chain states alternate position, velocity
            let w = if i % 2 == 0 { 1.0 } else { 1.0 / (om * om) };
            num += w * (a[i] + yt[g][i] - y0[i]).powi(2);
            den += w * y0[i].powi(2);
        }
    }
    (num / den.max(f64::MIN_POSITIVE)).sqrt()
}

/// The output series of one pass (loads and displacements × `scale`, the OLOA chains
/// from their periodic starts `y0s`), and the number of samples with contact lost.
fn series_of<const N: usize, const Y: usize>(
    p: &Params,
    pass: &Pass<N, Y>,
    scale: f64,
    y0s: [[f64; Y]; 2],
    total: usize,
) -> (Series, usize) {
    let [y0p, y0g] = y0s;
    let mut out = Series::with_capacity(total);
    out.outer = p.slots > 2;
    let mut lost = 0usize;
    for s in pass.samples.iter() {
        let fo = &s.forces;
        let nn = fo.n.map(|v| v * scale);
        let ff = fo.f.map(|v| v * scale);
        let sn = if p.slots > 2 { nn.iter().sum() } else { nn[0] + nn[1] };
        let unloaded = (0..SLOTS).any(|i| s.active[i] && s.n_static[i] > 1e-6 * p.w && nn[i] <= 0.0);
        if sn <= 0.0 || unloaded {
            lost += 1;
        }
        let z = s.z.map(|v| v * scale);
        let (ypart, phiy) = &s.y;
        let chain = |g: usize, y0: [f64; Y]| {
            let mut y = mat_y(&phiy[g], y0);
            for (v, q) in y.iter_mut().zip(&ypart[g]) {
                *v += q * scale;
            }
            y
        };
        let (yp, yg) = (chain(0, y0p), chain(1, y0g));
        let (bpx, bgx) = solver::loa_support_forces(p, &z);
        out.push(Row {
            dte: z[0] + z[1] - z[2],
            ste: if s.k_sum > 0.0 { p.w / s.k_sum } else { f64::NAN },
            n: nn,
            f: ff,
            mu: std::array::from_fn(|i| if s.active[i] { fo.mu[i] } else { 0.0 }),
            vs: s.vs,
            xp: z[1],
            xg: z[2],
            yp: yp[0],
            yg: yg[0],
            bpx,
            bgx,
            bpy: solver::oloa_support_force(p, 0, &yp),
            bgy: solver::oloa_support_force(p, 1, &yg),
        });
    }
    (out, lost)
}

/// Statistics of one steady-state period (the output repeats it) and the friction power
/// and mesh efficiency η = 1 − P_f/(T_p ω_p).
fn metrics_of(p: &Params, out: &Series, friction_power_w: f64) -> DynamicMetrics {
    let st = |x: &Vec<f64>| SignalStats::of(x, p.samples_per_cycle);
    DynamicMetrics {
        dte: st(&out.dte),
        ste: st(&out.ste),
        normal_load_total: st(&out.sn),
        friction_force_total: st(&out.sf),
        bearing_pinion_loa: st(&out.bpx),
        bearing_pinion_oloa: st(&out.bpy),
        bearing_gear_loa: st(&out.bgx),
        bearing_gear_oloa: st(&out.bgy),
        friction_power_w,
        mesh_efficiency: 1.0 - friction_power_w / (p.torque * p.omega_p),
    }
}

struct Row {
    dte: f64,
    ste: f64,
    n: [f64; SLOTS],
    f: [f64; SLOTS],
    mu: [f64; SLOTS],
    vs: [f64; SLOTS],
    xp: f64,
    xg: f64,
    yp: f64,
    yg: f64,
    bpx: f64,
    bgx: f64,
    bpy: f64,
    bgy: f64,
}

#[derive(Default)]
struct Series {
    dte: Vec<f64>,
    ste: Vec<f64>,
    n: [Vec<f64>; SLOTS],
    f: [Vec<f64>; SLOTS],
    mu: [Vec<f64>; SLOTS],
    vs: [Vec<f64>; SLOTS],
    /// The outer slots of extended contact count in ΣN and ΣF.
    outer: bool,
    sn: Vec<f64>,
    sf: Vec<f64>,
    xp: Vec<f64>,
    xg: Vec<f64>,
    yp: Vec<f64>,
    yg: Vec<f64>,
    bpx: Vec<f64>,
    bgx: Vec<f64>,
    bpy: Vec<f64>,
    bgy: Vec<f64>,
}

impl Series {
    fn with_capacity(c: usize) -> Self {
        let v = || Vec::with_capacity(c);
        Series {
            dte: v(),
            ste: v(),
            n: std::array::from_fn(|_| v()),
            f: std::array::from_fn(|_| v()),
            mu: std::array::from_fn(|_| v()),
            vs: std::array::from_fn(|_| v()),
            outer: false,
            sn: v(),
            sf: v(),
            xp: v(),
            xg: v(),
            yp: v(),
            yg: v(),
            bpx: v(),
            bgx: v(),
            bpy: v(),
            bgy: v(),
        }
    }
    fn push(&mut self, r: Row) {
        self.dte.push(r.dte);
        self.ste.push(r.ste);
        for i in 0..SLOTS {
            self.n[i].push(r.n[i]);
            self.f[i].push(r.f[i]);
            self.mu[i].push(r.mu[i]);
            self.vs[i].push(r.vs[i]);
        }
        if self.outer {
            self.sn.push(r.n.iter().sum());
            self.sf.push(r.f.iter().sum());
        } else {
            self.sn.push(r.n[0] + r.n[1]);
            self.sf.push(r.f[0] + r.f[1]);
        }
        self.xp.push(r.xp);
        self.xg.push(r.xg);
        self.yp.push(r.yp);
        self.yg.push(r.yg);
        self.bpx.push(r.bpx);
        self.bgx.push(r.bgx);
        self.bpy.push(r.bpy);
        self.bgy.push(r.bgy);
    }
    /// Repeats the one-period series `cycles` times (the steady state is periodic).
    fn tile(&mut self, cycles: usize) {
        let rep = |v: &mut Vec<f64>| {
            let one = v.clone();
            for _ in 1..cycles {
                v.extend_from_slice(&one);
            }
        };
        for v in [&mut self.dte, &mut self.ste, &mut self.sn, &mut self.sf, &mut self.xp, &mut self.xg, &mut self.yp, &mut self.yg] {
            rep(v);
        }
        for v in [&mut self.bpx, &mut self.bgx, &mut self.bpy, &mut self.bgy] {
            rep(v);
        }
        for i in 0..SLOTS {
            rep(&mut self.n[i]);
            rep(&mut self.f[i]);
            rep(&mut self.mu[i]);
            rep(&mut self.vs[i]);
        }
    }
}
