//! Fixed-width `f32` vectors and lane masks for the lane path tracer.
//!
//! [`F<N>`] holds one value per lane and [`M<N>`] one all-ones or all-zeros
//! word per lane, as SIMD comparisons give them. Every operation is a loop
//! over the lanes of the scalar `f32` operation (so each lane's value is
//! exactly the scalar code's), written so that the compiler turns it into
//! vector instructions of the width the target offers: eight lanes are two
//! SSE or one AVX operation. Comparisons follow IEEE (`>` etc. false with a
//! NaN, `!=` true); [`F::max`] is SSE's `max(a, b)`: `a` if `a > b`, else
//! `b`.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Neg, Not, Sub};

/// One `f32` per lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct F<const N: usize>(pub [f32; N]);

/// One lane mask word per lane: all ones (true) or zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct M<const N: usize>([u32; N]);

/// The mask word of `c`.
#[inline(always)]
fn word(c: bool) -> u32 {
    0u32.wrapping_sub(c as u32)
}

impl<const N: usize> F<N> {
    pub const ZERO: Self = F([0.0; N]);
    pub const ONE: Self = F([1.0; N]);

    /// `v` in every lane.
    #[inline(always)]
    pub fn splat(v: f32) -> Self {
        F([v; N])
    }
    #[inline(always)]
    fn map(self, f: impl Fn(f32) -> f32) -> Self {
        let mut o = self.0;
        for v in o.iter_mut() {
            *v = f(*v);
        }
        F(o)
    }
    #[inline(always)]
    fn zip(self, b: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut o = self.0;
        for (v, w) in o.iter_mut().zip(b.0) {
            *v = f(*v, w);
        }
        F(o)
    }
    #[inline(always)]
    fn test(self, b: Self, f: impl Fn(f32, f32) -> bool) -> M<N> {
        let mut m = [0u32; N];
        for ((m, a), b) in m.iter_mut().zip(self.0).zip(b.0) {
            *m = word(f(a, b));
        }
        M(m)
    }
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f32::sqrt)
    }
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f32::abs)
    }
    /// SSE's `max`: `self` where `self > b`, else `b` (so `b` if either is NaN).
    #[inline(always)]
    pub fn max(self, b: Self) -> Self {
        self.zip(b, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    pub fn cmpgt(self, b: Self) -> M<N> {
        self.test(b, |a, b| a > b)
    }
    #[inline(always)]
    pub fn cmplt(self, b: Self) -> M<N> {
        self.test(b, |a, b| a < b)
    }
    #[inline(always)]
    pub fn cmple(self, b: Self) -> M<N> {
        self.test(b, |a, b| a <= b)
    }
    #[inline(always)]
    pub fn cmpeq(self, b: Self) -> M<N> {
        self.test(b, |a, b| a == b)
    }
    /// True where not equal, and where either is NaN.
    #[inline(always)]
    pub fn cmpne(self, b: Self) -> M<N> {
        self.test(b, |a, b| a != b)
    }
    #[inline(always)]
    pub fn is_finite_mask(self) -> M<N> {
        self.test(self, |a, _| a.is_finite())
    }
    #[inline(always)]
    pub fn is_nan_mask(self) -> M<N> {
        self.test(self, |a, _| a.is_nan())
    }
    /// `a` where `m`, else `b` (bitwise, so NaN payloads are kept).
    #[inline(always)]
    pub fn select(m: M<N>, a: Self, b: Self) -> Self {
        let mut o = [0.0; N];
        for (((o, m), a), b) in o.iter_mut().zip(m.0).zip(a.0).zip(b.0) {
            *o = f32::from_bits((a.to_bits() & m) | (b.to_bits() & !m));
        }
        F(o)
    }
}

macro_rules! binary {
    ($tr:ident, $f:ident, $op:tt) => {
        impl<const N: usize> $tr for F<N> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: Self) -> Self {
                self.zip(b, |a, b| a $op b)
            }
        }
    };
}
binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl<const N: usize> Neg for F<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|a| -a)
    }
}

impl<const N: usize> M<N> {
    /// The mask of `b`.
    #[inline(always)]
    pub fn from_bools(b: [bool; N]) -> Self {
        M(b.map(word))
    }
    /// The lanes that are true.
    #[inline(always)]
    pub fn to_bools(self) -> [bool; N] {
        self.0.map(|m| m != 0)
    }
    /// True if some lane is.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.0.iter().fold(0, |a, &m| a | m) != 0
    }
}

impl<const N: usize> BitAnd for M<N> {
    type Output = Self;
    #[inline(always)]
    fn bitand(mut self, b: Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(b.0) {
            *a &= b;
        }
        self
    }
}

impl<const N: usize> BitOr for M<N> {
    type Output = Self;
    #[inline(always)]
    fn bitor(mut self, b: Self) -> Self {
        for (a, b) in self.0.iter_mut().zip(b.0) {
            *a |= b;
        }
        self
    }
}

impl<const N: usize> Not for M<N> {
    type Output = Self;
    #[inline(always)]
    fn not(mut self) -> Self {
        for a in self.0.iter_mut() {
            *a = !*a;
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ODD: [f32; 8] = [
        0.0,
        -0.0,
        1.5,
        -2.0,
        f32::NAN,
        f32::INFINITY,
        f32::NEG_INFINITY,
        1e-40,
    ];

    #[test]
    fn operations_are_the_scalar_ones_lane_by_lane() {
        // Opaque to the optimiser, so that both sides are computed at run
        // time (constant folding makes NaNs of another sign than x86 does).
        use std::hint::black_box;
        let odd = black_box(ODD);
        let a = F(odd);
        let mut rot = odd;
        rot.rotate_left(3);
        let b = F(black_box(rot));
        let bits = |f: F<8>| f.0.map(f32::to_bits);
        for k in 0..8 {
            let (x, y) = (black_box(odd[k]), black_box(rot[k]));
            assert_eq!(bits(a + b)[k], (x + y).to_bits());
            assert_eq!(bits(a - b)[k], (x - y).to_bits());
            assert_eq!(bits(a * b)[k], (x * y).to_bits());
            assert_eq!(bits(a / b)[k], (x / y).to_bits());
            assert_eq!(bits(-a)[k], (-x).to_bits());
            assert_eq!(bits(a.abs())[k], x.abs().to_bits());
            assert_eq!(bits(a.sqrt())[k], x.sqrt().to_bits());
            assert_eq!(bits(a.max(b))[k], if x > y { x } else { y }.to_bits());
            assert_eq!(a.cmpgt(b).to_bools()[k], x > y);
            assert_eq!(a.cmplt(b).to_bools()[k], x < y);
            assert_eq!(a.cmple(b).to_bools()[k], x <= y);
            assert_eq!(a.cmpeq(b).to_bools()[k], x == y);
            assert_eq!(a.cmpne(b).to_bools()[k], x != y);
            assert_eq!(a.is_finite_mask().to_bools()[k], x.is_finite());
            assert_eq!(a.is_nan_mask().to_bools()[k], x.is_nan());
        }
    }

    #[test]
    fn masks_select_and_combine_lane_by_lane() {
        let m = M::from_bools([true, false, true, true]);
        let n = M::from_bools([false, false, true, false]);
        assert_eq!((m & n).to_bools(), [false, false, true, false]);
        assert_eq!((m | n).to_bools(), [true, false, true, true]);
        assert_eq!((!m).to_bools(), [false, true, false, false]);
        assert!(m.any() && !M::<4>::from_bools([false; 4]).any());
        let s = F::select(m, F([1.0, 2.0, 3.0, f32::NAN]), F::splat(-1.0));
        assert_eq!(s.0[..3], [1.0, -1.0, 3.0]);
        assert!(s.0[3].is_nan());
    }
}
