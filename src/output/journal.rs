//! Crash safety for long sweeps: a journal of finished rows from which an interrupted sweep
//! (SIGINT, SIGTERM, a killed job) resumes. The journal is CSV written by the csv crate (names
//! with commas, quotes or line breaks survive), synced after every job; a last row cut by a
//! kill (no line end after it) is dropped on reading. Its first line holds the sweep's
//! fingerprint: a journal of another sweep, or of the same one before a record file changed,
//! is not resumed from.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::{Error, Result};
use crate::sweep::SweepRow;

/// File name of the journal inside the output folder.
pub const JOURNAL_FILE: &str = ".sweep_journal.csv";

/// Finished sweep rows, appended and synced as each job ends.
#[derive(Debug)]
pub struct Journal {
    path: PathBuf,
    file: Mutex<File>,
}

impl Journal {
    /// Opens `dir/.sweep_journal.csv` for a sweep identified by `fingerprint`; returns the rows a
    /// previous run of the same sweep finished.
    pub fn open(dir: &Path, fingerprint: &str) -> Result<(Self, Vec<SweepRow>)> {
        let path = dir.join(JOURNAL_FILE);
        let header = format!("# seismic sweep journal {fingerprint}\n");
        // Only a regular file is a journal; whatever else sits at its name (a planted link) is
        // removed, never followed, and the new journal is created exclusively.
        let regular = std::fs::symlink_metadata(&path).is_ok_and(|m| m.file_type().is_file());
        let done = if regular {
            std::fs::read(&path).map(|bytes| rows_of(&bytes, &header)).unwrap_or_default()
        } else {
            Vec::new()
        };
        if std::fs::symlink_metadata(&path).is_ok() {
            std::fs::remove_file(&path).map_err(|e| Error::output(path.clone(), e))?;
        }
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| Error::output(path.clone(), e))?;
        file.write_all(header.as_bytes()).map_err(|e| Error::output(path.clone(), e))?;
        let journal = Self { path, file: Mutex::new(file) };
        journal.append(&done)?;
        Ok((journal, done))
    }

    /// Appends rows and syncs them to disk.
    pub fn append(&self, rows: &[SweepRow]) -> Result<()> {
        let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
        for r in rows {
            w.serialize(r).map_err(|e| Error::output(self.path.clone(), e))?;
        }
        let bytes = w.into_inner().map_err(|e| Error::output(self.path.clone(), e))?;
        let mut f = self.file.lock().map_err(|_| Error::output_message(self.path.clone(), "journal lock poisoned"))?;
        f.write_all(&bytes).and_then(|_| f.sync_data()).map_err(|e| Error::output(self.path.clone(), e))
    }

    /// Removes the journal once the final outputs are written.
    pub fn finish(self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// The whole rows of a journal's bytes, when its first line is `header`: everything up to the
/// last line end (a cut last row has none), read until the first unreadable row.
fn rows_of(bytes: &[u8], header: &str) -> Vec<SweepRow> {
    let Some(body) = bytes.strip_prefix(header.as_bytes()) else { return Vec::new() };
    let whole = body.iter().rposition(|&b| b == b'\n').map_or(&body[..0], |end| &body[..=end]);
    let mut reader = csv::ReaderBuilder::new().has_headers(false).from_reader(whole);
    reader.deserialize().map_while(|r| r.ok()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(record: &str, status: &str) -> SweepRow {
        SweepRow {
            point: 3,
            line: "mu1".into(),
            record: record.into(),
            design: "ga".into(),
            mu1: Some(0.12),
            mu2: Some(0.052),
            scale: 1.0,
            j1: Some(0.9),
            peak_response_m: Some(0.1),
            peak_response_uncontrolled_m: Some(0.11),
            max_stroke: Some(30.0),
            frf_cost: Some(3.3),
            status: status.into(),
            j1_error_estimate: Some(1e-4),
            peak_ductility: None,
            peak_ductility_uncontrolled: None,
            residual_drift_m: None,
            residual_drift_uncontrolled_m: None,
            warnings: String::new(),
            source: String::new(),
        }
    }

    fn bytes_of(rows: &[SweepRow]) -> Vec<u8> {
        let mut w = csv::WriterBuilder::new().has_headers(false).from_writer(Vec::new());
        rows.iter().for_each(|r| w.serialize(r).unwrap());
        w.into_inner().unwrap()
    }

    #[test]
    fn a_torn_last_row_is_dropped() {
        let header = "# seismic sweep journal f\n";
        let whole = bytes_of(&[row("a", "ok"), row("b", "ok")]);
        let mut text = header.as_bytes().to_vec();
        text.extend_from_slice(&whole[..whole.len() - 2]); // "...,o" with no line end
        assert_eq!(rows_of(&text, header), vec![row("a", "ok")]);
        text.extend_from_slice(&whole[whole.len() - 2..]);
        assert_eq!(rows_of(&text, header).len(), 2);
    }

    #[test]
    fn names_with_line_breaks_commas_and_quotes_survive() {
        let header = "# seismic sweep journal f\n";
        let rows = vec![row("two\nlines, \"quoted\"\r\n", "line 3: \"x\", bad")];
        let mut text = header.as_bytes().to_vec();
        text.extend_from_slice(&bytes_of(&rows));
        assert_eq!(rows_of(&text, header), rows);
    }

    #[test]
    fn another_sweeps_journal_is_not_resumed() {
        let mut text = b"# seismic sweep journal other\n".to_vec();
        text.extend_from_slice(&bytes_of(&[row("a", "ok")]));
        assert!(rows_of(&text, "# seismic sweep journal f\n").is_empty());
    }
}
