//! Figures of `seismic run`, one set per record: the response floor's displacement normalised
//! by its peak without absorbers, with and without them (the paper's regression quantity); each
//! absorber's own coordinate (pendulum angle, stroke); and the absolute floor accelerations.

use super::csv_out::{history_columns, history_values};
use super::figure::{self, subscript, Axis, Figure, Line, Mark, Markers, Panel, Plot};
use crate::app::RunReport;
use crate::error::Result;

/// The figure files of record `index` of `report` (`<record>_x<r>_normalised`,
/// `<record>_absorbers` (each absorber's stroke), `<record>_floor_accelerations`, each .svg and .png).
pub fn history_figures(report: &RunReport, index: usize) -> Result<Vec<(String, Vec<u8>)>> {
    let rec = &report.records[index];
    let columns = history_columns(report);
    let values = history_values(report, index);
    let column = |name: &str| columns.iter().position(|c| c == name).map(|i| values[i].clone()).unwrap_or_default();
    let t = column("time_s");
    let r = report.analysis.response_floor;
    let sub = subscript(r);
    let line = |name: &str, y: Vec<f64>| Line { name: name.into(), x: t.clone(), y, markers: Markers::None };
    let under = format!("{}, scale {}", rec.title, crate::numbers::show(rec.scale));
    let time = "time t (s)".to_string();
    let normalised = Panel {
        x_label: time.clone(),
        y_label: format!("x{sub} / max|x{sub}| without absorbers (-)"),
        lines: vec![
            line("without absorbers", column(&format!("x{r}_uncontrolled_normalised"))),
            line("with absorbers", column(&format!("x{r}_normalised"))),
        ],
        marks: vec![
            Mark { axis: Axis::Y, at: 1.0, label: "peak without absorbers".into() },
            Mark { axis: Axis::Y, at: -1.0, label: String::new() },
        ],
        ..Panel::default()
    };
    let title = format!(
        "Floor {r} displacement normalised by its peak without absorbers (J1 = {:.4})\n{under}",
        rec.performance.j1
    );
    let mut files = figure::files(
        &format!("{}_x{r}_normalised", rec.name),
        &Plot::Lines(Figure { title, panels: vec![normalised] }),
    )?;
    let h = &rec.history;
    let absorber_panels: Vec<Panel> = report
        .absorbers
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let measure = d.absorber.stroke_measure();
            let stroke = (0..h.time_s.len()).map(|k| h.stroke(k, i));
            let (y, label) = if measure.angle {
                (stroke.map(f64::to_degrees).collect(), "angle θ (deg)")
            } else {
                (stroke.collect(), "stroke (m)")
            };
            Panel {
                x_label: time.clone(),
                y_label: format!("#{} {}: {label}", i + 1, d.absorber.kind()),
                lines: vec![Line { name: format!("absorber {}", i + 1), x: t.clone(), y, markers: Markers::None }],
                ..Panel::default()
            }
        })
        .collect();
    if !absorber_panels.is_empty() {
        let title = format!("Absorber strokes (relative to the floor they stand on)\n{under}");
        files.extend(figure::files(
            &format!("{}_absorbers", rec.name),
            &Plot::Lines(Figure { title, panels: absorber_panels }),
        )?);
    }
    let floors = report.frequencies_hz.len();
    let acceleration_panels = (1..=floors)
        .rev()
        .map(|j| Panel {
            x_label: time.clone(),
            y_label: format!("a{} absolute (m/s²)", subscript(j)),
            lines: vec![line(&format!("floor {j}, with absorbers"), column(&format!("a{j}_abs_m_s2")))],
            ..Panel::default()
        })
        .collect();
    let title = format!("Absolute floor accelerations with the absorbers\n{under}");
    files.extend(figure::files(
        &format!("{}_floor_accelerations", rec.name),
        &Plot::Lines(Figure { title, panels: acceleration_panels }),
    )?);
    Ok(files)
}
