//! Optimisers over a small cost-function trait (argmin-style): the paper's continuous GA,
//! differential evolution, and a bounded Nelder-Mead polish. Population scoring is parallel;
//! the random number generator is injected and seeded, so results do not depend on threads.

use rand::Rng;
use rayon::prelude::*;

/// A cost to minimise over a box; `cost(x)` must be a function of `x` alone (the GA reuses the
/// cost of a point it has scored before).
pub trait Cost: Sync {
    /// Lower and upper bound of each variable.
    fn bounds(&self) -> &[(f64, f64)];
    /// The cost at `x` (inside the bounds); NaN counts as worse than anything.
    fn cost(&self, x: &[f64]) -> f64;
}

/// A point and its cost.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluated {
    /// Variables.
    pub x: Vec<f64>,
    /// Cost.
    pub cost: f64,
}

/// Best and mean cost of one generation (paper Fig. 13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Generation {
    /// Generation number, 0 for the initial population.
    pub index: usize,
    /// Lowest cost in the population.
    pub best_cost: f64,
    /// Mean cost of the members that have one (the others give no physical absorber).
    pub mean_cost: f64,
}

/// Outcome of an optimisation.
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// Best point found.
    pub best: Evaluated,
    /// Cost history, one entry per generation (empty for local methods).
    pub history: Vec<Generation>,
    /// Cost evaluations used (the GA scores a repeated point once).
    pub evaluations: usize,
}

fn sort_key(c: f64) -> f64 {
    if c.is_nan() {
        f64::INFINITY
    } else {
        c
    }
}

fn score(cost: &impl Cost, xs: Vec<Vec<f64>>) -> Vec<Evaluated> {
    xs.into_par_iter().map(|x| Evaluated { cost: cost.cost(&x), x }).collect()
}

/// The costs of the population's points and of the batch being scored, by their bits: a GA's
/// children often repeat a parent or each other (a crossover of a parent with itself, a
/// converged population), and a cost is a function of its point alone, so a repeat takes the
/// cost it had. Only the current population is kept ([`Scored::keep`]), so the memory stays
/// that of a population.
#[derive(Default)]
struct Scored {
    costs: std::collections::HashMap<Vec<u64>, f64>,
}

impl Scored {
    fn key(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }

    /// `xs` with their costs, scoring (in parallel) only the points not seen before, each once;
    /// also the number of points scored.
    fn score(&mut self, cost: &impl Cost, xs: Vec<Vec<f64>>) -> (Vec<Evaluated>, usize) {
        let mut pending = std::collections::HashSet::new();
        let new: Vec<Vec<f64>> = xs
            .iter()
            .filter(|x| !self.costs.contains_key(&Self::key(x)) && pending.insert(Self::key(x)))
            .cloned()
            .collect();
        let scored = new.len();
        for e in score(cost, new) {
            self.costs.insert(Self::key(&e.x), e.cost);
        }
        let evaluated = xs.into_iter().map(|x| Evaluated { cost: self.costs[&Self::key(&x)], x }).collect();
        (evaluated, scored)
    }

    /// Forgets every point but those of `population`.
    fn keep(&mut self, population: &[Evaluated]) {
        self.costs = population.iter().map(|e| (Self::key(&e.x), e.cost)).collect();
    }
}

fn random_point(rng: &mut impl Rng, bounds: &[(f64, f64)]) -> Vec<f64> {
    bounds.iter().map(|&(lo, hi)| if hi > lo { rng.random_range(lo..=hi) } else { lo }).collect()
}

fn clamp(x: &mut [f64], bounds: &[(f64, f64)]) {
    for (v, &(lo, hi)) in x.iter_mut().zip(bounds) {
        *v = v.clamp(lo, hi);
    }
}

fn sort(pop: &mut [Evaluated]) {
    pop.sort_by(|a, b| sort_key(a.cost).total_cmp(&sort_key(b.cost)));
}

fn generation(index: usize, pop: &[Evaluated]) -> Generation {
    // Members with no physical absorber (NaN cost) are left out of the mean.
    let finite: Vec<f64> = pop.iter().map(|e| e.cost).filter(|c| c.is_finite()).collect();
    let mean = if finite.is_empty() { f64::NAN } else { finite.iter().sum::<f64>() / finite.len() as f64 };
    Generation { index, best_cost: pop[0].cost, mean_cost: mean }
}

/// Settings of the continuous GA of Haupt and Haupt (2004), *Practical Genetic Algorithms*,
/// ch. 3, as the paper uses it (its Table 2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaSettings {
    /// Population size N_pop.
    pub population: usize,
    /// Mutation rate μ: the fraction of variables (elite excluded) mutated per generation.
    pub mutation_rate: f64,
    /// Fraction of the population kept for mating (selection rate X).
    pub keep_fraction: f64,
    /// Generation limit.
    pub max_generations: usize,
    /// Stop when the best cost has not improved by more than `1e-9` (relative) for this many generations.
    pub stall_generations: usize,
}

impl Default for GaSettings {
    fn default() -> Self {
        Self { population: 16, mutation_rate: 0.2, keep_fraction: 0.5, max_generations: 200, stall_generations: 50 }
    }
}

/// The paper's GA: rank-weighted pairing of the kept half, single-point blending crossover,
/// uniform mutation sparing the elite, for a fixed seed the same answer on any thread count.
pub fn genetic_algorithm(cost: &impl Cost, s: &GaSettings, rng: &mut impl Rng) -> Optimum {
    let bounds = cost.bounds().to_vec();
    let nvar = bounds.len();
    let keep = ((s.population as f64 * s.keep_fraction).ceil() as usize).clamp(2, s.population);
    let mut scored = Scored::default();
    let (mut pop, mut evaluations) =
        scored.score(cost, (0..s.population).map(|_| random_point(rng, &bounds)).collect());
    sort(&mut pop);
    let mut history = vec![generation(0, &pop)];
    let (mut best, mut stall) = (pop[0].cost, 0);
    // Rank weights P_n = (N_keep − n + 1) / Σ.
    let total: f64 = (1..=keep).map(|n| n as f64).sum();
    let cumulative: Vec<f64> = (0..keep)
        .scan(0.0, |acc, n| {
            *acc += (keep - n) as f64 / total;
            Some(*acc)
        })
        .collect();
    let pick = |r: f64| cumulative.iter().position(|&c| r <= c).unwrap_or(keep - 1);
    for g in 1..=s.max_generations {
        if crate::interrupt::requested() {
            break;
        }
        let mut children = Vec::with_capacity(s.population - keep);
        while children.len() < s.population - keep {
            let (ma, pa) = (&pop[pick(rng.random())].x, &pop[pick(rng.random())].x);
            let alpha = rng.random_range(0..nvar);
            let beta: f64 = rng.random();
            let mut c1 = ma.clone();
            let mut c2 = pa.clone();
            c1[alpha] = ma[alpha] - beta * (ma[alpha] - pa[alpha]);
            c2[alpha] = pa[alpha] + beta * (ma[alpha] - pa[alpha]);
            c1[alpha + 1..nvar].copy_from_slice(&pa[alpha + 1..nvar]);
            c2[alpha + 1..nvar].copy_from_slice(&ma[alpha + 1..nvar]);
            children.push(c1);
            if children.len() < s.population - keep {
                children.push(c2);
            }
        }
        let mut next: Vec<Vec<f64>> = pop[..keep].iter().map(|e| e.x.clone()).chain(children).collect();
        let mutations = ((s.population - 1) as f64 * nvar as f64 * s.mutation_rate).ceil() as usize;
        let mut mutated = vec![false; s.population];
        for _ in 0..mutations {
            let row = rng.random_range(1..s.population);
            let col = rng.random_range(0..nvar);
            let (lo, hi) = bounds[col];
            next[row][col] = if hi > lo { rng.random_range(lo..=hi) } else { lo };
            mutated[row] = true;
        }
        // Kept members that were not mutated keep their cost; the rest are scored.
        let (old, fresh): (Vec<_>, Vec<_>) = next.into_iter().enumerate().partition(|(i, _)| *i < keep && !mutated[*i]);
        let mut kept: Vec<Evaluated> = old.into_iter().map(|(i, _)| pop[i].clone()).collect();
        let (fresh, count) = scored.score(cost, fresh.into_iter().map(|(_, x)| x).collect());
        evaluations += count;
        kept.extend(fresh);
        pop = kept;
        sort(&mut pop);
        scored.keep(&pop);
        history.push(generation(g, &pop));
        if pop[0].cost < best - 1e-9 * best.abs() {
            best = pop[0].cost;
            stall = 0;
        } else {
            stall += 1;
            if stall >= s.stall_generations {
                break;
            }
        }
    }
    Optimum { best: pop[0].clone(), history, evaluations }
}

/// Settings of differential evolution (Storn and Price 1997, DE/rand/1/bin).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeSettings {
    /// Population per variable.
    pub population_per_variable: usize,
    /// Differential weight F.
    pub weight: f64,
    /// Crossover probability CR.
    pub crossover: f64,
    /// Generation limit.
    pub max_generations: usize,
    /// Stop when the population's cost spread falls below this (relative).
    pub tolerance: f64,
}

impl Default for DeSettings {
    fn default() -> Self {
        Self { population_per_variable: 10, weight: 0.7, crossover: 0.9, max_generations: 200, tolerance: 1e-6 }
    }
}

/// Differential evolution over the box, then a bounded Nelder-Mead polish of the best point.
pub fn global_minimum(cost: &impl Cost, s: &DeSettings, rng: &mut impl Rng) -> Optimum {
    let bounds = cost.bounds().to_vec();
    let n = bounds.len();
    let np = (s.population_per_variable * n).max(4);
    let mut pop = score(cost, (0..np).map(|_| random_point(rng, &bounds)).collect());
    let mut evaluations = np;
    let mut history = Vec::new();
    for g in 0..s.max_generations {
        if crate::interrupt::requested() {
            break;
        }
        let trials: Vec<Vec<f64>> = (0..np)
            .map(|i| {
                let mut pick = || loop {
                    let j = rng.random_range(0..np);
                    if j != i {
                        break j;
                    }
                };
                let (a, b, c) = (pick(), pick(), pick());
                let forced = rng.random_range(0..n);
                let mut y = pop[i].x.clone();
                for k in 0..n {
                    if k == forced || rng.random::<f64>() < s.crossover {
                        y[k] = pop[a].x[k] + s.weight * (pop[b].x[k] - pop[c].x[k]);
                    }
                }
                clamp(&mut y, &bounds);
                y
            })
            .collect();
        evaluations += np;
        for (i, t) in score(cost, trials).into_iter().enumerate() {
            if sort_key(t.cost) <= sort_key(pop[i].cost) {
                pop[i] = t;
            }
        }
        let mut sorted = pop.clone();
        sort(&mut sorted);
        history.push(generation(g, &sorted));
        let (lo, hi) = (sorted[0].cost, sorted[np - 1].cost);
        if hi - lo <= s.tolerance * lo.abs().max(1e-300) {
            break;
        }
    }
    sort(&mut pop);
    let polished = nelder_mead(cost, &pop[0].x, 0.02, 2000);
    evaluations += polished.evaluations;
    let best = if polished.best.cost < pop[0].cost { polished.best } else { pop[0].clone() };
    Optimum { best, history, evaluations }
}

/// Bounded Nelder-Mead (points projected onto the box) from `start`, with an initial simplex of
/// `step` times each variable's range, for at most `max_evaluations` costs.
pub fn nelder_mead(cost: &impl Cost, start: &[f64], step: f64, max_evaluations: usize) -> Optimum {
    let bounds = cost.bounds().to_vec();
    let n = start.len();
    let eval = |x: &mut Vec<f64>| {
        clamp(x, &bounds);
        let c = cost.cost(x);
        Evaluated { x: x.clone(), cost: sort_key(c) }
    };
    let mut simplex = vec![eval(&mut start.to_vec())];
    for k in 0..n {
        let mut x = start.to_vec();
        let (lo, hi) = bounds[k];
        let d = step * (hi - lo).max(1e-12);
        x[k] = if x[k] + d <= hi { x[k] + d } else { x[k] - d };
        simplex.push(eval(&mut x));
    }
    let mut evaluations = n + 1;
    while evaluations < max_evaluations {
        sort(&mut simplex);
        let (best, worst) = (simplex[0].cost, simplex[n].cost);
        let spread =
            simplex.iter().flat_map(|e| e.x.iter().zip(&simplex[0].x).map(|(a, b)| (a - b).abs())).fold(0.0, f64::max);
        if (worst - best).abs() <= 1e-13 * best.abs().max(1e-300) && spread < 1e-10 {
            break;
        }
        let centroid: Vec<f64> = (0..n).map(|k| simplex[..n].iter().map(|e| e.x[k]).sum::<f64>() / n as f64).collect();
        let along =
            |t: f64| -> Vec<f64> { (0..n).map(|k| centroid[k] + t * (simplex[n].x[k] - centroid[k])).collect() };
        let reflected = eval(&mut along(-1.0));
        evaluations += 1;
        if reflected.cost < simplex[0].cost {
            let expanded = eval(&mut along(-2.0));
            evaluations += 1;
            simplex[n] = if expanded.cost < reflected.cost { expanded } else { reflected };
        } else if reflected.cost < simplex[n - 1].cost {
            simplex[n] = reflected;
        } else {
            let t = if reflected.cost < simplex[n].cost { -0.5 } else { 0.5 };
            let contracted = eval(&mut along(t));
            evaluations += 1;
            if contracted.cost < simplex[n].cost.min(reflected.cost) {
                simplex[n] = contracted;
            } else {
                let b = simplex[0].x.clone();
                for e in simplex.iter_mut().skip(1) {
                    let mut x: Vec<f64> = e.x.iter().zip(&b).map(|(v, bv)| bv + 0.5 * (v - bv)).collect();
                    *e = eval(&mut x);
                }
                evaluations += n;
            }
        }
    }
    sort(&mut simplex);
    Optimum { best: simplex[0].clone(), history: Vec::new(), evaluations }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use std::collections::HashMap;
    use std::sync::Mutex;

    /// A bowl, counting the calls per point.
    struct Counting {
        bounds: Vec<(f64, f64)>,
        calls: Mutex<HashMap<Vec<u64>, usize>>,
    }

    impl Cost for Counting {
        fn bounds(&self) -> &[(f64, f64)] {
            &self.bounds
        }
        fn cost(&self, x: &[f64]) -> f64 {
            *self.calls.lock().unwrap().entry(x.iter().map(|v| v.to_bits()).collect()).or_default() += 1;
            x.iter().map(|v| (v - 0.3) * (v - 0.3)).sum()
        }
    }

    #[test]
    fn the_ga_scores_a_repeat_of_its_population_once_and_counts_what_it_scores() {
        let cost = Counting { bounds: vec![(0.0, 1.0); 2], calls: Mutex::new(HashMap::new()) };
        let s = GaSettings { max_generations: 60, stall_generations: 60, ..Default::default() };
        let o = genetic_algorithm(&cost, &s, &mut rand_chacha::ChaCha8Rng::seed_from_u64(7));
        let calls = cost.calls.into_inner().unwrap();
        assert_eq!(o.evaluations, calls.values().sum::<usize>());
        // Repeats happened (fewer scored than a population of 16 over 60 generations of 8
        // children asks for), and the best point's cost is its cost.
        assert!(o.evaluations < 16 + 60 * 8, "{} evaluations: no repeat to skip", o.evaluations);
        assert_eq!(o.best.cost, o.best.x.iter().map(|v| (v - 0.3) * (v - 0.3)).sum::<f64>());
    }
}
