//! Driving the `seismic` binary as a user would: its exit code and output, with a deadline, the
//! clean failure the standards ask for, and a scratch folder with the paper's scenario and a
//! short record.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Runs the `seismic` binary with `args` (no standard input): its exit code, stdout and stderr.
pub fn seismic(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_seismic")).args(args).stdin(Stdio::null()).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs the binary with a deadline: a run that blocks is killed and reported as a hang.
pub fn seismic_within(args: &[&str], limit: Duration) -> (i32, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_seismic"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().unwrap() {
            let mut err = String::new();
            std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
            return (status.code().unwrap_or(-1), err);
        }
        if start.elapsed() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("seismic {args:?} still running after {limit:?}: it hangs");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A path as the `&str` an argument list takes.
pub fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A failure as the standards ask: non-zero, one line, no panic, each of `expected` named.
pub fn assert_clean_failure(code: i32, stderr: &str, expected: &[&str]) {
    assert_ne!(code, 0, "exit status 0: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "not one line: {stderr}");
    for e in expected {
        assert!(stderr.contains(e), "expected {e:?} in {stderr:?}");
    }
}

/// A scenario named "case" with the paper's two absorbers (its building the defaults).
pub const PAPER: &str = concat!("\nname = \"case\"\n", crate::paper_absorbers!());

/// A short record of its own (cm/s², 5 ms), starting and ending at rest.
pub const RECORD: &str = "% Acc. in cm/sec^2 and dt=0.005 sec.\n0\n40\n-80\n60\n-20\n0\n";

/// Writes `scenario` (with `extra` appended) and the short record into a fresh folder.
pub fn setup(label: &str, records: &str, extra: &str) -> (super::Scratch, PathBuf) {
    let dir = super::scratch(&format!("fc-{label}"));
    std::fs::write(dir.join("quake.txt"), RECORD).unwrap();
    let path = dir.join("scenario.toml");
    std::fs::write(&path, format!("{PAPER}{records}{extra}")).unwrap();
    (dir, path)
}

/// A `[[records]]` entry for the short record [`setup`] writes.
pub const QUAKE: &str = "[[records]]\nfile = \"quake.txt\"\n";

/// The names of the files in `dir`, sorted.
pub fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}
