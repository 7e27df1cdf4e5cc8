//! Appending runs to an existing measurement set (`simulate --export-measurement DIR
//! --append`, issue 11 item 5): the set is read whole, checked to be of the same gear
//! pair, the new runs get fresh file names, and the set is rewritten atomically
//! ([`super::write_dataset`] with `force`; its `dataset.toml` makes it replaceable).

use std::collections::BTreeSet;
use std::path::Path;

use super::{read_dataset, write_dataset, Dataset, MeasureError, DATASET_FILE};

fn invalid(dir: &Path, key: &str, message: String) -> MeasureError {
    MeasureError::InvalidDataset { dir: dir.to_path_buf(), key: key.to_string(), message }
}

/// Before any computation: `dir` must be an existing measurement set (a folder with a
/// regular `dataset.toml`) that is not an input of this process.
pub fn check_append_target(dir: &Path) -> Result<(), MeasureError> {
    let toml = dir.join(DATASET_FILE);
    if !std::fs::symlink_metadata(&toml).is_ok_and(|m| m.is_file()) {
        return Err(invalid(
            dir,
            "dir",
            format!(
                "--append adds runs to an existing measurement set, and {} is not one (no {DATASET_FILE}); drop --append to create it",
                dir.display()
            ),
        ));
    }
    crate::report::check_not_input(dir).map_err(|e| invalid(dir, "dir", e.to_string()))
}

/// Append the runs of `new` to the set at `dir` and rewrite it; returns the whole set.
///
/// `mesh_period_s(rpm)` is the mesh period of `new`'s pair, used to read the existing
/// records; `same_pair(gear_pair)` is asked about the set's `gear_pair` and refuses (with
/// its message) a set of another pair: its default, `gear_pair == new.gear_pair`, is
/// [`same_name`]. Refused, with nothing written: another pair, or a set that does not read
/// back valid. The new runs are named `run-NN.csv` with the first numbers not yet used.
pub fn append_dataset(
    dir: &Path,
    new: &Dataset,
    mesh_period_s: &dyn Fn(f64) -> f64,
    same_pair: &dyn Fn(&str) -> Result<(), String>,
) -> Result<Dataset, MeasureError> {
    check_append_target(dir)?;
    // the pair first, with its own message (a set that does not parse is left to the reader)
    let text = std::fs::read_to_string(dir.join(DATASET_FILE)).unwrap_or_default();
    if let Some(gp) = text.parse::<toml::Table>().ok().and_then(|t| t.get("gear_pair")?.as_str().map(str::to_string)) {
        same_pair(&gp).map_err(|m| invalid(dir, "gear_pair", m))?;
    }
    let period = |gp: &str, rpm: f64| same_pair(gp).map(|()| mesh_period_s(rpm));
    let mut set = read_dataset(dir, &period)?;
    let mut used: BTreeSet<String> = set.runs.iter().map(|r| r.file.clone()).collect();
    let mut n = 0;
    for run in &new.runs {
        let mut run = run.clone();
        run.file = loop {
            n += 1;
            let f = format!("run-{n:02}.csv");
            if !used.contains(&f) {
                break f;
            }
        };
        used.insert(run.file.clone());
        set.runs.push(run);
    }
    set.warnings.clear();
    // The set was read as an input of this process; it is now rewritten on purpose.
    crate::report::release_input(dir);
    write_dataset(dir, &set, true)?;
    Ok(set)
}

/// The default pair check of [`append_dataset`]: the set's `gear_pair` names the new runs' pair.
pub fn same_name(set_pair: &str, new_pair: &str) -> Result<(), String> {
    if set_pair == new_pair {
        Ok(())
    } else {
        Err(format!("the set is of gear pair `{set_pair}` and the new run of `{new_pair}`: a measurement set holds one gear pair (export into another folder)"))
    }
}
