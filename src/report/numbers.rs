//! How numbers read in the text and Markdown reports.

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
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
        s[1..].to_owned()
    } else {
        s
    }
}

/// A signed percentage with one decimal: `+0.1 %`, `-21.0 %`, and `0.0 %` for what rounds
/// to zero (never `-0.0 %`).
pub fn percent(x: f64) -> String {
    if (x * 10.0).round() == 0.0 {
        "0.0 %".into()
    } else {
        format!("{x:+.1} %")
    }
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
    }
}
