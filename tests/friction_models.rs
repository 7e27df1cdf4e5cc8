//! Friction-coefficient models (seed eqs. 10–13) against independent hand
//! computations on the NASA pair (seed Table 1).

use approx::assert_relative_eq;
use gearopt::dynamics::friction::{benedict_kelley_si_constant, ContactKinematics, FrictionModel, Lubricant, XU_KAHRAMAN_B};
use std::f64::consts::PI;

const IN: f64 = 0.0254; // m per inch
const LBF: f64 = 4.448_221_615_260_5; // N per lbf

/// NASA pair geometry along the line of action (all m), from Table 1:
/// 28/28 teeth, P_d = 8 /in, 20°, outside diameter 3.738 in, face 0.25 in.
struct Nasa {
    rb: f64,
    l_xy: f64,
    l_xa: f64,
    l_xb: f64,
    l_xp: f64,
    l_xc: f64,
    l_xd: f64,
    b: f64,
    e_star: f64,
}

fn nasa() -> Nasa {
    let phi = 20f64.to_radians();
    let r = 28.0 / 8.0 / 2.0 * IN; // pitch radius = z/(2 P_d) = 1.75 in
    let rb = r * phi.cos(); // base radius
    let ra = 3.738 / 2.0 * IN; // tip radius 1.869 in
    let l_xy = 2.0 * rb * phi.tan(); // (r_bp + r_bg) tan φ, ratio 1
    let l_xd = (ra * ra - rb * rb).sqrt(); // pinion tip
    let l_xa = l_xy - l_xd; // gear tip (start of contact)
    let l_xp = rb * phi.tan(); // pitch point
    let lambda = 2.0 * PI * rb / 28.0; // base pitch
    let l_xb = l_xd - lambda;
    let l_xc = l_xa + lambda;
    // 1/E* = 2 (1 − ν²)/E, steel 207 GPa, 0.3
    let e_star = 1.0 / (2.0 * (1.0 - 0.3 * 0.3) / 207e9);
    Nasa { rb, l_xy, l_xa, l_xb, l_xp, l_xc, l_xd, b: 0.25 * IN, e_star }
}

impl Nasa {
    /// Contact at LOA distance `s` from A carrying `load` N, both gears at `rpm`.
    fn contact(&self, s: f64, load: f64, rpm: f64) -> ContactKinematics {
        let omega = rpm * 2.0 * PI / 60.0;
        ContactKinematics {
            x_from_pitch_m: self.l_xa + s - self.l_xp,
            rho_p_m: self.l_xa + s,
            rho_g_m: self.l_xy - self.l_xa - s,
            omega_p_rad_s: omega,
            omega_g_rad_s: omega,
            normal_load_N: load,
            face_width_m: self.b,
            e_star_Pa: self.e_star,
        }
    }
    fn z(&self) -> f64 {
        self.l_xd - self.l_xa
    }
    /// Quasi-static load sharing: W/2 in double contact (A–B, C–D), W in B–C.
    fn load_at(&self, s: f64, w: f64) -> f64 {
        let x = self.l_xa + s;
        if x >= self.l_xb && x <= self.l_xc {
            w
        } else {
            w / 2.0
        }
    }
}

fn lub() -> Lubricant {
    Lubricant { viscosity_Pa_s: 12e-3, roughness_m: 0.4e-6 }
}

fn models() -> Vec<FrictionModel> {
    vec![
        FrictionModel::from_name("coulomb", 0.05, 1.0, None).unwrap(),
        FrictionModel::from_name("benedict-kelley", 0.05, 1.0, Some(lub())).unwrap(),
        FrictionModel::from_name("xu-kahraman", 0.05, 1.0, Some(lub())).unwrap(),
        FrictionModel::from_name("smooth", 0.05, 2000.0, None).unwrap(),
    ]
}

/// The three check points: (label, s from A, load factor of W).
fn points(g: &Nasa) -> [(&'static str, f64, f64); 3] {
    [("A", 0.0, 0.5), ("BP-mid", 0.5 * (g.l_xb + g.l_xp) - g.l_xa, 1.0), ("D", g.l_xd - g.l_xa, 0.5)]
}

const RPM: f64 = 4875.0;

fn w_500() -> f64 {
    let g = nasa();
    500.0 * LBF * IN / g.rb // 56.49 N·m / r_b
}

#[test]
fn geometry_sanity() {
    let g = nasa();
    // contact ratio ≈ 1.570 (`docs/model.md`)
    let sigma = g.z() / (2.0 * PI * g.rb / 28.0);
    assert!((sigma - 1.570).abs() < 0.005, "contact ratio {sigma}");
    assert!(g.l_xa < g.l_xb && g.l_xb < g.l_xp && g.l_xp < g.l_xc && g.l_xc < g.l_xd);
}

#[test]
fn coulomb_hand() {
    let g = nasa();
    let m = FrictionModel::Coulomb { mu_avg: 0.06 };
    let expect = [-0.06, -0.06, 0.06]; // A, BP-mid before P; D after
    for ((_, s, f), e) in points(&g).iter().zip(expect) {
        assert_eq!(m.mu(&g.contact(*s, f * w_500(), RPM)), e);
    }
    // sgn(0) = 0 at the pitch point
    assert_eq!(m.mu(&g.contact(g.l_xp - g.l_xa, w_500(), RPM)), 0.0);
}

#[test]
fn benedict_kelley_hand() {
    let g = nasa();
    let m = FrictionModel::from_name("benedict-kelley", 0.0, 1.0, Some(lub())).unwrap();
    let omega = RPM * 2.0 * PI / 60.0;
    for (label, s, f) in points(&g) {
        let k = g.contact(s, f * w_500(), RPM);
        // explicit: ρ_p, ρ_g → u_p, u_g
        let rho_p = g.l_xa + s;
        let rho_g = g.l_xy - g.l_xa - s;
        let up = omega * rho_p;
        let ug = omega * rho_g;
        let vs = up - ug;
        let vr = up + ug;
        let w_n_mm = f * w_500() / g.b / 1000.0;
        let arg = 29700.0 * w_n_mm / (12.0 * vs.abs() * vr * vr);
        let mag = 0.0127 * 1.13 / (1.13 - 0.4) * arg.log10();
        let sign = if rho_p > g.l_xp { 1.0 } else { -1.0 };
        let hand = sign * mag;
        let got = m.mu(&k);
        println!("B&K {label}: mu = {got:.5} (hand {hand:.5}, w = {w_n_mm:.2} N/mm, vs = {vs:.3} m/s, vr = {vr:.3} m/s)");
        assert!(mag < 0.1, "cap must not act at {label}");
        assert_relative_eq!(got, hand, max_relative = 1e-12);
    }
}

#[test]
fn xu_kahraman_hand() {
    let g = nasa();
    let m = FrictionModel::from_name("xu-kahraman", 0.0, 1.0, Some(lub())).unwrap();
    // coefficients typed from `docs/friction-models.md` (independent of the crate constant)
    let b = [-8.916465, 1.03303, 1.036077, -0.354068, 2.812084, -0.100601, 0.752755, -0.390958, 0.620305];
    assert_eq!(b, XU_KAHRAMAN_B);
    let omega = RPM * 2.0 * PI / 60.0;
    for (label, s, f) in points(&g) {
        let k = g.contact(s, f * w_500(), RPM);
        let rho_p = g.l_xa + s;
        let rho_g = g.l_xy - g.l_xa - s;
        let up = omega * rho_p;
        let ug = omega * rho_g;
        let sr = (2.0 * (up - ug) / (up + ug)).abs();
        let ve = (up + ug) / 2.0;
        let r = rho_p * rho_g / (rho_p + rho_g);
        let w = f * w_500() / g.b; // N/m
        let ph = (w * g.e_star / (PI * r)).sqrt() / 1e9; // GPa
        let eta: f64 = 12.0; // cP
        let s_um: f64 = 0.4;
        let q = sr * ph * eta.log10();
        let fexp = b[0] + b[3] * q + b[4] * (-q).exp() + b[8] * s_um.exp();
        let mag = fexp.exp() * ph.powf(b[1]) * sr.powf(b[2]) * ve.powf(b[5]) * eta.powf(b[6]) * r.powf(b[7]);
        let sign = if rho_p > g.l_xp { 1.0 } else { -1.0 };
        let hand = sign * mag;
        let got = m.mu(&k);
        println!("X&K {label}: mu = {got:.5} (hand {hand:.5}, Ph = {ph:.3} GPa, SR = {sr:.3}, Ve = {ve:.3} m/s, R = {r:.5} m)");
        assert_relative_eq!(got, hand, max_relative = 1e-12);
        // kinematic helpers agree with the explicit arithmetic
        assert_relative_eq!(k.hertz_pressure_Pa() / 1e9, ph, max_relative = 1e-12);
        assert_relative_eq!(k.slide_to_roll().abs(), sr, max_relative = 1e-12);
        assert_relative_eq!(k.effective_radius(), r, max_relative = 1e-12);
    }
}

#[test]
fn xu_kahraman_magnitude_nasa_700_lbin_4000_rpm() {
    // `docs/friction-models.md`: typical μ 0.02–0.03 away from P at 700 lb-in.
    let g = nasa();
    let m = FrictionModel::from_name("xu-kahraman", 0.0, 1.0, Some(lub())).unwrap();
    let w = 700.0 * LBF * IN / g.rb;
    for (label, s, f) in points(&g) {
        let mu = m.mu(&g.contact(s, f * w, 4000.0)).abs();
        println!("X&K 700 lb-in 4000 rpm {label}: |mu| = {mu:.5}");
        assert!((0.015..0.04).contains(&mu), "{label}: |mu| = {mu}");
    }
}

#[test]
fn smooth_hand() {
    let g = nasa();
    let (mu, phi) = (0.05, 2000.0);
    let m = FrictionModel::Smooth { mu_avg: mu, phi_per_m: phi };
    for (_, s, f) in points(&g) {
        let x = g.l_xa + s - g.l_xp;
        let u = phi * x;
        let hand = mu * 2.0 / PI * (u.atan() + u / (1.0 + u * u));
        assert_relative_eq!(m.mu(&g.contact(s, f * w_500(), RPM)), hand, max_relative = 1e-12);
    }
}

#[test]
fn smooth_bounded_and_slope() {
    let (mu, phi) = (0.07, 1500.0);
    let m = FrictionModel::Smooth { mu_avg: mu, phi_per_m: phi };
    let g = nasa();
    let at = |x: f64| {
        let mut k = g.contact(0.0, 100.0, RPM);
        k.x_from_pitch_m = x;
        m.mu(&k)
    };
    let mut prev = f64::NEG_INFINITY;
    for i in -20_000..=20_000 {
        let x = i as f64 * 1e-5; // ±0.2 m, far beyond the path
        let v = at(x);
        assert!(v.abs() <= mu, "x = {x}: {v}");
        assert!(v >= prev, "monotonic");
        prev = v;
    }
    assert!(at(1e6).abs() <= mu && at(f64::INFINITY) == mu && at(f64::NEG_INFINITY) == -mu);
    let h = 1e-7;
    let slope = (at(h) - at(-h)) / (2.0 * h);
    assert_relative_eq!(slope, 4.0 * phi * mu / PI, max_relative = 1e-6);
    assert_eq!(at(0.0), 0.0);
}

#[test]
fn benedict_kelley_constant() {
    let c = benedict_kelley_si_constant();
    // independent: 1 lb/in = 175.126 8 N/m; 1 N/mm = 1000/175.1268 lb/in; (in/s)³ = (m/s)³/0.0254³
    let hand = 3.17e8 * (1000.0 / 175.126_8) * 0.0254f64.powi(3);
    assert_relative_eq!(c, hand, max_relative = 1e-5);
    assert!((c - 29_700.0).abs() / 29_700.0 < 0.01, "{c}");
    assert!((c - 29_660.0).abs() < 10.0, "{c}");
}

#[test]
fn benedict_kelley_pitch_cap_and_zero_load() {
    let g = nasa();
    let m = FrictionModel::from_name("benedict-kelley", 0.0, 1.0, Some(lub())).unwrap();
    let sp = g.l_xp - g.l_xa;
    assert_eq!(m.mu(&g.contact(sp, w_500(), RPM)), 0.0);
    assert_relative_eq!(m.mu(&g.contact(sp + 1e-9, w_500(), RPM)), 0.1, max_relative = 1e-12);
    assert_relative_eq!(m.mu(&g.contact(sp - 1e-9, w_500(), RPM)), -0.1, max_relative = 1e-12);
    assert_eq!(m.mu(&g.contact(0.0, 0.0, RPM)), 0.0);
    assert_eq!(m.mu(&g.contact(0.0, -10.0, RPM)), 0.0);
    // tiny load: log argument < 1 clamped → 0, never of the wrong sign
    assert_eq!(m.mu(&g.contact(0.0, 1e-6, RPM)), 0.0);
    let m2 = FrictionModel::BenedictKelley { lubricant: lub(), roughness_constant_um: 1.27, max_mu: 0.08 };
    assert_relative_eq!(m2.mu(&g.contact(sp + 1e-9, w_500(), RPM)), 0.08, max_relative = 1e-12);
}

#[test]
fn sign_reversal_all_models() {
    let g = nasa();
    let n = 4000;
    for m in models() {
        for i in 0..=n {
            let s = g.z() * i as f64 / n as f64;
            let k = g.contact(s, g.load_at(s, w_500()), RPM);
            let mu = m.mu(&k);
            if k.x_from_pitch_m < -1e-9 {
                assert!(mu < 0.0, "{} at s = {s}: {mu}", m.name());
            } else if k.x_from_pitch_m > 1e-9 {
                assert!(mu > 0.0, "{} at s = {s}: {mu}", m.name());
            }
        }
    }
}

#[test]
fn dissipation_and_no_nan_fine_sweep_including_pitch() {
    let g = nasa();
    let sp = g.l_xp - g.l_xa;
    let n = 20_000;
    let mut ss: Vec<f64> = (0..=n).map(|i| g.z() * i as f64 / n as f64).collect();
    ss.extend([sp, sp + 1e-12, sp - 1e-12, sp + f64::EPSILON, sp - f64::EPSILON]);
    let mut all = models();
    all.push(FrictionModel::None);
    for m in &all {
        for rpm in [0.0, 1.0, 4875.0, 20_000.0] {
            for load_scale in [0.0, 0.01, 1.0, 3.0] {
                for &s in &ss {
                    let k = g.contact(s, load_scale * g.load_at(s, w_500()), rpm);
                    let mu = m.mu(&k);
                    assert!(mu.is_finite(), "{} s={s} rpm={rpm}: {mu}", m.name());
                    let power = mu * k.normal_load_N * k.sliding_velocity();
                    assert!(power >= 0.0, "{} s={s} rpm={rpm}: P = {power}", m.name());
                    assert!(mu * k.sliding_velocity() >= 0.0);
                }
            }
        }
        // exactly at P every model gives 0
        let mut k = g.contact(sp, w_500(), RPM);
        k.x_from_pitch_m = 0.0;
        assert_eq!(m.mu(&k), 0.0, "{}", m.name());
    }
}

#[test]
fn kinematics_helpers() {
    let g = nasa();
    let k = g.contact(0.0, 100.0, RPM);
    assert_relative_eq!(k.rolling_sum_velocity(), 2.0 * k.entraining_velocity());
    assert_relative_eq!(k.slide_to_roll(), k.sliding_velocity() / k.entraining_velocity(), max_relative = 1e-12);
    assert_relative_eq!(ContactKinematics::e_star(207e9, 0.3, 207e9, 0.3), 207e9 / (2.0 * 0.91), max_relative = 1e-12);
    // at the pitch point (ratio 1) the surfaces roll without sliding
    let kp = g.contact(g.l_xp - g.l_xa, 100.0, RPM);
    assert!(kp.sliding_velocity().abs() < 1e-12);
    assert_eq!(g.contact(0.0, 0.0, RPM).hertz_pressure_Pa(), 0.0);
}

#[test]
fn serde_roundtrip_and_names() {
    for m in models().into_iter().chain([FrictionModel::None]) {
        let j = serde_json::to_string(&m).unwrap();
        let back: FrictionModel = serde_json::from_str(&j).unwrap();
        assert_eq!(back, m);
        assert!(j.contains(m.name()), "{j}");
        back.validate().unwrap();
    }
}

mod prop {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn friction_dissipates(frac in 0.0f64..=1.0, load in 0.0f64..5000.0, rpm in 0.0f64..20000.0,
                               visc in 1e-3f64..0.2, rough in 0.0f64..1.0e-6) {
            let g = nasa();
            let lub = Lubricant { viscosity_Pa_s: visc, roughness_m: rough };
            let ms = [
                FrictionModel::from_name("coulomb", 0.05, 1.0, None).unwrap(),
                FrictionModel::from_name("benedict-kelley", 0.05, 1.0, Some(lub)).unwrap(),
                FrictionModel::from_name("xu-kahraman", 0.05, 1.0, Some(lub)).unwrap(),
                FrictionModel::from_name("smooth", 0.05, 800.0, None).unwrap(),
            ];
            let k = g.contact(frac * g.z(), load, rpm);
            for m in &ms {
                let mu = m.mu(&k);
                prop_assert!(mu.is_finite());
                prop_assert!(mu * k.sliding_velocity() >= 0.0, "{} {}", m.name(), mu);
            }
        }
    }
}
