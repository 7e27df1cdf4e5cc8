//! Honest uncertainty (issue 13, item 6): over 30 seeded draws of a hidden effect at 2 %
//! noise (random parameters, phase and noise), the reported 95 % interval
//! (`summary.intervals`, profile likelihood) contains the true value in 85–99 % of the
//! draws, for the Coulomb friction coefficient μ and for the tip-relief amount.
//!
//! Each draw is diagnosed with the hidden effect's candidate only (one round), so that
//! the cost is that of the interval, not of the search: the interval procedure is the
//! same as in a full diagnosis (law or relief-model selection included).
//!
//! Why the intervals were too wide with the correlation phase alone (μ: 30/30 inside, RMS
//! z 0.79): the mesh phase of each run came from a correlation of bin averages taken at
//! the bin centres, biased by up to 5·10⁻⁴ cycle; at the sharp edges of the bearing forces
//! that left a systematic residual (χ²/ν 1.2–2.5 at the true parameters), which the Birge
//! ratio then read as noise and inflated every interval by √(χ²/ν). The final fit, the
//! intervals and the noise test now use the maximum-likelihood phase
//! ([`gearopt::diagnose::compare::PhaseEstimate`], profiled out of every χ² of the
//! profile), the search keeps the correlation phase: χ²/ν = 0.88–1.16 at the fit and no
//! inflation. The noise estimate itself was and is right: [`noise_estimate`] checks it
//! against the export's true noise (noisy − clean export, same seed).
//!
//! Measured (session 7, 30 draws each, dev profile, one test thread on the two shared
//! cores): μ 29/30 = 97 % (RMS z 1.09; 7–8 s at load ≈ 2, 23 s at load 5–6); relief amount
//! 28/30 = 93 % (RMS z 1.16; 20–35 s at load ≈ 2, 95 s at load 5–6). No interval was inflated
//! (every fit at the noise level). The whole file: 25 s within the full `cargo test`.
//!
//! Besides the coverage, the z-scores (value − true)/std are printed; their RMS should be
//! ≈ 1 for a calibrated interval.
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::{SlidingFriction, TipRelief};
use gearopt::diagnose::export::export_variant;
use gearopt::diagnose::{candidates, diagnose_dataset, DiagnoseOptions, Diagnosis, Effect, ExportOptions, GearSide, ModelVariant, Shape};
use gearopt::dynamics::friction::FrictionKind;

/// Draws of each coverage test.
const DRAWS: u64 = 30;

/// One draw's interval: true value, reported value, ends, inflation.
struct Draw {
    truth: f64,
    value: f64,
    lo: f64,
    hi: f64,
    inflation: f64,
}

fn hidden(i: u64, effect: &str) -> Effect {
    let mut r = rng(7000 + i);
    match effect {
        "sliding_friction" => Effect::SlidingFriction(SlidingFriction::new(FrictionKind::Coulomb, uniform(&mut r, 0.03, 0.08))),
        _ => Effect::TipRelief(TipRelief {
            amount_m: uniform(&mut r, 10e-6, 25e-6),
            length_m: uniform(&mut r, 2.5e-3, 4.0e-3),
            side: GearSide::Both,
            shape: Shape::Linear,
        }),
    }
}

fn diagnose(i: u64, effect: &str, eo: &ExportOptions) -> (gearopt::measure::Dataset, Diagnosis) {
    let model = nasa();
    let ds = export_variant(&model, &ops(), &ModelVariant::nominal().with(hidden(i, effect)), eo).expect("export");
    let opts = DiagnoseOptions { candidates: vec![candidates::by_name("c", effect).unwrap()], max_effects: 1, ..diag_opts() };
    let d = diagnose_dataset(&ds, &model, &opts).expect("diagnose");
    (ds, d)
}

/// One draw: the interval of `param` of `effect`.
fn draw(i: u64, effect: &str, param: &str) -> Draw {
    let truth = hidden(i, effect).parameters().into_iter().find(|p| p.0 == param).unwrap().1;
    let (_, d) = diagnose(i, effect, &export_opts(8000 + i));
    let iv = &d.summary.intervals[effect][param];
    let f = |k: &str| iv[k].as_f64().unwrap();
    let x = Draw { truth, value: f("value"), lo: f("lo"), hi: f("hi"), inflation: f("inflation") };
    println!(
        "{effect} draw {i}: true {truth:.5e} value {:.5e} [{:.5e}, {:.5e}] z {:+.2} inflation {:.2} χ²/ν {:.3} {}",
        x.value,
        x.lo,
        x.hi,
        (x.value - truth) / ((x.hi - x.lo) / 3.92),
        x.inflation,
        d.summary.unexplained.reduced_chi2,
        if (x.lo..=x.hi).contains(&truth) { "in" } else { "OUT" }
    );
    x
}

/// Fraction of the intervals of `n` draws that contain the true value (and prints it with
/// the RMS z-score).
fn coverage(effect: &str, param: &str, n: u64) -> f64 {
    let t = std::time::Instant::now();
    let v: Vec<Draw> = (0..n).map(|i| draw(i, effect, param)).collect();
    let inside = v.iter().filter(|x| (x.lo..=x.hi).contains(&x.truth)).count();
    let z_rms = (v.iter().map(|x| ((x.value - x.truth) / ((x.hi - x.lo) / 3.92)).powi(2)).sum::<f64>() / n as f64).sqrt();
    let inflated = v.iter().filter(|x| x.inflation > 1.0).count();
    println!(
        "{effect}.{param}: {inside}/{n} = {:.0} % of the 95 % intervals contain the true value; RMS z {z_rms:.2}; inflated {inflated}; {:.0} s",
        100.0 * inside as f64 / n as f64,
        t.elapsed().as_secs_f64()
    );
    inside as f64 / n as f64
}

/// Measured: 29/30 = 97 % (RMS z 1.09), 7–23 s in the dev profile on two shared cores.
#[test]
fn coverage_of_mu_is_85_to_99_percent() {
    let c = coverage("sliding_friction", "mu", DRAWS);
    assert!((0.85..=0.99).contains(&c), "μ: coverage {:.0} % outside 85–99 %", 100.0 * c);
}

/// Measured: 28/30 = 93 % (RMS z 1.16), 20–95 s in the dev profile on two shared cores
/// (each draw also selects shared vs per-gear relief and the shape).
#[test]
fn coverage_of_relief_amount_is_85_to_99_percent() {
    let c = coverage("tip_relief", "amount_m", DRAWS);
    assert!((0.85..=0.99).contains(&c), "relief amount: coverage {:.0} % outside 85–99 %", 100.0 * c);
}

/// The noise σ the intervals use (estimated from the residual samples of the fit) against
/// the export's true noise: the noisy export minus the clean one (same seed, so the same
/// phases), per run and channel. The MAD estimate from N ≥ 560 samples has a relative
/// standard deviation of about √(9/N)/2 ≤ 0.065 (Rousseeuw & Croux 1993): each channel
/// within ±20 % (3 of those), their mean within ±6 %.
#[test]
fn noise_estimate() {
    let mut ratios = Vec::new();
    for i in 0..3 {
        let eo = export_opts(8000 + i);
        let (ds, d) = diagnose(i, "sliding_friction", &eo);
        let model = nasa();
        let v = ModelVariant::nominal().with(hidden(i, "sliding_friction"));
        let clean = export_variant(&model, &ops(), &v, &ExportOptions { noise_rel: 0.0, ..eo.clone() }).expect("export");
        for (ri, run) in d.runs.iter().enumerate() {
            for cd in &run.channels {
                let y = &ds.runs[ri].record.channels[&cd.channel];
                let c = &clean.runs[ri].record.channels[&cd.channel];
                let n: Vec<f64> = y.iter().zip(c).map(|(a, b)| a.unwrap() - b.unwrap()).collect();
                let m = n.iter().sum::<f64>() / n.len() as f64;
                let s = (n.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n.len() as f64).sqrt();
                println!("draw {i} {} {:?}: σ̂/σ = {:.3} ({} samples)", run.file, cd.channel, cd.noise_sigma / s, n.len());
                assert!((0.8..=1.2).contains(&(cd.noise_sigma / s)), "{} {:?}: σ̂/σ = {}", run.file, cd.channel, cd.noise_sigma / s);
                ratios.push(cd.noise_sigma / s);
            }
        }
    }
    let mean = ratios.iter().sum::<f64>() / ratios.len() as f64;
    println!("mean σ̂/σ = {mean:.3} over {} channels", ratios.len());
    assert!((mean - 1.0).abs() <= 0.06, "mean σ̂/σ = {mean}");
}
