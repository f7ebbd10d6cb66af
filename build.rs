//! Build identity: a hash of the sources and the lock file, so that a sweep's fingerprint
//! changes with any change of the program (a journal or shard of another build is refused).

use sha2::{Digest, Sha256};
use std::path::Path;

fn add(dir: &Path, files: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            add(&p, files);
        } else {
            files.push(p);
        }
    }
}

fn main() {
    let mut files = Vec::new();
    add(Path::new("src"), &mut files);
    add(Path::new("crates/seismic-core/src"), &mut files);
    files.push("Cargo.lock".into());
    files.push("build.rs".into());
    files.sort();
    let mut h = Sha256::new();
    for f in &files {
        h.update(f.to_string_lossy().as_bytes());
        h.update(std::fs::read(f).unwrap_or_default());
    }
    let id: String = h.finalize().iter().take(8).map(|b| format!("{b:02x}")).collect();
    println!("cargo:rustc-env=SEISMIC_BUILD_ID={id}");
    println!("cargo:rerun-if-changed=src");
    println!("cargo:rerun-if-changed=crates/seismic-core/src");
    println!("cargo:rerun-if-changed=Cargo.lock");
    println!("cargo:rerun-if-changed=build.rs");
}
