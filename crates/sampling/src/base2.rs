//! Base-2 digital sequences as 32-bit binary fractions, each with an XOR
//! scramble (a random digital shift), and the (0,2)-sequence built from them.
//!
//! A base-2 digital sequence is given by a generator matrix `C` over GF(2):
//! the bits `a_j` of the index `i` give the bits of the point,
//! `x(i) = C · (a_0, a_1, …)ᵀ`, i.e. the XOR of the columns `c_j` whose index
//! bit `a_j` is set. The columns here are stored as 32-bit fractions
//! (most significant bit = 1/2). Following Kollig & Keller, "Efficient
//! Multidimensional Sampling" (Eurographics 2002), whose generators pbrt-v1
//! uses in `LDSampler`:
//!
//! * **Van der Corput** (1935): `C = I`, so `x(i)` is the bit reversal of `i`
//!   (the base-2 radical inverse);
//! * **Sobol' 2nd dimension** (Sobol' 1967): `C` = Pascal's triangle mod 2,
//!   columns `c_0 = 1/2`, `c_{j+1} = c_j ⊕ (c_j >> 1)`;
//! * **Larcher–Pillichshammer** (Larcher & Pillichshammer, "Walsh series
//!   analysis of the L2-discrepancy of symmetrisized point sets", 2001): `C` =
//!   the upper triangle of ones, `c_{j+1} = c_j | (c_j >> 1)` (Kollig and
//!   Keller's observation: Sobol' with the XOR replaced by an OR).
//!
//! Scrambling XORs the result with a random 32-bit `scramble` (the same for
//! all indices): a digital shift, which keeps every (t,m,s)-net property.
//!
//! **The (0,2)-sequence.** `(VanDerCorput(i), Sobol2(i))` is the (0,2)-sequence
//! in base 2 (the first two dimensions of Sobol's sequence): every aligned block
//! of 2^m consecutive points is a (0,m,2)-net. `(VanDerCorput(i), LP(i))` is
//! *not*: already for m = 3 its generator rows are dependent (see the tests);
//! the Larcher–Pillichshammer points form a (0,m,2)-net only when paired with
//! `i / 2^m` (see [`lp_net_point`]).

/// Converts a 32-bit binary fraction to `f32` in [0, 1), rounding toward zero.
pub use crate::radical_inverse::bits_to_f32;

/// Van der Corput: the bit reversal of `i`, XOR `scramble`.
///
/// ```
/// use nyquist_sampling::base2::van_der_corput;
/// assert_eq!(van_der_corput(1, 0), 0x8000_0000); // 1/2
/// assert_eq!(van_der_corput(3, 0), 0xc000_0000); // 3/4
/// ```
#[inline]
pub fn van_der_corput(i: u32, scramble: u32) -> u32 {
    i.reverse_bits() ^ scramble
}

/// Sobol's second dimension (Pascal matrix mod 2), XOR `scramble`.
///
/// ```
/// use nyquist_sampling::base2::sobol2;
/// assert_eq!(sobol2(2, 0), 0xc000_0000); // 3/4
/// assert_eq!(sobol2(4, 0), 0xa000_0000); // 5/8
/// ```
#[inline]
pub fn sobol2(mut i: u32, scramble: u32) -> u32 {
    let mut r = scramble;
    let mut c = 1u32 << 31;
    while i != 0 {
        if i & 1 != 0 {
            r ^= c;
        }
        i >>= 1;
        c ^= c >> 1;
    }
    r
}

/// Larcher–Pillichshammer (upper-triangular ones), XOR `scramble`.
///
/// ```
/// use nyquist_sampling::base2::larcher_pillichshammer;
/// assert_eq!(larcher_pillichshammer(4, 0), 0xe000_0000); // 7/8
/// ```
#[inline]
pub fn larcher_pillichshammer(mut i: u32, scramble: u32) -> u32 {
    let mut r = scramble;
    let mut c = 1u32 << 31;
    while i != 0 {
        if i & 1 != 0 {
            r ^= c;
        }
        i >>= 1;
        c |= c >> 1;
    }
    r
}

/// Point `i` of the scrambled (0,2)-sequence `(VanDerCorput, Sobol2)` as 32-bit fractions.
#[inline]
pub fn sample_02(i: u32, scramble: [u32; 2]) -> [u32; 2] {
    [van_der_corput(i, scramble[0]), sobol2(i, scramble[1])]
}

/// The study's variant: `(VanDerCorput, LarcherPillichshammer)`. Not a
/// (0,2)-sequence (see the module docs).
#[inline]
pub fn sample_vdc_lp(i: u32, scramble: [u32; 2]) -> [u32; 2] {
    [
        van_der_corput(i, scramble[0]),
        larcher_pillichshammer(i, scramble[1]),
    ]
}

/// Point `i` of the 2^m-point Larcher–Pillichshammer net `(i / 2^m, LP(i))`,
/// XOR-scrambled: a (0,m,2)-net for `i < 2^m` (Kollig & Keller 2002). `m ≤ 32`.
#[inline]
pub fn lp_net_point(i: u32, m: u32, scramble: [u32; 2]) -> [u32; 2] {
    let x = if m == 0 { 0 } else { i << (32 - m) };
    [x ^ scramble[0], larcher_pillichshammer(i, scramble[1])]
}

/// Point `i` of the 2^m-point Sobol' net `(i / 2^m, Sobol2(i))`, XOR-scrambled:
/// a (0,m,2)-net for `i < 2^m`.
#[inline]
pub fn sobol_net_point(i: u32, m: u32, scramble: [u32; 2]) -> [u32; 2] {
    let x = if m == 0 { 0 } else { i << (32 - m) };
    [x ^ scramble[0], sobol2(i, scramble[1])]
}

/// Multiplies a generator matrix (columns as 32-bit fractions, column j for
/// index bit j) by the bits of `i`: the XOR of the columns of set bits.
#[inline]
pub fn generator_multiply(columns: &[u32], mut i: u64) -> u32 {
    let mut r = 0;
    while i != 0 {
        let j = i.trailing_zeros() as usize;
        r ^= columns[j];
        i &= i - 1;
    }
    r
}

/// Whether the 2^m points `pts` (32-bit fractions) form a (0,m,2)-net in base
/// 2: every elementary interval `[a/2^k, (a+1)/2^k) × [b/2^(m-k), (b+1)/2^(m-k))`
/// holds exactly one point, for every k = 0 … m.
pub fn is_02_net(pts: &[[u32; 2]], m: u32) -> bool {
    if pts.len() != 1usize << m {
        return false;
    }
    let mut seen = vec![false; pts.len()];
    for k in 0..=m {
        seen.iter_mut().for_each(|s| *s = false);
        for p in pts {
            let a = if k == 0 {
                0
            } else {
                (p[0] >> (32 - k)) as usize
            };
            let b = if m - k == 0 {
                0
            } else {
                (p[1] >> (32 - (m - k))) as usize
            };
            let cell = (a << (m - k)) | b;
            if seen[cell] {
                return false;
            }
            seen[cell] = true;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_values() {
        // Van der Corput: 0, 1/2, 1/4, 3/4, 1/8, 5/8, 3/8, 7/8
        let vdc: Vec<u32> = (0..8).map(|i| van_der_corput(i, 0) >> 29).collect();
        assert_eq!(vdc, [0, 4, 2, 6, 1, 5, 3, 7]);
        // Sobol' 2: 0, 1/2, 3/4, 1/4, 5/8, 1/8, 3/8, 7/8
        let s2: Vec<u32> = (0..8).map(|i| sobol2(i, 0) >> 29).collect();
        assert_eq!(s2, [0, 4, 6, 2, 5, 1, 3, 7]);
        // LP: columns 1/2, 3/4, 7/8 → 0, 1/2, 3/4, 1/4, 7/8, 3/8, 1/8, 5/8
        let lp: Vec<u32> = (0..8).map(|i| larcher_pillichshammer(i, 0) >> 29).collect();
        assert_eq!(lp, [0, 4, 6, 2, 7, 3, 1, 5]);
        // Full-precision column values.
        assert_eq!(sobol2(1 << 31, 0), 0xffff_ffff); // Pascal row of 2^31 - 1: all ones
        assert_eq!(larcher_pillichshammer(1 << 5, 0), 0xfc00_0000);
        assert_eq!(van_der_corput(0, 0x1234_5678), 0x1234_5678);
        assert_eq!(bits_to_f32(u32::MAX), 1.0 - f32::EPSILON / 2.0);
    }

    #[test]
    fn zero_two_sequence_blocks_are_nets() {
        for m in 0..=12u32 {
            for block in [0u32, 1, 5] {
                for scr in [[0, 0], [0xdead_beef, 0x1357_9bdf]] {
                    let pts: Vec<[u32; 2]> = (0..1u32 << m)
                        .map(|i| sample_02((block << m) + i, scr))
                        .collect();
                    assert!(is_02_net(&pts, m), "m = {m}, block {block}");
                }
            }
        }
    }

    #[test]
    fn lp_net_is_a_net_but_vdc_lp_is_not() {
        for m in 0..=12u32 {
            let pts: Vec<[u32; 2]> = (0..1u32 << m)
                .map(|i| lp_net_point(i, m, [0x0f0f_0f0f, 0xabcd_ef01]))
                .collect();
            assert!(is_02_net(&pts, m), "LP net, m = {m}");
            let pts: Vec<[u32; 2]> = (0..1u32 << m)
                .map(|i| sobol_net_point(i, m, [0x0f0f_0f0f, 0xabcd_ef01]))
                .collect();
            assert!(is_02_net(&pts, m), "Sobol' net, m = {m}");
        }
        for m in 0..=2u32 {
            let pts: Vec<[u32; 2]> = (0..1u32 << m).map(|i| sample_vdc_lp(i, [0, 0])).collect();
            assert!(is_02_net(&pts, m), "VdC+LP, m = {m}");
        }
        for m in 3..=12u32 {
            let pts: Vec<[u32; 2]> = (0..1u32 << m).map(|i| sample_vdc_lp(i, [0, 0])).collect();
            assert!(!is_02_net(&pts, m), "VdC+LP unexpectedly a net at m = {m}");
        }
    }

    #[test]
    fn net_checker_rejects_non_nets() {
        // Four points on the diagonal are stratified in x and y but not in 2×2 squares.
        let pts = [
            [0, 0],
            [1 << 30, 1 << 30],
            [2 << 30, 2 << 30],
            [3 << 30, 3 << 30],
        ];
        assert!(!is_02_net(&pts, 2));
    }
}
