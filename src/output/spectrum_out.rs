//! Outputs of `seismic spectrum`: the spectra as CSV, the PSA plot with the building's natural
//! periods marked, and the printed summary.

use std::fmt::Write;

use super::figure::{self, subscript, Axis, Figure, Line, Mark, Markers, Panel, Plot};
use crate::app::SpectrumReport;
use crate::error::{Error, Result};
use crate::numbers::sci;

/// `spectrum.csv`: `period_s`, then per record `<name>_psa_g`, `<name>_psv_m_s`, `<name>_sd_m`.
pub fn spectrum_csv(r: &SpectrumReport) -> Result<Vec<u8>> {
    let fail = |e: csv::Error| Error::output("spectrum.csv", e);
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header = vec!["period_s".to_string()];
    for rec in &r.records {
        let name = &rec.name;
        header.extend([format!("{name}_psa_g"), format!("{name}_psv_m_s"), format!("{name}_sd_m")]);
    }
    w.write_record(&header).map_err(fail)?;
    let columns: Vec<(Vec<f64>, Vec<f64>, &[f64])> = r
        .records
        .iter()
        .map(|rec| (rec.spectrum.psa_g(), rec.spectrum.psv_m_s(), rec.spectrum.sd_m.as_slice()))
        .collect();
    let periods = r.records.first().map_or(&[][..], |rec| rec.spectrum.periods_s.as_slice());
    for (i, t) in periods.iter().enumerate() {
        let mut row = vec![sci(*t)];
        for (a, v, d) in &columns {
            row.extend([sci(a[i]), sci(v[i]), sci(d[i])]);
        }
        w.write_record(&row).map_err(fail)?;
    }
    w.into_inner().map_err(|e| Error::output("spectrum.csv", e))
}

/// Every file of `seismic spectrum`: the CSV and `spectrum_psa.svg` / `.png`.
pub fn spectrum_files(r: &SpectrumReport) -> Result<Vec<(String, Vec<u8>)>> {
    let periods = r.records.first().map_or(&[][..], |rec| rec.spectrum.periods_s.as_slice());
    let lines = r
        .records
        .iter()
        .map(|rec| Line {
            name: format!("{} (scale {})", rec.name, crate::numbers::show(rec.scale)),
            x: periods.to_vec(),
            y: rec.spectrum.psa_g(),
            markers: Markers::None,
        })
        .collect();
    let marks = r
        .building_periods_s
        .iter()
        .enumerate()
        .map(|(k, &t)| Mark { axis: Axis::X, at: t, label: format!("T{} = {t:.3} s", subscript(k + 1)) })
        .collect();
    let damping = r.records.first().map_or(0.05, |rec| rec.spectrum.damping);
    let title = format!("Pseudo-acceleration spectra at ζ = {} %, and the building's natural periods", damping * 100.0);
    let panel = Panel {
        x_label: "period T (s, logarithmic)".into(),
        x_log: true,
        y_label: "pseudo-spectral acceleration PSA (g)".into(),
        lines,
        marks,
        ..Panel::default()
    };
    let mut files = vec![("spectrum.csv".into(), spectrum_csv(r)?)];
    files.extend(figure::files("spectrum_psa", &Plot::Lines(Figure { title, panels: vec![panel] }))?);
    Ok(files)
}

/// The printed summary: per record its PGA, the PSA at each natural period and the spectrum's peak.
pub fn spectrum_table(r: &SpectrumReport) -> String {
    let mut s = String::new();
    let periods: Vec<String> = r.building_periods_s.iter().map(|t| format!("{t:.4}")).collect();
    let _ = writeln!(s, "scenario {}: bare building periods T = [{}] s", r.scenario, periods.join(", "));
    let _ = write!(s, "  {:<20} {:>8} {:>10}", "record", "scale", "pga_g");
    for k in 1..=r.building_periods_s.len() {
        let _ = write!(s, " {:>11}", format!("psa_T{k}_g"));
    }
    let _ = writeln!(s, " {:>11} {:>10}", "peak_psa_g", "at_s");
    for rec in &r.records {
        let psa = rec.spectrum.psa_g();
        let _ = write!(s, "  {:<20} {:>8.4} {:>10.4}", rec.name, rec.scale, rec.pga_m_s2 / crate::record::G_TO_M_S2);
        for v in &rec.psa_at_building_periods_g {
            let _ = write!(s, " {v:>11.4}");
        }
        // The peak over the grid and the natural periods (a period between grid points may be higher).
        let candidates = rec
            .spectrum
            .periods_s
            .iter()
            .zip(&psa)
            .chain(r.building_periods_s.iter().zip(&rec.psa_at_building_periods_g));
        let (at, peak) = candidates.fold((0.0, 0.0), |m, (t, v)| if *v > m.1 { (*t, *v) } else { m });
        let _ = writeln!(s, " {peak:>11.4} {at:>10.4}");
    }
    s
}
