//! The 4-wide tree that every query traverses: the binary tree collapsed so
//! that one SIMD test decides which of up to four children a ray enters.
//! Nearest-hit queries visit the children in the order the binary tree's
//! traversal would (first child first unless the ray runs against the split
//! axis), so they test leaves in the same order and find the same hit.

use glam::Vec4;

use super::leaf4::TriRay4;
use super::{BoxRay, Bvh, Nearest, Node, STACK};
use crate::fp::gamma;
use crate::geometry::{Bounds3, Ray};
use crate::interaction::SurfaceInteraction;
use crate::shapes::TriRay;

/// Traversal stack of the 4-wide tree: up to 3 pending children per level,
/// and the 4-wide tree is no deeper than the binary one (plus one slot: a
/// node's pushes write one entry past those they keep), rounded up to a
/// power of two so that masking an index with `WIDE_STACK - 1` (which never
/// changes it) stands in for a bounds check.
const WIDE_STACK: usize = (3 * STACK + 5).next_power_of_two();

/// A pending child on the traversal stack: node index or primitive start,
/// primitive count (0 for a node), and the distance at which the ray
/// enters its box.
#[derive(Clone, Copy, Default)]
struct Pending {
    child: u32,
    count: u32,
    near: f32,
}

impl Pending {
    /// The 4-wide node `index`.
    fn node(index: u32) -> Pending {
        Pending {
            child: index,
            count: 0,
            near: 0.0,
        }
    }
}

thread_local! {
    /// The traversal stack of this thread, reused by every query (see
    /// [`super::with_stack`]).
    static WIDE_STACK_SLOT: std::cell::Cell<Option<Box<[Pending; WIDE_STACK]>>> =
        const { std::cell::Cell::new(None) };
}

/// A 4-wide node (128 bytes): the boxes of up to four children as SIMD
/// lanes (`bounds[a]` the lower corners' coordinate `a`, `bounds[3 + a]`
/// the upper ones'), and per child a node index (`count == 0`), a primitive range
/// (`count > 0`) or nothing (`count == EMPTY_SLOT`, with an empty box that
/// no ray enters); and per ray octant (bit `a` set when the direction's
/// component `a` is negative) the order of the four slots in which the
/// binary tree's traversal reaches them, 2 bits per slot, first in the
/// lowest bits.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(super) struct Node4 {
    bounds: [Vec4; 6],
    child: [u32; 4],
    count: [u16; 4],
    order: [u8; 8],
}

const EMPTY_SLOT: u16 = u16::MAX;

impl Node4 {
    /// Slot `c` as a pending child entered at distance `near`.
    #[inline(always)]
    fn pending(&self, c: usize, near: f32) -> Pending {
        Pending {
            child: self.child[c & 3],
            count: self.count[c & 3] as u32,
            near,
        }
    }
}

/// A child of a 4-wide node being collapsed: its binary node and the path
/// to it from the 4-wide node's binary root (at most 3 steps: per step the
/// split axis and the side taken, 0 for the first child).
#[derive(Clone, Copy, Default)]
struct Kid {
    node: usize,
    depth: usize,
    axis: [usize; 3],
    side: [u8; 3],
}

impl Kid {
    /// The child's rank key for a ray in `octant`: the sides it takes, each
    /// flipped where the ray runs against that step's split axis, as bits
    /// from the most significant down. No child's path is a prefix of
    /// another's, so ordering by key is the binary traversal's order.
    fn key(&self, octant: usize) -> u8 {
        let mut key = 0;
        for d in 0..3 {
            if d < self.depth {
                key |= (self.side[d] ^ ((octant >> self.axis[d]) & 1) as u8) << (2 - d);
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

/// Collapses the binary tree into 4-wide nodes: each node takes its two
/// children and repeatedly opens the interior child of largest area. A leaf
/// slot points to the leaf's first group of four primitives:
/// `first_group[start]` for the binary leaf of primitives from `start`.
pub(super) fn collapse(bin: &[Node], first_group: &[u32]) -> Vec<Node4> {
    if bin.is_empty() {
        return Vec::new();
    }
    let mut out: Vec<Node4> = Vec::with_capacity(bin.len() / 2 + 1);
    let bounds = |i: usize| Bounds3 {
        min: bin[i].lo.truncate(),
        max: bin[i].hi.truncate(),
    };
    let mut todo: Vec<(usize, Option<(usize, usize)>)> = vec![(0, None)];
    while let Some((i, parent)) = todo.pop() {
        let me = out.len();
        if let Some((p, slot)) = parent {
            out[p].child[slot] = me as u32;
        }
        let root = Kid {
            node: i,
            ..Kid::default()
        };
        let mut kids = [Kid::default(); 4];
        let mut len = if bin[i].count() > 0 {
            kids[0] = root;
            1
        } else {
            kids[..2].copy_from_slice(&root.open(bin));
            2
        };
        while len < 4 {
            let open = kids[..len]
                .iter()
                .enumerate()
                .filter(|(_, k)| bin[k.node].count() == 0)
                .max_by(|a, b| {
                    bounds(a.1.node)
                        .surface_area()
                        .total_cmp(&bounds(b.1.node).surface_area())
                })
                .map(|(j, _)| j);
            let Some(j) = open else { break };
            let k = kids[j];
            kids.copy_within(j + 1..len, j);
            kids[len - 1..len + 1].copy_from_slice(&k.open(bin));
            len += 1;
        }
        let kids = &kids[..len];
        let mut n = Node4 {
            bounds: [
                Vec4::splat(f32::INFINITY),
                Vec4::splat(f32::INFINITY),
                Vec4::splat(f32::INFINITY),
                Vec4::splat(f32::NEG_INFINITY),
                Vec4::splat(f32::NEG_INFINITY),
                Vec4::splat(f32::NEG_INFINITY),
            ],
            child: [0; 4],
            count: [EMPTY_SLOT; 4],
            order: [0; 8],
        };
        for (octant, o) in n.order.iter_mut().enumerate() {
            // A slot's place is the number of kids before it; empty slots
            // (never entered) take the last places.
            let mut keys = [u8::MAX; 4];
            for (key, k) in keys.iter_mut().zip(kids) {
                *key = k.key(octant);
            }
            *o = (0..4)
                .map(|s| {
                    let place = (0..4)
                        .filter(|&t| keys[t] < keys[s] || (keys[t] == keys[s] && t < s))
                        .count();
                    (s as u8) << (2 * place)
                })
                .sum();
        }
        for (slot, k) in kids.iter().enumerate() {
            let k = k.node;
            let b = bounds(k);
            for a in 0..3 {
                n.bounds[a][slot] = b.min[a];
                n.bounds[3 + a][slot] = b.max[a];
            }
            if bin[k].count() > 0 {
                n.child[slot] = first_group[bin[k].offset() as usize];
                n.count[slot] = bin[k].count();
            } else {
                n.count[slot] = 0;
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

/// A ray's origin and reciprocal direction splatted across SIMD lanes, and
/// its direction's signs: the ray enters a box through its lower corner's
/// slab on an axis where the direction is positive, its upper one's where
/// negative.
struct WideRay {
    o: [Vec4; 3],
    inv: [Vec4; 3],
    neg: [bool; 3],
}

impl WideRay {
    #[inline(always)]
    fn new(b: &BoxRay) -> WideRay {
        WideRay {
            o: [Vec4::splat(b.o.x), Vec4::splat(b.o.y), Vec4::splat(b.o.z)],
            inv: [
                Vec4::splat(b.inv_d.x),
                Vec4::splat(b.inv_d.y),
                Vec4::splat(b.inv_d.z),
            ],
            neg: b.neg,
        }
    }

    /// The bit mask of the four children whose boxes the ray enters within
    /// `(0, t_max)` (far distances widened by 2γ₃), and the entry distances.
    #[inline(always)]
    fn test(&self, n: &Node4, t_max: f32) -> (u32, Vec4) {
        let mut near = Vec4::ZERO;
        let mut far = Vec4::splat(t_max);
        for a in 0..3 {
            // Indices below 6 by construction (a bool is 0 or 1): no
            // bounds check, no select.
            let nb = n.bounds[a + 3 * self.neg[a] as usize];
            let fb = n.bounds[a + 3 * !self.neg[a] as usize];
            near = near.max((nb - self.o[a]) * self.inv[a]);
            far = far.min((fb - self.o[a]) * self.inv[a] * (1.0 + 2.0 * gamma(3)));
        }
        (near.cmple(far).bitmask(), near)
    }
}

impl Bvh {
    /// Traversal of the 4-wide tree for any-hit queries (children in no
    /// particular order); `leaf(start, count)` tests a primitive range,
    /// returning true to stop.
    #[inline(always)]
    fn traverse4(&self, ray: &Ray, mut leaf: impl FnMut(usize, usize) -> bool) {
        if self.wide.is_empty() {
            return;
        }
        let wr = WideRay::new(&BoxRay::new(ray));
        let t_max = ray.t_max;
        super::with_stack(&WIDE_STACK_SLOT, |stack| {
            let mut sp = 0usize;
            let mut cur = Pending::node(0);
            loop {
                if cur.count == 0 {
                    let n = &self.wide[cur.child as usize];
                    let (mut mask, _) = wr.test(n, t_max);
                    if mask != 0 {
                        // Any-hit queries need no order: visit the last
                        // child entered now and push the others.
                        let last = 31 - mask.leading_zeros() as usize;
                        mask &= !(1 << last);
                        while mask != 0 {
                            let c = mask.trailing_zeros() as usize;
                            mask &= mask - 1;
                            stack[sp & (WIDE_STACK - 1)] = n.pending(c, 0.0);
                            sp += 1;
                        }
                        cur = n.pending(last, 0.0);
                        continue;
                    }
                } else if leaf(cur.child as usize, cur.count as usize) {
                    return;
                }
                if sp == 0 {
                    return;
                }
                sp -= 1;
                cur = stack[sp & (WIDE_STACK - 1)];
            }
        })
    }

    /// The nearest hit with `0 < t < ray.t_max` through the 4-wide tree:
    /// children in the binary traversal's order for the ray's octant, a
    /// pending child skipped when the ray enters its box beyond the nearest
    /// hit found since it was pushed.
    pub(super) fn intersect4(&self, ray: &Ray) -> Option<SurfaceInteraction> {
        let mut near = Nearest::new(ray);
        self.nearest4(ray, &mut near);
        self.finish_nearest(ray, &mut near, true)
    }

    /// The nearest hit of [`Bvh::intersect4`] as the traversal leaves it
    /// in `near` (filled in place, not returned: it holds a whole
    /// interaction): a triangle's index, distance and barycentrics, or a
    /// single shape's interaction.
    #[inline(always)]
    pub(super) fn nearest4(&self, ray: &Ray, near: &mut Nearest) {
        if self.wide.is_empty() {
            return;
        }
        let br = BoxRay::new(ray);
        let octant = br.neg[0] as usize | (br.neg[1] as usize) << 1 | (br.neg[2] as usize) << 2;
        let wr = WideRay::new(&br);
        let r4 = TriRay4::new(TriRay::new(ray));
        super::with_stack(&WIDE_STACK_SLOT, |stack| {
            let mut sp = 0usize;
            // The child being visited: the root, then the first entered
            // child of each node, without a trip through the stack.
            let mut cur = Pending::node(0);
            loop {
                if cur.count == 0 {
                    let n = &self.wide[cur.child as usize];
                    let (mask, t_near) = wr.test(n, near.t_max);
                    if mask & (mask.wrapping_sub(1)) == 0 {
                        if mask != 0 {
                            // One child entered: visit it next.
                            cur = n.pending(mask.trailing_zeros() as usize, 0.0);
                            continue;
                        }
                    } else {
                        // Push in reverse order so that the first pops
                        // first; each slot is written and kept only if the
                        // ray enters it (no branch per child). The first
                        // child popped needs no distance test: the ray
                        // entered its box within the current `t_max`.
                        let t_near = t_near.to_array();
                        let order = n.order[octant & 7];
                        for j in (0..4).rev() {
                            let c = ((order >> (2 * j)) & 3) as usize;
                            stack[sp & (WIDE_STACK - 1)] = n.pending(c, t_near[c]);
                            sp += ((mask >> c) & 1) as usize;
                        }
                        sp -= 1;
                        cur = stack[sp & (WIDE_STACK - 1)];
                        continue;
                    }
                } else {
                    self.leaf_nearest4(ray, &r4, cur.child as usize, cur.count as usize, near);
                }
                // Next: the last pending child the ray enters before the
                // nearest hit found since it was pushed.
                loop {
                    if sp == 0 {
                        return;
                    }
                    sp -= 1;
                    let p = stack[sp & (WIDE_STACK - 1)];
                    if p.near <= near.t_max {
                        cur = p;
                        break;
                    }
                }
            }
        });
    }

    /// True if anything is hit with `0 < t < ray.t_max` (shadow rays),
    /// through the 4-wide tree in no particular order.
    pub fn intersect_p(&self, ray: &Ray) -> bool {
        let r4 = TriRay4::new(TriRay::new(ray));
        let mut blocked = false;
        self.traverse4(ray, |first, count| {
            blocked = self.leaf_any4(ray, &r4, first, count);
            blocked
        });
        blocked
    }
}
