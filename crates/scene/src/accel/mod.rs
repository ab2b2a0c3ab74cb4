//! A bounding volume hierarchy over shapes and mesh triangles: built with
//! the binned surface-area heuristic, flattened to depth-first order for
//! traversal, with the leaves' triangles stored in traversal order as groups
//! of four ([`leaf4`]). Queries walk an 8-wide collapse of it ([`wide`]):
//! nearest hits front to back in the binary tree's order, any-hit (shadow)
//! queries in no order.

mod build;
mod leaf4;
mod wide;

use glam::{Vec3, Vec3A, Vec4};

use crate::fp::gamma;
use crate::geometry::{Bounds3, Ray};
use crate::interaction::{HitDetail, SurfaceInteraction};
use crate::shapes::BuiltShape;
use crate::shapes::{TriRay, intersect_triangle};
use build::{BuildPrim, MAX_LEAF, build_recursive};
use leaf4::{Tri4, TriRay4, group_leaves, intersect_lane, intersect4};
use wide::{WideNode, collapse};

/// Traversal stack size (MAX_SAH_DEPTH + log2 of the largest primitive count).
const STACK: usize = 96;

thread_local! {
    /// The nearest-hit traversal stack of this thread, reused by every query
    /// (see [`with_stack`]).
    static BINARY_STACK: std::cell::Cell<Option<Box<[u32; STACK]>>> =
        const { std::cell::Cell::new(None) };
}

/// Runs `f` with this thread's reusable traversal stack of `N` entries,
/// taken from `slot` for the duration of the query and put back after: a
/// query does not zero a fresh stack (the entries above the stack pointer
/// are never read). The stack is allocated on a thread's first query; a
/// nested query on the same thread (none today) would get a fresh one.
#[inline(always)]
pub(crate) fn with_stack<T: Copy + Default, const N: usize, R>(
    slot: &'static std::thread::LocalKey<std::cell::Cell<Option<Box<[T; N]>>>>,
    f: impl FnOnce(&mut [T; N]) -> R,
) -> R {
    let mut stack = take_stack(slot);
    let r = f(&mut stack);
    slot.set(Some(stack));
    r
}

/// The first half of [`with_stack`] for a caller that puts the stack back
/// itself (`slot.set(Some(stack))`), so that its traversal is not a
/// closure (which the compiler keeps a call of its own when it is large).
#[inline(always)]
pub(crate) fn take_stack<T: Copy + Default, const N: usize>(
    slot: &'static std::thread::LocalKey<std::cell::Cell<Option<Box<[T; N]>>>>,
) -> Box<[T; N]> {
    slot.take().unwrap_or_else(|| Box::new([T::default(); N]))
}
/// Marks a primitive that is a whole shape rather than a mesh triangle.
const SINGLE: u32 = u32::MAX;
/// A flattened node: a leaf holds `count > 0` primitives from `offset`; an
/// interior node's first child follows it and its second child is `offset`.
/// The box corners are SIMD lanes 0–2 (one aligned load each); lane 3 of
/// `lo` holds the bits of `offset`, lane 3 of `hi` those of `count | axis << 16`.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(32))]
struct Node {
    lo: Vec4,
    hi: Vec4,
}

impl Node {
    fn new(bounds: Bounds3, offset: u32, count: u16, axis: u16) -> Node {
        Node {
            lo: bounds.min.extend(f32::from_bits(offset)),
            hi: bounds
                .max
                .extend(f32::from_bits(count as u32 | (axis as u32) << 16)),
        }
    }
    #[inline(always)]
    fn offset(&self) -> u32 {
        self.lo.w.to_bits()
    }
    #[inline(always)]
    fn count(&self) -> u16 {
        self.hi.w.to_bits() as u16
    }
    #[inline(always)]
    fn axis(&self) -> usize {
        (self.hi.w.to_bits() >> 16) as usize
    }
    fn set_offset(&mut self, offset: u32) {
        self.lo.w = f32::from_bits(offset);
    }
}

/// A primitive in traversal order as the build hands it to the leaf groups
/// ([`leaf4`]): a triangle's world vertices and its ids; unused vertices for
/// shapes.
#[derive(Clone, Copy, Debug)]
struct PackedPrim {
    v: [Vec3; 3],
    id: PrimId,
}

/// A primitive's shape and, for a mesh triangle, its index in the mesh
/// ([`SINGLE`] for a whole shape).
#[derive(Clone, Copy, Debug)]
struct PrimId {
    shape: u32,
    sub: u32,
}

/// The scene's acceleration structure.
pub struct Bvh {
    nodes: Vec<Node>,
    wide: Vec<WideNode>,
    /// The leaves' primitives in groups of four, in traversal order (what
    /// the 8-wide tree's leaf slots point to).
    groups: Vec<Tri4>,
    /// The primitives' ids in traversal order (their vertices are in
    /// `groups`).
    prims: Vec<PrimId>,
    shapes: Vec<BuiltShape>,
}

impl std::fmt::Debug for Bvh {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Bvh")
            .field("nodes", &self.nodes.len())
            .field("primitives", &self.prims.len())
            .finish()
    }
}

/// The most primitives (triangles and whole shapes) a [`Bvh`] holds: its
/// 8-wide nodes address children and leaf groups with 27 bits, and a tree
/// over n primitives has fewer than n wide nodes and at most n groups.
pub const MAX_PRIMITIVES: usize = 1 << 27;

/// The world vertices of primitive `id` of `shapes` if it is a mesh
/// triangle (zero for a whole shape).
fn prim_vertices(shapes: &[BuiltShape], id: PrimId) -> [Vec3; 3] {
    match &shapes[id.shape as usize] {
        BuiltShape::Mesh(m) => m.triangle_vertices(id.sub),
        BuiltShape::Single(_) => [Vec3::ZERO; 3],
    }
}

/// [`Bvh::check_size`] for `n` primitives.
fn check_primitive_count(n: usize) -> Result<(), String> {
    if n > MAX_PRIMITIVES {
        return Err(format!(
            "the scene has {n} primitives (triangles and other shapes); nyquist's BVH holds at most {MAX_PRIMITIVES}"
        ));
    }
    Ok(())
}

impl Bvh {
    /// Checks that `shapes` fit in a BVH ([`MAX_PRIMITIVES`]), before
    /// anything is built; the error says how many primitives there are.
    pub fn check_size(shapes: &[BuiltShape]) -> Result<(), String> {
        check_primitive_count(shapes.iter().map(|s| s.part_count()).sum())
    }

    /// Builds the hierarchy over every triangle of the meshes and every other
    /// shape. Hits report `shape_id` = index into `shapes` and `sub_index` =
    /// the triangle index in a mesh (0 otherwise). Panics beyond
    /// [`MAX_PRIMITIVES`] ([`Bvh::check_size`] says so first).
    pub fn build(shapes: &[BuiltShape]) -> Bvh {
        let mut prims = Vec::with_capacity(shapes.iter().map(|s| s.part_count()).sum());
        for (si, s) in shapes.iter().enumerate() {
            match s {
                BuiltShape::Mesh(m) => {
                    for t in 0..m.triangle_count() as u32 {
                        let [a, b, c] = m.triangle_vertices(t);
                        let bounds = Bounds3::from_point(a).union_point(b).union_point(c);
                        prims.push(BuildPrim {
                            bounds,
                            centroid: bounds.centroid(),
                            id: PrimId {
                                shape: si as u32,
                                sub: t,
                            },
                        });
                    }
                }
                BuiltShape::Single(sh) => {
                    let bounds = sh.bounds();
                    if bounds.is_empty() {
                        continue;
                    }
                    prims.push(BuildPrim {
                        bounds,
                        centroid: bounds.centroid(),
                        id: PrimId {
                            shape: si as u32,
                            sub: SINGLE,
                        },
                    });
                }
            }
        }
        let mut nodes = Vec::with_capacity(2 * prims.len() / MAX_LEAF.max(2) + 1);
        if !prims.is_empty() {
            let n = prims.len();
            build_recursive(&mut prims, 0, n, 0, &mut nodes);
        }
        let packed: Vec<PackedPrim> = prims
            .iter()
            .map(|p| PackedPrim {
                v: prim_vertices(shapes, p.id),
                id: p.id,
            })
            .collect();
        let (groups, first_group) = group_leaves(
            &packed,
            nodes
                .iter()
                .filter(|n| n.count() > 0)
                .map(|n| (n.offset() as usize, n.count() as usize)),
        );
        let wide = collapse(&nodes, &first_group);
        Bvh {
            nodes,
            wide,
            groups,
            prims: packed.iter().map(|p| p.id).collect(),
            shapes: shapes.to_vec(),
        }
    }

    /// Bounds of everything.
    pub fn bounds(&self) -> Bounds3 {
        match self.nodes.first() {
            Some(n) => Bounds3 {
                min: n.lo.truncate(),
                max: n.hi.truncate(),
            },
            None => Bounds3::EMPTY,
        }
    }

    /// Number of primitives (triangles plus other shapes).
    pub fn primitive_count(&self) -> usize {
        self.prims.len()
    }

    /// Number of nodes of the flattened binary tree.
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// Bytes of the BVH itself: its binary and 8-wide nodes, its leaf groups
    /// (a triangle's three vertices are copied there), its primitives' ids
    /// and its list of shapes — not the meshes they point to
    /// ([`crate::shapes::TriangleMesh::memory_bytes`]).
    pub fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        size_of::<Self>()
            + self.nodes.len() * size_of::<Node>()
            + self.wide.len() * size_of::<WideNode>()
            + self.groups.len() * size_of::<Tri4>()
            + self.prims.len() * size_of::<PrimId>()
            + self.shapes.len() * size_of::<BuiltShape>()
    }

    /// The shapes it was built from.
    pub fn shapes(&self) -> &[BuiltShape] {
        &self.shapes
    }

    /// The nearest hit with `0 < t < ray.t_max`, through the 8-wide tree
    /// front to back (see [`wide`]); the same hit as
    /// [`Bvh::intersect_binary`] on every ray.
    #[inline]
    pub fn intersect(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        self.intersect_with(ray, HitDetail::ALL)
    }

    /// [`Bvh::intersect`] with only the optional parts of the hit that
    /// `detail` asks for (see [`HitDetail`],
    /// [`crate::shapes::TriangleMesh::interaction_with`] and
    /// [`crate::shapes::Shape::intersect_with`]).
    #[inline]
    pub fn intersect_with(&self, ray: &Ray, detail: HitDetail) -> Option<SurfaceInteraction> {
        let mut near = Nearest::new(ray, detail);
        self.nearest_wide(ray, &mut near);
        self.finish_nearest(ray, &mut near)
    }

    /// The nearest hit's distance and primitive, without its surface
    /// interaction (what Embree's `rtcIntersect1` returns): the same hit as
    /// [`Bvh::intersect`], through the same traversal.
    #[inline]
    pub fn intersect_hit(&self, ray: &Ray) -> Option<PrimitiveHit> {
        let mut near = Nearest::new(ray, HitDetail::NONE);
        self.nearest_wide(ray, &mut near);
        if let Some(si) = &near.best_single {
            return Some(PrimitiveHit {
                t: si.t,
                shape: si.shape_id,
                sub: 0,
                b: [0.0; 3],
            });
        }
        let (k, t, b) = near.best_tri?;
        let id = self.prims[k as usize];
        Some(PrimitiveHit {
            t,
            shape: id.shape,
            sub: id.sub,
            b,
        })
    }

    /// The nearest hit with `0 < t < ray.t_max` through the binary tree,
    /// children in the order of the ray's direction signs: the reference
    /// that [`Bvh::intersect`] must match (tests, benchmarks).
    pub fn intersect_binary(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        if self.nodes.is_empty() {
            return None;
        }
        let tri_ray = TriRay::new(ray);
        let br = BoxRay::new(ray);
        let neg = br.neg;
        let mut near = Nearest::new(ray, HitDetail::ALL);
        with_stack(&BINARY_STACK, |stack| {
            let mut sp = 0usize;
            let mut i = 0usize;
            loop {
                let node = &self.nodes[i];
                if hit_box(node, &br, near.t_max) {
                    if node.count() > 0 {
                        self.leaf_nearest(
                            ray,
                            &tri_ray,
                            node.offset() as usize,
                            node.count() as usize,
                            &mut near,
                        );
                        if sp == 0 {
                            break;
                        }
                        sp -= 1;
                        i = stack[sp] as usize;
                    } else if neg[node.axis()] {
                        stack[sp] = (i + 1) as u32;
                        sp += 1;
                        i = node.offset() as usize;
                    } else {
                        stack[sp] = node.offset();
                        sp += 1;
                        i += 1;
                    }
                } else {
                    if sp == 0 {
                        break;
                    }
                    sp -= 1;
                    i = stack[sp] as usize;
                }
            }
        });
        self.finish_nearest(ray, &mut near)
    }

    /// Tests the primitives `start..start + count` for a nearer hit than
    /// `near.t_max`: a primitive replaces the best one when its test passes
    /// with the current `t_max` (so of two primitives at the same `t` the
    /// first one tested whose test accepts it last wins; both traversals
    /// test leaves in the same order).
    #[inline(always)]
    fn leaf_nearest(
        &self,
        ray: &Ray,
        tri_ray: &TriRay,
        start: usize,
        count: usize,
        near: &mut Nearest,
    ) {
        for k in start..start + count {
            if self.prims[k].sub != SINGLE {
                if let Some((t, b)) = intersect_triangle(tri_ray, near.t_max, &self.vertices(k)) {
                    near.set_triangle(k, t, b);
                }
            } else {
                self.single_nearest(ray, k, near);
            }
        }
    }

    /// [`Bvh::leaf_nearest`] for a leaf of the 8-wide tree: its `count`
    /// primitives in the groups from `first`, each group's triangles in one
    /// SIMD test, then its lanes in primitive order (the same hits as the
    /// scalar loop, ties included).
    #[inline(always)]
    fn leaf_nearest_wide(
        &self,
        ray: &Ray,
        r4: &TriRay4,
        first: usize,
        count: usize,
        near: &mut Nearest,
    ) {
        for g in self.leaf_groups(first, count) {
            let lanes = intersect4(r4, near.t_max, g);
            for lane in set_bits(lanes.hit | lanes.exact | g.others()) {
                let k = g.prim(lane);
                if lanes.exact >> lane & 1 != 0 {
                    if let Some((t, b)) = intersect_lane(r4, near.t_max, g, lane) {
                        near.set_triangle(k, t, b);
                    }
                } else if g.others() >> lane & 1 != 0 {
                    self.single_nearest(ray, k, near);
                } else if lanes.accepts(lane, near.t_max) {
                    let (t, b) = lanes.hit_of(lane);
                    near.set_triangle(k, t, b);
                }
            }
        }
    }

    /// True if a primitive of the 8-wide tree's leaf (`count` primitives in
    /// the groups from `first`) is hit with `0 < t < ray.t_max` (in any
    /// order: the answer is the same). `r4` is the ray prepared for the
    /// triangle test, prepared here at the first group that holds
    /// triangles (a leaf of other shapes only, such as a sphere's, does not
    /// need it).
    #[inline(always)]
    fn leaf_any_wide(
        &self,
        ray: &Ray,
        r4: &mut Option<TriRay4>,
        first: usize,
        count: usize,
    ) -> bool {
        for g in self.leaf_groups(first, count) {
            if g.triangles() != 0 {
                let r4 = r4.get_or_insert_with(|| TriRay4::new(TriRay::new(ray)));
                let lanes = intersect4(r4, ray.t_max, g);
                if lanes.hit != 0 {
                    return true;
                }
                for lane in set_bits(lanes.exact) {
                    if intersect_lane(r4, ray.t_max, g, lane).is_some() {
                        return true;
                    }
                }
            }
            for lane in set_bits(g.others()) {
                let id = self.prims[g.prim(lane)];
                if matches!(&self.shapes[id.shape as usize], BuiltShape::Single(s) if s.intersect_p(ray))
                {
                    return true;
                }
            }
        }
        false
    }

    /// The groups of the 8-wide tree's leaf of `count` primitives whose
    /// groups start at `first`.
    #[inline(always)]
    fn leaf_groups(&self, first: usize, count: usize) -> &[Tri4] {
        &self.groups[first..first + count.div_ceil(4)]
    }

    /// The world vertices of primitive `k`, a mesh triangle (for the binary
    /// tree's reference traversal; the 8-wide tree reads them from its
    /// groups).
    fn vertices(&self, k: usize) -> [Vec3; 3] {
        prim_vertices(&self.shapes, self.prims[k])
    }

    /// Tests primitive `k`, a whole shape, for a nearer hit than `near.t_max`.
    #[inline(never)]
    fn single_nearest(&self, ray: &Ray, k: usize, near: &mut Nearest) {
        let id = self.prims[k];
        if let BuiltShape::Single(s) = &self.shapes[id.shape as usize] {
            let r = Ray {
                t_max: near.t_max,
                ..*ray
            };
            if let Some(mut si) = s.intersect_with(&r, near.detail) {
                near.t_max = si.t;
                si.shape_id = id.shape;
                si.sub_index = 0;
                near.best_single = Some(si);
                near.best_tri = None;
            }
        }
    }

    /// The surface interaction of a finished nearest-hit query.
    #[inline(always)]
    fn finish_nearest(&self, ray: &Ray, near: &mut Nearest) -> Option<SurfaceInteraction> {
        // Tested before it is taken: `take` would copy the whole option
        // (148 bytes) on every query, most of which end on a triangle.
        if near.best_single.is_some() {
            return near.best_single.take();
        }
        let (k, t, b) = near.best_tri?;
        let id = self.prims[k as usize];
        let BuiltShape::Mesh(m) = &self.shapes[id.shape as usize] else {
            unreachable!("triangle primitive of a non-mesh shape");
        };
        // Built where the caller's option holds it (no copy of the interaction).
        let mut out = Some(m.interaction_with(id.sub, ray, t, b, near.detail.normal_derivatives));
        if let Some(si) = &mut out {
            si.shape_id = id.shape;
        }
        out
    }
}

/// The set bits of `mask`, lowest first: the lanes of a leaf group or the
/// children of a wide node that a test's mask selects.
#[inline(always)]
pub(super) fn set_bits(mut mask: u32) -> impl Iterator<Item = usize> {
    std::iter::from_fn(move || {
        (mask != 0).then(|| {
            let bit = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            bit
        })
    })
}

/// A nearest hit before its surface interaction is built.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PrimitiveHit {
    /// Ray parameter of the hit.
    pub t: f32,
    /// Index of the shape (into the shapes the BVH was built over).
    pub shape: u32,
    /// The triangle within a mesh (0 for other shapes).
    pub sub: u32,
    /// Barycentric coordinates of the hit on a triangle (zero otherwise).
    pub b: [f32; 3],
}

/// The state of a nearest-hit query: the distance to beat and the best
/// hit so far (a triangle by traversal index, distance and barycentrics,
/// or a whole shape's interaction).
pub(super) struct Nearest {
    /// The optional parts of the hit's interaction to compute
    /// ([`Shape::intersect_with`]).
    detail: HitDetail,
    t_max: f32,
    best_tri: Option<(u32, f32, [f32; 3])>,
    best_single: Option<SurfaceInteraction>,
}

impl Nearest {
    #[inline(always)]
    fn new(ray: &Ray, detail: HitDetail) -> Nearest {
        Nearest {
            detail,
            t_max: ray.t_max,
            best_tri: None,
            best_single: None,
        }
    }

    /// Makes triangle primitive `k`, hit at `t` with barycentrics `b`, the
    /// best hit.
    #[inline(always)]
    fn set_triangle(&mut self, k: usize, t: f32, b: [f32; 3]) {
        self.t_max = t;
        self.best_tri = Some((k as u32, t, b));
        self.best_single = None;
    }
}

/// A ray prepared for slab tests: origin and reciprocal direction, with
/// zero direction components mapped to ±`f32::MAX` rather than ±∞ so that
/// an origin on a slab plane gives 0, not NaN.
struct BoxRay {
    o: Vec3A,
    inv_d: Vec3A,
    neg: [bool; 3],
}

impl BoxRay {
    /// The ray's octant: bit `a` set where the direction's component `a`
    /// is negative (the 8-wide nodes' per-octant child order).
    #[inline(always)]
    fn octant(&self) -> usize {
        self.neg[0] as usize | (self.neg[1] as usize) << 1 | (self.neg[2] as usize) << 2
    }

    #[inline(always)]
    fn new(ray: &Ray) -> BoxRay {
        // One SIMD division (the same quotients as three scalar ones).
        let d = Vec3A::from(ray.d);
        let inv_d = Vec3A::select(
            d.cmpeq(Vec3A::ZERO),
            Vec3A::splat(f32::MAX).copysign(d),
            Vec3A::ONE / d,
        );
        let neg = inv_d.cmplt(Vec3A::ZERO).bitmask();
        BoxRay {
            o: Vec3A::from(ray.o),
            inv_d,
            neg: [neg & 1 != 0, neg & 2 != 0, neg & 4 != 0],
        }
    }
}

/// Slab test with the far distance widened by 2γ₃ (pbrt-v3 §3.9.6) so that
/// rounding never culls a box the ray touches.
#[inline(always)]
fn hit_box(node: &Node, r: &BoxRay, t_max: f32) -> bool {
    let t0 = (Vec3A::from_vec4(node.lo) - r.o) * r.inv_d;
    let t1 = (Vec3A::from_vec4(node.hi) - r.o) * r.inv_d;
    let near = t0.min(t1);
    let far = t0.max(t1) * (1.0 + 2.0 * gamma(3));
    let t_near = near.max_element().max(0.0);
    let t_far = far.min_element().min(t_max);
    t_near <= t_far
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_primitive_limit_is_the_wide_trees_index_range() {
        assert_eq!(check_primitive_count(0), Ok(()));
        assert_eq!(check_primitive_count(MAX_PRIMITIVES), Ok(()));
        let e = check_primitive_count(MAX_PRIMITIVES + 1).unwrap_err();
        assert!(
            e.contains("134217729 primitives") && e.contains("at most 134217728"),
            "{e}"
        );
        assert_eq!(Bvh::check_size(&[]), Ok(()));
    }
}
