//! Diagnose on data gearopt did not generate (issue 25): the seven public oracle sets of
//! `../shared/data/oracle-sets/` (written by an independent implementation of the seed
//! model; copied unchanged to `tests/data/oracle-sets/`, see ORIGIN.md there), each diagnosed as its `TRUTH.toml`
//! says: the hidden effect named, μ within 10 %, relief amounts within 15 %, the nominal
//! set with nothing named (exit 0), the profile slope (outside the candidates) with
//! nothing named and an unexplained residual (exit 4). The constants of the diagnosis are
//! not tuned on these sets (docs/diagnose.md, "Oracle sets").

use gearopt::diagnose::adequacy::Verdict;
use gearopt::diagnose::{diagnose_with, DiagnoseOptions, DiagnosisSummary};
use std::path::{Path, PathBuf};

/// The oracle sets, copied unchanged from `../shared/data/oracle-sets` into
/// `tests/data/oracle-sets` (ORIGIN.md there), so a clean clone runs them.
fn oracle_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/oracle-sets");
    assert!(dir.join("TRUTH.toml").is_file(), "{} (with TRUTH.toml) is missing", dir.display());
    dir
}

fn truth() -> toml::Table {
    toml::from_str(&std::fs::read_to_string(oracle_dir().join("TRUTH.toml")).unwrap()).unwrap()
}

fn config() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml")
}

fn diagnose_set(name: &str) -> DiagnosisSummary {
    let started = std::time::Instant::now();
    let s = diagnose_with(&oracle_dir().join(name), Some(&config()), None, false, &DiagnoseOptions::default()).unwrap();
    println!(
        "{name}: named {:?}, parameters {}, verdict {:?} (exit {}), κ {:.3}, gap {:.4} → {:.4} → {:.4}, {:.1} s",
        s.named_effects,
        serde_json::Value::Object(s.parameters.clone()),
        s.adequacy.verdict,
        if s.unexplained.remains { 4 } else { 0 },
        s.calibration.mesh_stiffness_scale,
        s.gap_before,
        s.gap_calibrated,
        s.gap_after,
        started.elapsed().as_secs_f64()
    );
    println!("  {}", s.adequacy.sentence);
    for e in &s.evidence {
        println!("  {e}");
    }
    for c in &s.candidates {
        println!(
            "  candidate round {} {}: ΔBIC {:.1}, gap {:.4}, κ {:.3}, {:?}",
            c.round, c.name, c.delta_bic, c.gap, c.mesh_stiffness_scale, c.parameters
        );
    }
    s
}

fn param(s: &DiagnosisSummary, effect: &str, key: &str) -> f64 {
    s.parameters[effect][key].as_f64().unwrap_or_else(|| panic!("{effect}.{key} missing: {:?}", s.parameters))
}

fn within(name: &str, got: f64, truth: f64, rel: f64) {
    let err = (got - truth) / truth;
    assert!(err.abs() <= rel, "{name}: {got:.4e} against the truth {truth:.4e} ({:+.1} %, allowed ±{:.0} %)", 100.0 * err, 100.0 * rel);
}

fn named_set(s: &DiagnosisSummary) -> Vec<&str> {
    let mut v: Vec<&str> = s.named_effects.iter().map(String::as_str).collect();
    v.sort();
    v
}

/// A named effect exits 0 whatever remains: code 4 only for nothing named and unexplained.
fn exits_zero(s: &DiagnosisSummary) {
    assert!(!s.unexplained.remains, "exit 4 with {:?} named: {}", s.named_effects, s.adequacy.sentence);
}

#[test]
fn p01_coulomb_with_tooth_channels() {
    let t = &truth()["p01-coulomb-tooth"];
    let s = diagnose_set("p01-coulomb-tooth");
    assert_eq!(named_set(&s), ["sliding_friction"]);
    within("μ", param(&s, "sliding_friction", "mu"), t["mu_avg"].as_float().unwrap(), 0.10);
    exits_zero(&s);
}

#[test]
fn p02_smooth_friction_is_named() {
    let s = diagnose_set("p02-smooth-friction");
    assert_eq!(named_set(&s), ["sliding_friction"]);
    exits_zero(&s);
}

/// The smooth law's sharpness φ is fitted with μ (the config's φ, 5000 1/m, is only the
/// start): the friction-law step chooses the smooth law by BIC, μ within 10 % and φ within
/// 15 % (the set's TRUTH.toml: μ 0.03, φ 2000 1/m).
#[test]
fn p02_smooth_friction_law_and_mu() {
    let t = &truth()["p02-smooth-friction"];
    let s = diagnose_set("p02-smooth-friction");
    assert_eq!(s.friction_law.as_ref().map(|l| l.chosen.as_str()), Some("smooth"));
    within("μ", param(&s, "sliding_friction", "mu"), t["mu_avg"].as_float().unwrap(), 0.10);
    within("φ", param(&s, "sliding_friction", "phi_per_m"), t["phi_per_m"].as_float().unwrap(), 0.15);
    exits_zero(&s);
}

#[test]
fn p03_relief_per_gear_and_friction() {
    let t = &truth()["p03-relief-per-gear-friction"];
    let s = diagnose_set("p03-relief-per-gear-friction");
    let names = named_set(&s);
    assert!(names.contains(&"sliding_friction"), "{names:?}");
    let relief = *names.iter().find(|n| n.starts_with("tip_relief")).unwrap_or_else(|| panic!("no relief named: {names:?}"));
    assert_eq!(names.len(), 2, "{names:?}");
    within("μ", param(&s, "sliding_friction", "mu"), t["mu_avg"].as_float().unwrap(), 0.10);
    // the friction entry carries friction's parameters, not the relief's (the bug of main)
    assert!(s.parameters["sliding_friction"].get("amount_m").is_none(), "{:?}", s.parameters["sliding_friction"]);
    assert_eq!(relief, "tip_relief_per_gear", "the two gears' reliefs differ (10 µm and 5 µm)");
    within("pinion relief amount", param(&s, relief, "pinion_amount_m"), t["relief_ca_pinion_m"].as_float().unwrap(), 0.15);
    within("gear relief amount", param(&s, relief, "gear_amount_m"), t["relief_ca_gear_m"].as_float().unwrap(), 0.15);
    exits_zero(&s);
}

/// The pinion spacing error of one-revolution records with the instrumented-tooth
/// channels: `spacing_error` named (exit 0), its RMS within 15 % of the truth's (mean
/// removed, TRUTH.toml `pitch_dev_pinion_m`), and the largest deviation reported on the
/// right tooth in the data's own numbering (tooth 0 = the first to enter mesh after the
/// start of run-01; the truth's tooth q enters at cycle q of the generator's clock, the
/// record starts at `start_phase_cycles`), its size within 10 %.
///
/// Before the fix (docs/diagnose.md, "Oracle sets"), every once-per-revolution model
/// compared the tooth channels with the wrong model tooth (the baseline's entry cycle, not
/// shifted by the record's revolution offset), which raised χ² by 2.5·10⁶.
#[test]
fn p04_spacing_error_on_one_revolution() {
    let t = &truth()["p04-spacing-one-rev"];
    let s = diagnose_set("p04-spacing-one-rev");
    assert_eq!(named_set(&s), ["spacing_error"]);
    exits_zero(&s);
    let dev: Vec<f64> = t["pitch_dev_pinion_m"].as_array().unwrap().iter().map(|v| v.as_float().unwrap()).collect();
    let z = dev.len();
    let mean = dev.iter().sum::<f64>() / z as f64;
    let dev: Vec<f64> = dev.iter().map(|d| d - mean).collect();
    let rms = (dev.iter().map(|d| d * d).sum::<f64>() / z as f64).sqrt();
    within("spacing RMS", param(&s, "spacing_error", "rms_m"), rms, 0.15);
    let (q, &largest) = dev.iter().enumerate().max_by(|a, b| a.1.abs().total_cmp(&b.1.abs())).unwrap();
    let start = t["run_01"]["start_phase_cycles"].as_float().unwrap();
    let n = (q as i64 - start.ceil() as i64).rem_euclid(z as i64);
    let line = s.evidence.iter().find(|e| e.starts_with("spacing_error in the data's tooth numbering")).expect("spacing text");
    assert!(line.contains(&format!(" on tooth {n} ")), "the largest deviation should be on data tooth {n}: {line}");
    let um: f64 = line.split("largest deviation ").nth(1).and_then(|r| r.split(' ').next()).unwrap().parse().unwrap();
    within("largest deviation", um * 1e-6, largest, 0.10);
}

#[test]
fn p05_baseline_names_nothing_and_exits_zero() {
    let s = diagnose_set("p05-baseline");
    assert!(s.named_effects.is_empty(), "{:?}", s.named_effects);
    assert_ne!(s.adequacy.verdict, Verdict::Unexplained, "{}", s.adequacy.sentence);
    exits_zero(&s);
}

#[test]
fn p06_profile_slope_is_unexplained_with_nothing_named() {
    let s = diagnose_set("p06-profile-slope");
    assert!(s.named_effects.is_empty(), "{:?}", s.named_effects);
    assert_eq!(s.adequacy.verdict, Verdict::Unexplained, "{}", s.adequacy.sentence);
    assert!(s.unexplained.remains, "exit 4 expected");
}

#[test]
fn p07_soft_bearings() {
    let t = &truth()["p07-soft-bearings"];
    let s = diagnose_set("p07-soft-bearings");
    assert_eq!(named_set(&s), ["bearing_stiffness"]);
    // the config's bearings are the generating model's nominal (20e6 lb/in): the scale is the factor
    let k = t["kb_factor"].as_float().unwrap();
    within("LOA bearing stiffness scale", param(&s, "bearing_stiffness", "loa_scale"), k, 0.15);
    exits_zero(&s);
}
