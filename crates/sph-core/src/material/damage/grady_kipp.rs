//! Grady-Kipp tensile fragmentation with explicit Weibull flaws, as Benz & Asphaug use it in SPH
//! (Grady & Kipp 1980, Int. J. Rock Mech. Min. Sci. 17, 147; Benz & Asphaug 1994, Icarus 107,
//! 98, section 3; Benz & Asphaug 1995, Comput. Phys. Commun. 87, 253, section 3).
//!
//! **Flaws.** The number of flaws per unit volume that activate at or below a tensile strain
//! `eps` is Weibull's `n(eps) = k eps^m`. A body of volume `V` is given flaws `j = 1, 2, ...` with
//! activation thresholds `eps_j = (j / (k V))^(1/m)`, each assigned to a particle drawn at
//! random, until every particle has at least one (Benz & Asphaug 1995, eq. 11). The draws come
//! from a seeded SplitMix64 generator over the body's particles in their row order, so the
//! flaws are the same on every thread count, restart and platform.
//!
//! **Activation and growth.** The local tensile strain of a particle is `eps = sigma_t / E`, the
//! largest principal value of the undamaged stress `-p I + S` over Young's modulus
//! `E = 9 K G / (3 K + G)` (Benz & Asphaug 1994, eq. 10, where the damaged stress over
//! `(1 - D) E` is the same strain). The flaws with `eps_j <= eps` are active; once one is, a crack
//! grows at `c_g = 0.4 c_l` (`c_l = sqrt((K + 4G/3)/rho0)` the longitudinal sound speed) through
//! the particle's volume of radius `R_s`: `d(D^(1/3))/dt = c_g / R_s` (eq. 9), and a particle of
//! `n` flaws of which `n_act` are active is damaged at most `D <= n_act / n` (section 3.3). `R_s`
//! is the particle's interaction radius, the kernel support `SUPPORT h` (2h, cubic spline).

use crate::math::Real;

/// Grady-Kipp constants of a material.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GradyKipp {
    /// Weibull coefficient `k` (flaws per m^3 at unit strain).
    pub k: Real,
    /// Weibull exponent `m`.
    pub m: Real,
    /// Seed of the flaw generator.
    pub seed: u64,
}

impl GradyKipp {
    /// Activation threshold of flaw `j` (1-based) in a body of volume `v` (m^3):
    /// `eps_j = (j / (k V))^(1/m)`.
    #[inline]
    pub fn threshold(&self, j: u64, volume: Real) -> Real {
        (j as Real / (self.k * volume)).powf(1.0 / self.m)
    }

    /// Draw the flaws of a body of `n` particles and volume `volume` (m^3).
    pub fn flaws(&self, n: usize, volume: Real) -> FlawSet {
        let mut rng = SplitMix64(self.seed);
        let mut per: Vec<Vec<Real>> = vec![Vec::new(); n];
        let mut flawed = 0;
        let mut j = 0u64;
        while flawed < n {
            j += 1;
            let i = rng.below(n as u64) as usize;
            if per[i].is_empty() {
                flawed += 1;
            }
            per[i].push(self.threshold(j, volume));
        }
        FlawSet::from_rows(per)
    }

    /// The damage after `dt` (s) for a particle of damage `d`, local strain `eps`, smoothing
    /// length `h` (m) and `flaws` (its sorted thresholds), with crack speed `c_g` (m/s) and the
    /// kernel support in units of `h`.
    pub fn update(&self, d: Real, eps: Real, flaws: &[Real], dt: Real, c_g: Real, support_h: Real) -> Real {
        let active = flaws.partition_point(|&e| e <= eps);
        if active == 0 {
            return d;
        }
        let cap = active as Real / flaws.len() as Real;
        if d >= cap {
            return d;
        }
        let grown = d.cbrt() + dt * c_g / support_h;
        (grown * grown * grown).min(cap)
    }
}

/// Young's modulus `E = 9 K G / (3 K + G)` (Pa) from the bulk and shear moduli.
#[inline]
pub fn young_modulus(bulk: Real, shear: Real) -> Real {
    9.0 * bulk * shear / (3.0 * bulk + shear)
}

/// The flaw thresholds of every particle, sorted per particle, in compressed rows (CSR).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FlawSet {
    /// Row `i` is `thresholds[offsets[i]..offsets[i + 1]]`.
    pub offsets: Vec<usize>,
    /// Activation strains (dimensionless).
    pub thresholds: Vec<Real>,
}

impl FlawSet {
    fn from_rows(rows: Vec<Vec<Real>>) -> FlawSet {
        let mut f = FlawSet { offsets: vec![0], thresholds: Vec::new() };
        for mut r in rows {
            r.sort_by(Real::total_cmp);
            f.thresholds.extend_from_slice(&r);
            f.offsets.push(f.thresholds.len());
        }
        f
    }
    /// Rows with no flaw (for the particles of bodies without Grady-Kipp).
    pub fn empty_rows(n: usize) -> FlawSet {
        FlawSet { offsets: vec![0; n + 1], thresholds: Vec::new() }
    }
    /// Append the rows of `other`.
    pub fn append(&mut self, other: &FlawSet) {
        let base = self.thresholds.len();
        self.thresholds.extend_from_slice(&other.thresholds);
        self.offsets.extend(other.offsets[1..].iter().map(|o| o + base));
    }
    /// The sorted thresholds of particle `i`.
    pub fn row(&self, i: usize) -> &[Real] {
        &self.thresholds[self.offsets[i]..self.offsets[i + 1]]
    }
    /// Number of rows.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }
    /// True without rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): a small portable generator, the same sequence on every
/// platform.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in `0..n` (Lemire's multiply-shift; the bias is below `n / 2^64`).
    fn below(&mut self, n: u64) -> u64 {
        ((self.next() as u128 * n as u128) >> 64) as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn basalt() -> GradyKipp {
        // Benz & Asphaug (1995) basalt: k = 5e39 m^-3, m = 9 (their Table 1 in cgs, 5e33 cm^-3).
        GradyKipp { k: 5e39, m: 9.0, seed: 7 }
    }

    /// The threshold of flaw j by hand, and every particle gets at least one flaw; the same seed
    /// gives the same flaws, another seed others.
    #[test]
    fn flaw_thresholds_and_assignment() {
        let g = basalt();
        let v = 1e-3;
        let want = (3.0 / (5e39 * 1e-3_f64)).powf(1.0 / 9.0);
        assert!((g.threshold(3, v) - want).abs() < 1e-18);
        let f = g.flaws(500, v);
        assert_eq!(f.len(), 500);
        assert!((0..500).all(|i| !f.row(i).is_empty()));
        assert!((0..500).all(|i| f.row(i).windows(2).all(|w| w[0] <= w[1])));
        // Coupon collector: about n ln n + 0.58 n draws.
        let total = f.thresholds.len() as f64;
        assert!((2500.0..4500.0).contains(&total), "{total} flaws");
        assert_eq!(g.flaws(500, v), f);
        assert_ne!(GradyKipp { seed: 8, ..g }.flaws(500, v), f);
        // The weakest flaw of the body is flaw 1.
        let weakest = f.thresholds.iter().cloned().fold(Real::INFINITY, Real::min);
        assert_eq!(weakest, g.threshold(1, v));
    }

    /// No damage below the weakest flaw of the particle; above it, D^(1/3) grows by dt c_g / R_s
    /// per step, and the growth stops at n_act / n.
    #[test]
    fn activation_and_growth_rate() {
        let g = basalt();
        let flaws = [1e-4, 2e-4, 3e-4, 4e-4];
        let (c_g, r_s) = (2000.0, 1e-3);
        assert_eq!(g.update(0.0, 0.99e-4, &flaws, 1e-8, c_g, r_s), 0.0, "below activation");
        assert_eq!(g.update(0.0, 0.0, &flaws, 1e-8, c_g, r_s), 0.0, "at rest");
        // One flaw active: D^(1/3) = dt c_g / R_s = 0.02 after one step of 1e-8 s.
        let d = g.update(0.0, 1.5e-4, &flaws, 1e-8, c_g, r_s);
        assert!((d.cbrt() - 0.02).abs() < 1e-12, "{d}");
        let d2 = g.update(d, 1.5e-4, &flaws, 1e-8, c_g, r_s);
        assert!((d2.cbrt() - 0.04).abs() < 1e-12);
        // Capped at n_act / n = 1/4 with one active flaw, 3/4 with three.
        assert_eq!(g.update(0.2, 1.5e-4, &flaws, 1e-6, c_g, r_s), 0.25);
        assert_eq!(g.update(0.2, 3.5e-4, &flaws, 1e-6, c_g, r_s), 0.75);
        assert_eq!(g.update(0.9, 9.0, &flaws, 1e-6, c_g, r_s), 1.0);
    }

    /// E = 9KG/(3K+G): for a Poisson ratio of 1/4 (K = 5G/3), E = 2.5 G.
    #[test]
    fn young_modulus_by_hand() {
        assert!((young_modulus(5.0 / 3.0 * 30e9, 30e9) - 75e9).abs() < 1e-3);
    }
}
