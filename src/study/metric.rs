//! The one table of point metrics: what a study reports at every operating point.
//!
//! Each [`Metric`] has one row here: its output key (CSV column and JSON key, following
//! the README's naming rule: the quantity's name and its SI unit as a suffix, `_m`, `_N`,
//! `_W`; dimensionless quantities carry no suffix), a label for figures and reports, its
//! physical dimension, whether it needs the dynamic model, and how it is read off a
//! [`PointResult`]. The CSV, the JSON, the objective terms and the figure axes all take
//! these from the table, so a new metric is one variant plus one row.

use super::PointResult;

/// Physical dimension of a metric (sets its unit suffix and, in objectives, its floor).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    /// A small length or displacement (m).
    Length,
    /// A force (N).
    Force,
    /// A power (W).
    Power,
    /// Dimensionless.
    Ratio,
}

/// A metric of one design at one operating point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Metric {
    /// p-p static transmission error of the loaded static model (m).
    StePp,
    /// p-p dynamic transmission error δ (m).
    DtePp,
    /// p-p combined normal load ΣN_i (N), seed Fig. 11.
    NormalLoadPp,
    /// p-p combined friction force ΣF_i (N), seed Fig. 12.
    FrictionForcePp,
    /// p-p pinion bearing force along the LOA F_pbx (N), seed Fig. 13.
    BearingLoaPp,
    /// p-p pinion bearing force off the LOA F_pby (N), seed Fig. 14.
    BearingOloaPp,
    /// Mean pinion bearing force along the LOA (N) (= ⟨ΣN⟩).
    BearingLoaMean,
    /// p-p gear bearing force off the LOA F_gby (N).
    BearingGearOloaPp,
    /// Mean friction power dissipated in the mesh (W).
    FrictionPower,
    /// Mesh efficiency 1 − P_loss/(T_p Ω_p) (dimensionless).
    MeshEfficiency,
    /// Amplitude of mesh order `order` (1–3) of a signal: the single-sided FFT amplitude
    /// over whole mesh periods ([`crate::metrics::harmonic_amplitudes`]). A p-p value is
    /// dominated by the ringing after the Coulomb jump at the pitch point; the mesh-order
    /// amplitudes separate the periodic excitation from it.
    Harmonic(Signal, u8),
}

/// A periodic signal of the steady state whose mesh-order amplitudes are metrics.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Signal {
    /// DTE δ (m).
    Dte,
    /// ΣN (N).
    NormalLoad,
    /// ΣF (N).
    FrictionForce,
    /// Pinion LOA bearing force F_pbx (N).
    BearingLoa,
    /// Pinion OLOA bearing force F_pby (N).
    BearingOloa,
}

/// One row of the metric table.
#[derive(Debug, Clone, Copy)]
pub struct MetricInfo {
    /// The metric.
    pub metric: Metric,
    /// CSV column and JSON key (name + SI unit suffix).
    pub key: &'static str,
    /// Label for figures and tables (with the unit as displayed).
    pub label: &'static str,
    /// Dimension.
    pub quantity: Quantity,
    /// Needs the dynamic model (false: the static model gives it).
    pub dynamic: bool,
    /// Its value at a point (SI; NaN where not computed).
    pub value: fn(&PointResult) -> f64,
}

/// A row of the mesh-order amplitude of `$field` (a [`crate::metrics::SignalStats`] of
/// [`crate::metrics::DynamicMetrics`]), order `$h` (1-based).
macro_rules! harmonic {
    ($signal:ident, $h:literal, $key:literal, $label:literal, $q:ident, $field:ident) => {
        row(Metric::Harmonic(Signal::$signal, $h), $key, $label, Quantity::$q, true, |p| {
            p.metrics.$field.harmonics.get($h - 1).copied().unwrap_or(f64::NAN)
        })
    };
}

/// Number of rows of [`METRICS`] that `sweep.csv` has carried since its first version:
/// they keep their column positions (before `status`), newer rows follow the status columns.
pub const LEGACY_CSV_METRICS: usize = 9;

/// The table, in CSV column order.
pub const METRICS: [MetricInfo; 25] = [
    row(Metric::StePp, "ste_pp_m", "p-p STE (m)", Quantity::Length, false, |p| p.ste_pp_m),
    row(Metric::DtePp, "dte_pp_m", "p-p DTE (m)", Quantity::Length, true, |p| p.metrics.dte.pp),
    row(Metric::NormalLoadPp, "normal_load_pp_N", "p-p ΣN (N)", Quantity::Force, true, |p| p.metrics.normal_load_total.pp),
    row(Metric::FrictionForcePp, "friction_force_pp_N", "p-p ΣF (N)", Quantity::Force, true, |p| p.metrics.friction_force_total.pp),
    row(Metric::BearingLoaPp, "bearing_loa_pp_N", "p-p LOA bearing force (N)", Quantity::Force, true, |p| p.metrics.bearing_pinion_loa.pp),
    row(Metric::BearingOloaPp, "bearing_oloa_pp_N", "p-p OLOA bearing force (N)", Quantity::Force, true, |p| {
        p.metrics.bearing_pinion_oloa.pp
    }),
    row(Metric::BearingLoaMean, "bearing_loa_mean_N", "mean LOA bearing force (N)", Quantity::Force, true, |p| {
        p.metrics.bearing_pinion_loa.mean
    }),
    row(Metric::FrictionPower, "friction_power_W", "friction power loss (W)", Quantity::Power, true, |p| p.metrics.friction_power_w),
    row(Metric::MeshEfficiency, "mesh_efficiency", "mesh efficiency (–)", Quantity::Ratio, true, |p| p.metrics.mesh_efficiency),
    row(Metric::BearingGearOloaPp, "bearing_gear_oloa_pp_N", "p-p gear OLOA bearing force (N)", Quantity::Force, true, |p| {
        p.metrics.bearing_gear_oloa.pp
    }),
    harmonic!(Dte, 1, "dte_h1_m", "DTE, mesh order 1 (m)", Length, dte),
    harmonic!(Dte, 2, "dte_h2_m", "DTE, mesh order 2 (m)", Length, dte),
    harmonic!(Dte, 3, "dte_h3_m", "DTE, mesh order 3 (m)", Length, dte),
    harmonic!(NormalLoad, 1, "normal_load_h1_N", "ΣN, mesh order 1 (N)", Force, normal_load_total),
    harmonic!(NormalLoad, 2, "normal_load_h2_N", "ΣN, mesh order 2 (N)", Force, normal_load_total),
    harmonic!(NormalLoad, 3, "normal_load_h3_N", "ΣN, mesh order 3 (N)", Force, normal_load_total),
    harmonic!(FrictionForce, 1, "friction_force_h1_N", "ΣF, mesh order 1 (N)", Force, friction_force_total),
    harmonic!(FrictionForce, 2, "friction_force_h2_N", "ΣF, mesh order 2 (N)", Force, friction_force_total),
    harmonic!(FrictionForce, 3, "friction_force_h3_N", "ΣF, mesh order 3 (N)", Force, friction_force_total),
    harmonic!(BearingLoa, 1, "bearing_loa_h1_N", "F_LOA, mesh order 1 (N)", Force, bearing_pinion_loa),
    harmonic!(BearingLoa, 2, "bearing_loa_h2_N", "F_LOA, mesh order 2 (N)", Force, bearing_pinion_loa),
    harmonic!(BearingLoa, 3, "bearing_loa_h3_N", "F_LOA, mesh order 3 (N)", Force, bearing_pinion_loa),
    harmonic!(BearingOloa, 1, "bearing_oloa_h1_N", "F_OLOA, mesh order 1 (N)", Force, bearing_pinion_oloa),
    harmonic!(BearingOloa, 2, "bearing_oloa_h2_N", "F_OLOA, mesh order 2 (N)", Force, bearing_pinion_oloa),
    harmonic!(BearingOloa, 3, "bearing_oloa_h3_N", "F_OLOA, mesh order 3 (N)", Force, bearing_pinion_oloa),
];

const fn row(
    metric: Metric,
    key: &'static str,
    label: &'static str,
    quantity: Quantity,
    dynamic: bool,
    value: fn(&PointResult) -> f64,
) -> MetricInfo {
    MetricInfo { metric, key, label, quantity, dynamic, value }
}

impl Metric {
    /// Its row of [`METRICS`].
    pub fn info(self) -> &'static MetricInfo {
        METRICS.iter().find(|r| r.metric == self).expect("every metric has a row in METRICS")
    }

    /// CSV column / JSON key.
    pub fn key(self) -> &'static str {
        self.info().key
    }

    /// Value at a point (SI).
    pub fn of(self, p: &PointResult) -> f64 {
        (self.info().value)(p)
    }

    /// Needs the dynamic model.
    pub fn needs_dynamics(self) -> bool {
        self.info().dynamic
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_metric_has_one_row_and_its_key_names_its_unit() {
        for (i, r) in METRICS.iter().enumerate() {
            assert_eq!(METRICS.iter().filter(|o| o.metric == r.metric).count(), 1, "{:?}", r.metric);
            assert!(METRICS[..i].iter().all(|o| o.key != r.key), "duplicate key {}", r.key);
            let suffix_ok = match r.quantity {
                Quantity::Length => r.key.ends_with("_m"),
                Quantity::Force => r.key.ends_with("_N"),
                Quantity::Power => r.key.ends_with("_W"),
                Quantity::Ratio => !["_m", "_N", "_W", "_s"].iter().any(|s| r.key.ends_with(s)),
            };
            assert!(suffix_ok, "{} does not carry the unit of {:?}", r.key, r.quantity);
            assert_eq!(r.metric.key(), r.key);
        }
    }
}
