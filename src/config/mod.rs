//! Gear-pair config files (TOML): read once, units converted to SI, validated.
//!
//! Every dimensional value is a string with its unit (`"3.738 in"`, `"30e6 psi"`,
//! `"20e6 lb/in"`), so US customary and SI configs read the same way. Unknown keys are
//! errors (typos must not become silent defaults). See `configs/nasa-28t.toml`.

use crate::dynamics::friction::{FrictionKind, Lubricant};
use crate::error::{Error, Result};
use crate::geometry::relief::Shape;
use crate::geometry::{GearPair, GeometryError, PairSpec};
use std::path::{Path, PathBuf};

mod ctx;
mod decode;
mod raw;
mod shaft;

use crate::contact::ContactSettings;
use crate::dynamics::Rig;
pub use ctx::line_col;
pub(crate) use ctx::{regular_file, Ctx};
use decode::*;
pub use decode::{DEFAULT_MU, DEFAULT_PHI_PER_M, MAX_STATIC_WORK};
use raw::RawConfig;

/// Default friction settings of the config.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct FrictionDefaults {
    /// Friction law.
    pub model: FrictionKind,
    /// μ_avg for models I and IV.
    pub mu: f64,
    /// φ of model IV (1/m).
    pub phi_per_m: f64,
}

/// Settings of the static (loaded tooth contact) model.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StaticSettings {
    /// Mesh positions per mesh cycle (≥ 16).
    pub positions_per_cycle: usize,
    /// Face-width slices (≥ 1).
    pub face_slices: usize,
    /// Optional single-pair stiffness table (resolved path).
    pub stiffness_table: Option<PathBuf>,
    /// Positions along the path where the compliance model is evaluated.
    pub stiffness_points: usize,
    /// Integration points along the tooth for the potential-energy terms.
    pub integration_points: usize,
}

/// The operating data the config gives (`[operating]`). Each is `None` when the file does
/// not set it: there is no built-in operating point (issue 11 item 2: no value of another
/// pair reaches this one unasked); a command that needs one takes it from its flags or
/// stops ([`Config::torque_nm`], [`Config::speed_rad_s`], [`Config::torque_range_nm`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Operating {
    /// Pinion torque (N·m), `operating.torque`.
    pub torque_nm: Option<f64>,
    /// Pinion speed (rad/s), `operating.speed`.
    pub speed_rad_s: Option<f64>,
    /// Torque range for maps (N·m), `operating.torque_range`.
    pub torque_range_nm: Option<Vec<f64>>,
}

/// A validated config.
#[derive(Debug, Clone, serde::Serialize)]
pub struct Config {
    /// The file it was read from.
    pub path: PathBuf,
    /// Pair name.
    pub name: String,
    /// Description.
    pub description: Option<String>,
    /// The pair's input description (SI).
    pub pair_spec: PairSpec,
    /// The validated pair.
    pub pair: GearPair,
    /// Rig data.
    pub rig: Rig,
    /// Oil and surface data of friction models II and III, if given.
    pub lubricant: Option<Lubricant>,
    /// Oil temperature (°C), informative (`lubricant.temperature`).
    pub oil_temperature_c: Option<f64>,
    /// The `[friction]` section (law, μ, φ); `None` without it: a command that needs a
    /// friction law then takes it from its flags or stops ([`Config::friction`]).
    pub friction: Option<FrictionDefaults>,
    /// Peak design torque of the classical relief designs (N·m).
    pub relief_peak_torque_nm: f64,
    /// Relief shape of the classical designs.
    pub relief_shape: Shape,
    /// Static-model settings.
    pub statics: StaticSettings,
    /// The operating data the file gives.
    pub operating: Operating,
    /// Contact extent and face-width model (`[contact]`).
    pub contact: ContactSettings,
    /// Values that are valid but probably not meant (a backlash far above the usual,
    /// [`GearPair::backlash_warning`]); the binary prints them on stderr.
    pub warnings: Vec<String>,
    /// The optional operating and friction keys the file itself sets (`operating.torque`,
    /// `operating.speed`, `operating.torque_range`, `friction.model`, `friction.mu`,
    /// `friction.phi`; [`Config::gives`]). Of these only `friction.mu` and `friction.phi`
    /// have documented defaults inside a given `[friction]`
    /// ([`crate::model::PairModel::friction_defaults_used`]).
    pub given: Vec<&'static str>,
    /// The unit system the file writes its gear data in (inches: US, else SI), the units of
    /// the figures and text written for this pair.
    #[serde(skip)]
    pub units: crate::units::DisplayUnits,
}

impl Config {
    /// Read and validate a config file.
    pub fn load(path: &Path) -> Result<Config> {
        crate::report::register_input(path);
        regular_file(path)?;
        let text = std::fs::read_to_string(path).map_err(|e| Error::Io { path: path.to_path_buf(), source: e })?;
        Config::from_str(&text, path)
    }

    /// Parse and validate config text; `path` names the file in errors and resolves
    /// relative paths (e.g. the stiffness table).
    pub fn from_str(text: &str, path: &Path) -> Result<Config> {
        let c = Ctx { file: path };
        let raw: RawConfig = c.parse_toml(text)?;
        let pair_spec = pair_spec(&c, &raw)?;
        let pair = GearPair::new_in(&pair_spec, length_unit(&raw)).map_err(|e| match e {
            GeometryError::Pair { field, message } => c.err(&field, format!("invalid gear pair: {message}")),
            other => Error::from(other),
        })?;
        let mut rig = rig(&c, &raw.rig)?;
        let (lubricant, oil_temperature_c) = lubricant(&c, raw.lubricant.as_ref())?;
        let friction = friction(&c, raw.friction.as_ref())?;
        let (peak, shape) = relief(&c, raw.relief.as_ref())?;
        let statics = static_settings(&c, raw.statics.as_ref(), path)?;
        let contact = contact_settings(&c, raw.contact.as_ref(), &pair, &rig)?;
        let operating = operating(&c, raw.operating.as_ref())?;
        check_operating_range(&c, &operating, &pair)?;
        pair.check_torque(peak).map_err(|m| c.err("relief.peak_torque", m))?;
        check_loaded_misalignment(&c, &contact, &pair, peak)?;
        rig.support_warnings = support_warnings(&rig, &pair, operating.speed_rad_s);
        rig.beam = shaft::beam_supports(&c, &raw.rig, &rig, &pair, operating.speed_rad_s)?;
        let warnings = pair.backlash_warning(length_unit(&raw)).into_iter().collect();
        let given = given_keys(&raw);
        let units = pair.display_units;
        Ok(Config {
            path: path.to_path_buf(),
            name: raw.name,
            description: raw.description,
            pair_spec,
            pair,
            rig,
            lubricant,
            oil_temperature_c,
            friction,
            relief_peak_torque_nm: peak,
            relief_shape: shape,
            statics,
            operating,
            contact,
            warnings,
            given,
            units,
        })
    }

    /// Whether the file sets `key` (`section.key`, one of [`Config::given`]'s keys)
    /// rather than leaving it to the default.
    pub fn gives(&self, key: &str) -> bool {
        self.given.contains(&key)
    }

    /// The error of an operating value a run needs and neither the caller nor the config
    /// gives: names the config key and the command-line flag that supplies it.
    pub fn missing(&self, key: &str, what: &str, flag: &str) -> Error {
        Error::Config {
            file: self.path.clone(),
            field: key.to_string(),
            message: format!(
                "missing: this run needs {what}; give it with {flag} or set {key} in the config (there is no built-in default)"
            ),
        }
    }

    /// `operating.torque` (N·m), or the error naming it and `--torque`.
    pub fn torque_nm(&self) -> Result<f64> {
        self.operating.torque_nm.ok_or_else(|| self.missing("operating.torque", "a pinion torque", "--torque"))
    }

    /// `operating.speed` (rad/s), or the error naming it and `--speed`.
    pub fn speed_rad_s(&self) -> Result<f64> {
        self.operating.speed_rad_s.ok_or_else(|| self.missing("operating.speed", "a pinion speed", "--speed"))
    }

    /// `operating.torque_range` (N·m), or the error naming it and `--torque-range`.
    pub fn torque_range_nm(&self) -> Result<Vec<f64>> {
        self.operating.torque_range_nm.clone().ok_or_else(|| self.missing("operating.torque_range", "a torque range", "--torque-range"))
    }

    /// The `[friction]` section, or the error naming `friction.model` and `--friction`.
    pub fn friction(&self) -> Result<&FrictionDefaults> {
        self.friction.as_ref().ok_or_else(|| self.missing("friction.model", "a friction law", "--friction (and --mu)"))
    }

    /// φ of model IV: `friction.phi`, else [`DEFAULT_PHI_PER_M`] (a property of the law).
    pub fn phi_per_m(&self) -> f64 {
        self.friction.as_ref().map_or(DEFAULT_PHI_PER_M, |f| f.phi_per_m)
    }

    /// The physical quantities the file leaves out and gearopt derives from this pair's own
    /// geometry (issue 26 item 1), one line each: the mass and polar inertia of a gear
    /// without `mass`/`inertia`, a solid disk of its reference diameter and the face width.
    pub fn assumed(&self) -> Vec<String> {
        let mut out = Vec::new();
        let keys = [("pinion", "pinion.mass", "pinion.inertia", &self.pair.pinion), ("gear", "gear.mass", "gear.inertia", &self.pair.gear)];
        for (who, mass, inertia, g) in keys {
            let (m, j) = (self.gives(mass), self.gives(inertia));
            let d = self.pair.display_units.mm_text(2.0 * g.pitch_radius_m, 1);
            let disk = format!("a solid disk of the reference diameter {d} and the face width");
            if !m {
                out.push(format!("{who}.mass = {:.3} kg ({disk})", g.mass_kg));
            }
            if !j {
                out.push(format!("{who}.inertia = {:.4e} kg·m² ({disk}: m r²/2)", g.inertia_kg_m2));
            }
        }
        out
    }

    /// The torque of the pair's reference quantities (mean mesh stiffness, natural modes,
    /// the static summary): `operating.torque`, else the pair's own design load
    /// `relief.peak_torque` (never another pair's value).
    pub fn reference_torque_nm(&self) -> (f64, &'static str) {
        match self.operating.torque_nm {
            Some(t) => (t, "operating.torque"),
            None => (self.relief_peak_torque_nm, "relief.peak_torque (the config gives no operating.torque)"),
        }
    }
}
