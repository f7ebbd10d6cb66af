//! The bilinear law with kinematic hardening: OpenSees' `Steel01` in its three-argument form
//! (`f_y`, `E0 = k`, `b`; no isotropic hardening). The force is the elastic trial
//! `F_c + k (d - d_c)` confined to the band `b k d ± f_y (1 - b)`: a closed-form return map.

use super::state::{StoreyState, Trial};

/// Bilinear storey: elastic stiffness (N/m), strength (N), post-yield stiffness ratio `b` (-).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bilinear {
    /// Elastic stiffness `k`, N/m.
    pub stiffness_n_per_m: f64,
    /// Yield force `f_y`, N.
    pub yield_force_n: f64,
    /// Post-yield stiffness over elastic stiffness, `b` (0 ≤ b < 1).
    pub post_yield_ratio: f64,
}

impl Bilinear {
    /// Force and tangent at trial drift `drift_m` from the committed state `c`.
    #[inline]
    pub fn trial(&self, c: &StoreyState, drift_m: f64) -> Trial {
        let (k, b) = (self.stiffness_n_per_m, self.post_yield_ratio);
        let elastic = c.force_n + k * (drift_m - c.drift_m);
        let hardening = b * k * drift_m;
        let band = self.yield_force_n * (1.0 - b);
        let (upper, lower) = (hardening + band, hardening - band);
        let (force_n, tangent_n_per_m) = if elastic > upper {
            (upper, b * k)
        } else if elastic < lower {
            (lower, b * k)
        } else {
            (elastic, k)
        };
        Trial { force_n, tangent_n_per_m, z: 0.0 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const LAW: Bilinear = Bilinear { stiffness_n_per_m: 1000.0, yield_force_n: 10.0, post_yield_ratio: 0.1 };

    /// Steps the law along `drifts`, committing each.
    fn walk(drifts: &[f64]) -> StoreyState {
        drifts.iter().fold(StoreyState::default(), |c, &d| c.committed(d, LAW.trial(&c, d)))
    }

    #[test]
    fn yields_at_f_y_and_hardens_at_b_k() {
        // Elastic to d_y = 0.01 m, then F = f_y + b k (d - d_y).
        let s = walk(&[0.005, 0.01, 0.03]);
        assert_eq!(s.force_n, 10.0 + 0.1 * 1000.0 * 0.02);
        assert_eq!(LAW.trial(&s, 0.031).tangent_n_per_m, 100.0);
        assert_eq!(LAW.trial(&s, 0.029).tangent_n_per_m, 1000.0);
    }

    #[test]
    fn unloads_elastically_and_yields_back_at_twice_f_y_below() {
        // From F = 12 N at d = 0.03 m, elastic unloading; reverse yield where F reaches
        // b k d - f_y (1 - b): 12 + 1000 (d - 0.03) = 100 d - 9, d = 0.00666… m.
        let s = walk(&[0.01, 0.03]);
        let d_rev = (12.0 - 30.0 + 9.0) / (100.0 - 1000.0);
        let at = LAW.trial(&s, d_rev + 1e-6);
        assert_eq!(at.tangent_n_per_m, 1000.0);
        let beyond = LAW.trial(&s, -0.01);
        assert!((beyond.force_n - (100.0 * -0.01 - 9.0)).abs() < 1e-12);
    }

    #[test]
    fn work_is_the_plastic_work_plus_the_stored_elastic_energy() {
        // An elastic-perfectly-plastic law (b = 0) driven 0 → +0.03 → -0.03 → +0.03 m slides
        // at ±f_y over 0.02 + 0.04 + 0.04 m: 1.0 J of plastic work; it ends at F = f_y holding
        // ½ f_y² / k = 0.05 J.
        let epp = Bilinear { post_yield_ratio: 0.0, ..LAW };
        let legs = [(0.0, 0.03), (0.03, -0.03), (-0.03, 0.03)];
        let n = 4000;
        let mut c = StoreyState::default();
        for (from, to) in legs {
            for i in 1..=n {
                let d = from + (to - from) * i as f64 / n as f64;
                c = c.committed(d, epp.trial(&c, d));
            }
        }
        assert_eq!(c.force_n, 10.0);
        assert!((c.work_j - 1.05).abs() < 1e-6, "{}", c.work_j);
    }
}
