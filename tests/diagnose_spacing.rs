//! Hidden pinion spacing (index) errors — seeded Gaussian per-tooth cumulative deviations,
//! RMS 2–8 µm — are named as `spacing_error` in ≥ 90 % of 10 draws (2 % noise, records of
//! two revolutions), the RMS of the fitted deviations within 15 % of the hidden one, and
//! the overall gap (revolution-synchronous average) shrinks ≥ 5×.
//!
//! The per-tooth pattern is fitted linearly; the record start within the revolution is
//! unknown, so the pattern is identifiable only up to a cyclic shift (and its mean not at
//! all): the check is on the RMS, the summary parameter of the effect.
//!
//! One-revolution records (issue 13, item 5): [`lagging_tooth_on_one_revolution_records`].
mod diagnose_support;
use diagnose_support::*;
use gearopt::diagnose::candidates::SpacingError;
use gearopt::diagnose::excitation::seeded_spacing;
use gearopt::diagnose::Effect;

#[test]
fn hidden_spacing_error_is_found() {
    let d = revolution::draws_rev(
        "spacing_error",
        std::env::var("DRAWS").ok().and_then(|v| v.parse().ok()).unwrap_or(10),
        |r| {
            let rms = uniform(r, 2e-6, 8e-6);
            let seed = (uniform(r, 0.0, 1e6)) as u64;
            Effect::SpacingError(SpacingError { deviations_m: seeded_spacing(28, rms, seed) })
        },
        |d, e| match e {
            Effect::SpacingError(SpacingError { deviations_m }) => {
                let rms = (deviations_m.iter().map(|x| x * x).sum::<f64>() / deviations_m.len() as f64).sqrt();
                vec![rel(param(d, "spacing_error", "rms_m").unwrap_or(f64::NAN), rms)]
            }
            _ => unreachable!(),
        },
    );
    assert_criteria("spacing_error", &d);
}

/// Noise only, with revolution records and all candidates (27 spacing parameters
/// included): nothing is named.
#[test]
fn noise_only_revolution_records_name_nothing() {
    use gearopt::diagnose::{candidates, diagnose_dataset, export::export_variant, DiagnoseOptions, ModelVariant};
    let model = nasa();
    let z = model.pair().pinion.teeth as usize;
    let opts = DiagnoseOptions { candidates: candidates::ALL.to_vec(), ..diag_opts() };
    for i in 0..3 {
        let mut eo = export_opts(500 + i);
        eo.cycles = 2 * z;
        let ds = export_variant(&model, &revolution::rev_ops(), &ModelVariant::nominal(), &eo).expect("export");
        let d = diagnose_dataset(&ds, &model, &opts).expect("diagnose");
        println!(
            "noise-only rev {i}: named {:?} gap {:.4} → {:.4}; {:?}",
            d.summary.named_effects,
            d.summary.gap_before,
            d.summary.gap_after,
            d.summary.evidence.first()
        );
        assert!(d.summary.named_effects.is_empty(), "named {:?}", d.summary.named_effects);
    }
}

/// Operating points of the lagging-tooth test: the linear (paper) formulation of the
/// export keeps every pair load ≥ 0 there with a 7 µm lagging tooth (measured: at
/// 30 N·m/3000 rpm and 90 N·m/6000 rpm of [`ops`] the pair with the lagging tooth would
/// carry down to −490 and −900 N, i.e. the data would need contact loss), so the hidden
/// data are physical; each draw checks it.
fn lagging_ops() -> Vec<(f64, f64)> {
    vec![(60.0, rpm(4000.0)), (90.0, rpm(5000.0)), (90.0, rpm(2000.0))]
}

/// A single lagging pinion tooth of 5–7 µm on top of 1 µm RMS scatter of all teeth (mean
/// removed), 3 operating points, records of 28–32 mesh cycles (one pinion revolution of
/// the 28-tooth pinion, a little more) starting at a random point of the revolution, 2 %
/// noise, all candidates: `spacing_error` alone is named, and in the data's own tooth
/// numbering (tooth 0 = the first to enter mesh in the first record; the record start
/// within the revolution is found from the data) the largest fitted deviation is on the
/// hidden lagging tooth, its value within 0.2 µm of the hidden one and the RMS error over
/// all 28 teeth ≤ 0.2 µm.
///
/// Why 0.2 µm: the deviations are fitted linearly on every bin of one revolution; over the
/// 4 draws the largest error measured is 0.08 µm (0.06 µm on the lagging tooth, RMS over
/// the teeth ≤ 0.02 µm: noise and the κ calibration); 0.2 µm is
/// 3–4 % of the hidden size and a fifth of the scatter, so the lagging tooth stands out
/// and its size is recovered, while a misaligned tooth index (an error of the full 5–7 µm)
/// fails.
#[test]
fn lagging_tooth_on_one_revolution_records() {
    lagging_tooth(0..4, &[]);
}

/// As [`lagging_tooth_on_one_revolution_records`], with the instrumented-tooth channel
/// (`normal_load_tooth_N`, the load on one pinion tooth) in every record, as the oracle set
/// p04 has it: the model's instrumented tooth is then the one the revolution offset of
/// the record makes it (the tooth channel is compared with that tooth, not with the one of
/// the mesh-periodic baseline), and the same names and deviations follow. Two draws (the
/// other seeds of the test above).
#[test]
fn lagging_tooth_with_the_tooth_channel() {
    lagging_tooth(4..6, &[gearopt::measure::Channel::NormalLoadTooth]);
}

/// The lagging-tooth draws `draws`, the export's channels extended by `extra`.
fn lagging_tooth(draws: std::ops::Range<u64>, extra: &[gearopt::measure::Channel]) {
    use gearopt::diagnose::excitation::{data_frame, remove_mean};
    use gearopt::diagnose::export::export_variant_with_origins;
    use gearopt::diagnose::{candidates, diagnose_dataset, DiagnoseOptions, ModelVariant};
    use rand::Rng;
    let model = nasa();
    let z = model.pair().pinion.teeth as usize;
    let opts = DiagnoseOptions { candidates: candidates::ALL.to_vec(), ..diag_opts() };
    for i in draws {
        let mut r = rng(3000 + i);
        let size = uniform(&mut r, 5e-6, 7e-6);
        let tooth = r.random_range(0..z);
        let mut dev = seeded_spacing(z, 1e-6, 900 + i);
        dev[tooth] += size;
        let dev = remove_mean(&dev);
        let argmax = |d: &[f64]| d.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
        assert_eq!(argmax(&dev), tooth, "draw {i}: the hidden tooth must be the one lagging most");
        let mut eo = export_opts(4000 + i);
        eo.cycles = r.random_range(28..=32);
        eo.channels.extend_from_slice(extra);
        let v = ModelVariant::nominal().with(Effect::SpacingError(SpacingError { deviations_m: dev.clone() }));
        for &(t, w) in &lagging_ops() {
            let op = gearopt::dynamics::OperatingPoint { torque_nm: t, speed_rad_s: w };
            assert!(!v.signals(&model, &op, 256).unwrap().contact_lost, "draw {i}: contact lost at {t} N·m");
        }
        let (ds, origins) = export_variant_with_origins(&model, &lagging_ops(), &v, &eo).expect("export");
        let t0 = std::time::Instant::now();
        let d = diagnose_dataset(&ds, &model, &opts).expect("diagnose");
        let fitted = d.variant.effects.iter().find_map(|e| match e {
            Effect::SpacingError(SpacingError { deviations_m }) => Some(deviations_m.clone()),
            _ => None,
        });
        println!(
            "draw {i}: tooth {tooth} +{:.2} µm, {} cycles, record starts {origins:.3?} → named {:?}, gap {:.4} → {:.4} ({:.1} s)",
            size * 1e6,
            eo.cycles,
            d.summary.named_effects,
            d.summary.gap_calibrated,
            d.summary.gap_after,
            t0.elapsed().as_secs_f64()
        );
        for e in &d.summary.evidence {
            println!("    {e}");
        }
        assert_eq!(d.summary.named_effects, vec!["spacing_error".to_string()], "draw {i}");
        let f0 = &d.final_eval.fits[0];
        let (fit, _) = data_frame(&fitted.unwrap(), f0.phase_cycles + f0.revolution_offset as f64);
        let (truth, _) = data_frame(&dev, origins[0]);
        let n = argmax(&truth);
        let err: Vec<f64> = fit.iter().zip(&truth).map(|(a, b)| a - b).collect();
        let rms = (err.iter().map(|e| e * e).sum::<f64>() / z as f64).sqrt();
        println!(
            "    data tooth {n}: fitted {:+.3} µm, hidden {:+.3} µm; RMS error over the teeth {:.3} µm, largest {:.3} µm",
            fit[n] * 1e6,
            truth[n] * 1e6,
            rms * 1e6,
            err.iter().fold(0.0f64, |m, e| m.max(e.abs())) * 1e6
        );
        assert_eq!(argmax(&fit), n, "draw {i}: lagging tooth found at data index {} instead of {n}", argmax(&fit));
        assert!(err[n].abs() <= 0.2e-6, "draw {i}: lagging tooth {:.3} µm off", err[n] * 1e6);
        assert!(rms <= 0.2e-6, "draw {i}: RMS error {:.3} µm", rms * 1e6);
        assert!(d.summary.evidence.iter().any(|e| e.contains(&format!("on tooth {n} "))), "draw {i}: the report names data tooth {n}");
    }
}
