//! `seismic design` and `seismic frf`: every design method side by side, with the paper's own
//! GA point where the scenario is the paper's case, and the frequency responses.

use super::budget::{check_work, runs_of_design};
use super::imports::*;
use super::j1::J1Evaluator;
use super::records::{check_records, load_records};
use crate::scenario::in_scenario;

/// The paper's GA design (Table 3): (f1, ζ1) of the pendulum and (f2, ζ2) of the spring-mass.
pub const PAPER_GA_TUNINGS: [Tuning; 2] =
    [Tuning { frequency_ratio: 0.854, damping_ratio: 0.2 }, Tuning { frequency_ratio: 0.899, damping_ratio: 0.2 }];

/// Label of the paper's own GA point in design comparisons.
pub const PAPER_GA: &str = "paper-ga";

/// Every design method of a scenario side by side.
#[derive(Debug, Clone)]
pub struct DesignComparison {
    /// Scenario name.
    pub scenario: String,
    /// One design per method, in the scenario's order, then the paper's GA point (labelled
    /// [`PAPER_GA`]) where the scenario has the paper's two absorbers.
    pub designs: Vec<(String, Design)>,
    /// Wall time of each design, s (None for the paper's point).
    pub elapsed_s: Vec<Option<f64>>,
}

/// Designs the scenario's absorbers by every method of `[design] methods` (absorbers with
/// `tuning = "manual"` stay as given).
pub fn design(scenario: &Scenario) -> Result<DesignComparison> {
    design_records(scenario, &load_records(scenario)?)
}

/// [`design`] on records already read by [`load_records`].
pub fn design_records(scenario: &Scenario, records: &[GroundMotion]) -> Result<DesignComparison> {
    design_inner(scenario, records).map_err(|e| in_scenario(scenario, e))
}

pub(crate) fn design_inner(scenario: &Scenario, records: &[GroundMotion]) -> Result<DesignComparison> {
    let a = &scenario.analysis;
    check_records(scenario, records)?;
    let rules: Vec<Vec<TuningName>> = scenario.report.methods.iter().map(|m| vec![*m]).collect();
    check_work(scenario, records, runs_of_design(scenario, &rules))?;
    let designer =
        Designer::new(&scenario.building, &scenario.absorbers, a.gravity_m_s2, a.response_floor, &scenario.design)?;
    let bare = Structure::bare(&scenario.building, a.gravity_m_s2)?;
    let evaluator = J1Evaluator::new(&bare, records, a);
    let j1 = |abs: &[Absorber]| evaluator.mean_j1(abs);
    let mut designs = Vec::new();
    let mut elapsed_s = Vec::new();
    for &method in &scenario.report.methods {
        let start = Instant::now();
        let rule =
            |i: usize| if scenario.absorbers[i].tuning == TuningName::Manual { TuningName::Manual } else { method };
        designs.push((method.label().to_string(), designer.design(&rule, Some(&j1))?));
        elapsed_s.push(Some(start.elapsed().as_secs_f64()));
    }
    if is_paper_case(scenario) {
        designs.push((PAPER_GA.to_string(), designer.fixed_design(&PAPER_GA_TUNINGS, TuningName::Ga)?));
        elapsed_s.push(None);
    }
    Ok(DesignComparison { scenario: scenario.name.clone(), designs, elapsed_s })
}

/// True when the scenario is the paper's case: its building (Table 1 and §4's damping) with a
/// pendulum on floor 2 tuned to mode 1 (μ1 = 0.12) and a spring-mass on floor 2 tuned to mode 2
/// (μ2 = 0.052) — where the paper's own results (Table 3) apply.
pub fn is_paper_case(scenario: &Scenario) -> bool {
    let paper = crate::scenario::paper_building();
    let close =
        |a: &[f64], b: &[f64]| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-9 * y.abs());
    let b = &scenario.building;
    let shape = |i: usize, kind: &str, mode: usize, mu: f64| {
        scenario.absorbers.get(i).is_some_and(|a| {
            a.device.kind() == kind && a.floor == 2 && a.mode == Some(mode) && a.mass == MassSpec::Ratio(mu)
        })
    };
    b.mass().lumped().zip(paper.mass().lumped()).is_some_and(|(m, p)| close(m, p))
        && close(b.storey_stiffness_n_per_m(), paper.storey_stiffness_n_per_m())
        && close(&b.damping_ratios(), &paper.damping_ratios())
        && scenario.absorbers.len() == 2
        && shape(0, "pendulum", 1, crate::scenario::PAPER_MASS_RATIOS[0])
        && shape(1, "spring-mass", 2, crate::scenario::PAPER_MASS_RATIOS[1])
}

/// Frequency-response curves of one absorber's mass-ratio family (paper Figs. 9-12).
#[derive(Debug, Clone)]
pub struct FrfFamily {
    /// Absorber whose mass ratio varies, 1-based.
    pub absorber: usize,
    /// Design method applied at every mass ratio.
    pub method: TuningName,
    /// The mass ratios (-).
    pub mass_ratios: Vec<f64>,
    /// One amplitude-ratio curve per mass ratio.
    pub curves: Vec<Vec<f64>>,
    /// GA cost history per mass ratio (paper Fig. 13; empty for other methods).
    pub histories: Vec<Vec<crate::design::optim::Generation>>,
}

/// Everything `seismic frf` computed.
#[derive(Debug, Clone)]
pub struct FrfReport {
    /// Scenario name.
    pub scenario: String,
    /// Response floor, 1-based.
    pub response_floor: usize,
    /// Frequencies of every curve, Hz.
    pub frequencies_hz: Vec<f64>,
    /// The bare building's amplitude ratio.
    pub bare: Vec<f64>,
    /// Every design's amplitude ratio, labelled by method.
    pub designs: Vec<(String, Vec<f64>)>,
    /// The mass-ratio families.
    pub families: Vec<FrfFamily>,
    /// The bare building's natural frequencies, Hz.
    pub natural_frequencies_hz: Vec<f64>,
    /// The scenario's mass ratio of each absorber given by one: (absorber, 1-based; μ).
    pub mass_ratios: Vec<(usize, f64)>,
    /// Whether the figures' amplitude axis is logarithmic.
    pub log_amplitude: bool,
}

/// The small-angle frequency response of the building with `absorbers` at the response floor.
pub fn frequency_response(scenario: &Scenario, absorbers: Vec<Absorber>) -> Result<FrequencyResponse> {
    let a = &scenario.analysis;
    let s = Structure::new(&scenario.building, absorbers, Equations::Linear, a.gravity_m_s2)?;
    Ok(FrequencyResponse::new(LinearSystem::at_rest(&s), a.response_floor - 1))
}

/// FRFs of the bare building and of every design method, and the families over each absorber's
/// mass ratio (multipliers of `[design] family_multipliers`) by fixed points and by the GA.
pub fn frf(scenario: &Scenario) -> Result<FrfReport> {
    frf_records(scenario, &load_records(scenario)?)
}

/// [`frf`] on records already read by [`load_records`].
pub fn frf_records(scenario: &Scenario, records: &[GroundMotion]) -> Result<FrfReport> {
    frf_inner(scenario, records).map_err(|e| in_scenario(scenario, e))
}

pub(crate) fn frf_inner(scenario: &Scenario, records: &[GroundMotion]) -> Result<FrfReport> {
    let r = &scenario.report;
    let freqs: Vec<f64> = (0..r.frf_points).map(|i| r.frf_max_hz * i as f64 / (r.frf_points - 1) as f64).collect();
    let comparison = design_inner(scenario, records)?;
    let curve =
        |absorbers: Vec<Absorber>| -> Result<Vec<f64>> { Ok(frequency_response(scenario, absorbers)?.curve(&freqs)) };
    let bare = curve(Vec::new())?;
    let designs = comparison
        .designs
        .iter()
        .map(|(label, d)| Ok((label.clone(), curve(d.absorbers.iter().map(|x| x.absorber).collect())?)))
        .collect::<Result<Vec<_>>>()?;
    let mut families = Vec::new();
    for (k, spec) in scenario.absorbers.iter().enumerate() {
        let MassSpec::Ratio(mu) = spec.mass else { continue };
        for method in [TuningName::FixedPoints, TuningName::Ga] {
            let mass_ratios: Vec<f64> = r.family_multipliers.iter().map(|m| m * mu).collect();
            let members = mass_ratios
                .par_iter()
                .map(|&m| {
                    let mut specs = scenario.absorbers.clone();
                    specs[k].mass = MassSpec::Ratio(m);
                    let a = &scenario.analysis;
                    let designer =
                        Designer::new(&scenario.building, &specs, a.gravity_m_s2, a.response_floor, &scenario.design)?;
                    let rule =
                        |i: usize| if specs[i].tuning == TuningName::Manual { TuningName::Manual } else { method };
                    let d = designer.design(&rule, None)?;
                    Ok((curve(d.absorbers.iter().map(|x| x.absorber).collect())?, d.ga_history))
                })
                .collect::<Result<Vec<_>>>()?;
            let (curves, histories) = members.into_iter().unzip();
            families.push(FrfFamily { absorber: k + 1, method, mass_ratios, curves, histories });
        }
    }
    Ok(FrfReport {
        scenario: scenario.name.clone(),
        response_floor: scenario.analysis.response_floor,
        frequencies_hz: freqs,
        bare,
        designs,
        families,
        natural_frequencies_hz: scenario.building.modes().frequencies_hz(),
        mass_ratios: scenario
            .absorbers
            .iter()
            .enumerate()
            .filter_map(|(i, a)| match a.mass {
                MassSpec::Ratio(mu) => Some((i + 1, mu)),
                _ => None,
            })
            .collect(),
        log_amplitude: r.frf_log_amplitude,
    })
}

/// `seismic identify`: the parameters of `[identify] fit` fitted to measurement `m` (read by
/// [`crate::identify::read_measurement`]), starting from the scenario's building and absorbers.
pub fn identify(scenario: &Scenario, m: &crate::identify::Measurement) -> Result<crate::identify::Identification> {
    crate::identify::identify(&scenario.identify_subject(), &scenario.identify, m)
}
