//! Seeds: every input stream is seeded from (run seed ^ case seed, a stream name, the
//! surface name) by FNV-1a, so adding a surface never changes another surface's inputs.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// FNV-1a, a stable hash (std's hasher may change between Rust releases).
pub fn fnv1a(parts: &[&[u8]]) -> u64 {
    let mut h: u64 = 0xcbf29ce484222325;
    for p in parts {
        for b in *p {
            h ^= *b as u64;
            h = h.wrapping_mul(0x100000001b3);
        }
        h ^= 0xff;
        h = h.wrapping_mul(0x100000001b3);
    }
    h
}

/// The RNG for one (seed, case, surface).
pub fn rng_for(seed: u64, case: &str, surface: &str) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(fnv1a(&[&seed.to_le_bytes(), case.as_bytes(), surface.as_bytes()]))
}
