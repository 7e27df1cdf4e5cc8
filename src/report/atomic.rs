//! Atomic file and directory output.
//!
//! Every file a report writes goes through [`write_atomic`] (temporary file in
//! the same directory, then `rename`), and every report folder is assembled in a
//! [`StagedDir`] that only becomes visible under its final name on
//! [`StagedDir::commit`]. A crash or error therefore never leaves a half-written
//! figure or report behind.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::ReportError;

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// A process- and call-unique suffix `<pid>-<n>` for temporary names.
pub(crate) fn unique_suffix() -> String {
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    format!("{}-{}", std::process::id(), n)
}

/// Directory containing `path` (`.` for a bare file name).
pub(crate) fn parent_dir(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// File name of `path` as a string, or an error naming the path.
pub(crate) fn file_name_of(path: &Path) -> Result<String, ReportError> {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .filter(|n| !n.is_empty() && n != "." && n != "..")
        .ok_or_else(|| ReportError::InvalidInput { path: path.to_path_buf(), message: "path has no file name".to_string() })
}

/// A temporary sibling path of `path`: `<dir>/.<name>.tmp-<pid>-<n><ext>`.
pub(crate) fn temp_sibling(path: &Path, ext: &str) -> Result<PathBuf, ReportError> {
    let name = file_name_of(path)?;
    Ok(parent_dir(path).join(format!(".{name}.tmp-{}{ext}", unique_suffix())))
}

/// Move a fully written temporary file onto `path` (removing the temporary on failure).
pub(crate) fn finish_atomic(tmp: &Path, path: &Path) -> Result<(), ReportError> {
    fs::rename(tmp, path).map_err(|source| {
        let _ = fs::remove_file(tmp);
        ReportError::Io { path: path.to_path_buf(), source }
    })
}

/// Write `bytes` to `path` atomically.
///
/// The data is written to a temporary file in the same directory, flushed to
/// disk, and renamed over `path`, so readers see either the old file or the
/// complete new one. The parent directory must exist.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    super::guard::check_not_input(path)?;
    let tmp = temp_sibling(path, "")?;
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        Ok::<(), std::io::Error>(())
    })();
    if let Err(source) = result {
        let _ = fs::remove_file(&tmp);
        return Err(ReportError::Io { path: path.to_path_buf(), source });
    }
    finish_atomic(&tmp, path)
}

/// A report directory under construction.
///
/// [`StagedDir::create`] makes a hidden sibling directory
/// (`<parent>/.<name>.tmp-<pid>-<n>`); write everything into [`StagedDir::path`],
/// then [`StagedDir::commit`] renames it to the final name. Dropping a
/// `StagedDir` without committing deletes the temporary directory, so a failed
/// run never leaves a half-written report.
#[derive(Debug)]
pub struct StagedDir {
    final_dir: PathBuf,
    tmp_dir: PathBuf,
    force: bool,
    committed: bool,
    /// Ancestors of `final_dir` that `create` made, deepest first: removed again (when
    /// empty) if the report is never committed, so a refused run leaves no empty folder.
    created_parents: Vec<PathBuf>,
}

impl StagedDir {
    /// Start staging `final_dir`.
    ///
    /// Fails with [`ReportError::AlreadyExists`] if `final_dir` exists and
    /// `force` is false, and before creating anything if it overlaps an input or is
    /// not an earlier report ([`super::guard::check_output_dir`]). Missing parent
    /// directories are then created, and the folder gets the report marker.
    pub fn create(final_dir: &Path, force: bool) -> Result<StagedDir, ReportError> {
        let name = file_name_of(final_dir)?;
        super::guard::check_output_dir(final_dir, force)?;
        let parent = parent_dir(final_dir);
        let created_parents = missing_ancestors(&parent);
        super::guard::staging_starts();
        fs::create_dir_all(&parent).map_err(|source| ReportError::Io { path: parent.clone(), source })?;
        let tmp_dir = parent.join(format!(".{name}.tmp-{}", unique_suffix()));
        if tmp_dir.exists() {
            let _ = fs::remove_dir_all(&tmp_dir);
        }
        fs::create_dir(&tmp_dir).map_err(|source| ReportError::Io { path: tmp_dir.clone(), source })?;
        super::guard::add_staged(&tmp_dir);
        let staged = StagedDir { final_dir: final_dir.to_path_buf(), tmp_dir, force, committed: false, created_parents };
        let marker = staged.tmp_dir.join(super::guard::MARKER);
        fs::write(&marker, b"written by gearopt; `--force` may replace this folder\n")
            .map_err(|source| ReportError::Io { path: marker, source })?;
        Ok(staged)
    }
    /// The temporary directory to write the report files into.
    pub fn path(&self) -> &Path {
        &self.tmp_dir
    }

    /// The directory the report will have after [`StagedDir::commit`].
    pub fn final_path(&self) -> &Path {
        &self.final_dir
    }

    /// Publish the staged directory under its final name and return that path.
    ///
    /// With `force`, an existing final directory (or file) is first moved
    /// aside, the new one renamed in, and the old one deleted; if the rename
    /// fails the old one is restored.
    pub fn commit(mut self) -> Result<PathBuf, ReportError> {
        let final_dir = self.final_dir.clone();
        super::guard::check_output_dir(&final_dir, self.force)?;
        let exists = fs::symlink_metadata(&final_dir).is_ok();
        if exists {
            let name = file_name_of(&final_dir)?;
            let old = parent_dir(&final_dir).join(format!(".{name}.old-{}", unique_suffix()));
            fs::rename(&final_dir, &old).map_err(|source| ReportError::Io { path: final_dir.clone(), source })?;
            if let Err(source) = fs::rename(&self.tmp_dir, &final_dir) {
                let _ = fs::rename(&old, &final_dir);
                return Err(ReportError::Io { path: final_dir, source });
            }
            self.committed = true;
            let removed = if old.is_dir() { fs::remove_dir_all(&old) } else { fs::remove_file(&old) };
            removed.map_err(|source| ReportError::Io { path: old, source })?;
        } else {
            fs::rename(&self.tmp_dir, &final_dir).map_err(|source| ReportError::Io { path: final_dir.clone(), source })?;
            self.committed = true;
        }
        Ok(final_dir)
    }
}

/// The ancestors of `dir` (itself included) that do not exist yet, deepest first.
fn missing_ancestors(dir: &Path) -> Vec<PathBuf> {
    dir.ancestors().take_while(|a| !a.as_os_str().is_empty() && fs::symlink_metadata(a).is_err()).map(Path::to_path_buf).collect()
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_dir_all(&self.tmp_dir);
            // `remove_dir` refuses a non-empty folder: only what `create` made, and only if
            // nothing else was put there meanwhile, goes.
            for dir in &self.created_parents {
                let _ = fs::remove_dir(dir);
            }
        }
        super::guard::drop_staged(&self.tmp_dir);
    }
}
