//! One convention for a number that has no value in the CSV files: an empty field, never
//! `NaN` (as `lecture.csv` always wrote it); infinities are `inf` and `-inf`. For the f64
//! columns that can be missing: `#[serde(serialize_with = "missing::ser",
//! deserialize_with = "missing::de")]`. Reading accepts `NaN` too (reports written before).

use serde::{Deserialize, Deserializer, Serializer};

/// A missing value (NaN) as an empty field; others as the number.
pub fn ser<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    if v.is_nan() {
        s.serialize_str("")
    } else {
        s.serialize_f64(*v)
    }
}

/// No value: the default of a missing column in a file written before it existed.
pub fn nan() -> f64 {
    f64::NAN
}

/// An empty field (or `NaN`) as NaN; others parsed.
pub fn de<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let t = String::deserialize(d)?;
    let t = t.trim();
    if t.is_empty() {
        return Ok(f64::NAN);
    }
    t.parse::<f64>().map_err(|_| serde::de::Error::custom(format!("`{t}` is not a number (an empty field is no value)")))
}

#[cfg(test)]
mod tests {
    #[derive(serde::Serialize, serde::Deserialize, Debug, PartialEq)]
    struct Row {
        #[serde(serialize_with = "super::ser", deserialize_with = "super::de")]
        x: f64,
    }

    #[test]
    fn missing_is_empty_and_reads_back() {
        let mut w = csv::Writer::from_writer(vec![]);
        for x in [f64::NAN, 1.5, f64::INFINITY, f64::NEG_INFINITY] {
            w.serialize(Row { x }).unwrap();
        }
        let text = String::from_utf8(w.into_inner().unwrap()).unwrap();
        assert_eq!(text, "x\n\"\"\n1.5\ninf\n-inf\n");
        let back: Vec<f64> = csv::Reader::from_reader(text.as_bytes()).deserialize::<Row>().map(|r| r.unwrap().x).collect();
        assert!(back[0].is_nan() && back[1] == 1.5 && back[2] == f64::INFINITY && back[3] == f64::NEG_INFINITY);
        let old: Vec<f64> = csv::Reader::from_reader("x\nNaN\n".as_bytes()).deserialize::<Row>().map(|r| r.unwrap().x).collect();
        assert!(old[0].is_nan(), "reports written before read back");
    }
}
