//! The open list: a binary min-heap of `(key, g, cell)` entries with lazy deletion.
//!
//! Entries are never updated in place. When a cell's `g` improves, a new entry is
//! pushed and the old one stays behind; the searches recognise such stale entries when
//! they reach the top (by the cell's flags) and drop them. This keeps every operation a
//! plain sift on a flat `Vec`, with no position index per cell.
//!
//! Order: smallest key first; among equal keys, the larger `g` first (on uniform grids
//! this prefers the entry nearest the goal and saves many expansions).

/// One open-list entry. 24 bytes: two `f64` and the cell as `(row, col)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Entry {
    /// Priority: `f = g + w·h` for the queue it sits in (metres of cost).
    pub key: f64,
    /// Cost from the start when the entry was pushed.
    pub g: f64,
    /// Row of the cell.
    pub i: u32,
    /// Column of the cell.
    pub j: u32,
}

impl Entry {
    /// True when `self` must come out before `other`.
    #[inline(always)]
    fn before(&self, other: &Entry) -> bool {
        self.key < other.key || (self.key == other.key && self.g > other.g)
    }
}

/// A binary min-heap of [`Entry`] (see the module docs for the order).
#[derive(Debug, Default, Clone)]
pub(crate) struct MinHeap {
    data: Vec<Entry>,
}

impl MinHeap {
    /// An empty heap with room for `cap` entries.
    pub fn with_capacity(cap: usize) -> Self {
        MinHeap { data: Vec::with_capacity(cap) }
    }

    /// Number of entries, stale ones included.
    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// True when no entries are left.
    #[cfg(test)]
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// The first entry, without removing it.
    #[inline]
    pub fn peek(&self) -> Option<&Entry> {
        self.data.first()
    }

    /// Key of the first entry, or `+inf` when empty.
    #[inline]
    pub fn min_key(&self) -> f64 {
        match self.data.first() {
            Some(e) => e.key,
            None => f64::INFINITY,
        }
    }

    /// Insert an entry.
    #[inline]
    pub fn push(&mut self, e: Entry) {
        let data = &mut self.data;
        let mut pos = data.len();
        data.push(e);
        // Sift up with a hole: move parents down until `e` fits.
        while pos > 0 {
            let parent = (pos - 1) / 2;
            let p = data[parent];
            if !e.before(&p) {
                break;
            }
            data[pos] = p;
            pos = parent;
        }
        data[pos] = e;
    }

    /// Remove and return the first entry.
    #[inline]
    pub fn pop(&mut self) -> Option<Entry> {
        let last = self.data.pop()?;
        let data = &mut self.data;
        let n = data.len();
        if n == 0 {
            return Some(last);
        }
        let top = data[0];
        // Sift `last` down from the root with a hole.
        let mut pos = 0;
        loop {
            let l = 2 * pos + 1;
            if l >= n {
                break;
            }
            let r = l + 1;
            let c = if r < n && data[r].before(&data[l]) { r } else { l };
            if !data[c].before(&last) {
                break;
            }
            data[pos] = data[c];
            pos = c;
        }
        data[pos] = last;
        Some(top)
    }

    /// Drop every entry, keeping the allocation.
    #[cfg(test)]
    pub fn clear(&mut self) {
        self.data.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn e(key: f64, g: f64, i: u32) -> Entry {
        Entry { key, g, i, j: 0 }
    }

    #[test]
    fn pops_in_key_order_then_larger_g() {
        let mut h = MinHeap::with_capacity(4);
        assert!(h.is_empty());
        assert_eq!(h.min_key(), f64::INFINITY);
        for (k, g, i) in [(3.0, 0.0, 0), (1.0, 0.5, 1), (2.0, 0.0, 2), (1.0, 0.9, 3), (0.5, 0.0, 4)] {
            h.push(e(k, g, i));
        }
        assert_eq!(h.len(), 5);
        assert_eq!(h.peek().map(|x| x.i), Some(4));
        let order: Vec<u32> = std::iter::from_fn(|| h.pop()).map(|x| x.i).collect();
        assert_eq!(order, vec![4, 3, 1, 2, 0]);
        assert_eq!(h.pop(), None);
    }

    #[test]
    fn matches_a_sorted_list() {
        // xorshift for a reproducible shuffle
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut h = MinHeap::with_capacity(0);
        let mut all = Vec::new();
        for round in 0..2000u32 {
            let k = (next() % 50) as f64;
            let g = (next() % 7) as f64;
            h.push(e(k, g, round));
            all.push((k, -g));
            if round % 3 == 0 {
                let x = h.pop().unwrap_or_else(|| panic!("heap empty"));
                all.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
                let want = all.remove(0);
                assert_eq!((x.key, -x.g), want);
            }
        }
        all.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
        for want in all {
            let x = h.pop().unwrap_or_else(|| panic!("heap empty"));
            assert_eq!((x.key, -x.g), want);
        }
        h.clear();
        assert!(h.is_empty());
    }
}
