//! Issue 11 item 8: the figures a reader can use, checked from the figure data (not
//! pixels): the optimizer's landscape from all evaluations and its separate-coupling
//! slices, readable convergence ticks, a duty-cycle speed set weighted, and the diagnose
//! overlays (2–3 mesh cycles plus a zoom, in µm) and residual spectra (shaft orders, mesh
//! orders marked).

use gearopt::dynamics::DynamicSettings;
use gearopt::model::PairModel;
use gearopt::objective::{Evaluator, ObjectiveSpec};
use gearopt::optimize::{self, interpolated_landscape, speed_weighted, LANDSCAPE_CELLS};
use gearopt::report::Figure;
use gearopt::study::{self, Analysis, FrictionChoice, OperatingGrid, Problem};
use std::path::Path;

fn nasa() -> PairModel {
    PairModel::load(Path::new("configs/nasa-28t.toml"), None).expect("nasa config")
}

/// A cheap static objective (p-p STE at one load) with a small optimizer.
fn objective(coupling: &str) -> ObjectiveSpec {
    let text = format!(
        "name = \"t\"\n[terms.ste_pp]\nweight = 1.0\n[load]\ntorques = [\"550 lbin\"]\n[friction]\nmodel = \"coulomb\"\nmu = 0.04\n\
         [design]\ncoupling = \"{coupling}\"\namount = [\"0 um\", \"40 um\"]\nlength = [\"0.5 mm\", \"7 mm\"]\n\
         [optimizer]\ngrid = 5\nstarts = 1\nlocal_iterations = 15\n"
    );
    ObjectiveSpec::from_str(&text, Path::new("t.toml")).expect("objective")
}

#[test]
fn natural_neighbour_landscape_reproduces_a_plane_and_greys_infeasible_regions() {
    // Sibson interpolation has linear precision: a plane J = 1 + 2a/a_max + 3l/l_max over
    // scattered sites is reproduced exactly inside their hull.
    let (a, l) = ((0.0, 50e-6), (0.5e-3, 7e-3));
    let plane = |x: f64, y: f64| 1.0 + 2.0 * x / a.1 + 3.0 * (y - l.0) / (l.1 - l.0);
    let mut pts = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            let (x, y) = (a.0 + (a.1 - a.0) * i as f64 / 4.0, l.0 + (l.1 - l.0) * j as f64 / 4.0);
            pts.push((x, y, plane(x, y)));
        }
    }
    // scattered (Nelder–Mead-like) points near one corner
    for k in 0..20 {
        let (x, y) = (a.1 * (0.2 + 0.01 * k as f64), l.0 + (l.1 - l.0) * (0.7 + 0.005 * (k % 7) as f64));
        pts.push((x, y, plane(x, y)));
    }
    let (xs, ys, z) = interpolated_landscape(&pts, a, l);
    assert_eq!((xs.len(), ys.len(), z.len()), (LANDSCAPE_CELLS, LANDSCAPE_CELLS, LANDSCAPE_CELLS));
    // finer than the optimizer's 13 × 13 grid: more than 5 cells per grid step
    let step = (xs[1] - xs[0]) * 1e-6;
    assert!(step < (a.1 - a.0) / 12.0 / 5.0, "{step}");
    let mut worst: f64 = 0.0;
    for (il, row) in z.iter().enumerate() {
        for (ia, &v) in row.iter().enumerate() {
            let want = plane(xs[ia] * 1e-6, ys[il] * 1e-3);
            worst = worst.max((v - want).abs());
        }
    }
    // to 1e-8: the cells on the bounds are sampled 1e-9 of the box inside the hull
    assert!(worst < 1e-8, "plane reproduced to {worst:e}");
    // one infeasible site: the cells nearest to it are grey, the others are not
    pts[12].2 = f64::NAN; // the centre of the 5 × 5 grid
    let (_, _, z) = interpolated_landscape(&pts, a, l);
    let c = LANDSCAPE_CELLS / 2;
    assert!(z[c][c].is_nan(), "the cell at the infeasible site is grey");
    assert!(z[0][0].is_finite() && z[LANDSCAPE_CELLS - 1][LANDSCAPE_CELLS - 1].is_finite());
    let grey = z.iter().flatten().filter(|v| v.is_nan()).count() as f64 / (LANDSCAPE_CELLS * LANDSCAPE_CELLS) as f64;
    assert!(grey > 0.01 && grey < 0.1, "grey fraction {grey}: about the infeasible site's Voronoi cell (1/16 of the box)");
}

#[test]
fn the_landscape_uses_every_evaluation_and_the_convergence_plot_has_readable_ticks() {
    let model = nasa();
    let ev = Evaluator::new(&model, &objective("together"), false).expect("evaluator");
    let result = optimize::optimize(&ev, &());
    let designs = vec![ev.design("optimum", &result.best().x)];
    let figs = optimize::landscape(&ev, &result, &designs);
    assert_eq!(figs.len(), 1);
    let Figure::Heat(h) = &figs[0].0 else { panic!("a heat map") };
    assert_eq!(figs[0].1, "landscape");
    assert_eq!(h.points.len(), result.records.len(), "every evaluation is marked");
    assert!(result.records.len() > 25, "more than the 5 × 5 grid: {}", result.records.len());
    assert_eq!((h.x.len(), h.y.len()), (LANDSCAPE_CELLS, LANDSCAPE_CELLS));
    assert!(h.z.iter().flatten().filter(|v| v.is_finite()).count() > LANDSCAPE_CELLS * LANDSCAPE_CELLS / 2);
    assert_eq!(h.markers.len(), 1, "the optimum marked");
    // convergence: a log axis within about a decade still has ≥ 4 distinct labelled ticks
    let (fig, stem, _) = optimize::convergence(&result);
    assert_eq!(stem, "convergence");
    let Figure::Line(p) = fig else { panic!("a line plot") };
    assert!(p.log_y);
    let (lo, hi) = p.y_extent();
    let ticks = p.y_ticks(8);
    assert!(ticks.len() >= 4, "{lo}…{hi}: {ticks:?}");
    assert!(ticks.iter().all(|(v, _)| *v >= lo && *v <= hi), "{ticks:?}");
    let labels: std::collections::BTreeSet<&String> = ticks.iter().map(|t| &t.1).collect();
    assert_eq!(labels.len(), ticks.len(), "{ticks:?}");
    assert!(p.series.iter().any(|s| s.label.contains("final J")), "the final J is in the legend");
}

#[test]
fn separate_coupling_shows_the_pinion_and_gear_slices_through_the_optimum() {
    let model = nasa();
    let ev = Evaluator::new(&model, &objective("separate"), false).expect("evaluator");
    let result = optimize::optimize(&ev, &());
    let best = result.best().x.clone();
    let figs = optimize::landscape(&ev, &result, &[]);
    let stems: Vec<&str> = figs.iter().map(|f| f.1).collect();
    assert_eq!(stems, ["landscape-pinion", "landscape-gear"]);
    for (k, (fig, _, caption)) in figs.iter().enumerate() {
        let Figure::Heat(h) = fig else { panic!("a heat map") };
        let n = h.x.len() * h.y.len();
        assert_eq!(n, 25, "a 5 × 5 slice");
        // not a grey field: every point of the slice is evaluated and feasible here
        assert_eq!(h.z.iter().flatten().filter(|v| v.is_finite()).count(), n, "{caption}");
        // the other gear is held at the optimum's relief, named in the title in the units of
        // the (inch) config: 1 µin = 25.4 nm, 1 in = 25.4 mm
        let other = if k == 0 { (best[2], best[3]) } else { (best[0], best[1]) };
        assert!(h.title.contains(&format!("{:.0} µin / {:.3} in", other.0 / 25.4e-9, other.1 / 0.0254)), "{}", h.title);
        assert!(h.x_label.contains("(µin)") && h.y_label.contains("(in)"), "{} / {}", h.x_label, h.y_label);
        // the slice's minimum is no better than the optimum the optimizer found (to its tolerance)
        let min = h.z.iter().flatten().cloned().fold(f64::INFINITY, f64::min);
        assert!(min >= result.best().eval.objective - 1e-3, "{min} vs {}", result.best().eval.objective);
    }
}

#[test]
fn a_duty_cycle_speed_set_is_weighted_not_the_first_speed() {
    let model = nasa();
    let problem = Problem::with_choice(model, &FrictionChoice::default(), DynamicSettings::default()).expect("problem");
    let design = problem.model.classical(gearopt::geometry::relief::Classical::Medium);
    let (w1, w2) = (300.0, 500.0);
    let grid = OperatingGrid::new(vec![design], vec![20.0, 40.0], vec![w1, w2]).expect("grid");
    let s = study::run(&problem, &grid, Analysis::Static, &()).expect("study");
    let f = |p: &gearopt::study::PointResult| p.speed_rad_s + 1000.0 * p.torque_nm;
    let (t, y) = speed_weighted(&s.points, &[(w1, 0.25), (w2, 0.75)], &f);
    assert_eq!(t, [20.0, 40.0]);
    for (ti, yi) in t.iter().zip(&y) {
        let want = 0.25 * w1 + 0.75 * w2 + 1000.0 * ti;
        assert!((yi - want).abs() < 1e-9, "{yi} vs {want}");
    }
    // a single speed gives its own values
    let (_, y1) = speed_weighted(&s.points, &[(w2, 1.0)], &f);
    assert_eq!(y1, [w2 + 20_000.0, w2 + 40_000.0]);
}

#[test]
fn diagnose_overlays_span_three_mesh_cycles_with_a_zoom_and_spectra_are_in_shaft_orders() {
    let dir = Path::new("tests/data/measurements/example-baseline");
    let (ds, model) = gearopt::diagnose::load_dataset(dir, None).expect("dataset");
    let d = gearopt::diagnose::diagnose_dataset(&ds, &model, &Default::default()).expect("diagnosis");
    let z = model.pair().pinion.teeth as f64;
    for i in 0..d.runs.len() {
        let g = gearopt::diagnose::report::overlay_figure(&d, i);
        assert_eq!(g.panels.len(), 2 * d.runs[i].channels.len(), "a main panel and a zoom per channel");
        for pair in g.panels.chunks(2) {
            let (lo, hi) = pair[0].x_extent();
            assert!((2.0..=3.0 + 1e-12).contains(&(hi - lo)), "main panel spans {} mesh cycles", hi - lo);
            let (zlo, zhi) = pair[1].x_extent();
            assert!(zhi - zlo < 1.0 && zlo >= lo - 1e-12 && zhi <= hi + 1e-12, "zoom {zlo}…{zhi} inside {lo}…{hi}");
            assert!(pair[0].x_label.contains("mesh cycles"));
            let length = pair[0].y_label.starts_with("dte_m") || pair[0].y_label.starts_with("ste_m");
            assert_eq!(pair[0].y_label.contains("(µm)"), length, "{}", pair[0].y_label);
            if length {
                // values in µm: a DTE of this pair is micrometres, not 1e-6
                let peak = pair[0].series[0].y.iter().filter(|v| v.is_finite()).fold(0.0f64, |a, v| a.max(v.abs()));
                assert!(peak > 0.1 && peak < 1000.0, "{peak}");
            }
        }
        let spec = gearopt::diagnose::report::spectrum_figure(&d, i);
        assert!(!spec.panels.is_empty());
        for p in &spec.panels {
            assert!(p.x_label.contains("shaft order"), "{}", p.x_label);
            let marks: Vec<f64> = p.vlines.iter().filter(|v| v.1.starts_with("mesh order")).map(|v| v.0).collect();
            assert_eq!(marks, [z, 2.0 * z, 3.0 * z], "mesh orders at multiples of the tooth count");
            for s in &p.series {
                assert!(s.x.iter().all(|&k| k >= 1.0 && k.fract() == 0.0 && k <= 3.5 * z), "shaft orders are integers 1…3.5 z");
            }
        }
    }
}
