//! The as-built relief against the order (issue 25 item 3, `diagnose --relief FILE`): the
//! ordered relief is the nominal model and the report compares the measured relief with
//! it (amount and length with 95 % intervals, in or out of the drawing tolerance).
//!
//! Data exported by gearopt (2 % noise, three operating points) with a relief of 12 µm
//! over 3.5 mm on both gears:
//! * ordered 12 µm / 3.5 mm ± 2 µm / ± 0.5 mm: every quantity "in tolerance", the
//!   interval of each contains the true value;
//! * ordered 20 µm / 3.5 mm ± 2 µm / ± 0.5 mm (the shop ground 8 µm too little): the
//!   amounts "out of tolerance", measured within 10 % of 12 µm;
//! * a relief file without tolerances: "no tolerance given".
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::TipReliefPerGear;
use gearopt::diagnose::{diagnose_dataset, DiagnoseOptions, Diagnosis, Effect, ModelVariant, Shape};
use std::path::PathBuf;

const AMOUNT: f64 = 12e-6;
const LENGTH: f64 = 3.5e-3;

fn relief_file(dir: &tempfile::TempDir, amount_um: f64, tolerances: bool) -> PathBuf {
    let tol = if tolerances { "amount_tolerance = \"2 um\"\nlength_tolerance = \"0.5 mm\"\n" } else { "" };
    let tooth = |who: &str| format!("[{who}]\namount = \"{amount_um} um\"\nlength = \"3.5 mm\"\nshape = \"linear\"\n{tol}");
    let p = dir.path().join(format!("order-{amount_um}-{tolerances}.toml"));
    std::fs::write(&p, format!("name = \"order\"\n{}{}", tooth("pinion"), tooth("gear"))).unwrap();
    p
}

fn diagnose_against(order: PathBuf, seed: u64) -> Diagnosis {
    let model = nasa();
    let hidden = Effect::TipReliefPerGear(TipReliefPerGear {
        pinion_amount_m: AMOUNT,
        pinion_length_m: LENGTH,
        gear_amount_m: AMOUNT,
        gear_length_m: LENGTH,
        shape: Shape::Linear,
    });
    let ds = gearopt::diagnose::export::export_variant(&model, &ops(), &ModelVariant::nominal().with(hidden), &export_opts(seed)).unwrap();
    let opts = DiagnoseOptions { relief_order: Some(order), ..diag_opts() };
    let d = diagnose_dataset(&ds, &model, &opts).expect("diagnose");
    print_summary("relief order", &d);
    for c in &d.summary.relief_order.as_ref().expect("relief_order").checks {
        println!("  {}", c.text);
    }
    d
}

#[test]
fn relief_as_ordered_is_in_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let d = diagnose_against(relief_file(&dir, 12.0, true), 2501);
    let o = d.summary.relief_order.as_ref().unwrap();
    assert_eq!(o.checks.len(), 4, "{:?}", o.checks);
    for c in &o.checks {
        assert_eq!(c.verdict, "in tolerance", "{}", c.text);
        let truth = if c.quantity == "amount" { AMOUNT } else { LENGTH };
        assert!(c.interval_m.0 <= c.measured_m && c.measured_m <= c.interval_m.1, "{}", c.text);
        assert!(rel(c.measured_m, truth) < 0.10, "{}", c.text);
    }
    assert!(o.all_in_tolerance);
    // nothing differs from the order: no relief is named on top of it
    assert!(!d.summary.named_effects.iter().any(|n| n.starts_with("tip_relief")), "{:?}", d.summary.named_effects);
}

#[test]
fn relief_below_the_order_is_out_of_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let d = diagnose_against(relief_file(&dir, 20.0, true), 2502);
    let o = d.summary.relief_order.as_ref().unwrap();
    for c in o.checks.iter().filter(|c| c.quantity == "amount") {
        assert_eq!(c.verdict, "out of tolerance", "{}", c.text);
        assert!(rel(c.measured_m, AMOUNT) < 0.10, "{}", c.text);
        assert!(c.interval_m.1 < c.ordered_m - c.tolerance_m.unwrap(), "the whole interval lies below the band: {}", c.text);
    }
    assert!(!o.all_in_tolerance);
}

#[test]
fn relief_file_without_tolerance_says_none_was_given() {
    let dir = tempfile::tempdir().unwrap();
    let d = diagnose_against(relief_file(&dir, 12.0, false), 2503);
    let o = d.summary.relief_order.as_ref().unwrap();
    assert!(o.checks.iter().all(|c| c.verdict == "no tolerance given" && c.tolerance_m.is_none()), "{:?}", o.checks);
    assert!(o.checks.iter().all(|c| c.text.contains("no tolerance given")));
}
