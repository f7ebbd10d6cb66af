//! Outputs of `seismic identify`: the amplitude ratios (measured, coherence, model before and
//! after the fit) as CSV and a plot (paper Fig. 18), the fitted values as JSON, the printed table.

use std::fmt::Write;

use serde_json::json;

use super::figure::{self, Axis, Figure, Line, Mark, Markers, Panel, Plot};
use crate::error::{Error, Result};
use crate::identify::Identification;
use crate::numbers::sci;

/// `amplitude_ratio.csv`: `frequency_hz, measured, coherence, model_initial, model_fitted`.
pub fn amplitude_ratio_csv(id: &Identification) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::output("amplitude_ratio.csv", e);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["frequency_hz", "measured", "coherence", "model_initial", "model_fitted"]).map_err(fail)?;
    for i in 0..id.frequencies_hz.len() {
        let row = [id.frequencies_hz[i], id.measured[i], id.coherence[i], id.model_initial[i], id.model_fitted[i]];
        w.write_record(row.iter().map(|v| sci(*v))).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output("amplitude_ratio.csv", e))
}

/// `identify.json`: the settings, each fitted parameter and the residuals.
pub fn identify_json(id: &Identification) -> Result<Vec<u8>> {
    let s = &id.settings;
    let params: Vec<serde_json::Value> = id
        .parameters
        .iter()
        .map(|p| {
            let mut v = json!({ "parameter": p.parameter.name(), "initial": p.initial, "fitted": p.fitted, "std_error": p.std_error });
            if let Some((key, before, after)) = p.physical {
                v["damping_ratio"] = json!({ "initial": p.initial, "fitted": p.fitted, "std_error": p.std_error });
                v[key] = json!({ "initial": before, "fitted": after, "std_error": after * p.std_error / p.fitted });
            }
            v
        })
        .collect();
    let doc = json!({
        "settings": { "columns": s.columns, "floor": s.floor, "lowpass_hz": s.lowpass_hz, "filter_order": s.filter_order,
            "filter": "Butterworth, zero phase (forwards and backwards)", "segment_s": s.segment_s, "overlap": s.overlap,
            "window": "Hann", "estimator": "H1 (Welch)", "band_hz": [s.band_hz.0, s.band_hz.1], "segments": id.segments,
            "fit": "least squares on the log amplitude, weighted by coherence (Levenberg-Marquardt)" },
        "parameters": params,
        "residual_rms_initial": id.residual_initial,
        "residual_rms_fitted": id.residual_fitted,
        "warnings": id.warnings,
    });
    let mut bytes = serde_json::to_vec_pretty(&doc).map_err(|e| Error::output("identify.json", e))?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// Every file of `seismic identify`.
pub fn identify_files(id: &Identification) -> Result<Vec<(String, Vec<u8>)>> {
    let keep: Vec<usize> =
        (0..id.frequencies_hz.len()).filter(|&i| id.frequencies_hz[i] <= 1.5 * id.settings.band_hz.1).collect();
    let pick = |v: &[f64]| keep.iter().map(|&i| v[i]).collect::<Vec<f64>>();
    let (f, meas, init, fitted) =
        (pick(&id.frequencies_hz), pick(&id.measured), pick(&id.model_initial), pick(&id.model_fitted));
    let line = |name: &str, y: Vec<f64>, markers| Line { name: name.into(), x: f.clone(), y, markers };
    let panel = Panel {
        x_label: "frequency f (Hz)".into(),
        y_label: format!("amplitude ratio: floor {} / base acceleration (-)", id.settings.floor),
        y_log: true,
        lines: vec![
            line("measured (H1 estimate)", meas, Markers::Spread(30)),
            line("model, initial", init, Markers::None),
            line("model, fitted", fitted, Markers::None),
        ],
        marks: vec![
            Mark { axis: Axis::X, at: id.settings.band_hz.0, label: "fit band".into() },
            Mark { axis: Axis::X, at: id.settings.band_hz.1, label: "fit band".into() },
        ],
        ..Panel::default()
    };
    let title = format!("Measured and model amplitude ratios at floor {}, before and after the fit", id.settings.floor);
    let mut files =
        vec![("amplitude_ratio.csv".into(), amplitude_ratio_csv(id)?), ("identify.json".into(), identify_json(id)?)];
    files.extend(figure::files("amplitude_ratio", &Plot::Lines(Figure { title, panels: vec![panel] }))?);
    Ok(files)
}

/// The printed summary: each parameter before and after, with its standard error.
pub fn identify_table(id: &Identification) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "identified from {} Welch segments over {}-{} Hz (RMS log residual {:.4} -> {:.4}):",
        id.segments, id.settings.band_hz.0, id.settings.band_hz.1, id.residual_initial, id.residual_fitted
    );
    let _ = writeln!(s, "  {:<24} {:>10} {:>10} {:>10}  physical", "parameter", "initial", "fitted", "std_error");
    for p in &id.parameters {
        let physical = p.physical.map_or_else(String::new, |(k, b, a)| format!("{k}: {b:.5} -> {a:.5}"));
        let _ = writeln!(
            s,
            "  {:<24} {:>10.4} {:>10.4} {:>10.4}  {physical}",
            p.parameter.name(),
            p.initial,
            p.fitted,
            p.std_error
        );
    }
    s
}
