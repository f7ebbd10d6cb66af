//! Frequency response of the small-angle system (docs/model.md §5): the absolute amplitude of a
//! floor over the amplitude of a harmonic ground displacement, by a direct complex solve of
//! `(K − ω² M + i ω C) X = ω² b X_g` (relative motion) plus 1. Valid for any damping, classical
//! or not. Trailing DOFs that couple only to the others (the absorbers, each on its own floor)
//! are condensed out exactly at every frequency, so the complex solve is the size of the floors.

use crate::lanes::{F64x4, Real};
use crate::model::LinearSystem;

/// A complex number whose parts hold one value or one per lane ([`crate::lanes`]).
#[derive(Debug, Clone, Copy, Default)]
struct Cx<T> {
    re: T,
    im: T,
}

impl<T: Real> Cx<T> {
    #[inline(always)]
    fn new(re: T, im: T) -> Self {
        Self { re, im }
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        Self::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }
    /// `self / o` as `self · conj(o) / |o|²`.
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let d = o.re * o.re + o.im * o.im;
        Self::new((self.re * o.re + self.im * o.im) / d, (self.im * o.re - self.re * o.im) / d)
    }
    /// `|re| + |im|`: the pivoting size.
    #[inline(always)]
    fn norm1(self) -> T {
        self.re.abs() + self.im.abs()
    }
    /// `where ? a : b`, lanewise.
    #[inline(always)]
    fn select(mask: T::Mask, a: Self, b: Self) -> Self {
        Self::new(T::select(mask, a.re, b.re), T::select(mask, a.im, b.im))
    }
}

/// Gaussian elimination with partial pivoting on the `p × p` system in `a` (row-major) and `b`,
/// lanewise; overwrites `b[from..]` with those unknowns of the solution (the back substitution
/// stops at `from`: the unknowns above it are not needed). The mask holds where a lane's matrix
/// is singular to working precision (a pivot below `1e-14` of the largest entry).
#[inline(always)]
fn solve_pivoted<T: Real>(a: &mut [Cx<T>], b: &mut [Cx<T>], p: usize, from: usize) -> T::Mask {
    let mut scale = T::splat(0.0);
    for v in a.iter() {
        scale = v.norm1().max_nan(scale);
    }
    let tiny = T::splat(1e-14) * scale;
    let mut singular = !scale.finite() | !scale.greater(T::splat(0.0));
    for col in 0..p {
        // The first row with the largest pivot, lanewise, swapped into row `col`.
        let (mut best, mut at) = (a[col * p + col].norm1(), T::splat(col as f64));
        for row in col + 1..p {
            let size = a[row * p + col].norm1();
            let larger = size.greater(best);
            best = T::select(larger, size, best);
            at = T::select(larger, T::splat(row as f64), at);
        }
        singular = singular | !best.greater(tiny);
        for row in col + 1..p {
            let swap = at.equals(T::splat(row as f64));
            for k in col..p {
                let (x, y) = (a[col * p + k], a[row * p + k]);
                a[col * p + k] = Cx::select(swap, y, x);
                a[row * p + k] = Cx::select(swap, x, y);
            }
            let (x, y) = (b[col], b[row]);
            b[col] = Cx::select(swap, y, x);
            b[row] = Cx::select(swap, x, y);
        }
        let inv = Cx::new(T::splat(1.0), T::splat(0.0)).div(a[col * p + col]);
        for row in col + 1..p {
            let factor = a[row * p + col].mul(inv);
            for k in col + 1..p {
                a[row * p + k] = a[row * p + k].sub(factor.mul(a[col * p + k]));
            }
            b[row] = b[row].sub(factor.mul(b[col]));
        }
    }
    for row in (from..p).rev() {
        let mut s = b[row];
        for k in row + 1..p {
            s = s.sub(a[row * p + k].mul(b[k]));
        }
        b[row] = s.div(a[row * p + row]);
    }
    singular
}

/// The unknown `from` (0 or 1) of the 2 × 2 system in `a` (row-major) and `b` by Cramer's
/// rule, forward stable for two unknowns (Higham, *Accuracy and Stability of Numerical
/// Algorithms*, 2nd ed., §1.10.1), into `b[from]`; a third of the operations of
/// [`solve_pivoted`]. The mask holds where a pivot partial pivoting would take is below `1e-14`
/// of the largest entry (sizes in `|re| + |im|`): the first pivot, the larger of column 0, or
/// the second, `det / first`, tested as `|det| ≤ tiny · |first|` without the division (the same
/// test within a factor of 2, since `|re| + |im|` is not multiplicative; exact for real entries).
#[inline(always)]
fn solve_2x2<T: Real>(a: &[Cx<T>], b: &mut [Cx<T>], from: usize) -> T::Mask {
    let larger = |x: T, y: T| T::select(x.greater(y), x, y);
    let first = larger(a[0].norm1(), a[2].norm1());
    let tiny = T::splat(1e-14) * larger(first, larger(a[1].norm1(), a[3].norm1()));
    let det = a[0].mul(a[3]).sub(a[1].mul(a[2]));
    // A NaN or infinite entry makes `det` so, and the comparisons false: singular too.
    let singular = !first.greater(tiny) | !det.norm1().greater(tiny * first);
    b[from] = if from == 0 { a[3].mul(b[0]).sub(a[1].mul(b[1])) } else { a[0].mul(b[1]).sub(a[2].mul(b[0])) }.div(det);
    singular
}

/// Work space of one evaluation: the condensed matrix and right-hand side.
#[derive(Debug, Clone)]
struct Work<T> {
    a: Vec<Cx<T>>,
    b: Vec<Cx<T>>,
}

impl<T: Real> Work<T> {
    fn new(p: usize) -> Self {
        Self { a: vec![Cx::default(); p * p], b: vec![Cx::default(); p] }
    }
}

/// The condensed system's matrices: what one evaluation reads.
#[derive(Debug, Clone)]
struct Matrices {
    /// K, M, C and b, column-major, for a cache-friendly assembly of `K − ω² M + i ω C`.
    stiffness: Vec<f64>,
    mass: Vec<f64>,
    damping: Vec<f64>,
    influence: Vec<f64>,
    /// DOF count n and retained count p: DOFs p..n are condensed (their block is diagonal).
    n: usize,
    retained: usize,
    response_dof: usize,
    /// Per condensed DOF d (from p), whether it couples to retained DOF i: entry `(d − p) p + i`.
    /// A flag rather than a list, so that loops over a fixed `p` unroll and keep the work space
    /// in registers.
    couples: Vec<bool>,
}

/// A linear system ready for repeated frequency-response evaluations without allocation, one
/// frequency at a time or four at once in lanes (the same arithmetic, lanewise).
#[derive(Debug, Clone)]
pub struct FrequencyResponse {
    matrices: Matrices,
    one: Work<f64>,
    lanes: LaneWork,
    scratch: Scratch,
}

/// The lane loops' work spaces (used beyond three retained floors): one per lane type, so that
/// a batch allocates nothing.
#[derive(Debug, Clone)]
struct LaneWork {
    portable: Work<F64x4>,
    #[cfg(target_arch = "x86_64")]
    avx: Work<crate::lanes::Avx4>,
}

impl LaneWork {
    fn new(p: usize) -> Self {
        // An `Avx4` work space is zeros, made without AVX instructions: safe on any CPU.
        Self {
            portable: Work::new(p),
            #[cfg(target_arch = "x86_64")]
            avx: Work::new(p),
        }
    }
}

/// Buffers the peak searches reuse, so that their batches allocate nothing.
#[derive(Debug, Clone, Default)]
struct Scratch {
    /// Every band's grid frequencies, Hz.
    grid_hz: Vec<f64>,
    /// The amplitude ratios there (-).
    grid_ratio: Vec<f64>,
    /// Per band, its grid maxima as a range of `maxima`, or the peak a NaN answers with.
    bands: Vec<Result<std::ops::Range<usize>, Peak>>,
    /// The grid maxima of every band, as indices into its grid.
    maxima: Vec<usize>,
    /// One golden-section batch: the searches' next frequencies, Hz.
    batch_hz: Vec<f64>,
    /// The amplitude ratios there (-).
    batch_ratio: Vec<f64>,
    /// Per point of the batch, its search and whether it is that search's upper point.
    owners: Vec<(usize, bool)>,
}

/// A band's grid: equal steps of `step_hz` from `lo_hz`.
#[derive(Debug, Clone, Copy)]
struct Grid {
    lo_hz: f64,
    step_hz: f64,
}

impl Grid {
    /// `intervals` equal intervals over the band `(lo_hz, hi_hz)`.
    fn new((lo_hz, hi_hz): (f64, f64), intervals: usize) -> Self {
        Self { lo_hz, step_hz: (hi_hz - lo_hz) / intervals as f64 }
    }

    /// Frequency of grid point `i`, Hz.
    fn at(self, i: usize) -> f64 {
        self.lo_hz + self.step_hz * i as f64
    }

    /// The grid points either side of point `i`, within the band's `[lo_hz, hi_hz]`, Hz.
    fn bracket(self, i: usize, hi_hz: f64) -> (f64, f64) {
        let x = i as f64;
        ((self.lo_hz + self.step_hz * (x - 1.0)).max(self.lo_hz), (self.lo_hz + self.step_hz * (x + 1.0)).min(hi_hz))
    }
}

/// True when DOFs `i` and `j` of `s` are coupled by its mass, damping or stiffness.
fn coupled(s: &LinearSystem, i: usize, j: usize) -> bool {
    [&s.mass, &s.damping, &s.stiffness].iter().any(|m| m[(i, j)] != 0.0)
}

/// The largest amplitude ratio in a band and where it is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// Frequency of the peak, Hz.
    pub frequency_hz: f64,
    /// Amplitude ratio there (-).
    pub amplitude: f64,
}

impl Matrices {
    /// Entry (i, j) of `K − ω² M + i ω C` at `ω` (`w2 = ω²`).
    #[inline(always)]
    fn dynamic_stiffness<T: Real>(&self, i: usize, j: usize, w: T, w2: T) -> Cx<T> {
        let k = i + j * self.n;
        Cx::new(T::splat(self.stiffness[k]) - w2 * T::splat(self.mass[k]), w * T::splat(self.damping[k]))
    }

    /// `|X_abs / X_g|` at circular frequencies `w` (rad/s, not zero), lanewise; NaN where the
    /// system is singular.
    #[inline(always)]
    fn amplitude<T: Real>(&self, w: T, work: &mut Work<T>) -> T {
        self.amplitude_with(w, &mut work.a, &mut work.b, self.retained)
    }

    /// [`Matrices::amplitude`] with the retained count `p` given and the work space `a`
    /// (`p × p`) and `b` (`p`), so that a caller that knows `p` at compile time gets the loops
    /// unrolled and the work space in registers.
    #[inline(always)]
    fn amplitude_with<T: Real>(&self, w: T, a: &mut [Cx<T>], b: &mut [Cx<T>], p: usize) -> T {
        let n = self.n;
        let w2 = w * w;
        for i in 0..p {
            for j in 0..p {
                a[i * p + j] = self.dynamic_stiffness(i, j, w, w2);
            }
            b[i] = Cx::new(w2 * T::splat(self.influence[i]), T::splat(0.0));
        }
        // Condense each trailing DOF d: A_rr −= A_rd A_dr / A_dd, b_r −= A_rd b_d / A_dd.
        for (d, couples) in (p..n).zip(self.couples.chunks_exact(p)) {
            let inv = Cx::new(T::splat(1.0), T::splat(0.0)).div(self.dynamic_stiffness(d, d, w, w2));
            let b_d = Cx::new(w2 * T::splat(self.influence[d]), T::splat(0.0)).mul(inv);
            for i in (0..p).filter(|&i| couples[i]) {
                let a_id = self.dynamic_stiffness(i, d, w, w2);
                for j in (0..p).filter(|&j| couples[j]) {
                    let a_dj = self.dynamic_stiffness(d, j, w, w2);
                    a[i * p + j] = a[i * p + j].sub(a_id.mul(a_dj).mul(inv));
                }
                b[i] = b[i].sub(a_id.mul(b_d));
            }
        }
        let singular =
            if p == 2 { solve_2x2(a, b, self.response_dof) } else { solve_pivoted(a, b, p, self.response_dof) };
        let x = b[self.response_dof].add(Cx::new(T::splat(1.0), T::splat(0.0)));
        let amplitude = (x.re * x.re + x.im * x.im).to_sqrt();
        T::select(singular | !amplitude.finite(), T::splat(f64::NAN), amplitude)
    }
}

/// Writes the amplitude ratios at `frequencies_hz` into `out` (as long as `frequencies_hz`),
/// `T::LANES` at a time; the retained counts of one to three floors get loops of a size fixed
/// at compile time (more floors use `work`).
#[inline(always)]
fn ratios<T: Real>(m: &Matrices, work: &mut Work<T>, frequencies_hz: &[f64], out: &mut [f64]) {
    debug_assert_eq!(out.len(), frequencies_hz.len());
    match m.retained {
        1 => ratios_at::<T, 1>(m, work, frequencies_hz, out),
        2 => ratios_at::<T, 2>(m, work, frequencies_hz, out),
        3 => ratios_at::<T, 3>(m, work, frequencies_hz, out),
        _ => ratios_at::<T, 0>(m, work, frequencies_hz, out),
    }
}

/// [`ratios`] with `P` retained DOFs (0: as many as `m` has).
#[inline(always)]
fn ratios_at<T: Real, const P: usize>(m: &Matrices, work: &mut Work<T>, frequencies_hz: &[f64], out: &mut [f64]) {
    let p = if P == 0 { m.retained } else { P };
    // For a size known here, the work space is a local array (in registers once unrolled).
    let mut local = ([Cx::default(); 9], [Cx::default(); 3]);
    let (a, b) = if P == 0 { (&mut work.a[..], &mut work.b[..]) } else { (&mut local.0[..P * P], &mut local.1[..P]) };
    for (chunk, out) in frequencies_hz.chunks(T::LANES).zip(out.chunks_mut(T::LANES)) {
        let w = T::from_fn(|l| std::f64::consts::TAU * chunk.get(l).copied().unwrap_or(chunk[0]));
        let amplitude = m.amplitude_with(w, a, b, p);
        for (l, (o, &f)) in out.iter_mut().zip(chunk).enumerate() {
            *o = if f == 0.0 { 1.0 } else { amplitude.lane(l) };
        }
    }
}

/// Overwrites `out` with the amplitude ratios at every frequency of `frequencies_hz`, four at a
/// time in lanes (each value the same as alone). Where the CPU has AVX2
/// ([`crate::lanes::avx2`]), the loop's AVX2 copy runs: the same bits.
fn amplitude_ratios(m: &Matrices, work: &mut LaneWork, frequencies_hz: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.resize(frequencies_hz.len(), 0.0);
    #[cfg(target_arch = "x86_64")]
    if crate::lanes::avx2() {
        // SAFETY: the CPU has AVX2, just checked.
        unsafe { ratios_avx2(m, &mut work.avx, frequencies_hz, out) };
        return;
    }
    ratios(m, &mut work.portable, frequencies_hz, out);
}

/// [`ratios`] compiled for AVX2, in `Avx4` lanes (AVX registers).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn ratios_avx2(m: &Matrices, work: &mut Work<crate::lanes::Avx4>, frequencies_hz: &[f64], out: &mut [f64]) {
    ratios(m, work, frequencies_hz, out)
}

impl FrequencyResponse {
    /// Response of DOF `response_dof` (0-based; a floor) of `system`.
    pub fn new(system: LinearSystem, response_dof: usize) -> Self {
        let n = system.mass.nrows();
        let retained = Self::retained_count(&system).max(response_dof + 1).min(n);
        let couples = (retained..n)
            .flat_map(|d| (0..retained).map(move |i| (i, d)))
            .map(|(i, d)| coupled(&system, i, d) || coupled(&system, d, i))
            .collect();
        let matrices = Matrices {
            stiffness: system.stiffness.as_slice().to_vec(),
            mass: system.mass.as_slice().to_vec(),
            damping: system.damping.as_slice().to_vec(),
            influence: system.influence.as_slice().to_vec(),
            n,
            retained,
            response_dof,
            couples,
        };
        Self { matrices, one: Work::new(retained), lanes: LaneWork::new(retained), scratch: Scratch::default() }
    }

    /// The smallest p such that the trailing block p..n of M, C and K is diagonal (p ≥ 1).
    fn retained_count(s: &LinearSystem) -> usize {
        let n = s.mass.nrows();
        (1..=n).find(|&p| (p..n).all(|i| (p..n).all(|j| i == j || !coupled(s, i, j)))).unwrap_or(n)
    }

    /// `|X_abs / X_g|` at `frequency_hz` (Hz); NaN where the system is singular.
    pub fn amplitude_ratio(&mut self, frequency_hz: f64) -> f64 {
        let w = std::f64::consts::TAU * frequency_hz;
        if w == 0.0 {
            return 1.0;
        }
        self.matrices.amplitude(w, &mut self.one)
    }

    /// Amplitude ratios over `frequencies_hz`.
    pub fn curve(&mut self, frequencies_hz: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        amplitude_ratios(&self.matrices, &mut self.lanes, frequencies_hz, &mut out);
        out
    }

    /// The largest amplitude ratio in `[lo_hz, hi_hz]`: a grid of `grid` intervals, then a
    /// golden-section refinement around every grid maximum (interior or at an end).
    pub fn band_peak(&mut self, lo_hz: f64, hi_hz: f64, grid: usize) -> Peak {
        self.band_peaks(&[(lo_hz, hi_hz)], grid)[0]
    }

    /// [`FrequencyResponse::band_peak`] of every band `(lo_hz, hi_hz)` in `bands`, their grids
    /// and refinements evaluated together (each value the same as alone).
    pub fn band_peaks(&mut self, bands: &[(f64, f64)], grid: usize) -> Vec<Peak> {
        let scratch = &mut self.scratch;
        scratch.grid_hz.clear();
        for &band in bands {
            let g = Grid::new(band, grid);
            scratch.grid_hz.extend((0..=grid).map(|i| g.at(i)));
        }
        amplitude_ratios(&self.matrices, &mut self.lanes, &scratch.grid_hz, &mut scratch.grid_ratio);
        // Per band, its grid maxima, bracketed for the refinement (a NaN answers for the band).
        let mut searches = Vec::new();
        scratch.bands.clear();
        scratch.maxima.clear();
        for (&band, values) in bands.iter().zip(scratch.grid_ratio.chunks(grid + 1)) {
            let g = Grid::new(band, grid);
            if let Some(i) = values.iter().position(|v| v.is_nan()) {
                scratch.bands.push(Err(Peak { frequency_hz: g.at(i), amplitude: f64::NAN }));
                continue;
            }
            let first = scratch.maxima.len();
            scratch.maxima.extend((0..=grid).filter(|&i| {
                let left = if i == 0 { f64::NEG_INFINITY } else { values[i - 1] };
                let right = if i == grid { f64::NEG_INFINITY } else { values[i + 1] };
                values[i] >= left && values[i] >= right
            }));
            searches.extend(scratch.maxima[first..].iter().map(|&i| {
                let (a, b) = g.bracket(i, band.1);
                Golden::new(a, b)
            }));
            scratch.bands.push(Ok(first..scratch.maxima.len()));
        }
        self.golden_maxima(&mut searches);
        let scratch = &self.scratch;
        let mut refined = searches.iter().map(Golden::peak);
        let mut peaks = Vec::with_capacity(bands.len());
        for ((&band, values), found) in bands.iter().zip(scratch.grid_ratio.chunks(grid + 1)).zip(&scratch.bands) {
            let maxima = match found {
                Ok(range) => &scratch.maxima[range.clone()],
                Err(nan) => {
                    peaks.push(*nan);
                    continue;
                }
            };
            let g = Grid::new(band, grid);
            let mut best = Peak { frequency_hz: band.0, amplitude: f64::NEG_INFINITY };
            for (&i, p) in maxima.iter().zip(refined.by_ref()) {
                let p = if p.amplitude >= values[i] { p } else { Peak { frequency_hz: g.at(i), amplitude: values[i] } };
                if p.amplitude > best.amplitude {
                    best = p;
                }
            }
            peaks.push(best);
        }
        peaks
    }

    /// Runs the golden-section `searches` for the maximum of the amplitude ratio side by side:
    /// each iteration evaluates every unfinished search's next point in one batch of lanes, so
    /// each search takes the steps it would alone.
    fn golden_maxima(&mut self, searches: &mut [Golden]) {
        let scratch = &mut self.scratch;
        scratch.batch_hz.clear();
        scratch.batch_hz.extend(searches.iter().flat_map(|s| [s.x1, s.x2]));
        amplitude_ratios(&self.matrices, &mut self.lanes, &scratch.batch_hz, &mut scratch.batch_ratio);
        for (s, f) in searches.iter_mut().zip(scratch.batch_ratio.chunks(2)) {
            (s.f1, s.f2) = (f[0], f[1]);
        }
        loop {
            scratch.batch_hz.clear();
            scratch.owners.clear();
            for (k, s) in searches.iter_mut().enumerate() {
                if let Some((upper, x)) = s.narrow() {
                    scratch.batch_hz.push(x);
                    scratch.owners.push((k, upper));
                }
            }
            if scratch.owners.is_empty() {
                break;
            }
            amplitude_ratios(&self.matrices, &mut self.lanes, &scratch.batch_hz, &mut scratch.batch_ratio);
            for (&(k, upper), &f) in scratch.owners.iter().zip(&scratch.batch_ratio) {
                if upper {
                    searches[k].f2 = f;
                } else {
                    searches[k].f1 = f;
                }
            }
        }
    }
}

/// A golden-section search for a maximum on `[a, b]` (Hz): its inner points `x1 < x2` and the
/// amplitude ratios there.
#[derive(Debug, Clone, Copy)]
struct Golden {
    a: f64,
    b: f64,
    x1: f64,
    x2: f64,
    f1: f64,
    f2: f64,
}

impl Golden {
    /// 1/φ, the golden section.
    const R: f64 = 0.618_033_988_749_894_9;

    /// The search on `[a, b]`, its inner points not yet evaluated.
    fn new(a: f64, b: f64) -> Self {
        Self { a, b, x1: b - Self::R * (b - a), x2: a + Self::R * (b - a), f1: 0.0, f2: 0.0 }
    }

    /// Narrows the bracket to the side of the larger value and returns the new point to
    /// evaluate (true: the upper one, `x2`); None once the bracket is at most `1e-7 (1 + |b|)` Hz wide.
    fn narrow(&mut self) -> Option<(bool, f64)> {
        if self.b - self.a <= 1e-7 * (1.0 + self.b.abs()) {
            return None;
        }
        if self.f1 < self.f2 {
            (self.a, self.x1, self.f1) = (self.x1, self.x2, self.f2);
            self.x2 = self.a + Self::R * (self.b - self.a);
            Some((true, self.x2))
        } else {
            (self.b, self.x2, self.f2) = (self.x2, self.x1, self.f1);
            self.x1 = self.b - Self::R * (self.b - self.a);
            Some((false, self.x1))
        }
    }

    /// The better of the two inner points.
    fn peak(&self) -> Peak {
        if self.f1 > self.f2 {
            Peak { frequency_hz: self.x1, amplitude: self.f1 }
        } else {
            Peak { frequency_hz: self.x2, amplitude: self.f2 }
        }
    }
}
