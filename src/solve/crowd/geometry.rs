//! The deck in developed coordinates: station `x` along the walking axis and lateral offset
//! `y` from the centre of mass G, with the walls at the deck edges A and C piecewise linear
//! between sections.

use crate::model::Deck;

/// The walkable strip between the deck edges, in developed coordinates.
///
/// The strip is closed into a ring for the simulation: a pedestrian leaving at the last station
/// re-enters at the first, and pedestrians near the end see those near the start ahead of them,
/// as they would see the next stretch of path (the standard periodic boundary of speed–density
/// studies). The walls are `y = a(x)` (edge A, below) and `y = c(x)` (edge C, above).
#[derive(Debug, Clone, PartialEq)]
pub struct Walls {
    stations: Vec<f64>,
    a: Vec<f64>,
    c: Vec<f64>,
    /// Per segment k, from station k to k + 1: its ends, slopes and norms in one place, so
    /// that a look-up reads one record.
    segments: Vec<Segment>,
    /// Segment at the start of each `bin`-long stretch of the ring, for O(1) look-up.
    lookup: Vec<u32>,
    bin: f64,
}

/// One segment of the walls between two sections: stations, offsets of A and C at both
/// ends, the slopes of A and C and their 1/√(1 + slope²).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    x0: f64,
    x1: f64,
    a0: f64,
    a1: f64,
    c0: f64,
    c1: f64,
    slope_a: f64,
    slope_c: f64,
    norm_a: f64,
    norm_c: f64,
}

/// The walls at one station: positions and slopes `dy/dx` of both edges, and
/// `1/√(1 + slope²)`, which turns a lateral gap into a perpendicular distance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallsAt {
    pub a: f64,
    pub c: f64,
    pub slope_a: f64,
    pub slope_c: f64,
    pub norm_a: f64,
    pub norm_c: f64,
}

impl Walls {
    /// Walls at the edge offsets A and C of the deck's sections.
    pub fn from_deck(deck: &Deck) -> Self {
        Walls::new(
            deck.column(|s| s.station),
            deck.column(|s| s.a),
            deck.column(|s| s.c),
        )
    }

    /// A straight corridor of constant width with G on its centreline, from station 0.
    pub fn rectangle(length: f64, width: f64) -> Self {
        Walls::new(
            vec![0.0, length],
            vec![-0.5 * width; 2],
            vec![0.5 * width; 2],
        )
    }

    /// Walls through the given stations (at least two, strictly increasing) with `a < c`.
    pub fn new(stations: Vec<f64>, a: Vec<f64>, c: Vec<f64>) -> Self {
        assert!(stations.len() >= 2 && stations.len() == a.len() && a.len() == c.len());
        assert!(stations.windows(2).all(|w| w[0] < w[1]));
        assert!(a.iter().zip(&c).all(|(a, c)| a < c));
        let segments = (1..stations.len())
            .map(|k| {
                let dx = stations[k] - stations[k - 1];
                let sa = (a[k] - a[k - 1]) / dx;
                let sc = (c[k] - c[k - 1]) / dx;
                Segment {
                    x0: stations[k - 1],
                    x1: stations[k],
                    a0: a[k - 1],
                    a1: a[k],
                    c0: c[k - 1],
                    c1: c[k],
                    slope_a: sa,
                    slope_c: sc,
                    norm_a: 1.0 / (1.0 + sa * sa).sqrt(),
                    norm_c: 1.0 / (1.0 + sc * sc).sqrt(),
                }
            })
            .collect();
        let length = stations[stations.len() - 1] - stations[0];
        let shortest = stations
            .windows(2)
            .map(|w| w[1] - w[0])
            .fold(f64::INFINITY, f64::min);
        let bins = ((length / shortest).ceil() as usize).clamp(1, 1 << 16);
        let bin = length / bins as f64;
        let lookup = (0..bins)
            .map(|b| {
                let x = stations[0] + b as f64 * bin;
                (stations
                    .partition_point(|&st| st <= x)
                    .clamp(1, stations.len() - 1)
                    - 1) as u32
            })
            .collect();
        Walls {
            stations,
            a,
            c,
            segments,
            lookup,
            bin,
        }
    }

    /// First station, m.
    pub fn start(&self) -> f64 {
        self.stations[0]
    }

    /// Last station, m.
    pub fn end(&self) -> f64 {
        self.stations[self.stations.len() - 1]
    }

    /// Length of the ring, m.
    pub fn length(&self) -> f64 {
        self.end() - self.start()
    }

    /// Walkable area ∫ (c − a) dx, m² (the same trapezoidal rule as [`Deck::area`]).
    pub fn area(&self) -> f64 {
        (1..self.stations.len())
            .map(|k| {
                let w0 = self.c[k - 1] - self.a[k - 1];
                let w1 = self.c[k] - self.a[k];
                0.5 * (w0 + w1) * (self.stations[k] - self.stations[k - 1])
            })
            .sum()
    }

    /// The lowest A and highest C over the whole deck, m.
    pub fn lateral_bounds(&self) -> (f64, f64) {
        let lo = self.a.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = self.c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    }

    /// The walls at station `x` (clamped to the deck).
    pub fn at(&self, x: f64) -> WallsAt {
        let last = self.segments.len() - 1;
        // A station before the start goes to bin 0 (the cast saturates).
        let b = ((x - self.stations[0]) / self.bin) as usize;
        // The bin's first segment, then forward past any section inside the bin.
        let mut k = self.lookup[b.min(self.lookup.len() - 1)] as usize;
        while k < last && self.segments[k].x1 <= x {
            k += 1;
        }
        let g = &self.segments[k];
        let t = ((x - g.x0) / (g.x1 - g.x0)).clamp(0.0, 1.0);
        WallsAt {
            a: g.a0 + t * (g.a1 - g.a0),
            c: g.c0 + t * (g.c1 - g.c0),
            slope_a: g.slope_a,
            slope_c: g.slope_c,
            norm_a: g.norm_a,
            norm_c: g.norm_c,
        }
    }

    /// Brings a station back onto the ring `[start, end)`.
    pub fn wrap(&self, x: f64) -> f64 {
        let l = self.length();
        let r = (x - self.start()).rem_euclid(l);
        // rem_euclid can round up to exactly `l` for tiny negative inputs.
        self.start() + if r >= l { 0.0 } else { r }
    }

    /// The shortest signed separation `x2 − x1` around the ring, in `[−L/2, L/2)`.
    pub fn separation(&self, x1: f64, x2: f64) -> f64 {
        let l = self.length();
        let d = x2 - x1;
        d - l * (d / l + 0.5).floor()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn widening() -> Walls {
        Walls::new(
            vec![0.0, 10.0, 20.0, 30.0],
            vec![-1.5, -1.5, -2.0, -1.5],
            vec![1.5, 1.5, 2.5, 1.5],
        )
    }

    #[test]
    fn area_is_the_trapezoidal_integral_of_the_width() {
        let w = widening();
        assert!((w.area() - (30.0 + 37.5 + 37.5)).abs() < 1e-12);
        assert!((Walls::rectangle(83.0, 3.5).area() - 290.5).abs() < 1e-12);
    }

    #[test]
    fn walls_interpolate_linearly_with_their_slopes() {
        let w = widening().at(15.0);
        assert!((w.a + 1.75).abs() < 1e-12 && (w.c - 2.0).abs() < 1e-12);
        assert!((w.slope_a + 0.05).abs() < 1e-12 && (w.slope_c - 0.1).abs() < 1e-12);
        let end = widening().at(30.0);
        assert_eq!((end.a, end.c), (-1.5, 1.5));
        assert_eq!(widening().at(-4.0).a, -1.5);
    }

    #[test]
    fn the_lookup_finds_the_segment_of_every_station() {
        // Uneven sections, as on the Bumerang deck's curve.
        let st = vec![0.0, 2.25, 4.5, 6.777, 9.055, 11.333, 13.0, 30.0];
        let a: Vec<f64> = st.iter().map(|s| -1.5 - 0.01 * s).collect();
        let c: Vec<f64> = st.iter().map(|s| 1.5 + 0.02 * (s * 0.7).sin()).collect();
        let w = Walls::new(st.clone(), a.clone(), c.clone());
        for k in 0..=3100 {
            let x = -0.5 + k as f64 * 0.01;
            let xc = x.clamp(0.0, 30.0);
            let seg = st.partition_point(|&s| s <= xc).clamp(1, st.len() - 1) - 1;
            let t = (xc - st[seg]) / (st[seg + 1] - st[seg]);
            let at = w.at(x);
            assert!(
                (at.a - (a[seg] + t * (a[seg + 1] - a[seg]))).abs() < 1e-12,
                "x = {x}"
            );
            assert!(
                (at.c - (c[seg] + t * (c[seg + 1] - c[seg]))).abs() < 1e-12,
                "x = {x}"
            );
        }
    }

    #[test]
    fn the_ring_wraps_and_measures_the_shortest_way_round() {
        let w = widening();
        assert_eq!(w.wrap(31.0), 1.0);
        assert_eq!(w.wrap(-1.0), 29.0);
        assert_eq!(w.wrap(30.0), 0.0);
        assert_eq!(w.wrap(-1e-18), 0.0);
        assert!((w.separation(29.0, 1.0) - 2.0).abs() < 1e-12);
        assert!((w.separation(1.0, 29.0) + 2.0).abs() < 1e-12);
        assert!((w.separation(5.0, 7.5) - 2.5).abs() < 1e-12);
    }
}
