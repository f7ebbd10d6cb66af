//! The settings of the optimised designs (scenario `[design]`): the cost's bands, the bounds
//! of the tunings, the optimisers' settings; the defaults are the paper's.

use super::optim::{DeSettings, GaSettings};

/// A frequency band of the cost, Hz, with its weight (-).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Band {
    /// Lower edge, Hz.
    pub lo_hz: f64,
    /// Upper edge, Hz.
    pub hi_hz: f64,
    /// Weight w_b.
    pub weight: f64,
}

/// Settings of the optimised designs (scenario `[design]`; defaults are the paper's).
#[derive(Debug, Clone, PartialEq)]
pub struct DesignSettings {
    /// Frequency bands of the cost and their weights (paper: 0-5 Hz and 5-10 Hz, w = 0.5).
    pub bands: Vec<Band>,
    /// Bounds of every absorber's frequency ratio (paper: 0.001 to 1).
    pub frequency_ratio_bounds: (f64, f64),
    /// Bounds of every absorber's damping ratio (paper: 0 to 0.2).
    pub damping_ratio_bounds: (f64, f64),
    /// Grid intervals per band before the peaks are refined.
    pub peak_grid: usize,
    /// GA settings (paper Table 2).
    pub ga: GaSettings,
    /// Seed of the GA and the global optimiser.
    pub seed: u64,
    /// Global optimiser settings.
    pub de: DeSettings,
    /// Time-history evaluations allowed to the J1-minimising design.
    pub j1_evaluations: usize,
}

impl Default for DesignSettings {
    fn default() -> Self {
        Self {
            bands: vec![Band { lo_hz: 0.0, hi_hz: 5.0, weight: 0.5 }, Band { lo_hz: 5.0, hi_hz: 10.0, weight: 0.5 }],
            frequency_ratio_bounds: (0.001, 1.0),
            damping_ratio_bounds: (0.0, 0.2),
            peak_grid: 200,
            ga: GaSettings::default(),
            seed: 1,
            de: DeSettings::default(),
            j1_evaluations: 150,
        }
    }
}
