//! The seeded random stream of a run.
//!
//! ChaCha8 (rand_chacha) promises a value-stable output stream across releases; every
//! distribution crumble draws from is written out here on top of `next_u64`, so that the
//! numbers a seed produces do not depend on the sampling algorithms of a `rand` release.
//! Each phase of a run (the initial packing, generation g) draws from its own ChaCha stream
//! of the same seed, so a phase's numbers do not depend on how many the previous one used.
//! The mesh offset of generation g ([`Rng::mesh_offset`]) has a stream of its own, above
//! every stream a phase can use, so that drawing it shifts no other draw.

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

pub struct Rng(ChaCha8Rng);

/// First stream of the mesh offsets (2^63): far above the streams of the phases.
pub const MESH_OFFSET_STREAMS: u64 = 1 << 63;

impl Rng {
    /// The stream `stream` of `seed`: stream 0 is the initial packing, stream g generation g.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed);
        r.set_stream(stream);
        Rng(r)
    }

    /// The stream of the mesh offset of generation `g`: stream [`MESH_OFFSET_STREAMS`] + g,
    /// which no phase uses (phases use streams 0 ..= 2^32 − 1, generations being `u32`).
    pub fn mesh_offset(seed: u64, g: u32) -> Self {
        Rng::new(seed, MESH_OFFSET_STREAMS + g as u64)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in [0, 1), 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject).
    pub fn below(&mut self, n: u64) -> u64 {
        assert!(n > 0, "Rng::below(0)");
        let threshold = n.wrapping_neg() % n;
        loop {
            let m = (self.0.next_u64() as u128) * (n as u128);
            if (m as u64) >= threshold {
                return (m >> 64) as u64;
            }
        }
    }

    /// Standard normal deviate (Box–Muller, one of the pair).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform(); // (0, 1]
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = (0..4).map(|_| Rng::new(7, 3).next_u64()).collect();
        assert!(a.iter().all(|&x| x == a[0]));
        assert_ne!(Rng::new(7, 3).next_u64(), Rng::new(7, 4).next_u64());
        assert_ne!(Rng::new(7, 3).next_u64(), Rng::new(8, 3).next_u64());
    }

    #[test]
    fn uniform_and_below_are_in_range_with_right_mean() {
        let mut r = Rng::new(1, 0);
        let n = 200_000;
        let mut s = 0.0;
        let mut counts = [0u32; 7];
        for _ in 0..n {
            let u = r.uniform();
            assert!((0.0..1.0).contains(&u));
            s += u;
            counts[r.below(7) as usize] += 1;
        }
        assert!((s / n as f64 - 0.5).abs() < 0.005);
        for c in counts {
            assert!(
                (c as f64 / n as f64 - 1.0 / 7.0).abs() < 0.005,
                "{counts:?}"
            );
        }
    }

    #[test]
    fn normal_has_unit_variance() {
        let mut r = Rng::new(2, 0);
        let n = 200_000;
        let (mut s, mut s2) = (0.0, 0.0);
        for _ in 0..n {
            let x = r.normal();
            s += x;
            s2 += x * x;
        }
        let mean = s / n as f64;
        assert!(mean.abs() < 0.01);
        assert!((s2 / n as f64 - mean * mean - 1.0).abs() < 0.02);
    }
}
