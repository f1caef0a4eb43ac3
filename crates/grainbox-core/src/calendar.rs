//! The scheduler's priority queue: a calendar queue in the style of Paul (J. Comput.
//! Phys. 221, 615, 2007), with one entry per disk.
//!
//! Time is cut into bins of equal width over a window. The current bin's entries sit in a
//! small indexed binary heap; later bins of the window are unsorted linked lists; times
//! past the window wait in an overflow list. An update is O(1) (unlink, link) unless the
//! entry lands in the current bin, where the heap holds only a handful of entries; the
//! earliest entry is the heap's root. When the heap runs dry the next bin is heapified;
//! when the window is used up it restarts at the earliest overflow time, with its bin
//! width re-fitted to the spread of the pending times (about one entry per bin, eight
//! bins per entry).
//!
//! It replaced the indexed binary heap (`crate::heap`, behind the `reference-heap`
//! feature) because whole simulations ran faster with it: most updates move an entry
//! between two lists instead of up or down a heap of N entries (the measurements:
//! `docs/benchmarks.md`, "Event queue").
//!
//! Order is exact: an entry belongs to bin ⌊(t − t₀)/w⌋ computed in one way everywhere,
//! which is monotone in t, so no entry of a later bin is earlier than one in the heap.
//! Simultaneous entries come out by slot, lowest first, whatever the layout: tuning the
//! bins never changes a trajectory.

/// Entries per bin at the front of the queue the bin width aims for (if the pending times
/// were spread exponentially). Wider bins mean fewer, larger heap refills; narrower ones a
/// heap of one or two entries, whose updates branch less (`docs/benchmarks.md`, "Event
/// queue").
const WIDTH_ENTRIES: f64 = 1.0;

/// Bins per slot (rounded up to a power of two). The window spans about
/// `BINS_PER_SLOT · WIDTH_ENTRIES` times the mean gap between a slot's events, so most
/// entries land in a bin, not in the overflow list, and the window restarts (a pass over
/// every entry) less often.
const BINS_PER_SLOT: usize = 8;

/// The most bins (a power of two): their sentinels' links and the bitmap stay within
/// ~130 kB, in the core's L2 cache beside the disks; above it the window shrinks towards
/// one bin per slot.
const MAX_BINS: usize = 1 << 14;

/// Where a slot's entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Place {
    /// In the current bin's heap, at this position.
    Heap(u32),
    /// In the list of this bin of the window.
    Bin(u32),
    /// In the overflow list (past the window).
    Overflow,
    /// Nowhere: its time is infinite.
    Never,
}

/// A calendar queue of `f64` times keyed by slot (one entry per slot).
#[derive(Clone, Debug)]
pub struct CalendarQueue {
    /// Time of each slot.
    times: Vec<f64>,
    /// Where each slot is.
    place: Vec<Place>,
    /// Links of the bin and overflow lists: circular, each through a sentinel of its own
    /// after the slots (bin b's at `slots + b`, the overflow's last), so that linking and
    /// unlinking never test for an end (the tests mispredicted).
    next: Vec<u32>,
    prev: Vec<u32>,
    /// Number of slots: the first sentinel.
    slots: usize,
    /// Number of bins of the window.
    nbins: usize,
    /// Bit b (of word b / 64) set when bin b's list is not empty: the next bin with
    /// entries is a bit search, not a test per bin (an empty bin is common at one entry
    /// per bin, and each test of one mispredicted).
    occupied: Vec<u64>,
    /// Entries in the bins' lists (not the heap, not the overflow).
    in_bins: usize,
    /// The current bin's entries, in heap order.
    heap: Vec<u32>,
    /// Start of bin 0 of the window.
    t0: f64,
    /// 1 / bin width.
    inv_width: f64,
    /// The current bin (its entries are in the heap).
    cur: usize,
}

impl CalendarQueue {
    /// A queue with `slots` entries, every time infinite.
    pub fn new(slots: usize) -> Self {
        let slots_up = slots.next_power_of_two();
        let nbins = (slots_up * BINS_PER_SLOT)
            .min(MAX_BINS.max(slots_up))
            .max(16);
        Self {
            times: vec![f64::INFINITY; slots],
            place: vec![Place::Never; slots],
            next: (0..(slots + nbins + 1) as u32).collect(),
            prev: (0..(slots + nbins + 1) as u32).collect(),
            slots,
            nbins,
            occupied: vec![0; nbins.div_ceil(64)],
            in_bins: 0,
            heap: Vec::with_capacity(64),
            t0: 0.0,
            inv_width: 1.0,
            cur: 0,
        }
    }

    /// Sets the time of `slot` without ordering it; call [`CalendarQueue::rebuild`] after.
    pub fn set_lazy(&mut self, slot: usize, time: f64) {
        self.times[slot] = time;
    }

    /// Re-files every entry from scratch (after [`CalendarQueue::set_lazy`] calls): the
    /// window starts at the earliest time and the bin width is fitted to the times.
    pub fn rebuild(&mut self) {
        self.heap.clear();
        for s in self.slots..self.next.len() {
            self.next[s] = s as u32;
            self.prev[s] = s as u32;
        }
        self.in_bins = 0;
        self.occupied.fill(0);
        for slot in 0..self.times.len() {
            self.place[slot] = Place::Never;
            if self.times[slot] < f64::INFINITY {
                self.push_overflow(slot);
            }
        }
        self.restart_window();
    }

    /// Subtracts `dt` from every time (when the simulation moves its time origin).
    pub fn shift(&mut self, dt: f64) {
        for t in &mut self.times {
            *t -= dt;
        }
        self.rebuild();
    }

    /// Time of `slot`.
    #[inline(always)]
    pub fn time(&self, slot: usize) -> f64 {
        self.times[slot]
    }

    /// The slot with the earliest time, and that time (slot 0 and ∞ when every time is
    /// infinite).
    #[inline]
    pub fn min(&mut self) -> (usize, f64) {
        if self.heap.is_empty() {
            self.refill();
        }
        match self.heap.first() {
            Some(&s) => (s as usize, self.times[s as usize]),
            None => (0, f64::INFINITY),
        }
    }

    /// Sets the time of `slot` and files it where it now belongs.
    #[inline]
    pub fn set(&mut self, slot: usize, time: f64) {
        let old = self.times[slot];
        self.times[slot] = time;
        let target = self.target(time);
        match self.place[slot] {
            Place::Heap(pos) => {
                if target == Target::Heap {
                    if time < old {
                        self.sift_up(pos as usize);
                    } else {
                        self.sift_down(pos as usize);
                    }
                    return;
                }
                self.heap_remove(pos as usize);
            }
            Place::Bin(b) => {
                if target == Target::Bin(b) {
                    return;
                }
                self.unlink_bin(slot, b as usize);
            }
            Place::Overflow => {
                if target == Target::Overflow {
                    return;
                }
                self.unlink(slot);
            }
            Place::Never => {}
        }
        self.file(slot, target);
    }

    // ----- internals -----

    /// Which part of the queue `time` belongs in.
    #[inline(always)]
    fn target(&self, time: f64) -> Target {
        if time == f64::INFINITY {
            return Target::Never;
        }
        // Truncation is monotone in t (and NaN gives 0): see the module docs. Times
        // before the window truncate to ≤ 0, which is the heap's too.
        let k = ((time - self.t0) * self.inv_width) as i64;
        if k <= self.cur as i64 {
            Target::Heap
        } else if k < self.nbins as i64 {
            Target::Bin(k as u32)
        } else {
            Target::Overflow
        }
    }

    #[inline(always)]
    fn file(&mut self, slot: usize, target: Target) {
        match target {
            Target::Heap => self.heap_push(slot),
            Target::Bin(b) => self.link_bin(slot, b as usize),
            Target::Overflow => self.push_overflow(slot),
            Target::Never => self.place[slot] = Place::Never,
        }
    }

    /// The heap ran dry: moves to the next non-empty bin, or starts a new window.
    fn refill(&mut self) {
        loop {
            if self.in_bins == 0 {
                if self.is_empty_list(self.overflow()) {
                    return;
                }
                self.restart_window();
                if !self.heap.is_empty() {
                    return;
                }
                continue;
            }
            // The first bin after the current one with entries: bins up to the current
            // one are empty (their times are filed in the heap), and some later one is not.
            let from = self.cur + 1;
            let mut word = from / 64;
            let mut bits = self.occupied[word] & (u64::MAX << (from % 64));
            while bits == 0 {
                word += 1;
                bits = self.occupied[word];
            }
            self.cur = word * 64 + bits.trailing_zeros() as usize;
            self.occupied[word] &= !(1u64 << (self.cur % 64));
            let sentinel = self.slots + self.cur;
            let mut s = self.next[sentinel];
            self.next[sentinel] = sentinel as u32;
            self.prev[sentinel] = sentinel as u32;
            while s as usize != sentinel {
                let n = self.next[s as usize];
                self.in_bins -= 1;
                self.place[s as usize] = Place::Heap(self.heap.len() as u32);
                self.heap.push(s);
                s = n;
            }
            for i in (0..self.heap.len() / 2).rev() {
                self.sift_down(i);
            }
            return;
        }
    }

    /// Starts a window at the earliest overflow time, with the bin width fitted to the
    /// pending times, and files every overflow entry again. The heap and bins are empty.
    fn restart_window(&mut self) {
        debug_assert!(self.heap.is_empty() && self.in_bins == 0);
        let (mut count, mut t_min, mut sum) = (0usize, f64::INFINITY, 0.0);
        let overflow = self.overflow();
        let mut s = self.next[overflow];
        while s as usize != overflow {
            let t = self.times[s as usize];
            count += 1;
            t_min = t_min.min(t);
            sum += t;
            s = self.next[s as usize];
        }
        if count == 0 {
            return;
        }
        // About WIDTH_ENTRIES entries per bin at the front, if the times were spread
        // exponentially with the mean observed.
        let mean_gap = sum / count as f64 - t_min;
        let width = WIDTH_ENTRIES * mean_gap / count as f64;
        self.inv_width = if width > 0.0 && width.is_finite() {
            1.0 / width
        } else {
            1.0
        };
        self.t0 = t_min;
        self.cur = 0;
        // The old list ends at the sentinel; each entry's successor is read before it is
        // filed again (perhaps into this list, which starts empty).
        let mut s = self.next[overflow];
        self.next[overflow] = overflow as u32;
        self.prev[overflow] = overflow as u32;
        while s as usize != overflow {
            let n = self.next[s as usize];
            let target = self.target(self.times[s as usize]);
            self.file(s as usize, target);
            s = n;
        }
    }

    /// The overflow list's sentinel.
    #[inline(always)]
    fn overflow(&self) -> usize {
        self.slots + self.nbins
    }

    /// Whether the list of `sentinel` holds no slot.
    #[inline(always)]
    fn is_empty_list(&self, sentinel: usize) -> bool {
        self.next[sentinel] as usize == sentinel
    }

    /// Links `slot` first in the list of `sentinel`.
    #[inline(always)]
    fn link_after(&mut self, slot: usize, sentinel: usize) {
        let head = self.next[sentinel];
        self.next[slot] = head;
        self.prev[slot] = sentinel as u32;
        self.prev[head as usize] = slot as u32;
        self.next[sentinel] = slot as u32;
    }

    /// Takes `slot` out of its list.
    #[inline(always)]
    fn unlink(&mut self, slot: usize) {
        let (p, n) = (self.prev[slot], self.next[slot]);
        self.next[p as usize] = n;
        self.prev[n as usize] = p;
    }

    #[inline(always)]
    fn link_bin(&mut self, slot: usize, b: usize) {
        self.link_after(slot, self.slots + b);
        self.place[slot] = Place::Bin(b as u32);
        self.in_bins += 1;
        self.occupied[b / 64] |= 1u64 << (b % 64);
    }

    /// Takes `slot` out of bin `b`'s list; the bin's bit is cleared, without a branch, if
    /// that emptied it.
    #[inline(always)]
    fn unlink_bin(&mut self, slot: usize, b: usize) {
        self.unlink(slot);
        self.in_bins -= 1;
        let emptied = self.is_empty_list(self.slots + b) as u64;
        self.occupied[b / 64] &= !(emptied << (b % 64));
    }

    #[inline(always)]
    fn push_overflow(&mut self, slot: usize) {
        self.link_after(slot, self.overflow());
        self.place[slot] = Place::Overflow;
    }

    /// Whether slot `a`, at time `ta`, comes before slot `b`: by time, and a tie by slot,
    /// so that which of two simultaneous events runs first does not depend on the queue's
    /// layout (its bin width, its window).
    #[inline(always)]
    fn before(&self, (ta, a): (f64, u32), b: u32) -> bool {
        let tb = self.times[b as usize];
        // `|` and `&`, not `||` and `&&`: no branch on the (random) first comparison.
        (ta < tb) | ((ta == tb) & (a < b))
    }

    /// The entry at heap position `i`: (time, slot).
    #[inline(always)]
    fn entry(&self, i: usize) -> (f64, u32) {
        let slot = self.heap[i];
        (self.times[slot as usize], slot)
    }

    #[inline(always)]
    fn put(&mut self, i: usize, slot: u32) {
        self.heap[i] = slot;
        self.place[slot as usize] = Place::Heap(i as u32);
    }

    #[inline]
    fn heap_push(&mut self, slot: usize) {
        self.heap.push(slot as u32);
        let i = self.heap.len() - 1;
        self.place[slot] = Place::Heap(i as u32);
        self.sift_up(i);
    }

    #[inline]
    fn heap_remove(&mut self, i: usize) {
        let last = self.heap.pop().expect("entry in the heap");
        if i < self.heap.len() {
            self.put(i, last);
            if i > 0 && self.before(self.entry(i), self.heap[(i - 1) / 2]) {
                self.sift_up(i);
            } else {
                self.sift_down(i);
            }
        }
    }

    #[inline]
    fn sift_up(&mut self, mut i: usize) {
        let slot = self.heap[i];
        let entry = (self.times[slot as usize], slot);
        while i > 0 {
            let parent = (i - 1) / 2;
            if !self.before(entry, self.heap[parent]) {
                break;
            }
            let p = self.heap[parent];
            self.put(i, p);
            i = parent;
        }
        self.put(i, slot);
    }

    #[inline]
    fn sift_down(&mut self, mut i: usize) {
        let n = self.heap.len();
        let slot = self.heap[i];
        loop {
            let l = 2 * i + 1;
            if l >= n {
                break;
            }
            let r = l + 1;
            let c = if r < n && self.before(self.entry(r), self.heap[l]) {
                r
            } else {
                l
            };
            if !self.before(self.entry(c), slot) {
                break;
            }
            let s = self.heap[c];
            self.put(i, s);
            i = c;
        }
        self.put(i, slot);
    }
}

/// Where a time belongs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Target {
    Heap,
    Bin(u32),
    Overflow,
    Never,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::heap::IndexedHeap;
    use crate::rng::SimRng;

    #[test]
    fn pops_in_time_order() {
        let mut q = CalendarQueue::new(6);
        for (slot, t) in [(0, 3.0), (1, 1.0), (2, 2.0), (3, 1.5), (4, 0.5), (5, 9.0)] {
            q.set(slot, t);
        }
        q.set(5, 0.25);
        q.set(4, 4.0);
        let mut order = Vec::new();
        for _ in 0..6 {
            let (slot, t) = q.min();
            order.push((slot, t));
            q.set(slot, f64::INFINITY);
        }
        assert_eq!(
            order,
            vec![(5, 0.25), (1, 1.0), (3, 1.5), (2, 2.0), (0, 3.0), (4, 4.0)]
        );
        assert_eq!(q.min().1, f64::INFINITY);
    }

    /// Ties come out by slot, whatever order they were filed in and wherever they sit
    /// (heap, bin, overflow): the trajectory does not depend on the queue's layout.
    #[test]
    fn simultaneous_entries_come_out_by_slot() {
        let n = 60;
        let mut rng = SimRng::new(3);
        let mut cal = CalendarQueue::new(n);
        let mut order: Vec<usize> = (0..n).collect();
        for i in (1..n).rev() {
            order.swap(i, rng.below(i + 1));
        }
        // Five distinct times, each shared by twelve slots; one refiled later.
        for &slot in &order {
            cal.set(slot, (slot % 5) as f64);
        }
        cal.set(order[0], 9.0);
        cal.set(order[0], (order[0] % 5) as f64);
        let mut popped = Vec::new();
        loop {
            let (slot, t) = cal.min();
            if t == f64::INFINITY {
                break;
            }
            popped.push((t, slot));
            cal.set(slot, f64::INFINITY);
        }
        let mut sorted = popped.clone();
        sorted.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
        assert_eq!(popped.len(), n);
        assert_eq!(popped, sorted);
    }

    /// The hold workload of an event-driven code, with bursts, far-future and infinite
    /// times, rebuilds and shifts: the calendar pops exactly the heap's times.
    #[test]
    fn agrees_with_the_binary_heap_on_a_long_random_workload() {
        for n in [1, 2, 7, 100, 3000] {
            let mut rng = SimRng::new(n as u64);
            let mut cal = CalendarQueue::new(n);
            let mut heap = IndexedHeap::new(n);
            for i in 0..n {
                let t = rng.uniform();
                cal.set_lazy(i, t);
                heap.set_lazy(i, t);
            }
            cal.rebuild();
            heap.rebuild();
            for step in 0..200_000 {
                let (i, t) = cal.min();
                let (_, th) = heap.min();
                assert_eq!(t, th, "n = {n}, step {step}");
                if t == f64::INFINITY {
                    break;
                }
                let r = rng.uniform();
                let next = if r < 0.01 {
                    f64::INFINITY
                } else if r < 0.05 {
                    t + 1e3 * rng.uniform()
                } else if r < 0.3 {
                    t
                } else {
                    t - (1.0 - rng.uniform()).ln()
                };
                cal.set(i, next);
                heap.set(i, next);
                let j = rng.below(n);
                let tj = t + 2.0 * rng.uniform();
                cal.set(j, tj);
                heap.set(j, tj);
                if step % 50_000 == 49_999 {
                    cal.shift(t);
                    heap.shift(t);
                }
            }
        }
    }
}
