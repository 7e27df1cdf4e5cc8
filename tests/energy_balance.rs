//! Energy balance of the periodic steady state (issue 10, "What must hold": mean input
//! power = friction loss + damping loss, within 1 %), for the model as implemented.
//!
//! The solver integrates the reduced coordinates u = r_bp θ_p − r_bg θ_g, x_p, x_g (and
//! housing DOFs), y_p, y_g with the rigid-body mode removed by the choice of T_g. The
//! power balance over one period (docs/model.md, "Power balance"; `dynamics::power`):
//!
//! - rigid body: T_p Ω_p − T_g Ω_g = ⟨ΣF_i v_si⟩, v_si = Ω_p X_pi − Ω_g X_gi (holds by
//!   construction of T_g = r_bg (W − M̄));
//! - vibration: ⟨T_p θ̇_p − T_g θ̇_g⟩ + P_par = D_mesh + D_bearing + P_fv, with
//!   P_par = −⟨Σ N_i^el δ̇⟩ = ⟨½ Σ k̇_i δ²⟩ (jumps included) the power the time-varying mesh
//!   stiffness puts into the vibration, D_mesh = ⟨Σ c_i δ̇²⟩ (c_i = ρ_c k_i), D_bearing the
//!   bearing dampers, P_fv = ⟨ΣF_i (X_pi θ̇_p − X_gi θ̇_g − ẏ_p + ẏ_g)⟩ the friction power
//!   of the vibratory sliding (θ̇_p, θ̇_g recovered from u̇ and the rigid-body momentum).
//!
//! The sum of both is the whole balance: mean input power T_p Ω_p − T_g Ω_g + P_torque +
//! P_par = friction loss ⟨ΣF v_s⟩ + P_fv + damping loss D_mesh + D_bearing.
//!
//! The terms are quadratures along the solver's own RK4 trajectory with its right-hand
//! sides, so a sign or factor inconsistency between the reduced equations (e.g. the
//! m_e, friction-arm terms of ü or action = reaction in eqs. 7, 9) breaks the balance,
//! while the discretisation error shrinks like the RK4 error under refinement.

mod dynamics_support;
use dynamics_support::*;
use gearopt::config::Config;
use gearopt::contact::MeshStiffnessProfile;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::{power_balance, simulate, DynamicSettings, Formulation, Plant, PowerBalance, SteadyStatus};

fn config(name: &str) -> Config {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs").join(name);
    if name == "nasa-28t-rig.toml + housing" {
        // the rig on housing DOFs (5 kg on 1e8 N/m, ζ_h = 0.02; as tests/housing_dynamics.rs)
        let t = std::fs::read_to_string(path.with_file_name("nasa-28t-rig.toml")).unwrap();
        let at = "[[rig.pinion_support.section]]";
        let body = "mass = \"5 kg\"\nstiffness_loa = \"1e8 N/m\"\nstiffness_oloa = \"1e8 N/m\"\ndamping_ratio = 0.02";
        let t = t.replacen(at, &format!("[rig.pinion_support.housing]\n{body}\n\n{at}"), 1);
        return Config::from_str(&t, std::path::Path::new("housing.toml")).expect("valid housing");
    }
    Config::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

const TORQUE_LBIN: f64 = 400.0;

/// (label, profile): the involute and a relieved design.
fn designs(cfg: &Config) -> Vec<(&'static str, MeshStiffnessProfile)> {
    let t = TORQUE_LBIN * LBIN;
    vec![("involute", table_profile(&cfg.pair, t, 256)), ("relief 20 µm/4.5 mm", relief_profile(&cfg.pair, t, 256, 20e-6, 4.5e-3))]
}

fn balance(cfg: &Config, mesh: &MeshStiffnessProfile, fr: &FrictionModel, s: DynamicSettings, speed: f64) -> PowerBalance {
    power_balance(&Plant::new(&cfg.pair, &cfg.rig, fr, &s), mesh, &op(TORQUE_LBIN, speed)).unwrap()
}

#[test]
fn mean_input_power_equals_friction_plus_damping_loss() {
    for name in ["nasa-28t.toml", "nasa-28t-rig.toml", "nasa-28t-rig.toml + housing"] {
        let cfg = config(name);
        for (label, mesh) in designs(&cfg) {
            for fr in [FrictionModel::None, coulomb(0.04)] {
                for f in [Formulation::Linear, Formulation::Separation] {
                    let s = DynamicSettings { formulation: f, ..DynamicSettings::default() };
                    let b = balance(&cfg, &mesh, &fr, s, 4875.0);
                    let case = format!("{name}, {label}, {fr:?}, {f:?}");
                    assert_eq!(b.status, SteadyStatus::Converged, "{case}");
                    let damping = b.mesh_damping_w + b.bearing_damping_w;
                    eprintln!(
                        "{case}: P_in {:.4e} P_par {:.4e} P_tq {:.3e} | ⟨Fv_s⟩ {:.4e} P_fv {:.3e} D_mesh {:.4e} D_b {:.3e} | vib err {:.2e}",
                        b.input_rigid_w,
                        b.parametric_w,
                        b.torque_vibration_w,
                        b.friction_rigid_w,
                        b.friction_vibration_w,
                        b.mesh_damping_w,
                        b.bearing_damping_w,
                        b.vibratory_error()
                    );
                    // a real vibration to balance: the parametric power is not negligible
                    assert!(damping > 0.0 && b.parametric_w > 0.0, "{case}: {b:?}");
                    assert!(b.vibratory_error().abs() < 0.01, "{case}: vibratory balance off by {:.3e}", b.vibratory_error());
                    let (input, loss) = b.totals();
                    // the statement (whole balance); the vibratory one above is the
                    // stricter check, relative to the damping loss alone
                    assert!((input - loss).abs() < 0.01 * loss, "{case}: input {input} W vs loss {loss} W");
                    // rigid-body identity T_p Ω_p − T_g Ω_g = ⟨ΣF v_s⟩
                    let tp_wp = TORQUE_LBIN * LBIN * rpm(4875.0);
                    assert!((b.input_rigid_w - b.friction_rigid_w).abs() < 1e-6 * tp_wp, "{case}: rigid {b:?}");
                    if matches!(fr, FrictionModel::None) {
                        assert_eq!(b.friction_rigid_w, 0.0, "{case}");
                        assert_eq!(b.friction_vibration_w, 0.0, "{case}");
                    } else {
                        // ⟨ΣF v_s⟩ is the friction power ⟨Σ|F v_s|⟩ the solution reports
                        // wherever no pair is in tension (always with separation)
                        let sol = simulate(&Plant::new(&cfg.pair, &cfg.rig, &fr, &s), &mesh, &op(TORQUE_LBIN, 4875.0)).unwrap();
                        if f == Formulation::Separation || !sol.contact_lost {
                            assert!(rel(b.friction_rigid_w, sol.metrics.friction_power_w) < 1e-6, "{case}: {b:?}");
                        }
                    }
                }
            }
        }
    }
}

#[test]
fn the_balance_error_shrinks_under_time_step_refinement() {
    let cfg = config("nasa-28t.toml");
    let mesh = relief_profile(&cfg.pair, TORQUE_LBIN * LBIN, 256, 20e-6, 4.5e-3);
    for f in [Formulation::Linear, Formulation::Separation] {
        let mut errs = Vec::new();
        for h in [2.0, 1.0, 0.5, 0.25] {
            // steps bounded by ω_max h alone (16 samples per period, no mode rule)
            let s = DynamicSettings { formulation: f, max_omega_h: h, ..settings(16) };
            let b = balance(&cfg, &mesh, &coulomb(0.04), s, 10000.0);
            assert_eq!(b.status, SteadyStatus::Converged);
            errs.push(b.vibratory_error().abs());
        }
        eprintln!("{f:?}: vibratory balance error at ω_max h = 2, 1, 0.5, 0.25: {errs:?}");
        // RK4: each halving of the step cuts a discretisation error by ~16 (measured ≥ 10);
        // a modelling inconsistency would stay put
        for k in 0..3 {
            assert!(errs[k + 1] < errs[k] / 4.0, "{f:?}: no convergence {errs:?}");
        }
        assert!(errs[3] < 1e-6, "{f:?}: {errs:?}");
    }
}
