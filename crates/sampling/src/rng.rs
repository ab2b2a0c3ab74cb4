//! Small deterministic random-number and hashing utilities.
//!
//! [`Pcg32`] is the PCG-XSH-RR 64/32 generator of O'Neill (2014), "PCG: A
//! Family of Simple Fast Space-Efficient Statistically Good Algorithms for
//! Random Number Generation"; [`mix64`] is the SplitMix64 finaliser
//! (Steele, Lea, Flood 2014) used to derive per-pixel seeds.

/// PCG-XSH-RR 64/32: 64-bit state, 32-bit output.
#[derive(Clone, Debug)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

const PCG_MULT: u64 = 0x5851_f42d_4c95_7f2d;

impl Pcg32 {
    /// A generator for stream `stream` started from `seed`.
    pub fn new(seed: u64, stream: u64) -> Self {
        let mut r = Pcg32 {
            state: 0,
            inc: (stream << 1) | 1,
        };
        r.next_u32();
        r.state = r.state.wrapping_add(seed);
        r.next_u32();
        r
    }

    /// Next uniformly distributed 32-bit integer.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = pcg_step(old, self.inc);
        pcg_output(old)
    }

    /// Uniform integer in `0..bound` (unbiased, by rejection). `bound > 0`.
    #[inline]
    pub fn below(&mut self, bound: u32) -> u32 {
        debug_assert!(bound > 0);
        let threshold = bound.wrapping_neg() % bound;
        loop {
            let r = self.next_u32();
            if r >= threshold {
                return r % bound;
            }
        }
    }

    /// Uniform `f32` in [0, 1) (24 random bits; never 1.0).
    #[inline]
    pub fn uniform_f32(&mut self) -> f32 {
        unit_f32(self.next_u32())
    }

    /// Uniform `f64` in [0, 1) (53 random bits; never 1.0).
    #[inline]
    pub fn uniform_f64(&mut self) -> f64 {
        let hi = (self.next_u32() as u64) << 21;
        let lo = (self.next_u32() >> 11) as u64;
        (hi | lo) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// The state after `state` (the LCG step).
#[inline(always)]
fn pcg_step(state: u64, inc: u64) -> u64 {
    state.wrapping_mul(PCG_MULT).wrapping_add(inc)
}

/// The output of `state` (XSH-RR: xorshift high, random rotation).
#[inline(always)]
fn pcg_output(state: u64) -> u32 {
    let xorshifted = (((state >> 18) ^ state) >> 27) as u32;
    let rot = (state >> 59) as u32;
    xorshifted.rotate_right(rot)
}

/// A 32-bit output's top 24 bits as an `f32` in [0, 1).
#[inline(always)]
fn unit_f32(bits: u32) -> f32 {
    (bits >> 8) as f32 * (1.0 / (1u32 << 24) as f32)
}

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// A 64-bit hash of a seed and any number of integer keys (pixel x, y, …).
#[inline]
pub fn hash_keys(seed: u64, keys: &[u64]) -> u64 {
    keys.iter()
        .fold(mix64(seed ^ 0x9e37_79b9_7f4a_7c15), |h, &k| {
            hash_extend(h, k)
        })
}

/// The hash of the keys of `h` (a [`hash_keys`] value) followed by `key`:
/// `hash_extend(hash_keys(s, &[a, b]), c) == hash_keys(s, &[a, b, c])`, so
/// that a caller can hash a shared prefix (a pixel) once.
#[inline]
pub fn hash_extend(h: u64, key: u64) -> u64 {
    mix64(h ^ key.wrapping_mul(0x9e37_79b9_7f4a_7c15))
}

/// The largest `f32` below 1.0; values are clamped to it so that [0, 1) holds.
pub const ONE_MINUS_EPSILON_F32: f32 = 1.0 - f32::EPSILON / 2.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pcg32_reference_stream() {
        // Reference values of the PCG32 demo program (pcg32-global-demo):
        // seed 42, stream 54 ⇒ first outputs 0xa15c02b7 0x7b47f409 0xba1d3330.
        let mut r = Pcg32::new(42, 54);
        assert_eq!(r.next_u32(), 0xa15c02b7);
        assert_eq!(r.next_u32(), 0x7b47f409);
        assert_eq!(r.next_u32(), 0xba1d3330);
    }

    #[test]
    fn extending_a_hash_is_hashing_the_longer_key_list() {
        let mut rng = Pcg32::new(5, 0);
        for n in 0..6 {
            let seed = (rng.next_u32() as u64) << 32 | rng.next_u32() as u64;
            let keys: Vec<u64> = (0..n).map(|_| rng.next_u32() as u64 * 977).collect();
            let extended = keys
                .iter()
                .fold(hash_keys(seed, &[]), |h, &k| hash_extend(h, k));
            assert_eq!(extended, hash_keys(seed, &keys));
        }
        // The value itself, computed independently (in Python) from the
        // definitions of SplitMix64 and of the key chain.
        assert_eq!(hash_keys(0, &[1, 2, 3]), 0x3e4e_44b4_a926_063c);
    }

    #[test]
    fn uniform_never_reaches_one() {
        let mut r = Pcg32::new(1, 1);
        for _ in 0..10000 {
            let u = r.uniform_f32();
            assert!((0.0..1.0).contains(&u));
        }
        assert!(std::hint::black_box(ONE_MINUS_EPSILON_F32) < 1.0);
        assert_eq!(f32::from_bits(ONE_MINUS_EPSILON_F32.to_bits() + 1), 1.0);
    }
}
