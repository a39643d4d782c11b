//! Zone geometry (theory.md §2): the zone centre, the four side triangles, planar area and
//! (in r–z) volume per radian, and the side surface vectors, as in PENNANT.
//!
//! The zone centre is the mean of the four points. Side `k` is the triangle
//! (x_k, x_{k+1}, centre); its area `A_k = ½ (x_{k+1} − x_k) × (c − x_k)`. The zone area is
//! `A = Σ A_k` (the exact polygon area) and in r–z the volume per radian is
//! `V = Σ A_k (x_k + x_{k+1} + c_x)/3` (Pappus, exact for the revolved polygon).
//! The surface vector of side `k` is `S_k = rot₉₀(e_k − c)`, `e_k` the edge midpoint; the
//! outward area-normal of corner `k` is `n_k = S_{k−1} − S_k = ∂A/∂x_k`.

use crate::lanes::{F4, V4};
use crate::vec2::Vec2;

/// The geometry of one zone at one time level.
#[derive(Clone, Copy, Debug)]
pub struct ZoneGeom {
    /// Zone centre (mean of the points) (m).
    pub center: Vec2,
    /// Planar side-triangle areas (m²).
    pub side_area: [f64; 4],
    /// Planar zone area (m²).
    pub area: f64,
    /// Volume: per radian in r–z (m³/rad), equal to `area` in planar (m² × unit depth).
    pub volume: f64,
    /// Side surface vectors `S_k` (m).
    pub surf: [Vec2; 4],
}

impl ZoneGeom {
    /// `n_k = ∂A/∂x_k`, the outward area-normal of corner `k` (m).
    #[inline(always)]
    pub fn corner_normal(&self, k: usize) -> Vec2 {
        self.surf[(k + 3) & 3] - self.surf[k]
    }

    /// Planar area of corner `k` (half of each adjacent side triangle) (m²).
    #[inline(always)]
    pub fn corner_area(&self, k: usize) -> f64 {
        0.5 * (self.side_area[k] + self.side_area[(k + 3) & 3])
    }

    /// Smallest side-triangle area (m²): ≤ 0 means an inverted or bow-tied zone.
    #[inline(always)]
    pub fn min_side_area(&self) -> f64 {
        self.side_area[0]
            .min(self.side_area[1])
            .min(self.side_area[2].min(self.side_area[3]))
    }
}

/// Geometry of the quadrilateral with points `x` (counter-clockwise).
#[inline(always)]
pub fn compute_zone_geometry(x: &[Vec2; 4], rz: bool) -> ZoneGeom {
    let c = (x[0] + x[1] + x[2] + x[3]) * 0.25;
    let mut side_area = [0.0; 4];
    let mut surf = [Vec2::ZERO; 4];
    let mut area = 0.0;
    let mut volume = 0.0;
    for k in 0..4 {
        let a = x[k];
        let b = x[(k + 1) & 3];
        let sa = 0.5 * (b - a).cross(c - a);
        side_area[k] = sa;
        area += sa;
        if rz {
            volume += sa * (a.x + b.x + c.x) * (1.0 / 3.0);
        }
        surf[k] = ((a + b) * 0.5 - c).rot_ccw();
    }
    if !rz {
        volume = area;
    }
    ZoneGeom {
        center: c,
        side_area,
        area,
        volume,
        surf,
    }
}

/// [`ZoneGeom`] of four zones at once, one per lane ([`crate::lanes`]).
#[derive(Clone, Copy, Debug)]
pub(crate) struct ZoneGeom4 {
    pub center: V4,
    pub side_area: [F4; 4],
    pub area: F4,
    pub volume: F4,
    pub surf: [V4; 4],
}

impl ZoneGeom4 {
    /// [`ZoneGeom::corner_normal`], lane by lane.
    #[inline(always)]
    pub fn corner_normal(&self, k: usize) -> V4 {
        self.surf[(k + 3) & 3] - self.surf[k]
    }

    /// [`ZoneGeom::min_side_area`], lane by lane.
    #[inline(always)]
    pub fn min_side_area(&self) -> F4 {
        self.side_area[0]
            .min(self.side_area[1])
            .min(self.side_area[2].min(self.side_area[3]))
    }
}

/// [`compute_zone_geometry`] of four zones at once (lane `l` the zone with points
/// `x[k]` lane `l`): the same operations in the same order, so the same bits.
#[inline(always)]
pub(crate) fn compute_zone_geometry4(x: &[V4; 4], rz: bool) -> ZoneGeom4 {
    let c = (x[0] + x[1] + x[2] + x[3]) * 0.25;
    let mut side_area = [F4::ZERO; 4];
    let mut surf = [V4::ZERO; 4];
    let mut area = F4::ZERO;
    let mut volume = F4::ZERO;
    for k in 0..4 {
        let a = x[k];
        let b = x[(k + 1) & 3];
        let sa = 0.5 * (b - a).cross(c - a);
        side_area[k] = sa;
        area = area + sa;
        if rz {
            volume = volume + sa * (a.x + b.x + c.x) * (1.0 / 3.0);
        }
        surf[k] = ((a + b) * 0.5 - c).rot_ccw();
    }
    if !rz {
        volume = area;
    }
    ZoneGeom4 {
        center: c,
        side_area,
        area,
        volume,
        surf,
    }
}

/// Square of the characteristic length for the Courant condition,
/// `min_k (4 A_k / |x_{k+1} − x_k|)²` (PENNANT's `4 A/|e|`, the zone width across its
/// shortest direction for a rectangle) (m²). One division: the ratios are compared by
/// cross-multiplication.
#[inline(always)]
pub fn compute_char_length2(x: &[Vec2; 4], g: &ZoneGeom) -> f64 {
    let (mut num, mut den) = (f64::INFINITY, 1.0);
    for k in 0..4 {
        let e2 = (x[(k + 1) & 3] - x[k]).length2();
        let sa = g.side_area[k];
        let n = 16.0 * sa * sa;
        if n * den < num * e2 {
            num = n;
            den = e2;
        }
    }
    num / den
}

/// [`compute_char_length2`] of four zones at once (lane `l` the zone with points `x[k]`
/// lane `l` and geometry `g` lane `l`): the same operations in the same order, the
/// comparison's branch a selection of the same values, so the same bits (the test
/// `corrector_block_is_the_scalar_corrector_bit_for_bit` in step.rs).
#[inline(always)]
pub(crate) fn compute_char_length2_4(x: &[V4; 4], g: &ZoneGeom4) -> F4 {
    let (mut num, mut den) = (F4::splat(f64::INFINITY), F4::splat(1.0));
    for k in 0..4 {
        let e2 = (x[(k + 1) & 3] - x[k]).length2();
        let sa = g.side_area[k];
        let n = 16.0 * sa * sa;
        let take = (n * den).lt(num * e2);
        num = take.select(n, num);
        den = take.select(e2, den);
    }
    num / den
}

/// Characteristic length `min_k 4 A_k / |x_{k+1} − x_k|` (m).
pub fn compute_char_length(x: &[Vec2; 4], g: &ZoneGeom) -> f64 {
    compute_char_length2(x, g).sqrt()
}

/// Volume per radian (r–z) or area (planar) of corner `k` of the zone with points `x`:
/// the quadrilateral (x_k, e_k, c, e_{k−1}).
pub fn corner_volume(x: &[Vec2; 4], k: usize, rz: bool) -> f64 {
    let c = (x[0] + x[1] + x[2] + x[3]) * 0.25;
    let p = x[k];
    let e1 = (x[k] + x[(k + 1) & 3]) * 0.5;
    let e0 = (x[k] + x[(k + 3) & 3]) * 0.5;
    let tri = |a: Vec2, b: Vec2, d: Vec2| {
        let ar = 0.5 * (b - a).cross(d - a);
        if rz {
            ar * (a.x + b.x + d.x) / 3.0
        } else {
            ar
        }
    };
    tri(p, e1, c) + tri(p, c, e0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn quad() -> [Vec2; 4] {
        [
            Vec2::new(0.3, 0.1),
            Vec2::new(1.4, 0.2),
            Vec2::new(1.2, 1.3),
            Vec2::new(0.2, 0.9),
        ]
    }

    #[test]
    fn corner_normals_are_the_area_gradient() {
        let x = quad();
        let g = compute_zone_geometry(&x, false);
        for k in 0..4 {
            for d in 0..2 {
                let h = 1e-6;
                let mut xp = x;
                let mut xm = x;
                if d == 0 {
                    xp[k].x += h;
                    xm[k].x -= h;
                } else {
                    xp[k].y += h;
                    xm[k].y -= h;
                }
                let fd = (compute_zone_geometry(&xp, false).area
                    - compute_zone_geometry(&xm, false).area)
                    / (2.0 * h);
                let n = g.corner_normal(k);
                let an = if d == 0 { n.x } else { n.y };
                assert!((fd - an).abs() < 1e-9, "k {k} d {d}: {fd} vs {an}");
            }
        }
    }

    #[test]
    fn corner_volumes_partition_the_zone() {
        let x = quad();
        for rz in [false, true] {
            let g = compute_zone_geometry(&x, rz);
            let s: f64 = (0..4).map(|k| corner_volume(&x, k, rz)).sum();
            assert!((s - g.volume).abs() < 1e-14, "{s} vs {}", g.volume);
            let sa: f64 = (0..4).map(|k| g.corner_area(k)).sum();
            assert!((sa - g.area).abs() < 1e-14);
        }
        // Revolved unit square [1,2]x[0,1]: volume per radian = ∫ r dr = 1.5.
        let sq = [
            Vec2::new(1.0, 0.0),
            Vec2::new(2.0, 0.0),
            Vec2::new(2.0, 1.0),
            Vec2::new(1.0, 1.0),
        ];
        assert!((compute_zone_geometry(&sq, true).volume - 1.5).abs() < 1e-14);
        assert!((compute_char_length(&sq, &compute_zone_geometry(&sq, false)) - 1.0).abs() < 1e-14);
    }
}
