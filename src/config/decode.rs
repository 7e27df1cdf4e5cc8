//! Decoding and validation: the raw sections ([`super::raw`]) → the physics types, in SI,
//! each value checked against its physical range (errors name the file and the field).

use super::raw::*;
use super::{Ctx, FrictionDefaults, Operating, StaticSettings};
use crate::contact::ContactSettings;
use crate::dynamics::friction::{FrictionKind, Lubricant, FRICTION_MODEL_NAMES};
use crate::dynamics::support::{Direction, Housing, Mounting, ShaftSection, ShaftSupport};
use crate::dynamics::Rig;
use crate::error::Result;
use crate::geometry::relief::Shape;
use crate::geometry::{GearPair, GearSpec, PairSpec, MAX_LEAD_MODULES};
use crate::units::{self, Dimension};
use std::path::{Path, PathBuf};

/// Physical ranges of the config's material, lubricant and friction values (SI). Wide on
/// purpose: they catch typing and unit errors, not unusual designs.
/// Engineering materials from polymers to tungsten carbide (≈ 900…15600 kg/m³).
pub(super) const DENSITY_KG_M3: (f64, f64) = (500.0, 25_000.0);
/// Face widths of real spur gears (fine-pitch gears to mill gears of ≈ 1 m).
pub(super) const FACE_WIDTH_M: (f64, f64) = (1e-4, 2.0);
/// Dynamic viscosity of lubricants at operating temperature (0.1 cP … 10⁴ cP).
pub(super) const VISCOSITY_PA_S: (f64, f64) = (1e-4, 10.0);
/// Composite surface roughness, superfinished (1 nm) to rough-machined (100 µm).
pub(super) const ROUGHNESS_M: (f64, f64) = (1e-9, 1e-4);
/// Oil temperature, pour point of synthetic oils to thermal breakdown (°C).
pub(super) const OIL_TEMPERATURE_C: (f64, f64) = (-60.0, 250.0);
/// φ of friction model IV (seed eq. 13): a transition over 0.1 µm … 10 cm of roll.
pub(super) const PHI_PER_M: (f64, f64) = (10.0, 1e7);

/// The optional operating and friction keys `raw` sets (see [`Config::given`]).
pub(super) fn given_keys(raw: &RawConfig) -> Vec<&'static str> {
    let op = raw.operating.as_ref();
    [
        ("operating.torque", op.is_some_and(|o| o.torque.is_some())),
        ("operating.speed", op.is_some_and(|o| o.speed.is_some())),
        ("operating.torque_range", op.is_some_and(|o| o.torque_range.is_some())),
        ("friction.model", raw.friction.is_some()),
        ("friction.mu", raw.friction.as_ref().is_some_and(|f| f.mu.is_some())),
        ("friction.phi", raw.friction.as_ref().is_some_and(|f| f.phi.is_some())),
        ("pinion.mass", raw.pinion.mass.is_some()),
        ("pinion.inertia", raw.pinion.inertia.is_some()),
        ("gear.mass", raw.gear.mass.is_some()),
        ("gear.inertia", raw.gear.inertia.is_some()),
    ]
    .into_iter()
    .filter_map(|(k, set)| set.then_some(k))
    .collect()
}

/// The length unit the config's gear data is written in (of `pinion.outside_diameter`,
/// `pair.center_distance`, `pair.face_width` or `pair.module`, the first given), for
/// geometry messages; metres if none names one.
pub(super) fn length_unit(raw: &RawConfig) -> units::LengthUnit {
    [&raw.pinion.outside_diameter, &raw.pair.center_distance, &Some(raw.pair.face_width.clone()), &raw.pair.module]
        .into_iter()
        .flatten()
        .find_map(|v| units::LengthUnit::of(v))
        .unwrap_or(units::LengthUnit::METRE)
}

/// Validity warnings of both supports, frequencies of interest up to the 3rd mesh order at
/// the config's operating speed (without `operating.speed` only the mass check applies:
/// no frequency of interest is known).
pub(super) fn support_warnings(rig: &Rig, pair: &GearPair, speed_rad_s: Option<f64>) -> Vec<String> {
    let f_interest = speed_rad_s.map_or(0.0, |w| 3.0 / pair.mesh_period_s(w));
    let mut w = Vec::new();
    for (who, s, m) in [("pinion", &rig.pinion_support, pair.pinion.mass_kg), ("gear", &rig.gear_support, pair.gear.mass_kg)] {
        if let Some(s) = s {
            w.extend(s.warnings(m, f_interest).into_iter().map(|x| format!("rig.{who}_support: {x}")));
        }
    }
    w
}

/// The elastic constants of `[material]` (SI), shared by both gears.
pub(super) struct Material {
    youngs_modulus_pa: f64,
    poisson: f64,
    density_kg_m3: f64,
}

/// `[pair]`, `[material]`, `[pinion]` and `[gear]`: the pair's input description (SI).
pub(super) fn pair_spec(c: &Ctx<'_>, raw: &RawConfig) -> Result<PairSpec> {
    let module = match (&raw.pair.module, &raw.pair.diametral_pitch) {
        (Some(m), None) => c.pos("pair.module", m, Dimension::Length)?,
        (None, Some(p)) => 1.0 / c.pos("pair.diametral_pitch", p, Dimension::InverseLength)?,
        _ => return Err(c.err("pair.module", "give exactly one of `module` and `diametral_pitch`")),
    };
    let mat = &raw.material;
    let material = Material {
        youngs_modulus_pa: c.pos("material.youngs_modulus", &mat.youngs_modulus, Dimension::Pressure)?,
        poisson: c.ratio("material.poisson", mat.poisson, 0.01, 0.49)?,
        density_kg_m3: c.within("material.density", &mat.density, Dimension::Density, DENSITY_KG_M3, "kg/m³")?,
    };
    let rho_coef = c.ratio("pair.cutter_tip_radius_coefficient", raw.pair.cutter_tip_radius_coefficient, 0.0, 0.45)?;
    Ok(PairSpec {
        name: raw.name.clone(),
        module_m: module,
        pressure_angle_rad: pressure_angle(c, &raw.pair.pressure_angle)?,
        center_distance_m: raw.pair.center_distance.as_ref().map(|s| c.pos("pair.center_distance", s, Dimension::Length)).transpose()?,
        face_width_m: c.within("pair.face_width", &raw.pair.face_width, Dimension::Length, FACE_WIDTH_M, "m")?,
        cutter_tip_radius_m: rho_coef * module,
        pinion: gear_spec(c, "pinion", &raw.pinion, &material)?,
        gear: gear_spec(c, "gear", &raw.gear, &material)?,
    })
}

/// `pair.pressure_angle` within [`crate::geometry::MIN_PRESSURE_ANGLE_DEG`]…[`crate::geometry::MAX_PRESSURE_ANGLE_DEG`]
/// (the error repeats the value as written, not a 300-digit conversion).
pub(super) fn pressure_angle(c: &Ctx<'_>, v: &str) -> Result<f64> {
    use crate::geometry::{MAX_PRESSURE_ANGLE_DEG as HI, MIN_PRESSURE_ANGLE_DEG as LO};
    let a = c.q("pair.pressure_angle", v, Dimension::Angle)?;
    if a >= LO.to_radians() && a <= HI.to_radians() {
        Ok(a)
    } else {
        Err(c.err("pair.pressure_angle", format!("must be within {LO}°…{HI}° (standard racks: 14.5°, 20°, 25°), got {v:?}")))
    }
}

/// `[pinion]` or `[gear]` (named `who` in errors): one gear's input description (SI).
pub(super) fn gear_spec(c: &Ctx<'_>, who: &str, g: &RawGear, mat: &Material) -> Result<GearSpec> {
    let f = |n: &str| format!("{who}.{n}");
    if g.teeth < 5 || g.teeth > 10_000 {
        return Err(c.err(&f("teeth"), format!("must be an integer within 5…10000, got {}", g.teeth)));
    }
    let opt = |n: &str, v: &Option<String>, d: Dimension| v.as_ref().map(|s| c.pos(&f(n), s, d)).transpose();
    Ok(GearSpec {
        teeth: g.teeth as u32,
        tip_radius_m: opt("outside_diameter", &g.outside_diameter, Dimension::Length)?.map(|d| d / 2.0),
        root_radius_m: opt("root_diameter", &g.root_diameter, Dimension::Length)?.map(|d| d / 2.0),
        addendum_coefficient: c.ratio(&f("addendum_coefficient"), g.addendum_coefficient.unwrap_or(1.0), 0.5, 1.5)?,
        dedendum_coefficient: c.ratio(&f("dedendum_coefficient"), g.dedendum_coefficient.unwrap_or(1.25), 0.8, 1.8)?,
        profile_shift: c.ratio(&f("profile_shift"), g.profile_shift.unwrap_or(0.0), -1.0, 1.5)?,
        tooth_thickness_m: opt("tooth_thickness", &g.tooth_thickness, Dimension::Length)?,
        bore_radius_m: c.pos(&f("bore_radius"), &g.bore_radius, Dimension::Length)?,
        youngs_modulus_pa: mat.youngs_modulus_pa,
        poisson: mat.poisson,
        density_kg_m3: mat.density_kg_m3,
        mass_kg: opt("mass", &g.mass, Dimension::Mass)?,
        inertia_kg_m2: opt("inertia", &g.inertia, Dimension::Inertia)?,
    })
}

/// `[rig]`: bearing stiffnesses (the gear's default to the pinion's) and damping ratios.
pub(super) fn rig(c: &Ctx<'_>, r: &RawRig) -> Result<Rig> {
    let ps = r.pinion_support.as_ref().map(|s| support(c, "rig.pinion_support", s)).transpose()?;
    let ph = r.pinion_support.as_ref().and_then(|s| s.housing.as_ref()).map(|h| housing(c, "rig.pinion_support.housing", h)).transpose()?;
    // the gear's support (and housing) defaults to the pinion's, as its lumped springs do
    let (gs, gh) = match &r.gear_support {
        Some(s) => {
            let gh = s.housing.as_ref().map(|h| housing(c, "rig.gear_support.housing", h)).transpose()?;
            (Some(support(c, "rig.gear_support", s)?), gh)
        }
        None if r.gear_bearing_stiffness_loa.is_none() && r.gear_bearing_stiffness_oloa.is_none() => (ps.clone(), ph),
        None => (None, None),
    };
    if ph.is_some() != gh.is_some() {
        let who = if ph.is_some() { "rig.gear_support.housing" } else { "rig.pinion_support.housing" };
        return Err(c.err(who, "missing: the housing DOFs are modelled for both gears or for neither (give both housings)"));
    }
    let lumped = |n: &str, v: &Option<String>| -> Result<Option<f64>> { v.as_ref().map(|s| c.pos(n, s, Dimension::Stiffness)).transpose() };
    let (kpl, kpo) =
        (lumped("rig.bearing_stiffness_loa", &r.bearing_stiffness_loa)?, lumped("rig.bearing_stiffness_oloa", &r.bearing_stiffness_oloa)?);
    let (kgl, kgo) = (
        lumped("rig.gear_bearing_stiffness_loa", &r.gear_bearing_stiffness_loa)?,
        lumped("rig.gear_bearing_stiffness_oloa", &r.gear_bearing_stiffness_oloa)?,
    );
    let (p, g) = (
        gear_support_stiffness(c, "pinion", ps.as_ref(), (kpl, kpo), None)?,
        gear_support_stiffness(c, "gear", gs.as_ref(), (kgl, kgo), Some((kpl, kpo)))?,
    );
    Ok(Rig {
        k_pinion_loa: p.0,
        k_pinion_oloa: p.1,
        k_gear_loa: g.0,
        k_gear_oloa: g.1,
        bearing_damping_ratio: c.ratio("rig.bearing_damping_ratio", r.bearing_damping_ratio, 0.0, 1.0)?,
        mesh_damping_ratio: c.ratio("rig.mesh_damping_ratio", r.mesh_damping_ratio, 0.0, 1.0)?,
        support_mass_kg: [p.2, p.3, g.2, g.3],
        pinion_support: ps,
        gear_support: gs,
        pinion_housing: ph,
        gear_housing: gh,
        support_warnings: vec![],
        beam: None,
    })
}

/// (k_LOA, k_OLOA, added mass LOA, added mass OLOA) of one gear: from its support, or its
/// lumped springs, or (gear only) the pinion's lumped springs; a support and lumped
/// springs together are ambiguous and refused.
pub(super) fn gear_support_stiffness(
    c: &Ctx<'_>,
    who: &str,
    support: Option<&ShaftSupport>,
    lumped: (Option<f64>, Option<f64>),
    fallback: Option<(Option<f64>, Option<f64>)>,
) -> Result<(f64, f64, f64, f64)> {
    let prefix = if who == "pinion" { "" } else { "gear_" };
    if let Some(s) = support {
        if lumped.0.is_some() || lumped.1.is_some() {
            return Err(c.err(
                &format!("rig.{prefix}bearing_stiffness_loa"),
                format!("give either rig.{who}_support or the lumped springs, not both"),
            ));
        }
        let (x, y) = (s.lumped(Direction::Loa), s.lumped(Direction::Oloa));
        return Ok((x.stiffness_n_per_m, y.stiffness_n_per_m, x.participating_mass_kg, y.participating_mass_kg));
    }
    let missing = || {
        c.err(
            &format!("rig.{prefix}bearing_stiffness_loa"),
            format!("missing: give the {who}'s lumped bearing stiffness (LOA and OLOA) or rig.{who}_support"),
        )
    };
    let pick = |v: Option<f64>, f: Option<f64>| v.or(f).ok_or_else(missing);
    let (fl, fo) = fallback.unwrap_or((None, None));
    Ok((pick(lumped.0, fl)?, pick(lumped.1, fo)?, 0.0, 0.0))
}

/// `[rig.*_support]`: the shaft, its bearings and the gear position, validated.
pub(super) fn support(c: &Ctx<'_>, field: &str, s: &RawSupport) -> Result<ShaftSupport> {
    let f = |n: &str| format!("{field}.{n}");
    let len = |n: &str, v: &str| c.pos(&f(n), v, Dimension::Length);
    let mounting = match (&s.gear_position, &s.overhang) {
        (Some(a), None) => Mounting::Straddle { gear_position_m: len("gear_position", a)? },
        (None, Some(o)) => Mounting::Overhung { overhang_m: len("overhang", o)? },
        _ => {
            return Err(
                c.err(&f("gear_position"), "give exactly one of gear_position (between the bearings) or overhang (beyond bearing 2)")
            )
        }
    };
    let mut sections = Vec::with_capacity(s.section.len());
    for (i, r) in s.section.iter().enumerate() {
        let g = |n: &str| format!("section[{i}].{n}");
        let inner = r.inner_diameter.as_ref().map_or(Ok(0.0), |d| c.q(&f(&g("inner_diameter")), d, Dimension::Length))?;
        sections.push(ShaftSection {
            length_m: len(&g("length"), &r.length)?,
            outer_diameter_m: len(&g("outer_diameter"), &r.outer_diameter)?,
            inner_diameter_m: inner,
        });
    }
    let k = |n: &str, v: &[String; 2]| -> Result<[f64; 2]> {
        Ok([c.pos(&f(&format!("{n}[0]")), &v[0], Dimension::Stiffness)?, c.pos(&f(&format!("{n}[1]")), &v[1], Dimension::Stiffness)?])
    };
    let sup = ShaftSupport {
        sections,
        span_m: len("span", &s.span)?,
        mounting,
        youngs_modulus_pa: c.pos(&f("youngs_modulus"), &s.youngs_modulus, Dimension::Pressure)?,
        poisson: c.ratio(&f("poisson"), s.poisson, 0.01, 0.49)?,
        density_kg_m3: c.pos(&f("density"), &s.density, Dimension::Density)?,
        bearing_loa_n_per_m: k("bearing_stiffness_loa", &s.bearing_stiffness_loa)?,
        bearing_oloa_n_per_m: k("bearing_stiffness_oloa", &s.bearing_stiffness_oloa)?,
    };
    sup.validate().map_err(|(name, message)| c.err(&f(&name), message))?;
    Ok(sup)
}

/// `[rig.*_support.housing]` (named `field` in errors): mass, mount stiffness per
/// direction (N/m or lb/in), damping ratio (default [`Housing::DEFAULT_DAMPING_RATIO`]).
pub(super) fn housing(c: &Ctx<'_>, field: &str, h: &RawHousing) -> Result<Housing> {
    let f = |n: &str| format!("{field}.{n}");
    let need = |n: &str, v: &Option<String>, d: Dimension, range: &str| -> Result<f64> {
        let v = v.as_ref().ok_or_else(|| c.err(&f(n), format!("missing: give the housing {n} ({range})")))?;
        let x = c.q(&f(n), v, d)?;
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(c.err(&f(n), format!("must be finite and > 0 ({range}), got {v:?}")))
        }
    };
    let zeta = h.damping_ratio.unwrap_or(Housing::DEFAULT_DAMPING_RATIO);
    let out = Housing {
        mass_kg: need("mass", &h.mass, Dimension::Mass, "> 0 kg")?,
        stiffness_loa_n_per_m: need("stiffness_loa", &h.stiffness_loa, Dimension::Stiffness, "> 0 N/m")?,
        stiffness_oloa_n_per_m: need("stiffness_oloa", &h.stiffness_oloa, Dimension::Stiffness, "> 0 N/m")?,
        damping_ratio: c.ratio(&f("damping_ratio"), zeta, 0.0, 1.0)?,
    };
    out.validate().map_err(|(name, message)| c.err(&f(&name), message))?;
    Ok(out)
}

/// `[lubricant]`: the oil and surface data, and the (informative) oil temperature in °C.
pub(super) fn lubricant(c: &Ctx<'_>, l: Option<&RawLubricant>) -> Result<(Option<Lubricant>, Option<f64>)> {
    let lubricant = l
        .map(|l| -> Result<Lubricant> {
            Ok(Lubricant {
                viscosity_Pa_s: c.within("lubricant.viscosity", &l.viscosity, Dimension::Viscosity, VISCOSITY_PA_S, "Pa·s")?,
                roughness_m: c.within("lubricant.roughness", &l.roughness, Dimension::Length, ROUGHNESS_M, "m")?,
            })
        })
        .transpose()?;
    let oil_temperature_c = l
        .and_then(|l| l.temperature.as_ref())
        .map(|t| c.within("lubricant.temperature", t, Dimension::Temperature, OIL_TEMPERATURE_C, "°C"))
        .transpose()?;
    Ok((lubricant, oil_temperature_c))
}

/// μ_avg of a `[friction]` section that names a μ-law (`coulomb`, `smooth`) but no `mu`:
/// a documented default (docs/config.md), listed in the run's `defaults_used`. The value is
/// the seed's time-averaged Coulomb coefficient (seed §4, Figs. 9–16).
pub const DEFAULT_MU: f64 = 0.04;
/// φ of friction model IV (seed eq. 13) when `friction.phi` is not given: gearopt's
/// regularising factor (a transition over ≈ 0.2 mm of roll, docs/friction-models.md), a
/// property of the smoothed law, not of a pair.
pub const DEFAULT_PHI_PER_M: f64 = 5e3;

/// `[friction]`: the law, μ and φ (`None` without the section; μ [`DEFAULT_MU`] and φ
/// [`DEFAULT_PHI_PER_M`] when the section leaves them out).
pub(super) fn friction(c: &Ctx<'_>, f: Option<&RawFriction>) -> Result<Option<FrictionDefaults>> {
    let Some(f) = f else { return Ok(None) };
    Ok(Some(FrictionDefaults {
        model: f
            .model
            .parse()
            .map_err(|_| c.err("friction.model", format!("unknown model {:?}; allowed: {}", f.model, FRICTION_MODEL_NAMES.join(", "))))?,
        mu: FrictionKind::check_mu(f.mu.unwrap_or(DEFAULT_MU)).map_err(|m| c.err("friction.mu", m))?,
        phi_per_m: f
            .phi
            .as_ref()
            .map_or(Ok(DEFAULT_PHI_PER_M), |p| c.within("friction.phi", p, Dimension::InverseLength, PHI_PER_M, "1/m"))?,
    }))
}

/// `[relief]`: the peak design torque (N·m, required) and the shape of the classical designs.
pub(super) fn relief(c: &Ctx<'_>, r: Option<&RawRelief>) -> Result<(f64, Shape)> {
    match r {
        None => Err(c.err("relief.peak_torque", "missing: the classical designs need a peak design torque")),
        Some(rr) => Ok((
            c.torque("relief.peak_torque", &rr.peak_torque)?,
            Shape::from_name(rr.shape.as_deref().unwrap_or("linear")).map_err(|e| c.err("relief.shape", e.to_string()))?,
        )),
    }
}

/// `static.stiffness_table`: a relative path that stays inside the config file's folder
/// (docs/config.md); an absolute path or a `..` step is refused (give any other
/// table with `--stiffness-table`).
pub(super) fn table_path(c: &Ctx<'_>, config: &Path, table: &str) -> Result<PathBuf> {
    let p = Path::new(table);
    let inside = p.components().all(|k| matches!(k, std::path::Component::Normal(_) | std::path::Component::CurDir));
    if table.trim().is_empty() || !inside {
        return Err(c.err(
            "static.stiffness_table",
            format!("{table:?} must be a relative path inside the config file's folder (no absolute path, no `..`); use --stiffness-table for a table elsewhere"),
        ));
    }
    Ok(config.parent().unwrap_or(Path::new(".")).join(p))
}

/// Work budget of one loaded static contact solution (one design at one torque), in
/// face-slice solves: `positions_per_cycle × (face_slices + 3)` when the face is sliced (a
/// Clarabel QP per position; the 3 is its per-position overhead). Measured (release, the
/// 2-core reference machine, NASA pair, `static --torque 400lbin --relief none`): 256 × 200
/// slices 2.0 s, 655 × 200 5.0 s, 65536 × 2 12.5 s, i.e. ≈ 37 µs per unit; so the budget
/// keeps one solution near 5 s. One slice is solved in closed form (water-filling; 65536
/// positions 0.3 s) and is not limited. The compliance settings are cheap even at their
/// maxima (tabulated tooth integrals: 10001 stiffness points × 100000 integration points,
/// `geometry` 0.29 s), so they need no budget.
pub const MAX_STATIC_WORK: usize = 131_072;

/// `[static]`: the static-model settings; the stiffness table resolves against the config's folder `path`.
pub(super) fn static_settings(c: &Ctx<'_>, st: Option<&RawStatic>, path: &Path) -> Result<StaticSettings> {
    let s = static_counts(c, st, path)?;
    let work = s.positions_per_cycle * (s.face_slices + 3);
    if s.face_slices > 1 && work > MAX_STATIC_WORK {
        return Err(c.err(
            "static.positions_per_cycle × static.face_slices",
            format!(
                "{} positions × ({} slices + 3) = {work} face-slice solves per static contact solution, above the work budget {MAX_STATIC_WORK} (≈ 5 s each; the static command solves one per design and torque): lower static.positions_per_cycle or static.face_slices",
                s.positions_per_cycle, s.face_slices
            ),
        ));
    }
    Ok(s)
}

/// The `[static]` counts, each within its own range.
pub(super) fn static_counts(c: &Ctx<'_>, st: Option<&RawStatic>, path: &Path) -> Result<StaticSettings> {
    Ok(StaticSettings {
        positions_per_cycle: c.count("static.positions_per_cycle", st.and_then(|s| s.positions_per_cycle), 256, 16, 65_536)?,
        face_slices: c.count("static.face_slices", st.and_then(|s| s.face_slices), 1, 1, 200)?,
        stiffness_table: st.and_then(|s| s.stiffness_table.as_deref()).map(|p| table_path(c, path, p)).transpose()?,
        stiffness_points: c.count("static.stiffness_points", st.and_then(|s| s.stiffness_points), 201, 11, 10_001)?,
        integration_points: c.count("static.integration_points", st.and_then(|s| s.integration_points), 64, 20, 100_000)?,
    })
}

/// `[operating]`: the torque, speed and torque range the file gives (no defaults).
pub(super) fn operating(c: &Ctx<'_>, op: Option<&RawOperating>) -> Result<Operating> {
    Ok(Operating {
        torque_nm: op.and_then(|o| o.torque.as_ref()).map(|t| c.torque("operating.torque", t)).transpose()?,
        speed_rad_s: op.and_then(|o| o.speed.as_ref()).map(|t| c.pos("operating.speed", t, Dimension::AngularSpeed)).transpose()?,
        torque_range_nm: op
            .and_then(|o| o.torque_range.as_ref())
            .map(|t| units::Range::parse(t, Dimension::Torque).map_err(|e| c.err("operating.torque_range", e.to_string())))
            .transpose()?
            .map(|r| r.values()),
    })
}

/// The `[operating]` values a config gives lie in the pair's physical range
/// ([`GearPair::check_operating`]).
pub(super) fn check_operating_range(c: &Ctx<'_>, op: &Operating, pair: &GearPair) -> Result<()> {
    let torque = |field: &str, t: f64| pair.check_torque(t).map_err(|m| c.err(field, m));
    op.torque_nm.map_or(Ok(()), |t| torque("operating.torque", t))?;
    op.speed_rad_s.map_or(Ok(()), |w| pair.check_speed(w).map_err(|m| c.err("operating.speed", m)))?;
    op.torque_range_nm.iter().flatten().try_for_each(|&t| torque("operating.torque_range", t))
}
/// Default Pasternak decay length ℓ: the whole tooth depth (mean of pinion and gear,
/// r_a − r_f), docs/contact.md.
pub(super) fn default_coupling_length(pair: &GearPair) -> f64 {
    0.5 * (pair.pinion.tip_radius_m - pair.pinion.root_radius_m + pair.gear.tip_radius_m - pair.gear.root_radius_m)
}

/// The local (Hertzian line-contact) compliance of the pair over the whole face (m/N), the
/// uncoupled part of the slice compliance (Yang & Sun 1985, the Hertz term of the analytical
/// k(s); docs/contact.md §2).
pub(super) fn local_contact_compliance(pair: &GearPair) -> f64 {
    use crate::compliance::tooth_blank;
    crate::compliance::hertz_compliance(&tooth_blank(pair, &pair.pinion), &tooth_blank(pair, &pair.gear), pair.face_width_m)
}

pub(super) fn lead(c: &Ctx<'_>, who: &str, r: Option<&RawLead>, pair: &GearPair) -> Result<crate::contact::LeadModification> {
    let max = MAX_LEAD_MODULES * pair.module_m;
    let b = pair.face_width_m;
    let Some(r) = r else { return Ok(Default::default()) };
    let q = |key: &str, v: &Option<String>, range: (f64, f64)| -> Result<f64> {
        v.as_ref().map_or(Ok(0.0), |v| c.within(&format!("contact.{who}.{key}"), v, Dimension::Length, range, "m"))
    };
    let m = crate::contact::LeadModification {
        crowning_m: q("crowning", &r.crowning, (0.0, max))?,
        end_relief_m: q("end_relief", &r.end_relief, (0.0, max))?,
        end_relief_length_m: q("end_relief_length", &r.end_relief_length, (0.0, 0.5 * b))?,
        helix_slope_m: q("helix_slope", &r.helix_slope, (-max, max))?,
    };
    if m.end_relief_m > 0.0 && m.end_relief_length_m <= 0.0 {
        return Err(c.err(
            &format!("contact.{who}.end_relief_length"),
            "an end relief amount > 0 needs a length within 0…b/2 (it would be dropped)",
        ));
    }
    Ok(m)
}

/// `[contact]`, validated against the pair (ranges in docs/config.md).
pub(super) fn contact_settings(c: &Ctx<'_>, raw: Option<&RawContact>, pair: &GearPair, rig: &Rig) -> Result<ContactSettings> {
    use crate::contact::{ContactExtent, Coupling, FaceWidth};
    let extent = match raw.and_then(|r| r.extent.as_deref()) {
        None => ContactExtent::PathOfContact,
        Some(e) => {
            ContactExtent::from_name(e).ok_or_else(|| c.err("contact.extent", format!("unknown extent {e:?}; allowed: path, extended")))?
        }
    };
    let length = raw.and_then(|r| r.coupling_length.as_ref()).map_or(Ok(default_coupling_length(pair)), |v| {
        c.within("contact.coupling_length", v, Dimension::Length, (1e-6, 10.0 * pair.face_width_m), "m")
    })?;
    let coupling = match raw.and_then(|r| r.coupling.as_deref()) {
        None | Some("pasternak") => Coupling::Pasternak { length_m: length },
        Some("independent") => Coupling::Independent,
        Some(o) => return Err(c.err("contact.coupling", format!("unknown coupling {o:?}; allowed: pasternak, independent"))),
    };
    let gamma_max = MAX_LEAD_MODULES * pair.module_m / pair.face_width_m;
    let misalignment = raw
        .and_then(|r| r.misalignment.as_ref())
        .map_or(Ok(0.0), |v| c.within("contact.misalignment", v, Dimension::Angle, (-gamma_max, gamma_max), "rad"))?;
    let face = FaceWidth {
        face_width_m: pair.face_width_m,
        pinion: lead(c, "pinion", raw.and_then(|r| r.pinion.as_ref()), pair)?,
        gear: lead(c, "gear", raw.and_then(|r| r.gear.as_ref()), pair)?,
        misalignment_rad: misalignment,
        misalignment_per_load_rad_per_n: support_misalignment(c, raw, rig)?,
        coupling,
        local_compliance_m_per_n: local_contact_compliance(pair),
    };
    Ok(ContactSettings { extent, face })
}

/// `contact.support_misalignment = true`: γ' (rad/N) of the pair's shaft supports, which
/// both gears need (docs/config.md); 0 when off.
pub(super) fn support_misalignment(c: &Ctx<'_>, raw: Option<&RawContact>, rig: &Rig) -> Result<f64> {
    if raw.and_then(|r| r.support_misalignment) != Some(true) {
        return Ok(0.0);
    }
    rig.support_misalignment_per_n().ok_or_else(|| {
        c.err(
            "contact.support_misalignment",
            "needs shaft supports for both gears ([rig.pinion_support], and [rig.gear_support] or the pinion's inherited): lumped springs have no shaft geometry",
        )
    })
}

/// The misalignment under the peak design load, γ + γ' W_peak, within the bound of
/// `contact.misalignment` (|γ| b ≤ 5 % of the module).
pub(super) fn check_loaded_misalignment(c: &Ctx<'_>, contact: &ContactSettings, pair: &GearPair, peak_torque_nm: f64) -> Result<()> {
    let f = &contact.face;
    let w = peak_torque_nm / pair.pinion.base_radius_m;
    let (gamma, max) = (f.at_load(w).misalignment_rad, MAX_LEAD_MODULES * pair.module_m / pair.face_width_m);
    if f.misalignment_per_load_rad_per_n != 0.0 && gamma.abs() > max {
        return Err(c.err(
            "contact.support_misalignment",
            format!(
                "the supports tilt the mesh by {:.4e} rad/N: at the peak design load ({w:.1} N) the misalignment is {gamma:.4e} rad, above the bound {max:.4e} rad (|γ| × face width ≤ 5 % of the module); stiffen or centre the shafts",
                f.misalignment_per_load_rad_per_n
            ),
        ));
    }
    Ok(())
}
