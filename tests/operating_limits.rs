//! The pair's physical operating range (src/geometry/mod.rs): the pitch-point Hertz
//! pressure against Johnson's half-width form, its √T scaling, and the limits as bounds.

use gearopt::config::Config;
use gearopt::geometry::{MAX_HERTZ_PRESSURE_PA, MAX_PITCH_LINE_VELOCITY_M_S};
use std::path::Path;

fn nasa() -> Config {
    Config::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml")).unwrap()
}

#[test]
fn hertz_pressure_matches_the_half_width_form() {
    let pair = nasa().pair;
    let t = 62.14; // N·m, the seed's 550 lb-in design load
                   // Johnson (1985) eqs. 4.43–4.45 written through the contact half-width:
                   // a = √(4 w′ R′ / (π E*)), p₀ = 2 w′ / (π a).
    let w = t / pair.pinion.base_radius_m / pair.face_width_m;
    let (rp, rg) = (pair.rho_p(pair.s_p()), pair.rho_g(pair.s_p()));
    let r = 1.0 / (1.0 / rp + 1.0 / rg);
    let a = (4.0 * w * r / (std::f64::consts::PI * pair.e_star_pa())).sqrt();
    let p0 = 2.0 * w / (std::f64::consts::PI * a);
    let got = pair.pitch_hertz_pressure_pa(t);
    assert!((got - p0).abs() <= 1e-12 * p0, "{got} vs {p0}");
    // A design load of a hardened NASA test gear: ≈ 1 GPa, below σ_Hlim ≈ 1.5 GPa (ISO 6336-5).
    assert!(got > 0.8e9 && got < 1.5e9, "{got}");
    // p₀ ∝ √T.
    assert!((pair.pitch_hertz_pressure_pa(4.0 * t) / got - 2.0).abs() < 1e-12);
}

#[test]
fn the_limits_are_the_bounds_of_the_checks() {
    let pair = nasa().pair;
    let lim = pair.operating_limits();
    assert!((pair.pitch_hertz_pressure_pa(lim.max_torque_nm) / MAX_HERTZ_PRESSURE_PA - 1.0).abs() < 1e-12);
    assert!((lim.max_speed_rad_s * pair.pinion.pitch_radius_m / MAX_PITCH_LINE_VELOCITY_M_S - 1.0).abs() < 1e-12);
    assert!(pair.check_torque(lim.max_torque_nm).is_ok() && pair.check_torque(0.0).is_ok());
    assert!(pair.check_torque(lim.max_torque_nm * 1.001).is_err() && pair.check_torque(-1.0).is_err());
    assert!(pair.check_torque(f64::NAN).is_err());
    assert!(pair.check_speed(lim.max_speed_rad_s).is_ok() && pair.check_speed(lim.max_speed_rad_s * 1.001).is_err());
    assert!(pair.check_speed(0.0).is_err() && pair.check_speed(f64::INFINITY).is_err());
    let e = pair.check_operating(1e6, 100.0).unwrap_err();
    assert!(e.0 == "torque" && e.1.contains("GPa"), "{e:?}");
}
