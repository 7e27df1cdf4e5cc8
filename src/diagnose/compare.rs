//! Measured runs vs a model variant: mesh-phase alignment, synchronous averages,
//! residuals, gaps and the misfit used by the fit.
//!
//! Each record has an arbitrary time origin. Samples are folded onto the mesh cycle
//! (B bins, time measured from the record's first sample) into a synchronous average
//! ȳ_b. The model's mesh phase φ (in cycles) is the maximum of the weighted circular
//! cross-correlation R(φ) = Σ_c w_c Σ_b ȳ_b m_c(x_b + φ), evaluated from the mesh
//! harmonics (h = 1…B/2−1, DC excluded) on a 2048-point grid and refined by parabolic
//! interpolation (sub-sample). With [`PhaseEstimate::MaximumLikelihood`] (the final fit,
//! the intervals and the goodness-of-fit test, not the search: see [`PhaseEstimate`]) it
//! is then moved to the maximum of the likelihood by Gauss–Newton steps on χ²_noise
//! ([`refine_phase`]: the correlation of bin averages is biased by the spread of the
//! samples within each bin). The one-tooth channels, periodic over one revolution, are
//! then placed by the entry cycle c₀ of the instrumented tooth that fits best.
//!
//! With φ (and c₀) the model is evaluated at every sample's exact time and folded the
//! same way as the data, so the comparison of bin averages is exact (same binning
//! filter on both sides). A DC offset per channel is a calibration (removed). The misfit
//! is χ² = Σ (r̄_b − d)²/(σ²/n_b + (ε s_c)²): σ the channel's noise (robust
//! second-difference estimate), n_b the samples in the bin, s_c the RMS of the measured
//! synchronous average and ε the model-form tolerance (the model is trusted to ε of the
//! signal, so that small model-form differences do not count as evidence).
//!
//! **Revolution mode** ([`RunData::with_mode`]): for the once-per-revolution candidates the
//! mesh-periodic channels are folded onto one pinion revolution instead (z_p cycles of
//! [`RunData::revolution_bins_per_cycle`] bins); the mesh phase is still found from the
//! mesh-synchronous harmonics, and for a model periodic over the revolution the cycle in
//! which the record starts is searched over all z_p offsets ([`revolution_offset`]). The
//! noise σ is then estimated from samples sorted by revolution phase.

use super::rundata::BinSum;
pub use super::rundata::{is_tooth, noise_sigma, phase_sorted_sigma, ChannelData, RunData, MESH_BINS};

use super::variant::ModelSignals;
use crate::measure::Channel;
use realfft::RealFftPlanner;
use serde::Serialize;

/// Grid of the phase search (per mesh cycle).
const PHASE_GRID: usize = 2048;

/// How the mesh phase of each run is estimated ([`compare_run`]).
///
/// The phase is a nuisance parameter of every comparison (one per run, counted in the ν of
/// [`super::gof`]). The effect search uses the correlation estimate; the final fit, the
/// profile-likelihood intervals ([`super::interval`]) and the goodness-of-fit test use the
/// maximum-likelihood one, so that each χ² of a profile is minimised over the phase too
/// (the phase is profiled out) and a residual at the noise level reads as χ²/ν ≈ 1.
///
/// Why not in the search (measured, docs/diagnose.md): at a model far from the data the
/// maximum-likelihood phase moves by up to a bin (1.3·10⁻² cycle on the one-run medium
/// relief set, against ≤ 5·10⁻⁴ for the bias it corrects) and absorbs part of the model
/// error, which reorders candidates that explain nothing (there: bearing stiffness ΔBIC
/// −903 → +100, friction at μ ≈ 0 +29 → −5, in a χ² of 1.8·10⁴); the joint search, which
/// pairs the best two of a failed round, then left friction out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PhaseEstimate {
    /// The maximum of the correlation of the bin averages with the model ([`align_phase`]).
    Correlation,
    /// The correlation estimate moved to the maximum of the likelihood ([`refine_phase`]).
    MaximumLikelihood,
}

/// Comparison of one channel of one run.
#[derive(Debug, Clone, Serialize)]
pub struct ChannelFit {
    /// The channel.
    pub channel: Channel,
    /// Normalised RMS residual of the synchronous average: RMS(r̄ − d)/RMS(ȳ − mean).
    pub gap: f64,
    /// Noise floor of that gap (σ/√(samples per bin) relative to the RMS of ȳ).
    pub noise_floor: f64,
    /// DC offset d (calibration), measured − model.
    pub offset: f64,
    /// Residual power of the bin averages (unit²).
    pub residual_power: f64,
    /// Measured AC power of the bin averages (unit²).
    pub signal_power: f64,
    /// χ² contribution.
    pub chi2: f64,
    /// Bins used.
    pub bins: usize,
    /// Residual per bin (NaN for empty bins), after the DC offset.
    #[serde(skip)]
    pub residual_bins: Vec<f64>,
    /// Model synchronous average per bin.
    #[serde(skip)]
    pub model_bins: Vec<f64>,
    /// Residual at every sample (measured − model − offset).
    #[serde(skip)]
    pub residual_samples: Vec<f64>,
}

/// Comparison of one run.
#[derive(Debug, Clone, Serialize)]
pub struct RunFit {
    /// Mesh phase φ of the model at the record's first sample (cycles, ≈ 0…1: the
    /// maximum-likelihood refinement may move it slightly outside).
    pub phase_cycles: f64,
    /// Entry cycle of the instrumented tooth (from the record start), if any.
    pub tooth_entry_cycle: Option<i64>,
    /// Revolution phase: the mesh cycle of the model's revolution (0…z_p−1) the record
    /// starts in (revolution mode with a once-per-revolution model, else 0).
    pub revolution_offset: i64,
    /// Per channel.
    pub channels: Vec<ChannelFit>,
    /// Total χ².
    pub chi2: f64,
}

thread_local! {
    /// FFT plans by length (one planner per rayon worker).
    static PLANNER: std::cell::RefCell<RealFftPlanner<f64>> = std::cell::RefCell::new(RealFftPlanner::new());
}

/// Mesh harmonics h = 0…`h_max` of the model series of `ch`, c_h = (1/L) Σ_j x_j
/// e^{−i2πhj/n} over its L = n·cycles samples (n per mesh cycle): bin h·cycles of a real
/// FFT of length L. Zeros for a missing channel.
fn model_harmonics(sig: &ModelSignals, ch: Channel, h_max: usize) -> Vec<(f64, f64)> {
    let zeros = vec![(0.0, 0.0); h_max + 1];
    let Some(v) = sig.series.get(&ch).filter(|v| !v.is_empty()) else { return zeros };
    let len = v.len();
    let cycles = (len / sig.samples_per_cycle.max(1)).max(1);
    let mut input = v.clone();
    let spectrum = PLANNER.with(|p| {
        let fft = p.borrow_mut().plan_fft_forward(len);
        let mut out = fft.make_output_vec();
        fft.process(&mut input, &mut out).ok().map(|_| out)
    });
    let Some(spectrum) = spectrum else { return zeros };
    (0..=h_max).map(|h| spectrum.get(h * cycles).map_or((0.0, 0.0), |c| (c.re / len as f64, c.im / len as f64))).collect()
}

/// R(φ_g) = Σ_{h ≥ 1} Re(a_h e^{i2πhφ_g}) on the grid φ_g = g/`grid` (one inverse real FFT:
/// x_g = 2 R(φ_g)); `None` if the FFT fails or a harmonic is at or above `grid`/2.
fn correlation_grid(acc: &[(f64, f64)], grid: usize) -> Option<Vec<f64>> {
    if 2 * acc.len() > grid {
        return None;
    }
    PLANNER.with(|p| {
        let fft = p.borrow_mut().plan_fft_inverse(grid);
        let mut spec = fft.make_input_vec();
        for (h, a) in acc.iter().enumerate().skip(1) {
            spec[h] = realfft::num_complex::Complex::new(a.0, a.1);
        }
        let mut out = fft.make_output_vec();
        fft.process(&mut spec, &mut out).ok()?;
        Some(out.into_iter().map(|x| 0.5 * x).collect())
    })
}

/// Best mesh phase (cycles) of the model for this run.
pub fn align_phase(run: &RunData, sig: &ModelSignals) -> f64 {
    let b = run.mesh_bins;
    let h_max = (b / 2).saturating_sub(1).max(1);
    let mut acc = vec![(0.0f64, 0.0f64); h_max + 1];
    let mut any = false;
    for cd in run.channels.iter().filter(|c| !is_tooth(c.channel)) {
        let w = 1.0 / (cd.scale * cd.scale).max(f64::MIN_POSITIVE);
        let c = model_harmonics(sig, cd.channel, h_max);
        for h in 1..=h_max.min(cd.harmonics.len().saturating_sub(1)) {
            let (yr, yi) = cd.harmonics[h];
            // c_h conj(Ȳ'_h)
            acc[h].0 += w * (c[h].0 * yr + c[h].1 * yi);
            acc[h].1 += w * (c[h].1 * yr - c[h].0 * yi);
        }
        any = true;
    }
    if !any {
        return align_tooth_only(run, sig);
    }
    let r = |phi: f64| -> f64 {
        let (s1, c1) = (2.0 * std::f64::consts::PI * phi).sin_cos();
        let (mut c, mut s) = (c1, s1);
        let mut sum = 0.0;
        for a in acc.iter().skip(1) {
            sum += a.0 * c - a.1 * s;
            let nc = c * c1 - s * s1;
            s = s * c1 + c * s1;
            c = nc;
        }
        sum
    };
    // coarse grid, then a local fine grid, then parabolic interpolation
    let coarse = (8 * b).max(64);
    let grid = correlation_grid(&acc, coarse).unwrap_or_else(|| (0..coarse).map(|g| r(g as f64 / coarse as f64)).collect());
    let (gi, _) = grid.into_iter().enumerate().fold((0, f64::NEG_INFINITY), |a, (i, v)| if v > a.1 { (i, v) } else { a });
    let fine = PHASE_GRID / coarse.clamp(1, PHASE_GRID);
    let step = 1.0 / (coarse * fine.max(1)) as f64;
    let c0 = gi as f64 / coarse as f64;
    let span = fine.max(1) as i64;
    let (fi, _) =
        (-span..=span).map(|k| (k, r(c0 + k as f64 * step))).fold((0, f64::NEG_INFINITY), |a, (i, v)| if v > a.1 { (i, v) } else { a });
    let x0 = c0 + fi as f64 * step;
    let (ym, y0, yp) = (r(x0 - step), r(x0), r(x0 + step));
    let den = ym - 2.0 * y0 + yp;
    let off = if den < 0.0 { (0.5 * (ym - yp) / den).clamp(-0.5, 0.5) } else { 0.0 };
    (x0 + off * step).rem_euclid(1.0)
}

/// Phase from the one-tooth channels alone (no mesh-periodic channel): grid search.
fn align_tooth_only(run: &RunData, sig: &ModelSignals) -> f64 {
    let z = run.teeth as usize;
    let mut best = (f64::INFINITY, 0.0);
    for g in 0..(z * 64) {
        let u0 = g as f64 / 64.0;
        let mut s = 0.0;
        for cd in &run.channels {
            let m = sig.sampler(cd.channel, 0);
            for (k, &u) in cd.u.iter().enumerate().step_by(2) {
                s += (cd.y[k] - m.at(u + u0)).powi(2) / (cd.scale * cd.scale).max(f64::MIN_POSITIVE);
            }
        }
        if s < best.0 {
            best = (s, u0);
        }
    }
    best.1
}

/// Largest number of Gauss–Newton steps of the mesh phase refinement (one is normally
/// enough: χ² is quadratic in φ over the bias of the correlation estimate).
const PHASE_NEWTON_STEPS: usize = 2;

/// Count-weighted centring of `v` over the used bins of `cd` (the DC offset is a
/// calibration, so the phase is fitted to the AC part).
fn centred(cd: &ChannelData, v: &[f64]) -> Vec<f64> {
    let (mut m, mut n) = (0.0, 0.0);
    for (b, &x) in v.iter().enumerate() {
        if cd.count[b] > 0 && x.is_finite() {
            m += x * cd.count[b] as f64;
            n += cd.count[b] as f64;
        }
    }
    let m = m / n.max(1.0);
    v.iter().map(|x| x - m).collect()
}

/// Centred residual bins r̄_b − d of each mesh-periodic channel at model phase `phi`, and
/// their χ²_noise Σ_c Σ_b n_b (r̄_b − d_c)² / σ_c².
fn phase_residuals(chans: &[&ChannelData], sig: &ModelSignals, phi: f64) -> (Vec<Vec<f64>>, f64) {
    let mut c = 0.0;
    let res = chans
        .iter()
        .map(|cd| {
            let m = model_bins(cd, sig, phi, 0);
            let r = centred(cd, &cd.avg.iter().zip(&m).map(|(a, m)| a - m).collect::<Vec<f64>>());
            let w = 1.0 / (cd.noise_sigma * cd.noise_sigma).max(f64::MIN_POSITIVE);
            c += r.iter().zip(&cd.count).filter(|(x, &n)| n > 0 && x.is_finite()).map(|(x, &n)| w * n as f64 * x * x).sum::<f64>();
            r
        })
        .collect();
    (res, c)
}

/// The maximum-likelihood mesh phase near the correlation estimate `phi0` (model time
/// at the record start, cycles): Gauss–Newton on χ²_noise of the mesh-periodic channels,
/// the binned model's phase derivative by central differences, a step kept only when χ²
/// decreases, |step| ≤ half a bin.
///
/// The correlation of [`align_phase`] treats each bin average as the value at the bin
/// centre; with few samples per bin their mean phase is off the centre, which biases φ by
/// up to ~5·10⁻⁴ cycle (measured on gearopt's own exports, 35–64 bins, 16 cycles: after
/// this refinement 10⁻⁶–4·10⁻⁵). At the sharp edges of the bearing forces (Coulomb
/// friction reversing at the pitch point, the entry of a pair) that bias left a
/// systematic residual of χ²/bin 1.2–10 where the true phase gives ≈ 1, which the
/// goodness-of-fit test and the intervals read as noise.
fn refine_phase(run: &RunData, sig: &ModelSignals, phi0: f64) -> f64 {
    let chans: Vec<&ChannelData> = run.channels.iter().filter(|c| !is_tooth(c.channel)).collect();
    if chans.is_empty() {
        return phi0;
    }
    let bin = 1.0 / run.mesh_bins.max(1) as f64;
    let h = 0.02 * bin;
    let (mut phi, (mut res, mut best)) = (phi0, phase_residuals(&chans, sig, phi0));
    for _ in 0..PHASE_NEWTON_STEPS {
        let (mut num, mut den) = (0.0, 0.0);
        for (cd, r) in chans.iter().zip(&res) {
            let (mp, mm) = (model_bins(cd, sig, phi + h, 0), model_bins(cd, sig, phi - h, 0));
            let j = centred(cd, &mp.iter().zip(&mm).map(|(p, m)| (p - m) / (2.0 * h)).collect::<Vec<f64>>());
            let w = 1.0 / (cd.noise_sigma * cd.noise_sigma).max(f64::MIN_POSITIVE);
            for (b, (rb, jb)) in r.iter().zip(&j).enumerate() {
                if cd.count[b] > 0 && rb.is_finite() && jb.is_finite() {
                    num += w * cd.count[b] as f64 * jb * rb;
                    den += w * cd.count[b] as f64 * jb * jb;
                }
            }
        }
        if !(den > 0.0 && num.is_finite()) {
            break;
        }
        let step = (num / den).clamp(-0.5 * bin, 0.5 * bin);
        let (r2, c) = phase_residuals(&chans, sig, phi + step);
        if c.is_nan() || c >= best {
            break;
        }
        (phi, res, best) = (phi + step, r2, c);
        if step.abs() < 1e-3 * bin {
            break;
        }
    }
    phi
}

/// Binned model of a channel at the record's sample times, model time u = t/T_m + `u0`
/// (`tp` = T_m).
pub fn model_bins(cd: &ChannelData, sig: &ModelSignals, u0: f64, entry: i64) -> Vec<f64> {
    let m = sig.sampler(cd.channel, entry);
    let mut msum = vec![0.0; cd.nbins];
    let mut acc = BinSum::default();
    m.for_each_at(&cd.u, u0, 0..cd.u.len(), |k, v| acc.add(&mut msum, cd.bin[k], v));
    acc.flush(&mut msum);
    msum.iter().zip(&cd.count).map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN }).collect()
}

/// DC offset d of `model` against the measured bin averages (count-weighted mean of
/// ȳ_b − m_b over the used bins) and the samples counted.
fn dc_offset(cd: &ChannelData, model: &[f64]) -> (f64, f64) {
    let (mut d, mut nn) = (0.0, 0.0);
    for ((&c, &a), &m) in cd.count.iter().zip(&cd.avg).zip(model) {
        if c > 0 {
            d += (a - m) * c as f64;
            nn += c as f64;
        }
    }
    (d / nn.max(1.0), nn)
}

/// Variance of the residual of a bin with `count` samples: σ²/n_b + (ε s_c)² (`tol` =
/// (ε s_c)²), at least the smallest positive number.
pub fn bin_variance(cd: &ChannelData, count: usize, tol: f64) -> f64 {
    (cd.sigma * cd.sigma / count as f64 + tol).max(f64::MIN_POSITIVE)
}

/// Weighted misfit of bin averages `avg` vs `model` (DC offset removed), as in [`compare_run`].
fn bins_chi2(cd: &ChannelData, model: &[f64], eps: f64) -> f64 {
    let (d, _) = dc_offset(cd, model);
    let tol = (eps * cd.rms_avg).powi(2);
    let mut chi2 = 0.0;
    for ((&c, &a), &m) in cd.count.iter().zip(&cd.avg).zip(model) {
        if c > 0 {
            let r = a - m - d;
            chi2 += r * r / bin_variance(cd, c, tol);
        }
    }
    chi2
}

/// Revolution phase search: the mesh cycle c ∈ 0…z_p−1 of the model's revolution in which
/// the record starts (the mesh phase alone leaves it open), by the smallest misfit of the
/// revolution-synchronous averages over all z_p cycle offsets (equivalently the best
/// correlation). The model is binned once at offset 0 and shifted by whole cycles.
pub fn revolution_offset(run: &RunData, sig: &ModelSignals, phi: f64, eps: f64) -> i64 {
    let z = run.teeth as usize;
    let bpc = run.bins_per_cycle;
    let chans: Vec<(&ChannelData, Vec<f64>)> =
        run.channels.iter().filter(|c| !is_tooth(c.channel) && c.nbins == bpc * z).map(|cd| (cd, model_bins(cd, sig, phi, 0))).collect();
    if chans.is_empty() {
        return 0;
    }
    let mut best = (f64::INFINITY, 0i64);
    for c in 0..z {
        let mut s = 0.0;
        for (cd, m0) in &chans {
            let nb = cd.nbins;
            let shifted: Vec<f64> = (0..nb).map(|b| m0[(b + c * bpc) % nb]).collect();
            // empty bins of the offset-0 binning: fall back to the neighbour
            let shifted: Vec<f64> =
                shifted.iter().enumerate().map(|(b, &v)| if v.is_finite() { v } else { shifted[(b + 1) % nb] }).collect();
            s += bins_chi2(cd, &shifted, eps);
        }
        if s < best.0 {
            best = (s, c as i64);
        }
    }
    best.1
}

/// Compares one run with a model (aligning it), with model-form tolerance `eps`.
/// `entry_hint`: the instrumented tooth's entry cycle found before (only it and its
/// neighbours are tried); `None` searches all z_p cycles. `None` when the model has no
/// converged periodic steady state or its misfit is not finite.
pub fn compare_run(
    run: &RunData,
    sig: &ModelSignals,
    eps: f64,
    keep_samples: bool,
    entry_hint: Option<i64>,
    phase: PhaseEstimate,
) -> Option<RunFit> {
    if !sig.ok {
        return None;
    }
    let phi_corr = align_phase(run, sig);
    let rev_off = if run.revolution && sig.cycles > 1 { revolution_offset(run, sig, phi_corr, eps) } else { 0 };
    let phi = match phase {
        PhaseEstimate::Correlation => phi_corr + rev_off as f64,
        PhaseEstimate::MaximumLikelihood => refine_phase(run, sig, phi_corr + rev_off as f64),
    };
    let phi_mesh = phi - rev_off as f64;
    // the hint is the entry cycle at the mesh phase (revolution offset 0, the baseline's
    // mesh-periodic model); at revolution offset r the same instant is r cycles later in
    // the model's revolution, so the instrumented tooth is model tooth hint + r
    let z = i64::from(run.teeth.max(1));
    let entry = tooth_entry_cycle(run, sig, phi, entry_hint.map(|h| (h + rev_off).rem_euclid(z)));
    let c0 = entry.unwrap_or(0);
    let channels = run.channels.iter().map(|cd| channel_fit(cd, sig, phi, c0, eps, keep_samples)).collect::<Option<Vec<_>>>()?;
    let chi2 = channels.iter().map(|c| c.chi2).sum();
    Some(RunFit { phase_cycles: phi_mesh, tooth_entry_cycle: entry, revolution_offset: rev_off, channels, chi2 })
}

/// Index ranges of the samples of a one-tooth channel in which the instrumented tooth is
/// loaded at model phase `phi` with entry cycle `c0`: the model cycles c ≡ c0, c0 + 1
/// (mod `teeth`), i.e. c ≤ u + φ < c + 2 (the model is 0 elsewhere, [`Sampler::at`]).
///
/// [`Sampler::at`]: super::variant::Sampler::at
fn loaded_ranges(cd: &ChannelData, phi: f64, c0: i64, teeth: i64) -> Vec<std::ops::Range<usize>> {
    let Some(&last) = cd.u.last() else { return vec![] };
    let mut out = Vec::new();
    let mut c = c0.rem_euclid(teeth) - teeth;
    while c as f64 <= last + phi {
        let lo = cd.u.partition_point(|&u| u + phi < c as f64);
        let hi = cd.u.partition_point(|&u| u + phi < (c + 2) as f64);
        if hi > lo {
            out.push(lo..hi);
        }
        c += teeth;
    }
    out
}

/// Entry cycle of the instrumented tooth (from the record start) that fits the one-tooth
/// channels best at model phase `phi`; `None` without a one-tooth channel.
fn tooth_entry_cycle(run: &RunData, sig: &ModelSignals, phi: f64, entry_hint: Option<i64>) -> Option<i64> {
    if !run.channels.iter().any(|c| is_tooth(c.channel)) {
        return None;
    }
    let z = run.teeth as i64;
    let mut best = (f64::INFINITY, 0i64);
    let tries: Vec<i64> = match entry_hint {
        Some(h) => vec![h, (h - 1).rem_euclid(z), (h + 1).rem_euclid(z)],
        None => (0..z).collect(),
    };
    for c0 in tries {
        let mut s = 0.0;
        for cd in run.channels.iter().filter(|c| is_tooth(c.channel)) {
            let (sy, syy) = (cd.sum_y, cd.sum_yy);
            // Σ (r − d)² = Σ r² − N d², r = y − m, d = mean r; m = 0 outside the loaded cycles
            let (mut sm1, mut sym, mut smm) = (0.0, 0.0, 0.0);
            let sm = sig.sampler(cd.channel, c0);
            for k in loaded_ranges(cd, phi, c0, z).into_iter().flatten() {
                let m = sm.at(cd.u[k] + phi);
                sm1 += m;
                sym += cd.y[k] * m;
                smm += m * m;
            }
            let n = cd.y.len() as f64;
            let d = (sy - sm1) / n;
            let ss = (syy - 2.0 * sym + smm - n * d * d).max(0.0);
            s += ss / (cd.scale * cd.scale).max(f64::MIN_POSITIVE);
        }
        if s < best.0 {
            best = (s, c0);
        }
    }
    Some(best.1)
}

/// Comparison of one channel with the model at phase `phi` (instrumented tooth entering
/// in cycle `c0`); `None` when the misfit or the gap is not finite.
fn channel_fit(cd: &ChannelData, sig: &ModelSignals, phi: f64, c0: i64, eps: f64, keep_samples: bool) -> Option<ChannelFit> {
    let nb = cd.nbins;
    let mut msum = vec![0.0; nb];
    let sm = sig.sampler(cd.channel, c0);
    // the model at every sample (0 outside the loaded cycles of a one-tooth channel), kept
    // per sample only for the residual samples of the report
    let mut model = if keep_samples { vec![0.0; cd.u.len()] } else { vec![] };
    let ranges = if is_tooth(cd.channel) {
        loaded_ranges(cd, phi, c0, i64::from(sig.pinion_teeth.max(2)))
    } else {
        std::iter::once(0..cd.u.len()).collect()
    };
    let mut acc = BinSum::default();
    for range in ranges {
        if keep_samples {
            sm.for_each_at(&cd.u, phi, range, |k, m| {
                acc.add(&mut msum, cd.bin[k], m);
                model[k] = m;
            });
        } else {
            sm.for_each_at(&cd.u, phi, range, |k, m| acc.add(&mut msum, cd.bin[k], m));
        }
    }
    acc.flush(&mut msum);
    let mbins: Vec<f64> = msum.iter().zip(&cd.count).map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN }).collect();
    let (d, nn) = dc_offset(cd, &mbins);
    let tol = (eps * cd.rms_avg).powi(2);
    let mut chi2 = 0.0;
    let mut rp = 0.0;
    let mut noise = 0.0;
    let mut used = 0;
    let mut rb = vec![f64::NAN; nb];
    for b in 0..nb {
        let c = cd.count[b];
        if c == 0 {
            continue;
        }
        let r = cd.avg[b] - mbins[b] - d;
        rb[b] = r;
        chi2 += r * r / bin_variance(cd, c, tol);
        rp += r * r * c as f64;
        noise += cd.sigma * cd.sigma;
        used += 1;
    }
    let rp = rp / nn.max(1.0);
    let noise_pow = noise / nn.max(1.0);
    let sp = cd.rms_avg * cd.rms_avg;
    let gap = if sp > 0.0 { (rp / sp).sqrt() } else { 0.0 };
    if !(chi2.is_finite() && gap.is_finite()) {
        return None;
    }
    let noise_floor = if sp > 0.0 { (noise_pow / sp).sqrt() } else { 0.0 };
    let residual_samples = if keep_samples { cd.y.iter().zip(&model).map(|(y, m)| y - m - d).collect() } else { vec![] };
    Some(ChannelFit {
        channel: cd.channel,
        gap,
        noise_floor,
        offset: d,
        residual_power: rp,
        signal_power: sp,
        chi2,
        bins: used,
        residual_bins: rb,
        model_bins: mbins.iter().map(|m| m + d).collect(),
        residual_samples,
    })
}

/// Largest noise floor of a channel's gap for the channel to count in [`channel_gap`]: its
/// measured synchronous average stands ≥ 3.3× above the noise of the average.
pub const SIGNAL_NOISE_FLOOR: f64 = 0.3;

/// Channel gap of several runs: the RMS over the runs' channels of each channel's own gap
/// (residual relative to that channel's signal), every channel counting equally, over the
/// channels whose signal stands above the noise (gap noise floor ≤ [`SIGNAL_NOISE_FLOOR`]);
/// the overall gap when there is none. Unlike [`overall_gap`], which pools the channels by
/// their physical scale, it sees an effect that acts on small channels (friction on the
/// OLOA bearing forces and the tooth friction force).
pub fn channel_gap(runs: &[RunData], fits: &[RunFit]) -> f64 {
    let (mut s, mut n) = (0.0, 0usize);
    for f in fits {
        for cf in f.channels.iter().filter(|c| c.noise_floor <= SIGNAL_NOISE_FLOOR && c.gap.is_finite()) {
            s += cf.gap * cf.gap;
            n += 1;
        }
    }
    if n == 0 {
        overall_gap(runs, fits)
    } else {
        (s / n as f64).sqrt()
    }
}

/// Overall gap of several runs: √(Σ residual/scale² ÷ Σ signal/scale²).
pub fn overall_gap(runs: &[RunData], fits: &[RunFit]) -> f64 {
    let (mut num, mut den) = (0.0, 0.0);
    for (r, f) in runs.iter().zip(fits) {
        for (cd, cf) in r.channels.iter().zip(&f.channels) {
            let s2 = (cd.scale * cd.scale).max(f64::MIN_POSITIVE);
            num += cf.residual_power / s2;
            den += cf.signal_power / s2;
        }
    }
    if den > 0.0 {
        (num / den).sqrt()
    } else {
        0.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::diagnose::rundata::bin_harmonics;
    use crate::dynamics::OperatingPoint;
    use std::collections::BTreeMap;
    use std::f64::consts::PI;

    /// A model periodic over `cycles` mesh cycles of `n` samples, with smooth series and
    /// pair loads (pair #1 nonzero in the first half of a cycle, pair #0 in the second).
    fn signals(n: usize, cycles: usize) -> ModelSignals {
        let len = n * cycles;
        let x: Vec<f64> = (0..len).map(|j| (2.0 * PI * 3.0 * j as f64 / n as f64).sin() + 0.3 * (j as f64 * 0.37).cos()).collect();
        let mut series = BTreeMap::new();
        series.insert(Channel::Dte, x);
        let load = |off: f64| (0..len).map(|j| 1.0 + off + (j % n) as f64 / n as f64).collect::<Vec<f64>>();
        ModelSignals {
            ok: true,
            contact_lost: false,
            samples_per_cycle: n,
            cycles,
            mesh_period_s: 1e-3,
            pinion_teeth: 28,
            series,
            pair_load: [load(0.0), load(5.0)],
            pair_friction: [load(1.0), load(2.0)],
        }
    }

    /// A run of one DTE channel sampled at `per_cycle` samples per mesh cycle (not an
    /// integer, so the samples of a bin are not centred in it) over `cycles` cycles, of
    /// the model `sig` at model phase `phi` (no noise; σ set to 1 for the weights).
    fn sampled_run(sig: &ModelSignals, per_cycle: f64, cycles: usize, phi: f64) -> RunData {
        let tp = sig.mesh_period_s;
        let nb = per_cycle.floor() as usize;
        let m = sig.sampler(Channel::Dte, 0);
        let u: Vec<f64> = (0..(per_cycle * cycles as f64) as usize).map(|k| k as f64 / per_cycle).collect();
        let y: Vec<f64> = u.iter().map(|&x| m.at(x + phi)).collect();
        let bin: Vec<usize> = u.iter().map(|&x| ((x.rem_euclid(1.0) * nb as f64).floor() as usize).min(nb - 1)).collect();
        let mut count = vec![0usize; nb];
        let mut sum = vec![0.0; nb];
        for (&b, &v) in bin.iter().zip(&y) {
            count[b] += 1;
            sum[b] += v;
        }
        let avg: Vec<f64> = sum.iter().zip(&count).map(|(s, &c)| s / c as f64).collect();
        let mean = avg.iter().sum::<f64>() / nb as f64;
        let rms_avg = (avg.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / nb as f64).sqrt();
        let cd = ChannelData {
            channel: Channel::Dte,
            t: u.iter().map(|x| x * tp).collect(),
            u: u.clone(),
            y,
            bin,
            nbins: nb,
            count,
            harmonics: bin_harmonics(&avg, nb / 2 - 1),
            avg,
            sigma: 1.0,
            noise_sigma: 1.0,
            rms_avg,
            scale: 1.0,
            sum_y: 0.0,
            sum_yy: 0.0,
        };
        RunData {
            file: "synthetic".into(),
            op: OperatingPoint { torque_nm: 1.0, speed_rad_s: 1.0 },
            torque_nm: 1.0,
            speed_rpm: 1.0,
            mesh_period_s: tp,
            mesh_bins: nb,
            teeth: 28,
            record_cycles: cycles as f64,
            dt: tp / per_cycle,
            channels: vec![cd],
            revolution: false,
            bins_per_cycle: nb,
        }
    }

    /// A sharp mesh-periodic waveform (a pair entering and leaving contact over 1 % of the
    /// cycle): the correlation of bin averages at the bin centres is biased; the
    /// maximum-likelihood phase recovers the true one.
    #[test]
    fn maximum_likelihood_phase_removes_the_bin_centre_bias() {
        let n = 256;
        let x: Vec<f64> = (0..n)
            .map(|j| {
                let u = j as f64 / n as f64;
                ((u - 0.3) / 0.01).tanh() - ((u - 0.75) / 0.01).tanh() + 0.2 * (2.0 * PI * u).sin()
            })
            .collect();
        let mut sig = signals(n, 1);
        sig.series.insert(Channel::Dte, x);
        let mut worst = (0.0f64, 0.0f64);
        for (per_cycle, phi) in [(40.37, 0.123), (35.81, 0.6071), (52.29, 0.9013)] {
            let run = sampled_run(&sig, per_cycle, 16, phi);
            let circ = |a: f64| (a - phi + 0.5).rem_euclid(1.0) - 0.5;
            let corr = align_phase(&run, &sig);
            let ml = refine_phase(&run, &sig, corr);
            println!("{per_cycle} samples/cycle, φ {phi}: correlation {:+.2e}, maximum likelihood {:+.2e}", circ(corr), circ(ml));
            worst = (worst.0.max(circ(corr).abs()), worst.1.max(circ(ml).abs()));
            let fit = |p| compare_run(&run, &sig, 0.0, false, None, p).expect("comparison").chi2;
            assert!(fit(PhaseEstimate::MaximumLikelihood) <= fit(PhaseEstimate::Correlation));
        }
        assert!(worst.1 < 1e-5 && worst.1 < 0.1 * worst.0, "phase errors: correlation {:.2e}, ML {:.2e} cycle", worst.0, worst.1);
    }

    /// The comparison's inner loop gives exactly the sampler's values, over ascending
    /// samples (several per model step, and steps of more than a period), a phase that
    /// wraps, a negative time and a non-finite one.
    #[test]
    fn for_each_at_equals_the_sampler_bit_for_bit() {
        let sig = signals(64, 3);
        let m = sig.sampler(Channel::Dte, 0);
        let mut u: Vec<f64> = (0..5000).map(|k| k as f64 * 0.0137).collect();
        u.extend((0..50).map(|k| 70.0 + k as f64 * 3.7));
        u.extend([1.5, -0.25, f64::NAN, 2.0]);
        for phi in [0.0, 0.37, 2.999, -3.2, 1e3] {
            let mut got = vec![f64::NAN; u.len()];
            m.for_each_at(&u, phi, 0..u.len(), |k, v| got[k] = v);
            for (k, &x) in u.iter().enumerate() {
                assert_eq!(got[k].to_bits(), m.at(x + phi).to_bits(), "φ {phi}, sample {k} at u {x}");
            }
        }
    }

    #[test]
    fn model_harmonics_equal_the_direct_dft() {
        for cycles in [1, 3] {
            let sig = signals(64, cycles);
            let v = &sig.series[&Channel::Dte];
            let c = model_harmonics(&sig, Channel::Dte, 20);
            for (h, &(re, im)) in c.iter().enumerate() {
                let (mut dr, mut di) = (0.0, 0.0);
                for (j, &x) in v.iter().enumerate() {
                    let a = -2.0 * PI * h as f64 * j as f64 / 64.0;
                    dr += x * a.cos() / v.len() as f64;
                    di += x * a.sin() / v.len() as f64;
                }
                assert!((re - dr).abs() < 1e-12 && (im - di).abs() < 1e-12, "h {h}: {re} {im} vs {dr} {di}");
            }
        }
    }

    #[test]
    fn correlation_grid_equals_the_direct_sum() {
        let acc: Vec<(f64, f64)> = (0..32).map(|h| ((h as f64 * 0.7).sin(), (h as f64 * 1.3).cos())).collect();
        let g = correlation_grid(&acc, 512).expect("grid");
        for (i, &v) in g.iter().enumerate() {
            let phi = i as f64 / 512.0;
            let direct: f64 = acc
                .iter()
                .enumerate()
                .skip(1)
                .map(|(h, a)| {
                    let (s, c) = (2.0 * PI * h as f64 * phi).sin_cos();
                    a.0 * c - a.1 * s
                })
                .sum();
            assert!((v - direct).abs() < 1e-10, "φ {phi}: {v} vs {direct}");
        }
        assert!(correlation_grid(&acc, 32).is_none(), "harmonics at or above the grid's Nyquist");
    }

    #[test]
    fn loaded_ranges_hold_every_sample_where_the_tooth_is_loaded() {
        let sig = signals(64, 1);
        let u: Vec<f64> = (0..4000).map(|k| k as f64 * 0.0137).collect();
        let cd = ChannelData {
            channel: Channel::NormalLoadTooth,
            t: u.iter().map(|x| x * 1e-3).collect(),
            u: u.clone(),
            y: vec![0.0; u.len()],
            bin: vec![0; u.len()],
            nbins: 1,
            count: vec![u.len()],
            avg: vec![0.0],
            sigma: 1.0,
            noise_sigma: 1.0,
            rms_avg: 1.0,
            scale: 1.0,
            harmonics: vec![],
            sum_y: 0.0,
            sum_yy: 0.0,
        };
        for (phi, c0) in [(0.0, 0), (0.37, 5), (27.9, 27), (3.5, -2)] {
            let m = sig.sampler(Channel::NormalLoadTooth, c0);
            let inside: Vec<usize> = loaded_ranges(&cd, phi, c0, 28).into_iter().flatten().collect();
            let loaded: Vec<usize> = (0..u.len()).filter(|&k| m.at(u[k] + phi) != 0.0).collect();
            assert!(!loaded.is_empty());
            assert_eq!(inside, loaded, "φ {phi}, entry {c0}");
        }
    }
}
