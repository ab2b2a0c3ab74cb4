//! Floating-point error bounds (the γₙ notation of Higham, as used by pbrt-v3
//! §3.9) for conservative intersection-point error bounds.

/// Half of `f32::EPSILON`: the unit roundoff of `f32` arithmetic.
pub const MACHINE_EPSILON: f32 = f32::EPSILON * 0.5;

/// γₙ = nε / (1 − nε): a bound on the relative error of `n` chained
/// floating-point operations.
#[inline]
pub const fn gamma(n: i32) -> f32 {
    let ne = n as f32 * MACHINE_EPSILON;
    ne / (1.0 - ne)
}
