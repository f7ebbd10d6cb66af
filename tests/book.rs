//! The README's and the book's examples: the README's ten-line scenario parses and runs, and
//! every scenario or fragment of one (a TOML block) in `docs/src` parses.

use std::path::{Path, PathBuf};

use seismic::scenario::Scenario;

/// The fenced ```toml blocks of a Markdown file.
fn toml_blocks(path: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut blocks = Vec::new();
    let mut current: Option<String> = None;
    for line in text.lines() {
        match (&mut current, line.trim_start()) {
            (None, l) if l.starts_with("```toml") => current = Some(String::new()),
            (Some(_), l) if l.starts_with("```") => blocks.push(current.take().unwrap()),
            (Some(block), _) => {
                block.push_str(line);
                block.push('\n');
            }
            (None, _) => {}
        }
    }
    assert!(current.is_none(), "{}: a ```toml block is not closed", path.display());
    blocks
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn readme_scenario_runs() {
    let blocks = toml_blocks(&repo().join("README.md"));
    assert_eq!(blocks.len(), 1, "the README shows one scenario");
    let lines = blocks[0].lines().filter(|l| !l.trim().is_empty()).count();
    assert!(lines <= 12, "the README's scenario is twelve lines ({lines})");
    let scenario = Scenario::parse(&blocks[0], Path::new("first.toml")).unwrap();
    let report = seismic::app::run(&scenario).unwrap();
    // Den Hartog's fixed points for a pendulum of mass ratio 0.12: f = 1 / (1 + μ).
    assert!((report.absorbers[0].tuning.frequency_ratio - 1.0 / 1.12).abs() < 1e-12);
    let j1 = report.records[0].performance.j1;
    assert!(j1.is_finite() && j1 > 0.0 && j1 < 1.0, "a tuned pendulum lowers the El Centro peak: J1 = {j1}");
}

#[test]
fn book_scenarios_parse() {
    let mut checked = 0;
    for entry in walk(&repo().join("docs/src")) {
        for block in toml_blocks(&entry) {
            // A fragment (a table or two) is completed by a name; the defaults do the rest.
            let first = block.lines().map(str::trim).find(|l| !l.is_empty() && !l.starts_with('#'));
            let text =
                if first.is_some_and(|l| l.starts_with("name")) { block } else { format!("name = \"book\"\n{block}") };
            let scenario = Scenario::parse(&text, &repo().join("scenarios/book.toml"));
            assert!(scenario.is_ok(), "{}: {}\n{text}", entry.display(), scenario.err().unwrap());
            checked += 1;
        }
    }
    assert!(checked > 0, "the book shows no scenario");
}

/// The Markdown files under `dir`.
fn walk(dir: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            files.extend(walk(&p));
        } else if p.extension().is_some_and(|x| x == "md") {
            files.push(p);
        }
    }
    files.sort();
    files
}
