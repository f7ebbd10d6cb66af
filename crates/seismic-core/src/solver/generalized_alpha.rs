//! Generalised-α (Chung and Hulbert 1993, J. Appl. Mech. 60, 371-375): the inertia evaluated at
//! `t_{n+1−αm}`, the other forces at `t_{n+1−αf}`, with the optimal parameters for a chosen
//! high-frequency spectral radius ρ∞ in [0, 1]: `αm = (2ρ∞ − 1)/(ρ∞ + 1)`, `αf = ρ∞/(ρ∞ + 1)`,
//! `γ = ½ − αm + αf`, `β = ¼ (1 − αm + αf)²`. ρ∞ = 1 (αm = αf = ½) equals Newmark's average
//! acceleration on linear models.

use super::rule::AlphaFamily;

/// The generalised-α rule with high-frequency spectral radius `rho_inf` in [0, 1].
pub fn generalized_alpha(rho_inf: f64) -> AlphaFamily {
    let am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0);
    let af = rho_inf / (rho_inf + 1.0);
    let g = 0.5 - am + af;
    AlphaFamily { name: "generalized-alpha", beta: 0.25 * (g + 0.5) * (g + 0.5), gamma: g, alpha_m: am, alpha_f: af }
}
