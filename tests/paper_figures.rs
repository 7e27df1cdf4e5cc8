//! The reusable dynamic figure functions of `gearopt::paper::figures`.

use gearopt::analysis::PairModel;
use gearopt::dynamics::friction::FrictionModel;
use gearopt::dynamics::{simulate, sweep_metrics, DynamicSettings, OperatingPoint, SweepCase};
use gearopt::geometry::relief::Classical;
use gearopt::metrics::DynamicMetrics;
use gearopt::paper::figures::{metrics_or_nan, write_simulation_figures, write_sweep_figures, SweepCurve, Units};
use gearopt::units::us::NM_PER_LBIN;
use std::path::Path;

fn check_pair(dir: &Path, stem: &str) {
    let svg = std::fs::read_to_string(dir.join(format!("{stem}.svg"))).expect("svg");
    let doc = roxmltree::Document::parse(&svg).expect("svg parses");
    let w: u32 = doc.root_element().attribute("width").and_then(|v| v.parse().ok()).expect("width");
    let h: u32 = doc.root_element().attribute("height").and_then(|v| v.parse().ok()).expect("height");
    let img = image::open(dir.join(format!("{stem}.png"))).expect("png decodes");
    assert_eq!((img.width(), img.height()), (w, h), "{stem}");
}

#[test]
fn simulation_and_sweep_figures() {
    let m = PairModel::load(Path::new("configs/nasa-28t.toml"), None).expect("config");
    let pair = m.pair().clone();
    let rig = m.config.rig.clone();
    let fr = FrictionModel::from_name("coulomb", 0.04, 5000.0, None).expect("friction");
    let st = DynamicSettings { steps_per_cycle: 64, ..DynamicSettings::default() };
    let designs = [m.classical(Classical::None), m.classical(Classical::Long)];
    let t = 400.0 * NM_PER_LBIN;
    let op = OperatingPoint { torque_nm: t, speed_rad_s: m.config.operating.speed_rad_s };
    let sols: Vec<_> = designs.iter().map(|d| simulate(&pair, &rig, &m.mesh_profile(d, t), &fr, &op, &st).expect("simulate")).collect();
    let tmp = tempfile::tempdir().expect("tempdir");
    for units in [Units::Us, Units::Si] {
        let dir = tmp.path().join(format!("{units:?}"));
        std::fs::create_dir_all(&dir).expect("mkdir");
        let runs: Vec<(&str, &_)> = vec![("involute", &sols[0]), ("long", &sols[1])];
        let files = write_simulation_figures(&dir, &runs, units, "400 lb-in").expect("simulation figures");
        assert_eq!(files.len(), 4);
        for stem in ["fig09-tooth-loads", "fig10-dte-bearing-forces"] {
            check_pair(&dir, stem);
        }
        // a sweep with one failed point (NaN metrics) still draws
        let torques: Vec<f64> = [200.0, 400.0, 600.0].iter().map(|x| x * NM_PER_LBIN).collect();
        let profiles: Vec<_> = torques.iter().map(|&tq| m.mesh_profile(&designs[1], tq)).collect();
        let cases: Vec<SweepCase> = profiles
            .iter()
            .zip(&torques)
            .map(|(p, &tq)| SweepCase { mesh: p, op: OperatingPoint { torque_nm: tq, speed_rad_s: op.speed_rad_s } })
            .collect();
        let pts = sweep_metrics(&pair, &rig, &fr, &cases, &st, None);
        let mut long = metrics_or_nan(&pts);
        assert_eq!(long.len(), 3);
        long[1] = DynamicMetrics::nan();
        let inv = vec![sols[0].metrics.clone(); 3];
        let curves = [SweepCurve { name: "involute", metrics: &inv }, SweepCurve { name: "long", metrics: &long }];
        let files = write_sweep_figures(&dir, &torques, &curves, units, "4875 rpm").expect("sweep figures");
        assert_eq!(files.len(), 14);
        for stem in [
            "fig11-normal-load-pp",
            "fig12-friction-pp",
            "fig13-bearing-loa-pp",
            "fig14-bearing-oloa-pp",
            "fig15-oloa-over-loa",
            "fig16-force-ratios",
            "sweep-dte-pp",
        ] {
            check_pair(&dir, stem);
        }
    }
}

#[test]
fn empty_inputs_do_not_panic() {
    let tmp = tempfile::tempdir().expect("tempdir");
    let files = write_simulation_figures(tmp.path(), &[], Units::Us, "").expect("no runs");
    assert_eq!(files.len(), 4);
    let files = write_sweep_figures(tmp.path(), &[], &[], Units::Si, "").expect("no curves");
    assert_eq!(files.len(), 14);
}
