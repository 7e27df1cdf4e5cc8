//! Model-form perturbations of self-generated data (issue 25): data made by gearopt with a
//! hidden Coulomb friction μ = 0.05, then perturbed in ways the diagnosis model does not
//! contain, must give the same name (`sliding_friction`, nothing else) and exit 0:
//!
//! - the single-pair stiffness shape scaled by +15 % and by −15 % towards the tips (a
//!   factor 1 at the pitch point, ramped linearly in the roll distance to 1 ± 0.15 at both
//!   ends of the path of contact; exported through a `--stiffness-table`);
//! - the friction reversal smoothed over 2 % of the path of contact (the smooth law with
//!   φ = 4 / (0.02 Z): tanh(φ x) goes from −0.96 to 0.96 over 2 % of the path Z);
//! - sample-clock jitter: every sample taken 2 % of a sample step (RMS) off its time stamp;
//! - a 1 % gain error on the LOA bearing-force channel.

mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::SlidingFriction;
use gearopt::diagnose::export::export_variant;
use gearopt::diagnose::{diagnose_dataset, Diagnosis, Effect, ModelVariant};
use gearopt::dynamics::friction::FrictionKind;
use gearopt::measure::{Channel, Dataset};
use gearopt::model::PairModel;
use rand_distr::{Distribution, Normal};

const MU: f64 = 0.05;

fn friction(model: FrictionKind) -> ModelVariant {
    ModelVariant { calibration: Default::default(), effects: vec![Effect::SlidingFriction(SlidingFriction::new(model, MU))] }
}

/// Two operating points of [`ops`] (the perturbation tests run five diagnoses).
fn two_ops() -> Vec<(f64, f64)> {
    ops().into_iter().take(2).collect()
}

fn export(model: &PairModel, v: &ModelVariant, seed: u64) -> Dataset {
    export_variant(model, &two_ops(), v, &export_opts(seed)).expect("export")
}

/// Diagnoses `ds` with the nominal model and checks the names, μ within 10 % and exit 0.
fn check(label: &str, ds: &Dataset) -> Diagnosis {
    let d = diagnose_dataset(ds, &nasa(), &diag_opts()).expect("diagnose");
    print_summary(label, &d);
    let s = &d.summary;
    println!("  {}", s.adequacy.sentence);
    assert_eq!(s.named_effects, vec!["sliding_friction".to_string()], "{label}");
    assert!(!s.unexplained.remains, "{label}: exit 4");
    let mu = param(&d, "sliding_friction", "mu").unwrap_or(f64::NAN);
    assert!(rel(mu, MU) < 0.10, "{label}: μ {mu}");
    d
}

/// The nominal single-pair stiffness scaled towards the tips: factor 1 at P, `1 + tip` at
/// both ends of the path of contact, linear in s between; written as a table.
fn tip_scaled_table(dir: &std::path::Path, tip: f64) -> std::path::PathBuf {
    let m = nasa();
    let p = m.pair();
    let (z, sp) = (p.path_length_m, p.s_p());
    let mut csv = String::from("s_m,k_N_per_m\n");
    let n = 400;
    for i in 0..=n {
        let s = z * i as f64 / n as f64;
        let w = if s < sp { (sp - s) / sp } else { (s - sp) / (z - sp) };
        csv.push_str(&format!("{s:e},{:e}\n", m.k(s) * (1.0 + tip * w)));
    }
    let path = dir.join(format!("k-tip-{tip}.csv"));
    std::fs::write(&path, csv).unwrap();
    path
}

#[test]
fn stiffness_shape_towards_the_tips() {
    let tmp = tempfile::tempdir().unwrap();
    for (i, tip) in [0.15, -0.15].into_iter().enumerate() {
        let table = tip_scaled_table(tmp.path(), tip);
        let shaped = PairModel::new(nasa().config.clone(), Some(&table)).expect("table");
        let ds = export(&shaped, &friction(FrictionKind::Coulomb), 7100 + i as u64);
        check(&format!("stiffness {:+.0} % towards the tips", 100.0 * tip), &ds);
    }
}

#[test]
fn friction_reversal_smoothed_over_two_percent_of_the_path() {
    let mut config = nasa().config.clone();
    let z = config.pair.path_length_m;
    let f = config.friction.as_mut().expect("nasa-28t has [friction]");
    f.phi_per_m = 4.0 / (0.02 * z);
    let smoothed = PairModel::new(config, None).unwrap();
    let ds = export(&smoothed, &friction(FrictionKind::Smooth), 7200);
    check("friction reversal over 2 % of the path", &ds);
}

#[test]
fn sample_clock_jitter() {
    let mut ds = export(&nasa(), &friction(FrictionKind::Coulomb), 7300);
    let mut r = rng(7301);
    for run in &mut ds.runs {
        let n = run.record.len();
        let dt = run.record.sample_step_s();
        let jitter = Normal::new(0.0, 0.02).unwrap();
        let delta: Vec<f64> = (0..n).map(|_| jitter.sample(&mut r)).collect();
        for values in run.record.channels.values_mut() {
            let y: Vec<f64> = values.iter().map(|v| v.unwrap()).collect();
            for k in 1..n - 1 {
                // the value at t_k + δ_k·dt (the slope by central differences)
                values[k] = Some(y[k] + delta[k] * 0.5 * (y[k + 1] - y[k - 1]));
            }
        }
        assert!(dt > 0.0);
    }
    check("sample-clock jitter 2 % of a step", &ds);
}

#[test]
fn gain_error_on_one_channel() {
    let mut ds = export(&nasa(), &friction(FrictionKind::Coulomb), 7400);
    for run in &mut ds.runs {
        for v in run.record.channels.get_mut(&Channel::BearingLoa).expect("LOA channel").iter_mut() {
            *v = v.map(|x| 1.01 * x);
        }
    }
    check("1 % gain error on f_bearing_loa_N", &ds);
}
