//! Every fuzz target's seeds (fuzz/corpus/<target>/) through the target's own check
//! (fuzz/checks.rs): each reads or fails cleanly, never panics. The fuzz crate itself (libFuzzer)
//! is only type-checked by CI; this is its seed replay.

#[path = "../fuzz/checks.rs"]
mod checks;

fn replay(target: &str, check: fn(&[u8])) {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus").join(target);
    let mut seeds = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let data = std::fs::read(&path).unwrap();
        let outcome = std::panic::catch_unwind(|| check(&data));
        assert!(outcome.is_ok(), "fuzz target {target} panicked on seed {}", path.display());
        seeds += 1;
    }
    assert!(seeds > 0, "no seeds in {}", dir.display());
}

#[test]
fn at2_seeds() {
    replay("at2", checks::at2);
}

#[test]
fn columns_seeds() {
    replay("columns", checks::columns);
}

#[test]
fn agency_seeds() {
    replay("agency", checks::agency);
}

#[test]
fn scenario_seeds() {
    replay("scenario", checks::scenario);
}
