//! Hostile-input corpus (issue 12 item 7): every case of `tests/hostile/cases.toml` is run
//! through the built binary, each in a fresh temporary folder, two at a time.
//!
//! A case passes when: no panic (no "panicked" in stderr, exit code ≠ 101), no signal
//! (`status.code()` is `Some`), no hang past its timeout (the process is killed), the
//! expected exit code, stderr contains every expected string (the file name and the
//! `section.field` or `--flag`), nothing written (the folder's listing after = before, except
//! the outputs a valid case declares in `writes`), and every input byte-identical (every
//! file of the case folder and of the shipped `configs/`, `objectives/`, `tests/data/`
//! hashed before and after).
//!
//! A case with `expect_fail = "reason"` is a known failure whose fix lies outside the
//! hostile-corpus owner's files: it is run and listed in the output ("KNOWN"), never
//! counted as passing; if it passes, it is listed as "FIXED" so the marker can be removed.
//!
//! Placeholders in `args`, `stderr_contains`, file contents and link targets: `{tmp}` (the
//! case folder, also the working directory) and `{root}` (the repository root).

use serde::Deserialize;
use std::collections::BTreeMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Corpus {
    case: Vec<Case>,
}

#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct Case {
    name: String,
    class: String,
    args: Vec<String>,
    #[serde(default)]
    files: Vec<FileSpec>,
    /// Expected exit code: 2 for refused input, 0 for a valid edge case.
    exit: i32,
    #[serde(default)]
    stderr_contains: Vec<String>,
    /// Strings stderr must not contain (content of a file that is not the expected format).
    #[serde(default)]
    stderr_lacks: Vec<String>,
    #[serde(default = "default_timeout")]
    timeout: f64,
    /// Where stdout goes: "capture" (default), "closed" (a pipe whose reader is gone) or
    /// "full" (/dev/full).
    #[serde(default)]
    stdout: Option<String>,
    /// Paths (relative to the case folder) a valid case is expected to create.
    #[serde(default)]
    writes: Vec<String>,
    expect_fail: Option<String>,
}

fn default_timeout() -> f64 {
    20.0
}

/// One entry of the case folder: a file (inline `content`, or `from` a shipped file with
/// textual `replace` pairs and an `append`), a `dir`, a `fifo` or a `symlink`.
#[derive(Deserialize, Clone)]
#[serde(deny_unknown_fields)]
struct FileSpec {
    path: String,
    content: Option<String>,
    /// Raw bytes (invalid UTF-8).
    bytes: Option<Vec<u8>>,
    from: Option<String>,
    #[serde(default)]
    replace: Vec<[String; 2]>,
    append: Option<String>,
    #[serde(default)]
    dir: bool,
    #[serde(default)]
    fifo: bool,
    symlink: Option<String>,
    /// Content repeated `repeat` times (large inputs).
    repeat: Option<usize>,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn subst(s: &str, tmp: &Path) -> String {
    s.replace("{tmp}", &tmp.display().to_string()).replace("{root}", &root().display().to_string())
}

fn file_bytes(f: &FileSpec, tmp: &Path) -> Result<Vec<u8>, String> {
    if let Some(b) = &f.bytes {
        return Ok(b.clone());
    }
    let mut text = match (&f.content, &f.from) {
        (Some(c), None) => subst(c, tmp),
        (None, Some(src)) => {
            let p = root().join(src);
            std::fs::read_to_string(&p).map_err(|e| format!("{}: {e}", p.display()))?
        }
        _ => return Err(format!("{}: give exactly one of content, from", f.path)),
    };
    for [a, b] in &f.replace {
        if !text.contains(a.as_str()) {
            return Err(format!("{}: replace: {a:?} not in the source", f.path));
        }
        text = text.replacen(a.as_str(), &subst(b, tmp), 1);
    }
    if let Some(a) = &f.append {
        text.push_str(&subst(a, tmp));
    }
    if let Some(n) = f.repeat {
        text = text.repeat(n);
    }
    Ok(text.into_bytes())
}

/// Creates the case's files; `Ok(false)` when the platform cannot make one (no mkfifo).
fn make_files(case: &Case, tmp: &Path) -> Result<bool, String> {
    for f in &case.files {
        let p = tmp.join(&f.path);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent).map_err(|e| e.to_string())?;
        }
        if f.dir {
            std::fs::create_dir_all(&p).map_err(|e| e.to_string())?;
        } else if f.fifo {
            match Command::new("mkfifo").arg(&p).status() {
                Ok(s) if s.success() => {}
                _ => return Ok(false),
            }
        } else if let Some(target) = &f.symlink {
            std::os::unix::fs::symlink(subst(target, tmp), &p).map_err(|e| e.to_string())?;
        } else {
            std::fs::write(&p, file_bytes(f, tmp)?).map_err(|e| e.to_string())?;
        }
    }
    Ok(true)
}

/// Every entry under `dir` (relative path → kind and content hash); FIFOs are never opened.
fn snapshot(dir: &Path, base: &Path, out: &mut BTreeMap<PathBuf, String>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        let rel = p.strip_prefix(base).unwrap_or(&p).to_path_buf();
        let Ok(md) = std::fs::symlink_metadata(&p) else { continue };
        let ft = md.file_type();
        let v = if ft.is_symlink() {
            format!("link {:?}", std::fs::read_link(&p).ok())
        } else if ft.is_dir() {
            snapshot(&p, base, out);
            "dir".to_string()
        } else if ft.is_file() {
            let mut h = DefaultHasher::new();
            std::fs::read(&p).unwrap_or_default().hash(&mut h);
            format!("file {} {:x}", md.len(), h.finish())
        } else {
            "special".to_string()
        };
        out.insert(rel, v);
    }
}

fn shipped_snapshot() -> BTreeMap<PathBuf, String> {
    let mut m = BTreeMap::new();
    for d in ["configs", "objectives", "tests/data"] {
        snapshot(&root().join(d), &root(), &mut m);
    }
    m
}

struct Outcome {
    problems: Vec<String>,
    wall: f64,
}

fn run_case(case: &Case, work: &Path, cap: &Path) -> Result<Outcome, String> {
    let tmp = work.join(&case.name);
    std::fs::create_dir_all(&tmp).map_err(|e| e.to_string())?;
    if !make_files(case, &tmp)? {
        return Ok(Outcome { problems: vec!["SKIP: mkfifo unavailable".into()], wall: 0.0 });
    }
    let mut before = BTreeMap::new();
    snapshot(&tmp, &tmp, &mut before);
    let err_path = cap.join(format!("{}.stderr", case.name));
    let out_path = cap.join(format!("{}.stdout", case.name));
    let stdout = match case.stdout.as_deref() {
        None | Some("capture") => Stdio::from(std::fs::File::create(&out_path).map_err(|e| e.to_string())?),
        Some("closed") => Stdio::piped(),
        Some("full") => Stdio::from(std::fs::OpenOptions::new().write(true).open("/dev/full").map_err(|e| e.to_string())?),
        Some(o) => return Err(format!("unknown stdout {o:?}")),
    };
    let args: Vec<String> = case.args.iter().map(|a| subst(a, &tmp)).collect();
    let start = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_gearopt"))
        .args(&args)
        .current_dir(&tmp)
        .env("NO_COLOR", "1")
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(stdout)
        .stderr(Stdio::from(std::fs::File::create(&err_path).map_err(|e| e.to_string())?))
        .spawn()
        .map_err(|e| e.to_string())?;
    drop(child.stdout.take()); // "closed": the reader is gone before the first write
    let mut problems = Vec::new();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break Some(s);
        }
        if start.elapsed().as_secs_f64() > case.timeout {
            let _ = child.kill();
            let _ = child.wait();
            problems.push(format!("hang: killed after {} s", case.timeout));
            break None;
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let wall = start.elapsed().as_secs_f64();
    let stderr = std::fs::read_to_string(&err_path).unwrap_or_default();
    if let Some(s) = status {
        check_status(case, s, &stderr, &tmp, &mut problems);
    }
    let mut after = BTreeMap::new();
    snapshot(&tmp, &tmp, &mut after);
    check_untouched(case, &before, &after, &mut problems);
    if !problems.is_empty() {
        let first: String = stderr.lines().take(3).collect::<Vec<_>>().join(" | ");
        problems.push(format!("stderr: {first}"));
    }
    Ok(Outcome { problems, wall })
}

fn check_status(case: &Case, s: std::process::ExitStatus, stderr: &str, tmp: &Path, problems: &mut Vec<String>) {
    match s.code() {
        None => problems.push(format!("signal: {s}")),
        Some(101) => problems.push("exit 101 (panic)".into()),
        Some(c) if c != case.exit => problems.push(format!("exit {c}, expected {}", case.exit)),
        Some(_) => {}
    }
    if stderr.contains("panicked") {
        problems.push("\"panicked\" in stderr".into());
    }
    for want in &case.stderr_contains {
        let want = subst(want, tmp);
        if !stderr.contains(&want) {
            problems.push(format!("stderr lacks {want:?}"));
        }
    }
    for bad in &case.stderr_lacks {
        if stderr.contains(bad.as_str()) {
            problems.push(format!("stderr echoes {bad:?}"));
        }
    }
}

fn check_untouched(case: &Case, before: &BTreeMap<PathBuf, String>, after: &BTreeMap<PathBuf, String>, problems: &mut Vec<String>) {
    let allowed = |p: &Path| case.writes.iter().any(|w| p.starts_with(w));
    for (p, v) in before {
        match after.get(p) {
            None => problems.push(format!("input removed: {}", p.display())),
            Some(w) if w != v => problems.push(format!("input changed: {}", p.display())),
            _ => {}
        }
    }
    for p in after.keys().filter(|p| !before.contains_key(*p) && !allowed(p)) {
        problems.push(format!("written: {}", p.display()));
    }
    for w in &case.writes {
        if !after.keys().any(|p| p.starts_with(w)) {
            problems.push(format!("expected output missing: {w}"));
        }
    }
}

#[test]
fn hostile_corpus() {
    let text = std::fs::read_to_string(root().join("tests/hostile/cases.toml")).unwrap();
    let corpus: Corpus = toml::from_str(&text).unwrap();
    let cases = corpus.case;
    let mut names: Vec<&str> = cases.iter().map(|c| c.name.as_str()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), cases.len(), "case names must be unique");
    assert!(cases.len() >= 150, "corpus has {} cases, at least 150 wanted", cases.len());
    let work = tempfile::tempdir().unwrap();
    let cap = tempfile::tempdir().unwrap();
    let shipped = shipped_snapshot();
    let next = AtomicUsize::new(0);
    let results = Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(case) = cases.get(i) else { break };
                let r = run_case(case, work.path(), cap.path());
                results.lock().unwrap().push((i, r));
            });
        }
    });
    let mut results = results.into_inner().unwrap();
    results.sort_by_key(|(i, _)| *i);
    let mut failures = Vec::new();
    let mut known = Vec::new();
    let mut fixed = Vec::new();
    let mut worst = (0.0, "");
    let mut worst_done = (0.0, ""); // the slowest case that was not killed
    for (i, r) in &results {
        let c = &cases[*i];
        let o = match r {
            Ok(o) => o,
            Err(e) => {
                failures.push(format!("{} [{}]: setup: {e}", c.name, c.class));
                continue;
            }
        };
        if o.wall > worst.0 {
            worst = (o.wall, c.name.as_str());
        }
        if o.wall > worst_done.0 && !o.problems.iter().any(|p| p.starts_with("hang")) {
            worst_done = (o.wall, c.name.as_str());
        }
        if o.problems.iter().any(|p| p.starts_with("SKIP")) {
            eprintln!("SKIP  {} [{}]: mkfifo unavailable", c.name, c.class);
            continue;
        }
        let line = format!("{} [{}] ({:.2} s): {}", c.name, c.class, o.wall, o.problems.join("; "));
        match (&c.expect_fail, o.problems.is_empty()) {
            (Some(why), false) => known.push(format!("{line}\n        known: {why}")),
            (Some(why), true) => fixed.push(format!("{} [{}]: passes now (marker: {why})", c.name, c.class)),
            (None, false) => failures.push(line),
            (None, true) => {}
        }
    }
    let mut by_class: BTreeMap<&str, usize> = BTreeMap::new();
    for c in cases.iter().filter(|c| c.expect_fail.is_some()) {
        *by_class.entry(c.class.as_str()).or_default() += 1;
    }
    eprintln!(
        "hostile corpus: {} cases, worst wall {:.2} s ({}), worst not killed {:.2} s ({})",
        cases.len(),
        worst.0,
        worst.1,
        worst_done.0,
        worst_done.1
    );
    eprintln!("known failures by class (expect_fail): {by_class:?}");
    for k in &known {
        eprintln!("KNOWN {k}");
    }
    for f in &fixed {
        eprintln!("FIXED {f}");
    }
    assert!(shipped == shipped_snapshot(), "a case changed a shipped file under configs/, objectives/ or tests/data/");
    assert!(failures.is_empty(), "{} hostile case(s) failed:\n{}", failures.len(), failures.join("\n"));
}
