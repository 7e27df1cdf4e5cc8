//! The choices a driver makes about one pair: which relief designs (a classical design,
//! all four, or a relief file) and which friction law.

use crate::error::{Error, Result};
use crate::geometry::relief::{self, LengthSpec, ReliefDesign, ToothRelief};
use crate::geometry::{GearPair, GeometryError};
use crate::units::{self, Dimension};
use serde::Deserialize;
use std::path::Path;

pub use crate::dynamics::friction::FrictionKind;
pub use crate::dynamics::Formulation;
pub use crate::geometry::relief::{Classical, Shape};

/// Overrides of the config's `[friction]` section (from the command line or an
/// objective file). `None` keeps the config's value.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrictionChoice {
    /// Friction law.
    pub kind: Option<FrictionKind>,
    /// μ_avg of models I and IV (dimensionless, 0…0.5 as in the config).
    pub mu: Option<f64>,
    /// φ of model IV (1/m).
    pub phi_per_m: Option<f64>,
}

/// Which relief designs to analyse: a classical design, all four, or a relief file.
/// Parsed once from `none|short|medium|long|all` or a path.
#[derive(Debug, Clone, PartialEq)]
pub enum ReliefChoice {
    /// One classical design (`none|short|medium|long`).
    Classical(Classical),
    /// The four classical designs.
    All,
    /// A relief file (TOML, [`load_relief_file`]).
    File(std::path::PathBuf),
}

impl std::str::FromStr for ReliefChoice {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        if s == "all" {
            return Ok(ReliefChoice::All);
        }
        if let Some(c) = Classical::from_name(s) {
            return Ok(ReliefChoice::Classical(c));
        }
        let path = Path::new(s);
        if path.is_file() {
            return Ok(ReliefChoice::File(path.to_path_buf()));
        }
        Err(Error::invalid("relief", format!("{s:?} is neither none|short|medium|long|all nor an existing relief file")))
    }
}

/// The design with both amounts multiplied by `f`.
pub fn scale_amounts(d: &ReliefDesign, f: f64) -> ReliefDesign {
    let sc = |r: Option<ToothRelief>| r.map(|r| ToothRelief { amount_m: r.amount_m * f, ..r });
    ReliefDesign { name: d.name.clone(), pinion: sc(d.pinion), gear: sc(d.gear), crowning_m: d.crowning_m }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawReliefFile {
    name: String,
    pinion: Option<RawToothRelief>,
    gear: Option<RawToothRelief>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawToothRelief {
    amount: String,
    length: Option<String>,
    start_roll_angle: Option<String>,
    start_diameter: Option<String>,
    shape: Option<String>,
    amount_tolerance: Option<String>,
    length_tolerance: Option<String>,
}

/// The drawing tolerances of one tooth's relief in a relief file (`amount_tolerance`,
/// `length_tolerance`: symmetric ± values, m); `None` where the file gives none.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct ReliefTolerance {
    /// ± tolerance of the amount at the tip (m).
    pub amount_m: Option<f64>,
    /// ± tolerance of the roll length (m).
    pub length_m: Option<f64>,
}

/// A relief file with its drawing tolerances per gear (pinion, gear): the ordered relief
/// of `gearopt diagnose --relief`.
#[derive(Debug, Clone, PartialEq)]
pub struct OrderedRelief {
    /// The design.
    pub design: ReliefDesign,
    /// Tolerances of the pinion's relief.
    pub pinion: ReliefTolerance,
    /// Tolerances of the gear's relief.
    pub gear: ReliefTolerance,
}

/// Read a relief file (TOML):
/// ```toml
/// name = "my-relief"
/// [pinion]
/// amount = "12 um"
/// length = "3 mm"          # roll length along the LOA, or
/// # start_roll_angle = "22 deg"   or   start_diameter = "3.62 in"
/// shape = "linear"         # or "parabolic"
/// [gear]
/// amount = "12 um"
/// length = "3 mm"
/// ```
///
/// Optional per tooth: `amount_tolerance = "2 um"`, `length_tolerance = "0.5 mm"` (± of
/// the drawing; read by [`load_ordered_relief`], ignored here).
pub fn load_relief_file(path: &Path, pair: &GearPair) -> Result<ReliefDesign> {
    load_ordered_relief(path, pair).map(|o| o.design)
}

/// [`load_relief_file`] with the drawing tolerances (each > 0 and finite when given).
pub fn load_ordered_relief(path: &Path, pair: &GearPair) -> Result<OrderedRelief> {
    let err = |field: &str, message: String| Error::Config { file: path.to_path_buf(), field: field.to_string(), message };
    crate::report::register_input(path);
    crate::config::regular_file(path)?;
    let text = std::fs::read_to_string(path).map_err(|e| Error::Io { path: path.to_path_buf(), source: e })?;
    let raw: RawReliefFile = crate::config::Ctx { file: path }.parse_toml(&text)?;
    let tooth = |who: &str, r: &Option<RawToothRelief>| -> Result<Option<ToothRelief>> {
        let Some(r) = r else { return Ok(None) };
        let f = |n: &str| format!("{who}.{n}");
        let q = |n: &str, v: &str, d: Dimension| units::parse(v, d).map_err(|e| err(&f(n), e.to_string()));
        let spec = match (&r.length, &r.start_roll_angle, &r.start_diameter) {
            (Some(l), None, None) => LengthSpec::Roll(q("length", l, Dimension::Length)?),
            (None, Some(a), None) => LengthSpec::StartRollAngle(q("start_roll_angle", a, Dimension::Angle)?),
            (None, None, Some(d)) => LengthSpec::StartDiameter(q("start_diameter", d, Dimension::Length)?),
            _ => return Err(err(&f("length"), "give exactly one of length, start_roll_angle, start_diameter".into())),
        };
        let shape = Shape::from_name(r.shape.as_deref().unwrap_or("linear")).map_err(|e| err(&f("shape"), e.to_string()))?;
        let length_m = relief::roll_length(pair, who == "pinion", spec).map_err(|e| match e {
            GeometryError::Relief { field, message } => err(&field, message),
            other => Error::from(other),
        })?;
        let amount_m = q("amount", &r.amount, Dimension::Length)?;
        if amount_m > 0.0 && length_m <= 0.0 {
            return Err(err(&f("length"), format!("an amount of {:.3} µm needs a roll length > 0 (it would be dropped)", amount_m * 1e6)));
        }
        Ok(Some(ToothRelief { amount_m, length_m, shape }))
    };
    let tolerance = |who: &str, r: &Option<RawToothRelief>| -> Result<ReliefTolerance> {
        let Some(r) = r else { return Ok(ReliefTolerance::default()) };
        let q = |n: &str, v: &Option<String>| -> Result<Option<f64>> {
            let Some(v) = v else { return Ok(None) };
            let x = units::parse(v, Dimension::Length).map_err(|e| err(&format!("{who}.{n}"), e.to_string()))?;
            if !(x.is_finite() && x > 0.0) {
                return Err(err(&format!("{who}.{n}"), format!("a ± tolerance must be > 0, got {v:?}")));
            }
            Ok(Some(x))
        };
        Ok(ReliefTolerance { amount_m: q("amount_tolerance", &r.amount_tolerance)?, length_m: q("length_tolerance", &r.length_tolerance)? })
    };
    let d =
        ReliefDesign { name: raw.name.clone(), pinion: tooth("pinion", &raw.pinion)?, gear: tooth("gear", &raw.gear)?, crowning_m: None };
    d.validate(pair).map_err(|e| match e {
        GeometryError::Relief { field, message } => err(&field, message),
        other => Error::from(other),
    })?;
    Ok(OrderedRelief { design: d, pinion: tolerance("pinion", &raw.pinion)?, gear: tolerance("gear", &raw.gear)? })
}
