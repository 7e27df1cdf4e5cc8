//! Errors on hostile input name the file and the dotted `section.field` taken from the
//! TOML parser's key path (never a word picked out of the message text), with the line
//! and column, for config, objective and relief files (issue 12, "Error text").

use gearopt::analysis::load_relief_file;
use gearopt::config::Config;
use gearopt::objective::ObjectiveSpec;
use std::path::Path;

fn root(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

fn nasa_with(from: &str, to: &str) -> String {
    let t = std::fs::read_to_string(root("configs/nasa-28t.toml")).unwrap();
    assert!(t.contains(from), "{from}");
    t.replacen(from, to, 1)
}

fn config_err(text: &str) -> String {
    match Config::from_str(text, Path::new("bad.toml")) {
        Ok(_) => panic!("accepted an invalid config"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_wrong_type_names_the_key_path_not_the_value() {
    // Before: the field was the first back-ticked word of the message, here `3.5`.
    let e = config_err(&nasa_with("teeth = 28", "teeth = 3.5"));
    assert!(e.contains("`pinion.teeth`") && e.contains("line 16"), "{e}");
    let e = config_err(&nasa_with("mu = 0.04", "mu = [1]"));
    assert!(e.contains("`friction.mu`") && e.contains("line "), "{e}");
}

#[test]
fn a_missing_key_says_which_gear() {
    // Before: "`bore_radius`: missing field", not saying pinion or gear.
    let t = std::fs::read_to_string(root("configs/nasa-28t.toml")).unwrap();
    let at = t.rfind("bore_radius = ").unwrap();
    let line_end = at + t[at..].find('\n').unwrap();
    let gearless = format!("{}{}", &t[..at], &t[line_end..]);
    let e = config_err(&gearless);
    assert!(e.contains("`gear.bore_radius`") && e.contains("missing field"), "{e}");
}

#[test]
fn a_syntax_error_has_line_and_column_and_names_the_document() {
    // Before: the field read `"` (the first back-ticked word of "expected `\"`").
    let e = config_err(&nasa_with("poisson = 0.3", "poisson = \"x"));
    assert!(e.contains("`(document)`") && e.contains("line ") && e.contains("column "), "{e}");
    assert!(!e.contains("`\"`:"), "{e}");
}

#[test]
fn an_unknown_key_is_named_with_its_section() {
    let e = config_err(&nasa_with("[static]", "[static]\nfoo = 1"));
    assert!(e.contains("`static.foo`") && e.contains("expected one of"), "{e}");
}

#[test]
fn objective_errors_use_the_key_path() {
    let t = std::fs::read_to_string(root("objectives/balanced.toml")).unwrap();
    let bad = format!("{t}\n[nonsense]\nx = 1\n");
    let e = ObjectiveSpec::from_str(&bad, Path::new("obj.toml")).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("obj.toml") && e.contains("nonsense") && e.contains("line "), "{e}");
}

#[test]
fn relief_file_errors_have_line_column_and_key_path() {
    // Before: relief-file syntax errors had no line or column, and the field was "(document)".
    let cfg = Config::load(&root("configs/nasa-28t.toml")).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("r.toml");
    std::fs::write(&f, "name = \"x\"\n[pinion]\namount = \"12 um\"\nlength = 3\n").unwrap();
    let e = load_relief_file(&f, &cfg.pair).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("`pinion.length`") && e.contains("line 4"), "{e}");
    std::fs::write(&f, "name = \"x\n").unwrap();
    let e = load_relief_file(&f, &cfg.pair).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("line 1") && e.contains("column"), "{e}");
}
