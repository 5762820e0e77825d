//! Where a walker's body is on the deck over time: a polyline in (time, station, lateral).

use serde::Serialize;

use super::Place;
use crate::model::Deck;
use crate::plan::WalkPath;

/// A body's place at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TrackPoint {
    /// s from the start of the record.
    pub time: f64,
    /// Station along the walking axis, m.
    pub station: f64,
    /// Lateral offset from G, m, positive towards C.
    pub lateral: f64,
}

/// A body's places, linear in time between points, from the first point's time (when it
/// steps onto the deck) to the last one's (when it leaves). Two points at the same instant
/// are a jump: the later one holds from then on.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Track {
    points: Vec<TrackPoint>,
}

impl Track {
    /// A track through `points`, whose times must not decrease (at least one point).
    pub fn new(points: Vec<TrackPoint>) -> Track {
        assert!(!points.is_empty(), "a track has a point");
        assert!(
            points.windows(2).all(|w| w[1].time >= w[0].time),
            "track times do not decrease"
        );
        Track { points }
    }

    /// A walker's body on `path` from station `start` to `end` at `speed` m/s, from t = 0
    /// (the first heel strike of [`crate::solve::walk::walk`]): station s at |s − start| / v,
    /// with a point at every section crossed, between which the path's lateral position
    /// ([`WalkPath::lateral`]) is linear in station and so in time.
    pub fn walking(deck: &Deck, path: &WalkPath, start: f64, end: f64, speed: f64) -> Track {
        let (low, high) = (start.min(end), start.max(end));
        // Sections are in increasing station order.
        let mut crossed: Vec<f64> = (deck.sections.iter())
            .map(|s| s.station)
            .filter(|&s| s > low && s < high)
            .collect();
        if end < start {
            crossed.reverse();
        }
        let stations = std::iter::once(start)
            .chain(crossed)
            .chain(std::iter::once(end));
        Track::new(
            stations
                .map(|station| TrackPoint {
                    time: (station - start).abs() / speed,
                    station,
                    lateral: path.lateral(deck, station),
                })
                .collect(),
        )
    }

    /// When the body steps onto the deck, s.
    pub fn start(&self) -> f64 {
        self.points[0].time
    }

    /// When it leaves, s.
    pub fn end(&self) -> f64 {
        self.points[self.points.len() - 1].time
    }

    /// The place at `time` as [`Self::at`] gives it, with its rate of change (d station/dt,
    /// d lateral/dt, m/s) and the time until which that rate holds: the track's next point,
    /// or for ever after its last (where the place is held).
    #[inline]
    pub fn motion(&self, time: f64, cursor: &mut usize) -> (Place, [f64; 2], f64) {
        let place = self.at(time, cursor);
        let p = &self.points;
        let a = p[*cursor];
        match p.get(*cursor + 1) {
            _ if time < a.time => (place, [0.0; 2], a.time),
            Some(b) => {
                let span = b.time - a.time;
                let rate = [
                    (b.station - a.station) / span,
                    (b.lateral - a.lateral) / span,
                ];
                (place, rate, b.time)
            }
            None => (place, [0.0; 2], f64::INFINITY),
        }
    }

    /// The place at `time` (clamped to the track), searching on from `cursor`, the index of
    /// the segment the previous call found (times asked in increasing order cost O(1)).
    #[inline]
    pub fn at(&self, time: f64, cursor: &mut usize) -> Place {
        let p = &self.points;
        if *cursor >= p.len() || p[*cursor].time > time {
            *cursor = 0;
        }
        while *cursor + 1 < p.len() && p[*cursor + 1].time <= time {
            *cursor += 1;
        }
        let a = p[*cursor];
        let Some(&b) = p.get(*cursor + 1) else {
            return Place {
                station: a.station,
                lateral: a.lateral,
            };
        };
        let t = ((time - a.time) / (b.time - a.time)).clamp(0.0, 1.0);
        Place {
            station: a.station + t * (b.station - a.station),
            lateral: a.lateral + t * (b.lateral - a.lateral),
        }
    }
}
