//! One verification check = one row of `checks.csv`, plus the error metrics and the exact
//! hex-float encoding of inputs.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The columns of `checks.csv`, in order.
pub const CHECK_COLUMNS: [&str; 13] = [
    "case",
    "surface",
    "formula",
    "method",
    "oracle",
    "sample",
    "metric",
    "error",
    "tolerance",
    "pass",
    "value",
    "reference",
    "input",
];

/// One row of `checks.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Check {
    pub case: String,
    pub surface: String,
    /// Lecture label, e.g. `4.1a`, or a standard form, e.g. `4.1-std`.
    pub formula: String,
    /// How the derivatives were obtained (`analytic`, `autodiff`, `fd-h1e-5`) or `exact`.
    pub method: String,
    /// What the value is compared with: `closed-form`, `implicit`, `parametric`, ...
    pub oracle: String,
    pub sample: usize,
    /// `rel`, `angle`, `residual`, `nonzero`, `ulp`.
    pub metric: String,
    pub error: f64,
    pub tolerance: f64,
    pub pass: bool,
    pub value: String,
    pub reference: String,
    /// The sample's exact inputs as hex floats.
    pub input: String,
}

/// Exact hex-float text of an f64, e.g. `0x1.8p+1` for 3.0 (C99 `%a` style).
pub fn hex(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let bits = x.to_bits();
    let sign = if bits >> 63 == 1 { "-" } else { "" };
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let mant = bits & ((1u64 << 52) - 1);
    if exp == 0 && mant == 0 {
        return format!("{sign}0x0p+0");
    }
    let (lead, e) = if exp == 0 {
        (0, -1022)
    } else {
        (1, exp - 1023)
    };
    let mut digits = format!("{mant:013x}");
    while digits.ends_with('0') {
        digits.pop();
    }
    if digits.is_empty() {
        format!("{sign}0x{lead}p{e:+}")
    } else {
        format!("{sign}0x{lead}.{digits}p{e:+}")
    }
}

/// Parse the output of [`hex`] back to the exact f64.
pub fn parse_hex(s: &str) -> Option<f64> {
    let (neg, body) = match s.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, s),
    };
    let body = body.strip_prefix("0x")?;
    let (m, e) = body.split_once('p')?;
    let e: i32 = e.parse().ok()?;
    let (lead, frac) = m.split_once('.').unwrap_or((m, ""));
    let mut v = u64::from_str_radix(lead, 16).ok()? as f64;
    let mut scale = 1.0 / 16.0;
    for ch in frac.chars() {
        v += ch.to_digit(16)? as f64 * scale;
        scale /= 16.0;
    }
    let r = v * 2f64.powi(e);
    Some(if neg { -r } else { r })
}

/// Hex text of a 3-vector: `x,y,z`.
pub fn hex3(v: &Vector3<f64>) -> String {
    format!("{},{},{}", hex(v[0]), hex(v[1]), hex(v[2]))
}

/// Decimal text for the value/reference columns (17 significant digits round-trip).
pub fn num(x: f64) -> String {
    format!("{x:.16e}")
}

/// Decimal text of a vector.
pub fn num3(v: &Vector3<f64>) -> String {
    format!("{} {} {}", num(v[0]), num(v[1]), num(v[2]))
}

/// Relative error with an absolute floor: |v − r| / max(|r|, floor). NaN/Inf give +Inf.
pub fn rel_error(v: f64, r: f64, floor: f64) -> f64 {
    let e = (v - r).abs() / r.abs().max(floor);
    if e.is_finite() {
        e
    } else {
        f64::INFINITY
    }
}

/// Distance in units in the last place of `r` (f64), measured against a more precise reference `r`.
pub fn ulp_error(v: f64, r: f64) -> f64 {
    if r == 0.0 || !r.is_finite() {
        return if v == r { 0.0 } else { f64::INFINITY };
    }
    let e = r.abs().log2().floor() as i32;
    let ulp = 2f64.powi(e - 52);
    (v - r).abs() / ulp
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hex_round_trips() {
        for &x in &[
            3.0,
            0.1,
            -1e-300,
            5e-324,
            1e300,
            -0.0,
            1.0,
            std::f64::consts::PI,
        ] {
            let h = hex(x);
            assert_eq!(
                parse_hex(&h).map(f64::to_bits),
                Some(x.to_bits()),
                "{x} -> {h}"
            );
        }
        assert_eq!(hex(3.0), "0x1.8p+1");
        assert_eq!(hex(1.0), "0x1p+0");
    }

    #[test]
    fn errors() {
        assert_eq!(rel_error(1.0, 0.0, 1e-3), 1000.0);
        assert_eq!(rel_error(f64::NAN, 1.0, 1e-3), f64::INFINITY);
        assert_eq!(ulp_error(1.0 + f64::EPSILON, 1.0), 1.0);
    }
}
