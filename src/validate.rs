//! The validation report: the project against independent references on the same work — the
//! paper's Table 3, the exact state-transition solution, OpenSees (from the peer's JSON), the
//! Dop853 reference — with Newmark's observed order and the energy balance. Every number is
//! computed here; a row whose difference exceeds its tolerance says so.

use std::path::Path;

use rayon::prelude::*;

use crate::app::{self, RecordResult};
use crate::design::Designer;
use crate::design::TuningName;
use crate::error::{Error, Result};
use crate::model::Equations;
use crate::scenario::{IntegratorName, Scenario};

/// One comparison: a quantity, the project's value, the reference's, and the tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Section of the report.
    pub section: &'static str,
    /// What is compared (with its record or case).
    pub quantity: String,
    /// The project's value.
    pub ours: f64,
    /// The reference's value.
    pub reference: f64,
    /// Largest relative difference accepted (or absolute, for printed digits).
    pub tolerance: f64,
    /// True when the tolerance is on the absolute difference.
    pub absolute: bool,
    /// True for a comparison shown for information, where a difference is expected (the
    /// paper's GA point is not the optimum its GA sought); it does not count as a failure.
    pub informational: bool,
}

impl Check {
    /// The difference the tolerance applies to.
    pub fn difference(&self) -> f64 {
        if self.absolute {
            (self.ours - self.reference).abs()
        } else {
            (self.ours / self.reference - 1.0).abs()
        }
    }

    /// True within tolerance.
    pub fn within(&self) -> bool {
        self.difference() <= self.tolerance
    }

    /// True within tolerance, or informational.
    pub fn passes(&self) -> bool {
        self.informational || self.within()
    }
}

/// Everything the report shows.
#[derive(Debug, Clone)]
pub struct Validation {
    /// Scenario name.
    pub scenario: String,
    /// The comparisons, in report order.
    pub checks: Vec<Check>,
    /// Newmark's error in x2 against Dop853 at 2, 4, 8, 16 steps per record interval (El Centro's first 4 s), m.
    pub convergence_errors_m: Vec<f64>,
    /// Energy balance error of the nonlinear run per record.
    pub energy: Vec<(String, f64)>,
    /// What the checks do not cover of this scenario (its integrator, where not Newmark's).
    pub not_checked: Option<String>,
}

fn check(section: &'static str, quantity: String, ours: f64, reference: f64, tolerance: f64) -> Check {
    Check { section, quantity, ours, reference, tolerance, absolute: false, informational: false }
}

/// Runs the scenario with `integrator` and `pendulum`.
/// Runs the scenario with `integrator` and `pendulum`; the references (exact, Dop853) once, at
/// the starting step, Newmark with the scenario's step control.
fn run_with(s: &Scenario, integrator: IntegratorName, pendulum: Equations) -> Result<Vec<RecordResult>> {
    let mut s = s.clone();
    s.analysis.integrator = integrator;
    s.analysis.equations = pendulum;
    s.analysis.error_estimate &= integrator == IntegratorName::Newmark;
    Ok(app::run(&s)?.records)
}

fn compare_runs(
    section: &'static str,
    ours: &[RecordResult],
    reference: &[RecordResult],
    tolerance: f64,
    out: &mut Vec<Check>,
) {
    for (a, b) in ours.iter().zip(reference) {
        out.push(check(section, format!("{}: J1", a.name), a.performance.j1, b.performance.j1, tolerance));
        out.push(check(
            section,
            format!("{}: peak x2 (m)", a.name),
            a.controlled.response_m(),
            b.controlled.response_m(),
            tolerance,
        ));
        out.push(check(
            section,
            format!("{}: peak x2 uncontrolled (m)", a.name),
            a.uncontrolled.response_m(),
            b.uncontrolled.response_m(),
            tolerance,
        ));
    }
}

/// The paper's Table 3 against the project's designs.
fn table_3(s: &Scenario, out: &mut Vec<Check>) -> Result<()> {
    let a = &s.analysis;
    let designer = Designer::new(&s.building, &s.absorbers, a.gravity_m_s2, a.response_floor, &s.design)?;
    if designer.len() != 2 {
        return Ok(());
    }
    let fp = designer.design(&|_| TuningName::FixedPoints, None)?;
    let printed = [
        ("f1", 0.893, 3),
        ("zeta1", 0.200, 3),
        ("R (m)", 0.059, 3),
        ("c_d1 (N m s)", 0.009, 3),
        ("f2", 0.951, 3),
        ("zeta2", 0.136, 3),
        ("c_d2 (N s/m)", 5.478, 3),
    ];
    let phys = |d: &crate::design::Design, k: usize| {
        let p = d.absorbers[k].absorber.parameters();
        [p[0].value, p[1].value]
    };
    let ours = [
        fp.absorbers[0].tuning.frequency_ratio,
        fp.absorbers[0].tuning.damping_ratio,
        phys(&fp, 0)[0],
        phys(&fp, 0)[1],
        fp.absorbers[1].tuning.frequency_ratio,
        fp.absorbers[1].tuning.damping_ratio,
        phys(&fp, 1)[1],
    ];
    for ((name, value, digits), v) in printed.iter().zip(ours) {
        let half = 0.5 * 10f64.powi(-digits);
        out.push(Check {
            section: "Paper Table 3, fixed points (to the printed digits)",
            quantity: name.to_string(),
            ours: v,
            reference: *value,
            tolerance: half + 1e-12,
            absolute: true,
            informational: false,
        });
    }
    // k_d2 is known only as well as the printed M_2^2 = 10.80 kg (± 0.005 kg).
    out.push(Check {
        section: "Paper Table 3, fixed points (to the printed digits)",
        quantity: "k_d2 (N/m), ± the printed M_2^2's precision".into(),
        ours: phys(&fp, 1)[0],
        reference: 720.3,
        tolerance: 720.3 * 0.005 / 10.80,
        absolute: true,
        informational: false,
    });
    let ga = designer.design(&|_| TuningName::Ga, None)?;
    let paper_ga = designer.cost_of(&app::PAPER_GA_TUNINGS);
    let section = "Paper Table 3, GA column against the project's GA (same method and bounds; shown for information: \
                   the paper's point is not the optimum of its cost, ours costs less)";
    let ga_ours = [
        ga.absorbers[0].tuning.frequency_ratio,
        ga.absorbers[0].tuning.damping_ratio,
        phys(&ga, 0)[0],
        phys(&ga, 0)[1],
        ga.absorbers[1].tuning.frequency_ratio,
        ga.absorbers[1].tuning.damping_ratio,
        phys(&ga, 1)[0],
        phys(&ga, 1)[1],
    ];
    let ga_printed = [
        ("f1", 0.854, 3),
        ("zeta1", 0.200, 3),
        ("R (m)", 0.065, 3),
        ("c_d1 (N m s)", 0.010, 3),
        ("f2", 0.899, 3),
        ("zeta2", 0.200, 3),
        ("k_d2 (N/m)", 642.5, 1),
        ("c_d2 (N s/m)", 7.591, 3),
    ];
    for ((name, value, digits), v) in ga_printed.iter().zip(ga_ours) {
        let tolerance = 0.5 * 10f64.powi(-digits);
        out.push(Check {
            section,
            quantity: name.to_string(),
            ours: v,
            reference: *value,
            tolerance,
            absolute: true,
            informational: true,
        });
    }
    let quantity = "cost, Eq. 16 (ours against the paper's point)".to_string();
    out.push(Check {
        section,
        quantity,
        ours: ga.cost,
        reference: paper_ga,
        tolerance: 0.0,
        absolute: false,
        informational: true,
    });
    Ok(())
}

/// Newmark's error in x2 against the library's Dop853 at tight tolerance, El Centro's first 4 s.
fn convergence(s: &Scenario) -> Result<Vec<f64>> {
    let a = &s.analysis;
    let designer = Designer::new(&s.building, &s.absorbers, a.gravity_m_s2, a.response_floor, &s.design)?;
    let absorbers = designer.design(&|i| s.absorbers[i].tuning, None)?.absorbers.iter().map(|d| d.absorber).collect();
    let model = crate::model::Structure::new(&s.building, absorbers, Equations::Nonlinear, a.gravity_m_s2)?;
    let full = app::load_records(s)?.remove(0);
    let n = full.samples_m_s2().len().min(401);
    let ground = crate::record::GroundMotion::new("first 4 s", full.dt_s(), full.samples_m_s2()[..n].to_vec())?;
    #[derive(Default)]
    struct X2(Vec<f64>);
    impl crate::solver::Recorder for X2 {
        fn commit(&mut self, _t: f64, _a: f64, st: crate::model::StateRef) {
            self.0.push(st.q[1]);
        }
    }
    let mut reference = X2::default();
    let tight = crate::solver::dopri::DopriSettings { rtol: 1e-12, atol: 1e-15 };
    crate::solver::dopri::integrate(&model, &ground, 1, &tight, &mut reference)?;
    [2usize, 4, 8, 16]
        .par_iter()
        .map(|&k| {
            let mut rec = X2::default();
            crate::solver::Newmark::new(a.newmark).integrate(&mut model.clone(), &ground, k, &mut rec)?;
            Ok(rec.0.iter().step_by(k).zip(&reference.0).map(|(x, r)| (x - r).abs()).fold(0.0, f64::max))
        })
        .collect()
}

/// Computes the whole report. `peer` is the JSON that `peer/opensees_linear.py --json` writes.
pub fn validate(s: &Scenario, peer: Option<&Path>) -> Result<Validation> {
    validate_inner(s, peer).map_err(|e| app::in_scenario(s, e))
}

fn validate_inner(s: &Scenario, peer: Option<&Path>) -> Result<Validation> {
    let mut checks = Vec::new();
    let paper = app::is_paper_case(s);
    if paper {
        table_3(s, &mut checks)?;
    }
    if peer.is_some() && !paper {
        return Err(Error::Scenario {
            path: s.path.clone(),
            message: "--peer: the OpenSees peer models the paper's case only (its building and two absorbers)".into(),
        });
    }
    let linear = run_with(s, IntegratorName::Newmark, Equations::Linear)?;
    let exact = run_with(s, IntegratorName::Exact, Equations::Linear)?;
    compare_runs(
        "Linear path: Newmark (default step control) against the exact state-transition solution",
        &linear,
        &exact,
        1e-3,
        &mut checks,
    );
    if let Some(path) = peer {
        let text =
            crate::input::read_text(path, crate::input::MAX_INPUT_BYTES).map_err(|e| Error::input(path, "", e))?;
        let json: serde_json::Value = serde_json::from_str(&text).map_err(|e| Error::input(path, "", e))?;
        // The peer steps at the starting step (1/200 of the shortest period), once: so does ours here.
        let mut single = s.clone();
        single.analysis.error_estimate = false;
        let single = run_with(&single, IntegratorName::Newmark, Equations::Linear)?;
        for r in &single {
            if let Some(p) = json.get(&r.name) {
                let get = |k: &str| p.get(k).and_then(|v| v.as_f64()).unwrap_or(f64::NAN);
                let section = "Linear path: against OpenSees (OpenSeesPy: zero-length springs and dashpots, Newmark 0.5/0.25, the same step: 1/200 of the shortest period, one run)";
                checks.push(check(section, format!("{}: J1", r.name), r.performance.j1, get("J1"), 1e-5));
                checks.push(check(
                    section,
                    format!("{}: peak x2 (m)", r.name),
                    r.controlled.response_m(),
                    get("peak_x2_m"),
                    1e-5,
                ));
                checks.push(check(
                    section,
                    format!("{}: peak x2 uncontrolled (m)", r.name),
                    r.uncontrolled.response_m(),
                    get("peak_x2_uncontrolled_m"),
                    1e-5,
                ));
            }
        }
    }
    let nonlinear = run_with(s, IntegratorName::Newmark, Equations::Nonlinear)?;
    let dopri = run_with(s, IntegratorName::Dopri, Equations::Nonlinear)?;
    compare_runs(
        "Nonlinear path: Newmark (default step control) against Dop853 (rtol 1e-10)",
        &nonlinear,
        &dopri,
        1e-3,
        &mut checks,
    );
    let mut halved = s.clone();
    halved.analysis.step_s = Some(nonlinear[0].step_s / 2.0);
    for (a, b) in nonlinear.iter().zip(run_with(&halved, IntegratorName::Newmark, Equations::Nonlinear)?) {
        checks.push(check(
            "Default step control: J1 against J1 at half the step it settled on (nonlinear)",
            a.name.clone(),
            a.performance.j1,
            b.performance.j1,
            1e-3,
        ));
    }
    let energy = nonlinear.iter().map(|r| (r.name.clone(), r.energy_balance_error)).collect();
    let not_checked = (s.analysis.integrator != IntegratorName::Newmark).then(|| {
        format!(
            "the scenario's integrator is {}; these checks run the Newmark path (and its references); HHT-α and generalised-α are checked by tests/devices.rs",
            s.analysis.integrator.label()
        )
    });
    Ok(Validation { scenario: s.name.clone(), checks, convergence_errors_m: convergence(s)?, energy, not_checked })
}

/// `N checks, F outside their tolerance; I more rows shown for information`, as the report says.
pub fn tally(v: &Validation) -> String {
    let failing = v.checks.iter().filter(|c| !c.passes()).count();
    let informational = v.checks.iter().filter(|c| c.informational).count();
    format!(
        "{} checks, {failing} outside their tolerance; {informational} more rows shown for information.",
        v.checks.len() - informational
    )
}

/// The report as Markdown.
pub fn markdown(v: &Validation, command: &str) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let _ = writeln!(s, "# Validation report\n\nWritten by `{command}` from scenario `{}`; every number below is computed by that command, none typed by hand.", v.scenario);
    let largest =
        |section: &str| v.checks.iter().filter(|c| c.section == section).map(Check::difference).fold(0.0, f64::max);
    if let Some(note) = &v.not_checked {
        let _ = writeln!(s, "\nNot checked here: {note}.");
    }
    let _ = writeln!(s, "\n{}\n", tally(v));
    let mut section = "";
    for c in &v.checks {
        if c.section != section {
            section = c.section;
            let _ = writeln!(
                s,
                "\n## {section}\n\nLargest difference: {:.2e} ({}).\n",
                largest(section),
                if c.absolute { "absolute" } else { "relative" }
            );
            let _ = writeln!(
                s,
                "| quantity | seismic | reference | difference | tolerance | status |\n|---|---|---|---|---|---|"
            );
        }
        let status = match (c.within(), c.informational) {
            (true, _) => "ok",
            (false, true) => "differs (for information)",
            (false, false) => "**DISAGREES**",
        };
        let _ = writeln!(
            s,
            "| {} | {:.8} | {:.8} | {:.2e} | {:.1e} | {status} |",
            c.quantity,
            c.ours,
            c.reference,
            c.difference(),
            c.tolerance
        );
    }
    let _ = writeln!(
        s,
        "\n## Newmark's observed order (nonlinear model, El Centro's first 4 s, against Dop853 at rtol 1e-12)\n"
    );
    let _ = writeln!(s, "| steps per record interval | max \\|x2 error\\| (m) | observed order |\n|---|---|---|");
    for (i, e) in v.convergence_errors_m.iter().enumerate() {
        let order = if i == 0 { "-".to_string() } else { format!("{:.3}", (v.convergence_errors_m[i - 1] / e).log2()) };
        let _ = writeln!(s, "| {} | {e:.3e} | {order} |", 2usize << i);
    }
    let _ = writeln!(s, "\n## Energy balance (nonlinear runs, default step control)\n\n| record | max \\|E_in − (T + V + E_d)\\| / max energy |\n|---|---|");
    for (name, e) in &v.energy {
        let _ = writeln!(s, "| {name} | {e:.2e} |");
    }
    s
}
