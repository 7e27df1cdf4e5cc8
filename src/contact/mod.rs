//! Loaded tooth contact (static model): load sharing with separation, STE, seed eq. 14.
pub mod figures;
pub mod profile;
pub mod sharing;
pub mod statics;
pub use profile::MeshStiffnessProfile;
pub use statics::{Solver, StaticModel, StaticSolution};
