//! Atomic writer of a measurement folder.

use std::collections::BTreeSet;
use std::fs;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use super::csvio;
use super::read::check_run_path;
use super::{Dataset, MeasureError, DATASET_FILE, FORMAT};

#[derive(serde::Serialize)]
struct OutDataset<'a> {
    format: &'a str,
    name: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    description: Option<&'a str>,
    gear_pair: &'a str,
    run: Vec<OutRun<'a>>,
}

#[allow(non_snake_case)]
#[derive(serde::Serialize)]
struct OutRun<'a> {
    file: &'a str,
    pinion_torque_Nm: f64,
    pinion_speed_rpm: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    oil_temperature_C: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    note: Option<&'a str>,
}

fn invalid(dir: &Path, key: String, message: String) -> MeasureError {
    MeasureError::InvalidDataset { dir: dir.to_path_buf(), key, message }
}

fn io_err(file: &Path, action: &str, source: std::io::Error) -> MeasureError {
    MeasureError::Io { file: file.to_path_buf(), action: action.to_string(), cause: source }
}

/// Check that `ds` is a valid measurement set (everything the reader checks except
/// the mesh-cycle length, which needs the gear pair).
fn validate(dir: &Path, ds: &Dataset) -> Result<(), MeasureError> {
    if ds.gear_pair.trim().is_empty() {
        return Err(invalid(dir, "gear_pair".into(), "`gear_pair` is empty; it must name a gear pair".into()));
    }
    if ds.runs.is_empty() {
        return Err(invalid(dir, "run".into(), "the dataset has no run; at least one is required".into()));
    }
    let mut files = BTreeSet::new();
    for (i, run) in ds.runs.iter().enumerate() {
        let key = |k: &str| format!("run[{}].{k}", i + 1);
        let pre = format!("run {} (\"{}\"): ", i + 1, run.file);
        check_run_path(&run.file).map_err(|m| invalid(dir, key("file"), format!("{pre}{m}")))?;
        let normalized: String = run.file.split(['/', '\\']).filter(|c| !c.is_empty() && *c != ".").collect::<Vec<_>>().join("/");
        if normalized == DATASET_FILE {
            return Err(invalid(dir, key("file"), format!("{pre}a run file cannot be named {DATASET_FILE}")));
        }
        if !files.insert(normalized) {
            return Err(invalid(dir, key("file"), format!("{pre}the same file is used by more than one run; each run needs its own file")));
        }
        for (k, x) in [("pinion_torque_Nm", run.pinion_torque_Nm), ("pinion_speed_rpm", run.pinion_speed_rpm)] {
            if !(x.is_finite() && x > 0.0) {
                return Err(invalid(dir, key(k), format!("{pre}`{k}` must be > 0 and finite, got {x}")));
            }
        }
        if let Some(x) = run.oil_temperature_C {
            if !x.is_finite() {
                return Err(invalid(dir, key("oil_temperature_C"), format!("{pre}`oil_temperature_C` must be finite, got {x}")));
            }
        }
        let rec = &run.record;
        if rec.channels.is_empty() {
            return Err(invalid(dir, key("record"), format!("{pre}the record has no signal column; at least one is required")));
        }
        csvio::check_time(&rec.time_s).map_err(|(idx, m)| {
            let at = idx.map(|j| format!("sample {j}: ")).unwrap_or_default();
            invalid(dir, key("record.time_s"), format!("{pre}{at}{m}"))
        })?;
        for (ch, values) in &rec.channels {
            if values.len() != rec.time_s.len() {
                return Err(invalid(
                    dir,
                    key("record"),
                    format!(
                        "{pre}channel `{}` has {} samples but `time_s` has {}; they must have the same length",
                        ch.column(),
                        values.len(),
                        rec.time_s.len()
                    ),
                ));
            }
            if let Some(j) = values.iter().position(|v| v.is_some_and(|x| !x.is_finite())) {
                return Err(invalid(
                    dir,
                    key("record"),
                    format!("{pre}channel `{}` sample {j} is not finite; values must be finite (None for \"not sampled\")", ch.column()),
                ));
            }
        }
    }
    Ok(())
}

/// Write all files of `ds` into the (existing, empty) directory `root`.
fn write_files(root: &Path, ds: &Dataset) -> Result<(), MeasureError> {
    let out = OutDataset {
        format: FORMAT,
        name: &ds.name,
        description: ds.description.as_deref(),
        gear_pair: &ds.gear_pair,
        run: ds
            .runs
            .iter()
            .map(|r| OutRun {
                file: &r.file,
                pinion_torque_Nm: r.pinion_torque_Nm,
                pinion_speed_rpm: r.pinion_speed_rpm,
                oil_temperature_C: r.oil_temperature_C,
                note: r.note.as_deref(),
            })
            .collect(),
    };
    let toml_text =
        toml::to_string(&out).map_err(|e| invalid(root, "dataset.toml".into(), format!("cannot serialize dataset.toml: {e}")))?;
    let toml_path = root.join(DATASET_FILE);
    write_file(&toml_path, |w| w.write_all(toml_text.as_bytes()))?;
    for run in &ds.runs {
        let path = root.join(&run.file);
        if let Some(parent) = path.parent() {
            fs::create_dir_all(parent).map_err(|e| io_err(parent, "create the directory", e))?;
        }
        write_file(&path, |w| csvio::write_record(w, &run.record))?;
    }
    Ok(())
}

fn write_file(path: &Path, body: impl FnOnce(&mut BufWriter<&fs::File>) -> std::io::Result<()>) -> Result<(), MeasureError> {
    let file = fs::File::create_new(path).map_err(|e| io_err(path, "create the file", e))?;
    let mut w = BufWriter::new(&file);
    body(&mut w).map_err(|e| io_err(path, "write the file", e))?;
    w.flush().map_err(|e| io_err(path, "write the file", e))?;
    drop(w);
    file.sync_all().map_err(|e| io_err(path, "sync the file", e))?;
    Ok(())
}

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh sibling name `.<name>.<tag>-<pid>-<n>` in `parent`.
fn sibling(parent: &Path, name: &str, tag: &str) -> PathBuf {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    parent.join(format!(".{name}.{tag}-{}-{n}", std::process::id()))
}

/// Create a fresh temporary sibling directory.
fn create_temp_dir(parent: &Path, name: &str) -> Result<PathBuf, MeasureError> {
    loop {
        let tmp = sibling(parent, name, "tmp");
        match fs::create_dir(&tmp) {
            Ok(()) => return Ok(tmp),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(io_err(&tmp, "create the temporary directory", e)),
        }
    }
}

/// Write a measurement folder: `dataset.toml` plus one CSV per run (only the
/// channels present; numbers in shortest round-trip form, so reading it back gives
/// the same values).
///
/// The write is atomic: everything goes into a temporary sibling directory that is
/// renamed to `dir` at the end; on failure the temporary directory is removed and
/// nothing is left behind. An existing `dir` is refused
/// ([`MeasureError::AlreadyExists`]) unless `force`, in which case it is replaced
/// (moved aside, the new folder renamed in, then the old one deleted; restored if
/// the final rename fails). A non-directory at `dir` is never replaced. The
/// dataset is validated first ([`MeasureError::InvalidDataset`]); the
/// mesh-cycle length is not checked (it needs the gear pair). `warnings` are not
/// written.
pub fn write_dataset(dir: &Path, ds: &Dataset, force: bool) -> Result<(), MeasureError> {
    validate(dir, ds)?;
    crate::report::check_not_input(dir).map_err(|e| invalid(dir, "dir".into(), e.to_string()))?;
    let name = match dir.file_name().and_then(|n| n.to_str()) {
        Some(n) => n.to_string(),
        None => {
            return Err(invalid(dir, "dir".into(), "the target must be a directory path ending in a valid UTF-8 name".into()));
        }
    };
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let exists = |p: &Path| fs::symlink_metadata(p).ok();
    match exists(dir) {
        Some(_) if !force => return Err(MeasureError::AlreadyExists { dir: dir.to_path_buf() }),
        Some(m) if !m.is_dir() => {
            return Err(io_err(
                dir,
                "replace it",
                std::io::Error::new(std::io::ErrorKind::AlreadyExists, "it exists and is not a directory"),
            ));
        }
        // Force replaces only an empty folder or an earlier measurement set, never a project.
        Some(_) if !(dir.join(DATASET_FILE).is_file() || fs::read_dir(dir).map(|mut d| d.next().is_none()).unwrap_or(false)) => {
            return Err(io_err(
                dir,
                "replace it",
                std::io::Error::new(std::io::ErrorKind::AlreadyExists, "it is not a measurement set (no dataset.toml); remove it yourself"),
            ));
        }
        _ => {}
    }
    if !parent.is_dir() {
        return Err(io_err(
            &parent,
            "write the dataset into it",
            std::io::Error::new(std::io::ErrorKind::NotFound, "the parent directory does not exist"),
        ));
    }

    let tmp = create_temp_dir(&parent, &name)?;
    if let Err(e) = write_files(&tmp, ds) {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }

    let commit = || -> Result<(), MeasureError> {
        match exists(dir) {
            None => fs::rename(&tmp, dir).map_err(|e| io_err(dir, "rename the temporary directory to it", e)),
            Some(_) if !force => Err(MeasureError::AlreadyExists { dir: dir.to_path_buf() }),
            Some(_) => {
                let old = sibling(&parent, &name, "old");
                fs::rename(dir, &old).map_err(|e| io_err(dir, "move the existing directory aside", e))?;
                if let Err(e) = fs::rename(&tmp, dir) {
                    let _ = fs::rename(&old, dir);
                    return Err(io_err(dir, "rename the temporary directory to it", e));
                }
                // The new data is in place; failing to delete the old copy is not fatal.
                let _ = fs::remove_dir_all(&old);
                Ok(())
            }
        }
    };
    if let Err(e) = commit() {
        let _ = fs::remove_dir_all(&tmp);
        return Err(e);
    }
    if let Ok(d) = fs::File::open(&parent) {
        let _ = d.sync_all();
    }
    Ok(())
}
