//! Shared test helpers: a deterministic xorshift PRNG (no rand dependency).
#![allow(dead_code)]

use puma560::Vec3;
use std::f64::consts::PI;

/// xorshift64* (Vigna): tiny, deterministic, good enough to spread test samples.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1))
    }

    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vec3 {
        Vec3::new(
            self.uniform(lo, hi),
            self.uniform(lo, hi),
            self.uniform(lo, hi),
        )
    }

    /// Configuration in [-π, π]³.
    pub fn config(&mut self) -> Vec3 {
        self.vec3(-PI, PI)
    }
}

/// `n` random states from `seed`: a configuration in [-π, π]³ and velocities in
/// [-3, 3]³ rad/s each.
pub fn random_states(seed: u64, n: usize) -> impl Iterator<Item = (Vec3, Vec3)> {
    let mut rng = Rng::new(seed);
    (0..n).map(move |_| {
        let q = rng.config();
        (q, rng.vec3(-3.0, 3.0))
    })
}
