//! A bounded fuzz of the case loader: mutated case files never panic the loader; they load
//! or give an error that names the file.

use crate::common;
use proptest::prelude::*;
use proptest::test_runner::Config;

fn config() -> Config {
    common::proptest_config(400, 0x10ad)
}
use std::path::Path;

const SEED_CASE: &str = r#"name = "torus"
samples = 4
expect_fail = ["4.1a", "2.3-tangent-rule@torus-sheared"]
[rays]
random = 2
sweep = [ { kind = "grazing", exponents = [1, 3] } ]
[[surface]]
name = "torus-sheared"
kind = "torus"
major = 1.0
minor = 0.35
deform = { steps = [ { scale = [1.5, 0.8, 1.0] }, { shear = { from = "x", to = "z", k = 0.4 } } ] }
"#;

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mutated_cases_never_panic(edits in prop::collection::vec((0usize..SEED_CASE.len(), prop::sample::select(vec!["", "0", "-", "1e309", "nan", "[", "]", "\"", "=", "\n", "{", "}", ",", "x", "0.0", "-1e-300", "inf"])), 1..6)) {
        let mut s = SEED_CASE.to_string();
        for (pos, ins) in edits {
            let p = pos.min(s.len());
            if !s.is_char_boundary(p) { continue; }
            let end = (p + 1).min(s.len());
            if s.is_char_boundary(end) { s.replace_range(p..end, ins); }
        }
        match surfbench::spec::parse(&s, Path::new("fuzz.toml")) {
            Ok(c) => prop_assert!(!c.name.is_empty() || c.surfaces.is_empty()),
            Err(e) => prop_assert!(e.to_string().starts_with("fuzz.toml:"), "{e}"),
        }
    }

    #[test]
    fn random_numbers_in_fields_never_panic(major in prop::num::f64::ANY, minor in prop::num::f64::ANY, k in prop::num::f64::ANY, n in 0usize..200_000) {
        let text = format!("name='t'\nsamples={n}\n[[surface]]\nname='s'\nkind='torus'\nmajor={major:e}\nminor={minor:e}\ndeform = {{ steps = [ {{ shear = {{ from = 'x', to = 'z', k = {k:e} }} }} ] }}\n");
        let _ = surfbench::spec::parse(&text, Path::new("fuzz.toml"));
    }
}
