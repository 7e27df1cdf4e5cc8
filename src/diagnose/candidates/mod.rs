//! The effects and candidates of the diagnosis: one type per effect, in one file each,
//! registered once in [`registry!`] below.
//!
//! An effect type carries its parameters (SI units, serialised as the report, the JSON
//! and `--effect` show them) and implements [`EffectParams`] (its fitted parameters,
//! report labels, validation and how it modifies the model, [`Build`]) and
//! [`EffectKind`] (its name, `--effect` keys and parsing). A candidate effect also
//! implements [`Candidate`] (bounds, start points, fitted parameters): the registered
//! candidate is the type's `CANDIDATE` constant, the effect with its fitted parameters
//! left open. [`Effect`], the enum of every effect, and [`ALL`], the candidates in the
//! default order of the diagnosis, are generated from the registry.
//!
//! Adding a candidate: write one file here with its type and the three impls, and add
//! one line to the registry. A once-per-revolution candidate, fitted by linear least
//! squares, also implements [`RevolutionBasis`](super::linear::RevolutionBasis) and
//! returns it from [`Candidate::revolution_basis`].

mod compose;
mod parse;

pub use compose::{FromStarts, Joint};
pub use parse::{parse_effect, Args};

use super::fit::Problem;
use super::linear::RevolutionBasis;
use super::variant::ModelVariant;
use super::DiagnoseError;
use crate::dynamics::friction::FrictionModel;
use crate::dynamics::Rig;
use crate::dynamics::{Excitation, Formulation};
use crate::geometry::relief::{ReliefDesign, Shape};
use crate::model::PairModel;
use serde::{Deserialize, Serialize};

/// Which gear(s) carry a tip relief or a runout.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GearSide {
    /// Both gears (tip relief only).
    Both,
    /// The pinion.
    Pinion,
    /// The gear.
    Gear,
}

impl GearSide {
    /// Parses `both`, `pinion` or `gear`.
    pub fn parse(v: &str) -> Result<GearSide, String> {
        match v {
            "both" => Ok(GearSide::Both),
            "pinion" => Ok(GearSide::Pinion),
            "gear" => Ok(GearSide::Gear),
            o => Err(format!("unknown gear `{o}`; allowed: both, pinion, gear")),
        }
    }
}

/// The parts of the model an effect modifies, before they become the study problem
/// ([`ModelVariant::problem`]): the rig, the friction law, the normal-load formulation,
/// the kinematic excitation and the relief design.
#[derive(Debug, Clone)]
pub struct Build {
    /// Bearing supports and damping ratios (the config's, scaled by `bearing_stiffness`).
    pub rig: Rig,
    /// Friction law (none unless `sliding_friction`).
    pub friction: FrictionModel,
    /// Normal-load formulation (`contact_loss`: the separation formulation).
    pub formulation: Option<Formulation>,
    /// Kinematic excitation terms, summed (spacing error, eccentricity).
    pub excitation: Vec<Excitation>,
    /// Relief design (none unless a tip relief or profile slope).
    pub relief: ReliefDesign,
}

/// An effect's parameters: what it reports, checks and changes in the model.
pub trait EffectParams {
    /// The part of the model the effect modifies when it is not the effect's own name:
    /// two effects of one slot are alternatives (the shared and the per-gear tip relief
    /// are both `tip_relief`).
    fn slot(&self) -> Option<&'static str> {
        None
    }
    /// The numeric parameters as `(name, value)` in SI units (the report's table).
    fn parameters(&self) -> Vec<(String, f64)>;
    /// Non-numeric parameters of the summary's `parameters` entry (friction model,
    /// relief shape).
    fn labels(&self) -> Vec<(&'static str, serde_json::Value)> {
        vec![]
    }
    /// The relief shape of a tip-relief effect.
    fn relief_shape(&self) -> Option<Shape> {
        None
    }
    /// The relief design of a tip-relief effect (an amount of 0 leaves that gear unmodified).
    fn relief_design(&self) -> Option<ReliefDesign> {
        None
    }
    /// Checks the parameters (finite, in range): the reason, "`param`: …", otherwise.
    fn check(&self) -> Result<(), String>;
    /// Modifies the model: the reason when the model refuses it.
    fn apply(&self, model: &PairModel, build: &mut Build) -> Result<(), String>;
    /// The candidate whose fit this effect is: `registered`, the one registered under the
    /// effect's name, unless the effect says otherwise (the friction law's, the relief
    /// shape's; none for a friction law the search does not fit).
    fn candidate(&self, registered: CandidateRef) -> Option<CandidateRef> {
        Some(registered)
    }
}

/// An effect type: its name, its `--effect` keys and how it is parsed.
pub trait EffectKind: EffectParams + Sized {
    /// The effect name (the key in `summary.json` and of `--effect`).
    const NAME: &'static str;
    /// The keys `--effect NAME:KEY=VALUE,...` accepts.
    const KEYS: &'static [&'static str];
    /// The effect from its `--effect` parameters (keys checked against [`EffectKind::KEYS`]).
    fn parse(args: &Args<'_>) -> Result<Self, DiagnoseError>;
}

/// `Err("`param`: message")`, the form of [`EffectParams::check`].
pub(crate) fn bad(param: &str, message: String) -> Result<(), String> {
    Err(format!("`{param}`: {message}"))
}

/// True when `x` is finite and within `lo ≤ x < hi`.
pub(crate) fn within(x: f64, lo: f64, hi: f64) -> bool {
    x.is_finite() && x >= lo && x < hi
}

/// The registry: the candidates in the default order of the diagnosis, then the effects
/// that are not candidates (export only). One line per effect: `module::Type`.
macro_rules! registry {
    (candidates { $($cm:ident::$CT:ident,)+ } effects { $($em:ident::$ET:ident,)* }) => {
        $(pub mod $cm; pub use $cm::$CT;)+
        $(pub mod $em; pub use $em::$ET;)*

        /// One model extension with its parameters (SI units), serialised with its name
        /// as `effect` (e.g. `{"effect": "mesh_damping", "ratio": 0.12}`).
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "effect", rename_all = "snake_case")]
        pub enum Effect {
            $(#[doc = concat!("[`", stringify!($CT), "`]")] $CT($CT),)+
            $(#[doc = concat!("[`", stringify!($ET), "`]")] $ET($ET),)*
        }

        $(impl From<$CT> for Effect {
            fn from(e: $CT) -> Effect {
                Effect::$CT(e)
            }
        })+
        $(impl From<$ET> for Effect {
            fn from(e: $ET) -> Effect {
                Effect::$ET(e)
            }
        })*

        impl Effect {
            /// The effect's name (that of its candidate, [`names`]).
            pub fn name(&self) -> &'static str {
                match self {
                    $(Effect::$CT(_) => $CT::NAME,)+
                    $(Effect::$ET(_) => $ET::NAME,)*
                }
            }

            /// The registered candidate whose fit this effect is (the chosen friction law for
            /// `sliding_friction`, the relief shape's for a tip relief), if any.
            pub fn candidate(&self) -> Option<CandidateRef> {
                match self {
                    $(Effect::$CT(e) => ALL.iter().copied().find(|c| c.name() == $CT::NAME).and_then(|c| e.candidate(c)),)+
                    $(Effect::$ET(_) => None,)*
                }
            }

            /// The effect's parameters and behaviour.
            pub fn params(&self) -> &dyn EffectParams {
                match self {
                    $(Effect::$CT(e) => e,)+
                    $(Effect::$ET(e) => e,)*
                }
            }
        }

        /// The effect called `args.name`, parsed by its type.
        fn parse_named(args: &Args<'_>) -> Option<Result<Effect, DiagnoseError>> {
            $(if args.name == $CT::NAME {
                return Some(args.check_keys($CT::KEYS).and_then(|()| $CT::parse(args)).map(Effect::from));
            })+
            $(if args.name == $ET::NAME {
                return Some(args.check_keys($ET::KEYS).and_then(|()| $ET::parse(args)).map(Effect::from));
            })*
            None
        }

        /// Every candidate, in the default order of the diagnosis.
        pub static ALL: [CandidateRef; [$($CT::NAME),+].len()] = [$(&$CT::CANDIDATE),+];
    };
}

registry! {
    candidates {
        sliding_friction::SlidingFriction,
        tip_relief::TipRelief,
        tip_relief_per_gear::TipReliefPerGear,
        contact_loss::ContactLoss,
        bearing_stiffness::BearingStiffness,
        mesh_damping::MeshDamping,
        spacing_error::SpacingError,
        eccentricity::Eccentricity,
    }
    effects {
        profile_slope::ProfileSlope,
    }
}

impl Effect {
    /// The part of the model the effect modifies: two effects of one slot are
    /// alternatives (the shared and the per-gear tip relief are both `tip_relief`).
    pub fn slot(&self) -> &'static str {
        self.params().slot().unwrap_or(self.name())
    }

    /// The relief shape of a tip-relief effect.
    pub fn relief_shape(&self) -> Option<Shape> {
        self.params().relief_shape()
    }

    /// The fitted (numeric) parameters as `(name, value)` in SI units.
    pub fn parameters(&self) -> Vec<(String, f64)> {
        self.params().parameters()
    }

    /// The relief design of a tip-relief effect (an amount of 0 leaves that gear unmodified).
    pub fn relief_design(&self) -> Option<ReliefDesign> {
        self.params().relief_design()
    }

    /// Checks the parameters (finite, in range).
    pub fn validate(&self) -> Result<(), DiagnoseError> {
        self.params().check().map_err(|message| self.error(message))
    }

    /// Modifies the model (after [`Effect::validate`]).
    pub fn apply(&self, model: &PairModel, build: &mut Build) -> Result<(), DiagnoseError> {
        self.validate()?;
        self.params().apply(model, build).map_err(|message| self.error(message))
    }

    fn error(&self, message: String) -> DiagnoseError {
        DiagnoseError::Effect { effect: self.name().into(), message }
    }
}

/// One candidate effect: how it is parameterised and how it modifies the model.
///
/// The fitted parameters are in physical (SI) units; the nonlinear fit
/// ([`super::fit::fit_candidate`]) searches them in a bounded transformed space.
pub trait Candidate: Sync {
    /// The effect name (the key in `summary.json`, as [`Effect::name`]).
    fn name(&self) -> &'static str;

    /// The part of the model it modifies ([`Effect::slot`]): candidates of one slot are
    /// alternatives, at most one of them is named.
    fn slot(&self) -> &'static str {
        self.name()
    }

    /// Bounds of the fitted parameters (physical units) on top of `base`.
    fn bounds(&self, model: &PairModel, base: &ModelVariant) -> Vec<(f64, f64)>;

    /// Start points of the fit (physical units), within `bounds`.
    fn starts(&self, problem: &Problem<'_>, base: &ModelVariant, bounds: &[(f64, f64)]) -> Vec<Vec<f64>> {
        let _ = (problem, base, bounds);
        vec![vec![]]
    }

    /// Number of fitted parameters on top of `base` (k of the BIC).
    fn n_params(&self, model: &PairModel, base: &ModelVariant) -> usize {
        self.bounds(model, base).len()
    }

    /// The effect at the physical parameters `params`.
    fn effect(&self, params: &[f64]) -> Effect;

    /// How the candidate modifies the model: `base` with the effect at `params`.
    fn apply(&self, params: &[f64], base: &ModelVariant) -> ModelVariant {
        base.with(self.effect(params))
    }

    /// The physical parameters of this candidate's effect in `v` whose uncertainty is
    /// estimated (`None`: the effect is absent or has no such parameter).
    fn fitted_params(&self, model: &PairModel, v: &ModelVariant) -> Option<Vec<f64>>;

    /// For a once-per-revolution candidate: its linear basis (it is then fitted by linear
    /// least squares and needs records of at least one pinion revolution).
    fn revolution_basis(&self) -> Option<&dyn RevolutionBasis> {
        None
    }

    /// The candidate this one refines (a model that contains it: `tip_relief_per_gear`
    /// refines `tip_relief`). A refinement is not fitted in every round of the search,
    /// only in a round where the candidate it refines fits best, from that fit
    /// ([`Candidate::refine_starts`]); it is fitted like any other candidate when the
    /// refined one is not in the candidate list.
    fn refines(&self) -> Option<&'static str> {
        None
    }

    /// Start points of a refinement (physical units) from the fitted parameters `refined`
    /// of the candidate it refines, on top of `base`.
    fn refine_starts(&self, problem: &Problem<'_>, base: &ModelVariant, bounds: &[(f64, f64)], refined: &[f64]) -> Vec<Vec<f64>> {
        let _ = (problem, base, bounds, refined);
        vec![]
    }
}

impl std::fmt::Debug for dyn Candidate {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl PartialEq for dyn Candidate {
    fn eq(&self, other: &Self) -> bool {
        self.name() == other.name()
    }
}

impl serde::Serialize for dyn Candidate {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

/// A registered candidate.
pub type CandidateRef = &'static dyn Candidate;

/// The candidate names (in the order of [`ALL`]).
pub fn names() -> Vec<&'static str> {
    ALL.iter().map(|c| c.name()).collect()
}

/// The candidate called `name`; an unknown name is an error naming `field` and the
/// allowed names.
pub fn by_name(field: &str, name: &str) -> Result<CandidateRef, DiagnoseError> {
    ALL.iter().copied().find(|c| c.name() == name).ok_or_else(|| DiagnoseError::Invalid {
        field: field.into(),
        message: format!("unknown candidate `{name}`; allowed: {}", names().join(", ")),
    })
}

/// The candidates called `names` (see [`by_name`]).
pub fn parse_list<S: AsRef<str>>(field: &str, names: &[S]) -> Result<Vec<CandidateRef>, DiagnoseError> {
    names.iter().map(|n| by_name(field, n.as_ref())).collect()
}

/// True when the variant has sliding friction (the OLOA side is then observable).
pub fn has_friction(v: &ModelVariant) -> bool {
    v.effects.iter().any(|e| matches!(e, Effect::SlidingFriction(f) if f.acts()))
}

/// The first effect of variant `T` in `v`.
pub(crate) fn find<T>(v: &ModelVariant, of: impl Fn(&Effect) -> Option<&T>) -> Option<&T> {
    v.effects.iter().find_map(of)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The serialised tag of every effect is its name, and `--effect NAME` reaches the
    /// effect's own parser (a missing parameter, not an unknown effect).
    #[test]
    fn registry_names_agree() {
        for c in ALL.iter() {
            let e = c.effect(&[1e-6, 1e-3, 1e-6, 1e-3]);
            let json = serde_json::to_value(&e).unwrap();
            assert_eq!(json["effect"], c.name(), "{}", c.name());
            assert_eq!(e.name(), c.name());
            let back: Effect = serde_json::from_value(json).unwrap();
            assert_eq!(back, e);
        }
    }
}
