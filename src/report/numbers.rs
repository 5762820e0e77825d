//! How numbers read: every report format, the plots and `fbs check`'s summary write their
//! numbers with these, so a value rounds and signs the same way wherever it appears. Nothing
//! that rounds to zero is ever written with a sign.

/// The minus sign a number is written with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Minus {
    /// `-`: the text and Markdown tables, which readers copy into other tools.
    Hyphen,
    /// `−` (U+2212): typeset text, the plots and the summary.
    True,
}

/// `x` with `decimals` decimals, the minus sign `minus`, and no sign on what rounds to zero.
pub fn fixed(x: f64, decimals: usize, minus: Minus) -> String {
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if is_zero(rest) => rest.to_owned(),
        Some(rest) if minus == Minus::True => format!("−{rest}"),
        _ => s,
    }
}

/// `x` with `decimals` decimals and its sign, `+` included: `+2.19`, `−1.81`; `0.00` for what
/// rounds to zero.
pub fn signed(x: f64, decimals: usize, minus: Minus) -> String {
    let s = fixed(x, decimals, minus);
    if is_zero(&s) || s.starts_with(['-', '−']) {
        s
    } else {
        format!("+{s}")
    }
}

fn is_zero(digits: &str) -> bool {
    digits.chars().all(|c| c == '0' || c == '.')
}

/// `x` with `digits` significant digits in plain decimal notation: `0.0406`, `1.21`, `40.9`.
pub fn sig(x: f64, digits: i32) -> String {
    if !x.is_finite() {
        return "—".into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let magnitude = x.abs().log10().floor() as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    fixed(x, decimals, Minus::Hyphen)
}

/// A crowd statistic as the tables show it: `2.03 ± 0.15 [1.9, 2.2]`, the mean ± sd and the
/// 95 % confidence interval of the mean (left out for a single run). Every crowd statistic is
/// of a quantity that is never negative (a peak, a speed), so a t-interval reaching below 0
/// (few runs, a wide spread) is shown clipped there, and says so: `[0 (clipped), 15]`.
pub fn mean_sd(stats: &crate::solve::results::Stats) -> String {
    let shown = format!("{} ± {}", sig(stats.mean, 3), sig(stats.sd, 2));
    match stats.ci {
        Some(u) => format!(
            "{shown} [{}, {}]",
            clipped_low(u.mean.low),
            sig(u.mean.high, 2)
        ),
        None => shown,
    }
}

/// The lower end of the interval of a non-negative quantity: `0 (clipped)` below 0.
pub fn clipped_low(low: f64) -> String {
    if low < 0.0 {
        "0 (clipped)".into()
    } else {
        sig(low, 2)
    }
}

/// A signed percentage with one decimal: `+0.1 %`, `-21.0 %`, and `0.0 %` for what rounds
/// to zero (never `-0.0 %`).
pub fn percent(x: f64) -> String {
    format!("{} %", signed(x, 1, Minus::Hyphen))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        assert_eq!(sig(0.040_61, 3), "0.0406");
        assert_eq!(sig(1.2149, 3), "1.21");
        assert_eq!(sig(40_912.0, 3), "40912");
        assert_eq!(sig(0.7, 3), "0.700");
        assert_eq!(sig(-0.000_01, 1), "-0.00001");
        assert_eq!(sig(0.0, 3), "0");
        assert_eq!(sig(f64::NAN, 3), "—");
        assert_eq!(percent(0.1234), "+0.1 %");
        assert_eq!(percent(-21.0), "-21.0 %");
        assert_eq!(percent(-0.04), "0.0 %");
        assert_eq!(fixed(-1.234, 2, Minus::True), "−1.23");
        assert_eq!(fixed(-0.001, 2, Minus::True), "0.00");
        assert_eq!(signed(2.19, 2, Minus::True), "+2.19");
        assert_eq!(signed(-0.004, 2, Minus::True), "0.00");
        assert_eq!(clipped_low(-5.7), "0 (clipped)");
        assert_eq!(clipped_low(0.91), "0.91");
    }
}
