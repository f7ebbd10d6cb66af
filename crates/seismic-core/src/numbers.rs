//! Numbers as people read them: decimal values computed in binary (0.12 × 1.1, a gal value in
//! m/s²) carry float noise in their last digits (0.13200000000000003); rounding to 12
//! significant digits gives back the decimal meant, far below any accuracy this tool claims.

/// `x` rounded to 12 significant digits (NaN and infinities unchanged).
pub fn tidy(x: f64) -> f64 {
    if !x.is_finite() || x == 0.0 {
        return x;
    }
    format!("{x:.11e}").parse().unwrap_or(x)
}

/// `x` tidied and written in the shortest form that reads back to the tidied value, in
/// scientific notation (`-3.61e-1`), for data columns.
pub fn sci(x: f64) -> String {
    format!("{:e}", tidy(x))
}

/// `x` for a message: plain decimals in the everyday range (`0.06`, `1000`, `0`), scientific
/// notation outside it (`1e-15`, `1e300`), always the shortest form that reads back to `x`.
pub fn show(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e15).contains(&x.abs()) {
        x.to_string()
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimal_values_lose_their_noise() {
        assert_eq!(tidy(0.12 * 1.1).to_string(), "0.132");
        assert_eq!(tidy(0.1 + (0.5 - 0.1) * 1.0 / 3.0).to_string(), "0.233333333333");
        // 36811 × 980665 = 36 099 259 315 exactly.
        assert_eq!(sci(-0.036811 * 9.80665), "-3.6099259315e-1");
        assert_eq!(sci(-0.0368115 * 9.80665 * 0.0 - 0.361), "-3.61e-1");
        assert!(tidy(f64::NAN).is_nan());
        assert_eq!(tidy(0.0), 0.0);
        assert_eq!(
            [show(0.0), show(0.06), show(1000.0), show(1e-15), show(1e300)],
            ["0", "0.06", "1000", "1e-15", "1e300"]
        );
    }
}
