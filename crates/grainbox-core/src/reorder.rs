//! Re-ordering the disks in memory by cell, so that a pair search's 3 × 3 cells read
//! three nearly contiguous runs of disks instead of scattered ones.

use crate::calendar::CalendarQueue;
use crate::cells::NONE;
use crate::disk::{EventKind, NextEvent};
use crate::simulation::Simulation;

impl Simulation {
    /// Renumbers the disks in the order of their cells (row by row; disks at rest after
    /// those in flight of the same cell). A relabelling only: every disk keeps its state,
    /// its local time and its pending event (partners renumbered), so the trajectory is the
    /// same but for the order in which exactly simultaneous events are taken. Disk indices
    /// held outside (a sampler's) do not follow.
    pub fn reorder_by_cell(&mut self) {
        let n = self.disks.len();
        // Cell by cell, each cell's disks in flight, then those at rest: O(N) walks of
        // the cell lists, no sort.
        let mut order: Vec<u32> = Vec::with_capacity(n);
        for cell in 0..self.grid.head.len() {
            for head in [self.grid.head[cell], self.grid.rest_head[cell]] {
                let mut j = head;
                while j != NONE {
                    order.push(j);
                    j = self.disks[j as usize].next;
                }
            }
        }
        debug_assert_eq!(order.len(), n, "every disk is in one cell list");
        let mut new_index = vec![0u32; n];
        for (new, &old) in order.iter().enumerate() {
            new_index[old as usize] = new as u32;
        }
        let disks = order.iter().map(|&o| self.disks[o as usize]).collect();
        let resting = order.iter().map(|&o| self.resting[o as usize]).collect();
        let next: Vec<NextEvent> = order
            .iter()
            .map(|&o| {
                let mut e = self.next[o as usize];
                if e.kind == EventKind::Pair && e.partner != NONE {
                    e.partner = new_index[e.partner as usize];
                }
                e
            })
            .collect();
        let mut queue = CalendarQueue::new(n);
        for (new, &old) in order.iter().enumerate() {
            queue.set_lazy(new, self.queue.time(old as usize));
        }
        queue.rebuild();
        self.disks = disks;
        self.resting = resting;
        self.next = next;
        self.queue = queue;
        self.grid.head.fill(NONE);
        self.grid.rest_head.fill(NONE);
        // Linked in reverse, so that each cell's list runs in memory order.
        for i in (0..n).rev() {
            let cell = self.disks[i].cell as usize;
            self.link(i, cell);
        }
    }
}
