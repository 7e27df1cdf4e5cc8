//! Extended (corner) contact in the dynamics (issue 24 item 3; docs/contact.md §1,
//! module docs of `gearopt::dynamics`).
//!
//! - `extent = "path"`: every output of a steady state is byte-identical to the dynamics
//!   before extended contact entered it (a golden written by the code of main b25ed59).

use gearopt::config::Config;
use gearopt::dynamics::{DynamicSettings, Formulation, OperatingPoint};
use gearopt::geometry::relief::Classical;
use gearopt::model::PairModel;
use gearopt::study::{FrictionChoice, Problem};
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A shipped config, with `[contact] extent = "{extent}"` appended when given.
fn config(name: &str, extent: Option<&str>) -> Config {
    let path = root().join("configs").join(name);
    let mut text = std::fs::read_to_string(&path).expect("config");
    if let Some(e) = extent {
        text.push_str(&format!("\n[contact]\nextent = \"{e}\"\n"));
    }
    Config::from_str(&text, &path).expect("valid config")
}

/// The short runs of the golden: (label, config, design, formulation), at the config's
/// operating point (400 lb-in, 4875 rpm) with its friction law.
const GOLDEN_CASES: [(&str, &str, Classical, Formulation); 4] = [
    ("nasa-28t involute linear", "nasa-28t.toml", Classical::None, Formulation::Linear),
    ("nasa-28t long separation", "nasa-28t.toml", Classical::Long, Formulation::Separation),
    ("nasa-28t-rig involute separation", "nasa-28t-rig.toml", Classical::None, Formulation::Separation),
    ("nasa-28t-rig long linear", "nasa-28t-rig.toml", Classical::Long, Formulation::Linear),
];

/// The JSON of one short steady state (32 samples per mesh period, 2 periods).
fn short_run_json(cfg: Config, design: Classical, formulation: Formulation) -> String {
    let model = PairModel::new(cfg, None).expect("model");
    let design = model.classical(design);
    let c = &model.config;
    let op = OperatingPoint { torque_nm: c.operating.torque_nm.expect("torque"), speed_rad_s: c.operating.speed_rad_s.expect("speed") };
    let settings = DynamicSettings { steps_per_cycle: 32, samples_per_mode_period: 0, formulation, ..DynamicSettings::default() };
    let problem = Problem::with_choice(model, &FrictionChoice::default(), settings).expect("friction");
    let sol = problem.simulate(&design, &op).expect("valid");
    serde_json::to_string(&sol).expect("json")
}

fn golden_path() -> PathBuf {
    root().join("tests/data/extended-dynamics/path-golden.json")
}

/// `extent = "path"` (the shipped configs, which have no `[contact]`): the serialised
/// steady states are byte-identical to the golden written before extended contact
/// entered the dynamics. `GEAROPT_BLESS=1` rewrites the golden (only ever from the
/// code the golden is meant to freeze).
#[test]
fn path_extent_outputs_are_byte_identical_to_the_golden() {
    let mut out = String::from("{\n");
    for (i, (label, name, design, formulation)) in GOLDEN_CASES.iter().enumerate() {
        let json = short_run_json(config(name, None), *design, *formulation);
        out.push_str(&format!("{:?}: {json}{}\n", label, if i + 1 < GOLDEN_CASES.len() { "," } else { "" }));
    }
    out.push_str("}\n");
    let path = golden_path();
    if std::env::var("GEAROPT_BLESS").is_ok_and(|v| v == "1") {
        std::fs::write(&path, &out).expect("write golden");
        return;
    }
    let golden = std::fs::read_to_string(&path).expect("golden");
    let (a, b): (Vec<&str>, Vec<&str>) = (golden.lines().collect(), out.lines().collect());
    assert_eq!(a.len(), b.len(), "number of cases");
    for (x, y) in a.iter().zip(&b) {
        assert!(x == y, "differs from the golden: {}", &y[..y.len().min(80)]);
    }
}
