//! The 8-wide tree that every query traverses: the binary tree collapsed so
//! that one test of two 4-lane SIMD halves decides which of up to eight
//! children a ray enters (SSE2, so no CPU-dependent code path: the same
//! hits on every x86-64 machine). Nearest-hit queries visit the children in
//! the order the binary tree's traversal would (first child first unless the
//! ray runs against the split axis), so they test leaves in the same order
//! and find the same hit.
//!
//! Measured against the 4-wide tree it replaced (the same code with `WIDTH`
//! 4): mesh-open 512² × 64 spp 7.10 s → 6.77 s, and nyquist/Embree time
//! ratios 1.27–1.52 → 1.22–1.41 (README, "Speed").

use glam::Vec4;

use super::leaf4::TriRay4;
use super::{BoxRay, Bvh, Nearest, Node, STACK, set_bits};
use crate::fp::gamma;
use crate::geometry::{Bounds3, Ray};
use crate::interaction::HitDetail;
use crate::shapes::TriRay;

/// Traversal stack of the 8-wide tree: up to `WIDTH - 1` pending children per level,
/// and the 8-wide tree is no deeper than the binary one (plus one slot: a
/// node's pushes write one entry past those they keep), rounded up to a
/// power of two so that masking an index with `WIDE_STACK - 1` (which never
/// changes it) stands in for a bounds check.
const WIDE_STACK: usize = ((WIDTH - 1) * STACK + WIDTH + 1).next_power_of_two();

/// Where a ray's entry distance into a box starts: the smallest positive
/// `f32` (a subnormal), so that a box whose far distance is 0 is not
/// entered (see [`WideRay::test`]). A hit closer than it (`t` below
/// 1.4·10⁻⁴⁵) would be missed: the triangle test's own error bound rejects
/// such distances, and no quadric reaches its padded box's face.
const ENTRY_FLOOR: f32 = f32::from_bits(1);

/// Children per node of the wide tree.
const WIDTH: usize = 8;
/// SIMD vectors (of four lanes) per coordinate of a node's boxes.
const HALVES: usize = WIDTH / 4;
/// Bits per slot of a node's per-octant visiting order.
const ORDER_BITS: usize = WIDTH.trailing_zeros() as usize;
// Whole SIMD halves, and rank keys (`Kid::key`) of at most 7 path bits.
const _: () = assert!(WIDTH % 4 == 0 && WIDTH <= 8);

/// A pending child on the traversal stack (8 bytes): its slot as [`pack`]
/// stored it (node index, or a leaf's first group and primitive count),
/// decoded only when it is visited, and the distance at which the ray
/// enters its box.
#[derive(Clone, Copy, Default)]
struct Pending {
    slot: u32,
    near: f32,
}

impl Pending {
    /// The root, node 0 ([`pack`]`(0, 0)`), where every query starts.
    const ROOT: Pending = Pending { slot: 0, near: 0.0 };

    /// The node index, or the leaf's first group.
    #[inline(always)]
    fn child(self) -> u32 {
        self.slot >> COUNT_BITS
    }

    /// The leaf's primitive count (0 for a node).
    #[inline(always)]
    fn count(self) -> u32 {
        self.slot & ((1 << COUNT_BITS) - 1)
    }
}

/// `$body` with the const `$k` equal to `$octant` (0 to 7): a traversal
/// below the root compiled once per ray octant, whose node tests then read
/// each axis's near and far slabs at fixed places.
macro_rules! by_octant {
    ($octant:expr, |$k:ident| $body:expr) => {
        match $octant {
            0 => {
                const $k: usize = 0;
                $body
            }
            1 => {
                const $k: usize = 1;
                $body
            }
            2 => {
                const $k: usize = 2;
                $body
            }
            3 => {
                const $k: usize = 3;
                $body
            }
            4 => {
                const $k: usize = 4;
                $body
            }
            5 => {
                const $k: usize = 5;
                $body
            }
            6 => {
                const $k: usize = 6;
                $body
            }
            _ => {
                const $k: usize = 7;
                $body
            }
        }
    };
}

thread_local! {
    /// The traversal stack of this thread, reused by every query (taken
    /// with [`super::take_stack`] and put back by the query).
    static WIDE_STACK_SLOT: std::cell::Cell<Option<Box<[Pending; WIDE_STACK]>>> =
        const { std::cell::Cell::new(None) };
}

/// An 8-wide node (256 bytes, four cache lines): the boxes of up to eight
/// children as SIMD lanes (`bounds[a][h]` the lower corners' coordinate `a`
/// of slots `4h..4h + 4`, `bounds[3 + a][h]` the upper ones'); per slot a
/// child packed by [`pack`] (a node, a leaf's groups, or nothing: an unused
/// slot has an empty box that no ray enters); and per ray octant (bit `a`
/// set when the direction's component `a` is negative) the order of the
/// slots in which the binary tree's traversal reaches them, `ORDER_BITS`
/// bits per slot, first in the lowest bits.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(super) struct WideNode {
    bounds: [[Vec4; HALVES]; 6],
    slot: [u32; WIDTH],
    order: [u32; 8],
}

/// Bits of a slot that hold a leaf's primitive count (the rest hold the
/// node or first group index).
const COUNT_BITS: u32 = 5;
// The index bits address MAX_PRIMITIVES nodes or groups.
const _: () = assert!(1usize << (32 - COUNT_BITS) == super::MAX_PRIMITIVES);

/// A slot's child: node `index` (`count == 0`) or the leaf of `count`
/// primitives in the groups from `index`.
fn pack(index: usize, count: usize) -> u32 {
    assert!(
        index < 1 << (32 - COUNT_BITS) && count < 1 << COUNT_BITS,
        "BVH too large: node or group index {index}, leaf of {count} primitives"
    );
    (index as u32) << COUNT_BITS | count as u32
}

impl WideNode {
    /// Slot `c` as a pending child entered at distance `near`.
    #[inline(always)]
    fn pending(&self, c: usize, near: f32) -> Pending {
        Pending {
            slot: self.slot[c % WIDTH],
            near,
        }
    }
}

/// A child of an 8-wide node being collapsed: its binary node and the path
/// to it from the 8-wide node's binary root (at most `WIDTH - 1` steps: per
/// step the split axis and the side taken, 0 for the first child).
#[derive(Clone, Copy, Default)]
struct Kid {
    node: usize,
    depth: usize,
    axis: [usize; WIDTH - 1],
    side: [u8; WIDTH - 1],
}

impl Kid {
    /// The child's rank key for a ray in `octant`: the sides it takes, each
    /// flipped where the ray runs against that step's split axis, as bits
    /// from the most significant down. No child's path is a prefix of
    /// another's, so ordering by key is the binary traversal's order.
    fn key(&self, octant: usize) -> u8 {
        let mut key = 0;
        for d in 0..WIDTH - 1 {
            if d < self.depth {
                key |= (self.side[d] ^ ((octant >> self.axis[d]) & 1) as u8) << (WIDTH - 2 - d);
            }
        }
        key
    }

    /// The two children of this (interior) kid.
    fn open(&self, bin: &[Node]) -> [Kid; 2] {
        let n = &bin[self.node];
        let mut first = *self;
        first.node = self.node + 1;
        first.axis[self.depth] = n.axis();
        first.side[self.depth] = 0;
        first.depth += 1;
        let mut second = first;
        second.node = n.offset() as usize;
        second.side[self.depth] = 1;
        [first, second]
    }
}

/// Cost of visiting a wide node, relative to testing one group of four
/// triangles, in the collapse's surface-area cost.
const WIDE_NODE_COST: f32 = 1.0;

/// The collapse's choice of every wide node's children: for a fixed binary
/// tree, the cut of each subtree into at most `WIDTH` children that
/// minimises the surface-area cost of the whole wide tree (the dynamic
/// programme of Ylitie, Karras and Laine 2017, without their leaf
/// re-packing: binary leaves stay whole). Per binary node and budget `k`
/// (1..=`WIDTH` children), `split[n][k]` is how many of the `k` its first
/// child gets, or 0 if the subtree is best one child: a leaf or a wide
/// node of its own.
struct Plan {
    split: Vec<[u8; WIDTH + 1]>,
    /// For an interior node that becomes a wide node: its first child's
    /// share of the `WIDTH` slots.
    open_split: Vec<u8>,
}

impl Plan {
    fn new(bin: &[Node]) -> Plan {
        let n = bin.len();
        let mut cost = vec![[0.0f32; WIDTH + 1]; n];
        let mut split = vec![[0u8; WIDTH + 1]; n];
        let mut open_split = vec![0u8; n];
        // Children follow their parents in the depth-first order.
        for i in (0..n).rev() {
            let node = &bin[i];
            let area = Bounds3 {
                min: node.lo.truncate(),
                max: node.hi.truncate(),
            }
            .surface_area();
            if node.count() > 0 {
                let c = area * (node.count() as usize).div_ceil(4) as f32;
                cost[i] = [c; WIDTH + 1];
                continue;
            }
            let (cl, cr) = (cost[i + 1], cost[node.offset() as usize]);
            // Best split of a budget of k children between the two.
            let best = |k: usize| {
                (1..k)
                    .map(|j| (cl[j] + cr[k - j], j))
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .unwrap_or((f32::INFINITY, 0))
            };
            let (open, j) = best(WIDTH);
            open_split[i] = j as u8;
            let whole = area * WIDE_NODE_COST + open;
            cost[i][1] = whole;
            for k in 2..=WIDTH {
                let (c, j) = best(k);
                if c < whole {
                    cost[i][k] = c;
                    split[i][k] = j as u8;
                } else {
                    cost[i][k] = whole;
                }
            }
        }
        Plan { split, open_split }
    }

    /// Appends to `kids` the children that `kid`'s subtree becomes with a
    /// budget of `k`, in binary order.
    fn expand(&self, bin: &[Node], kid: Kid, k: usize, kids: &mut [Kid; WIDTH], len: &mut usize) {
        let j = self.split[kid.node][k] as usize;
        if j == 0 {
            kids[*len] = kid;
            *len += 1;
            return;
        }
        let [a, b] = kid.open(bin);
        self.expand(bin, a, j, kids, len);
        self.expand(bin, b, k - j, kids, len);
    }
}

/// Collapses the binary tree into 8-wide nodes, each node's children the
/// cut of its binary subtree that [`Plan`] found cheapest (5.9 children a
/// node on the shared meshes; the greedy collapse it replaced, which opened
/// the child of largest area until eight, reached 4.2–4.6). A leaf slot
/// points to the leaf's first group of four primitives:
/// `first_group[start]` for the binary leaf of primitives from `start`.
pub(super) fn collapse(bin: &[Node], first_group: &[u32]) -> Vec<WideNode> {
    if bin.is_empty() {
        return Vec::new();
    }
    let mut out: Vec<WideNode> = Vec::with_capacity(bin.len() / 2 + 1);
    let bounds = |i: usize| Bounds3 {
        min: bin[i].lo.truncate(),
        max: bin[i].hi.truncate(),
    };
    let plan = Plan::new(bin);
    let mut todo: Vec<(usize, Option<(usize, usize)>)> = vec![(0, None)];
    while let Some((i, parent)) = todo.pop() {
        let me = out.len();
        if let Some((p, slot)) = parent {
            out[p].slot[slot] = pack(me, 0);
        }
        let root = Kid {
            node: i,
            ..Kid::default()
        };
        let mut kids = [Kid::default(); WIDTH];
        let mut len = 0;
        if bin[i].count() > 0 {
            kids[0] = root;
            len = 1;
        } else {
            let [a, b] = root.open(bin);
            let j = plan.open_split[i] as usize;
            plan.expand(bin, a, j, &mut kids, &mut len);
            plan.expand(bin, b, WIDTH - j, &mut kids, &mut len);
        }
        let kids = &kids[..len];
        let lo = [Vec4::splat(f32::INFINITY); HALVES];
        let hi = [Vec4::splat(f32::NEG_INFINITY); HALVES];
        let mut n = WideNode {
            bounds: [lo, lo, lo, hi, hi, hi],
            slot: [0; WIDTH],
            order: [0; 8],
        };
        for (octant, o) in n.order.iter_mut().enumerate() {
            // A slot's place is the number of kids before it; empty slots
            // (never entered) take the last places.
            let mut keys = [u8::MAX; WIDTH];
            for (key, k) in keys.iter_mut().zip(kids) {
                *key = k.key(octant);
            }
            *o = (0..WIDTH)
                .map(|s| {
                    let place = (0..WIDTH)
                        .filter(|&t| keys[t] < keys[s] || (keys[t] == keys[s] && t < s))
                        .count();
                    (s as u32) << (ORDER_BITS * place)
                })
                .sum();
        }
        for (slot, k) in kids.iter().enumerate() {
            let k = k.node;
            let b = bounds(k);
            for a in 0..3 {
                n.bounds[a][slot / 4][slot % 4] = b.min[a];
                n.bounds[3 + a][slot / 4][slot % 4] = b.max[a];
            }
            if bin[k].count() > 0 {
                n.slot[slot] = pack(
                    first_group[bin[k].offset() as usize] as usize,
                    bin[k].count() as usize,
                );
            }
        }
        out.push(n);
        for (slot, k) in kids.iter().enumerate().rev() {
            if bin[k.node].count() == 0 {
                todo.push((k.node, Some((me, slot))));
            }
        }
    }
    out
}

/// A ray's origin and reciprocal direction splatted across SIMD lanes (the
/// reciprocal also widened by 1 + 2γ₃ for the far distances, once per ray
/// rather than once per box), and its direction's signs: the ray enters a
/// box through its lower corner's slab on an axis where the direction is
/// positive, its upper one's where negative.
struct WideRay {
    o: [Vec4; 3],
    inv: [Vec4; 3],
    inv_far: [Vec4; 3],
    neg: [bool; 3],
}

impl WideRay {
    #[inline(always)]
    fn new(b: &BoxRay) -> WideRay {
        let inv = [
            Vec4::splat(b.inv_d.x),
            Vec4::splat(b.inv_d.y),
            Vec4::splat(b.inv_d.z),
        ];
        WideRay {
            o: [Vec4::splat(b.o.x), Vec4::splat(b.o.y), Vec4::splat(b.o.z)],
            inv,
            inv_far: inv.map(|i| i * (1.0 + 2.0 * gamma(3))),
            neg: b.neg,
        }
    }

    /// The bit mask of the children whose boxes the ray enters within
    /// `(0, t_max)` (far distances widened by 2γ₃), and the entry distances.
    #[inline(always)]
    fn test(&self, n: &WideNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        self.test_signs(n, t_max, self.neg)
    }

    /// [`WideRay::test`] for the ray octant `OCTANT`, known when compiled.
    #[inline(always)]
    fn test_octant<const OCTANT: usize>(&self, n: &WideNode, t_max: f32) -> (u32, [f32; WIDTH]) {
        self.test_signs(
            n,
            t_max,
            [OCTANT & 1 != 0, OCTANT & 2 != 0, OCTANT & 4 != 0],
        )
    }

    /// [`WideRay::test`] with the direction's signs `neg` (the ray's own,
    /// or its octant's as constants).
    #[inline(always)]
    fn test_signs(&self, n: &WideNode, t_max: f32, neg: [bool; 3]) -> (u32, [f32; WIDTH]) {
        let mut mask = 0;
        let mut nears = [0.0; WIDTH];
        for (h, lanes) in nears.chunks_exact_mut(4).enumerate() {
            // Slots fill from the first: a half whose first box is empty
            // (lower corner +∞) is all empty, and no ray enters it.
            if h > 0 && n.bounds[0][h].x == f32::INFINITY {
                break;
            }
            // Entry distances start just above 0, so that a box the ray
            // leaves at distance 0 (`far` = 0: the origin on the box's far
            // slab, as for a ray leaving a ground quad at y = 0, whose
            // origin's error bound along the normal is zero) is not
            // entered: every hit inside it is at t ≤ 0, none valid.
            let mut near = Vec4::splat(ENTRY_FLOOR);
            let mut far = Vec4::splat(t_max);
            // By index: `neg` indexed with the slabs' axis compiles to fewer
            // instructions than an iterator over it (measured, `max` build).
            #[allow(clippy::needless_range_loop)]
            for a in 0..3 {
                // Indices below 6 by construction (a bool is 0 or 1): no
                // bounds check, no select.
                let nb = n.bounds[a + 3 * neg[a] as usize][h];
                let fb = n.bounds[a + 3 * !neg[a] as usize][h];
                near = near.max((nb - self.o[a]) * self.inv[a]);
                far = far.min((fb - self.o[a]) * self.inv_far[a]);
            }
            mask |= near.cmple(far).bitmask() << (4 * h);
            lanes.copy_from_slice(&near.to_array());
        }
        (mask, nears)
    }
}

impl Bvh {
    /// The leaf (first group, primitive count) if `mask`, the root's test,
    /// enters exactly one child and that child is a leaf: then that leaf's
    /// test is the whole query, without the traversal stack (small scenes,
    /// whose root holds only leaves).
    #[inline(always)]
    fn lone_root_leaf(&self, mask: u32) -> Option<(usize, usize)> {
        if mask & mask.wrapping_sub(1) != 0 {
            return None;
        }
        let only = self.wide[0].pending(mask.trailing_zeros() as usize, 0.0);
        (only.count() > 0).then(|| (only.child() as usize, only.count() as usize))
    }

    /// Traversal of the 8-wide tree for any-hit queries (children in no
    /// particular order); `leaf(start, count)` tests a primitive range,
    /// returning true to stop.
    #[inline(always)]
    fn traverse_wide(&self, ray: &Ray, mut leaf: impl FnMut(usize, usize) -> bool) {
        if self.wide.is_empty() {
            return;
        }
        let br = BoxRay::new(ray);
        let wr = WideRay::new(&br);
        let t_max = ray.t_max;
        // The root first: a ray that enters none of its children costs one
        // node test, without the stack.
        let mask = wr.test(&self.wide[0], t_max).0;
        if mask == 0 {
            return;
        }
        if let Some((first, count)) = self.lone_root_leaf(mask) {
            leaf(first, count);
            return;
        }
        let octant = br.octant();
        // Not through `with_stack`'s closure, which stays a call of its own
        // (baseline code even inside the AVX2 tile loop): see `nearest_wide`.
        let mut stack = super::take_stack(&WIDE_STACK_SLOT);
        by_octant!(octant, |K| self
            .any_from::<K>(&wr, t_max, mask, &mut leaf, &mut stack));
        WIDE_STACK_SLOT.set(Some(stack));
    }

    /// [`Bvh::traverse_wide`] below the root (whose test entered `root`)
    /// for a ray of octant `OCTANT` (known when compiled: its node tests
    /// read their slabs at fixed places).
    #[inline(always)]
    fn any_from<const OCTANT: usize>(
        &self,
        wr: &WideRay,
        t_max: f32,
        root: u32,
        leaf: &mut impl FnMut(usize, usize) -> bool,
        stack: &mut [Pending; WIDE_STACK],
    ) {
        let mut sp = 0usize;
        // The node being expanded and the children its test entered.
        let (mut n, mut mask) = (&self.wide[0], root);
        loop {
            let mut cur = if mask != 0 {
                // Any-hit queries need no order: visit the last child
                // entered now and push the others.
                let last = 31 - mask.leading_zeros() as usize;
                mask &= !(1 << last);
                for c in set_bits(mask) {
                    stack[sp & (WIDE_STACK - 1)] = n.pending(c, 0.0);
                    sp += 1;
                }
                n.pending(last, 0.0)
            } else if sp == 0 {
                return;
            } else {
                sp -= 1;
                stack[sp & (WIDE_STACK - 1)]
            };
            while cur.count() != 0 {
                if leaf(cur.child() as usize, cur.count() as usize) || sp == 0 {
                    return;
                }
                sp -= 1;
                cur = stack[sp & (WIDE_STACK - 1)];
            }
            n = &self.wide[cur.child() as usize];
            mask = wr.test_octant::<OCTANT>(n, t_max).0;
        }
    }

    /// The nearest hit with `0 < t < near.t_max` through the 8-wide tree
    /// (children in the binary traversal's order for the ray's octant, a
    /// pending child skipped when the ray enters its box beyond the nearest
    /// hit found since it was pushed), as the traversal leaves it in `near`
    /// (filled in place, not returned: it holds a whole interaction): a
    /// triangle's index, distance and barycentrics, or a single shape's
    /// interaction.
    #[inline(always)]
    pub(super) fn nearest_wide(&self, ray: &Ray, near: &mut Nearest) {
        if self.wide.is_empty() {
            return;
        }
        let br = BoxRay::new(ray);
        let octant = br.octant();
        let wr = WideRay::new(&br);
        // The root first: a ray that enters none of its children (most rays
        // leaving a ground plane for the sky) costs one node test, without
        // the triangle test's set-up or the stack.
        let root = wr.test(&self.wide[0], near.t_max);
        let mask = root.0;
        if mask == 0 {
            return;
        }
        let r4 = TriRay4::new(TriRay::new(ray));
        if let Some((first, count)) = self.lone_root_leaf(mask) {
            self.leaf_nearest_wide(ray, &r4, first, count, near);
            return;
        }
        // Not through `with_stack`'s closure: the traversal inlines into the
        // query (as profile-guided builds chose), and the query's caller does
        // not reload through a pointer what a separate function wrote.
        let mut stack = super::take_stack(&WIDE_STACK_SLOT);
        by_octant!(octant, |K| self
            .nearest_from::<K>(ray, &wr, &r4, root, near, &mut stack));
        WIDE_STACK_SLOT.set(Some(stack));
    }

    /// [`Bvh::nearest_wide`]'s traversal below the root (whose test is
    /// `root`) with the thread's stack, for a ray of octant `OCTANT` (known
    /// when compiled: see `by_octant!`).
    #[inline(always)]
    fn nearest_from<const OCTANT: usize>(
        &self,
        ray: &Ray,
        wr: &WideRay,
        r4: &TriRay4,
        root: (u32, [f32; WIDTH]),
        near: &mut Nearest,
        stack: &mut [Pending; WIDE_STACK],
    ) {
        let mut sp = 0usize;
        // The next pending child the ray enters before the nearest hit
        // found since it was pushed (`None`: the query is done).
        let pop = |sp: &mut usize, stack: &[Pending; WIDE_STACK], t_max: f32| loop {
            if *sp == 0 {
                return None;
            }
            *sp -= 1;
            let p = stack[*sp & (WIDE_STACK - 1)];
            if p.near <= t_max {
                return Some(p);
            }
        };
        // The node being expanded and its test (children entered, distances).
        let (mut n, (mut mask, mut t_near)) = (&self.wide[0], root);
        loop {
            // The child to visit next: the one entered child without a trip
            // through the stack, else the first of those pushed.
            let next = if mask & (mask.wrapping_sub(1)) == 0 {
                if mask != 0 {
                    Some(n.pending(mask.trailing_zeros() as usize, 0.0))
                } else {
                    pop(&mut sp, stack, near.t_max)
                }
            } else {
                // Push in reverse order so that the first pops first; each
                // slot is written and kept only if the ray enters it (no
                // branch per child). The first child popped needs no
                // distance test: the ray entered its box within the
                // current `t_max`.
                let order = n.order[OCTANT & 7];
                for j in (0..WIDTH).rev() {
                    let c = ((order >> (ORDER_BITS * j)) as usize) % WIDTH;
                    stack[sp & (WIDE_STACK - 1)] = n.pending(c, t_near[c]);
                    sp += ((mask >> c) & 1) as usize;
                }
                sp -= 1;
                Some(stack[sp & (WIDE_STACK - 1)])
            };
            let Some(mut cur) = next else { return };
            while cur.count() != 0 {
                self.leaf_nearest_wide(ray, r4, cur.child() as usize, cur.count() as usize, near);
                let Some(p) = pop(&mut sp, stack, near.t_max) else {
                    return;
                };
                cur = p;
            }
            n = &self.wide[cur.child() as usize];
            (mask, t_near) = wr.test_octant::<OCTANT>(n, near.t_max);
        }
    }

    /// Work of a nearest-hit query through the 8-wide tree: (nodes tested,
    /// leaves tested). The entered children of a node are visited in the
    /// tree's order (as [`Bvh::intersect`] does) or, with `by_distance`,
    /// nearest box first. Diagnostics for studies of the traversal order.
    pub fn nearest_work(&self, ray: &Ray, by_distance: bool) -> (u32, u32) {
        if self.wide.is_empty() {
            return (0, 0);
        }
        let br = BoxRay::new(ray);
        let octant = br.octant();
        let wr = WideRay::new(&br);
        let r4 = TriRay4::new(TriRay::new(ray));
        let mut near = Nearest::new(ray, HitDetail::NONE);
        let mut stack: Vec<Pending> = Vec::with_capacity(WIDE_STACK);
        stack.push(Pending::ROOT);
        let (mut nodes, mut leaves) = (0u32, 0u32);
        while let Some(p) = stack.pop() {
            if p.near > near.t_max {
                continue;
            }
            if p.count() > 0 {
                leaves += 1;
                self.leaf_nearest_wide(ray, &r4, p.child() as usize, p.count() as usize, &mut near);
                continue;
            }
            nodes += 1;
            let n = &self.wide[p.child() as usize];
            let (mask, t_near) = wr.test(n, near.t_max);
            let order = n.order[octant & 7];
            let mut kids: Vec<Pending> = (0..WIDTH)
                .map(|j| ((order >> (ORDER_BITS * j)) as usize) % WIDTH)
                .filter(|&c| (mask >> c) & 1 == 1)
                .map(|c| n.pending(c, t_near[c]))
                .collect();
            if by_distance {
                kids.sort_by(|a, b| a.near.total_cmp(&b.near));
            }
            stack.extend(kids.into_iter().rev());
        }
        (nodes, leaves)
    }

    /// True if anything is hit with `0 < t < ray.t_max` (shadow rays),
    /// through the 8-wide tree in no particular order.
    pub fn intersect_p(&self, ray: &Ray) -> bool {
        self.intersect_p_inline(ray)
    }

    /// [`Bvh::intersect_p`] inlined into its caller: for the lane tracer,
    /// so that the shadow rays' traversal is compiled with the caller's
    /// instruction set (the tile loop's AVX2), not called as baseline code.
    #[inline(always)]
    pub fn intersect_p_inline(&self, ray: &Ray) -> bool {
        // The ray prepared for the triangle test at the first leaf with
        // triangles: most shadow rays reach none.
        let mut r4 = None;
        let mut blocked = false;
        self.traverse_wide(ray, |first, count| {
            blocked = self.leaf_any_wide(ray, &mut r4, first, count);
            blocked
        });
        blocked
    }
}
