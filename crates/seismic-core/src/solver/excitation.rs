//! What drives an analysis: a ground acceleration the driver reads at its steps. A record, a
//! generated signal (also a [`GroundMotion`]) and a harmonic are excitations.

use crate::record::GroundMotion;

/// A ground acceleration history, m/s², sampled at a natural interval.
pub trait Excitation: Sync {
    /// Interval of its samples, s; an analysis takes `substeps` steps per interval.
    fn interval_s(&self) -> f64;
    /// Number of intervals from the start to the end.
    fn intervals(&self) -> usize;
    /// Acceleration at analysis step `k` (0 to `intervals() · substeps`) of `substeps` per
    /// interval, m/s².
    fn at_step(&self, k: usize, substeps: usize) -> f64;
    /// Acceleration at time `t_s` (for sub-steps), m/s².
    fn at(&self, t_s: f64) -> f64;
}

impl Excitation for GroundMotion {
    fn interval_s(&self) -> f64 {
        self.dt_s()
    }
    fn intervals(&self) -> usize {
        self.samples_m_s2().len() - 1
    }
    #[inline]
    fn at_step(&self, k: usize, substeps: usize) -> f64 {
        GroundMotion::at_step(self, k, substeps)
    }
    fn at(&self, t_s: f64) -> f64 {
        GroundMotion::at(self, t_s)
    }
}

/// A harmonic ground acceleration `amplitude · sin(ω t)` from rest, m/s².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// Amplitude, m/s².
    pub amplitude_m_s2: f64,
    /// Circular frequency, rad/s.
    pub omega_rad_s: f64,
    /// Interval of the analysis grid, s.
    pub interval_s: f64,
    /// Number of intervals.
    pub intervals: usize,
}

impl Excitation for Harmonic {
    fn interval_s(&self) -> f64 {
        self.interval_s
    }
    fn intervals(&self) -> usize {
        self.intervals
    }
    fn at_step(&self, k: usize, substeps: usize) -> f64 {
        self.at(k as f64 * self.interval_s / substeps as f64)
    }
    fn at(&self, t_s: f64) -> f64 {
        self.amplitude_m_s2 * (self.omega_rad_s * t_s).sin()
    }
}
