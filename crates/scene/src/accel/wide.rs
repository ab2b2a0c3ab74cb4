//! The 4-wide tree that any-hit (shadow) queries traverse: the binary tree
//! collapsed so that one SIMD test decides which of up to four children a
//! ray enters.

use glam::Vec4;

use super::{BoxRay, Bvh, Node, SINGLE};
use crate::fp::gamma;
use crate::geometry::{Bounds3, Ray};
use crate::shapes::{BuiltShape, TriRay, intersect_triangle};

/// Traversal stack of the 4-wide tree (up to 3 pending children per level).
const WIDE_STACK: usize = 256;

thread_local! {
    /// The any-hit traversal stack of this thread, reused by every query
    /// (see [`super::with_stack`]).
    static WIDE_STACK_SLOT: std::cell::Cell<Option<Box<[u64; WIDE_STACK]>>> =
        const { std::cell::Cell::new(None) };
}

/// A 4-wide node: the boxes of up to four children as SIMD lanes, and per
/// child a node index (`count == 0`), a primitive range (`count > 0`) or
/// nothing (`count == EMPTY_SLOT`, with an empty box that no ray enters).
#[derive(Clone, Copy, Debug)]
#[repr(C, align(64))]
pub(super) struct Node4 {
    lo: [Vec4; 3],
    hi: [Vec4; 3],
    child: [u32; 4],
    count: [u32; 4],
}

const EMPTY_SLOT: u32 = u32::MAX;

/// Collapses the binary tree into 4-wide nodes: each node takes its two
/// children and repeatedly opens the interior child of largest area.
pub(super) fn collapse(bin: &[Node]) -> Vec<Node4> {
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
        let mut kids: Vec<usize> = if bin[i].count() > 0 {
            vec![i]
        } else {
            vec![i + 1, bin[i].offset() as usize]
        };
        while kids.len() < 4 {
            let open = kids
                .iter()
                .enumerate()
                .filter(|(_, k)| bin[**k].count() == 0)
                .max_by(|a, b| {
                    bounds(*a.1)
                        .surface_area()
                        .total_cmp(&bounds(*b.1).surface_area())
                })
                .map(|(j, _)| j);
            let Some(j) = open else { break };
            let k = kids.remove(j);
            kids.push(k + 1);
            kids.push(bin[k].offset() as usize);
        }
        let mut n = Node4 {
            lo: [Vec4::splat(f32::INFINITY); 3],
            hi: [Vec4::splat(f32::NEG_INFINITY); 3],
            child: [0; 4],
            count: [EMPTY_SLOT; 4],
        };
        for (slot, &k) in kids.iter().enumerate() {
            let b = bounds(k);
            for a in 0..3 {
                n.lo[a][slot] = b.min[a];
                n.hi[a][slot] = b.max[a];
            }
            if bin[k].count() > 0 {
                n.child[slot] = bin[k].offset();
                n.count[slot] = bin[k].count() as u32;
            } else {
                n.count[slot] = 0;
            }
        }
        out.push(n);
        for (slot, &k) in kids.iter().enumerate().rev() {
            if bin[k].count() == 0 {
                todo.push((k, Some((me, slot))));
            }
        }
    }
    out
}

/// A ray's origin and reciprocal direction splatted across SIMD lanes.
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
    /// `(0, t_max)` (far distances widened by 2γ₃).
    #[inline(always)]
    fn test(&self, n: &Node4, t_max: f32) -> u32 {
        let mut near = Vec4::ZERO;
        let mut far = Vec4::splat(t_max);
        for a in 0..3 {
            let (nb, fb) = if self.neg[a] {
                (n.hi[a], n.lo[a])
            } else {
                (n.lo[a], n.hi[a])
            };
            near = near.max((nb - self.o[a]) * self.inv[a]);
            far = far.min((fb - self.o[a]) * self.inv[a] * (1.0 + 2.0 * gamma(3)));
        }
        near.cmple(far).bitmask()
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
            let mut node = 0usize;
            loop {
                let n = &self.wide[node];
                let mut mask = wr.test(n, t_max);
                // Any-hit queries need no order: push every child entered.
                while mask != 0 {
                    let c = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    stack[sp] = n.child[c] as u64 | (n.count[c] as u64) << 32;
                    sp += 1;
                }
                loop {
                    if sp == 0 {
                        return;
                    }
                    sp -= 1;
                    let (child, count) = (stack[sp] as u32, (stack[sp] >> 32) as u32);
                    if count == 0 {
                        node = child as usize;
                        break;
                    }
                    if leaf(child as usize, count as usize) {
                        return;
                    }
                }
            }
        })
    }

    /// True if anything is hit with `0 < t < ray.t_max` (shadow rays),
    /// through the 4-wide tree in no particular order.
    pub fn intersect_p(&self, ray: &Ray) -> bool {
        let tri_ray = TriRay::new(ray);
        let mut blocked = false;
        let t_max = ray.t_max;
        self.traverse4(ray, |start, count| {
            for p in &self.prims[start..start + count] {
                let hit = if p.id.sub != SINGLE {
                    intersect_triangle(&tri_ray, t_max, &p.v).is_some()
                } else if let BuiltShape::Single(s) = &self.shapes[p.id.shape as usize] {
                    s.intersect_p(ray)
                } else {
                    false
                };
                if hit {
                    blocked = true;
                    return true;
                }
            }
            false
        });
        blocked
    }
}
