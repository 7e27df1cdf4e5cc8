//! The friction-sensitivity study (`gearopt friction-sensitivity`): one row per μ in list
//! order, deterministic, each row the same optimum as `gearopt optimize` with that μ,
//! the OLOA physics at μ = 0, the report folder, and μ-list / friction errors.

use gearopt::dynamics::friction::FrictionKind;
use gearopt::optimize::{run_job, run_sensitivity, validate_mu_list, OptimizeJob, SensitivityJob, MAX_MU_VALUES};
use std::path::PathBuf;

/// A cheap objective: two torques, a 4 × 4 grid and a short local stage.
const CHEAP: &str = r#"
name = "cheap"
[terms.loa_pp]
weight = 1.0
[terms.oloa_pp]
weight = 1.0
[load]
torques = ["300 lbin", "600 lbin"]
speeds = ["4875 rpm"]
[friction]
model = "coulomb"
mu = 0.04
[design]
amount = ["0 um", "40 um"]
length = ["0.5 mm", "7 mm"]
[optimizer]
grid = 4
starts = 1
local_iterations = 12
restarts = 1
[dynamics]
steps_per_cycle = 128
"#;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("gearopt-fricsens-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn job(dir: &std::path::Path, mu: Vec<f64>) -> SensitivityJob {
    let objective = dir.join("cheap.toml");
    std::fs::write(&objective, CHEAP).expect("objective");
    SensitivityJob {
        config: "configs/nasa-28t.toml".into(),
        stiffness_table: Some("tests/data/stiffness/nasa-28t-single-pair.csv".into()),
        objective,
        mu,
        friction: None,
        out: None,
        force: false,
    }
}

#[test]
fn rows_follow_the_list_are_deterministic_and_equal_plain_optimize() {
    let dir = scratch("rows");
    let mu = vec![0.06, 0.0, 0.04];
    let j = SensitivityJob { out: Some(dir.join("report")), ..job(&dir, mu.clone()) };
    let a = run_sensitivity(&j, &()).expect("study");
    let b = run_sensitivity(&SensitivityJob { out: None, ..j.clone() }, &()).expect("study");
    assert_eq!(a, b, "two runs give the same study");
    assert_eq!(a.rows.iter().map(|r| r.mu).collect::<Vec<_>>(), mu, "one row per μ, in list order");
    // the μ = 0.04 row is `gearopt optimize` on the file (whose [friction] has μ = 0.04)
    let plain = run_job(
        &OptimizeJob {
            config: j.config.clone(),
            stiffness_table: j.stiffness_table.clone(),
            objective: j.objective.clone(),
            out: None,
            force: false,
        },
        &(),
    )
    .expect("optimize");
    let row = &a.rows[2];
    let p = plain.optimum.pinion.as_ref().expect("a relief");
    assert_eq!((row.relief_amount_m, row.relief_length_m), (p.amount_m, p.length_m));
    assert_eq!(row.objective, plain.objective);
    assert_eq!(row.evaluations, plain.evaluations);
    assert_eq!(row.feasible, plain.feasible);
    // physics: without friction nothing drives the OLOA direction; with it the involute's
    // OLOA force grows with μ (ΣF = μ ΣN sgn)
    let (r0, r4, r6) = (&a.rows[1], &a.rows[2], &a.rows[0]);
    assert!(r0.involute_bearing_oloa_pp_mean_n.abs() < 1e-9 * r0.involute_bearing_loa_pp_mean_n, "{r0:?}");
    assert!(r0.bearing_oloa_pp_mean_n.abs() < 1e-9 * r0.bearing_loa_pp_mean_n, "{r0:?}");
    assert!(r6.involute_bearing_oloa_pp_mean_n > r4.involute_bearing_oloa_pp_mean_n && r4.involute_bearing_oloa_pp_mean_n > 0.0);
    for r in &a.rows {
        assert!(r.status == "ok" || r.status == "not-converged" || r.status.starts_with("infeasible") || r.status.starts_with("failed"));
        assert_eq!(r.status == "ok", r.feasible && r.converged, "{r:?}");
    }
    // the folder: table, data, figure and page, with one CSV line per μ
    let out = dir.join("report");
    for f in ["sensitivity.csv", "sensitivity.json", "optimum_vs_mu.svg", "optimum_vs_mu.png", "index.md", "index.html"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("sensitivity.csv")).expect("csv");
    assert_eq!(csv.lines().count(), 1 + mu.len());
    assert!(csv.starts_with("mu,relief_amount_m,relief_length_m,"), "{csv}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sensitivity.json")).expect("json")).expect("valid");
    assert_eq!(json["rows"].as_array().map(|r| r.len()), Some(mu.len()));
    assert!(json["rows"][0]["bearing_loa_pp_mean_N"].is_number());
    // an existing folder without force is refused before any work
    let again = run_sensitivity(&j, &()).expect_err("exists");
    assert!(again.to_string().contains("already exists"), "{again}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_mu_lists_are_refused_naming_the_flag_and_range() {
    let many: Vec<f64> = (0..=MAX_MU_VALUES).map(|i| i as f64 * 1e-3).collect();
    for (mu, needle) in [
        (vec![], "1…50"),
        (many, "1…50"),
        (vec![0.0, f64::NAN], "0…0.5"),
        (vec![-0.01], "0…0.5"),
        (vec![0.6], "0…0.5"),
        (vec![f64::INFINITY], "0…0.5"),
        (vec![0.02, 0.04, 0.02], "repeats value 1"),
    ] {
        let e = validate_mu_list(&mu).expect_err("refused").to_string();
        assert!(e.starts_with("--mu:") && e.contains(needle), "{mu:?}: {e}");
    }
    assert!(validate_mu_list(&[0.0, 0.5]).is_ok());
    // the study runs no optimization for a bad list
    let dir = scratch("errors");
    let e = run_sensitivity(&job(&dir, vec![0.04, 0.04]), &()).expect_err("refused").to_string();
    assert!(e.contains("--mu"), "{e}");
    // a law without μ_avg cannot be varied
    let j = SensitivityJob { friction: Some(FrictionKind::BenedictKelley), ..job(&dir, vec![0.04]) };
    let e = run_sensitivity(&j, &()).expect_err("refused").to_string();
    assert!(e.contains("--friction") && e.contains("coulomb, smooth"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}
