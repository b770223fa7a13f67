//! Exact text for f64: C99 `%a`-style hex floats (`0x1.8p+1` for 3.0), their parser, and
//! [`Num`], the number type of case files, which accepts a TOML number or a hex-float
//! string, so a worst input printed by a report can be pasted back into a case.

use serde::{Deserialize, Deserializer};

/// Exact hex-float text of an f64, e.g. `0x1.8p+1` for 3.0; `inf`, `-inf`, `nan`.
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
    let (lead, e) = if exp == 0 { (0, -1022) } else { (1, exp - 1023) };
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

/// Parse a hex float (`[-]0x<hex>[.<hex>]p<exp>`, any hex digits, exact when the value is
/// representable, correctly rounded otherwise) or `inf`, `-inf`, `nan`.
pub fn parse_hex(s: &str) -> Option<f64> {
    let s = s.trim();
    match s {
        "inf" | "+inf" => return Some(f64::INFINITY),
        "-inf" => return Some(f64::NEG_INFINITY),
        "nan" => return Some(f64::NAN),
        _ => {}
    }
    let (neg, body) = match s.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, s.strip_prefix('+').unwrap_or(s)),
    };
    let body = body.strip_prefix("0x").or_else(|| body.strip_prefix("0X"))?;
    let (m, e) = body.split_once(['p', 'P'])?;
    let e: i64 = e.parse().ok()?;
    let (lead, frac) = m.split_once('.').unwrap_or((m, ""));
    if lead.is_empty() && frac.is_empty() {
        return None;
    }
    // Mantissa digits as an integer (at most 64 significant bits kept, the rest sticky).
    let mut mant: u128 = 0;
    let mut shift: i64 = 0; // binary exponent adjustment
    let mut sticky = false;
    for (i, ch) in lead.chars().chain(frac.chars()).enumerate() {
        let d = ch.to_digit(16)? as u128;
        if mant >> 120 == 0 {
            mant = mant * 16 + d;
            if i >= lead.len() {
                shift -= 4;
            }
        } else {
            sticky |= d != 0;
            if i < lead.len() {
                shift += 4;
            }
        }
    }
    let e = e.checked_add(shift)?;
    if mant == 0 {
        return Some(if neg { -0.0 } else { 0.0 });
    }
    // Round mant·2^e to f64: normalise to 53 bits with round-half-even.
    let bits = 128 - mant.leading_zeros() as i64; // mant in [2^(bits-1), 2^bits)
    let mut exp2 = e + bits - 1; // value in [2^exp2, 2^(exp2+1))
    let keep = if exp2 < -1022 { 53 - (-1022 - exp2) } else { 53 };
    if keep <= 0 {
        // Below half the smallest subnormal (or exactly half: ties to even = 0).
        let half = keep == 0 && (mant.is_power_of_two() && !sticky);
        let v = if keep == 0 && !half { 5e-324 } else { 0.0 };
        return Some(if neg { -v } else { v });
    }
    let drop = bits - keep;
    let mut q = if drop > 0 { mant >> drop } else { mant << (-drop) };
    if drop > 0 {
        let rem = mant & ((1u128 << drop) - 1);
        let halfway = 1u128 << (drop - 1);
        if rem > halfway || (rem == halfway && (sticky || q & 1 == 1)) {
            q += 1;
        }
        if q >> keep != 0 {
            q >>= 1;
            exp2 += 1;
        }
    }
    let v = (q as f64) * pow2(exp2 - (keep - 1));
    if v.is_infinite() {
        return Some(if neg { f64::NEG_INFINITY } else { f64::INFINITY });
    }
    Some(if neg { -v } else { v })
}

/// 2^n for any n (in steps, so intermediate powers never overflow or underflow early).
fn pow2(n: i64) -> f64 {
    let mut v = 1.0f64;
    let mut left = n;
    while left != 0 {
        let step = left.clamp(-1000, 1000);
        v *= 2f64.powi(step as i32);
        left -= step;
    }
    v
}

/// A number in a case file: a TOML float or integer, or a string holding a hex float
/// (`"0x1.8p+0"`), `"inf"`, `"-inf"` or `"nan"` (fields that need finite values refuse the
/// last three with the field's name).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Num(pub f64);

impl Num {
    /// The number.
    pub fn get(self) -> f64 {
        self.0
    }
}

impl From<Num> for f64 {
    fn from(n: Num) -> f64 {
        n.0
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Num, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Num;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a number, or a hex-float string such as \"0x1.8p+0\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<Num, E> {
                Ok(Num(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<Num, E> {
                Ok(Num(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<Num, E> {
                Ok(Num(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Num, E> {
                parse_hex(v).map(Num).ok_or_else(|| {
                    E::custom(format!(
                        "`{v}` is not a hex float; accepted are numbers and strings such as \"0x1.8p+0\", \"-0x1p-1074\", \"inf\""
                    ))
                })
            }
        }
        d.deserialize_any(V)
    }
}

/// Bytes as lowercase hex, two digits each: the one encoder of digests (case files, run
/// manifests) and of binary rows crossing a worker's pipe.
pub fn bytes_hex(b: &[u8]) -> String {
    const DIGITS: &[u8; 16] = b"0123456789abcdef";
    let mut s = String::with_capacity(2 * b.len());
    for x in b {
        s.push(DIGITS[usize::from(x >> 4)] as char);
        s.push(DIGITS[usize::from(x & 15)] as char);
    }
    s
}

/// The bytes of [`bytes_hex`]'s text; Err on an odd length or a non-hex digit.
pub fn hex_bytes(s: &str) -> Result<Vec<u8>, String> {
    if !s.len().is_multiple_of(2) {
        return Err(format!("hex text of odd length {}", s.len()));
    }
    (0..s.len() / 2)
        .map(|i| {
            let pair = s.get(2 * i..2 * i + 2).ok_or("hex text with a non-ASCII character")?;
            u8::from_str_radix(pair, 16).map_err(|e| format!("hex pair `{pair}`: {e}"))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bytes_round_trip_through_hex() {
        let b: Vec<u8> = (0..=255).collect();
        let h = bytes_hex(&b);
        assert_eq!(&h[..8], "00010203");
        assert_eq!(&h[h.len() - 4..], "feff");
        assert_eq!(hex_bytes(&h).unwrap(), b);
        assert!(hex_bytes("abc").is_err() && hex_bytes("zz").is_err() && hex_bytes("é0").is_err());
    }

    #[test]
    fn hex_round_trips() {
        for &x in &[
            3.0,
            0.1,
            -1e-300,
            5e-324,
            2.2250738585072014e-308,
            1e300,
            f64::MAX,
            -0.0,
            1.0,
            std::f64::consts::PI,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let h = hex(x);
            assert_eq!(parse_hex(&h).map(f64::to_bits), Some(x.to_bits()), "{x} -> {h}");
        }
        assert!(parse_hex("nan").unwrap().is_nan());
        assert_eq!(hex(3.0), "0x1.8p+1");
        assert_eq!(hex(1.0), "0x1p+0");
    }

    #[test]
    fn hex_parses_other_spellings_and_rounds() {
        assert_eq!(parse_hex("0x18p-3"), Some(3.0));
        assert_eq!(parse_hex("0X1.8P+1"), Some(3.0));
        assert_eq!(parse_hex("0x.8p1"), Some(1.0));
        assert_eq!(parse_hex("0x1.00000000000008p0"), Some(1.0), "tie to even");
        assert_eq!(parse_hex("0x1.00000000000018p0"), Some(1.0 + 2.0 * f64::EPSILON), "tie to even, up");
        assert_eq!(parse_hex("0x1.000000000000081p0"), Some(1.0 + f64::EPSILON));
        assert_eq!(parse_hex("0x1p-1075"), Some(0.0), "half the smallest subnormal: to even");
        assert_eq!(parse_hex("0x1.1p-1075"), Some(5e-324));
        assert_eq!(parse_hex("0x1p1024"), Some(f64::INFINITY));
        for bad in ["", "0x", "1.5", "0x1.8", "0xgp0", "0x1p", "p3"] {
            assert_eq!(parse_hex(bad), None, "{bad}");
        }
    }

    #[test]
    fn num_takes_numbers_and_hex_strings() {
        #[derive(serde::Deserialize)]
        struct T {
            a: Num,
            b: Num,
            c: [Num; 2],
        }
        let t: T = toml::from_str("a = 1.5\nb = \"0x1.8p+0\"\nc = [2, \"-0x1p-1074\"]").unwrap();
        assert_eq!((t.a.0, t.b.0, t.c[0].0, t.c[1].0), (1.5, 1.5, 2.0, -5e-324));
        let e = toml::from_str::<T>("a = \"one\"\nb = 1\nc = [1, 2]").err().unwrap();
        assert!(e.to_string().contains("not a hex float"), "{e}");
    }
}
