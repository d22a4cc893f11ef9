//! Per-node arrays placed for the time step's vectors (`dynamics::kernel`).

use std::ops::{Deref, DerefMut};

/// f64 values per node, held so that node 1 (the first the sweep takes) starts a 64-byte line.
/// The sweep's vectors then start at nodes 1, 9, 17, …, and each load or store of one touches
/// a single cache line: an AVX-512 vector is a whole line, and unaligned every one of them
/// straddles two. Reads and writes as a `[f64]` of the nodes.
pub struct NodeArray {
    buf: Vec<f64>,
    /// Index in `buf` of node 0.
    first: usize,
    len: usize,
}

/// f64 values in a 64-byte line.
const LINE: usize = 8;

impl NodeArray {
    /// `len` nodes, each `value`.
    pub fn filled(len: usize, value: f64) -> NodeArray {
        let buf = vec![value; len + LINE];
        // The allocation is 8-byte aligned: node 1 lands on a line after at most 7 values.
        let node_1 = buf.as_ptr().wrapping_add(1) as usize;
        let first = (LINE - node_1 % 64 / 8) % LINE;
        NodeArray { buf, first, len }
    }

    /// `len` nodes, node i `value(i)`.
    pub fn from_fn(len: usize, value: impl Fn(usize) -> f64) -> NodeArray {
        let mut a = NodeArray::filled(len, 0.0);
        for (i, x) in a.iter_mut().enumerate() {
            *x = value(i);
        }
        a
    }

    pub fn from_slice(values: &[f64]) -> NodeArray {
        let mut a = NodeArray::filled(values.len(), 0.0);
        a.copy_from_slice(values);
        a
    }
}

impl Deref for NodeArray {
    type Target = [f64];
    fn deref(&self) -> &[f64] {
        &self.buf[self.first..self.first + self.len]
    }
}

impl DerefMut for NodeArray {
    fn deref_mut(&mut self) -> &mut [f64] {
        &mut self.buf[self.first..self.first + self.len]
    }
}

impl Clone for NodeArray {
    /// A copy placed for its own allocation.
    fn clone(&self) -> NodeArray {
        NodeArray::from_slice(self)
    }
}

impl PartialEq for NodeArray {
    fn eq(&self, other: &NodeArray) -> bool {
        self[..] == other[..]
    }
}

impl std::fmt::Debug for NodeArray {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.deref().fmt(f)
    }
}

/// Per-node fields, up to `NodeBlocks::FIELDS` of them, interleaved by blocks of eight nodes
/// (the sweep's widest vector): a block holds its nodes' first field in one 64-byte line, the
/// second in the next, and so on. Node 1 (the first the sweep takes) starts block 1, node 0 is
/// the last of block 0. A vector of the sweep then finds every field at a fixed distance from
/// one address, so one address walks all of them: in WebAssembly each array walked on its own
/// takes an address register, and a dozen of them spill.
pub struct NodeBlocks {
    buf: Vec<f64>,
    /// Index in `buf` of block 0.
    first: usize,
    len: usize,
}

impl NodeBlocks {
    /// Nodes in a block, and fields a block holds.
    pub const BLOCK: usize = LINE;
    pub const FIELDS: usize = 8;

    /// Where node `i`'s first field is, from the start of block 0; field `k` is
    /// `BLOCK · k` further.
    #[inline(always)]
    pub fn offset(i: usize) -> usize {
        let p = i + LINE - 1;
        p / LINE * (LINE * Self::FIELDS) + p % LINE
    }

    /// `len` nodes, field k of each `values[k]` (the fields past `values` 0).
    pub fn filled(len: usize, values: &[f64]) -> NodeBlocks {
        assert!(values.len() <= Self::FIELDS);
        let blocks = Self::offset(len.max(1) - 1) / (LINE * Self::FIELDS) + 1;
        let mut buf = vec![0.0; blocks * LINE * Self::FIELDS + LINE];
        // The allocation is 8-byte aligned: block 0 lands on a line after at most 7 values.
        let first = (LINE - buf.as_ptr() as usize % 64 / 8) % LINE;
        for b in 0..blocks {
            for (k, &x) in values.iter().enumerate() {
                let at = first + b * LINE * Self::FIELDS + k * LINE;
                buf[at..at + LINE].fill(x);
            }
        }
        NodeBlocks { buf, first, len }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    #[inline(always)]
    fn index(&self, field: usize, i: usize) -> usize {
        assert!(
            field < Self::FIELDS && i < self.len,
            "field {field} of node {i}"
        );
        self.first + Self::offset(i) + field * LINE
    }

    /// Field `field` of node `i`.
    #[inline(always)]
    pub fn get(&self, field: usize, i: usize) -> f64 {
        self.buf[self.index(field, i)]
    }

    #[inline(always)]
    pub fn set(&mut self, field: usize, i: usize, value: f64) {
        let at = self.index(field, i);
        self.buf[at] = value;
    }

    /// Field `field` of every node, in order.
    pub fn field(&self, field: usize) -> impl Iterator<Item = f64> + '_ {
        (0..self.len).map(move |i| self.get(field, i))
    }

    /// Field `field` of node i set to `f(it, other's)` for every node.
    pub fn combine(&mut self, other: &NodeBlocks, field: usize, f: impl Fn(f64, f64) -> f64) {
        assert_eq!(self.len, other.len);
        for i in 0..self.len {
            self.set(field, i, f(self.get(field, i), other.get(field, i)));
        }
    }

    /// Block 0's start: node i's field k is `offset(i) + BLOCK · k` values on, for every node
    /// of the blocks (a vector of a block's nodes reads within it).
    pub fn as_ptr(&self) -> *const f64 {
        self.buf[self.first..].as_ptr()
    }

    pub fn as_mut_ptr(&mut self) -> *mut f64 {
        self.buf[self.first..].as_mut_ptr()
    }
}

impl Clone for NodeBlocks {
    /// A copy placed for its own allocation.
    fn clone(&self) -> NodeBlocks {
        let mut c = NodeBlocks::filled(self.len, &[]);
        let n = self.buf.len() - LINE;
        c.buf[c.first..c.first + n].copy_from_slice(&self.buf[self.first..self.first + n]);
        c
    }
}

impl std::fmt::Debug for NodeBlocks {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let fields: Vec<Vec<f64>> = (0..Self::FIELDS).map(|k| self.field(k).collect()).collect();
        fields.fmt(f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn node_1_starts_a_line_and_the_nodes_read_back() {
        for len in [2, 7, 8, 9, 1001] {
            let values: Vec<f64> = (0..len).map(|i| i as f64 * 0.5 - 3.0).collect();
            let a = NodeArray::from_slice(&values);
            assert_eq!(&a[..], &values[..]);
            assert_eq!(a.as_ptr().wrapping_add(1) as usize % 64, 0, "{len} nodes");
            let b = a.clone();
            assert_eq!(b, a);
            assert_eq!(b.as_ptr().wrapping_add(1) as usize % 64, 0);
        }
    }

    #[test]
    fn node_blocks_keep_each_field_of_each_node_and_start_node_1_on_a_line() {
        for len in [1, 2, 7, 8, 9, 17, 1001] {
            let mut b = NodeBlocks::filled(len, &[1.0, -2.0]);
            assert_eq!(b.field(0).collect::<Vec<_>>(), vec![1.0; len]);
            assert_eq!(b.field(1).collect::<Vec<_>>(), vec![-2.0; len]);
            assert_eq!(b.field(7).collect::<Vec<_>>(), vec![0.0; len]);
            for k in 0..NodeBlocks::FIELDS {
                for i in 0..len {
                    b.set(k, i, (k * 10_000 + i) as f64);
                }
            }
            let c = b.clone();
            for k in 0..NodeBlocks::FIELDS {
                let want: Vec<f64> = (0..len).map(|i| (k * 10_000 + i) as f64).collect();
                assert_eq!(
                    c.field(k).collect::<Vec<_>>(),
                    want,
                    "{len} nodes, field {k}"
                );
            }
            // What the sweep reads: node i's field k at offset(i) + 8k from block 0.
            for ptr in [b.as_ptr(), c.as_ptr()] {
                for i in 0..len {
                    let at = NodeBlocks::offset(i) + NodeBlocks::BLOCK * 3;
                    assert_eq!(unsafe { *ptr.add(at) }, (30_000 + i) as f64);
                }
                assert_eq!(ptr.wrapping_add(NodeBlocks::offset(1)) as usize % 64, 0);
            }
        }
    }
}
