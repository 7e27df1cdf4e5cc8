//! Reader for externally supplied single-pair stiffness tables (e.g. from FE).
//!
//! Format: CSV, header exactly `s_m,k_N_per_m`, then one row per position: `s_m`
//! position along the line of action measured from A (m), strictly increasing;
//! `k_N_per_m` single-pair stiffness for the whole face width (N/m), finite and within
//! [`K_MIN_N_PER_M`]…[`K_MAX_N_PER_M`]. The rows must cover the whole path [0, Z] within a
//! tolerance of max(1e-9 m, 1e-6 Z); at least 2 rows. The table is a regular file (never a
//! named pipe or folder) of at most 64 MiB.

use std::path::Path;

use super::stiffness::SinglePairStiffness;
use super::ComplianceError;

const HEADER: [&str; 2] = ["s_m", "k_N_per_m"];

/// Physical range of a single-pair mesh stiffness (N/m). Spur-gear pairs have about
/// 14 N/(mm·µm) per face width (ISO 6336-1 c' ≈ 14 N/(mm·µm)), so 1–1000 mm of face give
/// 1.4e7…1.4e10 N/m; the range is two decades wider on each side. Outside it (e.g. k = 1e-300)
/// the static transmission error is not finite (issue 12, class 5).
pub const K_MIN_N_PER_M: f64 = 1e5;
/// Upper end of the physical range of a single-pair stiffness (N/m), see [`K_MIN_N_PER_M`].
pub const K_MAX_N_PER_M: f64 = 1e13;
/// A table may end past the pair's path of contact D by at most this fraction of Z (FE
/// meshes sample a little beyond the tip); beyond, it belongs to another pair (issue 11).
const PATH_MATCH_REL: f64 = 0.01;
/// Largest table file read (bytes): 1e6 rows of two numbers fit in 64 MB.
const MAX_BYTES: u64 = 64 << 20;

/// Reads a stiffness table for a path of contact of length `path_length_m` (m).
///
/// Errors name the file and the 1-based line: unreadable file, wrong header, wrong
/// number of fields, non-numeric, non-finite or non-positive stiffness, non-finite
/// or non-increasing position, fewer than 2 rows, rows not covering [0, Z].
pub fn read_table(path: &Path, path_length_m: f64) -> Result<SinglePairStiffness, ComplianceError> {
    if !(path_length_m.is_finite() && path_length_m > 0.0) {
        return Err(ComplianceError::invalid("stiffness table", "path_length_m", path_length_m, "must be finite and positive"));
    }
    let err = |line: u64, message: String| ComplianceError::Table { path: path.to_path_buf(), line, message };
    crate::report::register_input(path);
    let meta = std::fs::metadata(path).map_err(|e| ComplianceError::Io { path: path.to_path_buf(), source: e })?;
    if !meta.is_file() {
        // A FIFO would block the open forever, a folder gives an unhelpful OS error.
        return Err(err(0, "not a regular file (a folder, named pipe or device): expected a CSV file".to_string()));
    }
    if meta.len() > MAX_BYTES {
        return Err(err(0, format!("{} bytes: a stiffness table is at most {MAX_BYTES} bytes", meta.len())));
    }
    let file = std::fs::File::open(path).map_err(|e| ComplianceError::Io { path: path.to_path_buf(), source: e })?;
    let mut rdr = csv::ReaderBuilder::new().has_headers(false).flexible(true).from_reader(file);
    let mut records = rdr.records();

    let header = match records.next() {
        None => return Err(err(1, format!("empty file: expected the header `{}`", HEADER.join(",")))),
        Some(Err(e)) => return Err(csv_err(path, e)),
        Some(Ok(r)) => r,
    };
    let header_line = header.position().map_or(1, |p| p.line());
    let fields: Vec<&str> = header.iter().map(str::trim).collect();
    if fields != HEADER {
        return Err(err(
            header_line,
            // The line itself is not echoed: the file may not be a table at all.
            format!("the first line is not the header: expected exactly `{}`", HEADER.join(",")),
        ));
    }

    let (mut s_m, mut k_m): (Vec<f64>, Vec<f64>) = (Vec::new(), Vec::new());
    let mut last_line = header_line;
    for rec in records {
        let rec = rec.map_err(|e| csv_err(path, e))?;
        let line = rec.position().map_or(last_line + 1, |p| p.line());
        last_line = line;
        if rec.len() != 2 {
            return Err(err(line, format!("expected 2 fields (s_m,k_N_per_m), found {}", rec.len())));
        }
        let parse = |i: usize, name: &str| -> Result<f64, ComplianceError> {
            let txt = rec[i].trim();
            txt.parse::<f64>().map_err(|_| err(line, format!("`{name}`: `{txt}` is not a number")))
        };
        let s = parse(0, "s_m")?;
        let k = parse(1, "k_N_per_m")?;
        if !s.is_finite() {
            return Err(err(line, format!("`s_m`: {s} is not finite")));
        }
        if !k.is_finite() {
            return Err(err(line, format!("`k_N_per_m`: {k} is not finite")));
        }
        if k <= 0.0 {
            return Err(err(line, format!("`k_N_per_m`: {k} N/m must be positive")));
        }
        if !(K_MIN_N_PER_M..=K_MAX_N_PER_M).contains(&k) {
            return Err(err(line, format!("`k_N_per_m`: {k} N/m is outside the physical range {K_MIN_N_PER_M:e}…{K_MAX_N_PER_M:e} N/m")));
        }
        if let Some(&prev) = s_m.last() {
            if s <= prev {
                return Err(err(line, format!("`s_m`: {s} m is not increasing (previous row {prev} m)")));
            }
        }
        s_m.push(s);
        k_m.push(k);
    }
    if s_m.len() < 2 {
        return Err(err(last_line, format!("{} data row(s): at least 2 are needed", s_m.len())));
    }
    let tol = 1e-9_f64.max(1e-6 * path_length_m);
    let (first, last) = (s_m[0], s_m[s_m.len() - 1]);
    if first > tol {
        return Err(err(
            header_line + 1,
            format!("table starts at s = {first} m: it must cover the path from A (s = 0, tolerance {tol} m)"),
        ));
    }
    if last < path_length_m - tol {
        return Err(err(
            last_line,
            format!("table ends at s = {last} m: it must cover the path to D (s = Z = {path_length_m} m, tolerance {tol} m)"),
        ));
    }
    // A table reaching well past D was made for another pair (or centre distance).
    if last > path_length_m * (1.0 + PATH_MATCH_REL) + tol {
        return Err(err(
            last_line,
            format!(
                "the table's path of contact ends at s = {:.4} mm, the pair's path of contact is Z = {:.4} mm: a table made for another pair (or centre distance) does not match this one (tolerance {} %)",
                last * 1e3,
                path_length_m * 1e3,
                PATH_MATCH_REL * 100.0
            ),
        ));
    }
    Ok(SinglePairStiffness { s_m, k_N_per_m: k_m, source: format!("table: {}", path.display()) })
}

fn csv_err(path: &Path, e: csv::Error) -> ComplianceError {
    let line = e.position().map_or(0, |p| p.line());
    ComplianceError::Table { path: path.to_path_buf(), line, message: format!("malformed CSV: {e}") }
}
