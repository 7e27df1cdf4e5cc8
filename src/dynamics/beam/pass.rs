//! The output pass of the beam layout (`solver::output_pass_ex` for `rig.support_layout =
//! "beam"`, docs/shafts.md §5): the same classical RK4 on the same right-hand side for the
//! LOA state z, the quadratures and each gear's OLOA particular response y_part (started
//! from rest), so those are bit for bit the generic pass's; only the OLOA transition
//! matrices Φ_y(t) are had differently.
//!
//! Each OLOA chain is linear time-invariant, ẏ = A_g y + e f(t) (A_g from the reduced plane,
//! `dynamic::oloa_rhs`), and does not feed back. Classical RK4 applied to the free chain
//! ẏ = A_g y is, in exact arithmetic, the linear map
//!
//!   y_{n+1} = R(h) y_n,  R(h) = I + hA + (hA)²/2 + (hA)³/6 + (hA)⁴/24
//!
//! (the stability function of a 4-stage explicit method of order 4, the Taylor polynomial of
//! e^z: Hairer & Wanner, *Solving ODEs II*, §IV.2), so the
//! generic pass's Φ_y(t_k), the RK4 columns integrated from the unit vectors, is the product
//! of the R(h_n) of the steps before t_k. Here Φ_y is advanced from output time to output
//! time by R(h)^m (the m equal sub-steps of that interval, one matrix per distinct (h, m)),
//! not by integrating Y columns of Y states with four stages per step: the generic pass spent
//! ~40 % of a beam steady state there (perf, 8 × 8 per gear). The two agree to round-off
//! (unit test: 1e-12 of Φ_y's largest entry); the periodic OLOA start y₀ = (I − Φ_y(T))⁻¹ y_part(T) of the
//! solution assembly is unchanged.

use crate::dynamics::excitation::KinematicError;
use crate::dynamics::solver::{dte, oloa_rhs, rk4, sums, xstages, z_deriv, Oloa, Pass, Sample, XStage};
use crate::dynamics::system::{Coefs, Stage, Step};

/// A Y × Y matrix, column-major (`m[c][r]`), as the transition matrices of [`Oloa`].
type Mat<const Y: usize> = [[f64; Y]; Y];

fn identity<const Y: usize>() -> Mat<Y> {
    let mut m = [[0.0; Y]; Y];
    for (i, c) in m.iter_mut().enumerate() {
        c[i] = 1.0;
    }
    m
}

/// a · b (column-major).
fn mul<const Y: usize>(a: &Mat<Y>, b: &Mat<Y>) -> Mat<Y> {
    let mut o = [[0.0; Y]; Y];
    for (oc, bc) in o.iter_mut().zip(b) {
        for (k, &bk) in bc.iter().enumerate() {
            for (x, &ak) in oc.iter_mut().zip(&a[k]) {
                *x += ak * bk;
            }
        }
    }
    o
}

/// R(h) = I + hA(I + hA/2 (I + hA/3 (I + hA/4))) (the RK4 step of ẏ = A y).
fn rk4_step_matrix<const Y: usize>(a: &Mat<Y>, h: f64) -> Mat<Y> {
    let eye = identity::<Y>();
    let ha = a.map(|c| c.map(|v| v * h));
    let mut r = eye;
    for d in [4.0, 3.0, 2.0, 1.0] {
        let t = mul(&ha, &r);
        for (rc, (tc, ec)) in r.iter_mut().zip(t.iter().zip(&eye)) {
            for (x, (&tv, &ev)) in rc.iter_mut().zip(tc.iter().zip(ec)) {
                *x = ev + tv / d;
            }
        }
    }
    r
}

/// R(h) of gear g's free OLOA chain, A's columns the free right-hand sides of the unit
/// vectors.
fn rk4_matrix<const Y: usize>(co: &Coefs, g: usize, h: f64) -> Mat<Y> {
    let eye = identity::<Y>();
    let a: Mat<Y> = std::array::from_fn(|c| oloa_rhs(co.p, g, &eye[c], 0.0));
    rk4_step_matrix(&a, h)
}

/// The transition matrices of both chains over m equal RK4 steps of length h, R(h)^m,
/// cached by (h, m): the period grid has few distinct pairs (the uniform intervals and the
/// pieces the meshing events cut off them).
struct Propagators<const Y: usize> {
    cache: Vec<(f64, usize, [Mat<Y>; 2])>,
}

impl<const Y: usize> Propagators<Y> {
    fn get(&mut self, co: &Coefs, h: f64, m: usize) -> &[Mat<Y>; 2] {
        if let Some(i) = self.cache.iter().position(|(ch, cm, _)| *ch == h && *cm == m) {
            return &self.cache[i].2;
        }
        let pow = |g: usize| {
            let r = rk4_matrix::<Y>(co, g, h);
            (1..m).fold(r, |acc, _| mul(&r, &acc))
        };
        self.cache.push((h, m, [pow(0), pow(1)]));
        &self.cache[self.cache.len() - 1].2
    }
}

/// The state the RK4 carries: z and the quadratures, and the OLOA particular responses.
type State<const N: usize, const Y: usize> = (([f64; N], [f64; 3]), [[f64; Y]; 2]);

/// As `solver::output_pass_ex` (same arguments, same result to round-off in Φ_y): z and
/// the quadratures from z0, the OLOA particular responses from rest, Φ_y from I, sampled at
/// the uniform output times of the `ke.cycles` mesh cycles.
pub(crate) fn output_pass_ex<const N: usize, const Y: usize>(
    co: &Coefs,
    steps: &[Step],
    st: &[[Stage; 3]],
    ke: &KinematicError,
    z0: &[f64; N],
    a0: f64,
    n_out: usize,
) -> Pass<N, Y> {
    let p = co.p;
    let f = |x: &XStage, y: &State<N, Y>| -> State<N, Y> {
        let (delta, dd) = dte(&y.0 .0);
        let fo = co.forces_ex(x.s, delta, dd, &x.e, &x.de);
        let q = sums(p, x.s, &fo);
        let dy = [oloa_rhs(p, 0, &y.1[0], q.sf), oloa_rhs(p, 1, &y.1[1], -q.sf)];
        ((z_deriv(p, &y.0 .0, a0, &q), [q.mterm, q.power, q.sfxp]), dy)
    };
    let mut props = Propagators::<Y> { cache: Vec::with_capacity(4) };
    let mut phi = [identity::<Y>(); 2];
    // equal steps not yet applied to phi: (h, count)
    let mut pending: (f64, usize) = (0.0, 0);
    let mut flush = |phi: &mut [Mat<Y>; 2], pending: &mut (f64, usize)| {
        if pending.1 > 0 {
            let r = props.get(co, pending.0, pending.1);
            *phi = [mul(&r[0], &phi[0]), mul(&r[1], &phi[1])];
        }
        *pending = (0.0, 0);
    };
    let mut y: State<N, Y> = ((*z0, [0.0; 3]), [[0.0; Y]; 2]);
    let mut samples = Vec::with_capacity(n_out * ke.cycles);
    for (c, (j, (step, s))) in (0..ke.cycles).flat_map(|c| steps.iter().zip(st).enumerate().map(move |x| (c, x))) {
        let [xa, xm, xb] = xstages(ke, c, j, s);
        if step.sample.is_some() {
            flush(&mut phi, &mut pending);
            let sa = xa.s;
            let (delta, dd) = dte(&y.0 .0);
            let fo = co.forces_ex(sa, delta, dd, &xa.e, &xa.de);
            samples.push(Sample {
                z: y.0 .0,
                y: (y.1, phi),
                forces: fo,
                vs: sa.pair.map(|c| c.vs),
                active: sa.pair.map(|c| c.active),
                n_static: sa.pair.map(|c| c.n_static),
                k_sum: sa.k_sum,
            });
        }
        if pending.1 > 0 && pending.0 != step.h {
            flush(&mut phi, &mut pending);
        }
        pending = (step.h, pending.1 + 1);
        y = rk4(&y, step.h, &xa, &xm, &xb, &f);
    }
    flush(&mut phi, &mut pending);
    let end: Oloa<Y> = (y.1, phi);
    Pass { samples, end: (y.0 .0, end), q: y.0 .1 }
}

#[cfg(test)]
mod tests {
    use super::Mat;
    use crate::dynamics::excitation::KinematicError;
    use crate::dynamics::solver::{output_pass_ex, output_pass_rk4, LinearPeriod};
    use crate::dynamics::system::Params;
    use crate::dynamics::{friction::FrictionModel, DynamicSettings, OperatingPoint, Plant};

    #[test]
    fn the_beam_output_pass_is_the_generic_rk4_pass() {
        // the rig's beam layout at 4875 rpm: z, the quadratures and y_part bit for bit, Φ_y
        // (and so the periodic OLOA start) to round-off
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t-rig.toml");
        let c = crate::config::Config::load(&path).unwrap();
        let pair = &c.pair;
        let mesh =
            crate::contact::MeshStiffnessProfile::constant(4e8, pair.path_length_m, pair.base_pitch_m, 64, 45.0, pair.pinion.base_radius_m);
        let friction = FrictionModel::Coulomb { mu_avg: 0.04 };
        let plant = Plant::new(pair, &c.rig, &friction, &DynamicSettings::default());
        let p = Params::new(&plant, &mesh, &OperatingPoint { torque_nm: 45.0, speed_rad_s: 510.0 }).unwrap();
        assert_eq!(p.beam.map(|b| b.modes), Some(3));
        let lp = LinearPeriod::<18>::new::<342>(&p, &mesh, &friction, plant.settings.max_omega_h).expect("periodic");
        let st = &lp.st;
        let ke = KinematicError::none();
        let n = p.samples_per_cycle;
        let a = output_pass_ex::<18, 8>(&lp.lin, &lp.steps, st, &ke, &lp.z_unit, 1.0, n);
        let b = output_pass_rk4::<18, 8>(&lp.lin, &lp.steps, st, &ke, &lp.z_unit, 1.0, n);
        assert_eq!(a.samples.len(), b.samples.len());
        assert_eq!(a.q, b.q);
        assert_eq!(a.end.0, b.end.0);
        let mut worst = 0.0_f64;
        for (x, y) in a.samples.iter().map(|s| &s.y).chain([&a.end.1]).zip(b.samples.iter().map(|s| &s.y).chain([&b.end.1])) {
            assert_eq!(x.0, y.0, "the particular responses");
            for g in 0..2 {
                for (cx, cy) in x.1[g].iter().zip(&y.1[g]) {
                    for (u, v) in cx.iter().zip(cy) {
                        worst = worst.max((u - v).abs());
                    }
                }
            }
        }
        // Φ_y mixes positions and rates (entries up to ~1e5): relative to its largest entry
        let scale = b.end.1 .1.iter().flatten().flatten().fold(0.0_f64, |m, v| m.max(v.abs()));
        assert!(worst <= 1e-12 * scale, "Φ_y differs by {worst:e} (scale {scale:e})");
    }

    #[test]
    fn the_rk4_matrix_is_the_rk4_step_of_the_free_chain() {
        // one RK4 step of ẏ = A y from each unit vector, against R(h) for a damped 2 × 2
        // oscillator (ω = 1e4 rad/s, ζ = 0.05, h = 2e-5 s)
        let a = [[0.0, -1e8], [1.0, -1e3]]; // columns: A e₀ = (0, −ω²), A e₁ = (1, −2ζω)
        let apply = |y: &[f64; 2]| [a[0][0] * y[0] + a[1][0] * y[1], a[0][1] * y[0] + a[1][1] * y[1]];
        let h = 2e-5;
        let step = |y: [f64; 2]| {
            let k1 = apply(&y);
            let k2 = apply(&[y[0] + 0.5 * h * k1[0], y[1] + 0.5 * h * k1[1]]);
            let k3 = apply(&[y[0] + 0.5 * h * k2[0], y[1] + 0.5 * h * k2[1]]);
            let k4 = apply(&[y[0] + h * k3[0], y[1] + h * k3[1]]);
            [0, 1].map(|i| y[i] + h / 6.0 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]))
        };
        let r: Mat<2> = super::rk4_step_matrix(&a, h);
        let eye = super::identity::<2>();
        for c in 0..2 {
            let s = step(eye[c]);
            for k in 0..2 {
                assert!((s[k] - r[c][k]).abs() < 1e-14 * (1.0 + s[k].abs()), "{s:?} {r:?}");
            }
        }
    }
}
