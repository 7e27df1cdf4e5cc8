//! Hidden pinion spacing (index) errors — seeded Gaussian per-tooth cumulative deviations,
//! RMS 2–8 µm — are named as `spacing_error` in ≥ 90 % of 10 draws (2 % noise, records of
//! two revolutions), the RMS of the fitted deviations within 15 % of the hidden one, and
//! the overall gap (revolution-synchronous average) shrinks ≥ 5×.
//!
//! The per-tooth pattern is fitted linearly; the record start within the revolution is
//! unknown, so the pattern is identifiable only up to a cyclic shift (and its mean not at
//! all): the check is on the RMS, the summary parameter of the effect.
mod diagnose_support;
use diagnose_support::*;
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
            Effect::SpacingError { deviations_m: seeded_spacing(28, rms, seed) }
        },
        |d, e| match e {
            Effect::SpacingError { deviations_m } => {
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
    use gearopt::diagnose::{candidate, diagnose_dataset, export::export_variant, DiagnoseOptions, ModelVariant};
    let model = nasa();
    let z = model.pair().pinion.teeth as usize;
    let opts = DiagnoseOptions { candidates: candidate::ALL.to_vec(), ..diag_opts() };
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
