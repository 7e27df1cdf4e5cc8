//! Stiffness-table reader: the supplied NASA table and every error class, with the file
//! and line named in the message.

use std::io::Write;
use std::path::{Path, PathBuf};

use gearopt::compliance::{read_table, ComplianceError, SinglePairStiffness};

const Z: f64 = 14.715e-3;

fn nasa_table() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/stiffness/nasa-28t-single-pair.csv")
}

fn write(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::File::create(&p).unwrap().write_all(text.as_bytes()).unwrap();
    p
}

/// Reads `text` as a table of path length `z`, expects a `Table` error at `line`
/// whose message contains the file name and every one of `needles`.
fn expect_table_error(text: &str, z: f64, line: u64, needles: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let p = write(dir.path(), "bad-table.csv", text);
    let e = read_table(&p, z).expect_err(text);
    let msg = e.to_string();
    match &e {
        ComplianceError::Table { path, line: l, .. } => {
            assert_eq!(path, &p);
            assert_eq!(*l, line, "{msg}");
        }
        other => panic!("expected a table error, got {other:?}"),
    }
    assert!(msg.contains("bad-table.csv"), "{msg}");
    assert!(msg.contains(&format!(":{line}:")), "{msg}");
    for n in needles {
        assert!(msg.contains(n), "`{n}` not in `{msg}`");
    }
}

const OK_HEAD: &str = "s_m,k_N_per_m\n";

fn rows(body: &str) -> String {
    format!("{OK_HEAD}{body}")
}

#[test]
fn reads_supplied_nasa_table() {
    let t = read_table(&nasa_table(), Z).unwrap();
    assert_eq!(t.s_m.len(), 201);
    assert_eq!(t.k_N_per_m.len(), 201);
    assert_eq!(t.s_m[0], 0.0);
    // The table ends at D of the exact NASA geometry, Z = 14.7151 mm.
    assert!((t.s_m[200] - 14.71514675e-3).abs() < 1e-12);
    assert!((t.k_N_per_m[0] - 4.390161549e7).abs() < 1.0);
    assert!(t.source.contains("nasa-28t-single-pair.csv"));
    // Peak of the supplied table ≈ 0.78–0.80 of ISO c'b = 8.0e7 N/m (its README).
    assert!(t.max() > 6.0e7 && t.max() < 6.6e7, "{}", t.max());
    assert!(t.min() > 4.0e7 && t.min() < t.max());
    // Interpolation is linear between rows and clamped at the ends.
    let mid = 0.5 * (t.s_m[10] + t.s_m[11]);
    assert!((t.at(mid) - 0.5 * (t.k_N_per_m[10] + t.k_N_per_m[11])).abs() < 1e-6);
    assert_eq!(t.at(-1.0), t.k_N_per_m[0]);
    assert_eq!(t.at(1.0), t.k_N_per_m[200]);
    assert_eq!(t.at(t.s_m[37]), t.k_N_per_m[37]);
}

#[test]
fn at_min_max_on_small_and_empty_tables() {
    let t = SinglePairStiffness { s_m: vec![0.0, 1.0], k_N_per_m: vec![1.0, 3.0], source: String::new() };
    assert_eq!(t.at(0.25), 1.5);
    assert_eq!(t.min(), 1.0);
    assert_eq!(t.max(), 3.0);
    let e = SinglePairStiffness { s_m: vec![], k_N_per_m: vec![], source: String::new() };
    assert!(e.at(0.0).is_nan() && e.min().is_nan() && e.max().is_nan());
    assert!(t.at(f64::NAN).is_nan());
}

#[test]
fn accepts_whitespace_blank_trailing_line_and_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    // Ends 1e-10 m short of Z: within the 1e-9 m tolerance (1e-6 Z = 1.5e-8 m here).
    let text = format!("s_m, k_N_per_m\n0.0, 1e8\n{}, 2e8\n\n", Z - 1e-10);
    let p = write(dir.path(), "ok.csv", &text);
    let t = read_table(&p, Z).unwrap();
    assert_eq!(t.k_N_per_m, vec![1e8, 2e8]);
    // Starts slightly after 0 within tolerance, also accepted.
    let p = write(dir.path(), "ok2.csv", &format!("{OK_HEAD}1e-8,1e8\n{Z},1e8\n"));
    assert!(read_table(&p, Z).is_ok());
}

#[test]
fn missing_file_is_io_error_naming_file() {
    let e = read_table(Path::new("/nonexistent/dir/k.csv"), Z).unwrap_err();
    assert!(matches!(e, ComplianceError::Io { .. }));
    assert!(e.to_string().contains("/nonexistent/dir/k.csv"), "{e}");
}

#[test]
fn invalid_path_length() {
    for z in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = read_table(&nasa_table(), z).unwrap_err();
        assert!(matches!(e, ComplianceError::InvalidInput { .. }), "{e}");
        assert!(e.to_string().contains("path_length_m"));
    }
}

#[test]
fn empty_file() {
    expect_table_error("", Z, 1, &["empty", "s_m,k_N_per_m"]);
}

#[test]
fn wrong_header() {
    // The offending line is never echoed (the file may not be a table at all).
    expect_table_error("s,k\n0,1e8\n0.02,1e8\n", Z, 1, &["not the header", "s_m,k_N_per_m"]);
    expect_table_error("k_N_per_m,s_m\n0,1e8\n0.02,1e8\n", Z, 1, &["not the header"]);
    expect_table_error("s_m,k_N_per_m,extra\n0,1e8,1\n", Z, 1, &["not the header"]);
    // A data row where the header should be.
    expect_table_error("0,1e8\n0.02,1e8\n", Z, 1, &["not the header"]);
}

#[test]
fn wrong_field_count() {
    expect_table_error(&rows("0,1e8\n0.01,1e8,5\n0.02,1e8\n"), Z, 3, &["expected 2 fields", "found 3"]);
    expect_table_error(&rows("0\n0.02,1e8\n"), Z, 2, &["found 1"]);
}

#[test]
fn non_numeric() {
    expect_table_error(&rows("0,1e8\n0.01,stiff\n0.02,1e8\n"), Z, 3, &["k_N_per_m", "`stiff` is not a number"]);
    expect_table_error(&rows("0,1e8\nabc,1e8\n0.02,1e8\n"), Z, 3, &["s_m", "`abc` is not a number"]);
    expect_table_error(&rows("0,\n0.02,1e8\n"), Z, 2, &["is not a number"]);
}

#[test]
fn non_finite() {
    expect_table_error(&rows("0,1e8\n0.01,inf\n0.02,1e8\n"), Z, 3, &["k_N_per_m", "not finite"]);
    expect_table_error(&rows("0,1e8\n0.01,NaN\n0.02,1e8\n"), Z, 3, &["k_N_per_m", "not finite"]);
    expect_table_error(&rows("0,1e8\nnan,1e8\n0.02,1e8\n"), Z, 3, &["s_m", "not finite"]);
}

#[test]
fn non_positive_stiffness() {
    expect_table_error(&rows("0,1e8\n0.01,0\n0.02,1e8\n"), Z, 3, &["k_N_per_m", "must be positive"]);
    expect_table_error(&rows("0,-5e7\n0.02,1e8\n"), Z, 2, &["-50000000", "must be positive"]);
}

#[test]
fn non_increasing_position() {
    expect_table_error(&rows("0,1e8\n0.01,1e8\n0.01,1e8\n0.02,1e8\n"), Z, 4, &["not increasing"]);
    expect_table_error(&rows("0,1e8\n0.01,1e8\n0.005,1e8\n0.02,1e8\n"), Z, 4, &["0.005", "not increasing"]);
}

#[test]
fn fewer_than_two_rows() {
    expect_table_error(OK_HEAD, Z, 1, &["0 data row(s)", "at least 2"]);
    expect_table_error(&rows("0,1e8\n"), Z, 2, &["1 data row(s)"]);
}

#[test]
fn not_covering_the_path() {
    // Starts after A by more than the tolerance (max(1e-9, 1e-6 Z) = 1.47e-8 m).
    expect_table_error(&rows(&format!("1e-6,1e8\n{Z},1e8\n")), Z, 2, &["starts at", "from A"]);
    // Ends before D.
    expect_table_error(&rows("0,1e8\n0.01,1e8\n0.0147,1e8\n"), Z, 4, &["ends at", "to D"]);
    // Just outside the tolerance at the end fails, just inside passes (see above).
    expect_table_error(&rows(&format!("0,1e8\n{},1e8\n", Z - 2e-8)), Z, 3, &["ends at"]);
}
