//! Where the driver's choices come from: [`XorShift`] for the generated tests (fixed
//! seeds), [`ByteSource`] for the fuzzers (the input bytes are the choices), and the
//! hostile numbers both versions' drivers pass.

/// A source of choices.
pub trait Entropy {
    fn next_u64(&mut self) -> u64;
    /// True once a finite source has nothing left (the driver then stops).
    fn exhausted(&self) -> bool {
        false
    }
    /// A number in `0..n` (0 when `n` is 0).
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next_u64() % n as u64) as usize
        }
    }
    /// True with probability `percent` / 100.
    fn chance(&mut self, percent: u32) -> bool {
        self.below(100) < percent as usize
    }
    /// A number in [lo, hi).
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let u = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
    /// One of `xs` (which is not empty).
    fn pick<T: Copy>(&mut self, xs: &[T]) -> T
    where
        Self: Sized,
    {
        xs[self.below(xs.len())]
    }
}

/// xorshift64* (Vigna), seeded through splitmix64 so that small seeds differ well.
#[derive(Clone, Debug)]
pub struct XorShift(u64);

impl XorShift {
    pub fn new(seed: u64) -> Self {
        let mut z = seed.wrapping_add(0x9e37_79b9_7f4a_7c15);
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        XorShift(if z == 0 { 1 } else { z })
    }
}

impl Entropy for XorShift {
    fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
}

/// Choices read from fuzzer input: each choice takes one byte (so that a mutation
/// changes one decision); zeros once the bytes run out.
#[derive(Clone, Debug)]
pub struct ByteSource<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> ByteSource<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        ByteSource { data, pos: 0 }
    }
}

impl Entropy for ByteSource<'_> {
    fn next_u64(&mut self) -> u64 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        // Spread one byte over the word so that `below(n)` sees all of it.
        (b as u64).wrapping_mul(0x0101_0101_0101_0101) ^ (self.pos as u64).rotate_left(40)
    }
    fn exhausted(&self) -> bool {
        self.pos >= self.data.len()
    }
}

/// Counts passed with null pointers: the FMU must not take them for arrays.
pub const HUGE_COUNTS: [usize; 3] = [usize::MAX, isize::MAX as usize, 1 << 40];

/// Real values a master might pass by mistake or malice.
pub fn wild_real(e: &mut impl Entropy) -> f64 {
    const TABLE: [f64; 16] = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        1e-3,
        1e300,
        -1e300,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MIN_POSITIVE,
        5e-324,
        f64::MAX,
        2.0,
        -1e-3,
    ];
    if e.chance(25) {
        e.uniform(-10.0, 10.0)
    } else {
        TABLE[e.below(TABLE.len())]
    }
}

/// A step size: legal ones (mostly 1 ms) or hostile ones.
pub fn step_size(e: &mut impl Entropy, legal: bool) -> f64 {
    if legal {
        match e.below(10) {
            0..=5 => 1e-3,
            6 => 1e-2,
            7 => 0.05,
            8 => e.uniform(1e-4, 0.02),
            _ => 2.5e-4,
        }
    } else {
        match e.below(8) {
            0 => 0.0,
            1 => -1e-3,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => 1e300,
            5 => 1e-300,
            _ => wild_real(e),
        }
    }
}

/// A communication point for a step at model time `time`: the time itself (or two
/// ulps off, the rounding of a master's own arithmetic, when `fuzzy`), or a wrong one.
pub fn communication_point(e: &mut impl Entropy, time: f64, legal: bool, fuzzy: bool) -> f64 {
    if legal || e.chance(40) {
        if fuzzy && e.chance(10) && time != 0.0 {
            f64::from_bits(time.abs().to_bits() + 2).copysign(time)
        } else {
            time
        }
    } else {
        match e.below(5) {
            0 => time + 1e-3,
            1 => time - 1e-3,
            2 => f64::NAN,
            3 => f64::NEG_INFINITY,
            _ => wild_real(e),
        }
    }
}
