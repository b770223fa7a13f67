//! `surfbench tolerances`.

pub fn tolerances() -> u8 {
    for t in surfbench::tolerance::TABLE {
        println!("{}\t{:e}\t{}", t.name, t.value, t.reason.split_whitespace().collect::<Vec<_>>().join(" "));
    }
    0
}
