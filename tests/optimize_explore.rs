//! Exploration (ignored): prints the NASA optima and writes the optimizer reports to
//! /tmp/opt-reports. Optimizer throughput is measured by `cargo bench --bench optimize`.
use gearopt::analysis::PairModel;
use gearopt::objective::{Evaluator, ObjectiveSpec};
use gearopt::optimize::{optimize, summarize};
use std::path::Path;

#[test]
#[ignore]
fn explore_nasa_optima() {
    let model = PairModel::load(Path::new("configs/nasa-28t.toml"), None).unwrap();
    let p = model.pair();
    println!(
        "Z = {} mm, pb = {} mm, L_long = {} mm, s_p = {}",
        p.path_length_m * 1e3,
        p.base_pitch_m * 1e3,
        (p.path_length_m - p.base_pitch_m) * 1e3,
        p.s_p() * 1e3
    );
    for name in ["ste-only", "balanced", "oloa-focused", "robust"] {
        let spec = ObjectiveSpec::load(Path::new(&format!("objectives/{name}.toml"))).unwrap();
        let t0 = std::time::Instant::now();
        let ev = Evaluator::new(&model, &spec, true).unwrap();
        let r = optimize(&ev, &());
        let dt = t0.elapsed().as_secs_f64();
        let (s, _) = summarize(&ev, &r);
        println!("== {name}: {} evals in {dt:.2} s ({:.1}/s)", r.records.len(), r.records.len() as f64 / dt);
        println!("{}", serde_json::to_string_pretty(&s.optimum).unwrap());
        for d in &s.designs {
            println!(
                "{:8} J={:.4} worst={:.4} loa={:.1} oloa={:.1} ste={:.3}um ste_peak={:.3}um {}",
                d.design.name,
                d.objective,
                d.worst_objective,
                d.means_si["loa_pp"],
                d.means_si["oloa_pp"],
                d.means_si["ste_pp"] * 1e6,
                d.ste_pp_at_peak_m * 1e6,
                d.status
            );
        }
        println!("{}", s.recommendation);
    }
}

#[test]
#[ignore]
fn explore_write_reports() {
    for name in ["balanced", "ste-only", "oloa-focused", "robust"] {
        let t0 = std::time::Instant::now();
        let s = gearopt::optimize::run_job(
            &gearopt::optimize::OptimizeJob {
                config: "configs/nasa-28t.toml".into(),
                stiffness_table: None,
                objective: format!("objectives/{name}.toml").into(),
                out: Some(format!("/tmp/opt-reports/{name}").into()),
                force: true,
            },
            &(),
        )
        .unwrap();
        println!("{name}: {} evaluations, {:.2} s total incl. report; J = {:.4}", s.evaluations, t0.elapsed().as_secs_f64(), s.objective);
    }
}
