//! Typed columns as text, for serde (`#[serde(with = "…")]`): a name enum by its name
//! ([`by_name`]), anything else by its one text form ([`by_text`]). The CSV and JSON
//! writers are the only place these texts are made; reading parses them back or says which
//! value is not accepted.

/// A [`Named`](surfbench_core::names::Named) enum as its name.
pub mod by_name {
    use surfbench_core::names::Named;

    pub(crate) fn serialize<T: Named, S: serde::Serializer>(x: &T, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(x.name())
    }

    /// Read a name, or say which names are accepted.
    pub fn deserialize<'de, T: Named, D: serde::Deserializer<'de>>(d: D) -> Result<T, D::Error> {
        let t: String = serde::Deserialize::deserialize(d)?;
        T::parse(&t).ok_or_else(|| serde::de::Error::custom(format!("`{t}` is not known: accepted are {}", T::accepted())))
    }
}

/// A value as its `Display` text, read back by its `FromStr`.
pub mod by_text {
    pub(crate) fn serialize<T: std::fmt::Display, S: serde::Serializer>(x: &T, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(x)
    }

    /// Read a text, or say why it is not one.
    pub fn deserialize<'de, T, D>(d: D) -> Result<T, D::Error>
    where
        T: std::str::FromStr,
        T::Err: std::fmt::Display,
        D: serde::Deserializer<'de>,
    {
        let t: String = serde::Deserialize::deserialize(d)?;
        t.parse().map_err(serde::de::Error::custom)
    }
}
