//! `seismic run`: every record with and without the absorbers, and the report of the run.

use super::budget::{absorber_rule, check_work, runs_of_design};
use super::imports::*;
use super::j1::J1Evaluator;
use super::records::{check_records, load_records, source_label};
use super::steps::{nonzero_response, simulate, step_control};
use crate::scenario::in_scenario;

/// Everything a `run` computed.
#[derive(Debug, Clone)]
pub struct RunReport {
    /// Scenario name.
    pub scenario: String,
    /// Natural frequencies of the bare building, Hz.
    pub frequencies_hz: Vec<f64>,
    /// Equivalent mass of each mode at the response floor, kg.
    pub equivalent_masses_kg: Vec<f64>,
    /// The designed absorbers.
    pub absorbers: Vec<DesignedAbsorber>,
    /// Analysis settings used.
    pub analysis: AnalysisSettings,
    /// Whether the storeys yield (`[building.hysteresis]`).
    pub yielding: bool,
    /// One result per record, in scenario order.
    pub records: Vec<RecordResult>,
    /// Recordings given as components (`components = [...]`): J1 per component and the worse.
    pub recordings: Vec<Recording>,
    /// Generated records with several realisations: their members.
    pub ensembles: Vec<Ensemble>,
}

/// The realisations of one generated record (`realisations = N`).
#[derive(Debug, Clone, PartialEq)]
pub struct Ensemble {
    /// Its name.
    pub name: String,
    /// Indices into [`RunReport::records`].
    pub members: Vec<usize>,
}

/// Mean, sample standard deviation and 84th percentile (linear between order statistics, at
/// 0.84 (n − 1)) of a set of values.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Statistics {
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1; None for one value).
    pub std: Option<f64>,
    /// 84th percentile.
    pub p84: f64,
}

/// The [`Statistics`] of `values` (at least one).
pub fn statistics(values: &[f64]) -> Statistics {
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let var = (values.len() > 1).then(|| values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0));
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let at = 0.84 * (n - 1.0);
    let (lo, frac) = (at.floor() as usize, at - at.floor());
    let p84 = sorted[lo] + frac * (sorted[(lo + 1).min(sorted.len() - 1)] - sorted[lo]);
    Statistics { mean, std: var.map(f64::sqrt), p84 }
}

/// The records of `specs` grouped by the key `key_of` gives them (records without one left
/// out), groups in order of first appearance: (key, [(tag, record index)]).
fn groups<T>(
    specs: &[RecordSpec],
    key_of: impl Fn(&RecordSpec) -> Option<(String, T)>,
) -> Vec<(String, Vec<(T, usize)>)> {
    let mut out: Vec<(String, Vec<(T, usize)>)> = Vec::new();
    for (i, spec) in specs.iter().enumerate() {
        let Some((key, tag)) = key_of(spec) else { continue };
        match out.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push((tag, i)),
            None => out.push((key, vec![(tag, i)])),
        }
    }
    out
}

fn ensembles(specs: &[RecordSpec]) -> Vec<Ensemble> {
    groups(specs, |s| s.realisation_of.clone().map(|n| (n, ())))
        .into_iter()
        .map(|(name, members)| Ensemble { name, members: members.into_iter().map(|m| m.1).collect() })
        .collect()
}

/// A recording of several components, each run as its own record.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    /// Its name.
    pub name: String,
    /// (component, index into [`RunReport::records`]), in scenario order.
    pub components: Vec<(String, usize)>,
    /// Index into [`RunReport::records`] of the component with the largest J1.
    pub worse: usize,
}

/// The recordings among `specs`, with the component of largest J1 in `results`.
fn recordings(specs: &[RecordSpec], results: &[RecordResult]) -> Vec<Recording> {
    let j1 = |i: usize| results[i].performance.j1;
    groups(specs, |s| s.component_of.clone())
        .into_iter()
        .map(|(name, components)| {
            let worse = components.iter().map(|c| c.1).fold(components[0].1, |w, i| if j1(i) > j1(w) { i } else { w });
            Recording { name, components, worse }
        })
        .collect()
}

/// Results under one record.
#[derive(Debug, Clone)]
pub struct RecordResult {
    /// Record name.
    pub name: String,
    /// The record as a title names it (event, station, component where known).
    pub title: String,
    /// Where it came from.
    pub source: String,
    /// What its file says about it (format, station, component, units, stated peak).
    pub meta: crate::record::RecordMeta,
    /// Samples in the record.
    pub samples: usize,
    /// Scale factor applied (-): `scale`, times the `scale_to` or `[scaling]` factor.
    pub scale: f64,
    /// Peak ground acceleration after scaling, m/s².
    pub pga_m_s2: f64,
    /// Record sample step, s.
    pub dt_s: f64,
    /// Analysis step, s.
    pub step_s: f64,
    /// Response with absorbers.
    pub controlled: Peaks,
    /// Response of the bare building.
    pub uncontrolled: Peaks,
    /// J1 and the other ratios.
    pub performance: Performance,
    /// Energy balance error of the controlled run (-).
    pub energy_balance_error: f64,
    /// The controlled run's energy balance at its end.
    pub energy: EnergyBalance,
    /// Every storey's response with the absorbers, ground storey first.
    pub storeys: Vec<StoreyResponse>,
    /// Every storey's response of the bare building.
    pub storeys_uncontrolled: Vec<StoreyResponse>,
    /// Force-drift loops with the absorbers, at the record samples.
    pub loops: StoreyLoops,
    /// Force-drift loops of the bare building.
    pub loops_uncontrolled: StoreyLoops,
    /// Controlled history at the record samples.
    pub history: History,
    /// Uncontrolled response-floor displacement at the record samples, m.
    pub uncontrolled_response_m: Vec<f64>,
    /// Integrator counters of the controlled run.
    pub stats: IntegrationStats,
    /// Estimated relative step error of J1 and the peaks (None when not estimated).
    pub j1_error_estimate: Option<f64>,
    /// What makes this result doubtful (step accuracy, plausibility), in words.
    pub warnings: Vec<String>,
    /// Wall time of all analyses of this record, s.
    pub elapsed_s: f64,
}

/// Runs a scenario: designs the absorbers, then every record with and without them, in parallel.
pub fn run(scenario: &Scenario) -> Result<RunReport> {
    run_records(scenario, &load_records(scenario)?)
}

/// [`run`] on records already read by [`load_records`].
pub fn run_records(scenario: &Scenario, records: &[GroundMotion]) -> Result<RunReport> {
    run_with_progress(scenario, records, &|_, _| {})
}

/// [`run_records`], calling `progress(records done, records in all)` as records finish.
pub fn run_with_progress(
    scenario: &Scenario,
    records: &[GroundMotion],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunReport> {
    run_inner(scenario, records, progress).map_err(|e| in_scenario(scenario, e))
}

fn run_inner(
    scenario: &Scenario,
    records: &[GroundMotion],
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<RunReport> {
    let a = &scenario.analysis;
    check_records(scenario, records)?;
    check_work(scenario, records, runs_of_design(scenario, &[absorber_rule(scenario)]) + 1.0)?;
    let bare = Structure::bare(&scenario.building, a.gravity_m_s2)?;
    let designer =
        Designer::new(&scenario.building, &scenario.absorbers, a.gravity_m_s2, a.response_floor, &scenario.design)?;
    let j1 = J1Evaluator::new(&bare, records, a);
    let design = designer.design(&|i| scenario.absorbers[i].tuning, Some(&|abs: &[Absorber]| j1.mean_j1(abs)))?;
    let absorbers = design.absorbers;
    let structure = Structure::new(
        &scenario.building,
        absorbers.iter().map(|d| d.absorber).collect(),
        a.equations,
        a.gravity_m_s2,
    )?;
    let done = std::sync::atomic::AtomicUsize::new(0);
    progress(0, records.len());
    let results = records
        .par_iter()
        .zip(&scenario.records)
        .map(|(ground, spec)| {
            let r = run_record(&structure, &bare, ground, spec, scenario);
            progress(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, records.len());
            r
        })
        .collect::<Result<Vec<_>>>()?;
    let modes = scenario.building.modes();
    let equivalent_masses_kg = (1..=scenario.building.storey_count())
        .map(|m| modes.equivalent_mass(scenario.building.mass(), m, a.response_floor).unwrap_or(f64::INFINITY))
        .collect();
    Ok(RunReport {
        scenario: scenario.name.clone(),
        frequencies_hz: modes.frequencies_hz(),
        equivalent_masses_kg,
        absorbers,
        analysis: a.clone(),
        yielding: scenario.building.hysteresis().is_some(),
        recordings: recordings(&scenario.records, &results),
        ensembles: ensembles(&scenario.records),
        records: results,
    })
}

/// One record's analyses at one step count: with and without the absorbers.
struct Pair {
    controlled: Peaks,
    history: History,
    energy: EnergyBalance,
    stats: IntegrationStats,
    uncontrolled: Peaks,
    uncontrolled_history: History,
    storeys: (Vec<StoreyResponse>, StoreyLoops),
    storeys_uncontrolled: (Vec<StoreyResponse>, StoreyLoops),
}

fn analyse_pair(
    structure: &Structure,
    bare: &Structure,
    ground: &GroundMotion,
    n: usize,
    a: &AnalysisSettings,
) -> Result<Pair> {
    // Both runs with one recorder type (the bare one without energies): one compiled copy of
    // the step loops.
    let mut unc = (
        (
            ResponseRecorder::new(Layout::of(bare, a.response_floor), bare.dof_count(), Some(n)),
            StoreyRecorder::new(bare, Some(n)),
        ),
        None::<&mut EnergyRecorder<Structure>>,
    );
    simulate(bare, ground, n, a, &mut unc)?;
    let ((unc, unc_storeys), _) = unc;
    let (uncontrolled, uncontrolled_history) = unc.finish();
    nonzero_response(uncontrolled.response_m(), ground.name())?;
    let mut energy = EnergyRecorder::new(structure);
    let mut rec = (
        (
            ResponseRecorder::new(Layout::of(structure, a.response_floor), structure.dof_count(), Some(n)),
            StoreyRecorder::new(structure, Some(n)),
        ),
        Some(&mut energy),
    );
    let stats = simulate(structure, ground, n, a, &mut rec)?;
    let ((response, storeys), _) = rec;
    let (controlled, history) = response.finish();
    Ok(Pair {
        controlled,
        history,
        energy: energy.balance(),
        stats,
        uncontrolled,
        uncontrolled_history,
        storeys: storeys.finish(),
        storeys_uncontrolled: unc_storeys.finish(),
    })
}

fn run_record(
    structure: &Structure,
    bare: &Structure,
    ground: &GroundMotion,
    spec: &RecordSpec,
    scenario: &Scenario,
) -> Result<RecordResult> {
    let a = &scenario.analysis;
    let start = Instant::now();
    let context = |e: Error| match e {
        Error::Integration(source) => Error::Analysis { record: spec.name.clone(), source },
        other => other,
    };
    let control = step_control(structure, ground.dt_s(), a);
    let c: Converged<Pair> = converge(
        control,
        |n| analyse_pair(structure, bare, ground, n, a),
        |p| {
            [
                p.controlled.response_m() / p.uncontrolled.response_m(),
                p.controlled.response_m(),
                p.uncontrolled.response_m(),
            ]
        },
    )
    .map_err(context)?;
    let n = c.substeps;
    let p = c.result;
    let r = a.response_floor - 1;
    let step_s = ground.dt_s() / n as f64;
    let mut warnings = c.warnings;
    warnings.extend(crate::plausibility::response_warnings(
        &p.controlled,
        Some(&p.uncontrolled),
        scenario.building.storey_heights_m(),
        scenario.building.hysteresis().is_some(),
        structure.absorbers(),
    ));
    warnings.extend(crate::plausibility::run_warnings(ground, a.step_s, step_s, p.energy.error));
    Ok(RecordResult {
        name: spec.name.clone(),
        title: spec.title(),
        source: source_label(spec),
        meta: ground.meta().clone(),
        samples: ground.samples_m_s2().len(),
        scale: ground.scale(),
        pga_m_s2: ground.pga_m_s2(),
        dt_s: ground.dt_s(),
        step_s,
        performance: performance(&p.controlled, &p.uncontrolled),
        controlled: p.controlled,
        uncontrolled: p.uncontrolled,
        energy_balance_error: p.energy.error,
        energy: p.energy,
        storeys: p.storeys.0,
        loops: p.storeys.1,
        storeys_uncontrolled: p.storeys_uncontrolled.0,
        loops_uncontrolled: p.storeys_uncontrolled.1,
        uncontrolled_response_m: (0..p.uncontrolled_history.time_s.len())
            .map(|i| p.uncontrolled_history.value(i, r))
            .collect(),
        history: p.history,
        stats: p.stats,
        j1_error_estimate: c.error_estimate,
        warnings,
        elapsed_s: start.elapsed().as_secs_f64(),
    })
}
