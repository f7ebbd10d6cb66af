//! Outputs of `seismic pushover`: the capacity curve as CSV and figure, its peak as JSON, and
//! the printed summary.

use serde::Serialize;

use super::figure::{self, Axis, Figure, Line, Mark, Markers, Panel, Plot};
use crate::app::PushoverReport;
use crate::error::{Error, Result};

/// `pushover.csv`: roof displacement, base shear and every storey's drift per increment.
pub fn pushover_csv(r: &PushoverReport) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::output("pushover.csv", e);
    let mut w = csv::Writer::from_writer(Vec::new());
    let storeys = r.capacity.pattern.len();
    let mut header = vec!["roof_displacement_m".to_string(), "base_shear_n".to_string()];
    header.extend((1..=storeys).map(|i| format!("drift{i}_m")));
    w.write_record(&header).map_err(fail)?;
    for p in &r.capacity.points {
        let mut row = vec![format!("{:e}", p.roof_displacement_m), format!("{:e}", p.base_shear_n)];
        row.extend(p.drift_m.iter().map(|d| format!("{d:e}")));
        w.write_record(&row).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output("pushover.csv", e))
}

#[derive(Serialize)]
struct PushoverOut<'a> {
    scenario: &'a str,
    pattern: &'a str,
    load_pattern: &'a [f64],
    p_delta: bool,
    height_m: f64,
    target_roof_drift_ratio: f64,
    steps: usize,
    peak_base_shear_n: f64,
    roof_displacement_at_peak_m: f64,
    roof_drift_ratio_at_peak: f64,
    final_base_shear_n: f64,
}

/// `pushover.json`: the settings and the curve's peak.
pub fn pushover_json(r: &PushoverReport) -> Result<Vec<u8>> {
    let c = &r.capacity;
    let out = PushoverOut {
        scenario: &r.scenario,
        pattern: r.pattern,
        load_pattern: &c.pattern,
        p_delta: r.p_delta,
        height_m: r.height_m,
        target_roof_drift_ratio: r.target_roof_drift_ratio,
        steps: c.points.len() - 1,
        peak_base_shear_n: c.peak_base_shear_n,
        roof_displacement_at_peak_m: c.roof_displacement_at_peak_m,
        roof_drift_ratio_at_peak: c.roof_displacement_at_peak_m / r.height_m,
        final_base_shear_n: c.points.last().map_or(0.0, |p| p.base_shear_n),
    };
    let mut bytes = serde_json::to_vec_pretty(&out).map_err(|e| Error::output("pushover.json", e))?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// The printed summary.
pub fn pushover_table(r: &PushoverReport) -> String {
    let c = &r.capacity;
    format!(
        "scenario {}: pushover ({} pattern, P-Delta {}) to a roof drift ratio of {} ({} m of {} m) in {} increments\n  peak base shear {:.1} kN at a roof displacement of {:.4} m (roof drift ratio {:.4})\n",
        r.scenario,
        r.pattern,
        if r.p_delta { "on" } else { "off" },
        crate::numbers::show(r.target_roof_drift_ratio),
        crate::numbers::show(r.target_roof_drift_ratio * r.height_m),
        crate::numbers::show(r.height_m),
        c.points.len() - 1,
        c.peak_base_shear_n / 1e3,
        c.roof_displacement_at_peak_m,
        c.roof_displacement_at_peak_m / r.height_m
    )
}

/// The files of `seismic pushover`: CSV, JSON and the capacity curve's figure.
pub fn pushover_files(r: &PushoverReport) -> Result<Vec<(String, Vec<u8>)>> {
    let c = &r.capacity;
    let curve = Line {
        name: "capacity curve".into(),
        x: c.points.iter().map(|p| p.roof_displacement_m).collect(),
        y: c.points.iter().map(|p| p.base_shear_n / 1e3).collect(),
        markers: Markers::None,
    };
    let panel = Panel {
        x_label: "roof displacement (m)".into(),
        y_label: "base shear V (kN)".into(),
        lines: vec![curve],
        marks: vec![Mark {
            axis: Axis::Y,
            at: c.peak_base_shear_n / 1e3,
            label: format!("peak {:.0} kN", c.peak_base_shear_n / 1e3),
        }],
        ..Panel::default()
    };
    let title =
        format!("Pushover of {} ({} pattern, P-Delta {})", r.scenario, r.pattern, if r.p_delta { "on" } else { "off" });
    let mut files =
        vec![("pushover.csv".to_string(), pushover_csv(r)?), ("pushover.json".to_string(), pushover_json(r)?)];
    files.extend(figure::files("pushover", &Plot::Lines(Figure { title, panels: vec![panel] }))?);
    Ok(files)
}
