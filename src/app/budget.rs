//! The work budget: how many analysis steps a command asks for, checked before it starts.

use super::imports::*;
use super::steps::{shortest_period_s, STEPS_PER_SHORTEST_PERIOD};
use crate::scenario::in_scenario;

/// The tuning rule each absorber of the scenario is designed by in `run`.
pub(crate) fn absorber_rule(scenario: &Scenario) -> Vec<TuningName> {
    scenario.absorbers.iter().map(|a| a.tuning).collect()
}

/// Time-history runs per record that designing by `rules` costs (min-j1 runs its evaluations).
pub fn runs_of_design(scenario: &Scenario, rules: &[Vec<TuningName>]) -> f64 {
    let searches = rules.iter().filter(|r| r.contains(&TuningName::MinJ1)).count();
    (searches * scenario.design.j1_evaluations) as f64
}

/// The building with the scenario's absorbers designed by the closed forms (fixed points where
/// a search is asked for): what sets the analysis step, known before any design work.
pub(crate) fn preview_structure(scenario: &Scenario) -> Result<Structure> {
    let a = &scenario.analysis;
    let designer =
        Designer::new(&scenario.building, &scenario.absorbers, a.gravity_m_s2, a.response_floor, &scenario.design)?;
    let rule = |i: usize| match scenario.absorbers[i].tuning {
        TuningName::Manual => TuningName::Manual,
        _ => TuningName::FixedPoints,
    };
    let design = designer.design(&rule, None)?;
    Structure::new(
        &scenario.building,
        design.absorbers.iter().map(|d| d.absorber).collect(),
        a.equations,
        a.gravity_m_s2,
    )
}

/// Refuses, before it starts, work past `[analysis] max_steps`: `runs` analyses of every
/// record with and without the absorbers, each counted at its most (h alone; h and h/2 at a
/// fixed step; refinement to h/8 at the default step).
pub fn check_work(scenario: &Scenario, records: &[GroundMotion], runs: f64) -> Result<()> {
    let sizes: Vec<(usize, f64)> = records.iter().map(|g| (g.samples_m_s2().len(), g.dt_s())).collect();
    check_work_of(scenario, &sizes, runs)
}

/// [`check_work`] before the generated records exist: one run of each, from their keys alone
/// (so that a generator too large to analyse is refused before it allocates anything).
pub fn check_generated(scenario: &Scenario) -> Result<()> {
    let sizes: Vec<(usize, f64)> = scenario
        .records
        .iter()
        .filter_map(|r| match &r.source {
            RecordSource::Generated(g, _) => Some((g.samples(), g.dt_s)),
            _ => None,
        })
        .collect();
    check_work_of(scenario, &sizes, 1.0).map_err(|e| in_scenario(scenario, e))
}

/// [`check_work`] on records of (samples, sample step in s).
pub(crate) fn check_work_of(scenario: &Scenario, records: &[(usize, f64)], runs: f64) -> Result<()> {
    if runs <= 0.0 || records.is_empty() {
        return Ok(());
    }
    let a = &scenario.analysis;
    let structure = preview_structure(scenario)?;
    // h alone, or h and h/2 and, at the default step, refinement down to h/8: 1 + 2 + 4 + 8.
    let factor = match (a.error_estimate, a.step_s) {
        (false, _) => 1.0,
        (true, Some(_)) => 3.0,
        (true, None) => 15.0,
    };
    let target_s = a.step_s.unwrap_or_else(|| shortest_period_s(&structure) / STEPS_PER_SHORTEST_PERIOD);
    let per_interval = |dt_s: f64| (dt_s / target_s * (1.0 - 1e-9)).ceil().max(1.0);
    let total: f64 =
        records.iter().map(|&(n, dt)| (n.saturating_sub(1)) as f64 * per_interval(dt) * 2.0 * factor * runs).sum();
    if total.is_finite() && total <= a.max_steps {
        return Ok(());
    }
    let why = match a.step_s {
        Some(h) => format!("step_s = {} s; give a larger step_s", crate::numbers::show(h)),
        None => {
            let own = fastest_absorber(&structure, a.gravity_m_s2, target_s * STEPS_PER_SHORTEST_PERIOD);
            format!(
                "the default step {target_s:.3e} s is 1/{STEPS_PER_SHORTEST_PERIOD} of the shortest natural period{}; give step_s",
                own.map_or_else(String::new, |k| format!(", that of [[absorbers]] #{k} (check its values)"))
            )
        }
    };
    Err(Error::Scenario {
        path: scenario.path.clone(),
        message: format!(
            "[analysis] this would take {total:.2e} analysis steps ({runs} runs of {} records, {why}), above max_steps = {:e}; raise max_steps to allow it",
            records.len(),
            a.max_steps
        ),
    })
}

/// The absorber whose own natural period is the shortest period of the model, if one is.
pub(crate) fn fastest_absorber(structure: &Structure, gravity_m_s2: f64, shortest_s: f64) -> Option<usize> {
    structure.absorbers().iter().enumerate().find_map(|(i, ab)| {
        let own_s = std::f64::consts::TAU / ab.natural_frequency_rad_s(gravity_m_s2);
        (own_s <= 1.5 * shortest_s || !shortest_s.is_finite() || shortest_s == 0.0).then_some(i + 1)
    })
}
