//! Figures of `seismic run`, one set per record: the response floor's displacement normalised
//! by its peak without absorbers, with and without them (the paper's regression quantity); each
//! absorber's own coordinate (pendulum angle, stroke); the absolute floor accelerations; and,
//! where the storeys yield, each storey's force-drift loops and the residual drift of every
//! storey, with and without the absorbers.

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
    if report.yielding {
        files.extend(storey_figures(rec, &under)?);
    }
    Ok(files)
}

/// `<record>_storey_loops` (each storey's hysteretic force against its drift, top storey
/// first) and `<record>_residual_drift` (the drift left at the end, storey by storey), with and
/// without the absorbers.
fn storey_figures(rec: &crate::app::RecordResult, under: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let storeys = rec.loops.storeys;
    let column = |l: &crate::metrics::StoreyLoops, i: usize, force: bool| -> Vec<f64> {
        let v = if force { &l.force_n } else { &l.drift_m };
        v.iter().skip(i).step_by(storeys.max(1)).map(|x| if force { x / 1e3 } else { *x }).collect()
    };
    let panels = (0..storeys)
        .rev()
        .map(|i| Panel {
            x_label: format!("storey {} drift d{} (m)", i + 1, subscript(i + 1)),
            y_label: format!("storey {} force (kN)", i + 1),
            lines: vec![
                Line {
                    name: "without absorbers".into(),
                    x: column(&rec.loops_uncontrolled, i, false),
                    y: column(&rec.loops_uncontrolled, i, true),
                    markers: Markers::None,
                },
                Line {
                    name: "with absorbers".into(),
                    x: column(&rec.loops, i, false),
                    y: column(&rec.loops, i, true),
                    markers: Markers::None,
                },
            ],
            ..Panel::default()
        })
        .collect();
    let title = format!("Storey force-drift loops (hysteretic force, without P-Delta or damping)\n{under}");
    let mut files = figure::files(&format!("{}_storey_loops", rec.name), &Plot::Lines(Figure { title, panels }))?;
    let profile = |name: &str, s: &[crate::metrics::StoreyResponse]| Line {
        name: name.into(),
        x: s.iter().map(|s| s.residual_drift_m).collect(),
        y: s.iter().map(|s| s.storey as f64).collect(),
        markers: Markers::All,
    };
    let panel = Panel {
        x_label: "residual drift (m)".into(),
        y_label: "storey (-)".into(),
        lines: vec![profile("without absorbers", &rec.storeys_uncontrolled), profile("with absorbers", &rec.storeys)],
        marks: vec![Mark { axis: Axis::X, at: 0.0, label: String::new() }],
        ..Panel::default()
    };
    let title = format!("Residual drift at the end of the run, storey by storey\n{under}");
    files.extend(figure::files(
        &format!("{}_residual_drift", rec.name),
        &Plot::Lines(Figure { title, panels: vec![panel] }),
    )?);
    Ok(files)
}
