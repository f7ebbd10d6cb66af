//! Mass-ratio sweeps (paper §4.2, Figs. 14-15): at every point every absorber is redesigned by
//! each method and J1 is measured under every record and scale. Points run in parallel; each
//! point's design is seeded from the scenario alone, so the table does not depend on the thread
//! count and a row equals a single `seismic run` of its point; a point that fails becomes rows
//! with its error; `Shard` splits the points over machines.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::app::{check_records, check_work, in_scenario, runs_of_design, J1Evaluator, Sample};
use crate::design::{Design, Designer};
use crate::design::{MassSpec, TuningName};
use crate::error::{Error, Result};
use crate::model::{Absorber, Structure};
use crate::record::GroundMotion;
use crate::scenario::{Scenario, SweepMode};

/// Lane groups of jobs per chunk of a sweep: a chunk's rows reach the journal together, and its
/// designs that share a step count share lanes (more groups per chunk, fuller lanes).
const CHUNK_LANE_GROUPS: usize = 8;

/// One point of a sweep: the mass ratio of every varied absorber.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Position in the sweep, from 0.
    pub index: usize,
    /// `"mu1"` or `"mu2"` for a line, `"grid"` for a grid.
    pub line: String,
    /// (absorber index from 0, mass ratio).
    pub ratios: Vec<(usize, f64)>,
}

/// One row of `j1_table.csv`: a point, a design, a record and a scale.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// Point index.
    pub point: usize,
    /// Line of the point (`mu1`, `mu2` or `grid`).
    pub line: String,
    /// Record name.
    pub record: String,
    /// Design method.
    pub design: String,
    /// Mass ratio of absorber 1 (-).
    pub mu1: Option<f64>,
    /// Mass ratio of absorber 2 (-).
    pub mu2: Option<f64>,
    /// Scale applied to the record (-).
    pub scale: f64,
    /// J1 (-).
    #[serde(rename = "J1")]
    pub j1: Option<f64>,
    /// Peak response-floor displacement with the absorbers, m (`peak_x<r>_m` in the table).
    pub peak_response_m: Option<f64>,
    /// The same without them, m (`peak_x<r>_uncontrolled_m`).
    pub peak_response_uncontrolled_m: Option<f64>,
    /// Largest stroke of absorber #1's kind (degrees for an angle, else m), under that kind's
    /// key in the table (`max_pendulum_angle_deg`).
    pub max_stroke: Option<f64>,
    /// Largest storey ductility (peak drift over yield drift, -) with the absorbers; empty for
    /// linear storeys.
    pub peak_ductility: Option<f64>,
    /// The same without them (-).
    pub peak_ductility_uncontrolled: Option<f64>,
    /// Largest |residual drift| over the storeys with the absorbers, m; empty for linear
    /// storeys.
    pub residual_drift_m: Option<f64>,
    /// The same without them, m.
    pub residual_drift_uncontrolled_m: Option<f64>,
    /// The design's FRF cost (paper Eq. 16).
    pub frf_cost: Option<f64>,
    /// `ok`, or the error that stopped this row.
    pub status: String,
    /// Estimated relative step error of J1 and the peaks (-).
    pub j1_error_estimate: Option<f64>,
    /// What makes the row doubtful (step accuracy, plausibility), `; `-separated; empty if nothing.
    pub warnings: String,
    /// The record's file (or built-in record) and format, station and component where known.
    pub source: String,
}

impl SweepRow {
    /// True when the row was computed.
    pub fn is_ok(&self) -> bool {
        self.status == "ok"
    }
}

/// The K-th (1-based) of N disjoint slices of the points: those with `index % N == K − 1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// K, from 1.
    pub index: usize,
    /// N.
    pub count: usize,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        let (k, n) = s.split_once('/').ok_or_else(|| format!("--shard {s:?}: expected K/N, e.g. 2/8"))?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| format!("--shard {s:?}: K is not a number"))?,
            n.trim().parse().map_err(|_| format!("--shard {s:?}: N is not a number"))?,
        );
        if n == 0 || k == 0 || k > n {
            return Err(format!("--shard {s:?}: need 1 <= K <= N"));
        }
        Ok(Self { index: k, count: n })
    }
}

/// The points of the scenario's sweep, in order.
pub fn points(scenario: &Scenario) -> Vec<SweepPoint> {
    let s = &scenario.sweep;
    let mut points = Vec::new();
    match s.mode {
        SweepMode::Lines => {
            for (absorber, values) in &s.ratios {
                for &v in values {
                    points.push(SweepPoint {
                        index: points.len(),
                        line: format!("mu{}", absorber + 1),
                        ratios: vec![(*absorber, v)],
                    });
                }
            }
        }
        SweepMode::Grid => {
            let mut combos: Vec<Vec<(usize, f64)>> = vec![Vec::new()];
            for (absorber, values) in &s.ratios {
                combos = combos
                    .into_iter()
                    .flat_map(|c| values.iter().map(move |&v| [c.clone(), vec![(*absorber, v)]].concat()))
                    .collect();
            }
            for ratios in combos.into_iter().filter(|c| !c.is_empty()) {
                points.push(SweepPoint { index: points.len(), line: "grid".into(), ratios });
            }
        }
    }
    points
}

/// The designs of one point and method: the scenario's absorbers with the point's mass ratios.
fn point_specs(scenario: &Scenario, point: &SweepPoint) -> Vec<crate::design::AbsorberSpec> {
    let mut specs = scenario.absorbers.clone();
    for &(i, mu) in &point.ratios {
        specs[i].mass = MassSpec::Ratio(mu);
    }
    specs
}

/// The absorbers `method` designs at `point`. Every point's GA runs from the scenario's own
/// seed: a row is what a single run of that point gives, whatever thread computed it.
fn design_job(scenario: &Scenario, point: &SweepPoint, method: TuningName, first: &J1Evaluator) -> Result<Design> {
    let specs = point_specs(scenario, point);
    let a = &scenario.analysis;
    Designer::new(&scenario.building, &specs, a.gravity_m_s2, a.response_floor, &scenario.design)
        .and_then(|d| {
            let rule = |i: usize| if specs[i].tuning == TuningName::Manual { TuningName::Manual } else { method };
            d.design(&rule, Some(&|abs: &[Absorber]| first.mean_j1(abs)))
        })
        .map_err(|e| in_scenario(scenario, e))
}

/// A row of `point` and `method` under `record` at `scale`, with nothing computed yet.
fn blank_row(scenario: &Scenario, point: &SweepPoint, method: TuningName, record: &str, scale: f64) -> SweepRow {
    let specs = point_specs(scenario, point);
    let ratio = |i: usize| match specs.get(i).map(|a| a.mass) {
        Some(MassSpec::Ratio(m)) => Some(m),
        _ => None,
    };
    SweepRow {
        point: point.index,
        line: point.line.clone(),
        record: record.to_string(),
        design: method.label().to_string(),
        mu1: ratio(0),
        mu2: ratio(1),
        scale,
        j1: None,
        peak_response_m: None,
        peak_response_uncontrolled_m: None,
        max_stroke: None,
        peak_ductility: None,
        peak_ductility_uncontrolled: None,
        residual_drift_m: None,
        residual_drift_uncontrolled_m: None,
        frf_cost: None,
        status: "ok".into(),
        j1_error_estimate: None,
        warnings: String::new(),
        source: String::new(),
    }
}

/// The rows of several (point, design) jobs, in job, scale, record order: the jobs are designed
/// in parallel, then the designs' time histories under each record run together (in lockstep
/// lanes where their layouts allow, [`J1Evaluator::evaluate_all`]; the records in parallel),
/// each equal to its own single run.
fn run_jobs(
    scenario: &Scenario,
    jobs: &[(&SweepPoint, usize)],
    evaluators: &[(f64, J1Evaluator)],
    names: &[String],
    sources: &[String],
) -> Vec<Vec<SweepRow>> {
    let method = |d: usize| scenario.sweep.designs[d];
    let designed: Vec<Result<Design>> =
        jobs.par_iter().map(|&(p, d)| design_job(scenario, p, method(d), &evaluators[0].1)).collect();
    let absorbers: Vec<Vec<Absorber>> = designed
        .iter()
        .filter_map(|d| d.as_ref().ok().map(|d| d.absorbers.iter().map(|x| x.absorber).collect()))
        .collect();

    let samples: Vec<Vec<Vec<Result<Sample>>>> = evaluators
        .iter()
        .map(|(_, e)| (0..names.len()).into_par_iter().map(|i| e.evaluate_all(&absorbers, i)).collect())
        .collect();
    let mut rows: Vec<Vec<SweepRow>> = Vec::with_capacity(jobs.len());
    // The k-th designed job's samples are samples[scale][record][k].
    let mut k = 0;
    for (&(point, d), designed) in jobs.iter().zip(&designed) {
        let designed = designed.as_ref().map(|design| {
            k += 1;
            (design, k - 1)
        });
        let mut job_rows = Vec::new();
        for (s, (scale, _)) in evaluators.iter().enumerate() {
            for (i, name) in names.iter().enumerate() {
                let mut r = blank_row(scenario, point, method(d), name, *scale);
                r.source = sources[i].clone();
                match &designed {
                    Err(e) => r.status = e.to_string(),
                    Ok((design, k)) => {
                        r.frf_cost = Some(design.cost);
                        match &samples[s][i][*k] {
                            Ok(s) => {
                                r.j1 = Some(s.j1);
                                r.peak_response_m = Some(s.peak_m);
                                r.peak_response_uncontrolled_m = Some(s.peak_uncontrolled_m);
                                r.max_stroke = s.max_stroke;
                                r.peak_ductility = s.peak_ductility;
                                r.peak_ductility_uncontrolled = s.peak_ductility_uncontrolled;
                                r.residual_drift_m = s.residual_drift_m;
                                r.residual_drift_uncontrolled_m = s.residual_drift_uncontrolled_m;
                                r.j1_error_estimate = s.j1_error_estimate;
                                r.warnings = s.warnings.join("; ");
                            }
                            Err(e) => r.status = e.to_string(),
                        }
                    }
                }
                job_rows.push(r);
            }
        }
        rows.push(job_rows);
    }
    rows
}

/// What a sweep does besides computing: rows it need not recompute, and where finished jobs go.
pub struct SweepHooks<'a> {
    /// Rows from an earlier, interrupted run of the same sweep: their jobs are not run again.
    pub done: Vec<SweepRow>,
    /// Called with each finished job's rows (a journal, so an interrupted run can resume); not
    /// for the jobs of a chunk that ran while a stop was asked for ([`crate::interrupt`]).
    pub finished: &'a (dyn Fn(&[SweepRow]) + Sync),
    /// Called with (jobs done, jobs in all) as jobs finish.
    pub progress: &'a (dyn Fn(usize, usize) + Sync),
}

/// The fingerprint of a sweep: SHA-256 over the program version and build (a hash of its
/// sources, `build.rs`), the scenario's text and
/// every record as read (name, step, samples), which is everything a row depends on. A journal
/// or shard with another fingerprint was made by another sweep.
pub fn fingerprint(scenario: &Scenario, records: &[GroundMotion]) -> String {
    use sha2::{Digest, Sha256};
    let mut h = Sha256::new();
    h.update(format!("seismic {} build {}\n", env!("CARGO_PKG_VERSION"), env!("SEISMIC_BUILD_ID")));
    h.update(scenario.text.as_bytes());
    for (g, spec) in records.iter().zip(&scenario.records) {
        h.update(spec.name.as_bytes());
        h.update([0]);
        h.update(g.dt_s().to_le_bytes());
        for v in g.samples_m_s2() {
            h.update(v.to_le_bytes());
        }
    }
    h.finalize().iter().map(|b| format!("{b:02x}")).collect()
}

/// The key of a sweep's resume journal: its fingerprint and the shard it runs.
pub fn journal_key(fingerprint: &str, shard: Option<Shard>) -> String {
    match shard {
        Some(s) => format!("{fingerprint} shard {}/{}", s.index, s.count),
        None => format!("{fingerprint} whole"),
    }
}

/// Checks a sweep before any work: something to vary, the records, the work budget.
pub fn check_sweep(scenario: &Scenario, records: &[GroundMotion]) -> Result<()> {
    if scenario.sweep.ratios.is_empty() {
        return Err(Error::Scenario {
            path: scenario.path.clone(),
            message: "[sweep] nothing to vary: give mu1 or mu2 (absorbers given by mass_ratio)".into(),
        });
    }
    check_records(scenario, records)?;
    let jobs = (points(scenario).len() * scenario.sweep.designs.len()) as f64;
    let rules: Vec<Vec<TuningName>> = scenario.sweep.designs.iter().map(|d| vec![*d]).collect();
    let searches = runs_of_design(scenario, &rules) * points(scenario).len() as f64;
    check_work(scenario, records, jobs * scenario.sweep.scales.len() as f64 + searches)
        .map_err(|e| in_scenario(scenario, e))
}

/// The `source` column of the rows of record `g` (given by `spec`): where it comes from, its
/// format, station and component.
pub fn row_source(spec: &crate::scenario::RecordSpec, g: &GroundMotion) -> String {
    let m = g.meta();
    let mut label = format!("{} [{}", crate::app::source_label(spec), m.format);
    for part in [&m.station, &m.component].into_iter().flatten() {
        label.push_str(&format!(", {part}"));
    }
    label.push(']');
    label
}

/// Runs the scenario's sweep (or one shard of it) on records read by
/// [`crate::app::load_records`]. Rows come in point, design, scale, record order; the jobs
/// (point, design) already in `hooks.done` are taken from there. Fails with
/// [`Error::Interrupted`] when a stop was asked for ([`crate::interrupt`]) during the sweep.
pub fn sweep_with(
    scenario: &Scenario,
    records: &[GroundMotion],
    shard: Option<Shard>,
    hooks: SweepHooks,
) -> Result<Vec<SweepRow>> {
    check_sweep(scenario, records)?;
    let a = &scenario.analysis;
    let bare = Structure::bare(&scenario.building, a.gravity_m_s2)?;
    let scaled: Vec<(f64, Vec<GroundMotion>)> =
        scenario.sweep.scales.iter().map(|&s| (s, records.iter().map(|g| g.scaled(s)).collect())).collect();
    let evaluators: Vec<(f64, J1Evaluator)> =
        scaled.iter().map(|(s, recs)| (*s, J1Evaluator::new(&bare, recs, a))).collect();
    let names: Vec<String> = scenario.records.iter().map(|r| r.name.clone()).collect();
    let sources: Vec<String> = scenario.records.iter().zip(records).map(|(spec, g)| row_source(spec, g)).collect();
    let selected: Vec<SweepPoint> =
        points(scenario).into_iter().filter(|p| shard.is_none_or(|s| p.index % s.count == s.index - 1)).collect();
    let jobs: Vec<(&SweepPoint, usize)> =
        selected.iter().flat_map(|p| (0..scenario.sweep.designs.len()).map(move |d| (p, d))).collect();
    let expected_rows = scenario.sweep.scales.len() * names.len();
    let previous = |p: &SweepPoint, d: usize| -> Option<Vec<SweepRow>> {
        let label = scenario.sweep.designs[d].label();
        let rows: Vec<SweepRow> =
            hooks.done.iter().filter(|r| r.point == p.index && r.design == label).cloned().collect();
        // A row whose record or source is not this sweep's (a journal edited or damaged by hand:
        // its last field cut) is not taken; the job runs again.
        let ours = |r: &SweepRow| names.iter().position(|n| *n == r.record).is_some_and(|i| sources[i] == r.source);
        (rows.len() == expected_rows && rows.iter().all(ours)).then_some(rows)
    };
    let done = std::sync::atomic::AtomicUsize::new(0);
    let total = jobs.len();
    (hooks.progress)(0, total);
    // Jobs go in chunks of a few lane groups: the chunk's designs step their records together,
    // in lanes of those that share a step count.
    let rows: Vec<Vec<Vec<SweepRow>>> = jobs
        .par_chunks(CHUNK_LANE_GROUPS * crate::lanes::width())
        .map(|chunk| {
            // Once a stop is asked for, the chunks not yet started are skipped.
            if crate::interrupt::requested() {
                return Vec::new();
            }
            let todo: Vec<(&SweepPoint, usize)> =
                chunk.iter().copied().filter(|&(p, d)| previous(p, d).is_none()).collect();
            let mut computed = run_jobs(scenario, &todo, &evaluators, &names, &sources).into_iter();
            // A chunk that ran while a stop was asked for may hold rows cut short: never journalled.
            let whole = !crate::interrupt::requested();
            chunk
                .iter()
                .map(|&(p, d)| {
                    let rows = previous(p, d).unwrap_or_else(|| {
                        let rows = computed.next().expect("one computed job per job to do");
                        if whole {
                            (hooks.finished)(&rows);
                        }
                        rows
                    });
                    (hooks.progress)(done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1, total);
                    rows
                })
                .collect()
        })
        .collect();
    crate::interrupt::check()?;
    Ok(rows.into_iter().flatten().flatten().collect())
}

/// [`sweep_with`] from scratch, reading the records and reporting progress only.
pub fn sweep(
    scenario: &Scenario,
    shard: Option<Shard>,
    progress: &(dyn Fn(usize, usize) + Sync),
) -> Result<Vec<SweepRow>> {
    let records = crate::app::load_records(scenario)?;
    sweep_with(scenario, &records, shard, SweepHooks { done: Vec::new(), finished: &|_| {}, progress })
}

/// Joins shard tables into the table one unsharded run writes: every expected row exactly once,
/// in order.
pub fn merge(scenario: &Scenario, tables: Vec<(String, Vec<SweepRow>)>) -> Result<Vec<SweepRow>> {
    let designs: Vec<&str> = scenario.sweep.designs.iter().map(|d| d.label()).collect();
    let records: Vec<&str> = scenario.records.iter().map(|r| r.name.as_str()).collect();
    let scales = &scenario.sweep.scales;
    let key = |r: &SweepRow| -> Option<(usize, usize, usize, usize)> {
        let d = designs.iter().position(|x| *x == r.design)?;
        let s = scales.iter().position(|x| *x == r.scale)?;
        let rec = records.iter().position(|x| *x == r.record)?;
        Some((r.point, d, s, rec))
    };
    let mut keyed = Vec::new();
    let labels: Vec<String> = tables.iter().map(|(l, _)| l.clone()).collect();
    for (shard, row) in tables.into_iter().enumerate().flat_map(|(k, (_, rows))| rows.into_iter().map(move |r| (k, r)))
    {
        let k = key(&row).ok_or_else(|| {
            merge_error(
                scenario,
                format!(
                    "row of point {} ({} / {} / scale {}) is not in this scenario's sweep",
                    row.point, row.design, row.record, row.scale
                ),
            )
        })?;
        keyed.push((k, shard, row));
    }
    keyed.sort_by_key(|a| a.0);
    if let Some(w) = keyed.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(merge_error(
            scenario,
            format!("point {} appears in two shards: {} and {}", w[0].2.point, labels[w[0].1], labels[w[1].1]),
        ));
    }
    let expected = points(scenario).len() * designs.len() * scales.len() * records.len();
    if keyed.len() != expected {
        let present: std::collections::BTreeSet<usize> = keyed.iter().map(|(k, _, _)| k.0).collect();
        let missing: Vec<usize> = (0..points(scenario).len()).filter(|p| !present.contains(p)).take(10).collect();
        return Err(merge_error(
            scenario,
            format!("{} of {expected} rows present; missing points include {missing:?}", keyed.len()),
        ));
    }
    Ok(keyed.into_iter().map(|(_, _, r)| r).collect())
}

fn merge_error(scenario: &Scenario, message: String) -> Error {
    Error::Scenario { path: scenario.path.clone(), message: format!("merge: {message}") }
}
