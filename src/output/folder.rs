//! An output folder owned by one run: an OS advisory lock held from before the work starts to
//! the end, and files committed as one set — every file of a run or, after any failure, the
//! previous run's set, never a mix.
//!
//! A commit stages every file under an exclusive, unpredictable temporary name (the `tempfile`
//! crate: `O_EXCL`, no following of links), syncs it, then writes and syncs a commit record
//! naming the renames; only then are the files renamed into place, the files of the previous
//! set that this one no longer has removed, and the record deleted. A run killed before the
//! record exists leaves temporary files only, which the next run deletes; one killed after it is
//! finished by the next run (the renames replayed). Each command keeps a manifest of the files
//! it wrote, so a rerun with fewer records removes the old ones.

use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

/// Name of the lock file inside an output folder.
pub const LOCK_FILE: &str = ".seismic.lock";
/// Prefix of the temporary files a commit stages.
const TEMP_PREFIX: &str = ".seismic-tmp-";
/// Longest file name written, bytes (NAME_MAX of Linux, macOS and Windows file systems).
const FILE_NAME_LIMIT_BYTES: usize = 255;

/// The commit record of a set being renamed into place.
const COMMIT_FILE: &str = ".seismic-commit.json";

/// The renames of one commit, written before the first of them.
#[derive(Debug, Serialize, Deserialize)]
struct CommitRecord {
    /// Command whose set this is.
    command: String,
    /// (temporary name, final name), both inside the folder.
    renames: Vec<(String, String)>,
    /// Files of the previous set of the same command that this set does not have.
    stale: Vec<String>,
}

/// An output folder, locked for this process until dropped.
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    inputs: Vec<PathBuf>,
    lock: Option<File>,
    /// The folders this run created, deepest last: removed again (when empty) on failure.
    created: Vec<PathBuf>,
    committed: bool,
}

impl OutputDir {
    /// Creates `dir` when needed and takes its lock without waiting; fails at once when another
    /// run holds it. Finishes a commit an interrupted run left half done and deletes stray
    /// temporary files. `inputs` are the files the run reads, which no output may replace.
    pub fn open(dir: &Path, inputs: &[PathBuf]) -> Result<Self> {
        if dir.as_os_str().is_empty() {
            return Err(Error::output_message(dir, "--out is empty"));
        }
        if let Ok(meta) = std::fs::metadata(dir) {
            if !meta.is_dir() {
                return Err(Error::output_message(dir, "--out names a file, not a folder"));
            }
        }
        let mut created: Vec<PathBuf> =
            dir.ancestors().take_while(|a| !a.as_os_str().is_empty() && !a.exists()).map(Path::to_path_buf).collect();
        created.reverse();
        if let Err(e) = std::fs::create_dir_all(dir) {
            remove_created(&created);
            return Err(Error::output_message(dir, format!("cannot create the output folder: {e}")));
        }
        let lock = match take_lock(dir) {
            Ok(l) => l,
            Err(e) => {
                remove_created(&created);
                return Err(e);
            }
        };
        let folder =
            Self { dir: dir.to_path_buf(), inputs: inputs.to_vec(), lock: Some(lock), created, committed: false };
        folder.recover()?;
        Ok(folder)
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// Writes `files` (names inside the folder, with their bytes) as the new set of `command`,
    /// replacing its previous set. Returns the paths written. Refused, writing nothing, when this
    /// thread's job was asked to stop ([`crate::interrupt`]).
    pub fn commit(&mut self, command: &str, files: Vec<(String, Vec<u8>)>) -> Result<Vec<PathBuf>> {
        // Results computed while a stop was asked for may be cut short (a GA's last generation,
        // a spectrum's periods): they are not written.
        crate::interrupt::check()?;
        let mut names: Vec<&str> = files.iter().map(|(n, _)| n.as_str()).collect();
        names.sort_unstable();
        if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
            return Err(Error::output_message(self.dir.join(w[0]), "two outputs of this run have the same name"));
        }
        for (name, _) in &files {
            self.check_destination(name)?;
        }
        let mut staged = Vec::with_capacity(files.len());
        for (name, bytes) in &files {
            let mut tmp = temp_builder().tempfile_in(&self.dir).map_err(|e| Error::output(self.dir.join(name), e))?;
            tmp.write_all(bytes)
                .and_then(|_| tmp.as_file().sync_all())
                .map_err(|e| Error::output(self.dir.join(name), e))?;
            staged.push((tmp.into_temp_path(), name.clone()));
        }
        let previous = self.manifest(command);
        let new: Vec<String> = files.iter().map(|(n, _)| n.clone()).collect();
        let stale = previous.into_iter().filter(|p| !new.contains(p)).collect();
        let renames = staged.iter().map(|(tmp, name)| (file_name(tmp), name.clone())).collect::<Vec<_>>();
        let record = CommitRecord { command: command.to_string(), renames, stale };
        let json = serde_json::to_vec(&record).map_err(|e| Error::output(&self.dir, e))?;
        self.write_small(COMMIT_FILE, &json)?;
        // From here the set is committed: a crash is finished by the next run.
        for (tmp, _) in staged {
            let _ = tmp.keep();
        }
        self.apply(&record)?;
        self.committed = true;
        Ok(new.iter().map(|n| self.dir.join(n)).collect())
    }

    /// Refuses a name no file system takes, and a destination that is a folder or a file this
    /// run reads.
    fn check_destination(&self, name: &str) -> Result<()> {
        let path = self.dir.join(name);
        if name.len() > FILE_NAME_LIMIT_BYTES {
            return Err(Error::output_message(
                &path,
                format!("the file name is {} bytes, above the {FILE_NAME_LIMIT_BYTES} a file system takes", name.len()),
            ));
        }
        let Ok(meta) = std::fs::symlink_metadata(&path) else { return Ok(()) };
        if meta.is_dir() {
            return Err(Error::output_message(
                &path,
                "is a folder: the output file cannot replace it; move it or use another --out",
            ));
        }
        if self.inputs.iter().any(|i| same_file(i, &path)) {
            return Err(Error::output_message(
                &path,
                "is a file this run reads: an output may not replace it; use another --out",
            ));
        }
        Ok(())
    }

    /// Renames a committed set into place, removes its stale files, records its manifest and
    /// deletes the commit record.
    fn apply(&self, record: &CommitRecord) -> Result<()> {
        for (tmp, name) in &record.renames {
            let from = self.dir.join(tmp);
            if from.exists() {
                std::fs::rename(&from, self.dir.join(name)).map_err(|e| Error::output(self.dir.join(name), e))?;
            }
        }
        for name in &record.stale {
            let _ = std::fs::remove_file(self.dir.join(name));
        }
        let manifest: Vec<&str> = record.renames.iter().map(|(_, n)| n.as_str()).collect();
        let json = serde_json::to_vec(&manifest).map_err(|e| Error::output(&self.dir, e))?;
        self.write_small(&manifest_name(&record.command), &json)?;
        std::fs::remove_file(self.dir.join(COMMIT_FILE)).map_err(|e| Error::output(self.dir.join(COMMIT_FILE), e))?;
        sync_dir(&self.dir);
        Ok(())
    }

    /// Finishes a commit left by an interrupted run, then deletes every stray temporary file.
    fn recover(&self) -> Result<()> {
        if let Ok(bytes) = std::fs::read(self.dir.join(COMMIT_FILE)) {
            match serde_json::from_slice::<CommitRecord>(&bytes) {
                Ok(record) => self.apply(&record).map_err(|e| {
                    Error::output_message(
                        self.dir.join(COMMIT_FILE),
                        format!("the last run here stopped while writing its files, and they cannot be put in place ({e}); move the folder aside or use another --out"),
                    )
                })?,
                Err(_) => {
                    let _ = std::fs::remove_file(self.dir.join(COMMIT_FILE));
                }
            }
        }
        let entries = std::fs::read_dir(&self.dir).map_err(|e| Error::output(&self.dir, e))?;
        for entry in entries.flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if name.starts_with(TEMP_PREFIX) || is_legacy_temp(&name) {
                let _ = std::fs::remove_file(entry.path());
            }
        }
        Ok(())
    }

    /// The files the last committed set of `command` holds.
    fn manifest(&self, command: &str) -> Vec<String> {
        std::fs::read(self.dir.join(manifest_name(command)))
            .ok()
            .and_then(|b| serde_json::from_slice(&b).ok())
            .unwrap_or_default()
    }

    /// Writes a small bookkeeping file atomically (exclusive temporary file, sync, rename).
    fn write_small(&self, name: &str, bytes: &[u8]) -> Result<()> {
        let path = self.dir.join(name);
        let mut tmp = temp_builder().tempfile_in(&self.dir).map_err(|e| Error::output(&path, e))?;
        tmp.write_all(bytes).and_then(|_| tmp.as_file().sync_all()).map_err(|e| Error::output(&path, e))?;
        tmp.persist(&path).map_err(|e| Error::output(&path, e.error))?;
        sync_dir(&self.dir);
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        // Unlink while still holding the lock: a run that opened the old file finds it gone
        // after locking it and tries again (see `take_lock`).
        let _ = std::fs::remove_file(self.dir.join(LOCK_FILE));
        drop(self.lock.take());
        if !self.committed {
            remove_created(&self.created);
        }
    }
}

/// Removes the folders of `created` (shallowest first) that are empty, deepest first.
fn remove_created(created: &[PathBuf]) {
    for d in created.iter().rev() {
        let _ = std::fs::remove_dir(d);
    }
}

/// Opens and locks `dir/.seismic.lock`, making sure the locked file is still the one at that
/// path (a run that finished in between may have unlinked it).
fn take_lock(dir: &Path) -> Result<File> {
    let path = dir.join(LOCK_FILE);
    if std::fs::symlink_metadata(&path).is_ok_and(|m| !m.file_type().is_file()) {
        // Only a regular file is a lock: a planted link is removed, never followed.
        std::fs::remove_file(&path)
            .map_err(|e| Error::output_message(&path, format!("cannot remove a non-file at the lock's name: {e}")))?;
    }
    for _ in 0..100 {
        let file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| Error::output_message(&path, format!("cannot create the folder's lock: {e}")))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => {
                return Err(Error::output_message(
                    dir,
                    "another seismic run is writing here; wait for it or use another --out",
                ))
            }
            Err(std::fs::TryLockError::Error(e)) => {
                return Err(Error::output_message(&path, format!("cannot lock: {e}")))
            }
        }
        if same_open_file(&file, &path) {
            return Ok(file);
        }
    }
    Err(Error::output_message(&path, "cannot take the folder's lock"))
}

#[cfg(unix)]
fn same_open_file(file: &File, path: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (file.metadata(), std::fs::metadata(path)) {
        (Ok(a), Ok(b)) => a.dev() == b.dev() && a.ino() == b.ino(),
        _ => false,
    }
}

#[cfg(not(unix))]
fn same_open_file(_file: &File, path: &Path) -> bool {
    path.exists()
}

/// True when `a` and `b` are the same file (through links too).
#[cfg(unix)]
pub fn same_file(a: &Path, b: &Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        _ => false,
    }
}

/// True when `a` and `b` are the same file.
#[cfg(not(unix))]
pub fn same_file(a: &Path, b: &Path) -> bool {
    matches!((a.canonicalize(), b.canonicalize()), (Ok(x), Ok(y)) if x == y)
}

/// Exclusive temporary files, readable like any other output (0644 less the umask).
fn temp_builder() -> tempfile::Builder<'static, 'static> {
    let mut b = tempfile::Builder::new();
    b.prefix(TEMP_PREFIX);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o644));
    }
    b
}

fn manifest_name(command: &str) -> String {
    format!(".seismic-{command}.manifest.json")
}

/// Temporary names of earlier versions: `.NAME.tmp-PID`.
fn is_legacy_temp(name: &str) -> bool {
    name.starts_with('.')
        && name.rsplit_once(".tmp-").is_some_and(|(_, pid)| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
}

fn file_name(path: &Path) -> String {
    path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default()
}

fn sync_dir(dir: &Path) {
    if let Ok(d) = File::open(dir) {
        let _ = d.sync_all();
    }
}
