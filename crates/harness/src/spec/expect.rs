//! Declared expected failures (`expect_fail`): `label` (any surface of the case),
//! `label@surface` (every method) or `label@surface#method` (one method).

use crate::geom::formula::Formula;

/// One declared expected failure.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Expectation {
    /// The case.
    pub case: String,
    #[serde(with = "formula_label")]
    /// The formula expected to fail.
    pub formula: Formula,
    /// The surface (a `vary` family by its base name); None: every surface.
    pub surface: Option<String>,
    /// One method only; None: every method.
    pub method: Option<String>,
}

mod formula_label {
    use crate::geom::formula::Formula;
    pub fn serialize<S: serde::Serializer>(f: &Formula, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(f.label())
    }
    pub fn deserialize<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Formula, D::Error> {
        let s: String = serde::Deserialize::deserialize(d)?;
        Formula::parse(&s).ok_or_else(|| serde::de::Error::custom(format!("unknown formula `{s}`")))
    }
}

impl Expectation {
    /// Parse one entry (the formula label is validated; surface and method by the caller).
    pub fn parse(case: &str, entry: &str) -> Result<Expectation, String> {
        let (label, rest) = match entry.split_once('@') {
            Some((l, r)) => (l, Some(r)),
            None => (entry, None),
        };
        let formula = Formula::parse(label)
            .filter(|f| f.in_case_files())
            .ok_or_else(|| format!("unknown formula `{label}` in `expect_fail`; accepted: {}", Formula::case_labels().join(", ")))?;
        let (surface, method) = match rest {
            None => (None, None),
            Some(r) => match r.split_once('#') {
                Some((s, m)) => (Some(s.to_string()), Some(m.to_string())),
                None => (Some(r.to_string()), None),
            },
        };
        if surface.as_deref() == Some("") || method.as_deref() == Some("") {
            return Err(format!("`expect_fail` entry `{entry}`: accepted are `label`, `label@surface`, `label@surface#method`"));
        }
        Ok(Expectation { case: case.into(), formula, surface, method })
    }

    /// Does it declare (formula, surface) failing for every method?
    pub fn covers(&self, formula: Formula, surface: &str) -> bool {
        self.method.is_none() && self.formula == formula && self.surface.as_deref().is_none_or(|s| s == surface)
    }

    /// Does it declare `method`'s rows of `formula` on `surface` failing: for the formula on
    /// the surface, or for that method there?
    pub fn declares(&self, formula: Formula, surface: &str, method: &str) -> bool {
        self.covers(formula, surface) || self.covers_method(formula, surface, method)
    }

    /// Does it declare (formula, surface, method) failing for that method alone?
    pub fn covers_method(&self, formula: Formula, surface: &str, method: &str) -> bool {
        self.formula == formula && self.surface.as_deref() == Some(surface) && self.method.as_deref() == Some(method)
    }
}

impl std::fmt::Display for Expectation {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.formula.label())?;
        if let Some(s) = &self.surface {
            write!(f, "@{s}")?;
        }
        if let Some(m) = &self.method {
            write!(f, "#{m}")?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_parse_and_match() {
        let e = Expectation::parse("c", "3.1@xyz-1#implicit/cubic-cardano").unwrap();
        assert!(e.covers_method(Formula::IntersectImplicit, "xyz-1", "implicit/cubic-cardano"));
        assert!(!e.covers(Formula::IntersectImplicit, "xyz-1"));
        let all = Expectation::parse("c", "4.1a").unwrap();
        assert!(all.covers(Formula::KCofactor, "any"));
        assert_eq!(all.to_string(), "4.1a");
        assert!(Expectation::parse("c", "4.5").unwrap_err().contains("unknown formula `4.5`"));
        assert!(Expectation::parse("c", "5.1-H").is_err());
    }
}
