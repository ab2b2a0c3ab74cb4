//! Binned surface-area-heuristic construction of the binary hierarchy, in
//! depth-first node order.

use glam::Vec3;

use super::Node;
use crate::geometry::Bounds3;

/// Cost of a node visit relative to one test of a group of four triangles
/// (measured against Embree on the shared meshes: 0.25 beat 0.5, 1 and 2).
const TRAVERSAL_COST: f32 = 0.25;
/// How much of a split's cost an empty gap between its two children saves
/// when the split competes with a leaf ([`split_discount`]).
const GAP_DISCOUNT: f32 = 0.5;
/// SAH bins per axis.
const BINS: usize = 16;
/// Largest leaf the SAH may choose: one group of four triangles
/// ([`super::leaf4`]). The SAH weighs a box by its surface area, the chance
/// that a ray from outside enters it; rays that start inside a room enter
/// every box spanning it, so a leaf of two or more groups there (the floor,
/// ceiling and side walls of `scenes/closed-box.pbrt`, whose box is the
/// room's: 16 before this cap) is tested by nearly every ray. Capped at one
/// group, the side walls get boxes of their own (the floor and the ceiling
/// too, by [`split_discount`]): closed-box renders with 19 % fewer
/// instructions; the shared meshes within 0.1 %.
pub(super) const MAX_LEAF: usize = 4;
/// Depth beyond which splits are by count (keeps the traversal stack bounded).
const MAX_SAH_DEPTH: usize = 48;
/// A primitive being sorted into the tree; `id` is carried along.
#[derive(Clone, Copy)]
pub(super) struct BuildPrim {
    pub(super) bounds: Bounds3,
    pub(super) centroid: Vec3,
    pub(super) id: super::PrimId,
}

#[derive(Clone, Copy, Default)]
struct Bin {
    bounds: Bounds3,
    count: usize,
    /// Of `count`, the whole shapes (not mesh triangles).
    singles: usize,
}

/// Cost of testing `n` primitives of which `singles` are whole shapes: the
/// triangles in groups of four, each group one SIMD pass
/// ([`super::leaf4`]), and each other shape one test of its own.
fn leaf_cost(n: usize, singles: usize) -> f32 {
    ((n - singles).div_ceil(4) + singles) as f32
}

/// The factor on a split's cost, against making `bounds` one leaf, for
/// children `left` and `right` split along `axis`: 1 less [`GAP_DISCOUNT`]
/// times the share of the box's extent along `axis` that lies empty between
/// them. The SAH weighs a box by its area, the chance that a ray from
/// outside enters it; rays that start inside a room enter every box that
/// spans it, so a leaf of two far-apart parts (a room's floor and ceiling:
/// its box is the room) is tested by nearly every ray, while its children's
/// thin boxes are entered only by the rays that reach them. Children that
/// touch or overlap (neighbouring triangles of a mesh) get no discount.
fn split_discount(bounds: Bounds3, left: Bounds3, right: Bounds3, axis: usize) -> f32 {
    let extent = bounds.max[axis] - bounds.min[axis];
    let gap = (right.min[axis] - left.max[axis]).max(left.min[axis] - right.max[axis]);
    if extent > 0.0 && gap > 0.0 {
        1.0 - GAP_DISCOUNT * (gap / extent).min(1.0)
    } else {
        1.0
    }
}

fn push_leaf(nodes: &mut Vec<Node>, bounds: Bounds3, start: usize, count: usize) {
    nodes.push(Node::new(bounds, start as u32, count as u16, 0));
}

/// Builds the subtree over `prims[start..end]` (reordering them) and
/// appends its nodes in depth-first order.
pub(super) fn build_recursive(
    prims: &mut [BuildPrim],
    start: usize,
    end: usize,
    depth: usize,
    nodes: &mut Vec<Node>,
) {
    let slice = &mut prims[start..end];
    let n = slice.len();
    let bounds = slice.iter().fold(Bounds3::EMPTY, |b, p| b.union(p.bounds));
    if n == 1 {
        push_leaf(nodes, bounds, start, n);
        return;
    }
    let cbounds = slice
        .iter()
        .fold(Bounds3::EMPTY, |b, p| b.union_point(p.centroid));
    let extent = cbounds.diagonal();
    let mut split: Option<(usize, usize)> = None; // (axis, mid)
    if depth < MAX_SAH_DEPTH {
        // Binned SAH over all three axes; the best split's children's bounds.
        let mut best = (f32::INFINITY, 0usize, 0usize);
        let mut best_children = (Bounds3::EMPTY, Bounds3::EMPTY);
        for axis in 0..3 {
            if extent[axis] <= 0.0 {
                continue;
            }
            let mut bins = [Bin::default(); BINS];
            let scale = BINS as f32 / extent[axis];
            for p in slice.iter() {
                let b = (((p.centroid[axis] - cbounds.min[axis]) * scale) as usize).min(BINS - 1);
                bins[b].count += 1;
                bins[b].singles += (p.id.sub == super::SINGLE) as usize;
                bins[b].bounds = bins[b].bounds.union(p.bounds);
            }
            // Sweep from the right to get suffix areas, then from the left.
            let mut right_bounds = [Bounds3::EMPTY; BINS];
            let mut right_area = [0.0f32; BINS];
            let mut right_count = [(0usize, 0usize); BINS];
            let mut acc = Bounds3::EMPTY;
            let mut cnt = (0, 0);
            for b in (1..BINS).rev() {
                acc = acc.union(bins[b].bounds);
                cnt = (cnt.0 + bins[b].count, cnt.1 + bins[b].singles);
                right_bounds[b] = acc;
                right_area[b] = acc.surface_area();
                right_count[b] = cnt;
            }
            let mut acc = Bounds3::EMPTY;
            let mut cnt = (0, 0);
            for b in 0..BINS - 1 {
                acc = acc.union(bins[b].bounds);
                cnt = (cnt.0 + bins[b].count, cnt.1 + bins[b].singles);
                let right = right_count[b + 1];
                if cnt.0 == 0 || right.0 == 0 {
                    continue;
                }
                let cost = leaf_cost(cnt.0, cnt.1) * acc.surface_area()
                    + leaf_cost(right.0, right.1) * right_area[b + 1];
                if cost < best.0 {
                    best = (cost, axis, b);
                    best_children = (acc, right_bounds[b + 1]);
                }
            }
        }
        let area = bounds.surface_area();
        let singles = slice.iter().filter(|p| p.id.sub == super::SINGLE).count();
        if best.0.is_finite() {
            let cost = TRAVERSAL_COST
                + if area > 0.0 {
                    best.0 / area
                } else {
                    leaf_cost(n, singles)
                };
            let (left, right) = best_children;
            let cost = cost * split_discount(bounds, left, right, best.1);
            if n <= MAX_LEAF && cost >= leaf_cost(n, singles) {
                push_leaf(nodes, bounds, start, n);
                return;
            }
            let (axis, b) = (best.1, best.2);
            let scale = BINS as f32 / extent[axis];
            let min = cbounds.min[axis];
            let mid = partition(slice, |p| {
                (((p.centroid[axis] - min) * scale) as usize).min(BINS - 1) <= b
            });
            if mid > 0 && mid < n {
                split = Some((axis, mid));
            }
        }
    }
    let (axis, mid) = match split {
        Some(s) => s,
        None => {
            if n <= MAX_LEAF && extent.max_element() <= 0.0 {
                push_leaf(nodes, bounds, start, n);
                return;
            }
            if n <= MAX_LEAF.min(u16::MAX as usize) && depth >= MAX_SAH_DEPTH {
                push_leaf(nodes, bounds, start, n);
                return;
            }
            // Equal counts along the widest centroid axis.
            let axis = cbounds.max_extent();
            let mid = n / 2;
            slice.select_nth_unstable_by(mid, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
            (axis, mid)
        }
    };
    let me = nodes.len();
    nodes.push(Node::new(bounds, 0, 0, axis as u16));
    build_recursive(prims, start, start + mid, depth + 1, nodes);
    let next = nodes.len() as u32;
    nodes[me].set_offset(next);
    build_recursive(prims, start + mid, end, depth + 1, nodes);
}

/// In-place partition; returns the number of elements satisfying `pred`.
fn partition<T>(s: &mut [T], pred: impl Fn(&T) -> bool) -> usize {
    let mut i = 0;
    for j in 0..s.len() {
        if pred(&s[j]) {
            s.swap(i, j);
            i += 1;
        }
    }
    i
}
