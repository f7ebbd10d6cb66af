//! `summary.json`: the designed absorbers and the measures of every record.

use serde::Serialize;

use crate::app::{statistics, Ensemble, RecordResult, RunReport, Statistics};
use crate::design::DesignedAbsorber;
use crate::error::{Error, Result};
use crate::model::{AbsorberKind, PendulumModel};
use crate::scenario::IntegratorName;

#[derive(Serialize)]
struct Summary<'a> {
    scenario: &'a str,
    frequencies_hz: &'a [f64],
    equivalent_masses_kg: &'a [f64],
    response_floor: usize,
    integrator: &'static str,
    pendulum: &'static str,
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
    peak_x2_m: Statistics,
    peak_x2_uncontrolled_m: Statistics,
    max_pendulum_angle_deg: Option<Statistics>,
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
    #[serde(skip_serializing_if = "Option::is_none")]
    length_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    damping_nms: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    stiffness_n_per_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    damping_ns_per_m: Option<f64>,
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
    peak_x2_m: f64,
    peak_x2_uncontrolled_m: f64,
    acceleration_ratio: f64,
    rms_displacement_ratio: f64,
    drift_ratio: f64,
    peak_floor_acceleration_m_s2: f64,
    peak_floor_acceleration_uncontrolled_m_s2: f64,
    peak_drift_m: f64,
    peak_drift_uncontrolled_m: f64,
    max_pendulum_angle_deg: Option<f64>,
    max_spring_mass_stroke_m: Option<f64>,
    energy_balance_error: f64,
    j1_error_estimate: Option<f64>,
    warnings: &'a [String],
    steps: usize,
    newton_iterations: usize,
    retried_steps: usize,
    elapsed_s: f64,
}

/// Serialises the run summary (pretty JSON, SI units in every key).
pub fn summary_json(report: &RunReport) -> Result<Vec<u8>> {
    let a = &report.analysis;
    let summary = Summary {
        scenario: &report.scenario,
        frequencies_hz: &report.frequencies_hz,
        equivalent_masses_kg: &report.equivalent_masses_kg,
        response_floor: a.response_floor,
        integrator: match a.integrator {
            IntegratorName::Newmark => "newmark",
            IntegratorName::Dopri => "dopri",
            IntegratorName::Exact => "exact",
        },
        pendulum: match a.pendulum {
            PendulumModel::Nonlinear => "nonlinear",
            PendulumModel::Linear => "linear",
        },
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
    let mut bytes = serde_json::to_vec_pretty(&summary)
        .map_err(|e| Error::Output { path: "summary.json".into(), message: e.to_string() })?;
    bytes.push(b'\n');
    Ok(bytes)
}

fn absorber_out(d: &DesignedAbsorber) -> AbsorberOut {
    let (mut length_m, mut damping_nms, mut stiffness_n_per_m, mut damping_ns_per_m) = (None, None, None, None);
    match d.absorber.kind {
        AbsorberKind::Pendulum { length_m: l, damping_nms: c } => (length_m, damping_nms) = (Some(l), Some(c)),
        AbsorberKind::SpringMass { stiffness_n_per_m: k, damping_ns_per_m: c } => {
            (stiffness_n_per_m, damping_ns_per_m) = (Some(k), Some(c))
        }
    }
    AbsorberOut {
        kind: d.absorber.kind_name(),
        floor: d.absorber.floor,
        mode: d.mode,
        tuning: d.rule.label(),
        mass_kg: d.absorber.mass_kg,
        mass_ratio: d.mass_ratio,
        equivalent_mass_kg: d.equivalent_mass_kg,
        frequency_ratio: d.tuning.frequency_ratio,
        damping_ratio: d.tuning.damping_ratio,
        length_m,
        damping_nms,
        stiffness_n_per_m,
        damping_ns_per_m,
    }
}

fn record_out(r: &RecordResult) -> RecordOut<'_> {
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
        peak_x2_m: r.controlled.response_m(),
        peak_x2_uncontrolled_m: r.uncontrolled.response_m(),
        acceleration_ratio: r.performance.acceleration_ratio,
        rms_displacement_ratio: r.performance.rms_ratio,
        drift_ratio: r.performance.drift_ratio,
        peak_floor_acceleration_m_s2: r.controlled.max_floor_acceleration_m_s2(),
        peak_floor_acceleration_uncontrolled_m_s2: r.uncontrolled.max_floor_acceleration_m_s2(),
        peak_drift_m: r.controlled.max_drift_m(),
        peak_drift_uncontrolled_m: r.uncontrolled.max_drift_m(),
        max_pendulum_angle_deg: r.controlled.max_pendulum_angle_deg(),
        max_spring_mass_stroke_m: r.controlled.max_spring_mass_stroke_m(),
        energy_balance_error: r.energy_balance_error,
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
    let angles: Option<Vec<f64>> =
        e.members.iter().map(|&i| report.records[i].controlled.max_pendulum_angle_deg()).collect();
    EnsembleOut {
        name: &e.name,
        realisations: e.members.len(),
        J1: of(&|r| r.performance.j1),
        peak_x2_m: of(&|r| r.controlled.response_m()),
        peak_x2_uncontrolled_m: of(&|r| r.uncontrolled.response_m()),
        max_pendulum_angle_deg: angles.map(|a| statistics(&a)),
    }
}
