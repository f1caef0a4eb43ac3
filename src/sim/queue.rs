//! The scheduler's priority queue: a complete binary tournament tree over the disks,
//! each leaf holding the time of that disk's next event.
//!
//! Every disk has exactly one entry, so an update is a walk of log₂ N levels from the
//! leaf to the root and the earliest event is read at the root in O(1). Ties go to the
//! lower disk index, which keeps runs deterministic. (Measured against a lazy binary heap
//! of all predicted events in `grainbox bench core`; see the README.)

/// A tournament tree of `f64` times keyed by slot.
#[derive(Clone, Debug)]
pub struct EventTree {
    leaves: usize,
    times: Vec<f64>,
    /// `winner[node]` for internal nodes `1..leaves`: the slot with the earliest time
    /// below that node.
    winner: Vec<u32>,
}

impl EventTree {
    /// A tree with `slots` entries, every time infinite.
    pub fn new(slots: usize) -> Self {
        let leaves = slots.max(1).next_power_of_two();
        let mut tree = Self {
            leaves,
            times: vec![f64::INFINITY; leaves],
            winner: vec![0; leaves],
        };
        tree.rebuild();
        tree
    }

    /// Number of slots the tree can hold.
    pub fn capacity(&self) -> usize {
        self.leaves
    }

    /// Recomputes every internal node (after setting many times with
    /// [`EventTree::set_lazy`]).
    pub fn rebuild(&mut self) {
        for node in (1..self.leaves).rev() {
            let (l, r) = (2 * node, 2 * node + 1);
            let wl = self.leaf_or_winner(l);
            let wr = self.leaf_or_winner(r);
            self.winner[node] = if self.times[wr as usize] < self.times[wl as usize] {
                wr
            } else {
                wl
            };
        }
    }

    #[inline(always)]
    fn leaf_or_winner(&self, node: usize) -> u32 {
        if node >= self.leaves {
            (node - self.leaves) as u32
        } else {
            self.winner[node]
        }
    }

    /// Sets the time of `slot` without updating the tree; call [`EventTree::rebuild`].
    pub fn set_lazy(&mut self, slot: usize, time: f64) {
        self.times[slot] = time;
    }

    /// Sets the time of `slot` and restores the tree.
    #[inline]
    pub fn set(&mut self, slot: usize, time: f64) {
        self.times[slot] = time;
        let mut node = (slot + self.leaves) >> 1;
        let mut child = slot + self.leaves;
        // Walk up: the new winner at each node is the better of the two children.
        while node >= 1 {
            let sibling = child ^ 1;
            let a = self.leaf_or_winner(child);
            let b = self.leaf_or_winner(sibling);
            let (l, r) = if child & 1 == 0 { (a, b) } else { (b, a) };
            let w = if self.times[r as usize] < self.times[l as usize] {
                r
            } else {
                l
            };
            self.winner[node] = w;
            child = node;
            node >>= 1;
        }
    }

    /// The slot with the earliest time, and that time.
    #[inline(always)]
    pub fn min(&self) -> (usize, f64) {
        let w = if self.leaves == 1 {
            0
        } else {
            self.winner[1] as usize
        };
        (w, self.times[w])
    }

    /// Time of `slot`.
    #[inline(always)]
    pub fn time(&self, slot: usize) -> f64 {
        self.times[slot]
    }

    /// Subtracts `dt` from every time (when the simulation moves its time origin).
    pub fn shift(&mut self, dt: f64) {
        for t in &mut self.times {
            *t -= dt;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tree_pops_in_time_order_with_ties_to_the_lower_slot() {
        let mut tree = EventTree::new(5);
        for (slot, t) in [(0, 3.0), (1, 1.0), (2, 2.0), (3, 1.0), (4, 0.5)] {
            tree.set(slot, t);
        }
        let mut order = Vec::new();
        for _ in 0..5 {
            let (slot, t) = tree.min();
            order.push((slot, t));
            tree.set(slot, f64::INFINITY);
        }
        assert_eq!(
            order,
            vec![(4, 0.5), (1, 1.0), (3, 1.0), (2, 2.0), (0, 3.0)]
        );
    }
}
