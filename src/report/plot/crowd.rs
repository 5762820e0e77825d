//! The paper's Figure 11 for a crowd case: the mean over the Monte Carlo runs of the peak
//! acceleration against density with the 95 % confidence interval of the mean (a band, or an
//! error bar for a single density), one panel per response point on one scale, per framework,
//! with the limits drawn; and the mean walking speed against Weidmann's law.

use super::limits::{Panel, Scale};
use super::style::{BLUE, INK, Look, method_label, method_look};
use super::{Axis, Drawn, Margins, Swatch, WIDTH, axes, chart, legend, title};
use crate::report::CrowdReport;
use crate::report::numbers::sig;
use crate::solve::results::SpeedAtDensity;
use crate::vocab::Method;

const LEGEND: u32 = 34;
const TITLE: u32 = 28;
const HEIGHT: u32 = 440;
/// Half the gap between panels, px: room for the tick labels at their ends.
const GAP: u32 = 20;
/// Room right of the last panel for the limits' values, px.
const RIGHT: u32 = 44;
/// Opacity of the interval bands.
const BAND: f64 = 0.22;

/// The mean peak acceleration at one density and the 95 % confidence interval of that mean.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Spread {
    density: f64,
    mean: f64,
    /// The interval's ends, the lower one clipped at 0 (a peak is never negative); both the
    /// mean for a single run, which has no interval.
    low: f64,
    high: f64,
    /// Whether the t-interval reached below 0 and was clipped.
    clipped: bool,
}

/// The [`Spread`] per density for `method` at `point` of `section`.
fn series(crowd: &CrowdReport, method: Method, section: &str, point: &str) -> Vec<Spread> {
    crowd
        .densities
        .iter()
        .filter_map(|d| {
            let r = d
                .results
                .iter()
                .find(|r| r.method == method && r.section == section)?;
            let s = r.points.get(point)?.peak_accel?;
            let (low, high) = s.ci.map_or((s.mean, s.mean), |u| (u.mean.low, u.mean.high));
            Some(Spread {
                density: d.density_ped_m2,
                mean: s.mean,
                low: low.max(0.0),
                high,
                clipped: low < 0.0,
            })
        })
        .collect()
}

/// Figure 11 for `crowd` at `section`: `methods` compared at each of `points`.
pub fn accelerations(
    crowd: &CrowdReport,
    section: &str,
    points: &[Panel],
    methods: &[Method],
) -> Drawn<String> {
    let name = format!(
        "crowd peak acceleration against density {} {section}",
        crowd.case
    );
    super::svg((WIDTH, HEIGHT), &name, |root| {
        let densities: Vec<f64> = crowd.densities.iter().map(|d| d.density_ped_m2).collect();
        let x = density_axis(&densities);
        let largest = points
            .iter()
            .flat_map(|p| {
                methods
                    .iter()
                    .flat_map(|&m| series(crowd, m, section, &p.name))
            })
            .map(|s| s.high)
            .fold(0.0, f64::max);
        let clipped = points.iter().any(|p| {
            (methods.iter()).any(|&m| series(crowd, m, section, &p.name).iter().any(|s| s.clipped))
        });
        let scale = Scale::new(points, largest);
        let y = Axis::new(
            "mean peak a [m/s²]",
            axes::nice_range(0.0, 1.05 * scale.top(), 5),
            5,
        );

        let (strip, body) = root.split_vertically(LEGEND);
        let mut keys: Vec<(Swatch, String)> = methods
            .iter()
            .map(|&m| (Swatch::Line(method_look(m)), method_label(m).to_owned()))
            .collect();
        let interval = if clipped {
            "95 % CI of the mean, clipped at 0"
        } else {
            "95 % CI of the mean"
        };
        keys.push((Swatch::Band(INK, BAND, None), interval.into()));
        keys.extend(scale.keys());
        legend(&strip, &keys, 78)?;

        // The first panel carries the y axis; all share its scale.
        let left = 78;
        let share = (WIDTH - left - RIGHT) / points.len().max(1) as u32;
        let mut rest = body;
        for (i, p) in points.iter().enumerate() {
            let w = share
                + if i == 0 { left } else { 0 }
                + if i + 1 == points.len() { RIGHT } else { 0 };
            let (panel, right) = rest.split_horizontally(w);
            rest = right;
            let (head, area) = panel.split_vertically(TITLE);
            let what = format!("e = {} m", axes::signed(p.e));
            title(
                &head,
                &p.name,
                &what,
                if i == 0 { left as i32 } else { GAP as i32 },
            )?;
            // The last panel names the limits in its right margin, clear of the data.
            let last = i + 1 == points.len();
            let margins = Margins {
                left: if i == 0 { left } else { GAP },
                right: if last { RIGHT } else { GAP },
                ..Margins::default()
            };
            let y_axis = if i == 0 {
                y.clone()
            } else {
                Axis {
                    title: String::new(),
                    ..y.clone()
                }
            };
            let mut c = chart(&area, &x, &y_axis, margins)?;
            for &m in methods {
                let look = method_look(m);
                let s = series(crowd, m, section, &p.name);
                if let [one] = s[..] {
                    // A band over one density has no width: an error bar instead.
                    super::error_bar(&mut c, one.density, (one.low, one.high), look.colour)?;
                    continue;
                }
                let upper: Vec<(f64, f64)> = s.iter().map(|s| (s.density, s.high)).collect();
                let lower: Vec<(f64, f64)> = s.iter().map(|s| (s.density, s.low)).collect();
                super::band(&mut c, &upper, &lower, look.colour, BAND)?;
            }
            for &m in methods {
                let look = method_look(m);
                let means: Vec<(f64, f64)> = series(crowd, m, section, &p.name)
                    .iter()
                    .map(|s| (s.density, s.mean))
                    .collect();
                super::line(&mut c, &means, look, 2)?;
                super::markers(&c, &means, look)?;
            }
            let drawn: Vec<_> = p.limits.iter().filter(|l| scale.drawn(l)).collect();
            for l in &drawn {
                super::limit_line(&mut c, l.value, "")?;
            }
            if last {
                let labels: Vec<(f64, String)> =
                    drawn.iter().map(|l| (l.value, sig(l.value, 3))).collect();
                super::right_margin_labels(&area, &c, &labels)?;
            }
        }
        Ok(())
    })
}

/// Density from 0 to a whole step past the densest crowd.
fn density_axis(densities: &[f64]) -> Axis {
    let max = densities.iter().copied().fold(0.0, f64::max);
    Axis::new("density [ped/m²]", axes::nice_range(0.0, max * 1.04, 8), 8)
}

/// Mean walking speed per density (markers) against Weidmann's law (`weidmann` samples).
pub fn speeds(crowd: &CrowdReport, weidmann: &[SpeedAtDensity]) -> Drawn<String> {
    let width = 600;
    let name = format!("walking speed against density {}", crowd.case);
    super::svg((width, 380), &name, |root| {
        let densities: Vec<f64> = crowd.densities.iter().map(|d| d.density_ped_m2).collect();
        let x = density_axis(&densities);
        let top = crowd
            .densities
            .iter()
            .map(|d| d.mean_speed_m_s)
            .chain(weidmann.iter().map(|w| w.speed))
            .fold(0.0, f64::max);
        let y = Axis::new(
            "mean walking speed [m/s]",
            axes::nice_range(0.0, 1.05 * top, 5),
            5,
        );
        let simulated = Look::solid(BLUE);
        let law = Look::solid(INK);
        let (strip, body) = root.split_vertically(LEGEND);
        legend(
            &strip,
            &[
                (Swatch::Line(simulated), "simulated mean".into()),
                (Swatch::Plain(law), "Weidmann (1993)".into()),
            ],
            78,
        )?;
        let mut c = chart(&body, &x, &y, Margins::default())?;
        let curve: Vec<(f64, f64)> = weidmann
            .iter()
            .filter(|w| w.density <= x.range.1)
            .map(|w| (w.density, w.speed))
            .collect();
        super::line(&mut c, &curve, law, 2)?;
        let means: Vec<(f64, f64)> = crowd
            .densities
            .iter()
            .map(|d| (d.density_ped_m2, d.mean_speed_m_s))
            .collect();
        super::markers(&c, &means, simulated)?;
        Ok(())
    })
}
