//! Test helpers shared by the kernels' unit tests (compiled for tests only): a small
//! deterministic generator and a jittered square zone.

use crate::vec2::Vec2;

/// A small deterministic generator for the test zones (no `rand` dependency): Knuth's MMIX
/// linear congruential step, the top 53 bits as a number in [0, 1).
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    pub(crate) fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A vector with both components uniform in [−s/2, s/2) (x drawn first).
    pub(crate) fn vec(&mut self, s: f64) -> Vec2 {
        Vec2::new(self.next() - 0.5, self.next() - 0.5) * s
    }
}

/// Tests: the square of side `h` with its first corner at `base`, counter-clockwise, each corner
/// moved by `jitter()` (called once per corner, in corner order).
pub(crate) fn jittered_square(base: Vec2, h: f64, mut jitter: impl FnMut() -> Vec2) -> [Vec2; 4] {
    let mut x = [
        base,
        base + Vec2::new(h, 0.0),
        base + Vec2::new(h, h),
        base + Vec2::new(0.0, h),
    ];
    for xk in x.iter_mut() {
        *xk += jitter();
    }
    x
}
