//! The exact solution of the Riemann problem for an ideal gas, for the Sod shock tube.

/// A primitive ideal-gas state.
#[derive(Clone, Copy, Debug)]
pub struct Gas {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

/// Exact solution of the Riemann problem for an ideal gas (Toro 2009, "Riemann Solvers and
/// Numerical Methods for Fluid Dynamics", ch. 4): the star pressure by Newton iteration on the
/// pressure function `f(p) = f_L(p) + f_R(p) + u_R - u_L` (Toro's eqs. 4.5-4.7, starting from the
/// two-rarefaction guess), then the wave pattern, sampled at `xi = x/t` (Toro's section 4.5).
pub struct Riemann {
    pub gamma: f64,
    pub left: Gas,
    pub right: Gas,
    pub p_star: f64,
    pub u_star: f64,
}

impl Riemann {
    pub fn new(gamma: f64, left: Gas, right: Gas) -> Riemann {
        let g = gamma;
        // f_K(p) and its derivative: shock branch (p > p_K) or rarefaction branch (Toro 4.6, 4.7).
        let f = |p: f64, s: Gas| -> (f64, f64) {
            let c = (g * s.p / s.rho).sqrt();
            if p > s.p {
                let a = 2.0 / ((g + 1.0) * s.rho);
                let b = (g - 1.0) / (g + 1.0) * s.p;
                let q = (a / (p + b)).sqrt();
                ((p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (b + p)))
            } else {
                let r = p / s.p;
                (
                    2.0 * c / (g - 1.0) * (r.powf((g - 1.0) / (2.0 * g)) - 1.0),
                    r.powf(-(g + 1.0) / (2.0 * g)) / (s.rho * c),
                )
            }
        };
        let (cl, cr) = ((g * left.p / left.rho).sqrt(), (g * right.p / right.rho).sqrt());
        let z = (g - 1.0) / (2.0 * g);
        // Two-rarefaction approximation as the initial guess (Toro 4.46).
        let mut p = ((cl + cr - 0.5 * (g - 1.0) * (right.u - left.u)) / (cl / left.p.powf(z) + cr / right.p.powf(z)))
            .powf(1.0 / z);
        for _ in 0..100 {
            let (fl, dl) = f(p, left);
            let (fr, dr) = f(p, right);
            let next = (p - (fl + fr + right.u - left.u) / (dl + dr)).max(1e-12 * p);
            let change = 2.0 * (next - p).abs() / (next + p);
            p = next;
            if change < 1e-14 {
                break;
            }
        }
        let u = 0.5 * (left.u + right.u) + 0.5 * (f(p, right).0 - f(p, left).0);
        Riemann { gamma, left, right, p_star: p, u_star: u }
    }

    pub fn sound(&self, s: Gas) -> f64 {
        (self.gamma * s.p / s.rho).sqrt()
    }

    /// Density on the star side of the wave facing state `s` (shock or rarefaction).
    pub fn star_density(&self, s: Gas) -> f64 {
        let g = self.gamma;
        let r = self.p_star / s.p;
        if self.p_star > s.p {
            let k = (g - 1.0) / (g + 1.0);
            s.rho * (r + k) / (k * r + 1.0)
        } else {
            s.rho * r.powf(1.0 / g)
        }
    }

    /// The wave positions at time `t` for a left rarefaction and a right shock (Sod):
    /// `(rarefaction head, rarefaction tail, contact, shock)`.
    pub fn fronts(&self, t: f64) -> (f64, f64, f64, f64) {
        let g = self.gamma;
        assert!(self.p_star <= self.left.p && self.p_star > self.right.p, "a left rarefaction and a right shock");
        let cl = self.sound(self.left);
        let c_star_l = cl * (self.p_star / self.left.p).powf((g - 1.0) / (2.0 * g));
        let cr = self.sound(self.right);
        let shock =
            self.right.u + cr * ((g + 1.0) / (2.0 * g) * self.p_star / self.right.p + (g - 1.0) / (2.0 * g)).sqrt();
        ((self.left.u - cl) * t, (self.u_star - c_star_l) * t, self.u_star * t, shock * t)
    }

    /// The exact state at `xi = x/t` (Sod's wave pattern).
    pub fn sample(&self, xi: f64) -> Gas {
        let g = self.gamma;
        let (head, tail, contact, shock) = self.fronts(1.0);
        if xi < head {
            self.left
        } else if xi < tail {
            // Inside the left rarefaction fan (Toro 4.56).
            let cl = self.sound(self.left);
            let c = 2.0 / (g + 1.0) * (cl + 0.5 * (g - 1.0) * (self.left.u - xi));
            let rho = self.left.rho * (c / cl).powf(2.0 / (g - 1.0));
            let u = 2.0 / (g + 1.0) * (cl + 0.5 * (g - 1.0) * self.left.u + xi);
            Gas { rho, u, p: self.left.p * (c / cl).powf(2.0 * g / (g - 1.0)) }
        } else if xi < contact {
            Gas { rho: self.star_density(self.left), u: self.u_star, p: self.p_star }
        } else if xi < shock {
            Gas { rho: self.star_density(self.right), u: self.u_star, p: self.p_star }
        } else {
            self.right
        }
    }
}

/// The classic Sod values (Toro 2009, Table 4.3, test 1: p* = 0.30313, u* = 0.92745): a check of
/// the exact solver itself.
#[test]
fn exact_riemann_solver_reproduces_toro_test_1() {
    let r = Riemann::new(1.4, Gas { rho: 1.0, u: 0.0, p: 1.0 }, Gas { rho: 0.125, u: 0.0, p: 0.1 });
    assert!((r.p_star - 0.30313).abs() < 1e-5, "p* = {}", r.p_star);
    assert!((r.u_star - 0.92745).abs() < 1e-5, "u* = {}", r.u_star);
    assert!((r.star_density(r.left) - 0.42632).abs() < 1e-5);
    assert!((r.star_density(r.right) - 0.26557).abs() < 1e-5);
    // Continuity of the sampled solution across the rarefaction edges.
    let (head, tail, _, _) = r.fronts(1.0);
    assert!((r.sample(head + 1e-12).rho - 1.0).abs() < 1e-9);
    assert!((r.sample(tail - 1e-12).rho - r.star_density(r.left)).abs() < 1e-9);
}
