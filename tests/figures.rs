//! Figures and report pages, checked for their structure (titles, axis labels, legend entries,
//! reference lines, markers), not just for existing; and the report opened in headless
//! Chromium where it is installed.
//!
//! (Each command's report page is `report_<command>.html`.)

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use seismic::output::figure::{self, Axis, Figure, HeatMap, Line, Mark, Markers, Panel, Plot};

fn seismic(args: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_seismic")).args(args).output().unwrap();
    assert!(out.status.success(), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
}

/// The text of every `<text>` element of an SVG document, entities decoded.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let body = &t[t.find('>')? + 1..t.find("</text>")?];
            Some(body.trim().replace("&lt;", "<").replace("&gt;", ">").replace("&quot;", "\"").replace("&amp;", "&"))
        })
        .collect()
}

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Asserts that `svg` has a text element equal to each of `wanted`.
fn assert_texts(svg: &str, wanted: &[&str]) {
    let t = texts(svg);
    for w in wanted {
        assert!(t.iter().any(|x| x == w), "no text {w:?} among {t:?}");
    }
}

/// The numbers among the text elements (tick labels).
fn tick_values(svg: &str) -> Vec<f64> {
    texts(svg).iter().filter_map(|t| t.parse::<f64>().ok()).collect()
}

/// Decodes a PNG: (width, height, RGB pixels).
fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb, "{}", path.display());
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// The PNG beside `svg_name` has the SVG's size and text drawn in its title band (the
/// embedded font renders).
fn assert_png_matches(dir: &Path, svg_name: &str) {
    let svg = read(dir, svg_name);
    let width: u32 = svg.split("width=\"").nth(1).and_then(|w| w.split('"').next()).unwrap().parse().unwrap();
    let height: u32 = svg.split("height=\"").nth(1).and_then(|w| w.split('"').next()).unwrap().parse().unwrap();
    let (w, h, pixels) = decode_png(&dir.join(svg_name.replace(".svg", ".png")));
    assert_eq!((w, h), (width, height), "{svg_name}");
    let band = &pixels[..(w * 30 * 3) as usize];
    let dark = band.chunks(3).filter(|p| p.iter().all(|&c| c < 100)).count();
    assert!(dark > 200, "{svg_name}: {dark} dark pixels in the title band: the title was not drawn");
}

fn out_dir(name: &str) -> common::Scratch {
    let dir = common::scratch(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn run_draws_the_normalised_displacement_strokes_and_accelerations() {
    let dir = out_dir("figures_run");
    seismic(&["run", "scenarios/kobe.toml", "--out", dir.to_str().unwrap()]);
    let summary: serde_json::Value = serde_json::from_str(&read(&dir, "summary.json")).unwrap();
    let j1 = summary["records"][0]["J1"].as_f64().unwrap();
    let svg = read(&dir, "kobe_x2_normalised.svg");
    assert_texts(
        &svg,
        &[
            &format!("Floor 2 displacement normalised by its peak without absorbers (J1 = {j1:.4})"),
            "Hyogo-ken Nanbu (Kobe) 1995, JMA Kobe, N-S, scale 1",
            "time t (s)",
            "x₂ / max|x₂| without absorbers (-)",
            "without absorbers",
            "with absorbers",
            "peak without absorbers",
        ],
    );
    // Normalised by the bare peak, the curves reach ±1 and J1 = 1.04: the vertical axis is
    // fitted to them (ticks at ±1, none beyond 1 below the time axis' 5 s).
    let ticks = tick_values(&svg);
    assert!(ticks.contains(&-1.0) && ticks.contains(&1.0), "{ticks:?}");
    assert!(!ticks.iter().any(|t| *t > 1.0 && *t < 5.0), "{ticks:?}");
    assert_texts(&read(&dir, "kobe_absorbers.svg"), &["#1 pendulum: angle θ (deg)", "#2 spring-mass: stroke (m)"]);
    assert_texts(&read(&dir, "kobe_floor_accelerations.svg"), &["a₁ absolute (m/s²)", "a₂ absolute (m/s²)"]);
    for name in ["kobe_x2_normalised.svg", "kobe_absorbers.svg", "kobe_floor_accelerations.svg"] {
        assert_png_matches(&dir, name);
        // Nothing that ImageMagick's SVG renderer drops: no rotated text, no dy offsets.
        let svg = read(&dir, name);
        assert!(!svg.contains("rotate(") && !svg.contains(" dy="), "{name}");
    }
    // The page shows the run's warnings, which the CLI prints on stderr.
    let page = read(&dir, "report_run.html");
    let warnings = summary["records"][0]["warnings"].as_array().unwrap();
    assert!(!warnings.is_empty() && page.contains("<h2>Warnings</h2>"));
    for w in warnings {
        let w = w.as_str().unwrap().replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
        assert!(page.contains(&format!("kobe: {w}")), "{w}");
    }
}

#[test]
fn frf_figures_mark_the_natural_frequencies_and_hold_the_other_ratio() {
    let dir = out_dir("figures_frf");
    seismic(&["frf", "scenarios/kobe.toml", "--out", dir.to_str().unwrap()]);
    // The bare building's frequencies, from the closed-form two-storey eigenproblem.
    let (w, _) = common::two_storey_modes();
    let f: Vec<f64> = w.iter().map(|w| w / std::f64::consts::TAU).collect();
    let svg = read(&dir, "frf.svg");
    assert_texts(
        &svg,
        &[
            "Floor 2 amplitude ratio of the small-angle model",
            "the bare building and each design",
            "frequency f (Hz)",
            "amplitude ratio: absolute floor 2 / ground displacement (-)",
            "bare building",
            "fixed-points",
            "nishihara-asami",
            &format!("f₁ = {:.3} Hz", f[0]),
            &format!("f₂ = {:.3} Hz", f[1]),
        ],
    );
    // The default log amplitude axis has decade ticks below 1.
    assert!(tick_values(&svg).contains(&0.1), "{:?}", tick_values(&svg));
    let family = read(&dir, "frf_mu1_fixed-points.svg");
    assert_texts(
        &family,
        &["Floor 2 amplitude ratio as μ₁ varies, fixed-points design, μ₂ = 0.052 held", "μ₁ = 0.1200"],
    );
    let ga = read(&dir, "ga_history_mu1.svg");
    assert_texts(
        &ga,
        &[
            "μ₁ = 0.1200",
            "best cost: weighted peak amplitude ratio (-)",
            "population mean cost: weighted peak amplitude ratio (-)",
            "generation (-)",
        ],
    );
    // Integer generations are labelled as integers.
    assert!(texts(&ga).iter().any(|t| t == "50") && !texts(&ga).iter().any(|t| t == "50.0"));
    assert_png_matches(&dir, "frf.svg");

    // frf_amplitude = "linear": no decade ticks, the axis starts near zero.
    let text = std::fs::read_to_string("scenarios/kobe.toml").unwrap() + "\n[design]\nfrf_amplitude = \"linear\"\n";
    let scenario = dir.join("linear.toml");
    std::fs::write(&scenario, text).unwrap();
    seismic(&["frf", scenario.to_str().unwrap(), "--out", dir.join("linear").to_str().unwrap()]);
    let ticks = tick_values(&read(&dir.join("linear"), "frf.svg"));
    assert!(!ticks.contains(&0.1) && ticks.iter().any(|&t| t >= 20.0), "{ticks:?}");
}

#[test]
fn sweep_figures_have_markers_the_no_change_line_and_a_centred_colour_scale() {
    let dir = out_dir("figures_sweep");
    let base = std::fs::read_to_string("scenarios/kobe.toml").unwrap();
    let lines = dir.join("lines.toml");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(&lines, format!("{base}\n[sweep]\nmu1 = [0.36, 0.12, 0.48, 0.24]\ndesigns = [\"fixed-points\"]\n"))
        .unwrap();
    seismic(&["sweep", lines.to_str().unwrap(), "--out", dir.join("lines").to_str().unwrap()]);
    let svg = read(&dir.join("lines"), "j1_mu1_kobe.svg");
    assert_texts(
        &svg,
        &[
            "J1 against μ₁ (μ₂ = 0.052 held)",
            "Hyogo-ken Nanbu (Kobe) 1995, JMA Kobe, N-S, scale 1",
            "mass ratio μ₁ (-)",
            "J1 = max|x₂| / max|x₂| without absorbers (-)",
            "fixed-points design",
            "J1 = 1: no reduction",
        ],
    );
    // One marker per point (and one in the legend), joined in order of μ₁ whatever the order
    // the scenario lists them in.
    assert_eq!(svg.matches("<circle").count(), 4 + 1);
    let cx: Vec<f64> = svg
        .split("<circle")
        .skip(1)
        .take(4)
        .map(|c| c.split("cx=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap())
        .collect();
    assert!(cx.windows(2).all(|w| w[0] < w[1]), "{cx:?}");
    // The J1 axis is fitted to the data and J1 = 1, not forced from 0.
    let table = read(&dir.join("lines"), "j1_table.csv");
    let j1: Vec<f64> = table.lines().skip(1).map(|l| l.split(',').nth(7).unwrap().parse().unwrap()).collect();
    let low = j1.iter().copied().fold(1.0, f64::min);
    let ticks: Vec<f64> = tick_values(&svg).into_iter().filter(|t| *t > 0.6 || *t == 0.0).collect();
    assert!(!ticks.contains(&0.0) && ticks.iter().all(|t| *t > low - 0.2), "{ticks:?} for J1 {j1:?}");

    let grid = dir.join("grid.toml");
    std::fs::write(
        &grid,
        format!("{base}\n[sweep]\nmu1 = [0.12, 0.3, 0.48]\nmu2 = [0.052, 0.13, 0.208]\nmode = \"grid\"\ndesigns = [\"fixed-points\"]\n"),
    )
    .unwrap();
    seismic(&["sweep", grid.to_str().unwrap(), "--out", dir.join("grid").to_str().unwrap()]);
    let heat = read(&dir.join("grid"), "j1_heatmap_kobe_fixed-points.svg");
    assert_texts(
        &heat,
        &[
            "J1 over μ₁ × μ₂, fixed-points design (white: J1 = 1)",
            "Hyogo-ken Nanbu (Kobe) 1995, JMA Kobe, N-S, scale 1",
            "mass ratio μ₂ (-)",
            "mass ratio μ₁ (-)",
            "J1 (-)",
        ],
    );
    assert_png_matches(&dir.join("grid"), "j1_heatmap_kobe_fixed-points.svg");
}

#[test]
fn a_one_absorber_sweep_with_failed_points_says_so() {
    // At 1e8 times El Centro the building passes the divergence limit: those points fail.
    let dir = out_dir("figures_one_absorber");
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = dir.join("one.toml");
    std::fs::write(
        &scenario,
        "name = \"one\"\n[[absorbers]]\nkind = \"pendulum\"\nfloor = 2\nmode = 1\nmass_ratio = 0.12\n\
         [[records]]\nfile = \"elcentro\"\n[sweep]\nmu1 = [0.2, 0.12]\ndesigns = [\"fixed-points\"]\nscales = [1.0, 1e8]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let run = Command::new(env!("CARGO_BIN_EXE_seismic"))
        .args(["sweep", scenario.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!run.status.success(), "failed rows fail the sweep");
    let failed = read(&out, "j1_mu1_elcentro_scale100000000.svg");
    assert_texts(&failed, &["J1 against μ₁; 2 failed point(s) not drawn (status column of j1_table.csv)"]);
    assert_eq!(failed.matches("<circle").count(), 1, "only the legend's marker");
    let fine = read(&out, "j1_mu1_elcentro_scale1.svg");
    assert_texts(&fine, &["J1 against μ₁"]);
    assert_eq!(fine.matches("<circle").count(), 2 + 1);
    // The pivot's header has as many fields as its rows.
    let pivot = read(&out, "j1_pivot_elcentro_fixed-points_scale1.csv");
    let widths: Vec<usize> = pivot.lines().map(|l| l.split(',').count()).collect();
    assert!(widths.len() == 3 && widths.iter().all(|w| *w == 2), "{pivot}");
    assert!(pivot.starts_with("mu1\\mu2,J1\n"), "{pivot}");
}

#[test]
fn report_links_are_percent_encoded() {
    let files = vec![("quake#1 50%.csv".to_string(), b"t\n".to_vec())];
    let page = String::from_utf8(seismic::output::report_html("run", "s", "", &[], &files)).unwrap();
    assert!(page.contains("<a href=\"quake%231%2050%25.csv\">quake#1 50%.csv</a>"), "{page}");
}

#[test]
fn the_colour_scale_is_white_at_its_centre_and_the_cells_follow_it() {
    // White exactly at J1 = 1 whatever the data's midpoint; saturated blue and red at the ends.
    assert_eq!(figure::diverging(1.0, 1.0, 0.4), plotters::style::RGBColor(255, 255, 255));
    assert_eq!(figure::diverging(0.6, 1.0, 0.4), plotters::style::RGBColor(33, 102, 172));
    assert_eq!(figure::diverging(1.4, 1.0, 0.4), plotters::style::RGBColor(178, 24, 43));
    let heat = HeatMap {
        title: "t".into(),
        x_label: "x".into(),
        y_label: "y".into(),
        x: vec![1.0, 2.0],
        y: vec![1.0],
        cells: vec![vec![Some(0.6), Some(1.0)]],
        centre: 1.0,
        value_label: "J1 (-)".into(),
    };
    let svg = figure::svg(&Plot::Heat(heat), "heat").unwrap();
    // The data run from 0.6 to 1.0 (midpoint 0.8): the cell at 1.0 is white, the one at 0.6
    // saturated blue.
    let fills: Vec<&str> =
        svg.split("<rect").skip(1).filter_map(|r| r.split("fill=\"").nth(1)?.split('"').next()).collect();
    assert!(fills.iter().filter(|f| **f == "#FFFFFF").count() >= 2, "{fills:?}");
    assert!(fills.contains(&"#2166AC"), "{fills:?}");
    // The colour bar has at least five labelled ticks.
    assert!(tick_values(&svg).len() >= 5 + 2, "{:?}", texts(&svg));
}

#[test]
fn legends_sit_beside_the_plot_not_over_the_data() {
    let line = |i: usize| Line {
        name: format!("curve {i}"),
        x: vec![0.0, 1.0, 2.0],
        y: vec![i as f64, i as f64 + 1.0, i as f64],
        markers: Markers::All,
    };
    let panel = Panel {
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        lines: (0..9).map(line).collect(),
        marks: vec![Mark { axis: Axis::X, at: 1.5, label: "mark".into() }],
        ..Panel::default()
    };
    let svg = figure::svg(&Plot::Lines(Figure { title: "title".into(), panels: vec![panel] }), "lines").unwrap();
    assert_texts(&svg, &["title", "x (m)", "y (m)", "mark", "curve 0", "curve 8"]);
    // Every legend entry lies right of the plotting area (x beyond the axes' right end).
    let legend_x: Vec<f64> = svg
        .split("<text")
        .skip(1)
        .filter(|t| t.contains("curve "))
        .map(|t| t.split("x=\"").nth(1).unwrap().split('"').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(legend_x.len(), 9);
    assert!(legend_x.iter().all(|&x| x > 960.0 - 230.0), "{legend_x:?}");
}

/// The data URIs of a report page's images, decoded.
fn embedded_images(html: &str) -> Vec<Vec<u8>> {
    use base64::Engine;
    html.split("src=\"data:image/svg+xml;base64,")
        .skip(1)
        .map(|s| base64::engine::general_purpose::STANDARD.decode(s.split('"').next().unwrap()).unwrap())
        .collect()
}

#[test]
fn every_output_folder_has_a_self_contained_report() {
    let dir = out_dir("figures_reports");
    let lines = dir.join("lines.toml");
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string("scenarios/elcentro.toml").unwrap();
    std::fs::write(&lines, format!("{base}\n[sweep]\nmu1 = [0.12, 0.24]\ndesigns = [\"fixed-points\"]\n")).unwrap();
    let s = lines.to_str().unwrap();
    for command in ["run", "design", "frf", "sweep", "spectrum"] {
        let out = dir.join(command);
        seismic(&[command, s, "--out", out.to_str().unwrap()]);
        let html = read(&out, &format!("report_{command}.html"));
        assert!(html.starts_with("<!DOCTYPE html>") && html.contains(&format!("seismic {command}: elcentro")));
        assert!(!html.contains("<script") && !html.contains("http://") && !html.contains("https://"), "{command}");
        let mut svgs: Vec<String> = std::fs::read_dir(&out)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".svg"))
            .collect();
        svgs.sort();
        assert!(!svgs.is_empty(), "{command} drew nothing");
        let images = embedded_images(&html);
        assert_eq!(images.len(), svgs.len(), "{command}");
        // Every figure of the folder is in the page, byte for byte.
        for name in &svgs {
            let bytes = std::fs::read(out.join(name)).unwrap();
            assert!(images.contains(&bytes), "{command}: {name} is not in its report page");
        }
    }
}

fn chromium() -> Option<&'static str> {
    ["chromium", "chromium-browser", "google-chrome"]
        .into_iter()
        .find(|b| Command::new(b).arg("--version").output().is_ok_and(|o| o.status.success()))
}

/// Opens `page` in headless Chromium: (the title the page ends with, console lines).
fn open_in_chromium(browser: &str, page: &Path) -> (String, Vec<String>) {
    let out = Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--allow-file-access-from-files",
            "--enable-logging=stderr",
            "--v=0",
            "--virtual-time-budget=10000",
            "--dump-dom",
        ])
        .arg(format!("file://{}", page.canonicalize().unwrap().display()))
        .output()
        .unwrap();
    let dom = String::from_utf8_lossy(&out.stdout);
    let title = dom.split("<title>").nth(1).and_then(|t| t.split("</title>").next()).unwrap_or("").to_string();
    let console =
        String::from_utf8_lossy(&out.stderr).lines().filter(|l| l.contains(":CONSOLE")).map(String::from).collect();
    (title, console)
}

/// A page that loads `target` in a frame and titles itself with its image count and how many
/// failed to load.
fn image_probe(dir: &Path, target: &str) -> PathBuf {
    let probe = dir.join(format!("probe_{target}"));
    std::fs::write(
        &probe,
        format!(
            "<!DOCTYPE html><html><head><title>pending</title></head><body><iframe id=\"f\" src=\"{target}\"></iframe>\
             <script>document.getElementById('f').addEventListener('load', () => {{\
             const imgs = Array.from(document.getElementById('f').contentDocument.images);\
             const broken = imgs.filter(i => !(i.complete && i.naturalWidth > 0)).length;\
             document.title = 'images ' + imgs.length + ' broken ' + broken; }});</script></body></html>"
        ),
    )
    .unwrap();
    probe
}

#[test]
fn the_report_opens_in_chromium_with_every_image_and_no_console_error() {
    let Some(browser) = chromium() else {
        eprintln!("skipped: no chromium on PATH (.ci/run installs Debian's chromium)");
        return;
    };
    let dir = out_dir("figures_chromium");
    seismic(&["run", "scenarios/kobe.toml", "--out", dir.to_str().unwrap()]);
    // The probe itself: a page with a missing image and a console error is caught.
    std::fs::write(
        dir.join("bad.html"),
        "<html><body><img src=\"missing.png\"><script>console.error('boom')</script></body></html>",
    )
    .unwrap();
    let (title, console) = open_in_chromium(browser, &image_probe(&dir, "bad.html"));
    assert_eq!(title, "images 1 broken 1");
    let (_, console_bad) = open_in_chromium(browser, &dir.join("bad.html"));
    assert!(console_bad.iter().any(|l| l.contains("boom")), "{console_bad:?} {console:?}");
    // The report: three figures, all loaded, nothing on the console.
    let (title, _) = open_in_chromium(browser, &image_probe(&dir, "report_run.html"));
    assert_eq!(title, "images 3 broken 0");
    let (_, console) = open_in_chromium(browser, &dir.join("report_run.html"));
    assert!(console.is_empty(), "{console:?}");
}
