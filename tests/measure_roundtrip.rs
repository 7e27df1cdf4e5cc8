//! write_dataset → read_dataset reproduces the data; the writer is atomic and
//! refuses to overwrite without `force`.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use gearopt::measure::{read_dataset, write_dataset, Channel, Dataset, MeasureError, Record, Run};

fn mesh_period(gear_pair: &str, rpm: f64) -> Result<f64, String> {
    match gear_pair {
        "nasa-28t" => Ok(60.0 / (28.0 * rpm)),
        other => Err(format!("no gear pair named {other}")),
    }
}

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/measurements")
}

/// A synthetic dataset with awkward values: tiny, huge, negative, subnormal-ish,
/// not-sampled cells, an odd time origin, every channel.
fn synthetic() -> Dataset {
    let n = 3000;
    let step = 1.0 / 97_000.0;
    let t0 = 12.345_678_901_234_567;
    let time_s: Vec<f64> = (0..n).map(|i| t0 + i as f64 * step).collect();
    let mut channels = BTreeMap::new();
    for (k, ch) in Channel::all().iter().enumerate() {
        let v: Vec<Option<f64>> = (0..n)
            .map(|i| {
                if (i + k) % 7 == 0 {
                    None
                } else {
                    let x = ((i * (k + 3)) as f64 * 0.013).sin() * 10f64.powi(k as i32 * 7 - 30);
                    Some(if i % 11 == 0 { -x } else { x + 1.0 / 3.0 * (k as f64) })
                }
            })
            .collect();
        channels.insert(*ch, v);
    }
    // Extreme but finite values.
    let dte = channels.get_mut(&Channel::Dte).unwrap();
    dte[1] = Some(f64::MAX);
    dte[2] = Some(-f64::MIN_POSITIVE);
    dte[3] = Some(5e-324);
    dte[4] = Some(0.0);
    dte[5] = Some(-0.0);
    let first = Run {
        file: "run-a.csv".into(),
        pinion_torque_Nm: 28.246_207_256_904_17,
        pinion_speed_rpm: 1500.0,
        oil_temperature_C: Some(-12.5),
        note: Some("quotes \" and\nnewline, unicode µ".into()),
        record: Record { time_s, channels },
    };
    let mut second = first.clone();
    second.file = "sub/run-b.csv".into();
    second.pinion_torque_Nm = 1e-3;
    second.pinion_speed_rpm = 4_321.123_456_789;
    second.oil_temperature_C = None;
    second.note = None;
    second.record.channels.retain(|c, _| matches!(c, Channel::Ste | Channel::FrictionForceTooth));
    Dataset {
        name: "synthetic \"set\"".into(),
        description: Some("round-trip test".into()),
        gear_pair: "nasa-28t".into(),
        runs: vec![first, second],
        warnings: vec![],
    }
}

fn assert_same(a: &Dataset, b: &Dataset) {
    assert_eq!(a.name, b.name);
    assert_eq!(a.description, b.description);
    assert_eq!(a.gear_pair, b.gear_pair);
    assert_eq!(a.runs.len(), b.runs.len());
    for (x, y) in a.runs.iter().zip(&b.runs) {
        assert_eq!(x.file, y.file);
        assert_eq!(x.pinion_torque_Nm.to_bits(), y.pinion_torque_Nm.to_bits());
        assert_eq!(x.pinion_speed_rpm.to_bits(), y.pinion_speed_rpm.to_bits());
        assert_eq!(x.oil_temperature_C, y.oil_temperature_C);
        assert_eq!(x.note, y.note);
        assert_eq!(x.record.time_s.len(), y.record.time_s.len());
        for (s, t) in x.record.time_s.iter().zip(&y.record.time_s) {
            assert_eq!(s.to_bits(), t.to_bits(), "time {s} vs {t}");
        }
        assert_eq!(x.record.channels.keys().collect::<Vec<_>>(), y.record.channels.keys().collect::<Vec<_>>());
        for (ch, v) in &x.record.channels {
            let w = &y.record.channels[ch];
            for (p, q) in v.iter().zip(w) {
                assert_eq!(p.map(f64::to_bits), q.map(f64::to_bits), "{ch}: {p:?} vs {q:?}");
            }
        }
    }
}

#[test]
fn synthetic_round_trip_is_bit_exact() {
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("out");
    let ds = synthetic();
    write_dataset(&dir, &ds, false).unwrap();
    let back = read_dataset(&dir, &mesh_period).unwrap();
    assert_same(&ds, &back);
    // Only the channels present are written.
    let header = std::fs::read_to_string(dir.join("sub/run-b.csv")).unwrap();
    assert_eq!(header.lines().next().unwrap(), "time_s,ste_m,friction_force_tooth_N");
    // No temporary directory left beside it.
    let names: Vec<_> = std::fs::read_dir(parent.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["out"]);
}

#[test]
fn example_round_trip() {
    for set in ["example-baseline", "example-friction"] {
        let ds = read_dataset(&examples().join(set), &mesh_period).unwrap();
        let parent = tempfile::tempdir().unwrap();
        let dir = parent.path().join(set);
        write_dataset(&dir, &ds, false).unwrap();
        let back = read_dataset(&dir, &mesh_period).unwrap();
        assert_same(&ds, &back);
        assert!(back.warnings.is_empty());
        // And the written files are themselves valid for a second round trip.
        let dir2 = parent.path().join("again");
        write_dataset(&dir2, &back, false).unwrap();
        assert_eq!(std::fs::read_to_string(dir.join("run-02.csv")).unwrap(), std::fs::read_to_string(dir2.join("run-02.csv")).unwrap());
        assert_eq!(std::fs::read_to_string(dir.join("dataset.toml")).unwrap(), std::fs::read_to_string(dir2.join("dataset.toml")).unwrap());
    }
}

#[test]
fn refuses_to_overwrite_without_force() {
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("out");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("keep.txt"), "precious").unwrap();
    let ds = synthetic();
    let err = write_dataset(&dir, &ds, false).unwrap_err();
    assert!(matches!(err, MeasureError::AlreadyExists { .. }), "{err:?}");
    let msg = err.to_string();
    assert!(msg.contains(&dir.display().to_string()) && msg.contains("already exists") && msg.contains("force"), "{msg}");
    // Untouched.
    assert_eq!(std::fs::read_to_string(dir.join("keep.txt")).unwrap(), "precious");
    assert!(!dir.join("dataset.toml").exists());
    assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 1);
}

#[test]
fn force_replaces_the_directory() {
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("out");
    std::fs::create_dir(&dir).unwrap();
    std::fs::write(dir.join("stale.csv"), "old").unwrap();
    let ds = synthetic();
    // A folder that is not a measurement set is not replaced, even with force.
    let err = write_dataset(&dir, &ds, true).unwrap_err().to_string();
    assert!(err.contains("not a measurement set"), "{err}");
    assert_eq!(std::fs::read_to_string(dir.join("stale.csv")).unwrap(), "old");
    // An earlier measurement set is.
    std::fs::write(dir.join("dataset.toml"), "stale").unwrap();
    write_dataset(&dir, &ds, true).unwrap();
    assert!(!dir.join("stale.csv").exists(), "old content must be gone");
    assert_same(&ds, &read_dataset(&dir, &mesh_period).unwrap());
    // Replacing a previously written dataset works too, and leaves no sibling.
    let mut ds2 = ds.clone();
    ds2.name = "second".into();
    write_dataset(&dir, &ds2, true).unwrap();
    assert_eq!(read_dataset(&dir, &mesh_period).unwrap().name, "second");
    let names: Vec<_> = std::fs::read_dir(parent.path()).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(names, ["out"]);
    // A regular file is never replaced, even with force.
    let file = parent.path().join("plain");
    std::fs::write(&file, "x").unwrap();
    assert!(write_dataset(&file, &ds, true).is_err());
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "x");
}

#[test]
fn no_partial_directory_when_parent_is_missing() {
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("missing").join("out");
    let err = write_dataset(&dir, &synthetic(), false).unwrap_err();
    assert!(err.to_string().contains("missing"), "{err}");
    assert!(!dir.exists());
    assert!(!parent.path().join("missing").exists());
    assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 0);
}

#[cfg(unix)]
#[test]
fn no_partial_directory_when_writing_fails() {
    // A run file inside a "sub-directory" whose name is taken by another run's
    // file: create_dir_all fails half-way through writing.
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("out");
    let mut ds = synthetic();
    ds.runs[0].file = "x".into();
    ds.runs[1].file = "x/run-b.csv".into();
    let err = write_dataset(&dir, &ds, false).unwrap_err();
    assert!(matches!(err, MeasureError::Io { .. }), "{err:?}");
    assert!(!dir.exists());
    assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 0, "temporary directory left behind");
}

#[test]
fn invalid_datasets_are_not_written() {
    let parent = tempfile::tempdir().unwrap();
    let dir = parent.path().join("out");
    type Mutate = Box<dyn Fn(&mut Dataset)>;
    let cases: Vec<(Mutate, &str)> = vec![
        (Box::new(|d| d.runs.clear()), "no run"),
        (Box::new(|d| d.runs[0].pinion_torque_Nm = -3.0), "got -3"),
        (Box::new(|d| d.runs[1].pinion_speed_rpm = f64::NAN), "pinion_speed_rpm"),
        (Box::new(|d| d.runs[0].file = "../x.csv".into()), "`..`"),
        (Box::new(|d| d.runs[1].file = "run-a.csv".into()), "more than one run"),
        (Box::new(|d| d.runs[0].file = "dataset.toml".into()), "dataset.toml"),
        (Box::new(|d| d.runs[0].record.time_s.swap(3, 4)), "strictly increasing"),
        (Box::new(|d| d.runs[0].record.time_s[10] += 1e-9), "non-uniform"),
        (
            Box::new(|d| {
                d.runs[0].record.channels.get_mut(&Channel::Dte).unwrap().pop();
            }),
            "same length",
        ),
        (Box::new(|d| d.runs[0].record.channels.get_mut(&Channel::Dte).unwrap()[7] = Some(f64::INFINITY)), "not finite"),
        (Box::new(|d| d.runs[0].record.channels.clear()), "no signal column"),
        (Box::new(|d| d.gear_pair.clear()), "gear_pair"),
    ];
    for (mutate, what) in cases {
        let mut ds = synthetic();
        mutate(&mut ds);
        let err = write_dataset(&dir, &ds, false).unwrap_err();
        assert!(matches!(err, MeasureError::InvalidDataset { .. }), "{err:?}");
        assert!(err.to_string().contains(what), "expected {what:?} in {err}");
        assert_eq!(std::fs::read_dir(parent.path()).unwrap().count(), 0);
    }
}
