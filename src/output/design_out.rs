//! Outputs of `seismic design`: Table 3 layout (CSV and printed), `design.json`, GA history.

use std::fmt::Write;

use serde_json::{json, Map, Value};

use crate::app::{DesignComparison, PAPER_GA};
use crate::design::optim::Generation;
use crate::design::{Design, DesignedAbsorber};

use super::figure::{self, Figure, Line, Markers, Panel, Plot};
use crate::error::{Error, Result};

/// One row of the Table 3 layout: name, unit, and a value per column.
struct Row {
    name: String,
    unit: &'static str,
    values: Vec<Option<f64>>,
}

/// Column names: every method, then the paper's GA point if there is one.
fn columns(c: &DesignComparison) -> Vec<String> {
    c.designs.iter().map(|(m, _)| m.clone()).collect()
}

/// Rows per absorber (f, ζ and the two physical values), then the cost.
fn rows(c: &DesignComparison) -> Vec<Row> {
    let first = &c.designs[0].1;
    let mut rows = Vec::new();
    let per_design =
        |f: &dyn Fn(&Design) -> f64| -> Vec<Option<f64>> { c.designs.iter().map(|(_, d)| Some(f(d))).collect() };
    for (k, d) in first.absorbers.iter().enumerate() {
        let n = k + 1;
        rows.push(Row {
            name: format!("f{n}"),
            unit: "-",
            values: per_design(&|d| d.absorbers[k].tuning.frequency_ratio),
        });
        rows.push(Row {
            name: format!("zeta{n}"),
            unit: "-",
            values: per_design(&|d| d.absorbers[k].tuning.damping_ratio),
        });
        for (j, p) in d.absorber.parameters().iter().enumerate() {
            rows.push(Row { name: format!("{}{n}", p.name), unit: p.unit, values: per_design(&|d| physical(d, k)[j]) });
        }
    }
    rows.push(Row { name: "cost".into(), unit: "-", values: per_design(&|d| d.cost) });
    if c.designs.iter().any(|(_, d)| d.mean_j1.is_some()) {
        rows.push(Row {
            name: "mean_J1".into(),
            unit: "-",
            values: c.designs.iter().map(|(_, d)| d.mean_j1).collect(),
        });
    }
    rows
}

/// The physical values of absorber `k` of a design.
fn physical(d: &Design, k: usize) -> Vec<f64> {
    d.absorbers[k].absorber.parameters().iter().map(|p| p.value).collect()
}

fn fmt(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite()).map_or_else(String::new, |x| format!("{x:.6}"))
}

/// `design.csv`: Table 3's layout, one column per method.
pub fn design_csv(c: &DesignComparison) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::output("design.csv", e);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["parameter".to_string(), "unit".to_string()];
    header.extend(columns(c));
    w.write_record(&header).map_err(fail)?;
    for r in rows(c) {
        let mut line = vec![r.name, r.unit.to_string()];
        line.extend(r.values.into_iter().map(fmt));
        w.write_record(&line).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output("design.csv", e))
}

/// The printed comparison.
pub fn design_table(c: &DesignComparison) -> String {
    let mut s = String::new();
    let cols = columns(c);
    let _ = writeln!(s, "scenario {}: absorber designs (paper Table 3 layout; cost = paper Eq. 16)", c.scenario);
    let _ = write!(s, "  {:<22}", "parameter");
    for col in &cols {
        let _ = write!(s, " {col:>21}");
    }
    let _ = writeln!(s);
    for r in rows(c) {
        let _ = write!(s, "  {:<22}", format!("{} ({})", r.name, r.unit));
        for v in r.values {
            let _ = write!(
                s,
                " {:>21}",
                v.filter(|x| x.is_finite()).map_or_else(|| "-".to_string(), |x| format!("{x:.5}"))
            );
        }
        let _ = writeln!(s);
    }
    let _ = write!(s, "  {:<22}", "time (ms)");
    for t in &c.elapsed_s {
        let _ = write!(s, " {:>21}", t.map_or_else(|| "-".to_string(), |t| format!("{:.1}", t * 1e3)));
    }
    let _ = writeln!(s);
    let paper = c.designs.iter().find(|(m, _)| m == PAPER_GA).map(|(_, d)| d.cost);
    if let (Some(paper), Some(best)) = (paper, c.designs.iter().map(|(_, d)| d.cost).reduce(f64::min)) {
        let _ = writeln!(
            s,
            "  the best cost found, {best:.6}, is {:.3} % below the paper's GA point ({paper:.6})",
            100.0 * (1.0 - best / paper)
        );
    }
    s
}

/// `design.json`: per method the Table 3 quantities (flat keys for the first absorber of each
/// kind, as in the paper's two-absorber case), every absorber, cost, evaluations and time.
pub fn design_json(c: &DesignComparison) -> Result<Vec<u8>> {
    let mut methods = Vec::new();
    for ((m, d), t) in c.designs.iter().zip(&c.elapsed_s) {
        let mut o = Map::new();
        o.insert("method".into(), json!(m));
        flat_keys(&mut o, &d.absorbers);
        o.insert("cost".into(), json!(d.cost));
        o.insert("evaluations".into(), json!(d.evaluations));
        if let Some(j1) = d.mean_j1 {
            o.insert("mean_J1".into(), json!(j1));
        }
        o.insert("elapsed_s".into(), json!(t));
        o.insert("generations".into(), json!(d.ga_history.len().saturating_sub(1)));
        let abs: Vec<Value> = d
            .absorbers
            .iter()
            .map(|a| {
                let mut o = json!({ "kind": a.absorber.kind(), "floor": a.absorber.floor(), "mode": a.mode,
                        "mass_kg": a.absorber.mass_kg(), "mass_ratio": a.mass_ratio,
                        "frequency_ratio": a.tuning.frequency_ratio, "damping_ratio": a.tuning.damping_ratio });
                for p in a.absorber.parameters() {
                    o[p.name] = json!(p.value);
                }
                o
            })
            .collect();
        o.insert("absorbers".into(), Value::Array(abs));
        methods.push(Value::Object(o));
    }
    let mut root = Map::new();
    root.insert("scenario".into(), json!(c.scenario));
    root.insert("methods".into(), Value::Array(methods));
    let mut bytes = serde_json::to_vec_pretty(&Value::Object(root)).map_err(|e| Error::output("design.json", e))?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// `f1, zeta1, length_m, damping_nms` of the first pendulum and `f2, zeta2, stiffness_n_per_m,
/// damping_ns_per_m` of the first spring-mass (numbered by position when there are others).
fn flat_keys(o: &mut Map<String, Value>, absorbers: &[DesignedAbsorber]) {
    for (k, a) in absorbers.iter().enumerate() {
        let n = k + 1;
        o.entry(format!("f{n}")).or_insert(json!(a.tuning.frequency_ratio));
        o.entry(format!("zeta{n}")).or_insert(json!(a.tuning.damping_ratio));
        for p in a.absorber.parameters() {
            o.entry(p.name).or_insert(json!(p.value));
        }
    }
}

/// `ga_history.csv`: best and mean cost per generation (paper Fig. 13).
pub fn ga_history_csv(history: &[Generation]) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::output("ga_history.csv", e);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(["generation", "best_cost", "mean_cost"]).map_err(fail)?;
    for g in history {
        w.write_record([g.index.to_string(), format!("{:.9}", g.best_cost), format!("{:.9}", g.mean_cost)])
            .map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output("ga_history.csv", e))
}

/// The GA's best and mean cost per generation of the `label` design (`ga_history.svg`, `.png`).
pub fn ga_history_figure(label: &str, history: &[Generation]) -> Result<Vec<(String, Vec<u8>)>> {
    let generations: Vec<f64> = history.iter().map(|g| g.index as f64).collect();
    let line = |name: &str, y: Vec<f64>, markers| Line { name: name.into(), x: generations.clone(), y, markers };
    let panel = Panel {
        x_label: "generation (-)".into(),
        y_label: "cost: weighted peak amplitude ratio (-)".into(),
        lines: vec![
            line("best of the population", history.iter().map(|g| g.best_cost).collect(), Markers::All),
            line("population mean", history.iter().map(|g| g.mean_cost).collect(), Markers::None),
        ],
        ..Panel::default()
    };
    let title = format!("Genetic-algorithm cost per generation, {label} design");
    figure::files("ga_history", &Plot::Lines(Figure { title, panels: vec![panel] }))
}
