//! The single-pair stiffness k(s) tabulated at the positions the static model reads.
//!
//! The static model of a design at a torque reads k at the kinematic positions of its
//! candidate pairs, s = τ_i + mλ with τ_i = λ i/n (i = 0 … n − 1, m = 0, 1, 2; n =
//! `static.positions_per_cycle`, λ the base pitch), and its mesh profile reads k at
//! s_j = j h, h = λ/n (`contact::statics`). These positions are the same for every design
//! and torque of a run, so k(s) is interpolated once per pair here instead of at every
//! call. A value is served only for the very position it was computed at (the same bits
//! of s, each of the two expressions above tabulated as such), otherwise the caller
//! interpolates: a hit returns bit for bit what [`SinglePairStiffness::at`] returns.

use crate::compliance::SinglePairStiffness;
use crate::geometry::GearPair;

/// k(s) (N/m, unscaled) at the static model's positions; see the module docs.
#[derive(Clone, Default)]
pub(super) struct StiffnessGrid {
    /// 1/h (1/m); 0 for an empty grid.
    inv_h: f64,
    /// Entry j: (s = j h, k there) and (s = λ (j mod n)/n + ⌊j/n⌋ λ, k there).
    entries: Vec<[f64; 4]>,
}

/// Short: the grid is derived from the stiffness table (which the model's `Debug` shows),
/// so the `Debug` form of a model, hashed by `study::problem_hash`, stays that of its inputs.
impl std::fmt::Debug for StiffnessGrid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "StiffnessGrid({} positions)", self.entries.len())
    }
}

impl StiffnessGrid {
    /// The grid of `pair` with `positions` static positions per mesh cycle over the path
    /// of contact [0, Z] (the only positions where the static model reads k).
    pub(super) fn new(stiffness: &SinglePairStiffness, pair: &GearPair, positions: usize) -> StiffnessGrid {
        let n = positions.max(2);
        let (lambda, z) = (pair.base_pitch_m, pair.path_length_m);
        let h = lambda / n as f64;
        if !(h.is_finite() && h > 0.0 && z.is_finite() && z >= 0.0) {
            return StiffnessGrid::default();
        }
        let count = (z / h).floor() as usize + 2;
        let entries = (0..count)
            .map(|j| {
                let sa = j as f64 * h;
                let (i, m) = (j % n, (j / n) as f64);
                // the static model's expression: τ = λ i/n, s = τ + mλ
                let sb = lambda * i as f64 / n as f64 + m * lambda;
                [sa, stiffness.at(sa), sb, stiffness.at(sb)]
            })
            .collect();
        StiffnessGrid { inv_h: 1.0 / h, entries }
    }

    /// The tabulated k at exactly `s`, or `None` when `s` is not a tabulated position.
    #[inline]
    pub(super) fn get(&self, s: f64) -> Option<f64> {
        let u = s * self.inv_h;
        if u.is_nan() || u < 0.0 {
            return None;
        }
        let e = self.entries.get((u + 0.5) as usize)?;
        if e[0].to_bits() == s.to_bits() {
            Some(e[1])
        } else if e[2].to_bits() == s.to_bits() {
            Some(e[3])
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A hit is the interpolated value itself; positions off the grid are misses.
    #[test]
    fn hits_equal_the_interpolation_and_misses_fall_through() {
        let m = crate::model::PairModel::load(std::path::Path::new("configs/nasa-28t.toml"), None).unwrap();
        let pair = m.pair();
        let n = m.config.statics.positions_per_cycle;
        let g = StiffnessGrid::new(&m.stiffness, pair, n);
        let (lambda, z) = (pair.base_pitch_m, pair.path_length_m);
        let h = lambda / n as f64;
        let mut hits = 0;
        for i in 0..n {
            for mm in [0.0, 1.0] {
                let s = lambda * i as f64 / n as f64 + mm * lambda;
                if s <= z {
                    assert_eq!(g.get(s).map(f64::to_bits), Some(m.stiffness.at(s).to_bits()), "s = {s}");
                    hits += 1;
                }
            }
        }
        for j in 0..=((z / h) as usize) {
            let s = j as f64 * h;
            assert_eq!(g.get(s).map(f64::to_bits), Some(m.stiffness.at(s).to_bits()), "s = {s}");
        }
        assert!(hits > n, "the path of contact holds more than one cycle of positions");
        for s in [0.3 * h, z - 0.49 * h, -h, f64::NAN, 10.0 * z] {
            assert_eq!(g.get(s), None, "s = {s}");
        }
    }
}
