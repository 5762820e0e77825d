//! A design-code case's governing peak acceleration at each response point by the
//! bending-only and the coupled bending–torsion methods (and the multiplication factors where
//! they ran), over the eccentricity e across each response section, with the limits drawn:
//! the guides' load cases ignore torsion (bending-only is flat across the width), and the
//! coupled method shows what the mode's rotation adds at the edges.

use plotters::style::text_anchor::{HPos, VPos};

use super::limits::{Panel, Scale};
use super::style::{Dash, GREY, Look, Marker, method_label, method_look};
use super::{Axis, Drawn, Margins, Swatch, WIDTH, axes, chart, legend, title};
use crate::report::CodeReport;
use crate::vocab::Method;

const HEIGHT: u32 = 400;
const LEGEND: u32 = 34;
const TITLE: u32 = 28;
/// Half the gap between section panels, px.
const GAP: u32 = 20;

/// One response section of the chart: its name and a panel per response point (its name,
/// eccentricity and the limits that hold there).
#[derive(Debug, Clone)]
pub struct Section {
    pub name: String,
    pub points: Vec<Panel>,
}

/// The methods `case` computed, in the order of its results (bending, coupled, factors).
pub fn methods(case: &CodeReport) -> Vec<Method> {
    let mut run: Vec<Method> = Vec::new();
    for r in &case.results {
        if !run.contains(&r.method) {
            run.push(r.method);
        }
    }
    run
}

/// The governing peak acceleration of `method` at each point of `section` that has one,
/// as (e, a); runs of points with a value, split where a point has none (no required line,
/// or the factors undefined at a node).
fn series(case: &CodeReport, method: Method, section: &Section) -> Vec<Vec<(f64, f64)>> {
    let Some(r) = case
        .results
        .iter()
        .find(|r| r.method == method && r.section == section.name)
    else {
        return Vec::new();
    };
    let mut runs: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    for p in &section.points {
        match r.points.get(&p.name).and_then(|v| v.peak_accel) {
            Some(a) => {
                if let Some(run) = runs.last_mut() {
                    run.push((p.e, a));
                }
            }
            None => runs.push(Vec::new()),
        }
    }
    runs.retain(|r| !r.is_empty());
    runs
}

/// The chart of `case` at `sections`: a panel per section on one scale.
pub fn figure(case: &CodeReport, sections: &[Section]) -> Drawn<String> {
    let name = format!("code case {} per point", case.case);
    super::svg((WIDTH, HEIGHT), &name, |root| draw(root, case, sections))
}

fn draw(root: &super::Area, case: &CodeReport, sections: &[Section]) -> Drawn {
    let methods = methods(case);
    let every_point: Vec<Panel> = sections.iter().flat_map(|s| s.points.clone()).collect();
    let largest = sections
        .iter()
        .flat_map(|s| methods.iter().flat_map(move |&m| series(case, m, s)))
        .flatten()
        .map(|(_, a)| a)
        .fold(0.0, f64::max);
    let scale = Scale::new(&every_point, largest);
    let y = Axis::new(
        "governing peak a [m/s²]",
        axes::nice_range(0.0, 1.1 * scale.top().max(f64::MIN_POSITIVE), 5),
        5,
    );
    let (strip, body) = root.split_vertically(LEGEND);
    let mut keys: Vec<(Swatch, String)> = methods
        .iter()
        .map(|&m| (Swatch::Line(method_look(m)), method_label(m).to_owned()))
        .collect();
    keys.extend(scale.keys());
    legend(&strip, &keys, 78)?;

    let left = 78;
    let share = (WIDTH - left - GAP) / sections.len().max(1) as u32;
    let mut rest = body;
    for (i, section) in sections.iter().enumerate() {
        let w = share + if i == 0 { left } else { 0 };
        let (panel, right) = rest.split_horizontally(w);
        rest = right;
        let (head, area) = panel.split_vertically(TITLE);
        title(
            &head,
            &section.name,
            "",
            if i == 0 { left as i32 } else { GAP as i32 },
        )?;
        let margins = Margins {
            left: if i == 0 { left } else { GAP },
            right: GAP,
            ..Margins::default()
        };
        let y_axis = y.in_panel(i);
        let mut c = chart(&area, &eccentricity_axis(&section.points), &y_axis, margins)?;
        point_guides(&mut c, &section.points)?;
        let mut drawn: Vec<(f64, String)> = Vec::new();
        for l in section.points.iter().flat_map(|p| &p.limits) {
            if scale.drawn(l) && !drawn.iter().any(|(y, _)| *y == l.value) {
                drawn.push((l.value, l.tag()));
            }
        }
        super::limit_lines(&mut c, &drawn)?;
        // Factors first and bending-only last: where the methods agree (a mode without
        // torsion), each marker still shows round the one drawn over it.
        for &m in methods.iter().rev() {
            let look = method_look(m);
            for run in series(case, m, section) {
                super::line(&mut c, &run, look, 2)?;
                super::markers(&c, &run, look)?;
            }
        }
    }
    Ok(())
}

/// Eccentricity across the section, from a little beyond the first point to a little beyond
/// the last (at least half a metre each side, so a lone point sits mid-panel).
fn eccentricity_axis(points: &[Panel]) -> Axis {
    let lo = points.iter().map(|p| p.e).fold(f64::INFINITY, f64::min);
    let hi = points.iter().map(|p| p.e).fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 0.0) };
    let pad = (0.1 * (hi - lo)).max(0.5);
    Axis::new(
        "eccentricity e from G [m]",
        axes::nice_range(lo - pad, hi + pad, 6),
        6,
    )
}

/// A dotted grey line at each point's eccentricity, its name centred at the top.
fn point_guides(c: &mut super::Chart, points: &[Panel]) -> Drawn {
    let (y0, y1) = (c.y_range().start, c.y_range().end);
    let guide = Look {
        colour: GREY,
        dash: Dash::Dotted,
        marker: Marker::Circle,
    };
    for p in points {
        super::line(c, &[(p.e, y0), (p.e, y1)], guide, 1)?;
        let area = c.plotting_area().strip_coord_spec();
        let origin = area.get_base_pixel();
        let at = c.backend_coord(&(p.e, y1));
        super::boxed(
            &area,
            &p.name,
            (at.0 - origin.0, at.1 - origin.1 + 3),
            13.0,
            (HPos::Center, VPos::Top),
        )?;
    }
    Ok(())
}
