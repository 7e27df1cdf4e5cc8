//! A measured run prepared for comparison ([`RunData`]): each channel folded onto the
//! mesh cycle (or one pinion revolution) into a synchronous average, with its noise σ,
//! physical scale and mesh harmonics (see [`super::compare`] for the comparison itself).

use crate::dynamics::OperatingPoint;
use crate::measure::{Channel, Run};
use crate::units::rpm_to_rad_s;

/// Mesh bins of the synchronous average (fewer when a cycle has fewer samples).
pub const MESH_BINS: usize = 64;
/// True for the channels periodic over one revolution (one instrumented tooth).
pub fn is_tooth(c: Channel) -> bool {
    matches!(c, Channel::NormalLoadTooth | Channel::FrictionForceTooth)
}

/// One measured channel of a run, prepared for comparison.
#[derive(Debug, Clone)]
pub struct ChannelData {
    /// The channel.
    pub channel: Channel,
    /// Sample times (s, from the record's first sample) of the sampled values.
    pub t: Vec<f64>,
    /// Sample times in mesh cycles (t / T_m).
    pub u: Vec<f64>,
    /// Sampled values.
    pub y: Vec<f64>,
    /// Bin of each sample.
    pub bin: Vec<usize>,
    /// Number of bins (mesh bins, or mesh bins × z_p for one-tooth channels).
    pub nbins: usize,
    /// Samples per bin.
    pub count: Vec<usize>,
    /// Synchronous average per bin (NaN for empty bins).
    pub avg: Vec<f64>,
    /// Noise σ (robust second-difference estimate).
    pub sigma: f64,
    /// Noise σ of the goodness-of-fit test ([`super::gof`]): the same estimate on the
    /// residual of the calibrated nominal model (phase-sorted), so that the curvature of a
    /// sharp signal between phase neighbours does not count as noise (`sigma` until set).
    pub noise_sigma: f64,
    /// RMS of the measured synchronous average about its mean.
    pub rms_avg: f64,
    /// Physical scale (W for forces, W/k̄ for lengths) used to pool channels.
    pub scale: f64,
    /// Ȳ'_h = Σ_b ȳ_b e^{-i2πh x_b}, h = 0…B/2−1 (mesh-periodic channels; for the phase search).
    pub harmonics: Vec<(f64, f64)>,
    /// Σ y and Σ y² over the samples (the entry-cycle search of the one-tooth channels,
    /// `compare::tooth_entry_cycle`, every comparison).
    pub sum_y: f64,
    /// Σ y² over the samples.
    pub sum_yy: f64,
}

/// One measured run, prepared for comparison.
#[derive(Debug, Clone)]
pub struct RunData {
    /// CSV file name.
    pub file: String,
    /// Operating point.
    pub op: OperatingPoint,
    /// Pinion torque (N·m) and speed (rpm), for reports.
    pub torque_nm: f64,
    /// Pinion speed (rpm).
    pub speed_rpm: f64,
    /// Mesh period (s).
    pub mesh_period_s: f64,
    /// Mesh bins.
    pub mesh_bins: usize,
    /// Pinion teeth.
    pub teeth: u32,
    /// Mesh cycles covered by the record.
    pub record_cycles: f64,
    /// Sample step (s).
    pub dt: f64,
    /// The channels present.
    pub channels: Vec<ChannelData>,
    /// Revolution mode: the mesh-periodic channels are folded onto one pinion revolution
    /// (z_p mesh cycles, `bins_per_cycle` bins each) instead of one mesh cycle, so that
    /// once-per-revolution content (spacing error, eccentricity) is resolved.
    pub revolution: bool,
    /// Bins per mesh cycle of the comparison (= `mesh_bins` in mesh mode).
    pub bins_per_cycle: usize,
}

/// Robust noise σ from second differences: median|Δ²y| / (0.6745 √6).
pub fn noise_sigma(y: &[f64]) -> f64 {
    if y.len() < 5 {
        return 0.0;
    }
    let mut d: Vec<f64> = y.windows(3).map(|w| (w[0] - 2.0 * w[1] + w[2]).abs()).filter(|v| v.is_finite()).collect();
    if d.is_empty() {
        return 0.0;
    }
    let mid = d.len() / 2;
    d.select_nth_unstable_by(mid, |a, b| a.total_cmp(b));
    d[mid] / (0.6745 * 6f64.sqrt())
}

/// Noise σ of a mesh-periodic channel: robust second differences of the samples sorted
/// by mesh phase (phase neighbours come from different cycles and differ by a tiny phase,
/// so the signal cancels at any sample rate).
pub fn phase_sorted_sigma(t: &[f64], y: &[f64], period: f64) -> f64 {
    let mut idx: Vec<(f64, f64)> = t.iter().zip(y).map(|(&tk, &v)| ((tk / period).rem_euclid(1.0), v)).collect();
    idx.sort_by(|a, b| a.0.total_cmp(&b.0));
    let ys: Vec<f64> = idx.iter().map(|p| p.1).collect();
    noise_sigma(&ys)
}

/// Ȳ'_h = Σ_b ȳ_b e^{−i2πh x_b}, x_b = (b + ½)/B, h = 0…`h_max`, of the bin averages
/// `avg` (B bins; empty bins skipped).
pub(crate) fn bin_harmonics(avg: &[f64], h_max: usize) -> Vec<(f64, f64)> {
    let nb = avg.len() as f64;
    (0..=h_max)
        .map(|h| {
            let (mut yr, mut yi) = (0.0, 0.0);
            for (bb, &v) in avg.iter().enumerate().filter(|(_, v)| v.is_finite()) {
                let a = -2.0 * std::f64::consts::PI * h as f64 * (bb as f64 + 0.5) / nb;
                yr += v * a.cos();
                yi += v * a.sin();
            }
            (yr, yi)
        })
        .collect()
}

impl RunData {
    /// Prepares a run: `k_mean` is the nominal mean mesh stiffness (for the length scale).
    pub fn new(run: &Run, pair: &crate::geometry::GearPair, k_mean: f64) -> RunData {
        RunData::with_mode(run, pair, k_mean, false)
    }

    /// Bins per mesh cycle of the revolution-synchronous average.
    pub fn revolution_bins_per_cycle(mesh_bins: usize) -> usize {
        (mesh_bins / 4).max(8).min(mesh_bins)
    }

    /// As [`RunData::new`]; with `revolution`, the mesh-periodic channels are compared on
    /// the revolution-synchronous average (the record should span ≥ 1 revolution).
    pub fn with_mode(run: &Run, pair: &crate::geometry::GearPair, k_mean: f64, revolution: bool) -> RunData {
        let speed = rpm_to_rad_s(run.pinion_speed_rpm);
        let op = OperatingPoint { torque_nm: run.pinion_torque_Nm, speed_rad_s: speed };
        let period = pair.mesh_period_s(speed);
        let rec = &run.record;
        let dt = rec.sample_step_s();
        let per_cycle = if dt > 0.0 { period / dt } else { 0.0 };
        let mesh_bins = (per_cycle.floor() as usize).clamp(8, MESH_BINS);
        let teeth = pair.pinion.teeth.max(2);
        let fold = Fold {
            period,
            mesh_bins,
            teeth: teeth as usize,
            revolution,
            t0: rec.time_s.first().copied().unwrap_or(0.0),
            w: run.pinion_torque_Nm / pair.pinion.base_radius_m,
            k_mean,
        };
        let channels = rec.channels.iter().filter_map(|(&ch, vals)| fold.channel(ch, &rec.time_s, vals)).collect();
        RunData {
            file: run.file.clone(),
            op,
            torque_nm: run.pinion_torque_Nm,
            speed_rpm: run.pinion_speed_rpm,
            mesh_period_s: period,
            mesh_bins,
            teeth,
            record_cycles: rec.duration_s() / period,
            dt,
            channels,
            revolution,
            bins_per_cycle: if revolution { RunData::revolution_bins_per_cycle(mesh_bins) } else { mesh_bins },
        }
    }
}

/// How the channels of one run are folded: mesh period (s), mesh bins, pinion teeth,
/// revolution mode, the record's first time (s), the tooth load W = T/r_b (N) and the
/// nominal mean mesh stiffness (N/m) of the length scale.
struct Fold {
    period: f64,
    mesh_bins: usize,
    teeth: usize,
    revolution: bool,
    t0: f64,
    w: f64,
    k_mean: f64,
}

/// Bin averages of `y` by `bin` (`nbins` bins): the counts and the averages (NaN for an
/// empty bin).
fn bin_average(y: &[f64], bin: impl Iterator<Item = usize>, nbins: usize) -> (Vec<usize>, Vec<f64>) {
    let mut count = vec![0usize; nbins];
    let mut sum = vec![0.0; nbins];
    for (k, b) in bin.enumerate() {
        count[b] += 1;
        sum[b] += y[k];
    }
    let avg = sum.iter().zip(&count).map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN }).collect();
    (count, avg)
}

/// RMS of the bin averages about their count-weighted mean (empty bins skipped).
fn rms_about_mean(avg: &[f64], count: &[usize]) -> f64 {
    let (mut m, mut nn) = (0.0, 0.0);
    for (a, &c) in avg.iter().zip(count) {
        if c > 0 {
            m += a * c as f64;
            nn += c as f64;
        }
    }
    m /= nn.max(1.0);
    let mut p = 0.0;
    for (a, &c) in avg.iter().zip(count) {
        if c > 0 {
            p += (a - m).powi(2) * c as f64;
        }
    }
    (p / nn.max(1.0)).sqrt()
}

impl Fold {
    /// One channel folded into its synchronous average; `None` with fewer than 8 samples.
    fn channel(&self, ch: Channel, time_s: &[f64], vals: &[Option<f64>]) -> Option<ChannelData> {
        let (period, mesh_bins, teeth, revolution) = (self.period, self.mesh_bins, self.teeth, self.revolution);
        let mut t = Vec::with_capacity(vals.len());
        let mut y = Vec::with_capacity(vals.len());
        for (k, v) in vals.iter().enumerate() {
            if let (Some(v), Some(tk)) = (v, time_s.get(k)) {
                t.push(tk - self.t0);
                y.push(*v);
            }
        }
        if y.len() < 8 {
            return None;
        }
        let bpc = if revolution { RunData::revolution_bins_per_cycle(mesh_bins) } else { mesh_bins };
        let nbins = if is_tooth(ch) {
            mesh_bins * teeth
        } else if revolution {
            bpc * teeth
        } else {
            mesh_bins
        };
        let fold = if is_tooth(ch) || revolution { period * teeth as f64 } else { period };
        let bin: Vec<usize> = t.iter().map(|&tk| (((tk / fold).rem_euclid(1.0) * nbins as f64).floor() as usize).min(nbins - 1)).collect();
        let (count, avg) = bin_average(&y, bin.iter().copied(), nbins);
        let sigma = noise_sigma(&y);
        let rms_avg = rms_about_mean(&avg, &count);
        let scale = if ch.unit() == "m" { self.w / self.k_mean.max(1.0) } else { self.w };
        let h_max = (mesh_bins / 2).saturating_sub(1).max(1);
        // the mesh-synchronous average (for the mesh-phase search, also in revolution mode)
        let mesh_avg: Vec<f64> = if revolution && !is_tooth(ch) {
            let mesh_bin = t.iter().map(|&tk| (((tk / period).rem_euclid(1.0) * mesh_bins as f64).floor() as usize).min(mesh_bins - 1));
            bin_average(&y, mesh_bin, mesh_bins).1
        } else {
            avg.clone()
        };
        let harmonics = if is_tooth(ch) { vec![] } else { bin_harmonics(&mesh_avg, h_max) };
        let sigma = if is_tooth(ch) { sigma } else { phase_sorted_sigma(&t, &y, fold) };
        let u = t.iter().map(|&tk| tk / period).collect();
        let (sum_y, sum_yy) = (y.iter().sum(), y.iter().map(|v| v * v).sum());
        Some(ChannelData {
            channel: ch,
            t,
            u,
            y,
            bin,
            nbins,
            count,
            avg,
            sigma,
            noise_sigma: sigma,
            rms_avg,
            scale,
            harmonics,
            sum_y,
            sum_yy,
        })
    }
}

/// Sums per bin of consecutive samples, `sums[b] += x` in sample order: the running sum of
/// the current bin is kept in a register while the samples stay in it (a record's
/// consecutive samples mostly share a bin) and written back when they leave it, the same
/// additions in the same order as `sums[b] += x` per sample (bit-identical sums).
#[derive(Default)]
pub(crate) struct BinSum {
    bin: Option<usize>,
    sum: f64,
}

impl BinSum {
    #[inline]
    pub(crate) fn add(&mut self, sums: &mut [f64], b: usize, x: f64) {
        match self.bin {
            Some(cur) if cur == b => self.sum += x,
            _ => {
                self.flush(sums);
                self.bin = Some(b);
                self.sum = sums[b] + x;
            }
        }
    }

    #[inline]
    pub(crate) fn flush(&mut self, sums: &mut [f64]) {
        if let Some(cur) = self.bin.take() {
            sums[cur] = self.sum;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Per-bin sums in a register equal `sums[b] += x` per sample, bit for bit.
    #[test]
    fn bin_sums_equal_the_per_sample_sums() {
        let bins: Vec<usize> = (0..3000).map(|k| (k / 7 + k % 3) % 13).collect();
        let x: Vec<f64> = (0..3000).map(|k| (k as f64 * 0.731).sin() * 1e3 + 0.1).collect();
        let mut direct = [0.0; 13];
        for (&b, &v) in bins.iter().zip(&x) {
            direct[b] += v;
        }
        let (mut sums, mut acc) = (vec![0.0; 13], BinSum::default());
        for (&b, &v) in bins.iter().zip(&x) {
            acc.add(&mut sums, b, v);
        }
        acc.flush(&mut sums);
        assert_eq!(sums.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), direct.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
    }
}
