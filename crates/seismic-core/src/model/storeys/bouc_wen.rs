//! The Bouc-Wen law without degradation: OpenSees' `BoucWen` with `A = 1` and
//! `δ_A = δ_ν = δ_η = 0`, written in the normalised variable `z` (-1 ≤ z ≤ 1):
//! `F = α k d + (1 - α) k u_y z`, `ż = (ḋ / u_y) [1 - |z|^n (γ + β sgn(ḋ z))]`, `u_y = f_y / k`
//! (OpenSees' `z` is `u_y z`, its `γ` and `β` are `γ / u_y^n` and `β / u_y^n`). Like OpenSees, a
//! step updates `z` by backward Euler, `z_1 = z_0 + (Δd / u_y) Φ(z_1)`,
//! `Φ(z) = 1 - |z|^n (γ + β sgn(Δd z))`, solved here by Newton inside the bracket that holds its
//! root (between `z_0` and ±1, where `β + γ = 1`), and differentiates that update for the
//! consistent tangent.

use super::state::{StoreyState, Trial};
use crate::error::Invalid;

/// Bouc-Wen storey: elastic stiffness (N/m), strength (N), post-yield ratio `α`, exponent `n`,
/// shape parameters `β`, `γ` (all -).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoucWen {
    /// Elastic (initial) stiffness `k`, N/m.
    pub stiffness_n_per_m: f64,
    /// Strength `f_y` (the asymptote of the hysteretic part), N.
    pub yield_force_n: f64,
    /// Post-yield stiffness ratio `α` (0 ≤ α < 1).
    pub alpha: f64,
    /// Exponent `n` (≥ 1): the sharpness of the transition.
    pub exponent: f64,
    /// `β` (with `β + γ = 1`).
    pub beta: f64,
    /// `γ` (`-β ≤ γ ≤ β`).
    pub gamma: f64,
}

/// Default exponent, β and γ (the and a common choice).
pub const DEFAULT_EXPONENT: f64 = 2.0;
/// Default β.
pub const DEFAULT_BETA: f64 = 0.5;
/// Default γ.
pub const DEFAULT_GAMMA: f64 = 0.5;

/// Newton on `z` stops at this change relative to `z` (far below yield `z` is as small as the
/// drift over `u_y`: the test must be relative for the linear limit to hold).
const Z_TOLERANCE: f64 = 1e-15;
/// Most iterations on `z` (Newton converges in a few; bisection, its fallback, in about a
/// hundred at worst).
const Z_ITERATIONS: usize = 200;

impl BoucWen {
    /// Fails unless `n ≥ 1`, `β + γ = 1` and `-β ≤ γ ≤ β`, naming the key.
    pub fn validate(&self) -> Result<(), Invalid> {
        let show = crate::numbers::show;
        if !(self.exponent.is_finite() && self.exponent >= 1.0) {
            return Err(Invalid::key("exponent", format!("exponent = {} must be at least 1", show(self.exponent))));
        }
        if !(self.beta.is_finite() && self.gamma.is_finite() && (self.beta + self.gamma - 1.0).abs() <= 1e-12) {
            return Err(Invalid::key(
                "beta",
                format!(
                    "beta + gamma = {} + {} must equal 1 (the strength is then yield_force_n)",
                    show(self.beta),
                    show(self.gamma)
                ),
            ));
        }
        if !(-self.beta..=self.beta).contains(&self.gamma) {
            return Err(Invalid::key(
                "gamma",
                format!("gamma = {} must lie in [-beta, beta] = [-{b}, {b}]", show(self.gamma), b = show(self.beta)),
            ));
        }
        Ok(())
    }

    /// Force, tangent and `z` at trial drift `drift_m` from the committed state `c`.
    pub fn trial(&self, c: &StoreyState, drift_m: f64) -> Trial {
        let (k, a) = (self.stiffness_n_per_m, self.alpha);
        let u_y = self.yield_force_n / k;
        let step = (drift_m - c.drift_m) / u_y;
        let (z, slope) = self.update_z(c.z, step);
        // dz/dd = Φ(z) / (u_y f'(z)), so (1 - α) k u_y dz/dd = (1 - α) k Φ / f'.
        let tangent_n_per_m = a * k + (1.0 - a) * k * slope;
        Trial { force_n: a * k * drift_m + (1.0 - a) * k * u_y * z, tangent_n_per_m, z }
    }

    /// `Φ(z)` and `dΦ/dz` for a step of sign `direction` (OpenSees' `signum`: -1 at zero).
    #[inline]
    fn phi(&self, z: f64, direction: f64) -> (f64, f64) {
        let n = self.exponent;
        let psi = self.gamma + self.beta * if direction * z > 0.0 { 1.0 } else { -1.0 };
        let az = z.abs();
        // |z|^n and its derivative; the default n = 2 by products (`powf` was most of a step's
        // time: four calls a storey and iteration).
        let (power, d_power) = if n == 2.0 {
            (az * az, 2.0 * z)
        } else {
            let power = az.powf(n);
            (power, if az == 0.0 { 0.0 } else { n * power / az * z.signum() })
        };
        (1.0 - power * psi, -d_power * psi)
    }

    /// Solves `f(z) = z - z_0 - s Φ(z) = 0` (`s = Δd / u_y`) and returns `z` with `Φ(z) / f'(z)`.
    fn update_z(&self, z0: f64, s: f64) -> (f64, f64) {
        let (z, slope, _) = self.solve_z(z0, s);
        (z, slope)
    }

    /// [`BoucWen::update_z`], with the Newton iterations it took.
    fn solve_z(&self, z0: f64, s: f64) -> (f64, f64, usize) {
        if s == 0.0 {
            let (phi, _) = self.phi(z0, -1.0);
            return (z0, phi, 0);
        }
        // f' = 1 - s Φ' ≥ 1 for the admitted β, γ, n, and the root lies between z_0 and the
        // bound ±1 it tends to: Newton kept inside that bracket, bisecting where it would leave.
        let bound = s.signum();
        let (mut lo, mut hi) = if s > 0.0 { (z0.min(bound), bound.max(z0)) } else { (bound.min(z0), z0.max(bound)) };
        let f = |z: f64| {
            let (phi, d_phi) = self.phi(z, s);
            (z - z0 - s * phi, 1.0 - s * d_phi, phi)
        };
        let mut z = z0;
        let mut iterations = 0;
        while iterations < Z_ITERATIONS {
            iterations += 1;
            let (value, slope, _) = f(z);
            let newton = z - value / slope;
            // Converged: Newton's own step is below the tolerance. (Tested before the bracket
            // moves: at the root, rounding flips the sign of `value`, the bracket closes on `z`
            // and would send the next iterate off by bisection; that made 38 iterations of a
            // trial where 3 converge.)
            if value == 0.0 || (newton - z).abs() <= Z_TOLERANCE * newton.abs().max(f64::MIN_POSITIVE) {
                z = newton;
                break;
            }
            if value > 0.0 {
                hi = z;
            } else {
                lo = z;
            }
            z = if newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
            if hi - lo <= Z_TOLERANCE * z.abs().max(f64::MIN_POSITIVE) {
                break;
            }
        }
        let (_, slope, phi) = f(z);
        (z, phi / slope, iterations)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law(n: f64, beta: f64, gamma: f64) -> BoucWen {
        BoucWen { stiffness_n_per_m: 1000.0, yield_force_n: 10.0, alpha: 0.05, exponent: n, beta, gamma }
    }

    /// The update of `z` converges as Newton does (a few iterations) to the root that plain
    /// bisection of `f` finds (an independent solver), over steps of every size and sign from
    /// states across `[-1, 1]`, for the default law and softer ones. (Testing convergence
    /// after moving the bracket took 38 iterations a trial on average.)
    #[test]
    fn the_update_of_z_takes_a_few_newton_iterations_to_the_bisected_root() {
        // Admitted laws only (β + γ = 1 bounds |z| by 1, the bracket's end).
        for l in [law(2.0, 0.5, 0.5), law(1.0, 0.7, 0.3), law(3.0, 0.9, 0.1), law(1.5, 1.0, 0.0)] {
            assert!(l.validate().is_ok(), "{l:?}");
            let (mut total, mut worst) = (0, 0);
            let mut x: u64 = 7;
            let trials = 4000;
            for _ in 0..trials {
                let mut next = || {
                    x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                    (x >> 11) as f64 / (1u64 << 53) as f64
                };
                let z0 = 2.0 * next() - 1.0;
                let step = (next() - 0.5) * 0.2;
                let (z, _, iterations) = l.solve_z(z0, step);
                total += iterations;
                worst = worst.max(iterations);
                // Bisection of f(z) = z - z0 - s Φ(z) over [z0, sign(s)], f increasing.
                let f = |z: f64| z - z0 - step * l.phi(z, step).0;
                let (mut lo, mut hi) = if step > 0.0 { (z0, 1.0) } else { (-1.0, z0) };
                for _ in 0..200 {
                    let mid = 0.5 * (lo + hi);
                    if f(mid) > 0.0 {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                assert!((z - 0.5 * (lo + hi)).abs() <= 1e-14, "z0 = {z0}, s = {step}: {z} against {lo}");
            }
            let mean = total as f64 / trials as f64;
            assert!(mean <= 5.0 && worst <= 10, "{l:?}: {mean} iterations a trial on average, {worst} at worst");
        }
    }

    /// Virgin loading with β + γ = 1 and n = 1 has the closed form `z = 1 - exp(-d / u_y)`.
    #[test]
    fn virgin_loading_follows_the_closed_form_for_n_1() {
        let l = law(1.0, 0.5, 0.5);
        let u_y = 0.01;
        let mut c = StoreyState::default();
        let steps = 100_000;
        for i in 1..=steps {
            let d = 0.05 * i as f64 / steps as f64;
            c = c.committed(d, l.trial(&c, d));
        }
        let exact = 1.0 - (-0.05_f64 / u_y).exp();
        // Backward Euler is first order: its error at 5e-7 u_y per step is about 1e-6.
        assert!((c.z - exact).abs() < 5e-6, "{} vs {exact}", c.z);
    }

    /// The consistent tangent is the derivative of the trial force (central differences).
    #[test]
    fn tangent_is_the_derivative_of_the_force() {
        for (n, beta, gamma) in [(1.0, 0.5, 0.5), (2.0, 0.5, 0.5), (3.0, 0.9, 0.1), (2.0, 0.7, 0.3), (1.5, 1.0, 0.0)] {
            let l = law(n, beta, gamma);
            let c = StoreyState { drift_m: 0.012, force_n: 0.0, z: 0.6, work_j: 0.0 };
            for d in [0.0125, 0.02, 0.008, -0.01] {
                let h = 1e-8;
                let numeric = (l.trial(&c, d + h).force_n - l.trial(&c, d - h).force_n) / (2.0 * h);
                let t = l.trial(&c, d).tangent_n_per_m;
                assert!((numeric - t).abs() < 1e-5 * 1000.0, "n {n} d {d}: {numeric} vs {t}");
            }
        }
    }

    /// `z` never leaves [-1, 1], however large the step.
    #[test]
    fn z_stays_within_its_bounds() {
        let l = law(2.0, 0.5, 0.5);
        let c = StoreyState { z: 0.99, ..StoreyState::default() };
        for d in [1.0, -1.0, 1e3, -1e3] {
            let t = l.trial(&c, d);
            assert!(t.z.abs() <= 1.0 && t.tangent_n_per_m.is_finite(), "{d}: {t:?}");
        }
    }

    #[test]
    fn refuses_parameters_outside_the_admitted_range() {
        assert_eq!(law(0.5, 0.5, 0.5).validate().unwrap_err().key.as_deref(), Some("exponent"));
        assert_eq!(law(2.0, 0.6, 0.5).validate().unwrap_err().key.as_deref(), Some("beta"));
        assert_eq!(law(2.0, 0.4, 0.6).validate().unwrap_err().key.as_deref(), Some("gamma"));
        assert!(law(2.0, 0.5, 0.5).validate().is_ok());
    }
}
