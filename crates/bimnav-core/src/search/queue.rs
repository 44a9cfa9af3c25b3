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
//!
//! [`BucketQueue`] pops in exactly the same order but keeps only the entries of the
//! lowest key bucket in a heap; A* without a field uses it (see
//! [`best_first`](super::astar)).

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

/// What the best-first loop needs from an open list; every implementation pops in the
/// same order (see the module docs).
pub(crate) trait OpenList {
    /// An empty list for a grid of cell side `r` metres.
    fn for_resolution(r: f64) -> Self;
    /// Insert an entry.
    fn push(&mut self, e: Entry);
    /// Remove and return the first entry.
    fn pop(&mut self) -> Option<Entry>;
}

impl OpenList for MinHeap {
    fn for_resolution(_r: f64) -> Self {
        MinHeap::with_capacity(4096)
    }
    #[inline(always)]
    fn push(&mut self, e: Entry) {
        MinHeap::push(self, e);
    }
    #[inline(always)]
    fn pop(&mut self) -> Option<Entry> {
        MinHeap::pop(self)
    }
}

impl OpenList for BucketQueue {
    fn for_resolution(r: f64) -> Self {
        BucketQueue::new(r / BUCKETS_PER_CELL)
    }
    #[inline(always)]
    fn push(&mut self, e: Entry) {
        BucketQueue::push(self, e);
    }
    #[inline(always)]
    fn pop(&mut self) -> Option<Entry> {
        BucketQueue::pop(self)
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
        heapify(&mut self.data);
    }
}

/// Put `data` in heap order (Floyd's method, linear time).
fn heapify(data: &mut [Entry]) {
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

/// Number of buckets in the window of a [`BucketQueue`] (a power of two).
const WINDOW: usize = 512;

/// Buckets of a [`BucketQueue`] per cell side `r`: `Δ = r / BUCKETS_PER_CELL`.
pub(crate) const BUCKETS_PER_CELL: f64 = 256.0;

/// A two-level open list with exactly the order of [`MinHeap`], cheaper when the keys
/// of new entries stay close to the current minimum (A*'s `f` never falls).
///
/// Keys are split into buckets `b = ⌊key / Δ⌋` (monotone in the key, so bucket order
/// agrees with key order). Only the current bucket `cur` is kept as a binary heap, a
/// small one; the next `WINDOW − 1` buckets are unsorted vectors in a ring, and entries
/// beyond the window wait in a plain heap. Invariant: the heap holds every entry with
/// `b <= cur` (an entry below `cur` goes there too, so any key order is allowed), the
/// ring every entry with `cur < b < cur + WINDOW`, the far heap the rest. The smallest
/// entry is therefore the top of the current heap; when that empties, `cur` moves to
/// the next non-empty bucket, whose vector is heapified in place.
#[derive(Debug, Clone)]
pub(crate) struct BucketQueue {
    /// `1 / Δ`.
    inv: f64,
    /// Current bucket.
    cur: u64,
    /// Entries with `b <= cur`.
    heap: MinHeap,
    /// Bucket `b` in `(cur, cur + WINDOW)` at `ring[b % WINDOW]`.
    ring: Vec<Vec<Entry>>,
    /// Bit `b % WINDOW` set when that ring bucket is non-empty.
    used: [u64; WINDOW / 64],
    /// Entries with `b >= cur + WINDOW`.
    far: MinHeap,
    /// Number of entries in the ring.
    in_ring: usize,
}

impl BucketQueue {
    /// An empty queue with buckets `delta` wide (finite, > 0; keys in the same units).
    pub fn new(delta: f64) -> Self {
        BucketQueue {
            inv: 1.0 / delta,
            cur: 0,
            heap: MinHeap::with_capacity(256),
            ring: vec![Vec::new(); WINDOW],
            used: [0; WINDOW / 64],
            far: MinHeap::with_capacity(0),
            in_ring: 0,
        }
    }

    /// Bucket of `e`.
    #[inline(always)]
    fn bucket(&self, e: &Entry) -> u64 {
        (e.key() * self.inv) as u64 // saturates; monotone in the key
    }

    /// Insert an entry.
    #[inline(always)]
    pub fn push(&mut self, e: Entry) {
        let b = self.bucket(&e);
        if b <= self.cur {
            self.heap.push(e);
        } else if b - self.cur < WINDOW as u64 {
            self.ring_push(b, e);
        } else {
            self.far.push(e);
        }
    }

    #[inline(always)]
    fn ring_push(&mut self, b: u64, e: Entry) {
        let k = (b as usize) & (WINDOW - 1);
        self.ring[k].push(e);
        self.used[k / 64] |= 1 << (k % 64);
        self.in_ring += 1;
    }

    /// Make the current heap non-empty if any entry is left; false when empty.
    #[inline(always)]
    fn ready(&mut self) -> bool {
        self.heap.len() != 0 || self.advance()
    }

    /// Move `cur` to the first non-empty bucket after it (the current heap is empty).
    #[cold]
    fn advance(&mut self) -> bool {
        let next = if self.in_ring > 0 {
            // First set bit of `used` at or after ring position cur + 1.
            let start = (self.cur as usize + 1) & (WINDOW - 1);
            let mut off = WINDOW; // distance from start
            for step in 0..=WINDOW / 64 {
                let w = (start / 64 + step) % (WINDOW / 64);
                let mut bits = self.used[w];
                if step == 0 {
                    bits &= !0u64 << (start % 64);
                }
                if bits != 0 {
                    let k = w * 64 + bits.trailing_zeros() as usize;
                    off = (k + WINDOW - start) & (WINDOW - 1);
                    break;
                }
            }
            self.cur + 1 + off as u64
        } else if let Some(f) = self.far.peek() {
            self.bucket(f)
        } else {
            return false;
        };
        self.cur = next;
        if self.in_ring > 0 {
            let k = (next as usize) & (WINDOW - 1);
            self.used[k / 64] &= !(1 << (k % 64));
            let v = &mut self.ring[k];
            self.in_ring -= v.len();
            std::mem::swap(&mut self.heap.data, v);
            heapify(&mut self.heap.data);
        }
        // The window now ends at `cur + WINDOW`: pull the far entries it reaches.
        let end = self.cur.saturating_add(WINDOW as u64);
        while let Some(f) = self.far.peek() {
            let b = self.bucket(f);
            if b >= end {
                break;
            }
            let Some(f) = self.far.pop() else { break };
            if b <= self.cur {
                self.heap.push(f);
            } else {
                self.ring_push(b, f);
            }
        }
        true
    }

    /// Remove and return the first entry.
    #[inline(always)]
    pub fn pop(&mut self) -> Option<Entry> {
        if self.ready() {
            self.heap.pop()
        } else {
            None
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
    fn bucket_queue_pops_like_the_heap() {
        let mut s: u64 = 0x2545_F491_4F6C_DD1D;
        let mut next = move || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            s
        };
        // Keys near a rising minimum (A*), some below it, some far ahead of the window,
        // many exact ties; pops interleaved with pushes.
        for delta in [0.5, 1.0 / 512.0, 1e-6] {
            let (mut h, mut b) = (MinHeap::default(), BucketQueue::new(delta));
            let mut base = 0.0;
            for id in 0..20_000u32 {
                let r = next();
                let k = match r % 10 {
                    0 => base * 0.5,
                    1 => base + 1e3 * (r >> 40) as f64 / (1u64 << 24) as f64,
                    2 => base,
                    _ => base + ((r >> 8) % 64) as f64 * 0.01,
                };
                let e = Entry::new(k, ((r >> 20) % 5) as f64, id);
                h.push(e);
                b.push(e);
                for _ in 0..(r >> 60) % 3 {
                    let (x, y) = (h.pop(), b.pop());
                    assert_eq!(x, y);
                    if let Some(x) = x {
                        base = x.key();
                    }
                }
            }
            while let Some(x) = h.pop() {
                assert_eq!(Some(x), b.pop());
            }
            assert_eq!(b.pop(), None);
            b.push(Entry::new(7.0, 0.0, 1));
            assert_eq!(b.pop().map(|e| e.id()), Some(1));
        }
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
