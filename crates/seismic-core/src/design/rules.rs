//! Closed-form tuning rules for one absorber on an equivalent single-mode system of mass ratio μ.
//! Frequency ratio f = ω_d / Ω, damping ratio ζ relative to the absorber's own frequency.

use crate::model::Tuning;

/// Den Hartog's fixed points (Den Hartog 1956, *Mechanical Vibrations*; paper Eqs. 14-15), for
/// harmonic force on, or ground displacement under, an undamped primary mass:
/// `f = 1/(1+μ)`, `ζ² = 3μ / (8(1+μ))`.
pub fn fixed_points(mu: f64) -> Tuning {
    Tuning { frequency_ratio: 1.0 / (1.0 + mu), damping_ratio: (3.0 * mu / (8.0 * (1.0 + mu))).sqrt() }
}

/// Warburton (1982), "Optimum absorber parameters for various combinations of response and
/// excitation parameters", Earthquake Eng. Struct. Dyn. 10, 381-401: harmonic base
/// acceleration, minimum relative displacement of an undamped primary mass:
/// `f = √(1 − μ/2) / (1+μ)`, `ζ = √(3μ / (8(1+μ)(1 − μ/2)))`.
pub fn warburton_harmonic(mu: f64) -> Tuning {
    Tuning {
        frequency_ratio: (1.0 - mu / 2.0).sqrt() / (1.0 + mu),
        damping_ratio: (3.0 * mu / (8.0 * (1.0 + mu) * (1.0 - mu / 2.0))).sqrt(),
    }
}

/// Warburton (1982), as above: white-noise base acceleration, minimum mean-square relative
/// displacement: `f = √(1 − μ/2) / (1+μ)`, `ζ = √(μ(1 − μ/4) / (4(1+μ)(1 − μ/2)))`.
pub fn warburton_white_noise(mu: f64) -> Tuning {
    Tuning {
        frequency_ratio: (1.0 - mu / 2.0).sqrt() / (1.0 + mu),
        damping_ratio: (mu * (1.0 - mu / 4.0) / (4.0 * (1.0 + mu) * (1.0 - mu / 2.0))).sqrt(),
    }
}

/// Sadek, Mohraz, Taylor and Chung (1997), "A method of estimating the parameters of tuned mass
/// dampers for seismic applications", Earthquake Eng. Struct. Dyn. 26, 617-635, with the
/// structural damping ratio ξ of the target mode:
/// `f = (1 − ξ √(μ/(1+μ))) / (1+μ)`, `ζ = ξ/(1+μ) + √(μ/(1+μ))`.
pub fn sadek(mu: f64, structural_damping: f64) -> Tuning {
    let r = (mu / (1.0 + mu)).sqrt();
    Tuning {
        frequency_ratio: (1.0 - structural_damping * r) / (1.0 + mu),
        damping_ratio: structural_damping / (1.0 + mu) + r,
    }
}

/// Nishihara and Asami (2002), "Closed-form solutions to the exact optimizations of dynamic
/// vibration absorbers (minimizations of the maximum amplitude magnification factors)",
/// J. Vib. Acoust. 124, 576-582: the exact H∞ optimum for an undamped primary mass:
/// `f = 2/(1+μ) · √(2(16 + 23μ + 9μ² + 2(2+μ)√(4+3μ)) / (3(64 + 80μ + 27μ²)))`,
/// `ζ = ¼ √((8 + 9μ − 4√(4+3μ)) / (1+μ))`.
pub fn nishihara_asami(mu: f64) -> Tuning {
    let s = (4.0 + 3.0 * mu).sqrt();
    let num = 2.0 * (16.0 + 23.0 * mu + 9.0 * mu * mu + 2.0 * (2.0 + mu) * s);
    let den = 3.0 * (64.0 + 80.0 * mu + 27.0 * mu * mu);
    Tuning {
        frequency_ratio: 2.0 / (1.0 + mu) * (num / den).sqrt(),
        damping_ratio: 0.25 * ((8.0 + 9.0 * mu - 4.0 * s) / (1.0 + mu)).sqrt(),
    }
}
