//! The binary on hostile input (issue 12): an output never touches an input, `--force`
//! replaces only an earlier report, nothing is computed or created before the inputs
//! and the output path are checked, values outside the pair's physical range are refused
//! naming the flag, one message per I/O failure, flags instead of internal names.
//! Every case here failed before the change.

use std::path::{Path, PathBuf};
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gearopt");

fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Runs gearopt in `dir`; returns (exit code, stderr).
fn run(dir: &Path, args: &[&str]) -> (i32, String) {
    let out = Command::new(BIN).args(args).current_dir(dir).output().expect("run gearopt");
    (out.status.code().expect("no signal"), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// A temp dir with copies of the NASA config and the balanced objective.
fn workspace() -> tempfile::TempDir {
    let d = tempfile::tempdir().unwrap();
    std::fs::copy(repo("configs/nasa-28t.toml"), d.path().join("cfg.toml")).unwrap();
    std::fs::copy(repo("objectives/balanced.toml"), d.path().join("obj.toml")).unwrap();
    d
}

fn listing(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| (e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap_or_default()))
        .collect();
    v.sort();
    v
}

#[test]
fn an_output_that_is_or_contains_an_input_is_refused_even_with_force() {
    let w = workspace();
    let before = listing(w.path());
    for out in ["obj.toml", "./sub/../cfg.toml", "."] {
        let (code, err) = run(w.path(), &["optimize", "--config", "cfg.toml", "--objective", "obj.toml", "--out", out, "--force"]);
        assert_eq!(code, 2, "{out}: {err}");
        assert!(err.contains("refusing to write") || err.contains("no file name"), "{out}: {err}");
        assert_eq!(listing(w.path()), before, "{out}: inputs untouched, nothing created");
    }
    let (code, err) = run(w.path(), &["simulate", "--config", "cfg.toml", "--out", w.path().to_str().unwrap(), "--force"]);
    assert!(code == 2 && err.contains("contains the input"), "{err}");
    assert_eq!(listing(w.path()), before);
}

#[test]
fn force_replaces_only_an_earlier_report_and_static_refuses_before_computing() {
    let w = workspace();
    let mine = w.path().join("mine");
    std::fs::create_dir(&mine).unwrap();
    std::fs::write(mine.join("notes.txt"), "precious").unwrap();
    let (code, err) = run(w.path(), &["static", "--config", "cfg.toml", "--torque", "400lbin", "--out", "mine", "--force"]);
    assert!(code == 2 && err.contains("not a gearopt report folder"), "{err}");
    assert_eq!(std::fs::read_to_string(mine.join("notes.txt")).unwrap(), "precious");
    // An earlier report is refused without --force and replaced with it.
    let args = ["static", "--config", "cfg.toml", "--torque", "400lbin", "--out", "rep"];
    assert_eq!(run(w.path(), &args).0, 0);
    let (code, err) = run(w.path(), &args);
    assert!(code == 2 && err.contains("already exists") && err.contains("--force"), "{err}");
    let (code, err) = run(w.path(), &[&args[..], &["--force"]].concat());
    assert_eq!(code, 0, "{err}");
    let stray: Vec<_> = listing(w.path()).into_iter().filter(|(n, _)| n.starts_with('.')).collect();
    assert!(stray.is_empty(), "no staged folder left: {:?}", stray.iter().map(|s| &s.0).collect::<Vec<_>>());
}

#[test]
fn values_outside_the_physical_range_are_refused_naming_the_flag() {
    let w = workspace();
    for (args, needle) in [
        (vec!["simulate", "--config", "cfg.toml", "--speed", "1e9rpm"], "--speed: "),
        (vec!["simulate", "--config", "cfg.toml", "--torque", "1e6Nm"], "--torque: "),
        (vec!["simulate", "--config", "cfg.toml", "--speed", "-5rpm"], "--speed: must be > 0"),
        (vec!["sweep", "--config", "cfg.toml", "--torque-range", "-5lbin:10lbin:1lbin", "--out", "s"], "--torque-range"),
        (vec!["simulate", "--config", "cfg.toml", "--steps-per-cycle", "100000", "--cycles", "100"], "--steps-per-cycle × --cycles"),
        (vec!["simulate", "--config", "cfg.toml", "--steps-per-cycle", "1000000"], "`--steps-per-cycle`"),
    ] {
        let (code, err) = run(w.path(), &args);
        assert!(code == 2 && err.contains(needle), "{args:?}: {err}");
        assert!(!err.contains("settings.") && !err.contains("panicked"), "{args:?}: {err}");
    }
    let text = std::fs::read_to_string(w.path().join("cfg.toml")).unwrap();
    std::fs::write(w.path().join("big.toml"), text.replace("\"20e6 lb/in\"", "\"1e308 lb/in\"")).unwrap();
    let (code, err) = run(w.path(), &["geometry", "--config", "big.toml"]);
    assert!(code == 2 && err.contains("big.toml") && err.contains("rig.bearing_stiffness_loa") && err.contains("overflows"), "{err}");
}

#[test]
fn one_message_per_io_failure_and_no_file_content_echoed() {
    let w = workspace();
    let (code, err) = run(w.path(), &["geometry", "--config", "missing.toml"]);
    assert_eq!(code, 2);
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    std::fs::write(w.path().join("t.csv"), "SECRET-LINE\n0,1\n").unwrap();
    let text = std::fs::read_to_string(w.path().join("cfg.toml")).unwrap();
    std::fs::write(w.path().join("abs.toml"), text.replace("[static]", "[static]\nstiffness_table = \"/etc/passwd\"")).unwrap();
    let (code, err) = run(w.path(), &["geometry", "--config", "abs.toml"]);
    assert!(code == 2 && err.contains("static.stiffness_table") && err.contains("relative path"), "{err}");
    let (code, err) = run(w.path(), &["geometry", "--config", "cfg.toml", "--stiffness-table", "t.csv"]);
    assert!(code == 2 && err.contains("t.csv:1") && !err.contains("SECRET"), "{err}");
}

#[test]
fn measurement_warnings_reach_the_console_and_outputs_stay_out_of_the_set() {
    let w = workspace();
    let (code, err) = run(w.path(), &["simulate", "--config", "cfg.toml", "--export-measurement", "ms", "--export-cycles", "8"]);
    assert_eq!(code, 0, "{err}");
    let ds = w.path().join("ms/dataset.toml");
    let text = std::fs::read_to_string(&ds).unwrap();
    std::fs::write(&ds, text.replacen("name = ", "mystery_key = 1\nname = ", 1)).unwrap();
    let before = listing(&w.path().join("ms"));
    // A report inside the measurement set is refused, and the set is untouched.
    let (code, err) = run(w.path(), &["diagnose", "ms", "--config", "cfg.toml", "--out", "ms/report"]);
    assert!(code == 2 && err.contains("lies inside the input"), "{err}");
    assert_eq!(listing(&w.path().join("ms")), before);
    let (code, err) = run(w.path(), &["diagnose", "ms", "--config", "cfg.toml"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("warning:") && err.contains("mystery_key"), "{err}");
}
