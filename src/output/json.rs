//! `summary.json`: the designed absorbers and the measures of every record.

use serde::Serialize;

use crate::app::{statistics, Ensemble, RecordResult, RunReport, Statistics};
use crate::design::DesignedAbsorber;
use crate::error::{Error, Result};
use crate::metrics::StoreyResponse;
use crate::model::Equations;
use crate::scenario::IntegratorName;

#[derive(Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    frequencies_hz: &'a [f64],
    equivalent_masses_kg: &'a [f64],
    response_floor: usize,
    integrator: &'static str,
    /// Device equations: `nonlinear` or `linear`.
    equations: &'static str,
    /// HHT-α's α (-), with `integrator = "hht"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    alpha: Option<f64>,
    /// Generalised-α's ρ∞ (-), with `integrator = "generalized-alpha"`.
    #[serde(skip_serializing_if = "Option::is_none")]
    rho_inf: Option<f64>,
    gravity_m_s2: f64,
    absorbers: Vec<AbsorberOut>,
    records: Vec<RecordOut<'a>>,
    recordings: Vec<RecordingOut<'a>>,
    ensembles: Vec<EnsembleOut<'a>>,
}

#[derive(Serialize)]
#[allow(non_snake_case)]
struct EnsembleOut<'a> {
    name: &'a str,
    realisations: usize,
    J1: Statistics,
    /// Statistics of `peak_x<r>_m`, `peak_x<r>_uncontrolled_m` and each device kind's largest stroke.
    #[serde(flatten)]
    measures: serde_json::Map<String, serde_json::Value>,
}

#[derive(Serialize)]
#[allow(non_snake_case)]
struct RecordingOut<'a> {
    name: &'a str,
    components: Vec<&'a str>,
    worse_component: &'a str,
    J1: f64,
}

#[derive(Serialize)]
struct AbsorberOut {
    kind: &'static str,
    floor: usize,
    mode: usize,
    tuning: &'static str,
    mass_kg: f64,
    mass_ratio: f64,
    equivalent_mass_kg: f64,
    frequency_ratio: f64,
    damping_ratio: f64,
    /// The device's physical parameters, each under its own key (units in the names).
    #[serde(flatten)]
    physical: serde_json::Map<String, serde_json::Value>,
}

#[derive(Serialize)]
#[allow(non_snake_case)]
struct RecordOut<'a> {
    name: &'a str,
    source: &'a str,
    format: &'a str,
    station: Option<&'a str>,
    component: Option<&'a str>,
    file_units: &'a str,
    stated_peak: Option<&'a str>,
    samples: usize,
    scale: f64,
    pga_m_s2: f64,
    dt_s: f64,
    step_s: f64,
    J1: f64,
    /// `peak_x<r>_m`, `peak_x<r>_uncontrolled_m` for response floor r.
    #[serde(flatten)]
    response: serde_json::Map<String, serde_json::Value>,
    acceleration_ratio: f64,
    rms_displacement_ratio: f64,
    drift_ratio: f64,
    peak_floor_acceleration_m_s2: f64,
    peak_floor_acceleration_uncontrolled_m_s2: f64,
    peak_drift_m: f64,
    peak_drift_uncontrolled_m: f64,
    /// Each device kind's largest stroke, under the kind's key (`max_pendulum_angle_deg`).
    #[serde(flatten)]
    strokes: serde_json::Map<String, serde_json::Value>,
    energy_balance_error: f64,
    /// The controlled run's energy balance at its end, J.
    energy: EnergyOut,
    /// Every storey with the absorbers, ground storey first.
    storeys: Vec<StoreyOut>,
    /// Every storey of the bare building.
    storeys_uncontrolled: Vec<StoreyOut>,
    j1_error_estimate: Option<f64>,
    warnings: &'a [String],
    steps: usize,
    newton_iterations: usize,
    retried_steps: usize,
    elapsed_s: f64,
}

/// One storey's response (`null` where a measure does not apply: a drift ratio without
/// heights, a ductility of a linear storey).
#[derive(Serialize)]
struct StoreyOut {
    storey: usize,
    peak_drift_m: f64,
    peak_drift_ratio: Option<f64>,
    ductility: Option<f64>,
    residual_drift_m: f64,
    peak_shear_n: f64,
    hysteretic_energy_j: f64,
}

fn storeys_out(storeys: &[StoreyResponse]) -> Vec<StoreyOut> {
    storeys
        .iter()
        .map(|s| StoreyOut {
            storey: s.storey,
            peak_drift_m: s.peak_drift_m,
            peak_drift_ratio: s.peak_drift_ratio,
            ductility: s.ductility,
            residual_drift_m: s.residual_drift_m,
            peak_shear_n: s.peak_shear_n,
            hysteretic_energy_j: s.hysteretic_energy_j,
        })
        .collect()
}

/// The energy balance: input = kinetic + potential + damped + hysteretic (J), and the
/// largest closing error over the run as a fraction of the largest energy.
#[derive(Serialize)]
struct EnergyOut {
    input_j: f64,
    kinetic_j: f64,
    potential_j: f64,
    damped_j: f64,
    hysteretic_j: f64,
    closing_error: f64,
}

/// Serialises the run summary (pretty JSON, SI units in every key).
pub fn summary_json(report: &RunReport) -> Result<Vec<u8>> {
    let a = &report.analysis;
    let summary = Summary {
        scenario: &report.scenario,
        frequencies_hz: &report.frequencies_hz,
        equivalent_masses_kg: &report.equivalent_masses_kg,
        response_floor: a.response_floor,
        integrator: a.integrator.label(),
        equations: match a.equations {
            Equations::Nonlinear => "nonlinear",
            Equations::Linear => "linear",
        },
        alpha: (a.integrator == IntegratorName::Hht).then_some(a.alpha),
        rho_inf: (a.integrator == IntegratorName::GeneralizedAlpha).then_some(a.rho_inf),
        gravity_m_s2: a.gravity_m_s2,
        absorbers: report.absorbers.iter().map(absorber_out).collect(),
        records: report.records.iter().map(record_out).collect(),
        recordings: report
            .recordings
            .iter()
            .map(|r| RecordingOut {
                name: &r.name,
                components: r.components.iter().map(|c| c.0.as_str()).collect(),
                worse_component: r.components.iter().find(|c| c.1 == r.worse).map_or("", |c| c.0.as_str()),
                J1: report.records[r.worse].performance.j1,
            })
            .collect(),
        ensembles: report.ensembles.iter().map(|e| ensemble_out(report, e)).collect(),
    };
    let mut bytes = serde_json::to_vec_pretty(&summary).map_err(|e| Error::output("summary.json", e))?;
    bytes.push(b'\n');
    Ok(bytes)
}

fn absorber_out(d: &DesignedAbsorber) -> AbsorberOut {
    AbsorberOut {
        kind: d.absorber.kind(),
        floor: d.absorber.floor(),
        mode: d.mode,
        tuning: d.rule.label(),
        mass_kg: d.absorber.mass_kg(),
        mass_ratio: d.mass_ratio,
        equivalent_mass_kg: d.equivalent_mass_kg,
        frequency_ratio: d.tuning.frequency_ratio,
        damping_ratio: d.tuning.damping_ratio,
        physical: d.absorber.parameters().iter().map(|p| (p.name.to_string(), serde_json::json!(p.value))).collect(),
    }
}

fn record_out(r: &RecordResult) -> RecordOut<'_> {
    let x = r.controlled.response_floor;
    let response = [
        (format!("peak_x{x}_m"), r.controlled.response_m()),
        (format!("peak_x{x}_uncontrolled_m"), r.uncontrolled.response_m()),
    ];
    RecordOut {
        name: &r.name,
        source: &r.source,
        format: &r.meta.format,
        station: r.meta.station.as_deref(),
        component: r.meta.component.as_deref(),
        file_units: &r.meta.units,
        stated_peak: r.meta.stated_peak.as_deref(),
        samples: r.samples,
        scale: r.scale,
        pga_m_s2: r.pga_m_s2,
        dt_s: r.dt_s,
        step_s: r.step_s,
        J1: r.performance.j1,
        response: response.into_iter().map(|(k, v)| (k, serde_json::json!(v))).collect(),
        acceleration_ratio: r.performance.acceleration_ratio,
        rms_displacement_ratio: r.performance.rms_ratio,
        drift_ratio: r.performance.drift_ratio,
        peak_floor_acceleration_m_s2: r.controlled.max_floor_acceleration_m_s2(),
        peak_floor_acceleration_uncontrolled_m_s2: r.uncontrolled.max_floor_acceleration_m_s2(),
        peak_drift_m: r.controlled.max_drift_m(),
        peak_drift_uncontrolled_m: r.uncontrolled.max_drift_m(),
        strokes: r.controlled.stroke_maxima().into_iter().map(|(k, v)| (k.to_string(), serde_json::json!(v))).collect(),
        energy_balance_error: r.energy_balance_error,
        energy: EnergyOut {
            input_j: r.energy.input_j,
            kinetic_j: r.energy.kinetic_j,
            potential_j: r.energy.potential_j,
            damped_j: r.energy.damped_j,
            hysteretic_j: r.energy.hysteretic_j,
            closing_error: r.energy.error,
        },
        storeys: storeys_out(&r.storeys),
        storeys_uncontrolled: storeys_out(&r.storeys_uncontrolled),
        j1_error_estimate: r.j1_error_estimate,
        warnings: &r.warnings,
        steps: r.stats.steps,
        newton_iterations: r.stats.newton_iterations,
        retried_steps: r.stats.retried_steps,
        elapsed_s: r.elapsed_s,
    }
}

fn ensemble_out<'a>(report: &'a RunReport, e: &'a Ensemble) -> EnsembleOut<'a> {
    let of = |f: &dyn Fn(&RecordResult) -> f64| {
        statistics(&e.members.iter().map(|&i| f(&report.records[i])).collect::<Vec<_>>())
    };
    let stats = |v: Statistics| serde_json::to_value(v).unwrap_or_default();
    let x = report.analysis.response_floor;
    let mut measures = serde_json::Map::new();
    measures.insert(format!("peak_x{x}_m"), stats(of(&|r| r.controlled.response_m())));
    measures.insert(format!("peak_x{x}_uncontrolled_m"), stats(of(&|r| r.uncontrolled.response_m())));
    if let Some(&first) = e.members.first() {
        for (key, _) in report.records[first].controlled.stroke_maxima() {
            measures.insert(key.to_string(), stats(of(&|r| r.controlled.max_stroke(key).unwrap_or(f64::NAN))));
        }
    }
    EnsembleOut { name: &e.name, realisations: e.members.len(), J1: of(&|r| r.performance.j1), measures }
}
