//! `simulate --export-measurement` and `diagnose` through the CLI.

use std::path::PathBuf;
use std::process::Command;

fn gearopt(args: &[&str]) -> (bool, String, String) {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let out = Command::new(env!("CARGO_BIN_EXE_gearopt")).args(args).current_dir(root).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

fn export(dir: &std::path::Path, extra: &[&str]) {
    let mut args = vec![
        "simulate",
        "--config",
        "configs/nasa-28t.toml",
        "--torque",
        "500lbin",
        "--speed",
        "3000rpm",
        "--seed",
        "11",
        "--export-measurement",
        dir.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    let (ok, _, err) = gearopt(&args);
    assert!(ok, "{err}");
}

#[test]
fn hidden_friction_is_named_and_noise_only_is_not() {
    let tmp = tempfile::tempdir().unwrap();
    let fric = tmp.path().join("fric");
    export(&fric, &["--friction", "none", "--effect", "sliding_friction:mu=0.06,model=coulomb"]);
    let (ok, out, err) = gearopt(&["diagnose", fric.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["named_effects"], serde_json::json!(["sliding_friction"]));
    let mu = v["parameters"]["sliding_friction"]["mu"].as_f64().unwrap();
    assert!((mu - 0.06).abs() < 0.15 * 0.06, "μ {mu}");
    assert!(v["gap_before"].as_f64().unwrap() > 5.0 * v["gap_after"].as_f64().unwrap());
    for k in ["per_channel", "gap_before", "gap_after", "parameters"] {
        assert!(!v[k].is_null(), "{k}");
    }
    let clean = tmp.path().join("clean");
    export(&clean, &["--friction", "none"]);
    let (ok, out, err) = gearopt(&["diagnose", clean.to_str().unwrap(), "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["named_effects"], serde_json::json!([]));
}

#[test]
fn bad_dataset_is_rejected_and_nothing_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    let ds = tmp.path().join("bad");
    export(&ds, &["--friction", "none"]);
    let toml = std::fs::read_to_string(ds.join("dataset.toml")).unwrap();
    std::fs::write(ds.join("dataset.toml"), toml.replace("pinion_speed_rpm = 3000.0", "pinion_speed_rpm = -3000.0")).unwrap();
    let out = tmp.path().join("report");
    let (ok, _, err) = gearopt(&["diagnose", ds.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(!ok);
    assert!(err.contains("dataset.toml") && err.contains("pinion_speed_rpm"), "{err}");
    assert!(!out.exists());
}

/// The example sets come from an independent implementation whose stiffness is the
/// shipped table (its README): with `--stiffness-table` the mesh-stiffness calibration is
/// ≈ 1 and the hidden friction is still found, so the calibration step absorbs the
/// stiffness-model difference and nothing else.
#[test]
fn example_friction_with_the_reference_stiffness_table_needs_no_stiffness_calibration() {
    let (ok, out, err) = gearopt(&[
        "diagnose",
        "tests/data/measurements/example-friction",
        "--stiffness-table",
        "tests/data/stiffness/nasa-28t-single-pair.csv",
        "--json",
    ]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["named_effects"], serde_json::json!(["sliding_friction"]));
    let kappa = v["calibration"]["mesh_stiffness_scale"].as_f64().unwrap();
    assert!((kappa - 1.0).abs() < 0.05, "κ {kappa}");
    let mu = v["parameters"]["sliding_friction"]["mu"].as_f64().unwrap();
    assert!((mu - 0.045).abs() < 0.15 * 0.045, "μ {mu}");
}

/// The console summary a person reads (issue 25 item 4) and the as-built relief against
/// the order (item 3) through the CLI: an export with a 12 µm / 3.5 mm relief on both
/// gears, diagnosed against an order of 20 µm ± 2 µm: the console (no `--json`) gives the
/// verdict "out of tolerance" for the amounts, in µm with the 95 % interval, and the
/// adequacy in one sentence; no JSON on stdout.
#[test]
fn console_names_the_relief_against_the_order() {
    let tmp = tempfile::tempdir().unwrap();
    let relief = |name: &str, um: f64| {
        let p = tmp.path().join(name);
        let tooth = |g: &str| {
            format!("[{g}]\namount = \"{um} um\"\nlength = \"3.5 mm\"\namount_tolerance = \"2 um\"\nlength_tolerance = \"0.5 mm\"\n")
        };
        std::fs::write(&p, format!("name = \"{name}\"\n{}{}", tooth("pinion"), tooth("gear"))).unwrap();
        p
    };
    let (built, order) = (relief("built.toml", 12.0), relief("order.toml", 20.0));
    let data = tmp.path().join("data");
    export(&data, &["--friction", "none", "--relief", built.to_str().unwrap()]);
    let (ok, out, err) =
        gearopt(&["diagnose", data.to_str().unwrap(), "--config", "configs/nasa-28t.toml", "--relief", order.to_str().unwrap()]);
    assert!(ok, "{err}\n{out}");
    println!("{out}");
    assert!(!out.trim_start().starts_with('{'), "the console summary is text, not JSON: {out}");
    let amounts: Vec<&str> = out.lines().filter(|l| l.contains("relief amount: measured")).collect();
    assert_eq!(amounts.len(), 2, "{out}");
    for l in amounts {
        assert!(l.contains("µm (95 % interval") && l.contains("out of tolerance"), "{l}");
    }
    assert!(out.lines().any(|l| l.starts_with("Explained") || l.starts_with("Unexplained")), "the adequacy sentence: {out}");
}
