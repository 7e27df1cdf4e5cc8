//! One model of one pair on its rig, the layer every driver (study, optimize, paper,
//! diagnose, the CLI and the Python layer) builds on:
//!
//! - [`PairModel`]: config → single-pair stiffness → relief designs → static model
//!   (loaded tooth contact, seed eq. 14), computed once and shared by all designs and
//!   torques ([`pair`]);
//! - [`Problem`]: the pair model plus the dynamic plant (seed eqs. 1–13), with the
//!   constructors and mutators the drivers need, so no driver builds a
//!   [`crate::dynamics::Plant`] itself ([`problem`]);
//! - the choices a driver makes: [`ReliefChoice`], [`FrictionChoice`] and the enums they
//!   name ([`choice`]);
//! - the outputs of a pair: Harris sweeps and static figures ([`statics`]), geometry,
//!   stiffness and modes at the reference mesh ([`outputs`]).
//!
//! Above [`crate::config`] (it decodes the pair) and below [`crate::study`].

pub mod choice;
mod kgrid;
pub mod outputs;
pub mod pair;
pub mod problem;
pub mod statics;

pub use crate::compliance::{contact_path, tooth_blank};
pub use choice::{load_ordered_relief, load_relief_file, scale_amounts, FrictionChoice, OrderedRelief, ReliefChoice, ReliefTolerance};
pub use choice::{Classical, Formulation, FrictionKind, Shape};
pub use outputs::ReferenceMesh;
pub use pair::{FaceLoad, PairModel};
pub use problem::Problem;
pub use statics::{
    static_design, static_design_solutions, static_design_with, static_work, write_static_figures, write_static_figures_with,
    StaticDesignResult, FIG5_LOAD_FRACTIONS, STATIC_FIGURE_SOLUTIONS,
};
