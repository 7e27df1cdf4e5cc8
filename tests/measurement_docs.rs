//! docs/measurement-format.md lists exactly the keys and columns the measurement reader
//! knows (issue 11 item 6), and the reader behaves as the lists say: a set using every
//! documented key and column reads without a warning; any other key is warned about by name.

use gearopt::measure::{self, Channel, RUN_KEYS, TIME_COLUMN, TOP_KEYS};
use std::collections::BTreeSet;
use std::path::Path;

fn root(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// The first backticked word of every row of the table under the heading `heading`.
fn table_keys(doc: &str, heading: &str) -> BTreeSet<String> {
    let start = doc.find(heading).unwrap_or_else(|| panic!("no {heading}"));
    doc[start..]
        .lines()
        .skip(1)
        .skip_while(|l| !l.starts_with('|'))
        .take_while(|l| l.starts_with('|'))
        .filter_map(|l| l.split('|').nth(1)?.split('`').nth(1).map(str::to_string))
        .filter(|k| !k.is_empty() && k != "key" && k != "column")
        .collect()
}

fn set(v: impl IntoIterator<Item = impl Into<String>>) -> BTreeSet<String> {
    v.into_iter().map(Into::into).collect()
}

#[test]
fn the_documented_keys_and_columns_are_the_readers() {
    let doc = std::fs::read_to_string(root("docs/measurement-format.md")).unwrap();
    assert_eq!(table_keys(&doc, "### Top-level keys"), set(TOP_KEYS.iter().copied()));
    assert_eq!(table_keys(&doc, "### `[[run]]` keys"), set(RUN_KEYS.iter().copied()));
    let columns = set(std::iter::once(TIME_COLUMN).chain(Channel::all().iter().map(|c| c.column())));
    assert_eq!(table_keys(&doc, "### 3.3 Columns"), columns);
}

/// Reads a copy of the example set with `edit` applied to its dataset.toml.
fn read_edited(edit: impl Fn(String) -> String) -> measure::Dataset {
    let d = tempfile::tempdir().unwrap();
    let src = root("tests/data/measurements/example-baseline");
    for e in std::fs::read_dir(&src).unwrap().flatten() {
        std::fs::copy(e.path(), d.path().join(e.file_name())).unwrap();
    }
    let toml = d.path().join("dataset.toml");
    std::fs::write(&toml, edit(std::fs::read_to_string(&toml).unwrap())).unwrap();
    let pair = gearopt::config::Config::load(&root("configs/nasa-28t.toml")).unwrap().pair;
    let period = |_: &str, rpm: f64| Ok(pair.mesh_period_s(gearopt::units::rpm_to_rad_s(rpm)));
    measure::read_dataset(d.path(), &period).expect("the edited set reads")
}

#[test]
fn every_documented_key_reads_quietly_and_an_unknown_one_is_named() {
    // every top-level and run key of the docs present (note added to the first run)
    let all = read_edited(|t| t.replacen("oil_temperature_C = 60.0", "oil_temperature_C = 60.0\nnote = \"documented\"", 1));
    for k in TOP_KEYS.iter().chain(RUN_KEYS) {
        let present =
            std::fs::read_to_string(root("tests/data/measurements/example-baseline/dataset.toml")).unwrap().contains(k) || *k == "note";
        assert!(present, "{k} is exercised");
    }
    assert!(all.warnings.is_empty(), "{:?}", all.warnings);
    assert_eq!(all.runs[0].note.as_deref(), Some("documented"));
    let odd = read_edited(|t| t.replacen("name = ", "zz_undocumented = 1\nname = ", 1).replacen("file = ", "zz_run_key = 2\nfile = ", 1));
    let w = odd.warnings.join("\n");
    assert!(w.contains("zz_undocumented") && w.contains("zz_run_key"), "{w}");
}
