//! Single-tooth-pair mesh stiffness along the path of contact.
//!
//! 1/k(s) = 1/k_h + Σ_{pinion, gear} (1/k_b + 1/k_s + 1/k_a + 1/k_f)(s), the series
//! combination of the potential-energy method (Yang & Lin 1987; Tian 2004; Chen & Shao
//! 2011) with the fillet-foundation term of Sainsot et al. (2004).

use super::energy::{foundation_compliance, hertz_compliance, LoadPoint, ToothIntegrals};
use super::profile::ToothProfile;
use super::{ComplianceError, ContactPath, ToothBlank};

/// Stiffness of one tooth pair tabulated along the path of contact.
#[allow(non_snake_case)]
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SinglePairStiffness {
    /// Positions from A along the line of action (m), strictly increasing.
    pub s_m: Vec<f64>,
    /// Single-pair stiffness at each position (N/m, whole face width).
    pub k_N_per_m: Vec<f64>,
    /// Where the values come from (model and parameters, or the table file).
    pub source: String,
}

impl SinglePairStiffness {
    /// Stiffness at `s_m` by linear interpolation, clamped to the end values outside the
    /// table. NaN for an empty table or a NaN position.
    pub fn at(&self, s_m: f64) -> f64 {
        let n = self.s_m.len().min(self.k_N_per_m.len());
        if n == 0 || s_m.is_nan() {
            return f64::NAN;
        }
        if n == 1 || s_m <= self.s_m[0] {
            return self.k_N_per_m[0];
        }
        if s_m >= self.s_m[n - 1] {
            return self.k_N_per_m[n - 1];
        }
        // First index with s > s_m (≥ 1 here).
        let j = first_above(&self.s_m[..n], s_m).clamp(1, n - 1);
        let (s0, s1) = (self.s_m[j - 1], self.s_m[j]);
        let (k0, k1) = (self.k_N_per_m[j - 1], self.k_N_per_m[j]);
        if s1 > s0 {
            k0 + (k1 - k0) * (s_m - s0) / (s1 - s0)
        } else {
            k1
        }
    }
    /// Smallest tabulated stiffness (N/m); NaN if empty.
    pub fn min(&self) -> f64 {
        self.k_N_per_m.iter().copied().fold(f64::NAN, f64::min)
    }
    /// Largest tabulated stiffness (N/m); NaN if empty.
    pub fn max(&self) -> f64 {
        self.k_N_per_m.iter().copied().fold(f64::NAN, f64::max)
    }
    /// Position (m from A) of the largest tabulated stiffness; NaN if empty.
    pub fn argmax_s(&self) -> f64 {
        let mut best = (f64::NAN, f64::NEG_INFINITY);
        for (&s, &k) in self.s_m.iter().zip(&self.k_N_per_m) {
            if k > best.1 {
                best = (s, k);
            }
        }
        best.0
    }
}

/// The first index `j` of the increasing `s` with `s[j] > x` (`s.len()` if none): the same
/// index as `s.partition_point(|&v| v <= x)`, found from the guess of an evenly spaced
/// table (the analytical k(s) is one; a measured table need not be) and a walk to the
/// exact index, so an evenly spaced table costs O(1) instead of a binary search. The
/// stiffness is read this way at every mesh position of every static solution (the
/// dominant call of an `optimize` run's static side).
fn first_above(s: &[f64], x: f64) -> usize {
    let n = s.len();
    if n < 2 {
        return s.partition_point(|&v| v <= x);
    }
    let span = s[n - 1] - s[0];
    let guess = (x - s[0]) / span * (n - 1) as f64;
    if !(guess.is_finite() && span > 0.0) {
        return s.partition_point(|&v| v <= x);
    }
    let mut j = (guess.max(0.0) as usize).min(n);
    // one or two steps for an evenly spaced table; an uneven one falls back to the search
    for _ in 0..4 {
        if j < n && s[j] <= x {
            j += 1;
        } else if j > 0 && s[j - 1] > x {
            j -= 1;
        } else {
            return j;
        }
    }
    s.partition_point(|&v| v <= x)
}

/// Compliances (m/N) of one tooth at one contact position.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ToothCompliances {
    /// Bending 1/k_b.
    pub bending: f64,
    /// Shear 1/k_s.
    pub shear: f64,
    /// Axial compression 1/k_a.
    pub axial: f64,
    /// Fillet foundation 1/k_f.
    pub foundation: f64,
}

impl ToothCompliances {
    /// Sum of the four terms (m/N).
    pub fn total(&self) -> f64 {
        self.bending + self.shear + self.axial + self.foundation
    }
}

/// Breakdown of the single-pair compliance at one position (all m/N).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CompliancesBreakdown {
    /// Position from A (m).
    pub s_m: f64,
    /// Hertzian contact 1/k_h.
    pub hertz: f64,
    /// Pinion tooth terms.
    pub pinion: ToothCompliances,
    /// Gear tooth terms.
    pub gear: ToothCompliances,
}

impl CompliancesBreakdown {
    /// Total compliance 1/k (m/N).
    pub fn total(&self) -> f64 {
        self.hertz + self.pinion.total() + self.gear.total()
    }
    /// Single-pair stiffness k = 1/total (N/m).
    pub fn stiffness(&self) -> f64 {
        1.0 / self.total()
    }
}

fn check_base_radius(path_rb: f64, prof: &ToothProfile, field: &str) -> Result<(), ComplianceError> {
    let rb = prof.base_radius_m();
    if (path_rb - rb).abs() > 1e-6 * rb {
        return Err(ComplianceError::invalid(
            "contact path",
            field,
            path_rb,
            format!("differs from the {} blank's base radius m z cos(α)/2 = {rb} m", prof.name()),
        ));
    }
    Ok(())
}

/// One pair, ready to evaluate at any position: both profiles and their
/// load-independent integrals ([`ToothIntegrals`]), built once.
struct Pair {
    p: (ToothProfile, ToothIntegrals),
    g: (ToothProfile, ToothIntegrals),
    path: ContactPath,
    hertz: f64,
}

impl Pair {
    fn new(p: &ToothBlank, g: &ToothBlank, path: &ContactPath, n: usize) -> Result<Self, ComplianceError> {
        path.validate()?;
        let pp = ToothProfile::new(p, "pinion")?;
        let gp = ToothProfile::new(g, "gear")?;
        check_base_radius(path.base_radius_p_m, &pp, "base_radius_p_m")?;
        check_base_radius(path.base_radius_g_m, &gp, "base_radius_g_m")?;
        // the integrals depend on the blank only: an equal gear (a 1:1 pair) shares them
        let ip = ToothIntegrals::new(&pp, n);
        let ig = if p == g { ip.clone() } else { ToothIntegrals::new(&gp, n) };
        Ok(Pair { hertz: hertz_compliance(p, g, path.face_width_m), p: (pp, ip), g: (gp, ig), path: *path })
    }

    fn tooth((prof, integrals): &(ToothProfile, ToothIntegrals), roll: f64, b: f64) -> Result<ToothCompliances, ComplianceError> {
        let load = LoadPoint::new(prof, roll)?;
        let (bending, shear, axial) = integrals.compliances(prof, &load, b);
        Ok(ToothCompliances { bending, shear, axial, foundation: foundation_compliance(prof, &load, b) })
    }

    fn breakdown(&self, s: f64) -> Result<CompliancesBreakdown, ComplianceError> {
        let z = self.path.path_length_m;
        let tol = 1e-9_f64.max(1e-6 * z);
        if !(s.is_finite() && s >= -tol && s <= z + tol) {
            return Err(ComplianceError::invalid("contact path", "s_m", s, format!("must lie on the path [0, {z}] m")));
        }
        let s = s.clamp(0.0, z);
        let b = self.path.face_width_m;
        Ok(CompliancesBreakdown {
            s_m: s,
            hertz: self.hertz,
            pinion: Self::tooth(&self.p, self.path.pinion_roll_m(s), b)?,
            gear: Self::tooth(&self.g, self.path.gear_roll_m(s), b)?,
        })
    }
}

fn check_counts(n_points: usize, n_integration: usize) -> Result<(), ComplianceError> {
    if n_points < 2 {
        return Err(ComplianceError::invalid("analytical stiffness", "n_points", n_points as f64, "must be at least 2"));
    }
    if n_integration < 1 {
        return Err(ComplianceError::invalid("analytical stiffness", "n_integration", n_integration as f64, "must be at least 1"));
    }
    Ok(())
}

/// Compliance breakdown at position `s_m` from A (m), each term in m/N.
/// `n_integration`: Gauss–Legendre panels (3 points each) per tooth section (fillet;
/// involute from the form to the tip circle, the panel holding the contact cut there,
/// see [`ToothIntegrals`]). Errors: invalid inputs, `s_m` off the path, contact off a tooth's
/// active profile.
pub fn breakdown_at(
    p: &ToothBlank,
    g: &ToothBlank,
    path: &ContactPath,
    s_m: f64,
    n_integration: usize,
) -> Result<CompliancesBreakdown, ComplianceError> {
    check_counts(2, n_integration)?;
    Pair::new(p, g, path, n_integration)?.breakdown(s_m)
}

/// Analytical single-pair stiffness at `n_points` equally spaced positions from A
/// (s = 0) to D (s = Z), from the real rack-cut tooth profiles of both gears.
///
/// 1/k = 1/k_h + Σ_{pinion, gear} (1/k_b + 1/k_s + 1/k_a + 1/k_f): bending, shear and
/// axial compression of the tooth as a non-uniform cantilever (Yang & Lin 1987; Tian
/// 2004; Chen & Shao 2011), fillet foundation (Sainsot et al. 2004), Hertz (Yang & Sun
/// 1985). See [`super::energy`] for each term. `n_integration` panels per section; the
/// load-independent integrals of each tooth ([`ToothIntegrals`]) are computed once and
/// reused at every position.
pub fn analytical(
    p: &ToothBlank,
    g: &ToothBlank,
    path: &ContactPath,
    n_points: usize,
    n_integration: usize,
) -> Result<SinglePairStiffness, ComplianceError> {
    check_counts(n_points, n_integration)?;
    let pair = Pair::new(p, g, path, n_integration)?;
    let z = path.path_length_m;
    let mut s_m = Vec::with_capacity(n_points);
    let mut k = Vec::with_capacity(n_points);
    for i in 0..n_points {
        let s = z * i as f64 / (n_points - 1) as f64;
        let bd = pair.breakdown(s)?;
        let kk = bd.stiffness();
        if !(kk.is_finite() && kk > 0.0) {
            return Err(ComplianceError::geometry(
                "analytical stiffness",
                format!("non-positive or non-finite stiffness {kk} N/m at s = {s} m"),
            ));
        }
        s_m.push(s);
        k.push(kk);
    }
    Ok(SinglePairStiffness {
        s_m,
        k_N_per_m: k,
        source: format!(
            "analytical: potential energy (Yang & Lin 1987, Tian 2004, Chen & Shao 2011) on the rack-cut \
             profile (trochoid fillet), Sainsot et al. 2004 foundation, Hertz (Yang & Sun 1985); \
             z = {}/{}, b = {} m, {n_points} points, {n_integration} panels",
            p.teeth, g.teeth, path.face_width_m
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The O(1) index is the binary search's on even, uneven, repeated and clamped
    /// positions, so `at` interpolates between the same two table values.
    #[test]
    fn first_above_is_the_partition_point() {
        let even: Vec<f64> = (0..201).map(|i| 0.0147 * i as f64 / 200.0).collect();
        let uneven: Vec<f64> = (0..50).map(|i| (i as f64 / 49.0).powi(3)).collect();
        let repeated = vec![0.0, 1.0, 1.0, 2.0, 3.0];
        for s in [&even, &uneven, &repeated] {
            let (lo, hi) = (s[0], s[s.len() - 1]);
            let xs = (0..=1000).map(|i| lo - 0.1 * (hi - lo) + 1.2 * (hi - lo) * i as f64 / 1000.0).chain(s.iter().copied());
            for x in xs {
                assert_eq!(first_above(s, x), s.partition_point(|&v| v <= x), "x = {x}");
            }
        }
        assert_eq!(first_above(&[1.0], 0.5), 0);
        assert_eq!(first_above(&[1.0], 1.5), 1);
    }
}
