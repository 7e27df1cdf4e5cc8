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
