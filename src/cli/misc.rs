//! `surfbench tolerances`.

use super::outln;

pub fn tolerances() -> u8 {
    for t in surfbench::tolerance::TABLE {
        outln(format!("{}\t{:e}\t{}", t.name, t.value, t.reason.split_whitespace().collect::<Vec<_>>().join(" ")));
    }
    0
}
