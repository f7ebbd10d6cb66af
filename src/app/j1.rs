//! J1 of candidate absorbers under the scenario's records, with the uncontrolled peaks computed
//! once (what the sweeps and the J1-minimising design call many times).

use super::imports::*;
use super::steps::{nonzero_response, simulate, simulate_lanes, step_control, substeps};
use std::sync::Arc;

/// J1 and the peaks behind it, for one record.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    /// J1 (-).
    pub j1: f64,
    /// Peak response-floor displacement with the absorbers, m.
    pub peak_m: f64,
    /// The same without them, m.
    pub peak_uncontrolled_m: f64,
    /// Largest stroke of absorber #1's kind (degrees for an angle, else m; None without absorbers).
    pub max_stroke: Option<f64>,
    /// Largest storey ductility (peak drift over yield drift, -) with the absorbers and
    /// without them; None for linear storeys.
    pub peak_ductility: Option<f64>,
    /// See [`Sample::peak_ductility`].
    pub peak_ductility_uncontrolled: Option<f64>,
    /// Largest |residual drift| over the storeys (the drift at the end of the run), m, with
    /// the absorbers and without them; None for linear storeys.
    pub residual_drift_m: Option<f64>,
    /// See [`Sample::residual_drift_m`].
    pub residual_drift_uncontrolled_m: Option<f64>,
    /// Estimated relative step error of J1 and the peaks (None when not estimated).
    pub j1_error_estimate: Option<f64>,
    /// What makes this result doubtful, in words.
    pub warnings: Vec<String>,
}

/// Mean J1 over a scenario's records for candidate absorbers, with the uncontrolled peaks
/// computed once per record and step count.
pub struct J1Evaluator<'a> {
    bare: &'a Structure,
    records: &'a [GroundMotion],
    analysis: &'a AnalysisSettings,
    /// The uncontrolled peaks by (record, step count), each behind its own lock.
    uncontrolled: Mutex<HashMap<(usize, usize), UncontrolledSlot>>,
}

/// The bare building's peaks under one record at one step count, once computed.
type UncontrolledSlot = Arc<Mutex<Option<Arc<Peaks>>>>;

impl<'a> J1Evaluator<'a> {
    /// An evaluator for the bare building `bare` under `records`.
    pub fn new(bare: &'a Structure, records: &'a [GroundMotion], analysis: &'a AnalysisSettings) -> Self {
        Self { bare, records, analysis, uncontrolled: Mutex::new(HashMap::new()) }
    }

    /// Peaks of the bare building under record `i` at `n` steps per interval; an error when
    /// its response-floor peak is zero (J1 would be undefined).
    /// Computed once per (record, step count): a thread that asks while another computes it
    /// waits for that one (an error is not kept: each asker gets its own).
    fn uncontrolled_peaks(&self, i: usize, n: usize) -> Result<Arc<Peaks>> {
        let slot = self.uncontrolled.lock().unwrap_or_else(|e| e.into_inner()).entry((i, n)).or_default().clone();
        let mut peaks = slot.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(p) = &*peaks {
            return Ok(p.clone());
        }
        let a = self.analysis;
        let mut rec = ResponseRecorder::new(Layout::of(self.bare, a.response_floor), self.bare.dof_count(), None);
        simulate(self.bare, &self.records[i], n, a, &mut rec)?;
        let p = Arc::new(rec.finish().0);
        nonzero_response(p.response_m(), self.records[i].name())?;
        *peaks = Some(p.clone());
        Ok(p)
    }

    /// Controlled and uncontrolled peaks under record `i` at `n` steps per interval.
    fn analyse(&self, structure: &Structure, i: usize, n: usize) -> Result<(Peaks, Arc<Peaks>)> {
        let a = self.analysis;
        let mut rec = ResponseRecorder::new(Layout::of(structure, a.response_floor), structure.dof_count(), None);
        simulate(structure, &self.records[i], n, a, &mut rec)?;
        Ok((rec.finish().0, self.uncontrolled_peaks(i, n)?))
    }

    /// J1 and peaks of `absorbers` under record `i`, at the step the scenario's accuracy
    /// control settles on (as a single `seismic run` reports them).
    pub fn evaluate(&self, absorbers: &[Absorber], i: usize) -> Result<Sample> {
        let structure = self.bare.with_absorbers(absorbers.to_vec(), self.analysis.equations)?;
        self.evaluate_structure(&structure, absorbers, i, &HashMap::new())
    }

    /// [`J1Evaluator::evaluate`] of `structure` (the building with `absorbers`), taking the
    /// controlled peaks at a step count from `known` where they are there.
    fn evaluate_structure(
        &self,
        structure: &Structure,
        absorbers: &[Absorber],
        i: usize,
        known: &HashMap<usize, Peaks>,
    ) -> Result<Sample> {
        let a = self.analysis;
        let control = step_control(structure, self.records[i].dt_s(), a);
        let analyse = |n: usize| match known.get(&n) {
            Some(p) => Ok((p.clone(), self.uncontrolled_peaks(i, n)?)),
            None => self.analyse(structure, i, n),
        };
        let c = converge(control, analyse, |(p, u)| [p.response_m() / u.response_m(), p.response_m(), u.response_m()])?;
        let (peaks, uncontrolled) = &c.result;
        let mut warnings = c.warnings.clone();
        warnings.extend(crate::plausibility::response_warnings(
            peaks,
            Some(uncontrolled),
            self.bare.building().storey_heights_m(),
            self.bare.has_history(),
            absorbers,
        ));
        let record = &self.records[i];
        warnings.extend(crate::plausibility::record_warnings(record, a.step_s, record.dt_s() / c.substeps as f64));
        let yielding = YieldMeasures::of(self.bare);
        Ok(Sample {
            peak_ductility: yielding.peak_ductility(peaks),
            peak_ductility_uncontrolled: yielding.peak_ductility(uncontrolled),
            residual_drift_m: yielding.residual_drift_m(peaks),
            residual_drift_uncontrolled_m: yielding.residual_drift_m(uncontrolled),
            j1: peaks.response_m() / uncontrolled.response_m(),
            peak_m: peaks.response_m(),
            peak_uncontrolled_m: uncontrolled.response_m(),
            max_stroke: absorbers.first().and_then(|a| peaks.max_stroke(a.stroke_measure().key)),
            j1_error_estimate: c.error_estimate,
            warnings,
        })
    }

    /// [`J1Evaluator::evaluate`] of every design in `designs` under record `i`, each result the
    /// same as alone: the designs' runs at the steps their step control starts from (h and
    /// h/2) go [`lanes::width`](crate::lanes::width) at a time in lockstep lanes
    /// ([`simulate_lanes`]); a design whose lane stopped, and any further refinement, runs
    /// alone.
    pub fn evaluate_all(&self, designs: &[Vec<Absorber>], i: usize) -> Vec<Result<Sample>> {
        let a = self.analysis;
        let structures: Vec<Result<Structure>> =
            designs.iter().map(|d| self.bare.with_absorbers(d.clone(), a.equations)).collect();
        let mut known: Vec<HashMap<usize, Peaks>> = vec![HashMap::new(); designs.len()];
        // Designs by the step count their control starts with (and its half, when estimated).
        let mut by_steps: std::collections::BTreeMap<usize, Vec<usize>> = Default::default();
        for (k, s) in structures.iter().enumerate() {
            if let Ok(s) = s {
                let c = step_control(s, self.records[i].dt_s(), a);
                let runs = if c.estimate { vec![c.substeps, 2 * c.substeps] } else { vec![c.substeps] };
                for n in runs {
                    by_steps.entry(n).or_default().push(k);
                }
            }
        }
        // The lane groups of every step count, stepped in parallel.
        let groups: Vec<(usize, &[usize])> = by_steps
            .iter()
            .flat_map(|(&n, ks)| ks.chunks(crate::lanes::width()).filter(|g| g.len() > 1).map(move |g| (n, g)))
            .collect();
        let stepped: Vec<Option<Vec<Option<Peaks>>>> = groups
            .par_iter()
            .map(|&(n, group)| {
                let models: Vec<&Structure> = group.iter().filter_map(|&k| structures[k].as_ref().ok()).collect();
                simulate_lanes(&models, &self.records[i], n, a).ok().flatten()
            })
            .collect();
        for (&(n, group), peaks) in groups.iter().zip(stepped) {
            for (&k, p) in group.iter().zip(peaks.into_iter().flatten()) {
                if let Some(p) = p {
                    known[k].insert(n, p);
                }
            }
        }
        structures
            .into_par_iter()
            .zip(designs)
            .zip(&known)
            .map(|((s, d), known)| self.evaluate_structure(&s?, d, i, known))
            .collect()
    }

    /// J1 of `absorbers` under record `i` from one analysis at the starting step (for design
    /// searches, which compare candidates rather than report them).
    pub fn j1(&self, absorbers: &[Absorber], i: usize) -> Result<f64> {
        let a = self.analysis;
        let structure = self.bare.with_absorbers(absorbers.to_vec(), a.equations)?;
        let n = substeps(&structure, self.records[i].dt_s(), a.step_s);
        let (peaks, unc) = self.analyse(&structure, i, n)?;
        Ok(peaks.response_m() / unc.response_m())
    }

    /// Mean J1 over the records; NaN where any run fails. Summed in record order, so the mean
    /// does not depend on the thread count.
    pub fn mean_j1(&self, absorbers: &[Absorber]) -> f64 {
        let each: Result<Vec<f64>> = (0..self.records.len()).into_par_iter().map(|i| self.j1(absorbers, i)).collect();
        each.map_or(f64::NAN, |v| v.iter().sum::<f64>() / self.records.len() as f64)
    }
}

/// What a sweep reports of yielding storeys: each storey's yield drift `f_y / k` (m), ground
/// storey first; empty for linear storeys.
struct YieldMeasures(Vec<f64>);

impl YieldMeasures {
    fn of(bare: &Structure) -> Self {
        Self(bare.storey_laws().iter().map(|l| l.yield_drift_m()).collect())
    }

    /// Largest peak drift over yield drift, -.
    fn peak_ductility(&self, p: &Peaks) -> Option<f64> {
        let ratios = p.drift_m.iter().zip(&self.0).map(|(d, y)| d / y);
        (!self.0.is_empty()).then(|| ratios.fold(0.0, f64::max))
    }

    /// Largest |residual drift| over the storeys, m.
    fn residual_drift_m(&self, p: &Peaks) -> Option<f64> {
        (!self.0.is_empty()).then(|| p.residual_drift_m.iter().fold(0.0, |m: f64, d| m.max(d.abs())))
    }
}
