//! 6-DOF spur-pair dynamics with sliding friction (seed §2–4), periodic steady state.
//!
//! # Model (seed eqs. 1–9, 14; conventions of `docs/model.md`)
//!
//! Mesh phase τ = mod(Ω_p r_bp t, λ); with n = floor(σ) = 1 (1 ≤ σ < 2) pair i ∈ {0, 1}
//! sits at s_i = τ + (n − i)λ from A and is in contact while 0 ≤ s_i ≤ Z (pair #1 enters at
//! A at t = 0, pair #0 is then at C). Moment arms (eq. 5): X_pi = L_XA + s_i,
//! X_gi = L_YA − s_i. Mesh period t_c = λ/(Ω_p r_bp).
//!
//! DOFs θ_p, θ_g, x_p, x_g (LOA), y_p, y_g (OLOA). The torsional rigid-body mode is removed
//! with u = r_bp θ_p − r_bg θ_g; the DTE is δ = u + x_p − x_g.
//!
//! - Normal load, eq. (3) with eq. (14), [`Formulation::Linear`]:
//!   N_i = k_i(t) δ + c_i(t) δ̇, k_i = k_eff(s_i).
//!   [`Formulation::Separation`]: N_i = max(0, k_c(s_i)(δ − e(s_i)) + c_i δ̇) for 0 ≤ s_i ≤ Z
//!   (only compressive, contact may be lost).
//! - Mesh damping: c_i = ρ_c k_i with ρ_c = 2ζ_m √(k̄ m_e)/k̄, k̄ = ⟨Σk_eff⟩ over the period,
//!   so Σc_i averages 2ζ_m √(k̄ m_e). (Linear: k_i = k_eff; separation: k_i = k_c, so a pair's
//!   damping acts only through its own contact spring; identical for an unmodified profile.)
//! - Friction, eq. (4): F_i = μ_i N_i, μ_i = [`FrictionModel::mu`] (signed, > 0 in recess) at
//!   the kinematics of s_i (x = s_i − L_AP, ρ_p = X_pi, ρ_g = X_gi, Ω_p, Ω_g = Ω_p/ratio).
//!   The seed's rule (`coulomb-bk-average`) is first made Coulomb at the operating point
//!   ([`FrictionModel::at_operating_point`]).
//!   In the linear formulation μ_i is evaluated at the *static* load at the operating torque,
//!   N_i^static = k_eff,i W/Σk_eff (W = T_p/r_bp; equals the profile's static load when the
//!   profile was built at T_p), so μ_i = μ_i(t) and the system stays linear time-periodic;
//!   F_i = μ_i(t) N_i(t) with the dynamic N_i. The separation formulation uses the dynamic N_i.
//! - Torsion, eqs. (1, 2): J_p θ̈_p = T_p − r_bp ΣN_i − ΣF_i X_pi,
//!   J_g θ̈_g = −T_g + r_bg ΣN_i + ΣF_i X_gi, hence
//!   ü = a₀ − ΣN/m_e − (r_bp/J_p) ΣF_i X_pi − (r_bg/J_g) ΣF_i X_gi,
//!   a₀ = r_bp T_p/J_p + r_bg T_g/J_g, 1/m_e = r_bp²/J_p + r_bg²/J_g.
//!   T_g makes the mean rigid-body acceleration vanish: from
//!   J_p θ̈_p/r_bp + J_g θ̈_g/r_bg = T_p/r_bp − T_g/r_bg − ΣF_i(X_pi/r_bp − X_gi/r_bg),
//!   T_g/r_bg = T_p/r_bp − M̄, M̄ = ⟨ΣF_i(X_pi/r_bp − X_gi/r_bg)⟩ over the steady period.
//!   Linear formulation: the response is proportional to a₀, so M̄ = a₀ M̄₁ from the unit
//!   solution and a₀ = (W/m_e)/(1 + (r_bg²/J_g) M̄₁) exactly (no iteration). Separation: a₀
//!   is updated from M̄ at every shooting iterate.
//! - LOA, eqs. (6, 7): m_p ẍ_p + c_px ẋ_p + k_px x_p + ΣN_i = 0,
//!   m_g ẍ_g + c_gx ẋ_g + k_gx x_g − ΣN_i = 0, c = 2ζ_b √(k m).
//! - OLOA, eqs. (8, 9): m_p ÿ_p + c_py ẏ_p + k_py y_p = ΣF_i, m_g ÿ_g + c_gy ẏ_g + k_gy y_g = −ΣF_i.
//! - Bearing forces (on the gear bodies): F_pbx = −c_px ẋ_p − k_px x_p (mean = ⟨ΣN⟩ =
//!   W − ⟨ΣF_i X_pi⟩/r_bp), F_pby = −c_py ẏ_p − k_py y_p, likewise for the gear.
//!
//! # Extended (corner) contact (`[contact] extent = "extended"`, docs/contact.md §1)
//!
//! When the mesh profile was built with extended contact it carries a corner grid
//! ([`crate::contact::profile::CornerGrid`]) and the dynamics takes the static model's
//! candidates: pair slots at s = τ + mλ, m ∈ {1, 0, −1, 2} (pair #0, pair #1, the pair
//! approaching A, the pair past 2λ), each a candidate on [−λ/2, Z + λ/2]. Outside A–D a
//! pair's stiffness, separation and load are exactly the static model's
//! ([`crate::contact::extended`]): the end-of-path stiffness k(0) before A and k(Z)(h_p/r_bp)²
//! after D, the separation g(s) + e_relief(0 or Z), the torque-equivalent load W_i in the
//! STE coordinate δ (the corner's approach closes one for one with δ, as in the static model).
//!
//! - Separation formulation: N_i = max(0, k_c(s_i)(δ − e(s_i)) + c_i δ̇) on every slot, the
//!   corner gap entering as separation; contact start and end follow from the dynamics.
//! - Linear formulation: k_i = k_eff(s_i) = W_i^static/δ^static of the *extended* static
//!   solution at the operating torque (eq. 14 applied to every loaded candidate), so that
//!   Σ k_eff,i δ^static = W holds with the corner pairs included and the quasi-static limit
//!   of the dynamics is the extended static solution, pair load for pair load. (Keeping the
//!   A–D k_eff of the extended solution and dropping the corner pairs would carry only
//!   W − ΣW_corner at the static approach: the consistent choice is the one above.) A pair is
//!   in the linear model where its static load is > 0; its k_eff falls continuously to 0 at
//!   the static contact start and end.
//! - Friction at a corner (equations in [`crate::contact::extended`]): the contact point Q
//!   is the tip corner (gear's before A, pinion's after D), the normal u_c the mating
//!   involute's normal through Q; the friction moment arms are X_p^c = (Q − O_p)·u_c and
//!   X_g^c = −(Q − O_g)·u_c, the sliding velocity v_s = Ω_p X_p^c − Ω_g X_g^c (negative
//!   before A, positive after D), the friction law is evaluated at x = s − L_AP, ρ_p = X_p^c,
//!   ρ_g = X_g^c.
//!   They replace X_pi, X_gi in the torsion equation and in M̄, so the energy balance keeps
//!   its form (rigid-body friction power ⟨ΣF v_s⟩, vibratory ΣF(X_p θ̇_p − X_g θ̇_g − ẏ_p + ẏ_g)).
//! - Neglected, first order in the normal's tilt γ from the LOA (3.8° at 1 mm outside A or
//!   D on the NASA pair, ≈ 3° where its corner load ends at 400 lb-in): the OLOA component
//!   N sin γ of a corner's normal load (a few % of that load) and the LOA
//!   component F sin γ of its friction (the force directions stay LOA and OLOA, so the
//!   y-DOFs still do not feed back into the mesh), and the difference of the normal's other
//!   moment arm (about the gear before A, about the pinion after D) from its base radius
//!   beyond what the torque-equivalent load already holds. The static model makes the same
//!   STE-coordinate idealisation.
//! - Not modelled: the corner's own curvature in the lubricated friction laws
//!   (Benedict–Kelley, Xu–Kahraman). They take ρ_p = X_p^c, ρ_g = X_g^c, the rolling radii
//!   that give the surface speeds; at a corner one body touches with its tip edge (radius
//!   near zero, or the edge round), so their effective radius and Hertz pressure there are
//!   those of two involutes. Coulomb and the smooth law do not use them.
//! - Mesh damping c_i = ρ_c k_i on every slot; k̄ = (1/λ)∫ k_eff ds over the corner grid.
//! - Meshing events: A and D are no longer jumps (k and e are continuous there; k_eff
//!   is continuous too), the pitch-point events are kept; the step at τ = Z − λ stays.
//! - Outputs: the outer slots are `outer_normal_load_n` etc.; ΣN and ΣF include them;
//!   [`tooth_load_series`] follows one tooth through all four slots.
//! - Kinematic excitation with extended contact is refused (an error naming `contact.extent`).
//!
//! With contact on A–D (no corner grid) only slots 0 and 1 exist and every expression is
//! the one above term for term (outputs byte-identical, `tests/extended_dynamics.rs`).
//!
//! # Housing DOFs (optional; support-model spec layout (c), `docs/model.md` §6b)
//!
//! With `[rig.*_support.housing]` each gear's bearing springs end on a housing mass m_h
//! (x_hp, x_hg, y_hp, y_hg) on a mount k_h, c_h = 2ζ_h √(k_h m_h) to ground:
//! m_p ẍ_p + c_px (ẋ_p − ẋ_hp) + k_px (x_p − x_hp) + ΣN = 0,
//! m_hp ẍ_hp + c_hp ẋ_hp + k_hp x_hp − k_px (x_p − x_hp) − c_px (ẋ_p − ẋ_hp) = 0, likewise
//! for the gear (mesh force −ΣN) and off the LOA (±ΣF). The mesh law uses x_p, x_g only.
//! The reported bearing forces are then the forces into ground, F_gnd = −k_h x_h − c_h ẋ_h
//! (without housing: F_b above, the force into the rigid housing); ⟨F_gnd⟩ = ⟨F_b⟩.
//! A mean-stiffness mode at ω ≤ 1e-6 ω_max gives [`SteadyStatus::ZeroFrequencyMode`].
//!
//! # Solution
//!
//! (u, x_p, x_g[, x_hp, x_hg]) and their rates form a 6- (10-) state LTV subsystem ż = A(t) z + a₀ e₄ (friction
//! torque feeds back into u); y_p, y_g are LTI oscillators driven by ΣF(t) and do not feed
//! back. One mesh period is integrated with fixed-step classical RK4 on a grid of
//! `steps_per_cycle` uniform intervals with the meshing events inserted as step boundaries
//! (pair #0 exit at τ = s_B = Z − λ, the pitch point of each pair; pair entry at τ = 0 is the
//! period boundary); each step evaluates the coefficients with the one-sided limits of that
//! step (a step never straddles a jump), so the scheme keeps its 4th order through the
//! discontinuities of k(t) and μ(t). Intervals are sub-divided so that ω_max h ≤
//! `max_omega_h` (ω_max an upper bound of the highest natural frequency), which only acts at
//! low speed. RK4: explicit, 4th order, a few hundred flops a step, no extra dependency;
//! the system is not stiff once ω_max h is bounded.
//!
//! Periodic steady state, linear: monodromy Φ(T) and particular response p(T) (a₀ = 1,
//! z(0) = 0) in one pass over a 6×7 block; z₀ = (I − Φ)⁻¹ p(T) by LU (1-norm condition
//! checked: ill-conditioned ⇒ [`SteadyStatus::Resonant`]; a Floquet multiplier |ρ| ≥ 1 ⇒
//! [`SteadyStatus::Unstable`], parametric instability). The OLOA oscillators are
//! integrated with the same RK4 stages together with their own transition matrices Φ_y(t)
//! and made periodic exactly, y₀ = (I − Φ_y(T))⁻¹ y_part(T). Separation: Newton shooting on
//! the period map with a finite-difference Jacobian from the linear solution, then a
//! stability check of the converged orbit; fallback: long integration with a convergence
//! check, else [`SteadyStatus::NoPeriodicSolution`].
//!
//! # Kinematic excitation
//!
//! [`simulate_excited`] adds a kinematic transmission error ε_i(t) (tooth spacing errors,
//! runout; [`Excitation`]) to each pair's mesh force, N_i = k_i(δ − ε_i) + c_i(δ̇ − ε̇_i), and
//! returns the steady state over the excitation period (one revolution for an integer ratio);
//! equations, tooth bookkeeping and references in [`excitation`].

mod assemble;
pub mod beam;
pub mod campbell;
mod corner;
pub mod excitation;
pub mod friction;
pub mod modal;
pub mod plausibility;
mod power;
mod solver;
mod stages;
pub mod support;
mod system;

use crate::contact::MeshStiffnessProfile;
use crate::geometry::GearPair;
use crate::metrics::DynamicMetrics;
use assemble::Base;
use excitation::KinematicError;
pub use excitation::{excitation_period_cycles, kinematic_error_series, pair_teeth, Excitation};
use friction::{FrictionError, FrictionModel};
pub use power::{power_balance, PowerBalance};
use serde::{Deserialize, Serialize};
use solver::LinearStart;
pub use support::Rig;
use system::Params;
pub use system::MAX_OUTPUT_SAMPLES;

/// Normal-load formulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "lowercase")]
pub enum Formulation {
    /// The paper's linear form N_i = k_eff δ + c δ̇ (eqs. 3, 14): linear time-periodic.
    Linear,
    /// N_i = max(0, k_c (δ − e) + c δ̇): contact loss allowed (nonlinear).
    Separation,
}

impl std::str::FromStr for Formulation {
    type Err = DynamicsError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "linear" => Ok(Formulation::Linear),
            "separation" => Ok(Formulation::Separation),
            other => Err(DynamicsError::Invalid {
                field: "formulation".into(),
                message: format!("unknown formulation `{other}`; allowed: linear, separation"),
            }),
        }
    }
}

impl std::fmt::Display for Formulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Formulation::Linear => "linear",
            Formulation::Separation => "separation",
        })
    }
}

/// Operating point.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OperatingPoint {
    /// Mean pinion torque T_p (N·m), > 0.
    pub torque_nm: f64,
    /// Pinion speed Ω_p (rad/s), > 0.
    pub speed_rad_s: f64,
}

/// Solver settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DynamicSettings {
    /// Uniform output samples (and minimum RK4 steps) per mesh period, 16…2²⁰.
    /// For full 4th order, use a multiple of the profile's positions per cycle (its kinks
    /// then fall on step boundaries).
    pub steps_per_cycle: usize,
    /// Mesh periods in the output series (≥ 2).
    pub output_cycles: usize,
    /// Normal-load formulation.
    pub formulation: Formulation,
    /// Bound on ω_max h for the RK4 step (0 < · ≤ 2.5; default 0.5).
    pub max_omega_h: f64,
    /// Tolerances and iteration limits of the steady-state solvers.
    #[serde(default)]
    pub tolerances: SolverTolerances,
    /// Minimum output samples per period of the system's highest natural frequency (the
    /// system frozen at the largest Σk of the period, [`modal::natural_modes`]): the samples per mesh period
    /// become the smallest multiple of `steps_per_cycle` that gives at least this many, so
    /// a p-p value read off the samples misses a peak of that mode by at most
    /// 1 − cos(π/N) (0.5 % at N = 32). 0 = exactly `steps_per_cycle` (an explicit override).
    #[serde(default = "default_samples_per_mode_period")]
    pub samples_per_mode_period: usize,
}

fn default_samples_per_mode_period() -> usize {
    32
}

impl Default for DynamicSettings {
    fn default() -> Self {
        DynamicSettings {
            steps_per_cycle: 256,
            output_cycles: 2,
            formulation: Formulation::Linear,
            max_omega_h: 0.5,
            tolerances: SolverTolerances::default(),
            samples_per_mode_period: default_samples_per_mode_period(),
        }
    }
}

/// Tolerances and iteration limits of the steady-state solvers (see the module docs,
/// "Solution"). The defaults are the values every published result of gearopt used.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverTolerances {
    /// Largest 1-norm condition number of I − Φ(T) accepted before the linear steady
    /// state is called [`SteadyStatus::Resonant`] (default 1e13: a few digits left in f64).
    pub condition_limit: f64,
    /// Newton shooting: largest number of iterations (default 40).
    pub newton_iterations: usize,
    /// Newton shooting: relative periodicity defect ‖P(z) − z‖/‖z‖ that counts as
    /// periodic (default 1e-10).
    pub newton_tolerance: f64,
    /// Newton shooting: relative change of the torque-balance forcing a₀ that counts as
    /// converged (default 1e-12).
    pub forcing_tolerance: f64,
    /// A periodic orbit is stable when its largest Floquet multiplier is below 1 + this
    /// (default 1e-6: finite-difference Jacobian noise).
    pub stability_margin: f64,
    /// Fallback long integration: periodicity defect that counts as settled (default 1e-9).
    pub integration_tolerance: f64,
    /// Fallback long integration: largest number of mesh periods (default 3000; over a
    /// revolution of P mesh cycles, max(3000/P, 100) revolutions).
    pub integration_periods: usize,
}

impl Default for SolverTolerances {
    fn default() -> Self {
        SolverTolerances {
            condition_limit: 1e13,
            newton_iterations: 40,
            newton_tolerance: 1e-10,
            forcing_tolerance: 1e-12,
            stability_margin: 1e-6,
            integration_tolerance: 1e-9,
            integration_periods: 3000,
        }
    }
}

/// The dynamic model of one gear pair on its rig, apart from the mesh stiffness profile
/// (which depends on the design and the torque) and the operating point: the pair's
/// masses and geometry, the bearing supports, the friction law and the solver settings.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    /// The pair (geometry, masses, inertias).
    pub pair: GearPair,
    /// Bearing supports and damping ratios.
    pub rig: Rig,
    /// Friction coefficient model (seed §3).
    pub friction: FrictionModel,
    /// Solver settings.
    pub settings: DynamicSettings,
    /// Kinematic transmission-error excitation (tooth spacing errors, runout); empty for
    /// the mesh-periodic model. With excitation, [`simulate`] solves over the excitation
    /// period ([`simulate_excited`]).
    pub excitation: Vec<Excitation>,
}

impl Plant {
    /// A plant from borrowed parts (cloned), without kinematic excitation.
    pub fn new(pair: &GearPair, rig: &Rig, friction: &FrictionModel, settings: &DynamicSettings) -> Plant {
        Plant { pair: pair.clone(), rig: rig.clone(), friction: friction.clone(), settings: *settings, excitation: vec![] }
    }

    /// The same plant with another friction model.
    pub fn with_friction(&self, friction: FrictionModel) -> Plant {
        Plant { friction, ..self.clone() }
    }

    /// The same plant with other solver settings.
    pub fn with_settings(&self, settings: DynamicSettings) -> Plant {
        Plant { settings, ..self.clone() }
    }
}

/// Bad input to the dynamic analysis (numerical outcomes are a [`SteadyStatus`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DynamicsError {
    /// A parameter is out of range.
    #[error("`{field}`: {message}")]
    Invalid {
        /// The parameter, e.g. `operating.speed_rad_s`.
        field: String,
        /// What is wrong and what is allowed.
        message: String,
    },
    /// Invalid friction model parameters.
    #[error(transparent)]
    Friction(#[from] FrictionError),
}

/// Outcome of the steady-state search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum SteadyStatus {
    /// A stable periodic steady state was found.
    Converged,
    /// The periodic solution exists but a Floquet multiplier has |ρ| ≥ 1 (parametric
    /// instability): the rig would not settle to it. The series are still filled.
    Unstable {
        /// Largest |ρ|.
        max_multiplier: f64,
    },
    /// I − Φ(T) is singular or ill-conditioned (a multiplier ≈ 1: resonance without damping).
    Resonant {
        /// 1-norm condition number of I − Φ(T).
        condition: f64,
    },
    /// No period-1 solution found (e.g. subharmonic or chaotic response).
    NoPeriodicSolution {
        /// Last relative periodicity defect.
        residual: f64,
    },
    /// The integration produced non-finite values.
    NonFinite,
    /// The mean-stiffness system has a mode at (numerically) zero frequency, ω_min ≤
    /// 1e-6 ω_max (a support or housing so soft that its stiffness is lost in the rounding of
    /// the stiffest one): no steady state exists; nothing was integrated.
    ZeroFrequencyMode {
        /// Name of the mode ([`modal::Mode::name`]).
        mode: String,
        /// Its frequency (Hz).
        #[serde(rename = "frequency_Hz")]
        frequency_hz: f64,
    },
    /// A periodic solution was found, but no tooth pair is in contact (ΣN ≤ 0) for more
    /// than `limit` of the period ([`plausibility::NO_CONTACT_FRACTION_LIMIT`]): total or
    /// near-total contact loss, not a state of a transmitting pair. The series are filled.
    ContactLoss {
        /// Fraction of the period with ΣN ≤ 0.
        no_contact_fraction: f64,
        /// The limit it exceeds.
        limit: f64,
    },
    /// A periodic solution was found, but a p-p value is beyond its physical bound (DTE
    /// above the pinion tooth depth, mesh or bearing force above 100 W; see
    /// [`plausibility`]). The series are filled.
    ImplausibleAmplitude {
        /// The quantity, as its metric key (`dte_pp_m`, `bearing_loa_pp_N`, …).
        quantity: String,
        /// Its value (SI).
        value: f64,
        /// The bound it exceeds (SI).
        bound: f64,
    },
}

impl SteadyStatus {
    /// True for [`SteadyStatus::Converged`].
    pub fn is_converged(&self) -> bool {
        matches!(self, SteadyStatus::Converged)
    }
}

/// How the steady state was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SolveMethod {
    /// Exact periodic solution of the linear system from the monodromy matrix.
    Monodromy,
    /// Newton shooting on the period map.
    Shooting,
    /// Long time integration until periodic.
    Integration,
}

/// Periodic steady state of one operating point, sampled uniformly over
/// `output_cycles` mesh periods from t = 0 (pair #1 entering at A).
#[derive(Debug, Clone, Serialize)]
pub struct DynamicSolution {
    /// Outcome; the series are empty for `Resonant`, `NonFinite`, `NoPeriodicSolution`,
    /// filled (but not a state of the rig) for `ContactLoss`, `ImplausibleAmplitude`.
    pub status: SteadyStatus,
    /// Formulation used.
    pub formulation: Formulation,
    /// Solver used for the steady state.
    pub method: SolveMethod,
    /// Newton iterations or integrated periods.
    pub iterations: usize,
    /// Largest Floquet multiplier modulus (NaN if not computed).
    pub max_multiplier: f64,
    /// Operating point.
    pub operating: OperatingPoint,
    /// Gear (braking) torque T_g balancing T_p with the mean friction torque (N·m).
    pub gear_torque_nm: f64,
    /// Mesh period t_c (s).
    pub mesh_period_s: f64,
    /// Output samples per mesh period.
    pub samples_per_cycle: usize,
    /// RK4 steps per mesh period actually used (events and sub-steps included).
    pub integration_steps_per_cycle: usize,
    /// Sample times (s), uniform, `output_cycles · samples_per_cycle` values.
    pub time_s: Vec<f64>,
    /// Dynamic transmission error δ = r_bp θ_p − r_bg θ_g + x_p − x_g (m).
    pub dte_m: Vec<f64>,
    /// Static transmission error W/Σk_eff (m).
    pub ste_m: Vec<f64>,
    /// Normal load of pair #0 and #1 (seed labelling, relabelled each mesh cycle), N.
    pub normal_load_n: [Vec<f64>; 2],
    /// Friction force on the pinion of pair #0 and #1 (N), +μN in recess.
    pub friction_force_n: [Vec<f64>; 2],
    /// Friction coefficient μ_i used (signed).
    pub mu: [Vec<f64>; 2],
    /// Sliding velocity v_si = Ω_p X_pi − Ω_g X_gi (m/s), 0 out of contact.
    pub sliding_velocity_m_s: [Vec<f64>; 2],
    /// Extended contact only (empty, and not serialised, with contact on A–D): normal
    /// (torque-equivalent) load of the pair approaching A (s = τ − λ) and of the pair at
    /// s = τ + 2λ past D (N); pair #0's corner contact past D is in `normal_load_n[0]`.
    #[serde(skip_serializing_if = "outer_is_empty")]
    pub outer_normal_load_n: [Vec<f64>; 2],
    /// Friction force on the pinion of the outer pairs (N), as `outer_normal_load_n`.
    #[serde(skip_serializing_if = "outer_is_empty")]
    pub outer_friction_force_n: [Vec<f64>; 2],
    /// μ of the outer pairs (signed), as `outer_normal_load_n`.
    #[serde(skip_serializing_if = "outer_is_empty")]
    pub outer_mu: [Vec<f64>; 2],
    /// Sliding velocity of the outer pairs at their corner (m/s), as `outer_normal_load_n`.
    #[serde(skip_serializing_if = "outer_is_empty")]
    pub outer_sliding_velocity_m_s: [Vec<f64>; 2],
    /// ΣN_i (N).
    pub normal_load_total_n: Vec<f64>,
    /// ΣF_i on the pinion (N).
    pub friction_force_total_n: Vec<f64>,
    /// Pinion LOA displacement x_p (m).
    pub x_pinion_m: Vec<f64>,
    /// Gear LOA displacement x_g (m).
    pub x_gear_m: Vec<f64>,
    /// Pinion OLOA displacement y_p (m).
    pub y_pinion_m: Vec<f64>,
    /// Gear OLOA displacement y_g (m).
    pub y_gear_m: Vec<f64>,
    /// F_pbx = −c ẋ_p − k x_p (N).
    pub bearing_pinion_loa_n: Vec<f64>,
    /// F_pby = −c ẏ_p − k y_p (N).
    pub bearing_pinion_oloa_n: Vec<f64>,
    /// F_gbx = −c ẋ_g − k x_g (N).
    pub bearing_gear_loa_n: Vec<f64>,
    /// F_gby = −c ẏ_g − k y_g (N).
    pub bearing_gear_oloa_n: Vec<f64>,
    /// Period mean of the pinion friction torque ⟨ΣF_i X_pi⟩ (N·m), exact quadrature.
    pub mean_friction_torque_pinion_nm: f64,
    /// Metrics of the series.
    pub metrics: DynamicMetrics,
    /// ‖x(T) − x(0)‖/‖x(0)‖ of the full state (velocities scaled by 1/(2π/t_c)).
    pub periodic_residual: f64,
    /// Contact lost somewhere in the period: ΣN ≤ 0, or a pair with static load has N ≤ 0
    /// (for the linear formulation: tension, i.e. the linear model is not valid there).
    pub contact_lost: bool,
    /// Fraction of the period (samples) with contact loss as above.
    pub contact_loss_fraction: f64,
}

fn outer_is_empty(v: &[Vec<f64>; 2]) -> bool {
    v.iter().all(Vec::is_empty)
}

/// Validates the inputs and computes the periodic steady state (over one mesh period;
/// over the excitation period when the plant has kinematic excitation).
///
/// Errors only for bad input (a message names the field); numerical trouble is the
/// solution's [`DynamicSolution::status`].
pub fn simulate(plant: &Plant, mesh: &MeshStiffnessProfile, op: &OperatingPoint) -> Result<DynamicSolution, DynamicsError> {
    if !plant.excitation.is_empty() {
        return simulate_excited(plant, mesh, op, &plant.excitation);
    }
    let p = Params::new(plant, mesh, op)?;
    // The Benedict–Kelley-average rule becomes Coulomb with this point's μ_avg.
    let friction = plant.friction.at_operating_point(&plant.pair, mesh, op.speed_rad_s);
    let sol = match (p.beam.map(|b| b.modes), p.housing.is_some()) {
        (Some(1), _) | (None, true) => simulate_n::<10, 4, 110>(plant, &friction, mesh, op, &p),
        (Some(2), _) => simulate_n::<14, 6, 210>(plant, &friction, mesh, op, &p),
        (Some(3), _) => simulate_n::<18, 8, 342>(plant, &friction, mesh, op, &p),
        (Some(_), _) => simulate_n::<22, 10, 506>(plant, &friction, mesh, op, &p),
        (None, false) => simulate_n::<6, 2, 42>(plant, &friction, mesh, op, &p),
    };
    Ok(plausibility::classify(sol, &plant.pair))
}

/// [`simulate`] with `N` LOA states and `Y` OLOA states per gear (6, 2 without housing;
/// 10, 4 with the housing DOFs); `NN` = N (N + 1), the monodromy block.
fn simulate_n<const N: usize, const Y: usize, const NN: usize>(
    plant: &Plant,
    friction: &FrictionModel,
    mesh: &MeshStiffnessProfile,
    op: &OperatingPoint,
    p: &Params,
) -> DynamicSolution {
    let settings = &plant.settings;
    if let Some(st) = zero_mode_status(plant, p) {
        return Base { p, op: *op, settings, n_steps: 0, pass_cycles: 1, out_cycles: settings.output_cycles }.failed(
            st,
            SolveMethod::Monodromy,
            0,
            f64::NAN,
        );
    }
    let n_out = p.samples_per_cycle;
    let lp = match solver::LinearPeriod::<N>::new::<NN>(p, mesh, friction, settings.max_omega_h) {
        Ok(lp) => lp,
        Err((status, n_steps)) => {
            return Base { p, op: *op, settings, n_steps, pass_cycles: 1, out_cycles: settings.output_cycles }.failed(
                status,
                SolveMethod::Monodromy,
                0,
                f64::NAN,
            )
        }
    };
    let (steps, lin, z_unit, mult) = (&lp.steps, &lp.lin, lp.z_unit, lp.mult);
    let base = Base { p, op: *op, settings, n_steps: steps.len(), pass_cycles: 1, out_cycles: settings.output_cycles };
    let pass = solver::output_pass::<N, Y>(lin, steps, &lp.st, &z_unit, 1.0, n_out);
    let mbar1 = pass.q[0] / p.period;
    let a0 = p.w * p.inv_me / (1.0 + p.rbg * p.rbg_over_jg * mbar1);
    let sol = if !(a0.is_finite() && a0 > 0.0) {
        base.failed(SteadyStatus::NonFinite, SolveMethod::Monodromy, 0, mult)
    } else {
        match settings.formulation {
            Formulation::Linear => base.assemble(&pass, &z_unit, a0, lp.status(), SolveMethod::Monodromy, 0, mult, Formulation::Linear),
            Formulation::Separation => {
                let (sep, st_sep) = lp.separation();
                let z_lin = z_unit.map(|v| v * a0);
                let sh = solver::shoot(&sep, steps, &st_sep, z_lin, a0);
                if matches!(sh.status, SteadyStatus::NoPeriodicSolution { .. } | SteadyStatus::NonFinite) {
                    base.failed(sh.status, sh.method, sh.iterations, sh.max_multiplier)
                } else {
                    let pass = solver::output_pass::<N, Y>(&sep, steps, &st_sep, &sh.z0, sh.a0, n_out);
                    base.assemble(&pass, &sh.z0, 1.0, sh.status, sh.method, sh.iterations, sh.max_multiplier, Formulation::Separation)
                }
            }
        }
    };
    lp.recycle();
    sol
}

/// As [`simulate`] with the kinematic transmission-error excitation `excitation` (summed;
/// see [`excitation`] for the equations, signs and tooth numbering).
///
/// The steady state is periodic over P = [`excitation_period_cycles`] mesh cycles (one
/// revolution of the larger gear; integer ratios only, otherwise an error on
/// `pair.gear.teeth`). The series cover `output_cycles` rounded up to a multiple of P
/// (at least P) mesh cycles from t = 0, when pinion tooth 0 enters at A on gear tooth 0;
/// during mesh cycle c, pair #1 is pinion tooth c mod z_p and pair #0 tooth (c − 1) mod z_p
/// ([`pair_teeth`]; [`tooth_load_series`] with `entry_cycle = j` follows tooth j).
/// `ste_m` stays the unexcited STE W/Σk_eff, so DTE − STE shows the effect of ε.
/// `contact_loss_fraction` and the means are over the period; `periodic_residual` is the
/// defect over the period. With no (or all-zero) excitation the result equals [`simulate`]
/// tiled over the period.
pub fn simulate_excited(
    plant: &Plant,
    mesh: &MeshStiffnessProfile,
    op: &OperatingPoint,
    excitation: &[Excitation],
) -> Result<DynamicSolution, DynamicsError> {
    let p = Params::new(plant, mesh, op)?;
    if mesh.corner.is_some() && !excitation.is_empty() {
        return Err(DynamicsError::Invalid {
            field: "contact.extent".into(),
            message: "kinematic excitation (spacing errors, runout) is not modelled with extended contact: use extent = \"path\"".into(),
        });
    }
    let ke = KinematicError::new(&plant.pair, p.lambda, p.period, excitation)?;
    let friction = plant.friction.at_operating_point(&plant.pair, mesh, op.speed_rad_s);
    let sol = match (p.beam.map(|b| b.modes), p.housing.is_some()) {
        (Some(1), _) | (None, true) => simulate_excited_n::<10, 4, 110>(plant, &friction, mesh, op, &p, ke),
        (Some(2), _) => simulate_excited_n::<14, 6, 210>(plant, &friction, mesh, op, &p, ke),
        (Some(3), _) => simulate_excited_n::<18, 8, 342>(plant, &friction, mesh, op, &p, ke),
        (Some(_), _) => simulate_excited_n::<22, 10, 506>(plant, &friction, mesh, op, &p, ke),
        (None, false) => simulate_excited_n::<6, 2, 42>(plant, &friction, mesh, op, &p, ke),
    };
    Ok(plausibility::classify(sol, &plant.pair))
}

/// [`simulate_excited`] with `N` LOA states and `Y` OLOA states per gear; `NN` = N (N + 1).
fn simulate_excited_n<const N: usize, const Y: usize, const NN: usize>(
    plant: &Plant,
    friction: &FrictionModel,
    mesh: &MeshStiffnessProfile,
    op: &OperatingPoint,
    p: &Params,
    mut ke: KinematicError,
) -> DynamicSolution {
    let settings = &plant.settings;
    let cycles = ke.cycles;
    if let Some(st) = zero_mode_status(plant, p) {
        let out_cycles = settings.output_cycles.div_ceil(cycles).max(1) * cycles;
        return Base { p, op: *op, settings, n_steps: 0, pass_cycles: cycles, out_cycles }.failed(st, SolveMethod::Monodromy, 0, f64::NAN);
    }
    let out_cycles = settings.output_cycles.div_ceil(cycles).max(1) * cycles;
    let n_out = p.samples_per_cycle;
    // a₀-driven part: mesh-periodic, the unexcited solution per unit a₀
    let lp = match solver::LinearPeriod::<N>::new::<NN>(p, mesh, friction, settings.max_omega_h) {
        Ok(lp) => lp,
        Err((status, n_steps)) => {
            return Base { p, op: *op, settings, n_steps, pass_cycles: cycles, out_cycles }.failed(
                status,
                SolveMethod::Monodromy,
                0,
                f64::NAN,
            )
        }
    };
    let (steps, lin, st_lin, phi, z_unit, mult) = (&lp.steps, &lp.lin, &lp.st, lp.phi, lp.z_unit, lp.mult);
    ke.bind(steps);
    let base = Base { p, op: *op, settings, n_steps: steps.len(), pass_cycles: cycles, out_cycles };
    let (_, mbar1) = solver::period_map(lin, steps, st_lin, &z_unit, 1.0);
    // ε-driven part (a₀ = 0), periodic over the P cycles: Φ_rev = Φ_mesh^P
    let (z_eps, mbar_eps) = if ke.zero {
        ([0.0; N], 0.0)
    } else {
        let (q, _) = solver::excited_map(lin, steps, st_lin, &ke, &[0.0; N], 0.0);
        let mut phi_rev = phi;
        for _ in 1..cycles {
            phi_rev = phi * phi_rev;
        }
        let q = nalgebra::SVector::<f64, N>::from_column_slice(&q);
        let z0 = match solver::linear_start(&phi_rev, &q, p.tol.condition_limit) {
            LinearStart::Ok { z0, .. } => z0,
            LinearStart::Resonant { condition } => {
                return base.failed(SteadyStatus::Resonant { condition }, SolveMethod::Monodromy, 0, mult);
            }
        };
        let (_, m) = solver::excited_map(lin, steps, st_lin, &ke, &z0, 0.0);
        (z0, m)
    };
    // torque balance over the period: a₀ = W/m_e − (r_bg²/J_g)(a₀ M̄₁ + M̄_ε)
    let r = p.rbg * p.rbg_over_jg;
    let a0 = (p.w * p.inv_me - r * mbar_eps) / (1.0 + r * mbar1);
    if !(a0.is_finite() && a0 > 0.0) {
        return base.failed(SteadyStatus::NonFinite, SolveMethod::Monodromy, 0, mult);
    }
    let mut z_lin = [0.0; N];
    for i in 0..N {
        z_lin[i] = a0 * z_unit[i] + z_eps[i];
    }
    match settings.formulation {
        Formulation::Linear => {
            let pass = solver::output_pass_ex::<N, Y>(lin, steps, st_lin, &ke, &z_lin, a0, n_out);
            base.assemble(&pass, &z_lin, 1.0, lp.status(), SolveMethod::Monodromy, 0, mult, Formulation::Linear)
        }
        Formulation::Separation => {
            let (sep, st_sep) = lp.separation();
            let map = |z: &[f64; N], a: f64| solver::excited_map(&sep, steps, &st_sep, &ke, z, a);
            let sh = solver::shoot_map(p, &map, z_lin, a0, (p.tol.integration_periods / cycles).max(100));
            if matches!(sh.status, SteadyStatus::NoPeriodicSolution { .. } | SteadyStatus::NonFinite) {
                return base.failed(sh.status, sh.method, sh.iterations, sh.max_multiplier);
            }
            let pass = solver::output_pass_ex::<N, Y>(&sep, steps, &st_sep, &ke, &sh.z0, sh.a0, n_out);
            base.assemble(&pass, &sh.z0, 1.0, sh.status, sh.method, sh.iterations, sh.max_multiplier, Formulation::Separation)
        }
    }
}

/// [`SteadyStatus::ZeroFrequencyMode`] when the lowest mode of the mean-stiffness system is
/// at ω ≤ 1e-6 ω_max ([`Params::mode_range_hz`]).
fn zero_mode_status(plant: &Plant, p: &Params) -> Option<SteadyStatus> {
    let (f, f_max) = p.mode_range_hz?;
    if f > 1e-6 * f_max {
        return None; // resolved (false for NaN)
    }
    // the failure path names the mode: the full modal analysis, as `gearopt modes` gives it
    let modes = modal::natural_modes(&plant.pair, &plant.rig, p.k_mean);
    let lowest = modes.into_iter().min_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz))?;
    Some(SteadyStatus::ZeroFrequencyMode { mode: lowest.name, frequency_hz: lowest.frequency_hz })
}

/// Load on one instrumented pinion tooth over the output window.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ToothLoadSeries {
    /// Sample times (s), as [`DynamicSolution::time_s`].
    pub time_s: Vec<f64>,
    /// Normal load on the tooth (N), 0 out of contact.
    pub normal_load_n: Vec<f64>,
    /// Friction force on the tooth (N, on the pinion, +μN in recess), 0 out of contact.
    pub friction_force_n: Vec<f64>,
}

/// The load on ONE pinion tooth as it rolls through mesh: the tooth enters at A at the
/// start of mesh cycle `entry_cycle` (and every `pinion_teeth` cycles after, and before);
/// during that cycle it is pair #1, during the next one pair #0 (until it leaves at D),
/// and it is out of contact for the remaining `pinion_teeth − 2` cycles. With extended
/// contact it is also the approaching pair during the cycle before (its corner contact
/// before A) and the outer pair past D during the cycle after pair #0 (≥ 4 teeth).
/// Returns empty series for a failed solution or fewer than 2 teeth.
pub fn tooth_load_series(solution: &DynamicSolution, pinion_teeth: u32, entry_cycle: usize) -> ToothLoadSeries {
    let n = solution.samples_per_cycle;
    let len = solution.time_s.len();
    let teeth = pinion_teeth as usize;
    let mut out = ToothLoadSeries { time_s: solution.time_s.clone(), normal_load_n: vec![0.0; len], friction_force_n: vec![0.0; len] };
    if teeth < 2 || n == 0 || solution.normal_load_n[0].len() != len {
        out.time_s.clear();
        out.normal_load_n.clear();
        out.friction_force_n.clear();
        return out;
    }
    let outer = !solution.outer_normal_load_n[0].is_empty() && teeth >= 4;
    for cycle in 0..len.div_ceil(n) {
        let r = (cycle + teeth - entry_cycle % teeth) % teeth;
        let (load, friction) = match r {
            0 => (&solution.normal_load_n[1], &solution.friction_force_n[1]),
            1 => (&solution.normal_load_n[0], &solution.friction_force_n[0]),
            2 if outer => (&solution.outer_normal_load_n[1], &solution.outer_friction_force_n[1]),
            _ if outer && r == teeth - 1 => (&solution.outer_normal_load_n[0], &solution.outer_friction_force_n[0]),
            _ => continue,
        };
        let js = cycle * n..((cycle + 1) * n).min(len);
        out.normal_load_n[js.clone()].copy_from_slice(&load[js.clone()]);
        out.friction_force_n[js.clone()].copy_from_slice(&friction[js]);
    }
    out
}
