//! Outputs of `seismic frf`: amplitude-ratio curves as CSV and SVG, the mass-ratio families and
//! their GA histories (paper Figs. 8-13).

use std::fmt::Write;

use super::figure::{self, subscript, Axis, Figure, Line, Mark, Markers, Panel, Plot};
use crate::app::FrfReport;
use crate::error::{Error, Result};

/// A CSV of columns of equal length, `header` naming them (units in the names).
fn columns_csv(name: &str, header: &[String], columns: &[&[f64]]) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::output(name, e);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(header).map_err(fail)?;
    let rows = columns.iter().map(|c| c.len()).max().unwrap_or(0);
    for i in 0..rows {
        let row: Vec<String> = columns
            .iter()
            .map(|c| c.get(i).filter(|v| v.is_finite()).map_or_else(String::new, |v| format!("{v:.8e}")))
            .collect();
        w.write_record(&row).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output(name, e))
}

/// The FRF panel of `curves` (bare building first), with the bare building's natural
/// frequencies marked.
fn frf_panel(r: &FrfReport, curves: Vec<(String, &[f64])>) -> Panel {
    let f = &r.frequencies_hz;
    let lines = curves
        .into_iter()
        .map(|(name, y)| Line { name, x: f.clone(), y: y.to_vec(), markers: Markers::Spread(16) })
        .collect();
    let marks = r
        .natural_frequencies_hz
        .iter()
        .enumerate()
        .map(|(k, &fk)| Mark { axis: Axis::X, at: fk, label: format!("f{} = {fk:.3} Hz", subscript(k + 1)) })
        .collect();
    Panel {
        x_label: "frequency f (Hz)".into(),
        y_label: format!("amplitude ratio: absolute floor {} / ground displacement (-)", r.response_floor),
        y_log: r.log_amplitude,
        lines,
        marks,
        ..Panel::default()
    }
}

/// "μ₂ = 0.052 held" for the absorbers other than `varied` (1-based) given by mass ratio.
fn held(r: &FrfReport, varied: usize) -> String {
    let others: Vec<String> = r
        .mass_ratios
        .iter()
        .filter(|(a, _)| *a != varied)
        .map(|(a, mu)| format!("μ{} = {mu}", subscript(*a)))
        .collect();
    if others.is_empty() {
        String::new()
    } else {
        format!(", {} held", others.join(", "))
    }
}

/// Every file of an FRF report: (path, bytes).
pub fn frf_files(r: &FrfReport) -> Result<Vec<(String, Vec<u8>)>> {
    frf_outputs(r, true)
}

/// The CSV files of an FRF report alone (no figures drawn): (path, bytes).
pub fn frf_tables(r: &FrfReport) -> Result<Vec<(String, Vec<u8>)>> {
    frf_outputs(r, false)
}

/// The CSVs of an FRF report and, with `figures`, its figures.
fn frf_outputs(r: &FrfReport, figures: bool) -> Result<Vec<(String, Vec<u8>)>> {
    let f = &r.frequencies_hz;
    let draw = |stem: &str, title: String, panels: Vec<Panel>| -> Result<Vec<(String, Vec<u8>)>> {
        if figures {
            figure::files(stem, &Plot::Lines(Figure { title, panels }))
        } else {
            Ok(Vec::new())
        }
    };
    let mut files = Vec::new();
    let mut header = vec!["frequency_hz".to_string(), "bare_building".to_string()];
    header.extend(r.designs.iter().map(|(l, _)| l.clone()));
    let mut cols: Vec<&[f64]> = vec![f, &r.bare];
    cols.extend(r.designs.iter().map(|(_, c)| c.as_slice()));
    files.push(("frf.csv".to_string(), columns_csv("frf.csv", &header, &cols)?));
    let mut curves = vec![("bare building".to_string(), r.bare.as_slice())];
    curves.extend(r.designs.iter().map(|(l, c)| (l.clone(), c.as_slice())));
    let title = format!(
        "Floor {} amplitude ratio of the small-angle model\nthe bare building and each design",
        r.response_floor
    );
    files.extend(draw("frf", title, vec![frf_panel(r, curves)])?);
    for fam in &r.families {
        let stem = format!("frf_mu{}_{}", fam.absorber, fam.method.label());
        let labels: Vec<String> = fam.mass_ratios.iter().map(|m| format!("mu{}={m:.4}", fam.absorber)).collect();
        let names: Vec<String> =
            fam.mass_ratios.iter().map(|m| format!("μ{} = {m:.4}", subscript(fam.absorber))).collect();
        let mut header = vec!["frequency_hz".to_string(), "bare_building".to_string()];
        header.extend(labels.iter().cloned());
        let mut cols: Vec<&[f64]> = vec![f, &r.bare];
        cols.extend(fam.curves.iter().map(|c| c.as_slice()));
        files.push((format!("{stem}.csv"), columns_csv(&stem, &header, &cols)?));
        let mut curves = vec![("bare building".to_string(), r.bare.as_slice())];
        curves.extend(names.iter().cloned().zip(fam.curves.iter().map(|c| c.as_slice())));
        let title = format!(
            "Floor {} amplitude ratio as μ{} varies, {} design{}",
            r.response_floor,
            subscript(fam.absorber),
            fam.method.label(),
            held(r, fam.absorber)
        );
        files.extend(draw(&stem, title, vec![frf_panel(r, curves)])?);
        if fam.histories.iter().any(|h| !h.is_empty()) {
            let stem = format!("ga_history_mu{}", fam.absorber);
            let gens: Vec<Vec<f64>> =
                fam.histories.iter().map(|h| h.iter().map(|g| g.index as f64).collect()).collect();
            let best: Vec<Vec<f64>> = fam.histories.iter().map(|h| h.iter().map(|g| g.best_cost).collect()).collect();
            let mean: Vec<Vec<f64>> = fam.histories.iter().map(|h| h.iter().map(|g| g.mean_cost).collect()).collect();
            let longest = gens.iter().max_by_key(|g| g.len()).cloned().unwrap_or_default();
            let mut header = vec!["generation".to_string()];
            header.extend(labels.iter().map(|l| format!("best_cost_{l}")));
            header.extend(labels.iter().map(|l| format!("mean_cost_{l}")));
            let mut cols: Vec<&[f64]> = vec![&longest];
            cols.extend(best.iter().map(|b| b.as_slice()));
            cols.extend(mean.iter().map(|b| b.as_slice()));
            files.push((format!("{stem}.csv"), columns_csv(&stem, &header, &cols)?));
            // Best above, mean below, in the same colour per μ.
            let panel = |what: &str, costs: &[Vec<f64>], markers| Panel {
                x_label: "generation (-)".into(),
                y_label: format!("{what} cost: weighted peak amplitude ratio (-)"),
                lines: names
                    .iter()
                    .zip(gens.iter().zip(costs))
                    .map(|(name, (g, c))| Line { name: name.clone(), x: g.clone(), y: c.clone(), markers })
                    .collect(),
                ..Panel::default()
            };
            let panels =
                vec![panel("best", &best, Markers::Spread(12)), panel("population mean", &mean, Markers::None)];
            let title = format!(
                "Genetic-algorithm cost per generation as μ{} varies{}",
                subscript(fam.absorber),
                held(r, fam.absorber)
            );
            files.extend(draw(&stem, title, panels)?);
        }
    }
    Ok(files)
}

/// The printed summary: the largest amplitude ratio of every curve.
pub fn frf_summary(r: &FrfReport) -> String {
    let mut s = String::new();
    let peak = |c: &[f64]| {
        let (i, v) =
            c.iter()
                .enumerate()
                .filter(|(_, v)| v.is_finite())
                .fold((0, 0.0), |m, (i, &v)| if v > m.1 { (i, v) } else { m });
        (r.frequencies_hz[i], v)
    };
    let _ = writeln!(
        s,
        "scenario {}: largest amplitude ratio on the plotted grid (0 to {} Hz)",
        r.scenario,
        r.frequencies_hz.last().unwrap_or(&0.0)
    );
    let (f, v) = peak(&r.bare);
    let _ = writeln!(s, "  {:<24} {v:>9.4} at {f:.3} Hz", "bare building");
    for (label, c) in &r.designs {
        let (f, v) = peak(c);
        let _ = writeln!(s, "  {label:<24} {v:>9.4} at {f:.3} Hz");
    }
    for fam in &r.families {
        let peaks: Vec<String> = fam.curves.iter().map(|c| format!("{:.3}", peak(c).1)).collect();
        let _ = writeln!(
            s,
            "  family mu{} by {}: peaks [{}] for mu = [{}]",
            fam.absorber,
            fam.method.label(),
            peaks.join(", "),
            fam.mass_ratios
                .iter()
                .map(|m| crate::numbers::show(crate::numbers::tidy(*m)))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    s
}
