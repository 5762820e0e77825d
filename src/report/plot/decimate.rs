//! Reducing a long time history to what a plot can show: the minimum and the maximum of each
//! pixel column, so every peak survives however many samples share a column, optionally
//! widened to a running window so that an oscillation too fast for the pixels is drawn as
//! its smooth envelope.

/// A history reduced to one `(time, low, high)` per drawn column, in time order.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// The column's centre time, or the sample time when samples are not reduced.
    pub time: Vec<f64>,
    pub low: Vec<f64>,
    pub high: Vec<f64>,
}

/// The min/max envelope of `values` sampled at increasing `time`, over `columns` equal time
/// columns from the first to the last sample. Histories that already fit (no more samples
/// than columns) are kept sample by sample with `low == high`. Empty columns are left out.
pub fn envelope(time: &[f64], values: &[f64], columns: usize) -> Envelope {
    let n = time.len().min(values.len());
    if n <= columns.max(1) {
        return Envelope {
            time: time[..n].to_vec(),
            low: values[..n].to_vec(),
            high: values[..n].to_vec(),
        };
    }
    let (t0, t1) = (time[0], time[n - 1]);
    let width = (t1 - t0) / columns as f64;
    let mut low = vec![f64::INFINITY; columns];
    let mut high = vec![f64::NEG_INFINITY; columns];
    for (&t, &v) in time.iter().zip(values).take(n) {
        let column = (((t - t0) / width) as usize).min(columns - 1);
        low[column] = low[column].min(v);
        high[column] = high[column].max(v);
    }
    let mut out = Envelope {
        time: Vec::with_capacity(columns),
        low: Vec::with_capacity(columns),
        high: Vec::with_capacity(columns),
    };
    for (k, (lo, hi)) in low.into_iter().zip(high).enumerate() {
        if lo <= hi {
            out.time.push(t0 + (k as f64 + 0.5) * width);
            out.low.push(lo);
            out.high.push(hi);
        }
    }
    out
}

/// [`envelope`] over `columns` columns, each widened to the extremes within `window` s of
/// its centre (half a window either side): the running envelope of an oscillation whose
/// period is `window`. Every sample still lies within the envelope of its own column.
pub fn running_envelope(time: &[f64], values: &[f64], columns: usize, window: f64) -> Envelope {
    let e = envelope(time, values, columns);
    let n = e.time.len();
    let (mut low, mut high) = (e.low.clone(), e.high.clone());
    let mut start = 0;
    let mut end = 0;
    for i in 0..n {
        let (from, to) = (e.time[i] - window / 2.0, e.time[i] + window / 2.0);
        while e.time[start] < from {
            start += 1;
        }
        while end + 1 < n && e.time[end + 1] <= to {
            end += 1;
        }
        for j in start..=end.max(start) {
            low[i] = low[i].min(e.low[j]);
            high[i] = high[i].max(e.high[j]);
        }
    }
    Envelope {
        time: e.time,
        low,
        high,
    }
}

/// The sample with the largest magnitude: `(time, value)`, `None` when empty.
pub fn peak(time: &[f64], values: &[f64]) -> Option<(f64, f64)> {
    time.iter()
        .zip(values)
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .map(|(&t, &v)| (t, v))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A decaying 3.38 Hz oscillation with one spike, sampled every 5 ms for 60 s.
    fn history() -> (Vec<f64>, Vec<f64>) {
        let time: Vec<f64> = (0..12_000).map(|i| i as f64 * 0.005).collect();
        let mut values: Vec<f64> = time
            .iter()
            .map(|t| (std::f64::consts::TAU * 3.38 * t).sin() * (-t / 30.0).exp())
            .collect();
        values[7_777] = -2.5;
        (time, values)
    }

    #[test]
    fn the_envelope_keeps_every_extreme_and_fits_the_columns() {
        let (time, values) = history();
        let e = envelope(&time, &values, 700);
        assert_eq!(e.time.len(), 700);
        let max = values.iter().copied().fold(f64::MIN, f64::max);
        let min = values.iter().copied().fold(f64::MAX, f64::min);
        assert_eq!(e.high.iter().copied().fold(f64::MIN, f64::max), max);
        assert_eq!(e.low.iter().copied().fold(f64::MAX, f64::min), min);
        assert_eq!(min, -2.5, "the one-sample spike survives");
        // Each column bounds the samples that fall in it.
        let width = time[time.len() - 1] / 700.0;
        for (i, (&t, &v)) in time.iter().zip(&values).enumerate().step_by(97) {
            let k = ((t / width) as usize).min(699);
            assert!(e.low[k] <= v && v <= e.high[k], "sample {i}");
        }
        assert!(e.time.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn short_histories_are_kept_sample_by_sample() {
        let time = [0.0, 0.1, 0.2];
        let values = [1.0, -1.0, 0.5];
        let e = envelope(&time, &values, 700);
        assert_eq!(e.time, time);
        assert_eq!(e.low, values);
        assert_eq!(e.high, values);
        assert_eq!(envelope(&[], &[], 10).time.len(), 0);
    }

    #[test]
    fn the_running_envelope_is_smooth_and_bounds_the_record() {
        let (time, values) = history();
        let period = 1.0 / 3.38;
        let e = running_envelope(&time, &values, 700, period);
        let plain = envelope(&time, &values, 700);
        assert_eq!(e.time, plain.time);
        for i in 0..e.time.len() {
            assert!(e.high[i] >= plain.high[i] && e.low[i] <= plain.low[i]);
        }
        assert_eq!(e.low.iter().copied().fold(f64::MAX, f64::min), -2.5);
        // Away from the spike, the upper envelope of the decaying sine is the decay itself.
        let i = 600;
        let t = e.time[i];
        assert!(
            (e.high[i] - (-(t - period / 2.0) / 30.0).exp()).abs() < 0.01,
            "{}",
            e.high[i]
        );
        // A window narrower than a column changes nothing.
        assert_eq!(running_envelope(&time, &values, 700, 1e-6), plain);
    }

    #[test]
    fn the_peak_is_the_largest_magnitude() {
        let (time, values) = history();
        assert_eq!(peak(&time, &values), Some((7_777.0 * 0.005, -2.5)));
        assert_eq!(peak(&[], &[]), None);
    }
}
