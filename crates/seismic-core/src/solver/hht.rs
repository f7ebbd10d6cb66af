//! HHT-α (Hilber, Hughes and Taylor 1977, Earthquake Eng. Struct. Dyn. 5, 283-292): Newmark's
//! kinematics with `γ = ½ − α`, `β = ¼ (1 − α)²` and the elastic, damping and external forces
//! weighted `(1 + α)` at the step's end and `−α` at its start, α in [−1/3, 0]; second-order,
//! unconditionally stable, with high-frequency spectral radius `ρ∞ = (1 + α)/(1 − α)`.

use super::rule::AlphaFamily;

/// Smallest α of HHT-α's unconditionally stable range.
pub const MIN_ALPHA: f64 = -1.0 / 3.0;

/// The HHT-α rule with `alpha` in [−1/3, 0] (0 is Newmark's average acceleration); in Chung and
/// Hulbert's form αm = 0, αf = −α.
pub fn hht(alpha: f64) -> AlphaFamily {
    let af = -alpha;
    AlphaFamily { name: "hht", beta: 0.25 * (1.0 + af) * (1.0 + af), gamma: 0.5 + af, alpha_m: 0.0, alpha_f: af }
}
