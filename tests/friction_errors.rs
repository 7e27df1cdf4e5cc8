//! Error handling of the friction-model constructors and validation.

use gearopt::dynamics::friction::{FrictionError, FrictionModel, Lubricant, FRICTION_MODEL_NAMES};

fn lub() -> Option<Lubricant> {
    Some(Lubricant { viscosity_Pa_s: 12e-3, roughness_m: 0.4e-6 })
}

#[test]
fn all_names_roundtrip() {
    for name in FRICTION_MODEL_NAMES {
        let m = FrictionModel::from_name(name, 0.05, 1000.0, lub()).unwrap();
        assert_eq!(m.name(), name);
    }
}

#[test]
fn unknown_name_lists_allowed() {
    for bad in ["Coulomb", "bk", "", "xu_kahraman", "benedict kelley"] {
        let e = FrictionModel::from_name(bad, 0.05, 1000.0, lub()).unwrap_err();
        assert!(matches!(e, FrictionError::UnknownModel(_)));
        let msg = e.to_string();
        for allowed in FRICTION_MODEL_NAMES {
            assert!(msg.contains(allowed), "{msg}");
        }
    }
}

#[test]
fn bad_mu() {
    for mu in [-0.1, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for name in ["coulomb", "smooth"] {
            let e = FrictionModel::from_name(name, mu, 1000.0, lub()).unwrap_err();
            assert!(matches!(e, FrictionError::InvalidMu(_)), "{name} {mu}: {e:?}");
            assert!(e.to_string().contains("friction.mu"), "{e}");
        }
    }
    let e = FrictionModel::from_name("coulomb", -0.1, 1.0, None).unwrap_err();
    assert_eq!(e.to_string(), "friction.mu must be ≥ 0 and finite, got -0.1");
    assert!(FrictionModel::from_name("coulomb", 0.0, 1.0, None).is_ok());
}

#[test]
fn missing_lubricant() {
    for name in ["benedict-kelley", "xu-kahraman"] {
        let e = FrictionModel::from_name(name, 0.05, 1.0, None).unwrap_err();
        assert!(matches!(e, FrictionError::MissingLubricant(_)));
        let msg = e.to_string();
        assert!(msg.contains("viscosity") && msg.contains("roughness") && msg.contains(name), "{msg}");
    }
    // the other models do not need it
    for name in ["none", "coulomb", "smooth"] {
        assert!(FrictionModel::from_name(name, 0.05, 1.0, None).is_ok());
    }
}

#[test]
fn bad_phi() {
    for phi in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = FrictionModel::from_name("smooth", 0.05, phi, None).unwrap_err();
        assert!(matches!(e, FrictionError::InvalidPhi(_)));
        assert!(e.to_string().contains("friction.phi"));
    }
    // phi is only used (and checked) by the smooth model
    assert!(FrictionModel::from_name("coulomb", 0.05, 0.0, None).is_ok());
}

#[test]
fn bad_lubricant() {
    let bad_visc = Some(Lubricant { viscosity_Pa_s: 0.0, roughness_m: 0.4e-6 });
    let bad_rough = Some(Lubricant { viscosity_Pa_s: 12e-3, roughness_m: -1e-7 });
    let too_rough = Some(Lubricant { viscosity_Pa_s: 12e-3, roughness_m: 1.2e-6 });
    for name in ["benedict-kelley", "xu-kahraman"] {
        let e = FrictionModel::from_name(name, 0.05, 1.0, bad_visc).unwrap_err();
        assert!(e.to_string().contains("viscosity_Pa_s"), "{e}");
        let e = FrictionModel::from_name(name, 0.05, 1.0, bad_rough).unwrap_err();
        assert!(e.to_string().contains("roughness_m"), "{e}");
    }
    // S ≥ C = 1.13 µm makes the B&K factor C/(C − S) invalid; X&K accepts it
    let e = FrictionModel::from_name("benedict-kelley", 0.05, 1.0, too_rough).unwrap_err();
    assert!(matches!(e, FrictionError::InvalidRoughnessConstant { .. }));
    assert!(e.to_string().contains("roughness_constant_um"));
    assert!(FrictionModel::from_name("xu-kahraman", 0.05, 1.0, too_rough).is_ok());
}

#[test]
fn validate_fields() {
    let m = FrictionModel::BenedictKelley { lubricant: lub().unwrap(), roughness_constant_um: 1.13, max_mu: 0.0 };
    assert!(m.validate().unwrap_err().to_string().contains("friction.max_mu"));
    let mut b = gearopt::dynamics::friction::XU_KAHRAMAN_B;
    b[4] = f64::NAN;
    let m = FrictionModel::XuKahraman { lubricant: lub().unwrap(), b };
    let msg = m.validate().unwrap_err().to_string();
    assert!(msg.contains("b5"), "{msg}");
}
