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

/// The table, in CSV column order.
pub const METRICS: [MetricInfo; 10] = [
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
    row(Metric::BearingGearOloaPp, "bearing_gear_oloa_pp_N", "p-p gear OLOA bearing force (N)", Quantity::Force, true, |p| {
        p.metrics.bearing_gear_oloa.pp
    }),
    row(Metric::FrictionPower, "friction_power_W", "friction power loss (W)", Quantity::Power, true, |p| p.metrics.friction_power_w),
    row(Metric::MeshEfficiency, "mesh_efficiency", "mesh efficiency (–)", Quantity::Ratio, true, |p| p.metrics.mesh_efficiency),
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
