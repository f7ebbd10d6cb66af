//! The Newmark family (Newmark-β, HHT-α, generalised-α: an [`AlphaFamily`]) on a [`Packed`]
//! model: the transient driver's algorithm (constant-acceleration predictor, Newton with the
//! default convergence test, step halving, a recorder per committed step) at a DOF count fixed
//! at compile time, with no allocation in the step loop. `T = f64`
//! steps one design; `T = F64x4` (or `Avx4`, its AVX register form) steps four designs in
//! lockstep, and `Avx8` (AVX-512) eight, one per lane, with every lane doing exactly the
//! arithmetic of its design stepped alone: Newton iterates until every lane
//! has converged, a converged lane is held fixed meanwhile, and a lane whose step fails (which
//! alone would be halved) is stopped and reported, for the caller to run alone.
//!
//! The tangent is factorised without pivoting: the Newmark tangent is dominated by
//! `M / (β h²)`, symmetric positive definite; a pivot below `1e-14` of the largest diagonal
//! entry counts as singular, which fails the Newton step like any other failure (halved when
//! alone). A linear model's tangent is the same at every state, so its factors are computed
//! once per step size. A model with one nonlinear device, whose row and column are the only
//! entries of the tangent that change with the state, has it condensed onto that device's DOF
//! (`Condensed`): the rest inverted when the step size changes, one pivot per iteration.

use super::analysis::{IntegrationStats, Recorder};
use super::excitation::Excitation;
use super::rule::{newmark_weights, AlphaFamily, IntegrationRule};
use super::transient::DriverSettings;
use crate::failure::NewtonFailure;
use crate::failure::{collapse, out_of_bounds, IntegrationError, DIVERGENCE_LIMIT};
use crate::lanes::{Mask, Real};
use crate::model::{Packed, StateRef, TangentWeights};

/// What a lockstep run gives: its counters, and per lane the error that stopped it (None: the
/// lane ran to the end).
#[derive(Debug, Clone)]
pub struct Outcome {
    /// Counters over all lanes' steps (Newton iterations of the slowest lane of each step
    /// every lane solved).
    pub stats: IntegrationStats,
    /// Per lane, why it stopped early.
    pub failures: Vec<Option<IntegrationError>>,
}

/// The committed state at a step's start, the trial end velocities and accelerations, and the
/// state inside the step the residual is evaluated at (for HHT-α and generalised-α).
#[derive(Debug, Clone, Copy)]
struct State<T, const N: usize> {
    q0: [T; N],
    v0: [T; N],
    a0: [T; N],
    v1: [T; N],
    a1: [T; N],
    qe: [T; N],
    ve: [T; N],
    ae: [T; N],
}

/// LU factors of a tangent without pivoting: unit-lower multipliers and the upper triangle in
/// one column-major array, and the inverse pivots.
#[derive(Debug, Clone, Copy)]
struct Factors<T, const N: usize> {
    lu: [[T; N]; N],
    inverse_pivots: [T; N],
}

impl<T: Real, const N: usize> Factors<T, N> {
    /// Factorises `k` (column-major); the mask holds where a lane's tangent is singular.
    #[inline(always)]
    fn new(k: &[[T; N]; N]) -> (Self, T::Mask) {
        let mut lu = *k;
        // The scale of "singular": the largest diagonal entry (NaN makes every pivot fail).
        let tiny = T::splat(1e-14) * largest_diagonal(k, 0..N);
        let mut singular = <T::Mask as Mask>::uniform(false);
        let mut inverse_pivots = [T::splat(0.0); N];
        for col in 0..N {
            let p = lu[col][col];
            // NaN compares false: a NaN pivot is singular too.
            singular = singular | !p.abs().greater(tiny);
            let inv = T::splat(1.0) / p;
            inverse_pivots[col] = inv;
            for row in col + 1..N {
                let f = lu[col][row] * inv;
                lu[col][row] = f;
                for j in col + 1..N {
                    let u = lu[j][col];
                    lu[j][row] -= f * u;
                }
            }
        }
        (Self { lu, inverse_pivots }, singular)
    }

    /// Overwrites `b` with the solution of `K x = b`.
    #[inline(always)]
    fn solve(&self, b: &mut [T; N]) {
        for row in 1..N {
            for j in 0..row {
                let x = b[j];
                b[row] -= self.lu[j][row] * x;
            }
        }
        for row in (0..N).rev() {
            let mut s = b[row];
            for j in row + 1..N {
                s -= self.lu[j][row] * b[j];
            }
            b[row] = s * self.inverse_pivots[row];
        }
    }
}

/// A tangent whose only state-dependent entries lie in the row and column of one DOF `v`
/// ([`Packed::varying_dof`]), solved by condensing onto `v`: the inverse `G` of the rest
/// (the block without row and column `v`) is formed when the step size changes, and an iteration
/// forms only `w = G k_·v` and the Schur complement `s = k_vv − k_v· w`, one number. Then
/// `K x = b` is `x_v = (b_v − k_v· G b) / s`, the rest `G b − w x_v`. This is LU elimination
/// with `v` last, so its pivots are those of the rest and `s`; the chain of a step is one
/// division instead of one per DOF.
#[derive(Debug, Clone, Copy)]
struct Condensed<T, const N: usize> {
    dof: usize,
    /// The rest's DOFs in order (the first `N − 1`).
    rest: [usize; N],
    /// Where each DOF is among the rest (`dof`: the last slot).
    slot: [usize; N],
    /// The largest |diagonal entry| of the rest.
    rest_scale: T,
    /// `G` over the rest's DOFs (row-major, the first `N − 1` rows and columns); the step (its
    /// bits) it belongs to.
    inverse: [[T; N]; N],
    cached: Option<u64>,
    /// Row `dof` of the tangent and `w` (its last slot −1), over the rest's DOFs, and `1/s`,
    /// of the last iteration.
    row: [T; N],
    w: [T; N],
    inverse_pivot: T,
}

impl<T: Real, const N: usize> Condensed<T, N> {
    /// Condensing onto `dof`, nothing formed yet.
    fn new(dof: usize) -> Self {
        let zero = [T::splat(0.0); N];
        let (mut rest, mut slot) = ([dof; N], [N - 1; N]);
        for (i, r) in (0..N).filter(|&i| i != dof).enumerate() {
            rest[i] = r;
            slot[r] = i;
        }
        let mut w = zero;
        w[N - 1] = T::splat(-1.0);
        let z = T::splat(0.0);
        Self { dof, rest, slot, rest_scale: z, inverse: [zero; N], cached: None, row: zero, w, inverse_pivot: z }
    }

    /// `G` from tangent `k` (column-major), as the inverse of `k` with row and column `dof`
    /// replaced by the unit vector times the largest diagonal entry (which keeps "singular"
    /// relative to the tangent's scale). The mask holds where a lane's rest is singular.
    fn invert_rest(&mut self, k: &[[T; N]; N]) -> T::Mask {
        let v = self.dof;
        let mut rest = *k;
        self.rest_scale = largest_diagonal(k, self.rest[..N - 1].iter().copied());
        for i in 0..N {
            rest[v][i] = T::splat(0.0);
            rest[i][v] = T::splat(0.0);
        }
        rest[v][v] = larger(k[v][v].abs(), self.rest_scale);
        let (factors, singular) = Factors::new(&rest);
        for (j, &dof) in self.rest[..N - 1].iter().enumerate() {
            let mut e = [T::splat(0.0); N];
            e[dof] = T::splat(1.0);
            factors.solve(&mut e);
            for (i, &row) in self.rest[..N - 1].iter().enumerate() {
                self.inverse[i][j] = e[row];
            }
        }
        singular
    }

    /// Condenses tangent `k` (its rest already inverted; only row and column `dof` are read);
    /// the mask holds where a lane's `s` is not above `1e-14` of the largest diagonal entry.
    #[inline(always)]
    fn condense(&mut self, k: &[[T; N]; N]) -> T::Mask {
        let (v, m) = (self.dof, N - 1);
        let column = &k[v];
        for i in 0..m {
            let mut x = T::splat(0.0);
            for j in 0..m {
                x += self.inverse[i][j] * column[self.rest[j]];
            }
            self.w[i] = x;
            self.row[i] = k[self.rest[i]][v];
        }
        let mut s = column[v];
        for i in 0..m {
            s -= self.row[i] * self.w[i];
        }
        self.inverse_pivot = T::splat(1.0) / s;
        !s.abs().greater(T::splat(1e-14) * larger(column[v].abs(), self.rest_scale))
    }

    /// Overwrites `b` with the solution of `K x = b`.
    #[inline(always)]
    fn solve(&self, b: &mut [T; N]) {
        let (v, m) = (self.dof, N - 1);
        let mut y = [T::splat(0.0); N];
        for i in 0..m {
            let mut x = T::splat(0.0);
            for j in 0..m {
                x += self.inverse[i][j] * b[self.rest[j]];
            }
            y[i] = x;
        }
        let mut z = b[v];
        for i in 0..m {
            z -= self.row[i] * y[i];
        }
        let x_v = z * self.inverse_pivot;
        // Written at the DOFs' own (compile-time) indices, which keeps `b` in registers: stores
        // at indices known only at run time stalled the next step's vector loads of it. DOF `v`
        // reads the last slot, where `y` is 0 and `w` is −1: exactly `x_v`.
        for (i, x) in b.iter_mut().enumerate() {
            let c = self.slot[i];
            *x = y[c] - self.w[c] * x_v;
        }
    }
}

/// True when `a` and `b` are equal (`==`) in every entry and lane (a NaN in either: not equal).
#[inline(always)]
fn same<T: Real, const N: usize>(a: &[[T; N]; N], b: &[[T; N]; N]) -> bool {
    let mut equal = <T::Mask as Mask>::uniform(true);
    for (x, y) in a.iter().flatten().zip(b.iter().flatten()) {
        equal = equal & x.equals(*y);
    }
    equal.every()
}

/// `a` where it is greater than `b`, else `b`, lanewise (`b` where `a` is NaN).
#[inline(always)]
fn larger<T: Real>(a: T, b: T) -> T {
    T::select(a.greater(b), a, b)
}

/// The largest |diagonal entry| of `k` over the DOFs `dofs`, lanewise (a NaN one is skipped,
/// and then fails the pivot test it scales).
#[inline(always)]
fn largest_diagonal<T: Real, const N: usize>(k: &[[T; N]; N], dofs: impl Iterator<Item = usize>) -> T {
    dofs.fold(T::splat(0.0), |m, i| larger(k[i][i].abs(), m))
}

/// ‖v‖∞ lanewise, and where every entry is finite (a NaN or infinity makes their sum so).
#[inline(always)]
fn norm<T: Real, const N: usize>(v: &[T; N]) -> (T, T::Mask) {
    let (mut m, mut sum) = (T::splat(0.0), T::splat(0.0));
    for &x in v {
        m = larger(x.abs(), m);
        sum += x;
    }
    (m, sum.finite())
}

/// The rule's constants for one step size, formed once per size.
#[derive(Debug, Clone, Copy)]
struct Constants<T> {
    step_s: f64,
    /// h, and ½ h² of the predictor.
    h: T,
    half_h2: T,
    /// `1/(β h²)` and `1/(2β) − 1` of the accelerations, `1 − γ` and `γ` of the velocities.
    c_q: T,
    c_a: T,
    g0: T,
    g1: T,
    /// The consistent tangent's weights.
    weights: TangentWeights,
    /// The weights `1 − αf`, `αf` of q and q̇ and `1 − αm`, `αm` of q̈ at the step's end and
    /// start, where the residual is evaluated inside the step ([`AlphaFamily::weighted`]).
    f1: f64,
    f0: f64,
    m1: f64,
    m0: f64,
}

impl<T: Real> Constants<T> {
    fn new(h: f64, rule: &AlphaFamily) -> Self {
        let (b, g) = (rule.beta, rule.gamma);
        let (am, af) = (rule.alpha_m, rule.alpha_f);
        Self {
            step_s: h,
            h: T::splat(h),
            half_h2: T::splat(0.5 * h * h),
            c_q: T::splat(1.0 / (b * h * h)),
            c_a: T::splat(0.5 / b - 1.0),
            g0: T::splat(1.0 - g),
            g1: T::splat(g),
            // Newmark's own weights (the general driver's `Newmark` rule) where nothing is weighted.
            weights: if rule.weighted() { rule.weights(h) } else { newmark_weights(b, g, h) },
            f1: 1.0 - af,
            f0: af,
            m1: 1.0 - am,
            m0: am,
        }
    }

    /// The excitation where the residual is evaluated, from its values at the step's ends (the
    /// general driver's arithmetic).
    #[inline(always)]
    fn excitation(&self, rule: &AlphaFamily, a_g0: f64, a_g1: f64) -> f64 {
        let w = rule.excitation_weight();
        if w == 1.0 {
            a_g1
        } else {
            w * a_g1 + (1.0 - w) * a_g0
        }
    }
}

/// A rule of the Newmark family over a packed model with the driver's settings.
struct Stepper<'m, T: Real, const N: usize, const LINEAR: bool, const WEIGHTED: bool> {
    model: &'m mut Packed<T, N>,
    rule: &'m AlphaFamily,
    settings: &'m DriverSettings,
    /// The last factors, and for a linear model or one where only storeys vary the step (its
    /// bits) they belong to (None after a singular factorisation).
    factors: Factors<T, N>,
    cached: Option<u64>,
    /// Where only yielding storeys vary ([`Packed::only_storeys_vary`]), the tangent the last
    /// factors are of (with `cached`, its step): a tangent equal to it in every lane and entry
    /// (IEEE `==`: ±0 alike, which moves no nonzero number of the solution; a bilinear storey's
    /// tangent is `k` or `b k`, so most steps repeat it) reuses them.
    factored: Option<[[T; N]; N]>,
    /// For a nonlinear model with one varying DOF, the tangent condensed onto it (used in
    /// place of `factors`).
    condensed: Option<Condensed<T, N>>,
    /// The constants of the last step size.
    constants: Constants<T>,
    /// Per lane, why it failed in the last Newton solve in which any lane failed (None for
    /// the lanes that did not).
    why: T::PerLane<Option<NewtonFailure>>,
}

/// Marks the lanes of `mask` not yet `done` as failed for `why` (into `record`), and done.
#[inline(always)]
fn fail<M: Mask>(mask: M, failed: &mut M, done: &mut M, record: &mut [Option<NewtonFailure>], why: NewtonFailure) {
    let new = mask & !*done;
    if new.some() {
        for (l, f) in record.iter_mut().enumerate() {
            if new.holds(l) {
                *f = Some(why);
            }
        }
        *failed = *failed | new;
        *done = *done | new;
    }
}

impl<T: Real, const N: usize, const LINEAR: bool, const WEIGHTED: bool> Stepper<'_, T, N, LINEAR, WEIGHTED> {
    /// Newmark's `a1`, `v1` for trial end displacements `q1` over a step of `h` s, and the
    /// weighted evaluation state `x_{n+1−α} = (1−α) x_{n+1} + α x_n` where the rule has one.
    #[inline(always)]
    fn kinematics(c: &Constants<T>, q1: &[T; N], st: &mut State<T, N>) {
        for i in 0..N {
            st.a1[i] = (q1[i] - st.q0[i] - c.h * st.v0[i]) * c.c_q - c.c_a * st.a0[i];
            st.v1[i] = st.v0[i] + c.h * (c.g0 * st.a0[i] + c.g1 * st.a1[i]);
        }
        if WEIGHTED {
            let (f1, f0, m1, m0) = (T::splat(c.f1), T::splat(c.f0), T::splat(c.m1), T::splat(c.m0));
            for i in 0..N {
                st.qe[i] = f1 * q1[i] + f0 * st.q0[i];
                st.ve[i] = f1 * st.v1[i] + f0 * st.v0[i];
                st.ae[i] = m1 * st.a1[i] + m0 * st.a0[i];
            }
        }
    }

    /// The residual at trial `q1` (kinematics first) and, when `k` is given and the model is
    /// nonlinear, the tangent (only its varying row and column once condensed factors hold the
    /// rest).
    #[inline(always)]
    fn evaluate(
        &self,
        c: &Constants<T>,
        q1: &[T; N],
        a_g: T,
        st: &mut State<T, N>,
        r: &mut [T; N],
        k: Option<&mut [[T; N]; N]>,
    ) {
        Self::kinematics(c, q1, st);
        let s = if WEIGHTED {
            StateRef { q: &st.qe[..], v: &st.ve[..], a: &st.ae[..] }
        } else {
            StateRef { q: &q1[..], v: &st.v1[..], a: &st.a1[..] }
        };
        match (k, &self.condensed) {
            // The rest of the tangent is in the condensed factors already.
            (Some(k), Some(condensed)) if !LINEAR && condensed.cached == Some(c.step_s.to_bits()) => {
                self.model.evaluate_varying(s, a_g, r, c.weights, k, condensed.dof)
            }
            (k, _) => self.model.evaluate(s, a_g, r, k.filter(|_| !LINEAR).map(|k| (c.weights, k))),
        }
    }

    /// Factorises the tangent in `k` (a linear model's from the cache; condensed where the
    /// model has one varying DOF, its rest's inverse from the cache); the mask holds where a
    /// lane's tangent is singular.
    #[inline(always)]
    fn factorise(&mut self, c: &Constants<T>, st: &State<T, N>, q1: &[T; N], a_g: T, k: &mut [[T; N]; N]) -> T::Mask {
        if !LINEAR {
            if let Some(condensed) = &mut self.condensed {
                let bits = c.step_s.to_bits();
                let mut singular = <T::Mask as Mask>::uniform(false);
                if condensed.cached != Some(bits) {
                    singular = condensed.invert_rest(k);
                    condensed.cached = (!singular.some()).then_some(bits);
                }
                return singular | condensed.condense(k);
            }
            if let Some(last) = &mut self.factored {
                if self.cached == Some(c.step_s.to_bits()) && same(last, k) {
                    return <T::Mask as Mask>::uniform(false);
                }
                *last = *k;
            }
            let (f, singular) = Factors::new(k);
            self.factors = f;
            if self.factored.is_some() {
                self.cached = (!singular.some()).then_some(c.step_s.to_bits());
            }
            return singular;
        }
        if self.cached == Some(c.step_s.to_bits()) {
            return <T::Mask as Mask>::uniform(false);
        }
        let mut r = [T::splat(0.0); N];
        let s = StateRef { q: &q1[..], v: &st.v1[..], a: &st.a1[..] };
        self.model.evaluate(s, a_g, &mut r, Some((c.weights, k)));
        let (f, singular) = Factors::new(k);
        self.factors = f;
        self.cached = (!singular.some()).then_some(c.step_s.to_bits());
        singular
    }

    /// Overwrites `b` with the solution of `K x = b` by the last factorisation.
    #[inline(always)]
    fn solve(&self, b: &mut [T; N]) {
        match &self.condensed {
            Some(condensed) if !LINEAR => condensed.solve(b),
            _ => self.factors.solve(b),
        }
    }

    /// Solves one step under the excitation `a_g1` where the rule evaluates the residual (the
    /// step's end for Newmark) for the lanes in `active`, from the prediction in `q1`; converged
    /// lanes are held fixed while others iterate. Returns the lanes that failed (why in
    /// `self.why`) and the tangent solves of the slowest lane.
    #[inline(always)]
    fn newton(
        &mut self,
        c: &Constants<T>,
        a_g1: T,
        st: &mut State<T, N>,
        q1: &mut [T; N],
        active: T::Mask,
    ) -> (T::Mask, usize) {
        let newton = self.settings.newton;
        let (mut r, mut k) = ([T::splat(0.0); N], [[T::splat(0.0); N]; N]);
        let mut failed = <T::Mask as Mask>::uniform(false);
        let mut lanes = T::per_lane(None);
        let why = lanes.as_mut();
        self.evaluate(c, q1, a_g1, st, &mut r, Some(&mut k));
        let (r0, finite) = norm(&r);
        let mut done = !active;
        fail(!finite, &mut failed, &mut done, why, NewtonFailure::NonFinite { iteration: 0 });
        done = done | r0.equals(T::splat(0.0));
        let (mut previous, mut increment) = (r0, T::splat(f64::INFINITY));
        let mut iterations = 0;
        for iteration in 1..=newton.max_iterations {
            if done.every() {
                break;
            }
            iterations = iteration;
            if iteration > 1 {
                // The tangent at the current iterate (the residual it rewrites is the same).
                self.evaluate(c, q1, a_g1, st, &mut r, Some(&mut k));
            }
            let singular = self.factorise(c, st, q1, a_g1, &mut k);
            fail(singular, &mut failed, &mut done, why, NewtonFailure::Singular { iteration });
            self.solve(&mut r);
            for i in 0..N {
                q1[i] = T::select(done, q1[i], q1[i] - r[i]);
            }
            let (step, finite) = norm(&r);
            increment = T::select(done, increment, step);
            let (size, _) = norm(q1);
            fail(!finite, &mut failed, &mut done, why, NewtonFailure::NonFinite { iteration });
            self.evaluate(c, q1, a_g1, st, &mut r, None);
            let (residual, finite) = norm(&r);
            fail(!finite, &mut failed, &mut done, why, NewtonFailure::NonFinite { iteration });
            done = done | newton.converged_lanes(step, size, residual, previous);
            previous = residual;
        }
        if !done.every() {
            for (l, w) in why.iter_mut().enumerate() {
                if !done.holds(l) {
                    *w = Some(NewtonFailure::NotConverged {
                        iterations: newton.max_iterations,
                        increment: increment.lane(l),
                    });
                }
            }
        }
        failed = failed | !done;
        if failed.some() {
            self.why = lanes;
        }
        (failed, iterations)
    }
}

/// Steps `model` from rest through `excitation` with `substeps` analysis steps per interval by
/// `rule` (Newmark-β, HHT-α or generalised-α) with the driver's `settings`, committing every
/// step to `recorder`. With one lane a failed step
/// is halved as the transient driver does; with several, a lane whose step fails stops (its
/// error in [`Outcome::failures`]) and the others go on. Errs only when interrupted.
///
/// The loop runs in the copy compiled for the lane type ([`Real::BUILD`]): the AVX2 copy for
/// `Avx4`, and for one design where the CPU has AVX2 ([`crate::lanes::avx2`]); the AVX-512
/// copy for `Avx8`; else the default build's. The copies do the same operations (on wider
/// registers, or in the three-operand encoding for one design), so give the same bits.
pub fn integrate<T: Real, const N: usize, E: Excitation + ?Sized>(
    model: &mut Packed<T, N>,
    rule: &AlphaFamily,
    settings: &DriverSettings,
    excitation: &E,
    substeps: usize,
    recorder: &mut impl Recorder<T>,
) -> Result<Outcome, IntegrationError> {
    // Each `if` on a constant of the lane type: a type compiles only the copies it can run
    // (three for each would double the build's time).
    #[cfg(target_arch = "x86_64")]
    {
        let has = |feature: bool| {
            // A lane type whose copy the CPU cannot run (a `Real` made outside the crate's
            // dispatch) is a programming error, never undefined behaviour.
            assert!(feature, "{}: the CPU lacks the instructions of {:?}", std::any::type_name::<T>(), T::BUILD);
        };
        if T::AVX512 {
            has(std::is_x86_feature_detected!("avx512f") && std::is_x86_feature_detected!("avx2"));
            // SAFETY: the CPU has AVX-512F and AVX2, just checked.
            return unsafe { integrate_avx512(model, rule, settings, excitation, substeps, recorder) };
        }
        if T::AVX2 || (T::DETECTED && crate::lanes::avx2()) {
            has(std::is_x86_feature_detected!("avx2"));
            // SAFETY: the CPU has AVX2, just checked.
            return unsafe { integrate_avx2(model, rule, settings, excitation, substeps, recorder) };
        }
    }
    step_either(model, rule, settings, excitation, substeps, recorder)
}

/// [`step_either`] compiled for AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn integrate_avx2<T: Real, const N: usize, E: Excitation + ?Sized>(
    model: &mut Packed<T, N>,
    rule: &AlphaFamily,
    settings: &DriverSettings,
    excitation: &E,
    substeps: usize,
    recorder: &mut impl Recorder<T>,
) -> Result<Outcome, IntegrationError> {
    step_either(model, rule, settings, excitation, substeps, recorder)
}

/// [`step_either`] compiled for AVX-512 (for `Avx8` only: one design's loop compiled so was
/// slower, measured).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2")]
fn integrate_avx512<T: Real, const N: usize, E: Excitation + ?Sized>(
    model: &mut Packed<T, N>,
    rule: &AlphaFamily,
    settings: &DriverSettings,
    excitation: &E,
    substeps: usize,
    recorder: &mut impl Recorder<T>,
) -> Result<Outcome, IntegrationError> {
    step_either(model, rule, settings, excitation, substeps, recorder)
}

/// [`step_through`] for a linear model or a nonlinear one, and a rule that evaluates at the
/// step's end (Newmark) or inside it (HHT-α, generalised-α): four loops, so that a linear one
/// has no tangent code in it and Newmark's no weighted state.
#[inline(always)]
fn step_either<T: Real, const N: usize, E: Excitation + ?Sized>(
    model: &mut Packed<T, N>,
    rule: &AlphaFamily,
    settings: &DriverSettings,
    excitation: &E,
    substeps: usize,
    recorder: &mut impl Recorder<T>,
) -> Result<Outcome, IntegrationError> {
    if model.is_linear() {
        match rule.weighted() {
            false => step_through::<T, N, E, true, false>(model, rule, settings, excitation, substeps, recorder),
            true => step_through::<T, N, E, true, true>(model, rule, settings, excitation, substeps, recorder),
        }
    } else {
        match rule.weighted() {
            false => step_through::<T, N, E, false, false>(model, rule, settings, excitation, substeps, recorder),
            true => step_through::<T, N, E, false, true>(model, rule, settings, excitation, substeps, recorder),
        }
    }
}

/// The step loop of [`integrate`], inlined into each of its copies; `LINEAR` as the model is.
#[inline(always)]
fn step_through<T: Real, const N: usize, E: Excitation + ?Sized, const LINEAR: bool, const WEIGHTED: bool>(
    model: &mut Packed<T, N>,
    rule: &AlphaFamily,
    settings: &DriverSettings,
    excitation: &E,
    substeps: usize,
    recorder: &mut impl Recorder<T>,
) -> Result<Outcome, IntegrationError> {
    let h = excitation.interval_s() / substeps as f64;
    let zero = [T::splat(0.0); N];
    let mut st = State { q0: zero, v0: zero, a0: zero, v1: zero, a1: zero, qe: zero, ve: zero, ae: zero };
    let mut failures: Vec<Option<IntegrationError>> = vec![None; T::LANES];
    // From rest: the storeys too, whatever an earlier run on this model left in them.
    model.rest(<T::Mask as Mask>::uniform(true));
    let a_g0 = excitation.at_step(0, substeps);
    let singular = initial_accelerations(model, T::splat(a_g0), &mut st);
    for (l, f) in failures.iter_mut().enumerate() {
        if singular.holds(l) {
            *f = Some(IntegrationError::SingularMass { time_s: 0.0 });
        }
    }
    let mut stopped = singular;
    record_storeys(model, recorder);
    recorder.commit(0.0, a_g0, StateRef { q: &st.q0, v: &st.v0, a: &st.a0 });
    let constants = Constants::new(h, rule);
    let (factored, condensed) =
        (model.only_storeys_vary().then_some([zero; N]), model.varying_dof().map(Condensed::new));
    let mut stepper = Stepper::<T, N, LINEAR, WEIGHTED> {
        model,
        rule,
        settings,
        cached: None,
        factored,
        factors: Factors { lu: [zero; N], inverse_pivots: zero },
        condensed,
        constants,
        why: T::per_lane(None),
    };
    let mut run = Run { excitation, max_halvings: settings.max_halvings, stats: IntegrationStats::default(), failures };
    let mut a_g0 = a_g0;
    for k in 1..=excitation.intervals() * substeps {
        if stopped.every() {
            break;
        }
        let a_g1 = excitation.at_step(k, substeps);
        let span = Span { t0: (k - 1) as f64 * h, h, a_g0, a_g1, depth: 0 };
        let failed = run.advance(&mut stepper, &mut st, span, !stopped);
        let t1 = k as f64 * h;
        let diverged = check_state(t1, &st, &mut run.failures, stopped | failed);
        if diverged.some() && stepper.model.storeys().count() > 0 {
            name_collapse(stepper.model, diverged, &st.q0, &mut run.failures);
        }
        stopped = stopped | failed | diverged;
        if stepper.model.storeys().count() > 0 {
            stopped = stopped | past_collapse(stepper.model, t1, &mut run.failures, stopped);
        }
        if k % crate::interrupt::CHECK_EVERY == 0 && crate::interrupt::requested() {
            return Err(IntegrationError::Interrupted { time_s: t1 });
        }
        rest_stopped(stopped, &mut st);
        if stopped.some() {
            stepper.model.rest(stopped);
        }
        record_storeys(stepper.model, recorder);
        recorder.commit(t1, a_g1, StateRef { q: &st.q0, v: &st.v0, a: &st.a0 });
        run.stats.steps += 1;
        a_g0 = a_g1;
    }
    Ok(Outcome { stats: run.stats, failures: run.failures })
}

/// Shows one design's yielding storeys as committed to `recorder` ([`Recorder::commit_storeys`]),
/// where it has any; several designs in lanes show theirs through the displacements alone.
#[inline(always)]
fn record_storeys<T: Real, const N: usize>(model: &Packed<T, N>, recorder: &mut impl Recorder<T>) {
    if T::ONE_LANE && model.storeys().count() > 0 {
        recorder.commit_storeys(model.storeys().committed(0));
    }
}

/// Turns the failures of the lanes in `lanes` into the collapse of their storeys
/// ([`IntegrationError::Collapse`]), naming the storey furthest beyond its yield drift at the
/// displacements `q` of the failure.
#[cold]
fn name_collapse<T: Real, const N: usize>(
    model: &Packed<T, N>,
    lanes: T::Mask,
    q: &[T; N],
    failures: &mut [Option<IntegrationError>],
) {
    for (l, f) in failures.iter_mut().enumerate().filter(|(l, _)| lanes.holds(*l)) {
        if let Some(e) = f.take() {
            *f = Some(collapse(e, model.storeys().critical(l, q)));
        }
    }
}

/// Marks lanes (not in `skip`) with a storey past its collapse drift as collapsed at `time_s`
/// ([`YieldingStoreys::past_collapse`](crate::model::storeys::YieldingStoreys::past_collapse));
/// returns them.
#[inline(always)]
fn past_collapse<T: Real, const N: usize>(
    model: &Packed<T, N>,
    time_s: f64,
    failures: &mut [Option<IntegrationError>],
    skip: T::Mask,
) -> T::Mask {
    let fallen = T::from_fn(|l| match model.storeys().past_collapse(l) {
        Some(c) if !skip.holds(l) => {
            failures[l] = Some(c.error(time_s));
            1.0
        }
        _ => 0.0,
    });
    fallen.greater(T::splat(0.0))
}

/// Puts stopped lanes at rest, so that their numbers stay harmless while the others go on.
#[inline(always)]
fn rest_stopped<T: Real, const N: usize>(stopped: T::Mask, st: &mut State<T, N>) {
    if stopped.some() {
        let z = T::splat(0.0);
        for i in 0..N {
            st.q0[i] = T::select(stopped, z, st.q0[i]);
            st.v0[i] = T::select(stopped, z, st.v0[i]);
            st.a0[i] = T::select(stopped, z, st.a0[i]);
        }
    }
}

/// Marks lanes (not in `skip`) whose state is non-finite or past [`DIVERGENCE_LIMIT`] as
/// diverged at `time_s`; returns them.
#[inline(always)]
fn check_state<T: Real, const N: usize>(
    time_s: f64,
    st: &State<T, N>,
    failures: &mut [Option<IntegrationError>],
    skip: T::Mask,
) -> T::Mask {
    let (limit, largest) = (T::splat(DIVERGENCE_LIMIT), T::splat(f64::MAX));
    let mut bad = <T::Mask as Mask>::uniform(false);
    for i in 0..N {
        // NaN compares false: `!(|x| <= limit)` holds for NaN, infinite and too large alike.
        bad = bad | !st.q0[i].abs().at_most(limit) | !st.v0[i].abs().at_most(largest);
    }
    bad = bad & !skip;
    if bad.some() {
        for (l, f) in failures.iter_mut().enumerate() {
            if bad.holds(l) && f.is_none() {
                let dof = (0..N).find(|&i| out_of_bounds(st.q0[i].lane(l), st.v0[i].lane(l))).unwrap_or(0);
                let x = st.q0[dof].lane(l);
                *f = Some(IntegrationError::Diverged { time_s, dof, value: if x.is_finite() { x } else { f64::NAN } });
            }
        }
    }
    bad
}

/// Solves `M(q) q̈ = −r(q, q̇, 0, a_g)` at rest for the initial accelerations; the mask holds
/// where the mass matrix is singular.
fn initial_accelerations<T: Real, const N: usize>(model: &Packed<T, N>, a_g: T, st: &mut State<T, N>) -> T::Mask {
    let (mut r, mut k) = ([T::splat(0.0); N], [[T::splat(0.0); N]; N]);
    let s = StateRef { q: &st.q0[..], v: &st.v0[..], a: &st.a0[..] };
    model.evaluate(s, a_g, &mut r, Some((TangentWeights::MASS, &mut k)));
    let (factors, singular) = Factors::new(&k);
    factors.solve(&mut r);
    for i in 0..N {
        st.a0[i] = -r[i];
    }
    singular
}

/// What a step needs besides the stepper: the excitation (for sub-steps), the halving limit,
/// and what the run has counted and which lanes have failed so far.
struct Run<'e, E: ?Sized> {
    excitation: &'e E,
    max_halvings: u32,
    stats: IntegrationStats,
    failures: Vec<Option<IntegrationError>>,
}

/// One step to take: from `t0` by `h` (s) under the excitation `a_g0`, `a_g1` (m/s²) at its
/// start and end, after `depth` halvings.
#[derive(Debug, Clone, Copy)]
struct Span {
    t0: f64,
    h: f64,
    a_g0: f64,
    a_g1: f64,
    depth: u32,
}

impl<E: Excitation + ?Sized> Run<'_, E> {
    /// Advances the lanes in `active` over `span`; returns the lanes that failed, with their
    /// errors in `self.failures`. One lane halves a failed step ([`Run::halve`]).
    #[inline(always)]
    fn advance<T: Real, const N: usize, const L: bool, const W: bool>(
        &mut self,
        stepper: &mut Stepper<'_, T, N, L, W>,
        st: &mut State<T, N>,
        span: Span,
        active: T::Mask,
    ) -> T::Mask {
        let h = span.h;
        if stepper.constants.step_s != h {
            stepper.constants = Constants::new(h, stepper.rule);
        }
        let c = stepper.constants;
        let mut q1 = [T::splat(0.0); N];
        for i in 0..N {
            q1[i] = st.q0[i] + c.h * st.v0[i] + c.half_h2 * st.a0[i];
        }
        // Newmark's residual at the step's end; the others' inside it.
        let a_g = if W { c.excitation(stepper.rule, span.a_g0, span.a_g1) } else { span.a_g1 };
        let (failed, iterations) = stepper.newton(&c, T::splat(a_g), st, &mut q1, active);
        let failed = failed & active;
        if !failed.some() {
            // As the transient driver counts: the solves of steps that converged.
            self.stats.newton_iterations += iterations;
        }
        // One design halves a failed step (only its copies have the halving code).
        if T::ONE_LANE && failed.some() && span.depth < self.max_halvings {
            if span.depth == 0 {
                self.stats.retried_steps += 1;
            }
            return self.halve(stepper, st, span, active);
        }
        if failed.some() {
            for (l, f) in self.failures.iter_mut().enumerate() {
                if let (true, None, Some(failure)) = (failed.holds(l), &f, stepper.why.as_ref()[l]) {
                    *f = Some(IntegrationError::Newton { time_s: span.t0 + h, failure, retries: span.depth });
                }
            }
            if stepper.model.storeys().count() > 0 {
                name_collapse(stepper.model, failed, &q1, &mut self.failures);
            }
        }
        // The lanes that converged commit (their storeys too); failed ones are stopped by the
        // caller.
        stepper.model.commit(&q1, active & !failed);
        st.q0 = q1;
        std::mem::swap(&mut st.v0, &mut st.v1);
        std::mem::swap(&mut st.a0, &mut st.a1);
        failed
    }

    /// `span` as two halves; the first half's failed lanes if any, else the second half's.
    /// Apart from [`Run::advance`], so that the step loop inlines `advance` without a recursion.
    #[inline(never)]
    fn halve<T: Real, const N: usize, const L: bool, const W: bool>(
        &mut self,
        stepper: &mut Stepper<'_, T, N, L, W>,
        st: &mut State<T, N>,
        span: Span,
        active: T::Mask,
    ) -> T::Mask {
        let (h, depth) = (0.5 * span.h, span.depth + 1);
        let a_mid = self.excitation.at(span.t0 + h);
        let first = Span { h, a_g1: a_mid, depth, ..span };
        let failed = self.advance(stepper, st, first, active);
        if failed.some() {
            return failed;
        }
        self.advance(stepper, st, Span { t0: span.t0 + h, h, a_g0: a_mid, a_g1: span.a_g1, depth }, active)
    }
}

#[cfg(test)]
mod tests {
    use super::{Condensed, Factors};
    use crate::lanes::Mask;

    /// A non-symmetric tangent (column-major) dominated by its diagonal, as Newmark's is, with
    /// entries from a fixed sequence.
    fn tangent(seed: u64) -> [[f64; 4]; 4] {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (x >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        };
        let mut k = [[0.0; 4]; 4];
        for (j, column) in k.iter_mut().enumerate() {
            for (i, e) in column.iter_mut().enumerate() {
                *e = if i == j { 10.0 + 5.0 * next() } else { 3.0 * next() };
            }
        }
        k
    }

    /// max |K x − b| / max |b|: the residual of a solution, an exact check of it.
    fn residual(k: &[[f64; 4]; 4], x: &[f64; 4], b: &[f64; 4]) -> f64 {
        let mut worst: f64 = 0.0;
        for i in 0..4 {
            let kx: f64 = (0..4).map(|j| k[j][i] * x[j]).sum();
            worst = worst.max((kx - b[i]).abs());
        }
        worst / b.iter().fold(0.0, |m: f64, x| m.max(x.abs()))
    }

    #[test]
    fn a_condensed_tangent_solves_as_the_full_elimination_does() {
        let b = [1.0, -2.0, 0.5, 3.0];
        for v in 0..4 {
            let k = tangent(v as u64 + 1);
            let mut c = Condensed::<f64, 4>::new(v);
            assert!(!c.invert_rest(&k).some() && !c.condense(&k).some());
            let mut x = b;
            c.solve(&mut x);
            let mut lu = b;
            Factors::new(&k).0.solve(&mut lu);
            assert!(residual(&k, &x, &b) < 1e-14, "v = {v}: {x:?}");
            for (x, y) in x.iter().zip(&lu) {
                assert!((x - y).abs() <= 1e-14 * y.abs().max(1.0), "v = {v}: {x} against {y}");
            }
            // A new state changes row and column v only: condensing again (the rest's inverse
            // kept) solves the new tangent, and the entries elsewhere are not read.
            let other = tangent(v as u64 + 10);
            let mut changed = [[f64::NAN; 4]; 4];
            for i in 0..4 {
                changed[v][i] = other[v][i];
                changed[i][v] = other[i][v];
            }
            let mut full = k;
            for i in 0..4 {
                full[v][i] = other[v][i];
                full[i][v] = other[i][v];
            }
            assert!(!c.condense(&changed).some());
            let mut x = b;
            c.solve(&mut x);
            assert!(residual(&full, &x, &b) < 1e-14, "v = {v}, new state: {x:?}");
        }
    }

    #[test]
    fn a_singular_condensed_tangent_is_reported() {
        // Column v a multiple of another: K is singular, its Schur complement on v zero.
        let v = 2;
        let mut k = tangent(3);
        let mut c = Condensed::<f64, 4>::new(v);
        assert!(!c.invert_rest(&k).some());
        k[v] = k[0].map(|x| 2.0 * x);
        for i in 0..4 {
            k[i][v] = 2.0 * k[i][0];
        }
        k[v][v] = 4.0 * k[0][0];
        assert!(c.condense(&k).some());
        // And a singular rest, at its inversion.
        let mut rest = tangent(4);
        rest[1] = rest[0];
        assert!(Condensed::<f64, 4>::new(v).invert_rest(&rest).some());
    }
}
