//! Figures as SVG and PNG, drawn by plotters (its SVG and bitmap backends) with the DejaVu Sans
//! font embedded (the `dejavu` crate), so that a PNG looks the same on every machine and no
//! system font library is needed. A figure is data ([`Figure`], [`HeatMap`]); the output
//! modules build them, [`files`] renders both formats.
//!
//! Colours are Okabe and Ito's colour-blind-safe palette, with line dashes and marker shapes
//! that also tell the curves apart in grey; legends sit beside the plot, never over the data;
//! the heat map's blue-white-red scale is white at its `centre` (J1 = 1: no change).

use plotters::coord::combinators::LogCoord;
use plotters::coord::ranged1d::ValueFormatter;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;

use crate::error::{Error, Result};

/// A figure of one or more panels stacked vertically, sharing a title.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// What, under which record and scale, with what held fixed.
    pub title: String,
    /// The panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// One set of axes.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// Horizontal axis label, with its unit.
    pub x_label: String,
    /// Vertical axis label, with its unit.
    pub y_label: String,
    /// Logarithmic horizontal axis.
    pub x_log: bool,
    /// Logarithmic vertical axis.
    pub y_log: bool,
    /// The curves.
    pub lines: Vec<Line>,
    /// Reference lines.
    pub marks: Vec<Mark>,
}

/// One curve (non-finite points break it).
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Legend entry.
    pub name: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Where its points are marked.
    pub markers: Markers,
}

/// Where a curve's points are marked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Markers {
    /// A continuous curve: no markers.
    None,
    /// Discrete points: every point.
    All,
    /// A dense curve: about this many markers along it, to tell overlapping curves apart.
    Spread(usize),
}

/// Which axis a reference line crosses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Axis {
    /// A vertical line at an abscissa.
    X,
    /// A horizontal line at an ordinate.
    Y,
}

/// A reference line (J1 = 1, a natural frequency), labelled on the plot.
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// The axis whose value it marks.
    pub axis: Axis,
    /// The value.
    pub at: f64,
    /// Its label.
    pub label: String,
}

/// Values over a grid, coloured on a diverging scale centred at `centre`.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// Title.
    pub title: String,
    /// Horizontal axis label.
    pub x_label: String,
    /// Vertical axis label.
    pub y_label: String,
    /// Column abscissae (ascending).
    pub x: Vec<f64>,
    /// Row ordinates (ascending).
    pub y: Vec<f64>,
    /// `cells[row][column]`; None where there is no value.
    pub cells: Vec<Vec<Option<f64>>>,
    /// The value drawn white.
    pub centre: f64,
    /// The colour bar's label, with its unit.
    pub value_label: String,
}

/// A figure of either kind.
#[derive(Debug, Clone, PartialEq)]
pub enum Plot {
    /// Curves on panels.
    Lines(Figure),
    /// A heat map with its colour bar.
    Heat(HeatMap),
}

/// Okabe and Ito's palette, without its yellow (too light on white); black is kept for the
/// reference curve.
const PALETTE: [RGBColor; 7] = [
    RGBColor(0, 0, 0),
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(230, 159, 0),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
];
const GREY: RGBColor = RGBColor(110, 110, 110);
const WIDTH_PX: u32 = 960;
const PANEL_PX: u32 = 420;
const LEGEND_PX: u32 = 230;
/// The font: DejaVu Sans, embedded for PNGs, named first in SVGs (where a renderer's default
/// sans-serif may lack the subscript digits).
const FONT: &str = "DejaVu Sans, sans-serif";

/// `n` in Unicode subscript digits (μ₁, x₂).
pub fn subscript(n: usize) -> String {
    n.to_string().chars().map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c)).collect()
}

/// The SVG and PNG files of `plot`: `<stem>.svg` and `<stem>.png`.
pub fn files(stem: &str, plot: &Plot) -> Result<Vec<(String, Vec<u8>)>> {
    Ok(vec![(format!("{stem}.svg"), svg(plot, stem)?.into_bytes()), (format!("{stem}.png"), png(plot, stem)?)])
}

/// The figure's pixel size.
fn size(plot: &Plot) -> (u32, u32) {
    match plot {
        Plot::Lines(f) => (WIDTH_PX, 70 + PANEL_PX * f.panels.len().max(1) as u32),
        Plot::Heat(_) => (WIDTH_PX, 640),
    }
}

/// `plot` as an SVG document; `name` names it in errors.
pub fn svg(plot: &Plot, name: &str) -> Result<String> {
    register_fonts();
    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size(plot)).into_drawing_area();
        draw(&root, plot, 2).map_err(|e| Error::output_message(format!("{name}.svg"), format!("cannot draw: {e}")))?;
        root.present().map_err(|e| Error::output_message(format!("{name}.svg"), format!("cannot draw: {e}")))?;
    }
    Ok(without_dy(&text))
}

/// `svg` with each text's `dy` (`…em`, `…ex`) folded into its `y`: plotters places aligned text by
/// `dy`, which ImageMagick's SVG renderer ignores (its titles would sit half outside the
/// image). No crate rewrites SVG attributes this narrowly; the texts are plotters' own.
fn without_dy(svg: &str) -> String {
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(at) = rest.find("<text ") {
        out.push_str(&rest[..at]);
        let end = rest[at..].find('>').map_or(rest.len(), |e| at + e + 1);
        out.push_str(&folded(&rest[at..end]));
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

/// One `<text …>` tag with its `dy` (em or ex) folded into `y`.
fn folded(tag: &str) -> String {
    let attribute = |name: &str| {
        let key = format!(" {name}=\"");
        let start = tag.find(&key)? + key.len();
        let len = tag[start..].find('"')?;
        Some((start - key.len(), start + len + 1, &tag[start..start + len]))
    };
    let (Some(dy), Some(y), Some(size)) = (attribute("dy"), attribute("y"), attribute("font-size")) else {
        return tag.to_string();
    };
    // em is the font size; ex is taken as half of it (as browsers do without the font's x-height).
    let em = match (dy.2.strip_suffix("em"), dy.2.strip_suffix("ex")) {
        (Some(v), _) => v.parse::<f64>().ok(),
        (_, Some(v)) => v.parse::<f64>().ok().map(|v| 0.5 * v),
        _ => None,
    };
    let (Some(em), Ok(y0), Ok(px)) = (em, y.2.parse::<f64>(), size.2.parse::<f64>()) else {
        return tag.to_string();
    };
    let mut t = tag.to_string();
    // dy comes after y in plotters' tags: remove it first so y's offsets stay valid.
    t.replace_range(dy.0..dy.1, "");
    t.replace_range(y.0..y.1, &format!(" y=\"{:.2}\"", y0 + em * px));
    t
}

/// `plot` as a PNG image; `name` names it in errors.
pub fn png(plot: &Plot, name: &str) -> Result<Vec<u8>> {
    register_fonts();
    let (w, h) = size(plot);
    let mut pixels = vec![0u8; (w * h * 3) as usize];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        draw(&root, plot, 1).map_err(|e| Error::output_message(format!("{name}.png"), format!("cannot draw: {e}")))?;
        root.present().map_err(|e| Error::output_message(format!("{name}.png"), format!("cannot draw: {e}")))?;
    }
    let fail = |e: png::EncodingError| Error::output_message(format!("{name}.png"), e.to_string());
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(fail)?;
    writer.write_image_data(&pixels).map_err(fail)?;
    writer.finish().map_err(fail)?;
    Ok(bytes)
}

/// Registers the embedded DejaVu Sans as the figures' font (once per process).
fn register_fonts() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // A font that does not parse would be a packaging error of the `dejavu` crate; text
        // then falls back to nothing drawn in PNGs, which the figure tests catch.
        let _ = plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular());
        let _ = plotters::style::register_font(FONT, FontStyle::Bold, dejavu::sans::bold());
    });
}

type Drawn<DB> = std::result::Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

/// Draws `title` centred at the top of `root` (its first line bold, a second line, after a
/// line break, plain) and returns the area below it.
fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> std::result::Result<DrawingArea<DB, Shift>, DrawingAreaErrorKind<DB::ErrorType>> {
    let lines: Vec<&str> = title.lines().collect();
    let height = 14 + 24 * lines.len() as u32;
    let (top, body) = root.split_vertically(height);
    let centre = WIDTH_PX as i32 / 2;
    for (i, line) in lines.iter().enumerate() {
        let font = if i == 0 { (FONT, 20).into_font() } else { (FONT, 16).into_font() };
        let style = font.color(&BLACK).pos(Pos::new(HPos::Center, VPos::Top));
        top.draw(&Text::new(line.to_string(), (centre, 8 + 24 * i as i32), style))?;
    }
    Ok(body)
}

/// Draws a vertical axis's label horizontally above the axis, left-aligned with it (rotated
/// text is lost by some SVG renderers, ImageMagick's among them).
fn y_label<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, label: &str, x: i32) -> Drawn<DB> {
    area.draw(&Text::new(label.to_string(), (x, 4), (FONT, 15).into_font().color(&BLACK)))
}

/// Draws `plot` with curves `line_px` wide (the bitmap backend draws wider lines as outlines
/// with gaps at sharp peaks, so PNGs use 1 px; SVGs 2).
fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, plot: &Plot, line_px: u32) -> Drawn<DB> {
    root.fill(&WHITE)?;
    match plot {
        Plot::Lines(f) => {
            let body = titled(root, &f.title)?;
            let panels = body.split_evenly((f.panels.len().max(1), 1));
            for (area, panel) in panels.iter().zip(&f.panels) {
                draw_panel(area, panel, line_px)?;
            }
            Ok(())
        }
        Plot::Heat(h) => draw_heat_map(root, h),
    }
}

/// (lo, hi) of the finite values (positive ones on a log axis), padded; (0, 1) for none.
fn fitted(values: impl Iterator<Item = f64>, log: bool) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && (!log || *v > 0.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return if log { (0.1, 10.0) } else { (0.0, 1.0) };
    }
    if log {
        let (a, b) = (lo.log10(), hi.log10());
        let pad = ((b - a) * 0.05).max(0.05);
        return (10f64.powf(a - pad), 10f64.powf(b + pad));
    }
    let span = hi - lo;
    if span <= f64::EPSILON * hi.abs().max(1e-300) {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - half, hi + half);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn draw_panel<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel, line_px: u32) -> Drawn<DB> {
    let (plot_area, legend_area) = area.split_horizontally(WIDTH_PX - LEGEND_PX);
    let xs = fitted(panel.lines.iter().flat_map(|l| l.x.iter().copied()), panel.x_log);
    // A vertical mark is drawn only inside the data's span (a natural frequency past the
    // curves' end would stretch the axis over nothing); J1 = 1 and the like stay in range.
    let marks: Vec<&Mark> = panel.marks.iter().filter(|m| m.axis == Axis::Y || (xs.0..=xs.1).contains(&m.at)).collect();
    let y_marks = marks.iter().filter(|m| m.axis == Axis::Y).map(|m| m.at);
    let ys = fitted(panel.lines.iter().flat_map(|l| l.y.iter().copied()).chain(y_marks), panel.y_log);
    let linear = |r: (f64, f64)| RangedCoordf64::from(r.0..r.1);
    let log = |r: (f64, f64)| LogCoord::from((r.0..r.1).log_scale());
    let spans = (xs.1 - xs.0, ys.1 - ys.0);
    match (panel.x_log, panel.y_log) {
        (false, false) => curves(&plot_area, panel, &marks, linear(xs), linear(ys), spans, line_px)?,
        (true, false) => curves(&plot_area, panel, &marks, log(xs), linear(ys), spans, line_px)?,
        (false, true) => curves(&plot_area, panel, &marks, linear(xs), log(ys), spans, line_px)?,
        (true, true) => curves(&plot_area, panel, &marks, log(xs), log(ys), spans, line_px)?,
    }
    legend(&legend_area, panel, &marks)
}

/// The finite runs of a curve's points.
fn segments(line: &Line) -> Vec<Vec<(f64, f64)>> {
    let mut out: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for (&x, &y) in line.x.iter().zip(&line.y) {
        if x.is_finite() && y.is_finite() {
            if let Some(last) = out.last_mut() {
                last.push((x, y));
            }
        } else if out.last().is_some_and(|s| !s.is_empty()) {
            out.push(Vec::new());
        }
    }
    out.retain(|s| !s.is_empty());
    out
}

/// Curve `i`'s colour and dash (dash length, gap; px; None for solid): the first seven curves
/// are solid in seven colours, the next seven dashed, the next dotted, so 21 curves differ.
fn style_of(i: usize) -> (RGBColor, Option<(u32, u32)>) {
    let dash = match (i / PALETTE.len()) % 3 {
        0 => None,
        1 => Some((10, 5)),
        _ => Some((3, 4)),
    };
    (PALETTE[i % PALETTE.len()], dash)
}

fn draw_marker<DB: DrawingBackend, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<DB, CT>,
    i: usize,
    points: &[(f64, f64)],
) -> Drawn<DB> {
    let area = chart.plotting_area();
    for &p in points {
        marker(area, i, p)?;
    }
    Ok(())
}

/// Curve `i`'s marker (circle, triangle, cross or square in its colour) at `p`.
fn marker<DB: DrawingBackend, CT: CoordTranslate>(area: &DrawingArea<DB, CT>, i: usize, p: CT::From) -> Drawn<DB> {
    let (colour, _) = style_of(i);
    let filled = colour.filled();
    match i % 4 {
        0 => area.draw(&Circle::new(p, 4, filled)),
        1 => area.draw(&TriangleMarker::new(p, 6, filled)),
        2 => area.draw(&Cross::new(p, 5, colour.stroke_width(2))),
        _ => area.draw(&(EmptyElement::at(p) + Rectangle::new([(-4, -4), (4, 4)], filled))),
    }
}

/// A tick label: at most six significant digits, no float noise, no "-0", integers bare.
fn tick(v: f64, span: f64) -> String {
    if v.abs() <= 1e-9 * span.abs() {
        return "0".into();
    }
    let rounded: f64 = format!("{v:.5e}").parse().unwrap_or(v);
    crate::numbers::show(rounded + 0.0)
}

/// A reference line's short tag drawn beside it (the label up to " = ": "f₁", "T₂").
fn tag(label: &str) -> &str {
    label.split(" = ").next().unwrap_or(label)
}

#[allow(clippy::too_many_arguments)]
fn curves<DB, X, Y>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    marks: &[&Mark],
    x: X,
    y: Y,
    (x_span, y_span): (f64, f64),
    line_px: u32,
) -> Drawn<DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    y_label(area, &panel.y_label, 12)?;
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .margin_top(30)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(x, y)?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 14))
        .x_labels(8)
        .y_labels(7)
        .x_label_formatter(&|v| tick(*v, x_span))
        .y_label_formatter(&|v| tick(*v, y_span))
        .light_line_style(RGBColor(236, 236, 236))
        .bold_line_style(RGBColor(214, 214, 214))
        .draw()?;
    let (x_range, y_range) = (chart.x_range(), chart.y_range());
    let mut vertical = 0;
    for m in marks {
        let ends = match m.axis {
            Axis::X => [(m.at, y_range.start), (m.at, y_range.end)],
            Axis::Y => [(x_range.start, m.at), (x_range.end, m.at)],
        };
        chart.draw_series(DashedLineSeries::new(ends, 8, 5, GREY.stroke_width(2)))?;
        if m.axis == Axis::X && !m.label.is_empty() {
            // A short tag at the top, staggered over two rows; the full label is in the legend.
            let row = 4 + 16 * (vertical % 2);
            vertical += 1;
            let label = EmptyElement::at((m.at, y_range.end))
                + Text::new(tag(&m.label).to_string(), (4, row), (FONT, 13).into_font().color(&GREY));
            chart.plotting_area().draw(&label)?;
        }
    }
    for (i, line) in panel.lines.iter().enumerate() {
        let (colour, dash) = style_of(i);
        let runs = segments(line);
        for run in &runs {
            match dash {
                Some((on, off)) => chart.draw_series(DashedLineSeries::new(
                    run.iter().copied(),
                    on,
                    off,
                    colour.stroke_width(line_px),
                ))?,
                None => chart.draw_series(LineSeries::new(run.iter().copied(), colour.stroke_width(line_px)))?,
            };
        }
        let all: Vec<(f64, f64)> = runs.concat();
        let marked: Vec<(f64, f64)> = match line.markers {
            Markers::None => Vec::new(),
            Markers::All => all,
            Markers::Spread(n) => {
                let every = (all.len() / n.max(1)).max(1);
                // Offset by the curve's index so that overlapping curves' markers interleave.
                all.iter().skip((i * every / 3) % every).step_by(every).copied().collect()
            }
        };
        draw_marker(&mut chart, i, &marked)?;
    }
    Ok(())
}

/// Legend entries longer than this many characters are cut with an ellipsis.
const LEGEND_CHARS: usize = 26;

/// `name` cut to [`LEGEND_CHARS`].
fn shortened(name: &str) -> String {
    if name.chars().count() <= LEGEND_CHARS {
        name.to_string()
    } else {
        name.chars().take(LEGEND_CHARS - 1).chain(std::iter::once('…')).collect()
    }
}

/// The legend beside the plot: every curve (as many as fit, then a count of the rest) and
/// every reference line with its full label.
fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, panel: &Panel, marks: &[&Mark]) -> Drawn<DB> {
    let font = (FONT, 14).into_font();
    let labelled: Vec<&&Mark> = marks.iter().filter(|m| !m.label.is_empty()).collect();
    let rows = ((area.dim_in_pixel().1 as i32 - 40) / 22).max(2) as usize;
    let room = rows.saturating_sub(labelled.len()).max(1);
    let shown = if panel.lines.len() > room { room - 1 } else { panel.lines.len() };
    let mut y = 30;
    for (i, line) in panel.lines.iter().enumerate().take(shown) {
        let (colour, dash) = style_of(i);
        match dash {
            Some((on, off)) => {
                area.draw(&DashedPathElement::new(vec![(6, y), (36, y)], on, off, colour.stroke_width(2)))?
            }
            None => area.draw(&PathElement::new(vec![(6, y), (36, y)], colour.stroke_width(2)))?,
        }
        if line.markers != Markers::None {
            marker(area, i, (21, y))?;
        }
        area.draw(&Text::new(shortened(&line.name), (42, y - 8), font.clone()))?;
        y += 22;
    }
    if shown < panel.lines.len() {
        let more = format!("… and {} more (see the CSV)", panel.lines.len() - shown);
        area.draw(&Text::new(more, (42, y - 8), font.clone()))?;
        y += 22;
    }
    for m in labelled {
        area.draw(&DashedPathElement::new(vec![(6, y), (36, y)], 8, 5, GREY.stroke_width(2)))?;
        area.draw(&Text::new(shortened(&m.label), (42, y - 8), font.clone().color(&GREY)))?;
        y += 22;
    }
    Ok(())
}

/// The colour of `v` on the diverging scale: white at `centre`, blue below, red above,
/// saturated at `reach` from the centre.
pub fn diverging(v: f64, centre: f64, reach: f64) -> RGBColor {
    const BLUE: (f64, f64, f64) = (33.0, 102.0, 172.0);
    const RED: (f64, f64, f64) = (178.0, 24.0, 43.0);
    let t = ((v - centre) / reach).clamp(-1.0, 1.0);
    let (r, g, b) = if t < 0.0 { BLUE } else { RED };
    let s = t.abs();
    let mix = |c: f64| (255.0 + (c - 255.0) * s).round() as u8;
    RGBColor(mix(r), mix(g), mix(b))
}

/// Cell edges: midpoints between the values, the ends half a step out.
fn edges(values: &[f64]) -> Vec<f64> {
    match values.len() {
        0 => vec![0.0, 1.0],
        1 => vec![values[0] - 0.5 * values[0].abs().max(1e-3), values[0] + 0.5 * values[0].abs().max(1e-3)],
        n => {
            let mut e = vec![values[0] - 0.5 * (values[1] - values[0])];
            e.extend(values.windows(2).map(|w| 0.5 * (w[0] + w[1])));
            e.push(values[n - 1] + 0.5 * (values[n - 1] - values[n - 2]));
            e
        }
    }
}

fn draw_heat_map<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, h: &HeatMap) -> Drawn<DB> {
    let body = titled(root, &h.title)?;
    let (map_area, bar_area) = body.split_horizontally(WIDTH_PX - 170);
    y_label(&map_area, &h.y_label, 12)?;
    let (xe, ye) = (edges(&h.x), edges(&h.y));
    let values: Vec<f64> = h.cells.iter().flatten().flatten().copied().filter(|v| v.is_finite()).collect();
    let reach = values.iter().map(|v| (v - h.centre).abs()).fold(0.0, f64::max).max(1e-12);
    let mut chart = ChartBuilder::on(&map_area)
        .margin(12)
        .margin_top(30)
        .x_label_area_size(48)
        .y_label_area_size(72)
        .build_cartesian_2d(xe[0]..xe[xe.len() - 1], ye[0]..ye[ye.len() - 1])?;
    chart
        .configure_mesh()
        .disable_mesh()
        .x_desc(h.x_label.as_str())
        .axis_desc_style((FONT, 16))
        .label_style((FONT, 14))
        .draw()?;
    for (r, row) in h.cells.iter().enumerate() {
        for (c, cell) in row.iter().enumerate() {
            let colour = match cell {
                Some(v) if v.is_finite() => diverging(*v, h.centre, reach),
                _ => RGBColor(200, 200, 200),
            };
            let corners = [(xe[c], ye[r]), (xe[c + 1], ye[r + 1])];
            chart.draw_series(std::iter::once(Rectangle::new(corners, colour.filled())))?;
        }
    }
    colour_bar(&bar_area, h, reach)
}

fn colour_bar<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, h: &HeatMap, reach: f64) -> Drawn<DB> {
    let (lo, hi) = (h.centre - reach, h.centre + reach);
    y_label(area, &h.value_label, 20)?;
    let mut bar = ChartBuilder::on(area)
        .margin_top(42)
        .margin_bottom(60)
        .margin_left(20)
        .margin_right(10)
        .right_y_label_area_size(60)
        .build_cartesian_2d(0.0..1.0, lo..hi)?;
    bar.configure_mesh().disable_mesh().disable_x_axis().label_style((FONT, 14)).y_labels(7).draw()?;
    let steps = 100;
    let band = (hi - lo) / steps as f64;
    bar.draw_series((0..steps).map(|k| {
        let v0 = lo + band * k as f64;
        Rectangle::new([(0.0, v0), (1.0, v0 + band)], diverging(v0 + 0.5 * band, h.centre, reach).filled())
    }))?;
    Ok(())
}
