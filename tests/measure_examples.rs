//! The two example measurement sets (made by an independent reference
//! implementation, see tests/data/measurements/ORIGIN.md) read as specified.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use gearopt::measure::{read_dataset, Channel, Dataset};

/// NASA pair: 28-tooth pinion.
const PINION_TEETH: f64 = 28.0;
const LBIN_TO_NM: f64 = 0.112_984_829_027_616_7;

fn mesh_period(gear_pair: &str, rpm: f64) -> Result<f64, String> {
    match gear_pair {
        "nasa-28t" => Ok(60.0 / (PINION_TEETH * rpm)),
        other => Err(format!("no gear pair named {other}")),
    }
}

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/measurements")
}

fn answers() -> toml::Table {
    let text = std::fs::read_to_string(data_dir().join("ANSWERS.toml")).unwrap();
    toml::from_str(&text).unwrap()
}

fn read(name: &str) -> Dataset {
    read_dataset(&data_dir().join(name), &mesh_period).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn header_columns(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
    header.split(',').map(|s| s.trim().to_string()).collect()
}

fn check_set(name: &str) {
    let ds = read(name);
    let answers = answers();
    let ans = answers[name].as_table().unwrap();
    assert_eq!(ds.name, name);
    assert_eq!(ds.gear_pair, "nasa-28t");
    assert!(ds.description.is_some());
    assert_eq!(ds.runs.len(), 3, "{name}: run count");
    assert!(ds.warnings.is_empty(), "{name}: unexpected warnings {:?}", ds.warnings);

    for (i, run) in ds.runs.iter().enumerate() {
        let key = format!("run_{:02}", i + 1);
        let a = ans[&key].as_table().unwrap();
        assert_eq!(run.file, a["file"].as_str().unwrap());

        // Operating point.
        let rpm = a["rpm"].as_integer().unwrap() as f64;
        assert_eq!(run.pinion_speed_rpm, rpm, "{name} {key}: rpm");
        let torque = a["torque_lbin"].as_integer().unwrap() as f64 * LBIN_TO_NM;
        assert!(
            (run.pinion_torque_Nm - torque).abs() < 1e-9 * torque,
            "{name} {key}: torque {} N·m vs {} lbf·in = {torque} N·m",
            run.pinion_torque_Nm,
            a["torque_lbin"]
        );
        assert_eq!(run.oil_temperature_C, Some(60.0));
        assert_eq!(run.note, None);

        // Columns: exactly those of the CSV header.
        let header = header_columns(&data_dir().join(name).join(&run.file));
        assert_eq!(header[0], "time_s");
        let expected: BTreeSet<Channel> = header[1..].iter().map(|c| Channel::from_column(c).unwrap()).collect();
        let found: BTreeSet<Channel> = run.record.channels.keys().copied().collect();
        assert_eq!(found, expected, "{name} {key}: channels");
        assert!(found.contains(&Channel::Dte));

        // Sampling: 1e-5 s (fs_Hz = 100 kHz), every channel as long as time.
        let rec = &run.record;
        let fs = a["fs_Hz"].as_integer().unwrap() as f64;
        assert_eq!(fs, 1e5);
        assert!((rec.sample_step_s() - 1e-5).abs() < 1e-12, "{name} {key}: step {}", rec.sample_step_s());
        let data_rows = std::fs::read_to_string(data_dir().join(name).join(&run.file)).unwrap().lines().count() - 1;
        assert_eq!(rec.len(), data_rows);
        for (ch, v) in &rec.channels {
            assert_eq!(v.len(), rec.len(), "{ch}");
            assert!(v.iter().all(|x| x.is_some_and(f64::is_finite)), "{ch}: every cell sampled");
        }

        // Length: at least the stated number of mesh cycles (and so at least 8).
        let cycles = rec.duration_s() / mesh_period("nasa-28t", rpm).unwrap();
        let stated = a["mesh_cycles"].as_integer().unwrap() as f64;
        assert!(cycles >= stated && cycles < stated + 1.0, "{name} {key}: {cycles} cycles");

        // Peak-to-peak DTE is of the stated size (noise adds a little).
        let dte: Vec<f64> = rec.channels[&Channel::Dte].iter().flatten().copied().collect();
        let pp = dte.iter().cloned().fold(f64::MIN, f64::max) - dte.iter().cloned().fold(f64::MAX, f64::min);
        let pp_stated = a["pp_dte_um"].as_float().unwrap() * 1e-6;
        assert!(pp > 0.8 * pp_stated && pp < 1.5 * pp_stated, "{name} {key}: pp DTE {pp} vs {pp_stated}");
    }
}

#[test]
fn example_baseline_reads() {
    check_set("example-baseline");
    let ds = read("example-baseline");
    for run in &ds.runs {
        let cols: Vec<&str> = run.record.channels.keys().map(|c| c.column()).collect();
        assert_eq!(cols, ["dte_m", "f_bearing_loa_N", "f_bearing_oloa_N"]);
    }
}

#[test]
fn example_friction_reads() {
    check_set("example-friction");
    let ds = read("example-friction");
    for run in &ds.runs {
        let cols: Vec<&str> = run.record.channels.keys().map(|c| c.column()).collect();
        assert_eq!(cols, ["dte_m", "f_bearing_loa_N", "f_bearing_oloa_N", "normal_load_tooth_N", "friction_force_tooth_N"]);
    }
}

#[test]
fn unknown_gear_pair_is_an_error_naming_the_key() {
    let err =
        read_dataset(&data_dir().join("example-baseline"), &|gp: &str, _rpm: f64| Err(format!("no gear pair named {gp}"))).unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("dataset.toml:4:"), "{msg}");
    assert!(msg.contains("gear_pair"), "{msg}");
    assert!(msg.contains("nasa-28t"), "{msg}");
}

#[test]
fn channel_names_round_trip() {
    assert_eq!(Channel::all().len(), 10);
    for ch in Channel::all() {
        assert_eq!(Channel::from_column(ch.column()), Some(*ch));
        let unit = if ch.column().ends_with("_m") { "m" } else { "N" };
        assert_eq!(ch.unit(), unit);
    }
    assert_eq!(Channel::GearBearingOloa.column(), "f_bearing_gear_oloa_N");
    assert_eq!(Channel::from_column("time_s"), None);
    assert_eq!(Channel::from_column("DTE_M"), None);
}
