//! A walker's vertical acceleration against time at each response point of a section,
//! bending-only against coupled, on one scale for all points, with the limits drawn.
//!
//! A crossing has thousands of samples and a few pixels per cycle, so each history is
//! reduced to its running envelope: per column of 2 px, the minimum and maximum within a
//! window of two periods of the slowest mode (one period could fall between two peaks), see
//! [`super::decimate`]. The coupled envelope is drawn as a filled band, bending-only as two
//! lines, and each framework's largest |a| is marked. No peak is lost to the reduction.

use plotters::prelude::*;

use super::decimate::{peak, running_envelope};
use super::limits::{Panel, Scale};
use super::style::{method_label, method_look};
use super::{Axis, Drawn, Margins, Swatch, WIDTH, axes, chart, legend, title};
use crate::report::numbers::sig;
use crate::report::{History, WalkerReport};
use crate::vocab::Method;

const LEGEND: u32 = 34;
const TITLE: u32 = 28;
const PANEL: u32 = 170;
const AXIS: u32 = 52;
/// Opacity of the coupled band.
const BAND: f64 = 0.45;
/// The histories of `walker` at `section`, one panel per point, `methods` compared; `window`
/// is the envelope's window, s.
pub fn figure(
    walker: &WalkerReport,
    section: &str,
    points: &[Panel],
    methods: &[Method],
    window: f64,
) -> Drawn<String> {
    let height = LEGEND + points.len() as u32 * (TITLE + PANEL) + AXIS;
    let name = format!("acceleration history {} {section}", walker.label());
    super::svg((WIDTH, height), &name, |root| {
        draw(root, walker, section, points, methods, window)
    })
}

fn draw(
    root: &super::Area,
    walker: &WalkerReport,
    section: &str,
    points: &[Panel],
    methods: &[Method],
    window: f64,
) -> Drawn {
    let history = |method: Method, point: &str| -> Option<&History> {
        walker
            .histories
            .iter()
            .find(|h| h.method == method && h.section == section && h.point == point)
    };
    let peak_of = |method: Method, point: &str| {
        walker
            .results
            .iter()
            .find(|r| r.method == method && r.section == section)
            .and_then(|r| r.points.get(point))
            .and_then(|p| p.peak_accel)
    };
    let largest = points
        .iter()
        .flat_map(|p| methods.iter().filter_map(|&m| history(m, &p.name)))
        .flat_map(|h| h.accel.iter().map(|a| a.abs()))
        .fold(0.0, f64::max);
    let scale = Scale::new(points, largest);
    let y_range = axes::symmetric_range(1.05 * scale.top(), 8);

    let (strip, mut rest) = root.split_vertically(LEGEND);
    let mut keys = Vec::new();
    for &m in methods {
        let look = method_look(m);
        keys.push(match m {
            Method::Coupled => (
                Swatch::Band(look.colour, BAND, Some(look)),
                method_label(m).to_owned(),
            ),
            _ => (Swatch::Line(look), method_label(m).to_owned()),
        });
    }
    keys.extend(scale.keys());
    legend(&strip, &keys, 78)?;

    let t_end = walker
        .histories
        .first()
        .and_then(|h| h.time.last().copied())
        .unwrap_or(1.0);
    let t0 = walker
        .histories
        .first()
        .and_then(|h| h.time.first().copied())
        .unwrap_or(0.0);
    for (i, p) in points.iter().enumerate() {
        let last = i + 1 == points.len();
        let (panel, below) = rest.split_vertically(TITLE + PANEL + if last { AXIS } else { 0 });
        rest = below;
        let (head, body) = panel.split_vertically(TITLE);
        let peaks: Vec<String> = methods
            .iter()
            .filter_map(|&m| peak_of(m, &p.name).map(|v| format!("{m} {}", sig(v, 3))))
            .collect();
        let mut what = format!("e = {} m", axes::signed(p.e));
        if !peaks.is_empty() {
            what.push_str(&format!("   peak |a|: {} m/s²", peaks.join(", ")));
        }
        title(&head, &p.name, &what, 78)?;
        let x = Axis::new(if last { "time [s]" } else { "" }, (t0, t_end), 10);
        let y = Axis::new("a [m/s²]", y_range, 8);
        let margins = Margins {
            bottom: if last { AXIS } else { 0 },
            ..Margins::default()
        };
        let mut c = chart(&body, &x, &y, margins)?;
        let (w, _) = c.plotting_area().dim_in_pixel();
        // Bands behind edges: coupled first.
        let mut order: Vec<Method> = methods.to_vec();
        order.sort_by_key(|m| *m != Method::Coupled);
        for m in order {
            let Some(h) = history(m, &p.name) else {
                continue;
            };
            let look = method_look(m);
            // A column every 2 px: the envelope is smooth over its window, and half the size.
            let env = running_envelope(&h.time, &h.accel, w as usize / 2, window);
            let upper: Vec<(f64, f64)> = env
                .time
                .iter()
                .copied()
                .zip(env.high.iter().copied())
                .collect();
            let lower: Vec<(f64, f64)> = env
                .time
                .iter()
                .copied()
                .zip(env.low.iter().copied())
                .collect();
            if m == Method::Coupled {
                super::band(&mut c, &upper, &lower, look.colour, BAND)?;
                for edge in [&upper, &lower] {
                    c.draw_series(LineSeries::new(
                        edge.iter().copied(),
                        look.colour.stroke_width(1),
                    ))?;
                }
            } else {
                for edge in [&upper, &lower] {
                    c.draw_series(LineSeries::new(
                        edge.iter().copied(),
                        look.colour.stroke_width(2),
                    ))?;
                }
            }
            if let Some(at) = peak(&h.time, &h.accel) {
                super::markers(&c, &[at], look)?;
            }
        }
        let limits: Vec<(f64, String)> = (p.limits.iter())
            .filter(|l| scale.drawn(l))
            .map(|l| (l.value, format!("±{}", l.tag())))
            .collect();
        super::limit_lines(&mut c, &limits)?;
        for (y, _) in &limits {
            super::limit_line(&mut c, -y)?;
        }
    }
    Ok(())
}
