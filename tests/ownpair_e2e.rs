//! Issue 26 items 1, 2, 4 and 9: a gear engineer's own pair end to end, through the binary.
//!
//! The m = 4 mm, z = 21/37, 20°, b = 30 mm pair at 300 N·m and 3000 rpm is written by
//! `gearopt init config` (and its objective by `init objective --config`), then run through
//! `geometry`, `static`, `simulate`, `optimize`, and `diagnose` of an export of it. Each
//! result is checked against a number computed here independently of gearopt:
//! - the transverse contact ratio against the closed form of ISO 21771 (standard
//!   diameters d_a = m (z + 2), a = m (z₁ + z₂)/2, α_w = α);
//! - the mean mesh stiffness against ISO 6336-1's c_γα·b = c′ (0.75 ε_α + 0.25) b, within 15 %;
//! - the mean LOA pinion bearing force against W = T/r_b, within 1 %;
//! - the optimum inside its objective's bounds.
//!
//! No output names NASA, and no console line or report text holds `NaN`, `inf`, a Debug
//! struct (`{ `) or `rad/s` (the last test also scans every committed report).

use std::path::Path;
use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_gearopt");

/// Runs gearopt in `dir`: (exit code, stdout, stderr).
fn run(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let out = Command::new(BIN).args(args).current_dir(dir).output().expect("run gearopt");
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (out.status.code().expect("no signal"), text(&out.stdout), text(&out.stderr))
}

/// The words a user must never read: not a number, an infinity, a Debug struct, rad/s.
fn bad_words(text: &str) -> Vec<String> {
    let mut found = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let inf = line
            .match_indices("inf")
            .any(|(k, _)| !line[..k].ends_with(|c: char| c.is_alphanumeric()) && !line[k + 3..].starts_with(|c: char| c.is_alphanumeric()));
        if line.contains("NaN") || inf || line.contains("{ ") || line.contains("rad/s") {
            found.push(format!("line {}: {line}", i + 1));
        }
    }
    found
}

/// Every text file (md, csv, json, toml) under `dir`, with its path.
fn texts(dir: &Path) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let Ok(rd) = std::fs::read_dir(dir) else { return out };
    for e in rd.flatten() {
        let p = e.path();
        if p.is_dir() {
            out.extend(texts(&p));
        } else if matches!(p.extension().and_then(|x| x.to_str()), Some("md" | "csv" | "json" | "toml" | "svg" | "html")) {
            out.push((p.display().to_string(), std::fs::read_to_string(&p).unwrap_or_default()));
        }
    }
    out
}

struct Outputs {
    /// (what, text) of every console output and written text file.
    all: Vec<(String, String)>,
}

impl Outputs {
    fn console(&mut self, what: &str, (code, out, err): (i32, String, String), want: i32) -> String {
        assert_eq!(code, want, "{what}: exit {code}\n{out}\n{err}");
        self.all.push((format!("{what} (stdout)"), out.clone()));
        self.all.push((format!("{what} (stderr)"), err));
        out
    }
}

#[test]
fn the_m4_pair_written_by_init_runs_end_to_end_and_is_plausible() {
    let tmp = tempfile::tempdir().unwrap();
    let w = tmp.path();
    let mut o = Outputs { all: vec![] };
    let init = ["init", "config", "m4.toml", "--module", "4mm", "--teeth", "21,37", "--pressure-angle", "20deg", "--face-width", "30mm"];
    o.console("init config", run(w, &[&init[..], &["--torque", "300Nm", "--speed", "3000rpm"]].concat()), 0);
    let cfg = std::fs::read_to_string(w.join("m4.toml")).unwrap();
    assert!(cfg.contains("outside_diameter = \"92 mm\"") && cfg.contains("outside_diameter = \"156 mm\""), "{cfg}");
    assert!(cfg.matches("ASSUMPTION").count() >= 8, "every value not given is marked: {cfg}");

    // geometry: ε against ISO 21771's closed form, mean mesh stiffness against ISO 6336-1
    let js = o.console("geometry --json", run(w, &["geometry", "--config", "m4.toml", "--json"]), 0);
    let g: serde_json::Value = serde_json::from_str(&js).unwrap();
    let (m, z1, z2, a) = (4e-3, 21.0, 37.0, 20f64.to_radians());
    let (ra1, ra2, rb1, rb2) = (m * (z1 + 2.0) / 2.0, m * (z2 + 2.0) / 2.0, m * z1 / 2.0 * a.cos(), m * z2 / 2.0 * a.cos());
    let aw = m * (z1 + z2) / 2.0;
    let eps = ((ra1 * ra1 - rb1 * rb1).sqrt() + (ra2 * ra2 - rb2 * rb2).sqrt() - aw * a.sin()) / (std::f64::consts::PI * m * a.cos());
    let eps_g = g["contact_ratio"].as_f64().unwrap();
    assert!((eps_g - eps).abs() < 1e-9, "ε {eps_g} vs closed form {eps}");
    let k_mean = g["mesh_stiffness_mean_N_per_m"].as_f64().unwrap();
    let k_iso = g["iso6336_mesh_stiffness_N_per_m"].as_f64().unwrap();
    let c_prime_b = g["iso6336_single_stiffness_N_per_m"].as_f64().unwrap();
    assert!((k_iso - c_prime_b * (0.75 * eps + 0.25)).abs() < 1e-6 * k_iso, "c_γα b = c′b (0.75 ε + 0.25)");
    assert!((k_mean / k_iso - 1.0).abs() < 0.15, "mean mesh stiffness {k_mean:.4e} vs ISO 6336-1 {k_iso:.4e} N/m");
    assert!(g["mesh_period_s"].as_f64().is_some_and(|t| (t - 60.0 / 3000.0 / 21.0).abs() < 1e-12), "{}", g["mesh_period_s"]);
    let text = o.console("geometry", run(w, &["geometry", "--config", "m4.toml"]), 0);
    assert!(text.contains("mean mesh stiffness") && text.contains("N/(mm·µm)") && text.contains("3000 rpm"), "{text}");

    // static: the table and its report
    let text = o.console("static", run(w, &["static", "--config", "m4.toml", "--out", "st"]), 0);
    // the table's fourth column is the min p-p STE: never a 0.000 "minimum" at no load
    assert!(!text.lines().any(|l| l.split_whitespace().nth(3) == Some("0.000")), "no min p-p STE at 0 N·m: {text}");
    let fig5 = std::fs::read_to_string(w.join("st/fig05-ste-at-loads-long.svg")).unwrap();
    assert!(fig5.contains("300 N·m") && !fig5.contains("lb-in") && !fig5.contains("491 N·m"), "SI loads inside the range");

    // simulate: the mean LOA bearing force carries the whole mesh load W = T/r_b
    let js = o.console("simulate", run(w, &["simulate", "--config", "m4.toml", "--relief", "long", "--json"]), 0);
    let s: serde_json::Value = serde_json::from_str(&js).unwrap();
    let w_load = 300.0 / rb1;
    let f_mean = s["bearing_loa_mean_N"].as_f64().unwrap();
    assert!((f_mean / w_load - 1.0).abs() < 0.01, "mean bearing force {f_mean:.1} N vs T/r_b {w_load:.1} N");
    o.console("simulate text", run(w, &["simulate", "--config", "m4.toml", "--relief", "long"]), 0);

    // optimize: the objective of this config, a short search; the optimum inside its bounds
    o.console("init objective", run(w, &["init", "objective", "o.toml", "--config", "m4.toml"]), 0);
    let obj = std::fs::read_to_string(w.join("o.toml")).unwrap();
    assert!(obj.contains("\"100 %\"") && obj.contains("speeds = [\"3000 rpm\"]") && !obj.contains("lbin"), "{obj}");
    let quick =
        obj.replace("grid = 11", "grid = 5").replace("starts = 2", "starts = 1").replace("local_iterations = 60", "local_iterations = 15");
    std::fs::write(w.join("oq.toml"), quick).unwrap();
    let text = o.console("optimize", run(w, &["optimize", "--config", "m4.toml", "--objective", "oq.toml", "--out", "opt"]), 0);
    assert!(text.contains("Recommended"), "{text}");
    let sum: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(w.join("opt/summary.json")).unwrap()).unwrap();
    let bounds = |key: &str| -> (f64, f64) {
        let line = obj.lines().find(|l| l.starts_with(key)).unwrap();
        let v: Vec<f64> = line.split('"').skip(1).step_by(2).map(|q| q.split_whitespace().next().unwrap().parse().unwrap()).collect();
        (v[0], v[1])
    };
    let ((a0, a1), (l0, l1)) = (bounds("amount = "), bounds("length = "));
    for gear in ["pinion", "gear"] {
        let (amount, length) =
            (sum["optimum"][gear]["amount_m"].as_f64().unwrap() * 1e6, sum["optimum"][gear]["length_m"].as_f64().unwrap() * 1e3);
        assert!(
            amount >= a0 && amount <= a1 && length >= l0 && length <= l1,
            "{gear}: {amount} µm over {length} mm outside {a0}…{a1} µm × {l0}…{l1} mm"
        );
    }
    assert!(w.join("opt/profile-chart.png").is_file());
    // the masses and inertias the config leaves out are listed as assumed in every output
    let assumed = |v: &serde_json::Value| -> Vec<String> {
        v["assumed"].as_array().map(|a| a.iter().filter_map(|x| x.as_str().map(str::to_string)).collect()).unwrap_or_default()
    };
    let keys = ["pinion.mass", "pinion.inertia", "gear.mass", "gear.inertia"];
    let st: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(w.join("st/summary.json")).unwrap()).unwrap();
    for (what, list) in [("optimize summary.json", assumed(&sum)), ("static summary.json", assumed(&st)), ("simulate --json", assumed(&s))]
    {
        assert!(keys.iter().all(|k| list.iter().any(|a| a.starts_with(&format!("{k} = ")))), "{what}: {list:?}");
    }
    let page = std::fs::read_to_string(w.join("opt/report.md")).unwrap();
    assert!(page.contains("## Assumed values") && keys.iter().all(|k| page.contains(&format!("| {k} |"))), "optimize report page: {page}");
    assert!(text.contains("assumed: pinion.mass = "), "optimize console: {text}");

    // diagnose of an export of the pair: the hidden friction law is read back
    let export = ["simulate", "--config", "m4.toml", "--relief", "long", "--export-measurement", "ds", "--export-cycles", "16"];
    o.console("simulate --export-measurement", run(w, &export), 0);
    let text = o.console("diagnose", run(w, &["diagnose", "ds", "--config", "m4.toml", "--out", "dg"]), 0);
    assert!(text.contains("calibration") && text.contains("coulomb"), "{text}");
    let page = std::fs::read_to_string(w.join("dg/report.md")).unwrap();
    assert!(page.contains("## Assumed values") && page.contains("| gear.inertia |"), "diagnose report page: {page}");

    for d in ["st", "opt", "dg", "ds"] {
        o.all.extend(texts(&w.join(d)));
    }
    o.all.push(("m4.toml".into(), cfg));
    o.all.push(("o.toml".into(), obj));
    for (what, text) in &o.all {
        assert!(!text.contains("NASA") && !text.contains("nasa"), "{what} names the NASA pair");
        // the plain-text outputs: console and report pages (not the SVG/HTML markup or CSS)
        if !what.ends_with(".svg") && !what.ends_with(".html") && !what.ends_with(".json") && !what.ends_with(".csv") {
            let bad = bad_words(text);
            assert!(bad.is_empty(), "{what}: {bad:#?}");
        }
    }
}

#[test]
fn init_refuses_a_pair_it_cannot_make_naming_the_flag() {
    let tmp = tempfile::tempdir().unwrap();
    let w = tmp.path();
    let base = ["init", "config", "p.toml", "--module", "4mm", "--pressure-angle", "20deg", "--face-width", "30mm"];
    for (extra, flag) in [
        (vec!["--teeth", "21"], "--teeth"),
        (vec!["--teeth", "21,x"], "--teeth"),
        (vec!["--teeth", "3,37"], "teeth"),
        (vec!["--teeth", "21,37", "--torque", "1e6Nm"], "--torque"),
        (vec!["--teeth", "21,37", "--speed", "1e7rpm"], "--speed"),
    ] {
        let (code, _, err) = run(w, &[&base[..], &extra].concat());
        assert!(code == 2 && err.contains(flag), "{extra:?}: {err}");
        assert!(!w.join("p.toml").exists(), "{extra:?}: nothing written");
        assert!(bad_words(&err).is_empty(), "{err}");
    }
    // a US file of the same pair: inches and lb-in, the same geometry
    let (code, _, err) = run(w, &[&base[..], &["--teeth", "21,37", "--units", "us"]].concat());
    assert_eq!(code, 0, "{err}");
    let text = std::fs::read_to_string(w.join("p.toml")).unwrap();
    assert!(text.contains("diametral_pitch = \"6.35 1/in\"") && text.contains("lbin") && !text.contains(" mm\""), "{text}");
    let (code, out, err) = run(w, &["geometry", "--config", "p.toml"]);
    assert!(code == 0 && out.contains("contact ratio 1.6336"), "{out}{err}");
}

#[test]
fn no_committed_report_text_holds_nan_inf_debug_output_or_rad_s() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("reports");
    let pages: Vec<_> = texts(&root).into_iter().filter(|(p, _)| p.ends_with(".md")).collect();
    assert!(pages.len() >= 5, "{} report pages", pages.len());
    for (what, text) in pages {
        let bad = bad_words(&text);
        assert!(bad.is_empty(), "{what}: {bad:#?}");
    }
    // and the scanner finds what it looks for
    assert_eq!(bad_words("J 1.27 vs NaN\nstatus Unstable { max_multiplier: 1.26 }\n3.2 rad/s\nx = inf\ninfo").len(), 4);
}

#[test]
fn the_small_traps_are_fixed() {
    let tmp = tempfile::tempdir().unwrap();
    let w = tmp.path();
    let init = ["init", "config", "m4.toml", "--module", "4mm", "--teeth", "21,37", "--pressure-angle", "20deg", "--face-width", "30mm"];
    assert_eq!(run(w, &[&init[..], &["--torque", "300Nm", "--speed", "50Hz"]].concat()).0, 0, "a speed in Hz");
    let cfg = std::fs::read_to_string(w.join("m4.toml")).unwrap();
    assert!(cfg.contains("speed = \"3000 rpm\""), "50 Hz = 3000 rpm: {cfg}");
    // teeth = 21.0 is 21 teeth; 21.5 is refused, naming the key and its line
    std::fs::write(w.join("f.toml"), cfg.replace("teeth = 21\n", "teeth = 21.0\n")).unwrap();
    let (code, out, err) = run(w, &["geometry", "--config", "f.toml"]);
    assert!(code == 0 && out.contains("contact ratio 1.6336"), "{out}{err}");
    std::fs::write(w.join("h.toml"), cfg.replace("teeth = 21\n", "teeth = 21.5\n")).unwrap();
    let (code, _, err) = run(w, &["geometry", "--config", "h.toml"]);
    assert!(code == 2 && err.contains("pinion.teeth") && err.contains("line "), "{err}");
    // "206 Gpa": did you mean GPa
    std::fs::write(w.join("g.toml"), cfg.replace("\"206 GPa\"", "\"206 Gpa\"")).unwrap();
    let (code, _, err) = run(w, &["geometry", "--config", "g.toml"]);
    assert!(code == 2 && err.contains("material.youngs_modulus") && err.contains("did you mean `GPa`"), "{err}");
    // --out on an existing file: refused with and without --force, and no "pass --force" hint
    std::fs::write(w.join("afile"), "mine").unwrap();
    for force in [false, true] {
        let args =
            [&["static", "--config", "m4.toml", "--relief", "none", "--out", "afile"][..], if force { &["--force"][..] } else { &[][..] }]
                .concat();
        let (code, _, err) = run(w, &args);
        assert!(code == 2 && err.contains("not a folder") && !err.contains("pass --force"), "force {force}: {err}");
        assert_eq!(std::fs::read_to_string(w.join("afile")).unwrap(), "mine");
    }
    // an exported dataset records the speed as typed, not 2999.9999999999995
    let export = ["simulate", "--config", "m4.toml", "--relief", "long", "--export-measurement", "ds", "--export-cycles", "8"];
    let (code, _, err) = run(w, &export);
    assert_eq!(code, 0, "{err}");
    let ds = std::fs::read_to_string(w.join("ds/dataset.toml")).unwrap();
    let line = ds.lines().find(|l| l.starts_with("pinion_speed_rpm")).expect("pinion_speed_rpm");
    let rpm: f64 = line.split('=').nth(1).unwrap().trim().parse().unwrap();
    assert!(rpm == 3000.0 && line.len() <= "pinion_speed_rpm = 3000.0".len(), "{line}");
}
