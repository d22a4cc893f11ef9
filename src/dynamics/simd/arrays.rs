//! The sweep's view of the per-node arrays: raw pointers, checked once for length, so that the
//! sweep's hot loop reads and writes without a bounds check per access, behind a safe
//! interface. A `NodeCursor` stands at a few nodes (a block, a vector or one node) after one
//! check of their range; its loads and stores at a lane check only constants, which vanish
//! once inlined.

use super::Lanes;
use crate::string::NodeBlocks;
use std::marker::PhantomData;

const BLOCK: usize = NodeBlocks::BLOCK;
const FIELDS: usize = NodeBlocks::FIELDS;

/// What a sweep reads and writes, by node: the state (updated in place), the well's shape and
/// the window sums (in blocks), and the constants that runs of nodes without shared constants
/// read per node.
pub(in crate::dynamics) struct SweepInputs<'a> {
    pub displacement_m: &'a mut [f64],
    pub velocity_m_s: &'a mut [f64],
    pub friction_n: &'a mut [f64],
    pub shape: &'a NodeBlocks,
    pub window: &'a mut NodeBlocks,
    /// Of the segment below each node: one fewer than the nodes.
    pub stiffness_n_per_m: &'a [f64],
    pub keep: &'a [f64],
    pub gain: &'a [f64],
    pub spring_per_normal: &'a [f64],
    pub mu_dynamic: &'a [f64],
    pub mu_span: &'a [f64],
}

/// `SweepInputs` as pointers to node 0 (of the blocks: block 0), for `n` nodes. Holds the
/// inputs' borrows for as long as it lives; not `Copy`, since it stands for `&mut` borrows.
pub(in crate::dynamics) struct SweepArrays<'a> {
    n: usize,
    u: *mut f64,
    v: *mut f64,
    friction: *mut f64,
    shape: *const f64,
    window: *mut f64,
    stiffness: *const f64,
    keep: *const f64,
    gain: *const f64,
    spring_per_normal: *const f64,
    mu_dynamic: *const f64,
    mu_span: *const f64,
    _borrows: PhantomData<&'a mut [f64]>,
}

impl<'a> SweepArrays<'a> {
    /// The arrays of `n` nodes (at least one).
    pub fn new(n: usize, a: SweepInputs<'a>) -> SweepArrays<'a> {
        assert!(n >= 1, "a sweep of no nodes");
        let all = |s: &[f64]| {
            assert!(s.len() >= n, "a per-node array is shorter than the string");
            s.as_ptr()
        };
        let all_mut = |s: &mut [f64]| {
            assert!(s.len() >= n, "a per-node array is shorter than the string");
            s.as_mut_ptr()
        };
        assert!(
            a.shape.len() >= n && a.window.len() >= n,
            "the shape or the window sums are shorter than the string"
        );
        // No segment below the bit: the interior's n − 1 segments.
        assert!(
            a.stiffness_n_per_m.len() + 1 >= n,
            "a segment array is shorter than the string"
        );
        SweepArrays {
            n,
            u: all_mut(a.displacement_m),
            v: all_mut(a.velocity_m_s),
            friction: all_mut(a.friction_n),
            shape: a.shape.as_ptr(),
            window: a.window.as_mut_ptr(),
            stiffness: a.stiffness_n_per_m.as_ptr(),
            keep: all(a.keep),
            gain: all(a.gain),
            spring_per_normal: all(a.spring_per_normal),
            mu_dynamic: all(a.mu_dynamic),
            mu_span: all(a.mu_span),
            _borrows: PhantomData,
        }
    }

    pub fn n_nodes(&self) -> usize {
        self.n
    }

    /// The same view for a shorter while, as a value of its own: the sweep keeps its pointers
    /// in registers (read through a reference they are read again after every store, since in
    /// WebAssembly the reference lies in the memory the stores write).
    #[inline(always)]
    pub fn reborrow(&mut self) -> SweepArrays<'_> {
        SweepArrays {
            _borrows: PhantomData,
            ..*self
        }
    }

    /// The walk over a run of interior nodes `start..end`, which starts at a block (node 1,
    /// 9, 17, …) and ends above the bit.
    #[inline(always)]
    pub fn walk(&mut self, start: usize, end: usize) -> RunWalk<'_> {
        assert!(
            start >= 1 && (start - 1).is_multiple_of(BLOCK) && start <= end && end < self.n,
            "a run of nodes {start}..{end} of {}",
            self.n
        );
        RunWalk {
            i: start,
            q: NodeBlocks::offset(start),
            end,
            arrays: self.reborrow(),
        }
    }

    /// A cursor at the bit (the last node), alone.
    #[inline(always)]
    pub fn at_bit(&mut self) -> NodeCursor<'_, false> {
        let bit = self.n - 1;
        // SAFETY: node n − 1 is within every array, and the blocks hold its fields.
        unsafe { self.cursor(bit, NodeBlocks::offset(bit), 1, false) }
    }

    /// A cursor at nodes `i..i + width`, `q` being `NodeBlocks::offset(i)`.
    ///
    /// # Safety
    /// `i + width ≤ n` (`< n` with `interior`), and the nodes within one block.
    #[inline(always)]
    unsafe fn cursor<const WHOLE_BLOCK: bool>(
        &mut self,
        i: usize,
        q: usize,
        width: usize,
        interior: bool,
    ) -> NodeCursor<'_, WHOLE_BLOCK> {
        // SAFETY: for every `add` below, the nodes lie within the arrays (the caller's), and so
        // do their fields in the blocks: in one block up to that of node n − 1, and
        // `NodeBlocks` of at least n nodes hold every field of every block up to that one,
        // from block 0 on (`NodeBlocks::filled`, kept by its clone; checked in `new`).
        unsafe {
            NodeCursor {
                width,
                interior,
                u: self.u.add(i),
                v: self.v.add(i),
                friction: self.friction.add(i),
                shape: self.shape.add(q),
                window: self.window.add(q),
                // The segments are one fewer: where the cursor is not interior its stiffness is
                // never read (`NodeCursor::stiffness`), and i ≤ n − 1 keeps the pointer within
                // or one past the array.
                stiffness: self.stiffness.add(i),
                keep: self.keep.add(i),
                gain: self.gain.add(i),
                spring_per_normal: self.spring_per_normal.add(i),
                mu_dynamic: self.mu_dynamic.add(i),
                mu_span: self.mu_span.add(i),
                _view: PhantomData,
            }
        }
    }
}

/// The sweep's walk over a run of interior nodes: whole blocks first, then vectors, then single
/// nodes, each handed out as a cursor. Its position `i` and place in the blocks `q` move
/// together (from a block's start, `q` moves by a block's fields per block and by one per node
/// within the last), so the one check of the run (`SweepArrays::walk`) covers every cursor:
/// the loop's own test keeps each within the run.
pub(in crate::dynamics) struct RunWalk<'s> {
    i: usize,
    q: usize,
    end: usize,
    arrays: SweepArrays<'s>,
}

impl RunWalk<'_> {
    /// The next whole block of the run, if one is left.
    #[inline(always)]
    pub fn next_block(&mut self) -> Option<NodeCursor<'_, true>> {
        if self.i + BLOCK > self.end {
            return None;
        }
        let (i, q) = (self.i, self.q);
        self.i += BLOCK;
        self.q += BLOCK * FIELDS;
        // SAFETY: i + BLOCK ≤ end < n, a whole block from a block's start.
        Some(unsafe { self.arrays.cursor(i, q, BLOCK, true) })
    }

    /// The next `width` nodes (`width` at most a block; after the whole blocks, so within the
    /// last), if that many are left.
    #[inline(always)]
    pub fn next_nodes(&mut self, width: usize) -> Option<NodeCursor<'_, false>> {
        assert!(width <= BLOCK);
        if self.i + width > self.end || self.end - self.i >= BLOCK {
            return None;
        }
        let (i, q) = (self.i, self.q);
        self.i += width;
        self.q += width;
        // SAFETY: i + width ≤ end < n; fewer than a block left from a block's start, so the
        // nodes lie in the last block.
        Some(unsafe { self.arrays.cursor(i, q, width, true) })
    }
}

/// Nodes `i..i + width` of a `SweepArrays`; a lane is a node's distance from i. Each access
/// is a pointer and a constant the instruction carries: the lane's, and the field's
/// `BLOCK · field` (a pointer moved twice, not by a sum that could wrap and would not fold).
/// `WHOLE_BLOCK`: a whole block of interior nodes, whose width is a constant of the type, so
/// that the check of each access (a constant lane against it) vanishes; a runtime width was
/// not folded away, and cost a fifth of the sweep. The others (the nodes short of a block at a
/// run's end, and the bit) check their width at each access.
pub(in crate::dynamics) struct NodeCursor<'s, const WHOLE_BLOCK: bool> {
    width: usize,
    interior: bool,
    u: *mut f64,
    v: *mut f64,
    friction: *mut f64,
    shape: *const f64,
    window: *mut f64,
    stiffness: *const f64,
    keep: *const f64,
    gain: *const f64,
    spring_per_normal: *const f64,
    mu_dynamic: *const f64,
    mu_span: *const f64,
    _view: PhantomData<&'s mut SweepArrays<'s>>,
}

/// Loads of one per-node array at a lane.
macro_rules! per_node {
    ($($(#[$doc:meta])* $name:ident),*) => {
        $(
            $(#[$doc])*
            #[inline(always)]
            pub fn $name<V: Lanes>(&self, lane: usize) -> V {
                self.check::<V>(lane);
                // SAFETY: lanes lane..lane + N of the cursor's nodes (checked), which `at`
                // checked lie in the array.
                unsafe { V::load(self.$name.add(lane)) }
            }
        )*
    };
}

impl<const WHOLE_BLOCK: bool> NodeCursor<'_, WHOLE_BLOCK> {
    #[inline(always)]
    fn check<V: Lanes>(&self, lane: usize) {
        let width = if WHOLE_BLOCK { BLOCK } else { self.width };
        assert!(lane + V::N <= width, "lanes {lane}+{} of {width}", V::N);
    }

    #[inline(always)]
    fn interior(&self) -> bool {
        WHOLE_BLOCK || self.interior
    }

    per_node!(
        /// u^j.
        u,
        /// v^{j−1/2}.
        v,
        friction,
        keep,
        gain,
        spring_per_normal,
        mu_dynamic,
        mu_span
    );

    /// u^j of the nodes below (lanes lane + 1 ..= lane + N).
    #[inline(always)]
    pub fn u_below<V: Lanes>(&self, lane: usize) -> V {
        self.check::<V>(lane);
        assert!(self.interior(), "no node below the bit");
        // SAFETY: node i + lane + N is at most i + width < n (`at` with `interior`).
        unsafe { V::load(self.u.add(lane).add(1)) }
    }

    /// The stiffness of the segments below.
    #[inline(always)]
    pub fn stiffness<V: Lanes>(&self, lane: usize) -> V {
        self.check::<V>(lane);
        assert!(self.interior(), "no segment below the bit");
        // SAFETY: segment i + lane + N − 1 is below i + width − 1 < n − 1: within the n − 1.
        unsafe { V::load(self.stiffness.add(lane)) }
    }

    /// Field `field` of the shape (`coefficients::ShapeField`).
    #[inline(always)]
    pub fn shape<V: Lanes>(&self, field: usize, lane: usize) -> V {
        self.check::<V>(lane);
        assert!(field < FIELDS);
        // SAFETY: lanes within the width and the field within the block (checked), which `at`
        // checked the blocks hold.
        unsafe { V::load(self.shape.add(lane).add(BLOCK * field)) }
    }

    /// Field `field` of the window sums (`recorder::WindowSums`).
    #[inline(always)]
    pub fn window<V: Lanes>(&self, field: usize, lane: usize) -> V {
        self.check::<V>(lane);
        assert!(field < FIELDS);
        // SAFETY: as `shape`.
        unsafe { V::load(self.window.add(lane).add(BLOCK * field)) }
    }

    #[inline(always)]
    pub fn set_window<V: Lanes>(&self, field: usize, lane: usize, x: V) {
        self.check::<V>(lane);
        assert!(field < FIELDS);
        // SAFETY: as `shape`; the cursor holds the view's `&mut` borrow of the window sums.
        unsafe { x.store(self.window.add(lane).add(BLOCK * field)) }
    }

    #[inline(always)]
    pub fn set_u<V: Lanes>(&self, lane: usize, x: V) {
        self.check::<V>(lane);
        // SAFETY: as the loads; the cursor holds the view's `&mut` borrow of the state.
        unsafe { x.store(self.u.add(lane)) }
    }

    #[inline(always)]
    pub fn set_v<V: Lanes>(&self, lane: usize, x: V) {
        self.check::<V>(lane);
        // SAFETY: as `set_u`.
        unsafe { x.store(self.v.add(lane)) }
    }

    #[inline(always)]
    pub fn set_friction<V: Lanes>(&self, lane: usize, x: V) {
        self.check::<V>(lane);
        // SAFETY: as `set_u`.
        unsafe { x.store(self.friction.add(lane)) }
    }
}
