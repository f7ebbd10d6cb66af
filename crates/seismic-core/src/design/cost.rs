//! The paper's frequency-response cost (Eq. 16): `Σ_b max_{f ∈ band b} (w_b F(f))`, with F the
//! absolute floor amplitude ratio of the small-angle system.

use super::optim::Cost;
use super::settings::DesignSettings;
use crate::frf::FrequencyResponse;
use crate::model::{Absorber, Equations, LinearSystem, Structure, Tuning};

/// What the cost designs: the absorbers a set of tunings gives on the bare building, and the
/// settings it is judged by (what a [`Designer`](super::Designer) knows).
pub trait Tunable: Sync {
    /// Absorber `i` with `tuning`.
    fn absorber(&self, i: usize, tuning: Tuning) -> Absorber;
    /// The bare building as a model.
    fn bare(&self) -> &Structure;
    /// Floor whose response is judged, 1-based.
    fn response_floor(&self) -> usize;
    /// The bands, bounds and peak grid.
    fn settings(&self) -> &DesignSettings;
}

/// The cost as a function of the free absorbers' `[f, ζ]` pairs, the others held fixed.
#[derive(Clone)]
pub struct FrfCost<'a> {
    designer: &'a dyn Tunable,
    fixed: Vec<Option<Tuning>>,
    bounds: Vec<(f64, f64)>,
    /// The bands' edges `(lo_hz, hi_hz)`, as the frequency response takes them.
    edges: Vec<(f64, f64)>,
}

impl<'a> FrfCost<'a> {
    /// The cost over the tunings of `designer` whose entry in `fixed` is None.
    pub fn new(designer: &'a dyn Tunable, fixed: Vec<Option<Tuning>>) -> Self {
        let s = designer.settings();
        let free = fixed.iter().filter(|t| t.is_none()).count();
        let bounds = (0..free).flat_map(|_| [s.frequency_ratio_bounds, s.damping_ratio_bounds]).collect();
        let edges = s.bands.iter().map(|b| (b.lo_hz, b.hi_hz)).collect();
        Self { designer, fixed, bounds, edges }
    }

    /// Every absorber's tuning for the variables `x`.
    pub fn tunings(&self, x: &[f64]) -> Vec<Tuning> {
        let mut k = 0;
        self.fixed
            .iter()
            .map(|t| {
                t.unwrap_or_else(|| {
                    k += 2;
                    Tuning { frequency_ratio: x[k - 2], damping_ratio: x[k - 1] }
                })
            })
            .collect()
    }

    /// The frequency response of the small-angle system with `tunings`; None where the
    /// tunings give no physical absorber (a zero frequency, say).
    pub fn response(&self, tunings: &[Tuning]) -> Option<FrequencyResponse> {
        let d = self.designer;
        let absorbers = tunings.iter().enumerate().map(|(i, t)| d.absorber(i, *t)).collect();
        let structure = d.bare().with_absorbers(absorbers, Equations::Linear).ok()?;
        Some(FrequencyResponse::new(LinearSystem::at_rest(&structure), d.response_floor() - 1))
    }
}

impl std::fmt::Debug for FrfCost<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrfCost").field("fixed", &self.fixed).field("bounds", &self.bounds).finish_non_exhaustive()
    }
}

impl Cost for FrfCost<'_> {
    fn bounds(&self) -> &[(f64, f64)] {
        &self.bounds
    }

    fn cost(&self, x: &[f64]) -> f64 {
        let Some(mut frf) = self.response(&self.tunings(x)) else { return f64::NAN };
        let s = self.designer.settings();
        let peaks = frf.band_peaks(&self.edges, s.peak_grid);
        s.bands.iter().zip(peaks).map(|(b, p)| b.weight * p.amplitude).sum()
    }
}
