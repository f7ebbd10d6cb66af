//! Outputs of `seismic sweep` and `seismic merge`: the long J1 table, pivots, plots, a summary.

use std::collections::BTreeMap;
use std::fmt::Write;
use std::path::Path;

use serde_json::json;

use super::figure::{self, subscript, Figure, HeatMap, Line, Markers, Panel, Plot};
use crate::error::{Error, Result};
use crate::scenario::{Scenario, SweepMode};
use crate::sweep::SweepRow;

/// The columns of `j1_table.csv` as [`SweepRow`] names them; three are renamed per scenario
/// (see [`SweepColumns`]).
const FIELDS: [&str; 20] = [
    "point",
    "line",
    "record",
    "design",
    "mu1",
    "mu2",
    "scale",
    "J1",
    "peak_response_m",
    "peak_response_uncontrolled_m",
    "max_stroke",
    "peak_ductility",
    "peak_ductility_uncontrolled",
    "residual_drift_m",
    "residual_drift_uncontrolled_m",
    "frf_cost",
    "status",
    "j1_error_estimate",
    "warnings",
    "source",
];

/// The scenario-dependent names of `j1_table.csv`'s columns: the response floor's peaks
/// (`peak_x<r>_m`, `peak_x<r>_uncontrolled_m`) and absorber #1's stroke under its kind's key.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepColumns {
    names: Vec<String>,
}

impl SweepColumns {
    /// The names for `scenario`.
    pub fn of(scenario: &Scenario) -> Self {
        let r = scenario.analysis.response_floor;
        let stroke = scenario.absorbers.first().map_or("max_stroke", |a| a.device.stroke_measure().key);
        let names = FIELDS
            .iter()
            .map(|&f| match f {
                "peak_response_m" => format!("peak_x{r}_m"),
                "peak_response_uncontrolled_m" => format!("peak_x{r}_uncontrolled_m"),
                "max_stroke" => stroke.to_string(),
                other => other.to_string(),
            })
            .collect();
        Self { names }
    }
}

/// A J1 curve of (abscissa, J1 or None where the point failed), sorted by abscissa, and how
/// many points failed (drawn as gaps).
fn j1_curve(name: String, points: impl Iterator<Item = (f64, Option<f64>)>) -> (Line, usize) {
    let mut points: Vec<(f64, Option<f64>)> = points.collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    let failed = points.iter().filter(|p| p.1.is_none()).count();
    let line = Line {
        name,
        x: points.iter().map(|p| p.0).collect(),
        y: points.iter().map(|p| p.1.unwrap_or(f64::NAN)).collect(),
        markers: Markers::All,
    };
    (line, failed)
}

/// A title's note of failed points, or nothing.
fn failures(failed: usize) -> String {
    match failed {
        0 => String::new(),
        n => format!("; {n} failed point(s) not drawn (status column of j1_table.csv)"),
    }
}

/// `j1_table.csv`: one row per point, design, scale and record, with `columns`' names.
pub fn sweep_table_csv(rows: &[SweepRow], columns: &SweepColumns) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::output("j1_table.csv", e);
    let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
    w.write_record(&columns.names).map_err(fail)?;
    for r in rows {
        w.serialize(r).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output("j1_table.csv", e))
}

/// Reads a `j1_table.csv` written by a sweep of a scenario with `columns` (for `seismic merge`).
pub fn read_sweep_table(path: &Path, columns: &SweepColumns) -> Result<Vec<SweepRow>> {
    let bytes =
        crate::input::read_limited(path, crate::input::MAX_INPUT_BYTES).map_err(|e| Error::input(path, "", e))?;
    let mut reader = csv::Reader::from_reader(bytes.as_slice());
    let header = reader.headers().map_err(|e| Error::input(path, "header", e))?.clone();
    if header.iter().ne(columns.names.iter().map(String::as_str)) {
        return Err(Error::input_message(
            path,
            format!("its columns are not this scenario's sweep table's ({})", columns.names.join(",")),
        ));
    }
    reader.set_headers(csv::StringRecord::from(FIELDS.to_vec()));
    reader
        .deserialize()
        .enumerate()
        .map(|(i, r)| r.map_err(|e| Error::input(path, &format!("row {}", i + 2), e)))
        .collect()
}

/// The rows of a shard folder written by `seismic sweep --shard`, refused unless its
/// `sweep.json` carries `fingerprint` (the same scenario text, records and program version)
/// and its `j1_table.csv` holds the rows that `sweep.json` counts.
pub fn read_shard(dir: &Path, fingerprint: &str, columns: &SweepColumns) -> Result<Vec<SweepRow>> {
    let fail = |m: String| Error::input_message(dir, m);
    let summary = crate::input::read_text(&dir.join("sweep.json"), crate::input::MAX_INPUT_BYTES)
        .map_err(|m| fail(format!("sweep.json {m}: is this a folder written by seismic sweep?")))?;
    let summary: serde_json::Value =
        serde_json::from_str(&summary).map_err(|e| Error::input(dir, "sweep.json is not valid JSON", e))?;
    if summary.get("fingerprint").and_then(|f| f.as_str()) != Some(fingerprint) {
        return Err(fail(
            "was written by another sweep (another scenario, changed records or another build of seismic): its fingerprint differs; merge with the scenario and --record files the shards were run with, or rerun that shard".into(),
        ));
    }
    let rows = read_sweep_table(&dir.join("j1_table.csv"), columns)?;
    if summary.get("rows").and_then(|r| r.as_u64()) != Some(rows.len() as u64) {
        return Err(fail("j1_table.csv and sweep.json come from different runs; rerun that shard".into()));
    }
    Ok(rows)
}

/// `_scale<s>` in the names of one scale's files when the sweep has several, `s` as
/// [`crate::numbers::show`] writes it (`1e-250`, not 250 digits: a file name stays short).
fn scale_suffix(scenario: &Scenario, scale: f64) -> String {
    if scenario.sweep.scales.len() > 1 {
        format!("_scale{}", crate::numbers::show(scale))
    } else {
        String::new()
    }
}

/// The rows of one record, design and scale.
fn select<'a>(rows: &'a [SweepRow], record: &str, design: &str, scale: f64) -> impl Iterator<Item = &'a SweepRow> + 'a {
    let (record, design) = (record.to_string(), design.to_string());
    rows.iter().filter(move |r| r.record == record && r.design == design && r.scale == scale)
}

fn sorted_unique(values: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v
}

/// Pivot of J1: mu1 down, mu2 across, for one record, design and scale.
fn pivot(rows: &[SweepRow], record: &str, design: &str, scale: f64) -> (Vec<f64>, Vec<f64>, Vec<Vec<Option<f64>>>) {
    let sel: Vec<&SweepRow> = select(rows, record, design, scale).collect();
    let mu1 = sorted_unique(sel.iter().filter_map(|r| r.mu1));
    let mu2 = sorted_unique(sel.iter().filter_map(|r| r.mu2));
    let mut cells = vec![vec![None; mu2.len().max(1)]; mu1.len().max(1)];
    for r in sel {
        let i = r.mu1.and_then(|m| mu1.iter().position(|x| *x == m)).unwrap_or(0);
        let j = r.mu2.and_then(|m| mu2.iter().position(|x| *x == m)).unwrap_or(0);
        cells[i][j] = r.j1;
    }
    (mu1, mu2, cells)
}

/// Every file a sweep writes: the table, pivots, plots and `sweep.json` (which carries the
/// sweep's `fingerprint`, so that `seismic merge` can refuse a foreign shard).
pub fn sweep_files(scenario: &Scenario, rows: &[SweepRow], fingerprint: &str) -> Result<Vec<(String, Vec<u8>)>> {
    let mut files = vec![("j1_table.csv".to_string(), sweep_table_csv(rows, &SweepColumns::of(scenario))?)];
    let grid = scenario.sweep.mode == SweepMode::Grid
        && scenario.sweep.ratios.len() > 1
        && scenario.sweep.ratios.iter().all(|(_, v)| v.len() > 1);
    let designs: Vec<&str> = scenario.sweep.designs.iter().map(|d| d.label()).collect();
    let mut summary = Vec::new();
    for spec in &scenario.records {
        let record = spec.name.as_str();
        for &scale in &scenario.sweep.scales {
            let suffix = scale_suffix(scenario, scale);
            for design in &designs {
                let (mu1, mu2, cells) = pivot(rows, record, design, scale);
                let mut text = String::from("mu1\\mu2");
                for m in &mu2 {
                    let _ = write!(text, ",{m}");
                }
                if mu2.is_empty() {
                    // One absorber varied alone: one J1 column.
                    text.push_str(",J1");
                }
                text.push('\n');
                for (i, row) in cells.iter().enumerate() {
                    let _ = write!(text, "{}", mu1.get(i).map_or_else(String::new, |m| m.to_string()));
                    for v in row {
                        let _ = write!(text, ",{}", v.map_or_else(String::new, |v| v.to_string()));
                    }
                    text.push('\n');
                }
                files.push((format!("j1_pivot_{record}_{design}{suffix}.csv"), text.into_bytes()));
                if grid {
                    let heat = HeatMap {
                        title: format!(
                            "J1 over μ₁ × μ₂, {design} design (white: J1 = 1{})\n{}",
                            if cells.iter().flatten().any(Option::is_none) { "; grey: failed" } else { "" },
                            under(spec, scale)
                        ),
                        x_label: "mass ratio μ₂ (-)".into(),
                        y_label: "mass ratio μ₁ (-)".into(),
                        x: mu2.clone(),
                        y: mu1.clone(),
                        cells: cells.clone(),
                        centre: 1.0,
                        value_label: "J1 (-)".into(),
                    };
                    files.extend(figure::files(&format!("j1_heatmap_{record}_{design}{suffix}"), &Plot::Heat(heat))?);
                }
                let sel: Vec<&SweepRow> = select(rows, record, design, scale).collect();
                let best = sel
                    .iter()
                    .filter(|r| r.is_ok())
                    .filter_map(|r| r.j1.map(|j| (j, r.mu1, r.mu2)))
                    .min_by(|a, b| a.0.total_cmp(&b.0));
                let worst = sel.iter().filter_map(|r| r.j1).fold(f64::NEG_INFINITY, f64::max);
                summary.push(json!({ "record": record, "design": design, "scale": scale, "points": sel.len(),
                    "failed": sel.iter().filter(|r| !r.is_ok()).count(),
                    "min_J1": best.map(|b| b.0), "min_J1_mu1": best.and_then(|b| b.1), "min_J1_mu2": best.and_then(|b| b.2),
                    "max_J1": if worst.is_finite() { Some(worst) } else { None } }));
            }
            if scenario.sweep.mode == SweepMode::Lines {
                for (absorber, _) in &scenario.sweep.ratios {
                    let line = format!("mu{}", absorber + 1);
                    let varied = absorber + 1;
                    let mut held = String::new();
                    let mut failed = 0;
                    let lines: Vec<Line> = designs
                        .iter()
                        .map(|d| {
                            let sel: Vec<&SweepRow> =
                                select(rows, record, d, scale).filter(|r| r.line == line).collect();
                            let mu = |r: &SweepRow, a: usize| if a == 0 { r.mu1 } else { r.mu2 };
                            if let Some(m) = sel.first().and_then(|r| mu(r, 1 - absorber)) {
                                held = format!(" (μ{} = {m} held)", subscript(2 - absorber));
                            }
                            let points = sel.iter().map(|r| (mu(r, *absorber).unwrap_or(f64::NAN), r.j1));
                            let (l, f) = j1_curve(format!("{d} design"), points);
                            failed += f;
                            l
                        })
                        .collect();
                    let panel = Panel {
                        x_label: format!("mass ratio μ{} (-)", subscript(varied)),
                        y_label: j1_label(scenario),
                        lines,
                        marks: vec![no_change()],
                        ..Panel::default()
                    };
                    let title =
                        format!("J1 against μ{}{held}{}\n{}", subscript(varied), failures(failed), under(spec, scale));
                    let figure = Plot::Lines(Figure { title, panels: vec![panel] });
                    files.extend(figure::files(&format!("j1_{line}_{record}{suffix}"), &figure)?);
                }
            }
        }
        if scenario.sweep.scales.len() > 1 {
            let first = rows.iter().find(|r| r.record == record).map(|r| r.point).unwrap_or(0);
            let mut at = String::new();
            let mut failed = 0;
            let lines: Vec<Line> = designs
                .iter()
                .map(|d| {
                    let sel: Vec<&SweepRow> =
                        rows.iter().filter(|r| r.record == record && r.design == *d && r.point == first).collect();
                    if let Some(r) = sel.first() {
                        let parts: Vec<String> = [(1, r.mu1), (2, r.mu2)]
                            .iter()
                            .filter_map(|(k, m)| m.map(|m| format!("μ{} = {m}", subscript(*k))))
                            .collect();
                        at = parts.join(", ");
                    }
                    let (l, f) = j1_curve(format!("{d} design"), sel.iter().map(|r| (r.scale, r.j1)));
                    failed += f;
                    l
                })
                .collect();
            let panel = Panel {
                x_label: format!(
                    "sweep scale factor on the record's own scale {} (-)",
                    crate::numbers::show(spec.scale)
                ),
                y_label: j1_label(scenario),
                lines,
                marks: vec![no_change()],
                ..Panel::default()
            };
            let title = format!("J1 against the record's scale at {at}{}\n{}", failures(failed), spec.title());
            files.extend(figure::files(
                &format!("j1_scale_{record}"),
                &Plot::Lines(Figure { title, panels: vec![panel] }),
            )?);
        }
    }
    let failed = rows.iter().filter(|r| !r.is_ok()).count();
    let doc = json!({ "scenario": scenario.name, "fingerprint": fingerprint, "rows": rows.len(), "failed_rows": failed, "summary": summary });
    let mut bytes = serde_json::to_vec_pretty(&doc).map_err(|e| Error::output("sweep.json", e))?;
    bytes.push(b'\n');
    files.push(("sweep.json".to_string(), bytes));
    Ok(files)
}

/// The printed J1 tables: per record and scale, one row per point, one column per design.
pub fn sweep_table(scenario: &Scenario, rows: &[SweepRow]) -> String {
    let mut s = String::new();
    let designs: Vec<&str> = scenario.sweep.designs.iter().map(|d| d.label()).collect();
    for spec in &scenario.records {
        for &scale in &scenario.sweep.scales {
            let _ = writeln!(s, "J1 under {} at scale {scale}:", spec.name);
            let _ = write!(s, "  {:>6} {:>8} {:>8}", "line", "mu1", "mu2");
            for d in &designs {
                let _ = write!(s, " {d:>14}");
            }
            let _ = writeln!(s);
            let mut by_point: BTreeMap<usize, Vec<&SweepRow>> = BTreeMap::new();
            for r in rows.iter().filter(|r| r.record == spec.name && r.scale == scale) {
                by_point.entry(r.point).or_default().push(r);
            }
            for rs in by_point.values() {
                let r0 = rs[0];
                let fmt = |m: Option<f64>| m.map_or_else(|| "-".to_string(), |m| format!("{m:.4}"));
                let _ = write!(s, "  {:>6} {:>8} {:>8}", r0.line, fmt(r0.mu1), fmt(r0.mu2));
                for d in &designs {
                    let cell = rs
                        .iter()
                        .find(|r| r.design == *d)
                        .map_or_else(|| "-".to_string(), |r| if r.is_ok() { fmt(r.j1) } else { "failed".into() });
                    let _ = write!(s, " {cell:>14}");
                }
                let _ = writeln!(s);
            }
        }
    }
    let failed = rows.iter().filter(|r| !r.is_ok()).count();
    if failed > 0 {
        let _ = writeln!(s, "{failed} of {} rows failed (see the status column of j1_table.csv)", rows.len());
    }
    s
}

/// "<record>, scale s" for a title: the scale on the file's samples (the record's own `scale`
/// times a sweep's `scale`).
fn under(spec: &crate::scenario::RecordSpec, scale: f64) -> String {
    format!("{}, scale {}", spec.title(), crate::numbers::show(crate::numbers::tidy(spec.scale * scale)))
}

/// The J1 axis label for `scenario`'s response floor.
fn j1_label(scenario: &crate::scenario::Scenario) -> String {
    let r = subscript(scenario.analysis.response_floor);
    format!("J1 = max|x{r}| / max|x{r}| without absorbers (-)")
}

/// The J1 = 1 reference line (the absorbers change nothing).
fn no_change() -> figure::Mark {
    figure::Mark { axis: figure::Axis::Y, at: 1.0, label: "J1 = 1: no reduction".into() }
}
