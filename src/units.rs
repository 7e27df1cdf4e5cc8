//! Physical quantities with units at the boundary (configs, CLI); SI floats inside.
//!
//! A quantity is written as a number followed by a unit, with or without a space:
//! `400lbin`, `45.2 Nm`, `4875rpm`, `3.738 in`, `30e6 psi`, `20e6 lb/in`, `12 cP`.
//! [`parse`] converts it to SI for a required [`Dimension`]; a missing or wrong unit
//! is an error that says which units are allowed. Ranges are `A:B:S` (start, stop,
//! step, each with its unit), e.g. `0lbin:1000lbin:25lbin`.

use std::fmt;

/// Physical dimension of a quantity, each with its SI unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    /// m
    Length,
    /// N·m
    Torque,
    /// rad/s
    AngularSpeed,
    /// Pa
    Pressure,
    /// N/m
    Stiffness,
    /// Pa·s
    Viscosity,
    /// rad
    Angle,
    /// kg/m³
    Density,
    /// kg
    Mass,
    /// kg·m²
    Inertia,
    /// °C (kept in Celsius: it is only ever a label)
    Temperature,
    /// 1/m (diametral pitch)
    InverseLength,
    /// N·s/m
    Damping,
    /// s
    Time,
    /// N
    Force,
}

impl Dimension {
    /// Human name used in messages.
    pub fn name(self) -> &'static str {
        match self {
            Dimension::Length => "length",
            Dimension::Torque => "torque",
            Dimension::AngularSpeed => "speed",
            Dimension::Pressure => "pressure/stress",
            Dimension::Stiffness => "stiffness",
            Dimension::Viscosity => "dynamic viscosity",
            Dimension::Angle => "angle",
            Dimension::Density => "density",
            Dimension::Mass => "mass",
            Dimension::Inertia => "moment of inertia",
            Dimension::Temperature => "temperature",
            Dimension::InverseLength => "diametral pitch",
            Dimension::Damping => "damping coefficient",
            Dimension::Time => "time",
            Dimension::Force => "force",
        }
    }
}

const INCH: f64 = 0.0254;
const LBF: f64 = 4.448_221_615_260_5;

/// (unit spelling, dimension, factor to SI, offset to SI). Spellings are matched
/// case-sensitively after removing spaces (so `mm` ≠ `Mm`).
const UNITS: &[(&str, Dimension, f64)] = &[
    ("m", Dimension::Length, 1.0),
    ("mm", Dimension::Length, 1e-3),
    ("um", Dimension::Length, 1e-6),
    ("µm", Dimension::Length, 1e-6),
    ("cm", Dimension::Length, 1e-2),
    ("in", Dimension::Length, INCH),
    ("uin", Dimension::Length, INCH * 1e-6),
    ("µin", Dimension::Length, INCH * 1e-6),
    ("Nm", Dimension::Torque, 1.0),
    ("N·m", Dimension::Torque, 1.0),
    ("N*m", Dimension::Torque, 1.0),
    ("lbin", Dimension::Torque, LBF * INCH),
    ("lb-in", Dimension::Torque, LBF * INCH),
    ("lbfin", Dimension::Torque, LBF * INCH),
    ("rpm", Dimension::AngularSpeed, RAD_S_PER_RPM),
    ("rad/s", Dimension::AngularSpeed, 1.0),
    // a shaft speed in Hz is revolutions per second: 1 Hz = 60 rpm = 2π rad/s
    ("Hz", Dimension::AngularSpeed, 2.0 * std::f64::consts::PI),
    ("rev/s", Dimension::AngularSpeed, 2.0 * std::f64::consts::PI),
    ("Pa", Dimension::Pressure, 1.0),
    ("kPa", Dimension::Pressure, 1e3),
    ("MPa", Dimension::Pressure, 1e6),
    ("GPa", Dimension::Pressure, 1e9),
    ("psi", Dimension::Pressure, LBF / (INCH * INCH)),
    ("N/m", Dimension::Stiffness, 1.0),
    ("N/um", Dimension::Stiffness, 1e6),
    ("N/µm", Dimension::Stiffness, 1e6),
    ("N/mm", Dimension::Stiffness, 1e3),
    ("lb/in", Dimension::Stiffness, LBF / INCH),
    ("Pa·s", Dimension::Viscosity, 1.0),
    ("Pas", Dimension::Viscosity, 1.0),
    ("Pa*s", Dimension::Viscosity, 1.0),
    ("mPas", Dimension::Viscosity, 1e-3),
    ("mPa·s", Dimension::Viscosity, 1e-3),
    ("cP", Dimension::Viscosity, 1e-3),
    ("rad", Dimension::Angle, 1.0),
    ("deg", Dimension::Angle, std::f64::consts::PI / 180.0),
    ("°", Dimension::Angle, std::f64::consts::PI / 180.0),
    ("kg/m3", Dimension::Density, 1.0),
    ("kg/m^3", Dimension::Density, 1.0),
    ("lbs2/in4", Dimension::Density, LBF / (INCH * INCH * INCH * INCH)),
    ("lb*s^2/in^4", Dimension::Density, LBF / (INCH * INCH * INCH * INCH)),
    ("kg", Dimension::Mass, 1.0),
    ("kgm2", Dimension::Inertia, 1.0),
    ("kg*m^2", Dimension::Inertia, 1.0),
    ("kg·m²", Dimension::Inertia, 1.0),
    ("C", Dimension::Temperature, 1.0),
    ("°C", Dimension::Temperature, 1.0),
    ("1/in", Dimension::InverseLength, 1.0 / INCH),
    ("1/m", Dimension::InverseLength, 1.0),
    ("Ns/m", Dimension::Damping, 1.0),
    ("N*s/m", Dimension::Damping, 1.0),
    ("s", Dimension::Time, 1.0),
    ("ms", Dimension::Time, 1e-3),
    ("N", Dimension::Force, 1.0),
    ("lb", Dimension::Force, LBF),
];

/// A quantity could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitError {
    /// What was given.
    pub input: String,
    /// Which dimension was expected.
    pub expected: Dimension,
    /// Why it failed.
    pub reason: String,
}

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "cannot read {:?} as a {}: {}; write a number and one of the units {}",
            self.input,
            self.expected.name(),
            self.reason,
            allowed_units(self.expected).join(", ")
        )
    }
}

impl std::error::Error for UnitError {}

/// The unit spellings accepted for a dimension.
pub fn allowed_units(dim: Dimension) -> Vec<&'static str> {
    UNITS.iter().filter(|u| u.1 == dim).map(|u| u.0).collect()
}

/// Parse `"<number><unit>"` into SI for `dim`. Temperatures stay in °C.
pub fn parse(input: &str, dim: Dimension) -> Result<f64, UnitError> {
    let err = |reason: &str| UnitError { input: input.to_string(), expected: dim, reason: reason.to_string() };
    let compact: String = input.chars().filter(|c| !c.is_whitespace()).collect();
    if compact.is_empty() {
        return Err(err("it is empty"));
    }
    // Longest numeric prefix whose remainder is a known unit of this dimension.
    let mut number_only = None;
    for (i, _) in compact.char_indices().rev().chain(std::iter::once((compact.len(), ' '))) {
        let (num, unit) = compact.split_at(i);
        let Ok(value) = num.parse::<f64>() else { continue };
        if unit.is_empty() {
            number_only = Some(value);
            continue;
        }
        if let Some(u) = UNITS.iter().find(|u| u.0 == unit) {
            if u.1 != dim {
                return Err(err(&format!("`{unit}` is a unit of {}", u.1.name())));
            }
            if !value.is_finite() {
                return Err(err("the number is not finite"));
            }
            // "1e308 lb/in" is finite as written but inf in SI (issue 12, class 5).
            let si = value * u.2;
            if !si.is_finite() {
                return Err(err("the value overflows to infinity once converted to SI"));
            }
            return Ok(si);
        }
    }
    if number_only.is_some() {
        return Err(err("the unit is missing"));
    }
    if let Some((unit, known)) = case_slip(&compact, dim) {
        return Err(err(&format!("`{unit}` is not a unit (spellings are case-sensitive); did you mean `{known}`?")));
    }
    Err(err("no number followed by a known unit"))
}

/// A unit written in the wrong case (`206 Gpa`): the remainder after the number and the
/// unit of `dim` it matches without regard to case, if there is exactly one such unit.
fn case_slip(compact: &str, dim: Dimension) -> Option<(String, &'static str)> {
    compact.char_indices().rev().find_map(|(i, _)| {
        let (num, unit) = compact.split_at(i);
        num.parse::<f64>().ok()?;
        let mut hits = UNITS.iter().filter(|u| u.1 == dim && u.0.eq_ignore_ascii_case(unit));
        match (hits.next(), hits.next()) {
            (Some(u), None) => Some((unit.to_string(), u.0)),
            _ => None,
        }
    })
}

/// An inclusive range `start:stop:step` of SI values.
#[derive(Debug, Clone, PartialEq)]
pub struct Range {
    /// First value (SI).
    pub start: f64,
    /// Last value, included when reached within 1e-9 of a step (SI).
    pub stop: f64,
    /// Increment (SI, > 0).
    pub step: f64,
}

impl Range {
    /// Parse `A:B:S`, each part a quantity of `dim`.
    pub fn parse(input: &str, dim: Dimension) -> Result<Range, UnitError> {
        let err = |reason: &str| UnitError { input: input.to_string(), expected: dim, reason: reason.to_string() };
        let parts: Vec<&str> = input.split(':').collect();
        if parts.len() != 3 {
            return Err(err("a range is start:stop:step, e.g. 0lbin:1000lbin:25lbin"));
        }
        let start = parse(parts[0], dim)?;
        let stop = parse(parts[1], dim)?;
        let step = parse(parts[2], dim)?;
        if step <= 0.0 {
            return Err(err("the step must be > 0"));
        }
        if stop < start {
            return Err(err("stop must be ≥ start"));
        }
        if (stop - start) / step > 100_000.0 {
            return Err(err("more than 100000 points"));
        }
        Ok(Range { start, stop, step })
    }

    /// The values of the range, start first.
    pub fn values(&self) -> Vec<f64> {
        let n = ((self.stop - self.start) / self.step + 1e-9).floor() as usize;
        (0..=n).map(|i| self.start + i as f64 * self.step).collect()
    }
}

/// rad/s per rpm (π/30): the one place the conversion lives.
pub const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

/// Angular speed in rpm → rad/s.
pub fn rpm_to_rad_s(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// Angular speed in rad/s → rpm. A speed that was typed in rpm comes back as typed
/// (`2000 rpm` → rad/s → 2000, not 1999.9999999999998): a result within 4 ulp of a
/// number of 12 significant digits is that number.
pub fn rad_s_to_rpm(rad_s: f64) -> f64 {
    let rpm = rad_s * 30.0 / std::f64::consts::PI;
    let snapped = format!("{rpm:.11e}").parse::<f64>().unwrap_or(rpm);
    if (snapped - rpm).abs() <= 4.0 * f64::EPSILON * rpm.abs() {
        snapped
    } else {
        rpm
    }
}

/// SI → US customary helpers for reports that follow the paper's units.
pub mod us {
    /// N·m per lb·in.
    pub const NM_PER_LBIN: f64 = super::LBF * super::INCH;
    /// N per lbf.
    pub const N_PER_LBF: f64 = super::LBF;
    /// m per µin.
    pub const M_PER_UIN: f64 = super::INCH * 1e-6;
    /// m per in.
    pub const M_PER_IN: f64 = super::INCH;
}

/// Units of figure axes and report tables: the seed's US customary units or SI.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DisplayUnits {
    /// The paper's units: lb, lb-in, µin.
    Us,
    /// SI: N, N·m, µm.
    Si,
}

impl DisplayUnits {
    /// Force (N) in display units.
    pub fn force(self, n: f64) -> f64 {
        match self {
            DisplayUnits::Us => n / us::N_PER_LBF,
            DisplayUnits::Si => n,
        }
    }
    /// Force unit label.
    pub fn force_unit(self) -> &'static str {
        match self {
            DisplayUnits::Us => "lb",
            DisplayUnits::Si => "N",
        }
    }
    /// Small length (m) in display units (µin or µm).
    pub fn length(self, m: f64) -> f64 {
        match self {
            DisplayUnits::Us => m / us::M_PER_UIN,
            DisplayUnits::Si => m * 1e6,
        }
    }
    /// Small length unit label.
    pub fn length_unit(self) -> &'static str {
        match self {
            DisplayUnits::Us => "µin",
            DisplayUnits::Si => "µm",
        }
    }
    /// Torque (N·m) in display units.
    pub fn torque(self, nm: f64) -> f64 {
        match self {
            DisplayUnits::Us => nm / us::NM_PER_LBIN,
            DisplayUnits::Si => nm,
        }
    }
    /// Torque unit label.
    pub fn torque_unit(self) -> &'static str {
        match self {
            DisplayUnits::Us => "lb-in",
            DisplayUnits::Si => "N·m",
        }
    }
    /// Conversion note for the figure.
    pub fn note(self) -> String {
        match self {
            DisplayUnits::Us => {
                format!("SI: 1 lb = {:.4} N, 1 lb-in = {:.4} N·m, 1 µin = {:.4} µm", us::N_PER_LBF, us::NM_PER_LBIN, us::M_PER_UIN * 1e6)
            }
            DisplayUnits::Si => {
                format!(
                    "US: 1 N = {:.4} lb, 1 N·m = {:.3} lb-in, 1 µm = {:.2} µin",
                    1.0 / us::N_PER_LBF,
                    1.0 / us::NM_PER_LBIN,
                    1e-6 / us::M_PER_UIN
                )
            }
        }
    }
    /// A length of gear size (diameter, roll length; m) in display units: mm or in.
    pub fn big(self, m: f64) -> f64 {
        match self {
            DisplayUnits::Us => m / us::M_PER_IN,
            DisplayUnits::Si => m * 1e3,
        }
    }
    /// Gear-size length unit label.
    pub fn big_unit(self) -> &'static str {
        match self {
            DisplayUnits::Us => "in",
            DisplayUnits::Si => "mm",
        }
    }
    /// A torque for console and report text (issue 26 item 6): `45.2 N·m` (SI) or
    /// `400.0 lb-in (45.2 N·m)` (US: the config's units first, SI after); `–` when not finite.
    pub fn torque_text(self, nm: f64, decimals: usize) -> String {
        match self {
            _ if !nm.is_finite() => DASH.into(),
            DisplayUnits::Si => format!("{nm:.decimals$} N·m"),
            DisplayUnits::Us => format!("{:.decimals$} lb-in ({nm:.decimals$} N·m)", self.torque(nm)),
        }
    }
    /// A force for text: `181.0 N` (SI) or `40.7 lb (181.0 N)` (US); `–` when not finite.
    pub fn force_text(self, n: f64, decimals: usize) -> String {
        match self {
            _ if !n.is_finite() => DASH.into(),
            DisplayUnits::Si => format!("{n:.decimals$} N"),
            DisplayUnits::Us => format!("{:.decimals$} lb ({n:.decimals$} N)", self.force(n)),
        }
    }
    /// A small length (deflection, relief amount) for text: `4.652 µm` (SI) or
    /// `183.2 µin (4.652 µm)` (US; µin with one decimal fewer than µm, as 1 µm ≈ 39 µin);
    /// `–` when not finite.
    pub fn small_text(self, m: f64, decimals: usize) -> String {
        self.small_range_text(m, None, decimals)
    }
    /// A length of gear size (roll length, diameter) for text: `5.735 mm` (SI) or
    /// `0.2258 in (5.735 mm)` (US; one decimal more in inches); `–` when not finite.
    pub fn mm_text(self, m: f64, decimals: usize) -> String {
        self.mm_range_text(m, None, decimals)
    }
    /// Decimals of a small length in display units for `decimals` in µm: µin one fewer
    /// (1 µm ≈ 39 µin), so both show the same resolution.
    pub fn small_decimals(self, decimals: usize) -> usize {
        match self {
            DisplayUnits::Us => decimals.saturating_sub(1),
            DisplayUnits::Si => decimals,
        }
    }
    /// Decimals of a gear-size length in display units for `decimals` in mm: in one more
    /// (1 mm ≈ 0.04 in).
    pub fn big_decimals(self, decimals: usize) -> usize {
        match self {
            DisplayUnits::Us => decimals + 1,
            DisplayUnits::Si => decimals,
        }
    }
    /// A range of small lengths for text: `2.10–6.30 µm` (SI) or `82.7–248.0 µin
    /// (2.10–6.30 µm)` (US); one value without `hi`.
    pub fn small_range_text(self, lo: f64, hi: Option<f64>, decimals: usize) -> String {
        let shown = (self.length(lo), hi.map(|h| self.length(h)), self.small_decimals(decimals));
        self.both((lo * 1e6, hi.map(|h| h * 1e6), decimals), shown, ("µm", "µin"))
    }
    /// A range of gear-size lengths for text: `5.92–7.00 mm` (SI) or `0.2331–0.2756 in
    /// (5.92–7.00 mm)` (US); one value without `hi`.
    pub fn mm_range_text(self, lo: f64, hi: Option<f64>, decimals: usize) -> String {
        let shown = (self.big(lo), hi.map(|h| self.big(h)), self.big_decimals(decimals));
        self.both((lo * 1e3, hi.map(|h| h * 1e3), decimals), shown, ("mm", "in"))
    }
    /// A tip relief in words: `20.66 µm over 5.735 mm` (SI) or `813.5 µin (20.66 µm) over
    /// 0.2258 in (5.735 mm)` (US), amount and roll length with their decimals in µm and mm.
    pub fn relief_text(self, amount_m: f64, length_m: f64, (amount_decimals, length_decimals): (usize, usize)) -> String {
        format!("{} over {}", self.small_text(amount_m, amount_decimals), self.mm_text(length_m, length_decimals))
    }
    /// `si` (value, optional upper end, decimals) with its SI unit, and for a US config the
    /// `shown` value in US units first; `–` when not finite.
    fn both(self, si: (f64, Option<f64>, usize), shown: (f64, Option<f64>, usize), (si_unit, us_unit): (&str, &str)) -> String {
        let si_text = range_of(si.0, si.1, si.2);
        match self {
            _ if si_text == DASH => si_text,
            DisplayUnits::Si => format!("{si_text} {si_unit}"),
            DisplayUnits::Us => format!("{} {us_unit} ({si_text} {si_unit})", range_of(shown.0, shown.1, shown.2)),
        }
    }
    /// A small length as a table number in [`DisplayUnits::length_unit`] (µm with
    /// `decimals`, µin with one fewer); `–` when not finite.
    pub fn small_cell(self, m: f64, decimals: usize) -> String {
        range_of(self.length(m), None, self.small_decimals(decimals))
    }
    /// A gear-size length as a table number in [`DisplayUnits::big_unit`] (mm with
    /// `decimals`, in with one more); `–` when not finite.
    pub fn mm_cell(self, m: f64, decimals: usize) -> String {
        range_of(self.big(m), None, self.big_decimals(decimals))
    }
    /// A force as a table number in [`DisplayUnits::force_unit`]; `–` when not finite.
    pub fn force_cell(self, n: f64, decimals: usize) -> String {
        range_of(self.force(n), None, decimals)
    }
    /// Forces (N) in display units.
    pub fn conv_force(self, v: &[f64]) -> Vec<f64> {
        v.iter().map(|&x| self.force(x)).collect()
    }
    /// Small lengths (m) in display units.
    pub fn conv_length(self, v: &[f64]) -> Vec<f64> {
        v.iter().map(|&x| self.length(x)).collect()
    }
}

/// What a text shows for a value that is not finite.
const DASH: &str = "–";

/// `lo` or `lo–hi` with `decimals`, [`DASH`] when a value is not finite.
fn range_of(lo: f64, hi: Option<f64>, decimals: usize) -> String {
    match hi {
        _ if !lo.is_finite() || hi.is_some_and(|h| !h.is_finite()) => DASH.into(),
        None => format!("{lo:.decimals$}"),
        Some(h) => format!("{lo:.decimals$}–{h:.decimals$}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torque_in_lbin_converts_to_newton_metres() {
        let t = parse("400lbin", Dimension::Torque).unwrap();
        assert!((t - 45.194_4).abs() < 1e-3, "{t}");
        assert_eq!(parse("45 Nm", Dimension::Torque).unwrap(), 45.0);
    }

    #[test]
    fn text_follows_the_config_units_with_si_after_us() {
        // 400 lb-in = 45.194 N·m, 1 lbf = 4.448 N, 1 µm = 39.37 µin, 1 in = 25.4 mm
        assert_eq!(DisplayUnits::Us.torque_text(400.0 * us::NM_PER_LBIN, 1), "400.0 lb-in (45.2 N·m)");
        assert_eq!(DisplayUnits::Si.torque_text(45.194, 1), "45.2 N·m");
        assert_eq!(DisplayUnits::Us.force_text(us::N_PER_LBF, 2), "1.00 lb (4.45 N)");
        assert_eq!(DisplayUnits::Us.small_text(1e-6, 3), "39.37 µin (1.000 µm)");
        assert_eq!(DisplayUnits::Us.mm_text(0.0254, 3), "1.0000 in (25.400 mm)");
        assert_eq!(DisplayUnits::Si.mm_text(0.0254, 3), "25.400 mm");
        // ranges and table cells; a value that is not finite is a dash, never NaN
        assert_eq!(DisplayUnits::Si.small_range_text(2.1e-6, Some(6.3e-6), 2), "2.10–6.30 µm");
        assert_eq!(DisplayUnits::Us.small_range_text(2.54e-6, Some(5.08e-6), 2), "100.0–200.0 µin (2.54–5.08 µm)");
        assert_eq!(DisplayUnits::Us.mm_range_text(0.0254, Some(0.0508), 2), "1.000–2.000 in (25.40–50.80 mm)");
        assert_eq!(DisplayUnits::Us.small_cell(2.54e-6, 2), "100.0");
        assert_eq!(DisplayUnits::Us.mm_cell(0.0254, 3), "1.0000");
        assert_eq!(DisplayUnits::Us.force_cell(us::N_PER_LBF, 1), "1.0");
        assert_eq!(DisplayUnits::Si.relief_text(20.5e-6, 5.75e-3, (2, 3)), "20.50 µm over 5.750 mm");
        assert_eq!(DisplayUnits::Us.relief_text(25.4e-6, 25.4e-3, (2, 3)), "1000.0 µin (25.40 µm) over 1.0000 in (25.400 mm)");
        for u in [DisplayUnits::Si, DisplayUnits::Us] {
            for text in [u.small_text(f64::NAN, 2), u.mm_text(f64::INFINITY, 3), u.force_text(f64::NAN, 1), u.torque_text(f64::NAN, 1)] {
                assert_eq!(text, "–");
            }
            assert_eq!(u.small_range_text(1e-6, Some(f64::NAN), 2), "–");
        }
    }

    #[test]
    fn exponents_and_spaces_are_read() {
        let e = parse("30e6 psi", Dimension::Pressure).unwrap();
        assert!((e / 1e9 - 206.84).abs() < 0.01);
        let k = parse("20e6 lb/in", Dimension::Stiffness).unwrap();
        assert!((k - 3.5025e9).abs() < 1e6, "{k}");
        assert!((parse("4875rpm", Dimension::AngularSpeed).unwrap() - 510.51).abs() < 0.01);
        assert!((parse("8 1/in", Dimension::InverseLength).unwrap() - 314.96).abs() < 0.01);
    }

    #[test]
    fn missing_or_wrong_unit_is_an_error_listing_allowed_units() {
        let e = parse("400", Dimension::Torque).unwrap_err().to_string();
        assert!(e.contains("unit is missing") && e.contains("lbin"), "{e}");
        let e = parse("3 in", Dimension::Torque).unwrap_err().to_string();
        assert!(e.contains("unit of length"), "{e}");
        assert!(parse("inf Nm", Dimension::Torque).is_err());
    }

    #[test]
    fn a_value_that_overflows_in_si_is_refused() {
        // 1e308 lb/in is finite as written and 1.75e310 N/m (inf) in SI.
        let e = parse("1e308 lb/in", Dimension::Stiffness).unwrap_err().to_string();
        assert!(e.contains("infinity") && e.contains("1e308 lb/in"), "{e}");
        assert!(parse("1e308 N/m", Dimension::Stiffness).is_ok());
    }

    #[test]
    fn rpm_unit_agrees_with_the_conversion_functions() {
        // The `rpm` unit multiplies by RAD_S_PER_RPM = π/30, which is rpm_to_rad_s(1.0) to the bit;
        // rpm_to_rad_s computes rpm·π/30 (the form of the inline conversions it replaces), so
        // other values agree within rounding.
        let one = parse("1rpm", Dimension::AngularSpeed).unwrap();
        assert_eq!(one, rpm_to_rad_s(1.0));
        assert_eq!(one, RAD_S_PER_RPM);
        assert_eq!(rad_s_to_rpm(RAD_S_PER_RPM), 1.0);
        for rpm in [1e-3, 0.5, 1.0, 100.0, 1000.0, 3000.0, 4875.0, 6000.0, 12_345.678, 1e6] {
            let w = rpm_to_rad_s(rpm);
            let parsed = parse(&format!("{rpm} rpm"), Dimension::AngularSpeed).unwrap();
            assert!((parsed - w).abs() <= 1e-15 * w, "{rpm} rpm: unit {parsed} vs function {w}");
            let back = rad_s_to_rpm(w);
            assert!((back - rpm).abs() <= 1e-15 * rpm, "{rpm} rpm → {w} rad/s → {back} rpm");
            let w_back = rpm_to_rad_s(rad_s_to_rpm(w));
            assert!((w_back - w).abs() <= 1e-15 * w, "{w} rad/s → rpm → {w_back} rad/s");
        }
    }

    #[test]
    fn typed_rpm_come_back_as_typed() {
        for rpm in [1.0, 300.0, 1000.0, 2000.0, 3000.0, 4875.0, 12_345.678, 20_000.0] {
            assert_eq!(rad_s_to_rpm(rpm_to_rad_s(rpm)), rpm, "{rpm} rpm");
            assert_eq!(rad_s_to_rpm(parse(&format!("{rpm} rpm"), Dimension::AngularSpeed).unwrap()), rpm);
        }
        // a speed that is not a short decimal in rpm is left alone
        assert_eq!(rad_s_to_rpm(1.0), 30.0 / std::f64::consts::PI);
    }

    #[test]
    fn hz_is_revolutions_per_second_and_a_case_slip_is_named() {
        assert_eq!(parse("50 Hz", Dimension::AngularSpeed).unwrap(), parse("3000 rpm", Dimension::AngularSpeed).unwrap());
        assert_eq!(rad_s_to_rpm(parse("50Hz", Dimension::AngularSpeed).unwrap()), 3000.0);
        let e = parse("206 Gpa", Dimension::Pressure).unwrap_err().to_string();
        assert!(e.contains("did you mean `GPa`") && e.contains("\"206 Gpa\""), "{e}");
        let e = parse("3000 RPM", Dimension::AngularSpeed).unwrap_err().to_string();
        assert!(e.contains("did you mean `rpm`"), "{e}");
        // a unit of another dimension is still named as such, not as a case slip
        let e = parse("3 in", Dimension::Torque).unwrap_err().to_string();
        assert!(e.contains("unit of length") && !e.contains("did you mean"), "{e}");
    }

    #[test]
    fn ranges_include_the_stop_value() {
        let r = Range::parse("0lbin:1000lbin:25lbin", Dimension::Torque).unwrap();
        assert_eq!(r.values().len(), 41);
        assert!(Range::parse("10Nm:1Nm:1Nm", Dimension::Torque).is_err());
        assert!(Range::parse("0Nm:1Nm:0Nm", Dimension::Torque).is_err());
    }
}

/// The length unit a config is written in, for messages about its geometry (issue 11
/// item 7: an interference error in inches for an inch config, not in metres).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LengthUnit {
    /// Spelling, e.g. `in` or `mm`.
    pub name: &'static str,
    /// Metres per unit.
    pub m_per_unit: f64,
}

impl LengthUnit {
    /// SI metres.
    pub const METRE: LengthUnit = LengthUnit { name: "m", m_per_unit: 1.0 };

    /// The length unit `input` (e.g. `"3.5 in"`) is written in, if it is one.
    pub fn of(input: &str) -> Option<LengthUnit> {
        let compact: String = input.chars().filter(|c| !c.is_whitespace()).collect();
        UNITS
            .iter()
            .filter(|u| u.1 == Dimension::Length && compact.ends_with(u.0))
            .filter(|u| compact[..compact.len() - u.0.len()].parse::<f64>().is_ok())
            .map(|u| LengthUnit { name: u.0, m_per_unit: u.2 })
            .next()
    }

    /// `m` metres in this unit with five significant digits, e.g. `3.5000 in`.
    pub fn show(&self, m: f64) -> String {
        let v = m / self.m_per_unit;
        if !v.is_finite() || v == 0.0 {
            return format!("{v} {}", self.name);
        }
        if !(1e-4..1e6).contains(&v.abs()) {
            return format!("{v:.4e} {}", self.name);
        }
        let decimals = (4 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
        format!("{v:.decimals$} {}", self.name)
    }
}
