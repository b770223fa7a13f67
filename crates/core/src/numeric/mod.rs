//! Numerics with no knowledge of surfaces: polynomials, exact arithmetic, the certified root
//! reference, double-double, statistics.

pub mod certified;
pub mod dd;
pub mod eft;
pub mod exact;
pub mod hexfloat;
pub mod lanes;
pub mod mann_whitney;
pub mod poly;
pub mod stats;

/// The distinct items in first-appearance order (report tables and plots list families,
/// methods and surfaces in the order the run produced them).
pub fn unique<T: PartialEq>(items: impl Iterator<Item = T>) -> Vec<T> {
    let mut out = vec![];
    for x in items {
        if !out.contains(&x) {
            out.push(x);
        }
    }
    out
}

/// x·2ⁿ in steps, so the power itself never overflows or underflows.
pub fn pow2(x: f64, n: i32) -> f64 {
    let mut v = x;
    let mut left = n;
    while left != 0 {
        let step = left.clamp(-1000, 1000);
        v *= 2f64.powi(step);
        left -= step;
    }
    v
}

/// |v| without overflow or underflow of |v|² (scaled by a power of two first).
pub fn norm3(v: &nalgebra::Vector3<f64>) -> f64 {
    let m = v.amax();
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    let e = exponent(m);
    pow2(v.map(|x| pow2(x, -e)).norm(), e)
}

/// The Frobenius norm of a 3×3 matrix, scaled like [`norm3`] (bit for bit `m.norm()` where
/// that neither over- nor underflows).
pub fn norm_fro(m: &nalgebra::Matrix3<f64>) -> f64 {
    let a = m.amax();
    if a == 0.0 || !a.is_finite() {
        return a;
    }
    let e = exponent(a);
    pow2(m.map(|x| pow2(x, -e)).norm(), e)
}

/// The binary exponent e of a finite non-zero x, 2^e ≤ |x| < 2^(e+1) (subnormals included).
pub fn exponent(x: f64) -> i32 {
    let bits = x.abs().to_bits();
    let e = ((bits >> 52) & 0x7ff) as i32;
    if e == 0 {
        // Subnormal: the position of the leading mantissa bit.
        let m = bits & ((1u64 << 52) - 1);
        -1074 + (63 - m.leading_zeros() as i32)
    } else {
        e - 1023
    }
}

/// A number as messages show it: plain between 1e-4 and 1e16, otherwise in exponent form
/// (`1e308`, not 309 digits); NaN and ±inf as Rust writes them.
pub fn shown(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e16).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn exponents_and_powers_of_two() {
        assert_eq!(super::exponent(1.0), 0);
        assert_eq!(super::exponent(1.5e308), 1023);
        assert_eq!(super::exponent(5e-324), -1074);
        assert_eq!(super::exponent(-3.0), 1);
        assert_eq!(super::pow2(1.5e308, -1023), 1.5e308 / 2f64.powi(1023));
        assert_eq!(super::pow2(5e-324, 1074), 1.0);
    }
}

/// A ratio as a factor with 3 significant digits: `1.50×`, `0.00123×`, `9.08e10×`, `∞×`
/// (a step ratio of 0.001 printed as `0.00x`, or 9.1e10 as `90792989410.60x`, said nothing).
pub fn factor_text(f: f64) -> String {
    if !f.is_finite() {
        return if f.is_nan() {
            "n/a".into()
        } else if f > 0.0 {
            "∞×".into()
        } else {
            "−∞×".into()
        };
    }
    if f == 0.0 {
        return "0×".into();
    }
    let mag = f.abs().log10().floor() as i32;
    if (-2..3).contains(&mag) {
        format!("{f:.*}×", (2 - mag).max(0) as usize)
    } else {
        format!("{f:.2e}×")
    }
}

/// A time in ns with 3 significant digits in a fitting unit: `850 ns`, `4.20 µs`, `1.30 ms`,
/// `2.50 s` (compare's rows, the report's reference times).
pub fn ns_text(ns: f64) -> String {
    if !ns.is_finite() {
        return format!("{ns} ns");
    }
    let (v, unit) = match ns.abs() {
        a if a < 1e3 => return format!("{ns:.0} ns"),
        a if a < 1e6 => (ns / 1e3, "µs"),
        a if a < 1e9 => (ns / 1e6, "ms"),
        _ => (ns / 1e9, "s"),
    };
    let digits = if v.abs() >= 100.0 {
        0
    } else if v.abs() >= 10.0 {
        1
    } else {
        2
    };
    format!("{v:.digits$} {unit}")
}

#[cfg(test)]
mod factor_tests {
    #[test]
    fn times_have_three_significant_digits_and_a_unit() {
        for (ns, t) in [
            (100.0, "100 ns"),
            (999.4, "999 ns"),
            (4200.0, "4.20 µs"),
            (23_200.0, "23.2 µs"),
            (878_000.0, "878 µs"),
            (1.3e6, "1.30 ms"),
            (2.5e9, "2.50 s"),
        ] {
            assert_eq!(super::ns_text(ns), t);
        }
    }

    #[test]
    fn factors_have_three_significant_digits() {
        for (f, s) in [
            (1.5, "1.50×"),
            (0.001234, "1.23e-3×"),
            (0.0123, "0.0123×"),
            (90792989410.6, "9.08e10×"),
            (123.4, "123×"),
            (f64::INFINITY, "∞×"),
            (0.0, "0×"),
        ] {
            assert_eq!(super::factor_text(f), s);
        }
    }
}
