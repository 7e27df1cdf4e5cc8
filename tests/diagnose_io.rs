//! Effect parsing, export through the measurement format (write + read back, random
//! phase origin, noise), config resolution, and bad measurement files rejected through
//! `diagnose` with file/line/column and nothing written.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::{BearingStiffness, ContactLoss, Eccentricity, MeshDamping, SlidingFriction, SpacingError, TipRelief};
use gearopt::diagnose::{diagnose, export_measurement, load_dataset, parse_effect, DiagnoseError, Effect, GearSide};
use gearopt::dynamics::friction::FrictionKind;
use gearopt::measure::Channel;
use std::path::{Path, PathBuf};

#[test]
fn parse_effect_accepts_the_documented_forms() {
    assert_eq!(
        parse_effect("sliding_friction:mu=0.05,model=coulomb", 28).unwrap(),
        Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, 0.05))
    );
    match parse_effect("tip_relief:amount=15um,length=4mm", 28).unwrap() {
        Effect::TipRelief(TipRelief { amount_m, length_m, side, shape }) => {
            assert_eq!(shape, gearopt::diagnose::Shape::Linear);
            assert!((amount_m - 15e-6).abs() < 1e-12 && (length_m - 4e-3).abs() < 1e-12 && side == GearSide::Both);
        }
        e => panic!("{e:?}"),
    }
    assert_eq!(
        parse_effect("bearing_stiffness:loa=0.5,oloa=0.5", 28).unwrap(),
        Effect::BearingStiffness(BearingStiffness { loa_scale: 0.5, oloa_scale: 0.5 })
    );
    assert_eq!(parse_effect("mesh_damping:ratio=0.12", 28).unwrap(), Effect::MeshDamping(MeshDamping { ratio: 0.12 }));
    assert_eq!(parse_effect("contact_loss", 28).unwrap(), Effect::ContactLoss(ContactLoss {}));
    match parse_effect("spacing_error:rms=5um,seed=3", 28).unwrap() {
        Effect::SpacingError(SpacingError { deviations_m }) => {
            assert_eq!(deviations_m.len(), 28);
            let rms = (deviations_m.iter().map(|d| d * d).sum::<f64>() / 28.0).sqrt();
            assert!((rms - 5e-6).abs() < 1e-12);
        }
        e => panic!("{e:?}"),
    }
    match parse_effect("eccentricity:gear=pinion,amount=20um,phase=0.3rad", 28).unwrap() {
        Effect::Eccentricity(Eccentricity { gear, amount_m, phase_rad }) => {
            assert!(gear == GearSide::Pinion && (amount_m - 20e-6).abs() < 1e-12 && (phase_rad - 0.3).abs() < 1e-12);
        }
        e => panic!("{e:?}"),
    }
    for bad in [
        "friction:mu=0.05",
        "sliding_friction",
        "sliding_friction:mu=x",
        "sliding_friction:mu=-1",
        "tip_relief:amount=15um",
        "mesh_damping:ratio=0.1,ratio=0.2",
        "mesh_damping:zeta=0.1",
        "bearing_stiffness:loa=0",
        "eccentricity:gear=both,amount=1um",
        "spacing_error:values=1um;2um",
    ] {
        let e = parse_effect(bad, 28).expect_err(bad);
        assert!(matches!(e, DiagnoseError::Effect { .. }), "{bad}: {e}");
        println!("{bad}: {e}");
    }
}

fn config() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml")
}

#[test]
fn export_writes_the_measurement_format_with_noise_and_random_phase() {
    let model = nasa();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("set");
    let mut o = export_opts(5);
    o.channels = vec![Channel::Dte, Channel::BearingLoa, Channel::BearingOloa, Channel::NormalLoadTooth, Channel::FrictionForceTooth];
    o.cycles = 32;
    let e = [parse_effect("sliding_friction:mu=0.05", 28).unwrap()];
    let ds = export_measurement(&model, &ops(), &e, &o, &dir, false).unwrap();
    assert!(export_measurement(&model, &ops(), &e, &o, &dir, false).is_err(), "existing folder needs force");
    let (back, _) = load_dataset(&dir, Some(&config())).unwrap();
    assert_eq!(back.runs.len(), 3);
    assert_eq!(back.gear_pair, "nasa-28t");
    for (a, b) in ds.runs.iter().zip(&back.runs) {
        assert_eq!(a.record.time_s, b.record.time_s);
        assert_eq!(a.record.channels, b.record.channels);
        assert!(b.record.duration_s() >= 32.0 * model.pair().mesh_period_s(rpm(a.pinion_speed_rpm)) * 0.999);
    }
    // resolution by name (./configs/<name>.toml; the tests run in the package root) works without a config
    let (_, m2) = load_dataset(&dir, None).unwrap();
    assert_eq!(m2.config.name, "nasa-28t");
    // different seeds give different phase origins and noise; same seed is reproducible
    let a = gearopt::diagnose::export::export_dataset(&model, &ops(), &e, &o).unwrap();
    let b = gearopt::diagnose::export::export_dataset(&model, &ops(), &e, &o).unwrap();
    assert_eq!(a.runs[0].record, b.runs[0].record);
    let mut o2 = o.clone();
    o2.seed = 6;
    let c = gearopt::diagnose::export::export_dataset(&model, &ops(), &e, &o2).unwrap();
    assert_ne!(a.runs[0].record.channels[&Channel::Dte], c.runs[0].record.channels[&Channel::Dte]);
    // the tooth channel carries load in the record (the tooth passes through mesh)
    let tooth = &a.runs[0].record.channels[&Channel::NormalLoadTooth];
    assert!(tooth.iter().flatten().any(|v| *v > 100.0));
    // diagnosing it finds the friction, also from the one-tooth channels
    let s = diagnose(&dir, Some(&config()), None, false).unwrap();
    assert_eq!(s.named_effects, vec!["sliding_friction".to_string()]);
}

fn write_valid(dir: &Path) {
    let model = nasa();
    let mut o = export_opts(9);
    o.cycles = 10;
    o.channels = vec![Channel::Dte];
    export_measurement(&model, &ops()[..1], &[], &o, dir, false).unwrap();
}

fn mutate(dir: &Path, file: &str, f: impl Fn(String) -> String) {
    let p = dir.join(file);
    let t = std::fs::read_to_string(&p).unwrap();
    std::fs::write(&p, f(t)).unwrap();
}

fn replace_line(t: &str, n: usize, new: &str) -> String {
    t.lines().enumerate().map(|(i, l)| if i + 1 == n { new.to_string() } else { l.to_string() }).collect::<Vec<_>>().join("\n") + "\n"
}

#[test]
fn bad_measurement_files_are_rejected_through_diagnose_and_nothing_is_written() {
    type Case = (&'static str, &'static str, fn(String) -> String, &'static [&'static str]);
    let cases: Vec<Case> = vec![
        (
            "missing format",
            "dataset.toml",
            |t| t.lines().filter(|l| !l.starts_with("format")).collect::<Vec<_>>().join("\n"),
            &["dataset.toml", "format"],
        ),
        ("wrong format", "dataset.toml", |t| t.replace("gear-measurement/1", "gear-measurement/2"), &["dataset.toml:", "format"]),
        ("file outside folder", "dataset.toml", |t| t.replace("run-01.csv", "../run-01.csv"), &["dataset.toml:"]),
        ("missing file", "dataset.toml", |t| t.replace("run-01.csv", "run-09.csv"), &["run-09.csv"]),
        ("no run", "dataset.toml", |t| t.split("[[run]]").next().unwrap().to_string(), &["dataset.toml", "run"]),
        (
            "zero torque",
            "dataset.toml",
            |t| {
                t.lines()
                    .map(|l| if l.starts_with("pinion_torque_Nm") { "pinion_torque_Nm = 0.0".to_string() } else { l.to_string() })
                    .collect::<Vec<_>>()
                    .join("\n")
            },
            &["dataset.toml:", "pinion_torque_Nm"],
        ),
        (
            "wrong type",
            "dataset.toml",
            |t| {
                t.lines()
                    .map(|l| if l.starts_with("pinion_speed_rpm") { "pinion_speed_rpm = \"fast\"".to_string() } else { l.to_string() })
                    .collect::<Vec<_>>()
                    .join("\n")
            },
            &["dataset.toml:", "pinion_speed_rpm"],
        ),
        ("non-numeric cell", "run-01.csv", |t| replace_line(&t, 5, "0.5,abc"), &["run-01.csv:5"]),
        (
            "NaN",
            "run-01.csv",
            |t| {
                let l = t.lines().nth(6).unwrap().split(',').next().unwrap().to_string();
                replace_line(&t, 7, &format!("{l},NaN"))
            },
            &["run-01.csv:7"],
        ),
        ("no time column", "run-01.csv", |t| t.replacen("time_s", "tim", 1), &["run-01.csv", "time_s"]),
        (
            "no signal column",
            "run-01.csv",
            |t| t.lines().map(|l| l.split(',').next().unwrap().to_string()).collect::<Vec<_>>().join("\n"),
            &["run-01.csv"],
        ),
        (
            "non-increasing time",
            "run-01.csv",
            |t| {
                let l2 = t.lines().nth(2).unwrap().to_string();
                replace_line(&t, 4, &l2)
            },
            &["run-01.csv:4"],
        ),
        ("short record", "run-01.csv", |t| t.lines().take(200).collect::<Vec<_>>().join("\n"), &["run-01.csv", "8"]),
    ];
    for (name, file, f, parts) in cases {
        let tmp = tempfile::tempdir().unwrap();
        let dir = tmp.path().join("set");
        write_valid(&dir);
        mutate(&dir, file, f);
        let out = tmp.path().join("report");
        let e = diagnose(&dir, Some(&config()), Some(&out), false).expect_err(name);
        let msg = e.to_string();
        println!("{name}: {msg}");
        assert!(matches!(e, DiagnoseError::Measure(_)), "{name}: {msg}");
        for p in parts {
            assert!(msg.contains(p), "{name}: `{msg}` lacks `{p}`");
        }
        assert!(!out.exists(), "{name}: report written");
        let leftovers: Vec<_> = std::fs::read_dir(tmp.path()).unwrap().flatten().map(|e| e.file_name()).filter(|n| n != "set").collect();
        assert!(leftovers.is_empty(), "{name}: left {leftovers:?}");
    }
}

#[test]
fn unknown_candidate_names_the_field_and_the_allowed_list() {
    use gearopt::diagnose::candidates;
    let ok = candidates::parse_list("diagnose.candidates", &["sliding_friction", "eccentricity"]).unwrap();
    assert_eq!(ok.iter().map(|c| c.name()).collect::<Vec<_>>(), vec!["sliding_friction", "eccentricity"]);
    let e = candidates::parse_list("diagnose.candidates", &["sliding_friction", "friction"]).expect_err("unknown name");
    let msg = e.to_string();
    println!("{msg}");
    assert!(matches!(e, DiagnoseError::Invalid { .. }), "{msg}");
    assert!(msg.contains("diagnose.candidates") && msg.contains("`friction`"), "{msg}");
    for n in candidates::names() {
        assert!(msg.contains(n), "{msg} lacks {n}");
    }
    // the options serialise the candidates by name
    let v = serde_json::to_value(gearopt::diagnose::DiagnoseOptions::default()).unwrap();
    assert_eq!(v["candidates"][0], "sliding_friction");
}

#[test]
fn gear_pair_resolves_next_to_the_dataset_and_the_error_lists_the_paths_tried() {
    use gearopt::diagnose::resolve_config;
    let tmp = tempfile::tempdir().unwrap();
    let e = resolve_config(tmp.path(), "no-such-pair", None).expect_err("unknown pair");
    let msg = e.to_string();
    println!("{msg}");
    assert!(
        msg.contains("configs/no-such-pair.toml") && msg.contains(&tmp.path().join("no-such-pair.toml").display().to_string()),
        "{msg}"
    );
    // next to the dataset
    std::fs::copy(config(), tmp.path().join("my-pair.toml")).unwrap();
    assert_eq!(resolve_config(tmp.path(), "my-pair", None).unwrap(), tmp.path().join("my-pair.toml"));
    // a relative path from the dataset folder
    assert_eq!(resolve_config(tmp.path(), "./my-pair.toml", None).unwrap(), tmp.path().join("./my-pair.toml"));
}
