//! A pair is its geometry, not the units of the file it was written in: the NASA pair in
//! inches and the same pair in millimetres (every length × 25.4) are one pair for diagnose
//! and `--append` (issue 26), while each keeps its own display units.

use gearopt::config::Config;
use gearopt::units::DisplayUnits;
use std::path::Path;

fn nasa_text() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/nasa-28t.toml")).unwrap()
}

/// Every `"X in"` length of the text rewritten as `"25.4·X mm"`.
fn in_mm(text: &str) -> String {
    let re_in = |line: &str| -> String {
        let Some(start) = line.find('"') else { return line.to_string() };
        let Some(len) = line[start + 1..].find('"') else { return line.to_string() };
        let quoted = &line[start + 1..start + 1 + len];
        match quoted.strip_suffix(" in").and_then(|v| v.parse::<f64>().ok()) {
            Some(v) => format!("{}\"{} mm\"{}", &line[..start], v * 25.4, &line[start + len + 2..]),
            None => line.to_string(),
        }
    };
    text.lines().map(re_in).collect::<Vec<_>>().join("\n")
}

#[test]
fn the_same_pair_in_inches_and_in_millimetres_is_one_pair() {
    let us = Config::from_str(&nasa_text(), Path::new("nasa-in.toml")).unwrap();
    let mm_text = in_mm(&nasa_text());
    assert!(mm_text.contains("center_distance = \"88.") && !mm_text.contains(" in\""), "{mm_text}");
    let si = Config::from_str(&mm_text, Path::new("nasa-mm.toml")).unwrap();
    assert_eq!(us.pair.display_units, DisplayUnits::Us);
    assert_eq!(si.pair.display_units, DisplayUnits::Si);
    assert_eq!(us.pair, si.pair, "one geometry in two unit systems");
    // a different geometry is still a different pair
    let wider =
        Config::from_str(&nasa_text().replace("face_width = \"0.25 in\"", "face_width = \"0.26 in\""), Path::new("w.toml")).unwrap();
    assert_ne!(us.pair, wider.pair);
}

fn console(args: &[&str]) -> String {
    let out =
        std::process::Command::new(env!("CARGO_BIN_EXE_gearopt")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn console_text_follows_the_units_of_the_config() {
    // a US config (inches): lb-in, lb and µin first, SI after each value
    let us = console(&["simulate", "--config", "configs/nasa-28t.toml", "--relief", "long"]);
    assert!(us.contains("400.0 lb-in (45.2 N·m)") && us.contains(" lb (") && us.contains(" µin ("), "{us}");
    let st = console(&["static", "--config", "configs/nasa-28t.toml"]);
    assert!(st.contains("at torque lb-in") && st.contains("amount µin") && st.contains("1 lb-in = 0.1130 N·m"), "{st}");
    // an SI config: N·m, N and µm only
    let si = console(&["simulate", "--config", "configs/m4-z21-37.toml", "--relief", "long"]);
    assert!(si.contains(" N·m,") && si.contains(" µm") && !si.contains("lb") && !si.contains("µin"), "{si}");
}

/// A committed objective with a short search (the text, not the optimum, is tested).
fn quick(name: &str, dir: &Path) -> std::path::PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let obj = std::fs::read_to_string(root.join("objectives").join(name)).unwrap();
    let short = |line: &str| match line.split_once(" = ").map(|(k, _)| k) {
        Some("grid") => "grid = 5".to_string(),
        Some("starts") => "starts = 1".to_string(),
        Some("local_iterations") => "local_iterations = 10".to_string(),
        _ => line.to_string(),
    };
    let quick: String = obj.lines().map(short).collect::<Vec<_>>().join("\n");
    assert!(quick.contains("grid = 5") && quick.contains("local_iterations = 10"), "{quick}");
    let path = dir.join(name);
    std::fs::write(&path, quick).unwrap();
    path
}

fn report(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

#[test]
fn optimizer_and_friction_sensitivity_text_follow_the_units_of_the_config() {
    let tmp = tempfile::tempdir().unwrap();
    let obj = quick("balanced.toml", tmp.path());
    let (o, out) = (obj.to_str().unwrap(), tmp.path().join("opt"));
    // a US config: relief in µin and in, forces in lb and torques in lb-in, SI after each
    let us = console(&["optimize", "--config", "configs/nasa-28t.toml", "--objective", o, "--out", out.to_str().unwrap()]);
    for want in [" µin (", " in (", " lb (", " lb-in ("] {
        assert!(us.contains(want), "optimize console of a US config lacks {want:?}: {us}");
    }
    assert!(!us.contains(" µm over") && !us.contains(" mm of roll length"), "a bare SI relief in the US text: {us}");
    let page = report(&out, "report.md");
    for want in ["amount at tip (µin)", "roll length (in)", "mean p-p LOA (lb)", "Design box: amount 0.0–1968.5 µin (0.00–50.00 µm)"]
    {
        assert!(page.contains(want), "optimize report of a US config lacks {want:?}");
    }
    let svg = report(&out, "vs_torque.svg");
    assert!(svg.contains("pinion torque (lb-in)") && svg.contains("p-p F_LOA (lb)") && svg.contains("p-p STE (µin)"), "vs_torque axes");
    // the data files stay SI whatever the config's units
    let sum: serde_json::Value = serde_json::from_str(&report(&out, "summary.json")).unwrap();
    assert_eq!(sum["display_units"], "us");
    let a = sum["optimum"]["pinion"]["amount_m"].as_f64().unwrap();
    assert!(a > 0.0 && a <= 50e-6, "amount_m in metres: {a}");

    let sens = tmp.path().join("sens");
    let text = console(&[
        "friction-sensitivity",
        "--config",
        "configs/nasa-28t.toml",
        "--objective",
        o,
        "--mu",
        "0,0.04",
        "--out",
        sens.to_str().unwrap(),
    ]);
    assert!(text.contains(" µin (") && text.contains(" in (") && text.contains("W_d = ") && text.contains(" lb ("), "{text}");
    let page = report(&sens, "index.md");
    assert!(page.contains("optimum amount (µin)") && page.contains("Friction moves the best relief from "), "{page}");

    // an SI config: µm, mm and N only
    let si = console(&[
        "optimize",
        "--config",
        "configs/m4-z21-37.toml",
        "--objective",
        quick("m4-z21-37.toml", tmp.path()).to_str().unwrap(),
        "--out",
        tmp.path().join("si").to_str().unwrap(),
    ]);
    assert!(si.contains(" µm over ") && !si.contains("µin") && !si.contains(" lb"), "{si}");
    let page = report(&tmp.path().join("si"), "report.md");
    assert!(page.contains("amount at tip (µm)") && !page.contains("µin") && !page.contains(" lb ("), "SI report page");
}
