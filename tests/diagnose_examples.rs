//! The two example sets of ../shared/data/measurements (copied to tests/data/measurements,
//! see ORIGIN.md; made by an independent implementation of the seed model) are diagnosed
//! as their ANSWERS.toml says: `example-baseline` → no effect, `example-friction` →
//! sliding friction (Coulomb, μ_avg = 0.045). The model-form difference between the two
//! implementations (here ≈ 20 % in mesh stiffness) is taken up by the calibration and is
//! not named as an effect. Also checks the report folder and the JSON keys.

use gearopt::diagnose::{diagnose, DiagnosisSummary};
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/measurements").join(name)
}

fn answers() -> toml::Table {
    toml::from_str(&std::fs::read_to_string(data("ANSWERS.toml")).unwrap()).unwrap()
}

fn show(s: &DiagnosisSummary) {
    println!(
        "{}: named {:?} params {:?} κ {:.4} gap {:.4} → cal {:.4} → {:.4} ({:.1} s)",
        s.dataset,
        s.named_effects,
        s.parameters,
        s.calibration.mesh_stiffness_scale,
        s.gap_before,
        s.gap_calibrated,
        s.gap_after,
        s.elapsed_s
    );
    for e in &s.evidence {
        println!("  {e}");
    }
}

#[test]
fn example_baseline_names_no_effect() {
    let a = answers();
    assert_eq!(a["example-baseline"]["effect"].as_str(), Some("none"));
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("report");
    let s = diagnose(&data("example-baseline"), None, Some(&out), false).expect("diagnose");
    show(&s);
    assert!(s.named_effects.is_empty(), "named {:?}", s.named_effects);
    // the calibration explains the model-form difference
    assert!(s.gap_calibrated < 0.3 * s.gap_before);
    // report folder and JSON keys
    for f in
        ["report.md", "index.html", "summary.json", "overlay-run-01.svg", "overlay-run-01.png", "residual-spectrum-run-01.svg", "gaps.png"]
    {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in ["named_effects", "parameters", "gap_before", "gap_after", "per_channel"] {
        assert!(v.get(k).is_some(), "summary.json lacks {k}");
    }
    assert_eq!(v["named_effects"].as_array().map(|a| a.len()), Some(0));
    // an existing folder is not replaced without force
    assert!(diagnose(&data("example-baseline"), None, Some(&out), false).is_err());
}

#[test]
fn example_friction_names_sliding_friction() {
    let a = answers();
    let mu = a["example-friction"]["mu_avg"].as_float().unwrap();
    assert_eq!(a["example-friction"]["friction_model"].as_str(), Some("coulomb"));
    let s = diagnose(&data("example-friction"), None, None, false).expect("diagnose");
    show(&s);
    assert_eq!(s.named_effects, vec!["sliding_friction".to_string()]);
    let fit = s.parameters["sliding_friction"]["mu"].as_f64().unwrap();
    assert!((fit - mu).abs() <= 0.15 * mu, "μ {fit} vs {mu}");
    assert_eq!(s.parameters["sliding_friction"]["model"].as_str(), Some("coulomb"));
    assert!(s.gap_after * 3.0 < s.gap_before);
}
