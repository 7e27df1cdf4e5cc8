//! Outputs never touch inputs, and never replace what gearopt did not write.
//!
//! Every file or folder the library reads as an input (config, objective, relief file,
//! stiffness table, measurement set) is registered here with [`register_input`]. Once
//! [`protect_inputs`] is on (the `gearopt` binary turns it on first thing; a library
//! caller may), every output the library writes ([`super::write_atomic`],
//! [`super::StagedDir`], the measurement writer) is checked first by
//! [`check_not_input`]: an output that is, contains, or lies inside a registered input
//! is refused, with or without `force`. It is off by default so that a long-lived
//! library process (a notebook) may read a measurement set and later write it anew. Paths are compared after resolving
//! symbolic links and `..` (the longest existing prefix is canonicalised, the rest
//! appended), so `./a/../objective.toml` and a link to it are the same file.
//!
//! Report folders carry a marker file ([`MARKER`]). With `force`, only an empty folder
//! or a folder holding the marker is replaced: `--out . --force` or `--out src --force`
//! is refused instead of deleting a project.
//!
//! Folders being staged are listed too, so that the binary's SIGINT/SIGTERM handler can
//! remove them ([`remove_staged`]) and a killed run leaves no `.name.tmp-*` behind; the
//! binary installs that handler just before the first folder is staged
//! ([`before_first_staging`]).

use super::ReportError;
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;

/// File written into every report folder; its presence allows `force` to replace it.
pub const MARKER: &str = ".gearopt-report";

static INPUTS: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static PROTECT: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// From now on, refuse every output that overlaps an input read by this process.
pub fn protect_inputs() {
    PROTECT.store(true, std::sync::atomic::Ordering::SeqCst);
}
static STAGED: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static BEFORE_STAGING: std::sync::OnceLock<fn()> = std::sync::OnceLock::new();
static STAGING_STARTED: std::sync::Once = std::sync::Once::new();

/// Run `hook` once, just before this process stages its first folder ([`super::StagedDir`]).
/// The binary installs its SIGINT/SIGTERM handler, which removes the staged folders
/// ([`remove_staged`]), there: a process that writes no folder (`simulate --json`)
/// starts no handler thread. A second call is ignored.
pub fn before_first_staging(hook: fn()) {
    let _ = BEFORE_STAGING.set(hook);
}

pub(crate) fn staging_starts() {
    STAGING_STARTED.call_once(|| {
        if let Some(hook) = BEFORE_STAGING.get() {
            hook();
        }
    });
}

/// `path` made absolute, with `.`/`..` removed and symbolic links in its longest existing
/// prefix resolved.
pub(crate) fn resolve(path: &Path) -> PathBuf {
    let abs = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    let mut clean = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::ParentDir => {
                clean.pop();
            }
            Component::CurDir => {}
            other => clean.push(other),
        }
    }
    let mut tail = Vec::new();
    let mut head = clean.clone();
    loop {
        if let Ok(c) = head.canonicalize() {
            return tail.iter().rev().fold(c, |p, t: &std::ffi::OsString| p.join(t));
        }
        match (head.file_name().map(|n| n.to_os_string()), head.parent()) {
            (Some(n), Some(p)) => {
                tail.push(n);
                head = p.to_path_buf();
            }
            _ => return clean,
        }
    }
}

/// Record `path` (a file or a folder) as an input of this process.
pub fn register_input(path: &Path) {
    let r = resolve(path);
    let mut inputs = INPUTS.lock().unwrap_or_else(|e| e.into_inner());
    if !inputs.contains(&r) {
        inputs.push(r);
    }
}

/// Forget `path` as an input: for an output that replaces an input on purpose and whole
/// (`simulate --export-measurement DIR --append` rewrites the set it read).
pub fn release_input(path: &Path) {
    let r = resolve(path);
    INPUTS.lock().unwrap_or_else(|e| e.into_inner()).retain(|p| p != &r);
}

/// Refuse an output at `path` that is, contains or lies inside a registered input.
pub fn check_not_input(path: &Path) -> Result<(), ReportError> {
    if !PROTECT.load(std::sync::atomic::Ordering::SeqCst) {
        return Ok(());
    }
    let out = resolve(path);
    let inputs = INPUTS.lock().unwrap_or_else(|e| e.into_inner());
    for input in inputs.iter() {
        let how = if &out == input {
            "is"
        } else if input.starts_with(&out) {
            "contains"
        } else if out.starts_with(input) {
            "lies inside"
        } else {
            continue;
        };
        let message = format!("the output {how} the input {}; choose another output path", input.display());
        return Err(ReportError::OutputRefused { path: path.to_path_buf(), message });
    }
    Ok(())
}

/// Check a report folder before anything is created: not an input, not an existing
/// path unless it is an empty folder or `force` is given, and with `force` only an empty
/// folder or an earlier report (holding [`MARKER`]) may be replaced.
pub fn check_output_dir(path: &Path, force: bool) -> Result<(), ReportError> {
    check_not_input(path)?;
    let Ok(meta) = std::fs::symlink_metadata(path) else { return Ok(()) };
    let empty = meta.is_dir() && std::fs::read_dir(path).map(|mut d| d.next().is_none()).unwrap_or(false);
    let refuse = |why: &str| Err(ReportError::OutputRefused { path: path.to_path_buf(), message: format!("it {why}") });
    // a file is refused with or without force (no "pass --force" hint that force then refuses)
    if !meta.is_dir() {
        return refuse(
            "exists and is not a folder; force replaces only an earlier report folder: give another path or remove the file yourself",
        );
    }
    // an existing empty folder (made ready by the user) is written into without force
    if !force {
        return if empty { Ok(()) } else { Err(ReportError::AlreadyExists { path: path.to_path_buf() }) };
    }
    // Reports written before the marker existed all hold a summary.json or index.html.
    let earlier = [MARKER, "summary.json", "index.html"].iter().any(|f| path.join(f).is_file());
    if empty || earlier {
        Ok(())
    } else {
        refuse(&format!("is not a gearopt report folder (no {MARKER}, summary.json or index.html): force replaces only an earlier report; remove it yourself"))
    }
}

pub(crate) fn add_staged(tmp: &Path) {
    STAGED.lock().unwrap_or_else(|e| e.into_inner()).push(tmp.to_path_buf());
}

pub(crate) fn drop_staged(tmp: &Path) {
    STAGED.lock().unwrap_or_else(|e| e.into_inner()).retain(|p| p != tmp);
}

/// Remove every folder still being staged (for a signal handler: a killed run leaves
/// no temporary folder behind).
pub fn remove_staged() {
    let staged = STAGED.lock().unwrap_or_else(|e| e.into_inner());
    for p in staged.iter() {
        let _ = std::fs::remove_dir_all(p);
    }
}
