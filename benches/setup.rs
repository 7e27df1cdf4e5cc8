//! Setup cost of one pair (issue 10, item 7): the analytical single-pair stiffness k(s)
//! (src/compliance/: potential-energy bending, shear, axial + Sainsot fillet + Hertz at
//! the config's `stiffness_points` positions with `integration_points` panels), the whole
//! `PairModel` (config read and validated, k(s), ISO reference values), and one whole
//! `gearopt simulate --config configs/nasa-28t.toml --json` process with the analytical
//! stiffness (issue 28 item 4: target ≤ 2 ms), the same process with the README's flags
//! written out (`--relief none --torque 400lbin --speed 4875rpm --friction coulomb --mu
//! 0.04`), and the floor of any process, `gearopt --version` (loader, clap, exit).
//! Each process figure is divan's median of whole processes (what hyperfine reports);
//! docs/performance.md has the breakdown by phase.
//!
//! The process benchmark runs the `gearopt` binary of the same build. Cargo sets
//! `CARGO_BIN_EXE_gearopt` for benchmark targets and builds the binary before them; if
//! that variable is absent (e.g. the binary's `cli` feature is off) the binary is looked
//! up next to the bench executable (`<target>/release/deps/setup-…` →
//! `<target>/release/gearopt`), and the process benchmark is skipped with a message on
//! stderr if neither exists.
//!
//! Run with `cargo bench --bench setup` from the crate root.

use gearopt::compliance::analytical;
use gearopt::config::Config;
use gearopt::model::{contact_path, tooth_blank, PairModel};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn main() {
    divan::main();
}

const CONFIGS: [&str; 2] = ["configs/nasa-28t.toml", "configs/nasa-28t-rig.toml"];

fn config_path(config: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(config)
}

/// The analytical single-pair stiffness of the pair alone (config already loaded).
#[divan::bench(args = CONFIGS, sample_count = 100)]
fn analytical_single_pair_stiffness(bencher: divan::Bencher, config: &str) {
    let cfg = Config::load(&config_path(config)).expect("shipped config");
    let pair = &cfg.pair;
    let (p, g, path) = (tooth_blank(pair, &pair.pinion), tooth_blank(pair, &pair.gear), contact_path(pair));
    let (n, m) = (cfg.statics.stiffness_points, cfg.statics.integration_points);
    bencher.bench_local(|| analytical(divan::black_box(&p), &g, &path, n, m).expect("valid pair"));
}

/// Config file to a ready `PairModel` (what every subcommand does first).
#[divan::bench(args = CONFIGS, sample_count = 100)]
fn pair_model_load(bencher: divan::Bencher, config: &str) {
    let file = config_path(config);
    bencher.bench_local(|| PairModel::load(divan::black_box(&file), None).expect("shipped config"));
}

fn gearopt_binary() -> Option<PathBuf> {
    if let Some(p) = option_env!("CARGO_BIN_EXE_gearopt") {
        return Some(PathBuf::from(p));
    }
    let exe = std::env::current_exe().ok()?;
    let candidate = exe.parent()?.parent()?.join(format!("gearopt{}", std::env::consts::EXE_SUFFIX));
    candidate.is_file().then_some(candidate)
}

/// One whole `gearopt simulate` process: start-up, config, analytical k(s), the design,
/// the static mesh profile, one steady state at the config's 400 lb-in and 4875 rpm, JSON
/// out. Target ≤ 2 ms (issue 28).
#[divan::bench(args = CONFIGS, sample_count = 30)]
fn simulate_process(bencher: divan::Bencher, config: &str) {
    let Some(bin) = gearopt_binary() else {
        eprintln!("simulate_process: gearopt binary not found; skipped");
        return;
    };
    let file = config_path(config);
    let run = || {
        let out = Command::new(&bin)
            .args(["simulate", "--relief", "none", "--json", "--config"])
            .arg(&file)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .output()
            .expect("spawn gearopt");
        assert!(out.status.success(), "gearopt simulate failed: {}", String::from_utf8_lossy(&out.stderr));
        out.stdout.len()
    };
    run();
    bencher.bench_local(run);
}

/// Runs `gearopt ARGS` once, stdout and stderr captured; panics on a failure.
fn run_gearopt(bin: &Path, args: &[&str]) -> usize {
    let out = Command::new(bin).args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).output().expect("spawn gearopt");
    assert!(out.status.success(), "gearopt {args:?} failed: {}", String::from_utf8_lossy(&out.stderr));
    out.stdout.len()
}

/// The README's `simulate` case with every flag written out: nasa-28t, 400 lb-in,
/// 4875 rpm, Coulomb μ = 0.04, no relief, `--json` (target ≤ 2 ms).
#[divan::bench(sample_count = 30)]
fn simulate_process_readme(bencher: divan::Bencher) {
    let Some(bin) = gearopt_binary() else {
        eprintln!("simulate_process_readme: gearopt binary not found; skipped");
        return;
    };
    let file = config_path("configs/nasa-28t.toml");
    let file = file.to_str().expect("UTF-8 path");
    let args = ["simulate", "--config", file, "--relief", "none", "--torque", "400lbin", "--speed", "4875rpm"];
    let args = [&args[..], &["--friction", "coulomb", "--mu", "0.04", "--json"]].concat();
    run_gearopt(&bin, &args);
    bencher.bench_local(|| run_gearopt(&bin, &args));
}

/// The floor of every process: `gearopt --version` (dynamic loader, clap, exit).
#[divan::bench(sample_count = 30)]
fn version_process(bencher: divan::Bencher) {
    let Some(bin) = gearopt_binary() else {
        eprintln!("version_process: gearopt binary not found; skipped");
        return;
    };
    bencher.bench_local(|| run_gearopt(&bin, &["--version"]));
}
