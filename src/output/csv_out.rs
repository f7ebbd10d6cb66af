//! Time-history CSV of one record: every DOF, the uncontrolled response and the normalised
//! displacement and the absolute floor accelerations (what accelerometers read), one row per
//! record sample.

use crate::app::RunReport;
use crate::error::{Error, Result};
use crate::numbers::sci;

/// Column names, with units, of the history CSV of `report`.
pub fn history_columns(report: &RunReport) -> Vec<String> {
    let floors = report.frequencies_hz.len();
    let r = report.analysis.response_floor;
    let mut cols = vec!["time_s".to_string(), "ground_acc_m_s2".to_string()];
    cols.extend((1..=floors).map(|j| format!("x{j}_m")));
    for (i, d) in report.absorbers.iter().enumerate() {
        cols.push(format!("absorber{}_{}", i + 1, d.absorber.stroke_measure().coordinate));
    }
    cols.push(format!("x{r}_uncontrolled_m"));
    cols.push(format!("x{r}_normalised"));
    cols.push(format!("x{r}_uncontrolled_normalised"));
    cols.extend((1..=floors).map(|j| format!("a{j}_abs_m_s2")));
    cols
}

/// The history of record `index` of `report` as columns of [`history_columns`], one value per
/// record sample, in the units the names state.
pub fn history_values(report: &RunReport, index: usize) -> Vec<Vec<f64>> {
    let rec = &report.records[index];
    let h = &rec.history;
    let r = report.analysis.response_floor - 1;
    let peak_unc = rec.uncontrolled.response_m();
    let samples = h.time_s.len();
    let unc = |i: usize| rec.uncontrolled_response_m.get(i).copied().unwrap_or(f64::NAN);
    let column = |f: &dyn Fn(usize) -> f64| (0..samples).map(f).collect::<Vec<f64>>();
    let mut cols = vec![h.time_s.clone(), h.ground_m_s2.clone()];
    cols.extend((0..h.dof_count).map(|d| column(&|i| h.value(i, d))));
    cols.push(column(&unc));
    cols.push(column(&|i| h.value(i, r) / peak_unc));
    cols.push(column(&|i| unc(i) / peak_unc));
    cols.extend((0..h.floor_count).map(|j| column(&|i| h.floor_abs_acc(i, j))));
    cols
}

/// The history CSV of record `index` of `report`.
pub fn history_csv(report: &RunReport, index: usize) -> Result<Vec<u8>> {
    let name = &report.records[index].name;
    let fail = |e: csv::Error| Error::output(format!("{name}.csv"), e);
    let cols = history_values(report, index);
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(history_columns(report)).map_err(fail)?;
    let mut row: Vec<String> = Vec::new();
    for i in 0..cols[0].len() {
        row.clear();
        row.push(crate::numbers::tidy(cols[0][i]).to_string());
        row.extend(cols[1..].iter().map(|c| sci(c[i])));
        w.write_record(&row).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output(format!("{name}.csv"), e))
}
