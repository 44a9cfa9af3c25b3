//! Open-list entries and the binary min-heap that orders them.
//!
//! Order: smallest key first; among equal keys the larger `g` first (on uniform grids
//! this prefers the entry nearest the goal), then the smaller cell id. An entry packs
//! all three into one 128-bit integer (`key` bits, then the complemented bits of `g`
//! rounded to `f32`, then the id), so comparing two entries is one branch-free integer
//! comparison. This is exact for the key, since non-negative `f64`s order like their bit
//! patterns; `g` only breaks ties, so its rounding is harmless.
//!
//! The heap holds stale entries too (lazy deletion): when a cell's `g` improves, a new
//! entry is pushed and the old one stays; the searches drop stale entries by the cell's
//! flags when they reach the top. Every operation is a plain sift on a flat `Vec`, with
//! no position index per cell.

/// One open-list entry, 16 bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Entry {
    /// Bits of the key `g + w·h` (a finite `f64` >= 0, metres of cost).
    key: u64,
    /// `!bits(g as f32) << 32 | cell id`.
    low: u64,
}

impl Entry {
    /// An entry for cell `id` with priority `key` (finite, >= 0) and cost-from-start `g`.
    #[inline(always)]
    pub fn new(key: f64, g: f64, id: u32) -> Self {
        // `+ 0.0` turns a -0.0 key into +0.0, whose bits order correctly.
        let key = (key + 0.0).to_bits();
        let tie = !(g as f32).to_bits();
        Entry { key, low: ((tie as u64) << 32) | id as u64 }
    }

    /// The priority.
    #[inline(always)]
    pub fn key(&self) -> f64 {
        f64::from_bits(self.key)
    }

    /// The cell id.
    #[inline(always)]
    pub fn id(&self) -> u32 {
        self.low as u32
    }

    /// The total order: key, then larger `g`, then smaller id.
    #[inline(always)]
    fn rank(&self) -> u128 {
        ((self.key as u128) << 64) | self.low as u128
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

    /// Key of the first entry, or `+inf` when empty.
    #[inline(always)]
    pub fn min_key(&self) -> f64 {
        self.data.first().map_or(f64::INFINITY, |e| e.key())
    }

    /// Number of entries, stale ones included.
    #[inline(always)]
    pub fn len(&self) -> usize {
        self.data.len()
    }

    /// The first entry, without removing it.
    #[inline(always)]
    pub fn peek(&self) -> Option<&Entry> {
        self.data.first()
    }

    /// Insert an entry.
    #[inline(always)]
    pub fn push(&mut self, e: Entry) {
        let pos = self.data.len();
        self.data.push(e);
        sift_up(&mut self.data, pos, e);
    }

    /// Remove and return the first entry.
    ///
    /// Bottom-up deletion: the hole left at the root walks down along the smaller child
    /// to a leaf (one comparison per level), then the last entry is sifted up from there
    /// (rarely more than a level or two).
    #[inline]
    pub fn pop(&mut self) -> Option<Entry> {
        let last = self.data.pop()?;
        let data = &mut self.data[..];
        let n = data.len();
        let Some(&top) = data.first() else {
            return Some(last);
        };
        let mut pos = 0;
        loop {
            let l = 2 * pos + 1;
            let Some(pair) = data.get(l..l + 2) else {
                break;
            };
            let c = l + (pair[1].rank() < pair[0].rank()) as usize;
            data[pos] = data[c];
            pos = c;
        }
        let l = 2 * pos + 1;
        if l < n {
            data[pos] = data[l];
            pos = l;
        }
        sift_up(data, pos, last);
        Some(top)
    }

    /// Drop every entry for which `keep` is false, then restore heap order (Floyd's
    /// method). Linear time: much cheaper than popping many stale entries one by one.
    pub fn compact(&mut self, keep: impl Fn(&Entry) -> bool) {
        self.data.retain(keep);
        let data = &mut self.data[..];
        let n = data.len();
        for start in (0..n / 2).rev() {
            let e = data[start];
            let r = e.rank();
            let mut pos = start;
            loop {
                let l = 2 * pos + 1;
                if l >= n {
                    break;
                }
                let c = if l + 1 < n && data[l + 1].rank() < data[l].rank() { l + 1 } else { l };
                if r <= data[c].rank() {
                    break;
                }
                data[pos] = data[c];
                pos = c;
            }
            data[pos] = e;
        }
    }
}

/// Move `e` up from the hole at `pos` until its parent comes before it.
#[inline(always)]
fn sift_up(data: &mut [Entry], mut pos: usize, e: Entry) {
    let r = e.rank();
    while pos > 0 {
        let parent = (pos - 1) / 2;
        let p = data[parent];
        if p.rank() <= r {
            break;
        }
        data[pos] = p;
        pos = parent;
    }
    data[pos] = e;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_key_order_then_larger_g() {
        let mut h = MinHeap::default();
        for (k, g, i) in [(3.0, 0.0, 0), (1.0, 0.5, 1), (2.0, 0.0, 2), (1.0, 0.9, 3), (0.5, 0.0, 4), (-0.0, 0.0, 5)] {
            h.push(Entry::new(k, g, i));
        }
        assert_eq!(h.len(), 6);
        assert_eq!(h.peek().map(|x| (x.id(), x.key())), Some((5, 0.0)));
        let order: Vec<u32> = std::iter::from_fn(|| h.pop()).map(|x| x.id()).collect();
        assert_eq!(order, vec![5, 4, 3, 1, 2, 0]);
        assert_eq!(h.pop(), None);
    }

    #[test]
    fn pops_match_a_sorted_list() {
        let mut s: u64 = 0x9E37_79B9_7F4A_7C15;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        let mut h = MinHeap::default();
        let mut want: Vec<(f64, f64, u32)> = Vec::new();
        for id in 0..3000u32 {
            let (k, g) = ((next() % 50) as f64 * 0.25, (next() % 7) as f64);
            h.push(Entry::new(k, g, id));
            want.push((k, g, id));
        }
        want.sort_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)).then(a.2.cmp(&b.2)));
        let got: Vec<(f64, u32)> = std::iter::from_fn(|| h.pop()).map(|e| (e.key(), e.id())).collect();
        let want: Vec<(f64, u32)> = want.iter().map(|w| (w.0, w.2)).collect();
        assert_eq!(got, want);
        assert_eq!(h.min_key(), f64::INFINITY);
    }

    #[test]
    fn compact_keeps_order() {
        let mut h = MinHeap::with_capacity(0);
        for id in 0..1000u32 {
            h.push(Entry::new(((id * 7919) % 1000) as f64, 0.0, id));
        }
        h.compact(|e| e.id() % 3 != 0);
        assert_eq!(h.len(), 666);
        let keys: Vec<f64> = std::iter::from_fn(|| h.pop()).map(|e| e.key()).collect();
        assert!(keys.windows(2).all(|w| w[0] <= w[1]));
        assert_eq!(keys.len(), 666);
    }
}
