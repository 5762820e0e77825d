//! SVG charts for the HTML report, drawn with `plotters`: the deck in plan, the mode shapes,
//! the walkers' acceleration histories, the paper's Figure 9 maps and Figure 11 crowd curves.
//! Each chart reads parts of the [`Report`](super::Report) and returns one inline `<svg>`
//! element with no external reference.
//!
//! Every chart is drawn on a canvas a little wider than the printed page and scaled down by
//! the page, so the font sizes here are about 1.3 times what a reader sees on paper.

mod axes;
pub mod code_points;
pub mod coefficient;
mod contour;
pub mod crowd;
mod decimate;
pub mod deck;
pub mod frf;
pub mod history;
pub mod limits;
pub mod modes;
mod style;
pub mod sweep;
pub mod variation;

use plotters::coord::types::RangedCoordf64;
use plotters::coord::{CoordTranslate, Shift};
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub use axes::signed;
use axes::tick_label;
pub use limits::{Limit, Panel};
use style::{Dash, GREY, GRID, INK, Look, Marker};
pub use style::{method_label, plotted_methods};

/// A drawing area in pixels.
pub type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// A chart with two linear axes.
pub type Chart<'a, 'b> =
    ChartContext<'a, SVGBackend<'b>, Cartesian2d<RangedCoordf64, RangedCoordf64>>;
/// The result of drawing: plotters' errors (none are expected with an in-memory SVG).
pub type Drawn<T = ()> = Result<T, Box<dyn std::error::Error>>;

/// Width of every chart's canvas, px.
pub const WIDTH: u32 = 900;
/// Font sizes, px: tick labels, axis titles and panel titles.
const TICK: f64 = 15.0;
const LABEL: f64 = 16.0;
const TITLE: f64 = 16.0;
const FAMILY: &str = "sans-serif";

/// Draws a chart of `size` px with `draw` and returns it as an inline `<svg>` element with
/// `label` for screen readers (and for tests, which find plots by it).
pub fn svg(size: (u32, u32), label: &str, draw: impl FnOnce(&Area) -> Drawn) -> Drawn<String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(inline(&out, size, label))
}

/// Replaces plotters' root tag (with its `xmlns` URL, which inline SVG does not need) by
/// one that scales with the page and names the plot.
fn inline(svg: &str, (w, h): (u32, u32), label: &str) -> String {
    let body = svg.find('>').map_or(svg, |end| &svg[end + 1..]);
    format!(
        "<svg class=\"plot\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" role=\"img\" \
         aria-label=\"{}\">{body}",
        super::html::escape(label)
    )
}

/// The text style of `px` pixels (plotters writes sizes into SVG divided by 1.24).
fn font(px: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, px * 1.24).into_font()).color(&INK)
}

fn bold(px: f64) -> TextStyle<'static> {
    TextStyle::from((FAMILY, px * 1.24, FontStyle::Bold).into_font()).color(&INK)
}

/// Writes `text` at pixel `at` of `area`, anchored at `anchor`.
fn label(area: &Area, text: &str, at: (i32, i32), style: TextStyle, anchor: (HPos, VPos)) -> Drawn {
    area.draw(&Text::new(
        text.to_owned(),
        at,
        style.pos(Pos::new(anchor.0, anchor.1)),
    ))?;
    Ok(())
}

/// The width of `text` in `px`-sized sans-serif, estimated (browsers lay out SVG text, not
/// plotters), px.
fn text_width(text: &str, px: f64) -> i32 {
    (text.chars().count() as f64 * 0.6 * px).ceil() as i32
}

/// Writes `text` like [`label`] on a white box, so it stays legible over lines.
fn boxed(area: &Area, text: &str, at: (i32, i32), px: f64, anchor: (HPos, VPos)) -> Drawn {
    let w = text_width(text, px) - (0.06 * px * text.chars().count() as f64) as i32;
    let h = px as i32 + 4;
    let x0 = match anchor.0 {
        HPos::Left => at.0 - 2,
        HPos::Center => at.0 - w / 2 - 2,
        HPos::Right => at.0 - w - 2,
    };
    let y0 = match anchor.1 {
        VPos::Top => at.1,
        VPos::Center => at.1 - h / 2,
        VPos::Bottom => at.1 - h,
    };
    area.draw(&Rectangle::new(
        [(x0, y0), (x0 + w + 4, y0 + h)],
        WHITE.mix(0.85).filled(),
    ))?;
    label(area, text, at, font(px), anchor)
}

/// One axis: its title with the unit, and its range.
#[derive(Debug, Clone)]
pub struct Axis {
    pub title: String,
    pub range: (f64, f64),
    /// About how many intervals between ticks.
    pub intervals: usize,
}

impl Axis {
    /// This axis for panel `i` of a row of panels on one scale: only the first, leftmost
    /// panel carries the title.
    pub fn in_panel(&self, i: usize) -> Axis {
        Axis {
            title: if i == 0 {
                self.title.clone()
            } else {
                String::new()
            },
            ..self.clone()
        }
    }

    pub fn new(title: impl Into<String>, range: (f64, f64), intervals: usize) -> Axis {
        Axis {
            title: title.into(),
            range,
            intervals,
        }
    }
}

/// Where a chart's tick labels and titles go, px.
#[derive(Debug, Clone, Copy)]
struct Margins {
    left: u32,
    bottom: u32,
    top: u32,
    right: u32,
}

impl Default for Margins {
    fn default() -> Self {
        Margins {
            left: 78,
            bottom: 52,
            top: 8,
            right: 16,
        }
    }
}

/// A chart on `area` with axes `x` and `y`: light grid at the ticks, ticks labelled with the
/// decimals their step needs, axis titles with units. An axis with an empty title has no
/// tick labels (for panels that share an axis, and colour bars).
fn chart<'a, 'b>(area: &'a Area<'b>, x: &Axis, y: &Axis, m: Margins) -> Drawn<Chart<'a, 'b>> {
    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(m.top)
        .margin_right(m.right)
        .x_label_area_size(m.bottom)
        .y_label_area_size(m.left);
    let mut chart = builder.build_cartesian_2d(x.range.0..x.range.1, y.range.0..y.range.1)?;
    let x_step = axes::nice_step(x.range.1 - x.range.0, x.intervals);
    let y_step = axes::nice_step(y.range.1 - y.range.0, y.intervals);
    let (x_shown, y_shown) = (!x.title.is_empty(), !y.title.is_empty());
    let x_format = move |v: &f64| {
        if x_shown {
            tick_label(*v, x_step)
        } else {
            String::new()
        }
    };
    let y_format = move |v: &f64| {
        if y_shown {
            tick_label(*v, y_step)
        } else {
            String::new()
        }
    };
    // Plotters picks the finest 1-2-5 step with at most this many ticks: the step above.
    let ticks =
        |axis: &Axis, step: f64| ((axis.range.1 - axis.range.0) / step + 1e-9).floor() as usize + 1;
    let mut mesh = chart.configure_mesh();
    mesh.x_labels(ticks(x, x_step))
        .y_labels(ticks(y, y_step))
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .label_style(font(TICK))
        .axis_desc_style(font(LABEL))
        .bold_line_style(GRID)
        .light_line_style(TRANSPARENT)
        .axis_style(GREY)
        .x_desc(x.title.as_str())
        .y_desc(y.title.as_str());
    mesh.draw()?;
    Ok(chart)
}

/// Draws `points` as a line with `look`'s colour and dash pattern, `width` px wide.
fn line(chart: &mut Chart, points: &[(f64, f64)], look: Look, width: u32) -> Drawn {
    let style = look.colour.stroke_width(width);
    let points = points.iter().copied();
    match look.dash {
        Dash::Solid => {
            chart.draw_series(LineSeries::new(points, style))?;
        }
        Dash::Dashed => {
            chart.draw_series(DashedLineSeries::new(points, 10, 5, style))?;
        }
        Dash::Dotted => {
            chart.draw_series(DashedLineSeries::new(points, 3, 4, style))?;
        }
    }
    Ok(())
}

/// `look`'s marker at each of `points`.
fn markers(chart: &Chart, points: &[(f64, f64)], look: Look) -> Drawn {
    draw_markers(chart.plotting_area(), points, look)
}

/// `look`'s marker, 11 px across and white-edged so it stays visible on lines and bands, at
/// each of `points` of `area` (a chart's plotting area or a pixel area).
fn draw_markers<CT: CoordTranslate>(
    area: &DrawingArea<SVGBackend<'_>, CT>,
    points: &[CT::From],
    look: Look,
) -> Drawn
where
    CT::From: Clone + 'static,
{
    let fill = look.colour.filled();
    let edge = WHITE.stroke_width(1);
    for p in points {
        let at = EmptyElement::at(p.clone());
        match look.marker {
            Marker::Circle => {
                area.draw(&(at + Circle::new((0, 0), 5, fill) + Circle::new((0, 0), 5, edge)))?
            }
            Marker::Triangle => {
                let corners = vec![(0, -7), (6, 4), (-6, 4)];
                area.draw(
                    &(at + Polygon::new(corners.clone(), fill)
                        + PathElement::new(close(corners), edge)),
                )?
            }
            Marker::Square => {
                let corners = [(-5, -5), (5, 5)];
                area.draw(&(at + Rectangle::new(corners, fill) + Rectangle::new(corners, edge)))?
            }
        }
    }
    Ok(())
}

/// A polygon's outline as a closed path.
fn close(mut corners: Vec<(i32, i32)>) -> Vec<(i32, i32)> {
    if let Some(&first) = corners.first() {
        corners.push(first);
    }
    corners
}

/// Fills the band between `upper` and `lower` (same abscissae) with `colour` at `opacity`.
fn band(
    chart: &mut Chart,
    upper: &[(f64, f64)],
    lower: &[(f64, f64)],
    colour: RGBColor,
    opacity: f64,
) -> Drawn {
    let outline: Vec<(f64, f64)> = upper.iter().chain(lower.iter().rev()).copied().collect();
    chart.draw_series(std::iter::once(Polygon::new(
        outline,
        colour.mix(opacity).filled(),
    )))?;
    Ok(())
}

/// A vertical error bar at `x` from `y.0` to `y.1`, with caps 1 % of the x range wide.
fn error_bar(chart: &mut Chart, x: f64, y: (f64, f64), colour: RGBColor) -> Drawn {
    let cap = 0.01 * (chart.x_range().end - chart.x_range().start);
    let style = colour.stroke_width(2);
    chart.draw_series(LineSeries::new([(x, y.0), (x, y.1)], style))?;
    for end in [y.0, y.1] {
        chart.draw_series(LineSeries::new([(x - cap, end), (x + cap, end)], style))?;
    }
    Ok(())
}

/// A horizontal limit line at `y` across the chart.
fn limit_line(chart: &mut Chart, y: f64) -> Drawn {
    let (x0, x1) = (chart.x_range().start, chart.x_range().end);
    chart.draw_series(LineSeries::new([(x0, y), (x1, y)], INK.stroke_width(2)))?;
    Ok(())
}

/// A limit line for each `(y, text)`, with its text above it at its right end inside the
/// chart; texts of limits a few pixels apart are moved apart rather than drawn over each other.
fn limit_lines(chart: &mut Chart, limits: &[(f64, String)]) -> Drawn {
    for (y, _) in limits {
        limit_line(chart, *y)?;
    }
    let end = chart.x_range().end;
    let area = chart.plotting_area().strip_coord_spec();
    let origin = area.get_base_pixel();
    let at: Vec<(i32, i32)> = (limits.iter())
        .map(|(y, _)| chart.backend_coord(&(end, *y)))
        .map(|at| (at.0 - origin.0 - 5, at.1 - origin.1 - 3))
        .collect();
    let rows = spread(&at.iter().map(|a| a.1).collect::<Vec<_>>(), LABEL_GAP);
    for (((x, _), y), (_, text)) in at.iter().zip(rows).zip(limits) {
        boxed(&area, text, (*x, y), TICK, (HPos::Right, VPos::Bottom))?;
    }
    Ok(())
}

/// Each `(y, text)` in the margin right of `chart`'s plotting area on `area`, level with its
/// `y`, moved apart where two would overlap (limits a few hundredths apart).
fn right_margin_labels(area: &Area, chart: &Chart, labels: &[(f64, String)]) -> Drawn {
    let origin = area.get_base_pixel();
    let end = chart.x_range().end;
    let at: Vec<(i32, i32)> = labels
        .iter()
        .map(|(y, _)| chart.backend_coord(&(end, *y)))
        .map(|at| (at.0 - origin.0 + 6, at.1 - origin.1))
        .collect();
    let rows = spread(&at.iter().map(|a| a.1).collect::<Vec<_>>(), LABEL_GAP);
    for (((x, _), y), (_, text)) in at.iter().zip(rows).zip(labels) {
        label(area, text, (*x, y), font(TICK), (HPos::Left, VPos::Center))?;
    }
    Ok(())
}

/// The least distance between the centres of two stacked labels, px: a tick label's height.
const LABEL_GAP: i32 = TICK as i32 + 2;

/// Pixel rows `ys` moved apart, as little as needed, so that no two are closer than `gap`:
/// from the top down, each row goes at least `gap` below the one above it.
fn spread(ys: &[i32], gap: i32) -> Vec<i32> {
    let mut order: Vec<usize> = (0..ys.len()).collect();
    order.sort_by_key(|&i| ys[i]);
    let mut out = ys.to_vec();
    let mut last: Option<i32> = None;
    for i in order {
        let y = last.map_or(ys[i], |l| ys[i].max(l + gap));
        out[i] = y;
        last = Some(y);
    }
    out
}

/// What a legend entry shows.
#[derive(Debug, Clone, Copy)]
pub enum Swatch {
    /// A data series: its line and marker.
    Line(Look),
    /// A line without markers.
    Plain(Look),
    /// A filled band (a confidence interval, an envelope) with its colour and opacity, and the marker of
    /// its series if it has one.
    Band(RGBColor, f64, Option<Look>),
    /// A limit line.
    Limit,
    /// Text only.
    Note,
}

/// Draws a one-line legend across the top strip `area`, entries left to right.
fn legend(area: &Area, entries: &[(Swatch, String)], left: i32) -> Drawn {
    let (_, h) = area.dim_in_pixel();
    let y = h as i32 / 2;
    let mut x = left;
    for (swatch, text) in entries {
        let (a, b) = ((x, y), (x + 30, y));
        match *swatch {
            Swatch::Line(look) | Swatch::Plain(look) => {
                let style = look.colour.stroke_width(2);
                match look.dash {
                    Dash::Solid => area.draw(&PathElement::new(vec![a, b], style))?,
                    Dash::Dashed => area.draw(&DashedPathElement::new(vec![a, b], 10, 5, style))?,
                    Dash::Dotted => area.draw(&DashedPathElement::new(vec![a, b], 3, 4, style))?,
                }
                if matches!(swatch, Swatch::Line(_)) {
                    draw_markers(area, &[(x + 15, y)], look)?;
                }
            }
            Swatch::Band(colour, opacity, look) => {
                let fill = colour.mix(opacity).filled();
                area.draw(&Rectangle::new([(x, y - 7), (x + 30, y + 7)], fill))?;
                if let Some(look) = look {
                    draw_markers(area, &[(x + 15, y)], look)?;
                }
            }
            Swatch::Limit => area.draw(&PathElement::new(vec![a, b], INK.stroke_width(2)))?,
            Swatch::Note => {
                label(
                    area,
                    text,
                    (x, y),
                    font(TICK).color(&GREY),
                    (HPos::Left, VPos::Center),
                )?;
                x += text_width(text, TICK) + 26;
                continue;
            }
        }
        label(
            area,
            text,
            (x + 38, y),
            font(TICK),
            (HPos::Left, VPos::Center),
        )?;
        x += 38 + text_width(text, TICK) + 26;
    }
    Ok(())
}

/// A panel title: bold `head` then plain `rest`, at the left of strip `area`.
fn title(area: &Area, head: &str, rest: &str, left: i32) -> Drawn {
    let (_, h) = area.dim_in_pixel();
    let y = h as i32 / 2;
    label(
        area,
        head,
        (left, y),
        bold(TITLE),
        (HPos::Left, VPos::Center),
    )?;
    if !rest.is_empty() {
        let x = left + text_width(head, TITLE) + 10;
        label(
            area,
            rest,
            (x, y),
            font(TITLE).color(&GREY),
            (HPos::Left, VPos::Center),
        )?;
    }
    Ok(())
}

/// The edges of the cells centred on increasing `centres`: midpoints between neighbours,
/// and half a spacing beyond the ends (a lone centre gets a unit cell).
fn cell_edges(centres: &[f64]) -> Vec<f64> {
    match centres {
        [] => Vec::new(),
        [c] => vec![c - 0.5, c + 0.5],
        _ => {
            let n = centres.len();
            let mut edges = Vec::with_capacity(n + 1);
            edges.push(centres[0] - (centres[1] - centres[0]) / 2.0);
            edges.extend(centres.windows(2).map(|w| (w[0] + w[1]) / 2.0));
            edges.push(centres[n - 1] + (centres[n - 1] - centres[n - 2]) / 2.0);
            edges
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_closer_than_their_height_are_moved_apart() {
        assert_eq!(spread(&[100, 40, 95], 14), vec![109, 40, 95]);
        assert_eq!(spread(&[10, 50], 14), vec![10, 50]);
        assert_eq!(spread(&[], 14), Vec::<i32>::new());
    }

    #[test]
    fn inline_svg_has_no_namespace_url_and_is_labelled() {
        let svg = svg((120, 80), "a <test> & plot", |area| {
            area.draw(&Circle::new((60, 40), 10, style::BLUE.filled()))?;
            Ok(())
        })
        .unwrap();
        assert!(svg.starts_with("<svg class=\"plot\" viewBox=\"0 0 120 80\""));
        assert!(svg.contains("aria-label=\"a &lt;test&gt; &amp; plot\""));
        assert!(!svg.contains("http") && !svg.contains("//"), "{svg}");
        assert!(svg.contains("<circle") && svg.trim_end().ends_with("</svg>"));
    }

    #[test]
    fn cells_are_centred_on_their_samples() {
        assert_eq!(cell_edges(&[0.0, 1.0, 3.0]), [-0.5, 0.5, 2.0, 4.0]);
        assert_eq!(cell_edges(&[2.0]), [1.5, 2.5]);
        assert!(cell_edges(&[]).is_empty());
    }
}
