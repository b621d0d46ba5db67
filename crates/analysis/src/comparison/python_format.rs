//! Numbers formatted as Python formats them (repr and %g), so that the report's tables and
//! JSON read as compare_roms.py's.

/// `x` as Python formats it with `{x:.{precision}g}`.
pub fn g(x: f64, precision: usize) -> String {
    if !x.is_finite() || x == 0.0 {
        return special(x, "");
    }
    let p = precision.max(1);
    let sci = format!("{:.*e}", p - 1, x);
    let (mantissa, exponent) = split_exponent(&sci);
    if exponent < -4 || exponent >= p as i32 {
        scientific(strip_zeros(mantissa), exponent)
    } else {
        let decimals = (p as i32 - 1 - exponent).max(0) as usize;
        strip_zeros(&format!("{x:.decimals$}")).to_string()
    }
}

/// `x` as Python prints a float (`{x}`, its repr): the shortest round-trip digits, in fixed
/// notation from 1e-4 to 1e16, scientific outside.
pub fn python_repr(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return special(x, ".0");
    }
    let sci = format!("{x:e}");
    let (mantissa, exponent) = split_exponent(&sci);
    if (-4..16).contains(&exponent) {
        let s = format!("{x}");
        if s.contains('.') { s } else { format!("{s}.0") }
    } else {
        scientific(mantissa, exponent)
    }
}

/// Python's text of nan, inf, -inf, and of a zero (with `zero_suffix`: "0" for `g`, "0.0"
/// for repr).
fn special(x: f64, zero_suffix: &str) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else if x.is_sign_negative() {
        format!("-0{zero_suffix}")
    } else {
        format!("0{zero_suffix}")
    }
}

/// Rust's `1.5e3` as mantissa and exponent.
fn split_exponent(sci: &str) -> (&str, i32) {
    let (mantissa, exponent) = sci.split_once('e').unwrap_or((sci, "0"));
    (mantissa, exponent.parse().unwrap_or(0))
}

/// Python's scientific notation: `1.5e+03`, at least two exponent digits.
fn scientific(mantissa: &str, exponent: i32) -> String {
    let sign = if exponent < 0 { '-' } else { '+' };
    format!("{mantissa}e{sign}{:02}", exponent.abs())
}

fn strip_zeros(s: &str) -> &str {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        s
    }
}
