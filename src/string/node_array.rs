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
}
