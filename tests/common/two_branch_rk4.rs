//! An integration of the two-branch adhesive oscillator independent of the library's:
//! u'' + 2ζu' + g_s(u) = (F̂/n) cos Ωτ with g_s(u) = ((1+u)₊ⁿ − 1)/n − γ on the attached branch
//! and without the −γ detached (docs/theory.md §3.1), by classical RK4 at a fixed step, the
//! events (the pull-off at u = −1 − η and the contact edge u = −1 attached, the jump-in at u = −1
//! detached) located by bisection on the step length.

use std::f64::consts::PI;

pub struct BruteForce {
    pub n: f64,
    pub gamma: f64,
    pub eta: f64,
    pub zeta: f64,
    pub force: f64,
    pub omega: f64,
}

impl BruteForce {
    fn g(&self, attached: bool, u: f64) -> f64 {
        let c = 1.0 + u;
        let rep = if c > 0.0 { c.powf(self.n) } else { 0.0 };
        (rep - 1.0) / self.n - if attached { self.gamma } else { 0.0 }
    }
    fn f(&self, t: f64, y: [f64; 2], attached: bool) -> [f64; 2] {
        [y[1], self.force / self.n * (self.omega * t).cos() - 2.0 * self.zeta * y[1] - self.g(attached, y[0])]
    }
    fn rk4(&self, t: f64, y: [f64; 2], h: f64, a: bool) -> [f64; 2] {
        let add = |y: [f64; 2], k: [f64; 2], s: f64| [y[0] + s * k[0], y[1] + s * k[1]];
        let k1 = self.f(t, y, a);
        let k2 = self.f(t + h / 2.0, add(y, k1, h / 2.0), a);
        let k3 = self.f(t + h / 2.0, add(y, k2, h / 2.0), a);
        let k4 = self.f(t + h, add(y, k3, h), a);
        [
            y[0] + h / 6.0 * (k1[0] + 2.0 * k2[0] + 2.0 * k3[0] + k4[0]),
            y[1] + h / 6.0 * (k1[1] + 2.0 * k2[1] + 2.0 * k3[1] + k4[1]),
        ]
    }
    /// Event levels of u for the branch: (level, switches the branch).
    fn events(&self, attached: bool) -> Vec<(f64, bool)> {
        if attached {
            vec![(-1.0 - self.eta, true), (-1.0, false)]
        } else {
            vec![(-1.0, true)]
        }
    }
    /// From (y, a) at τ = t to τ = t_stop at steps of at most h; returns the state there.
    fn advance(&self, mut t: f64, mut y: [f64; 2], mut a: bool, t_stop: f64, h: f64) -> ([f64; 2], bool) {
        while t < t_stop - 1e-12 {
            let hs = h.min(t_stop - t);
            let y1 = self.rk4(t, y, hs, a);
            // The earliest event crossed in this step.
            let mut hit: Option<(f64, bool)> = None;
            for (level, switch) in self.events(a) {
                let (e0, e1) = (y[0] - level, y1[0] - level);
                if e0 * e1 < 0.0 {
                    let (mut lo, mut hi) = (0.0, 1.0);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if (self.rk4(t, y, mid * hs, a)[0] - level) * e0 > 0.0 {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    if hi * hs > 1e-12 && hit.is_none_or(|(th, _)| hi < th) {
                        hit = Some((hi, switch));
                    }
                }
            }
            match hit {
                Some((theta, switch)) => {
                    y = self.rk4(t, y, theta * hs, a);
                    t += theta * hs;
                    if switch {
                        a = !a;
                    }
                }
                None => {
                    y = y1;
                    t += hs;
                }
            }
        }
        (y, a)
    }
    /// One forcing period from (y, a) at τ = 0, in `steps` steps.
    pub fn period(&self, y: [f64; 2], a: bool, steps: usize) -> ([f64; 2], bool) {
        let t_stop = 2.0 * PI / self.omega;
        self.advance(0.0, y, a, t_stop, t_stop / steps as f64)
    }
    /// The state at τ = kT, k = 1..=periods, from rest at 0, attached.
    pub fn poincare(&self, periods: usize, steps_per_period: usize) -> Vec<([f64; 2], bool)> {
        let period = 2.0 * PI / self.omega;
        let h = period / steps_per_period as f64;
        let (mut y, mut a) = ([0.0, 0.0], true);
        let mut out = Vec::new();
        for k in 1..=periods {
            (y, a) = self.advance((k - 1) as f64 * period, y, a, k as f64 * period, h);
            out.push((y, a));
        }
        out
    }
}
