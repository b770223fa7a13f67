//! Fuzz every registered solver on arbitrary coefficients: no panic, whatever the input.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let c: Vec<f64> = data.chunks_exact(8).take(8).map(|b| f64::from_le_bytes(b.try_into().unwrap())).collect();
    for s in surfbench::solver::registry() {
        let _ = s.solve(&c);
    }
});
