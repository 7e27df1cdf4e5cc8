//! `gearopt modes`: the table, the JSON and the written folder (modes.csv, modes.json,
//! campbell.svg/.png) agree with the library's modal analysis and the mesh-order crossings.

use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn gearopt(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_gearopt")).args(args).current_dir(root()).output().unwrap();
    (out.status.success(), String::from_utf8_lossy(&out.stdout).into(), String::from_utf8_lossy(&out.stderr).into())
}

const TABLE: &str = "tests/data/stiffness/nasa-28t-single-pair.csv";

#[test]
fn modes_json_gives_frequencies_shapes_and_crossings_on_the_mesh_order_rays() {
    let (ok, out, err) = gearopt(&["modes", "--config", "configs/nasa-28t-rig.toml", "--stiffness-table", TABLE, "--json"]);
    assert!(ok, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let z = v["pinion_teeth"].as_f64().unwrap();
    let rpm = v["speed_rpm"].as_f64().unwrap();
    assert!((v["mesh_frequency_Hz"].as_f64().unwrap() - z * rpm / 60.0).abs() < 1e-9);
    // the rig's beam shafts: the modes of the model the dynamics integrates, u and each
    // gear's reduced planes (its deflection and 3 fixed-interface modes per plane)
    let dofs: Vec<&str> = v["analysis"]["dofs"].as_array().unwrap().iter().map(|d| d.as_str().unwrap()).collect();
    let planes = |x: &str| -> Vec<String> {
        std::iter::once(x.to_string()).chain((1..=3).map(|j| format!("eta_{}{j}", x.replace('_', "")))).collect()
    };
    let expected: Vec<String> = std::iter::once("u".to_string()).chain(["x_p", "x_g", "y_p", "y_g"].into_iter().flat_map(planes)).collect();
    assert_eq!(dofs, expected);
    let modes = v["analysis"]["modes"].as_array().unwrap();
    assert!(modes.len() > 5, "more than the lumped layout's 5 modes: {}", modes.len());
    assert!(modes.iter().any(|m| m["name"] == "LOA-1") && modes.iter().any(|m| m["name"] == "OLOA-gear"));
    for m in modes {
        assert_eq!(m["shape"].as_array().unwrap().len(), dofs.len());
        assert!(m["frequency_Hz"].as_f64().unwrap() > 0.0);
    }
    // every crossing lies on the ray of its order: f = k z_p n / 60
    let crossings = v["crossings"].as_array().unwrap();
    assert!(!crossings.is_empty());
    for c in crossings {
        let (k, n, f) = (c["harmonic"].as_f64().unwrap(), c["speed_rpm"].as_f64().unwrap(), c["frequency_hz"].as_f64().unwrap());
        assert!((k * z * n / 60.0 - f).abs() <= 1e-9 * f);
    }
}

#[test]
fn modes_out_writes_the_table_json_and_campbell_figure() {
    let dir = std::env::temp_dir().join(format!("gearopt-modes-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let (ok, out, err) = gearopt(&["modes", "--config", "configs/nasa-28t.toml", "--stiffness-table", TABLE, "--out", d]);
    assert!(ok, "{err}");
    assert!(out.contains("LOA-1") && out.contains("wrote"), "{out}");
    for f in ["modes.csv", "modes.json", "campbell.svg", "campbell.png"] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(dir.join("modes.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("mode,frequency_Hz,ratio_to_mesh_frequency_1,dominant_dof"), "{header}");
    assert_eq!(csv.lines().count(), 6, "header + 5 modes");
    let svg = std::fs::read_to_string(dir.join("campbell.svg")).unwrap();
    assert!(svg.contains("pinion speed [rpm]") && svg.contains("frequency [Hz]"));
    // an existing folder is refused without --force
    let (ok, _, err) = gearopt(&["modes", "--config", "configs/nasa-28t.toml", "--stiffness-table", TABLE, "--out", d]);
    assert!(!ok && err.contains("exist"), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}
