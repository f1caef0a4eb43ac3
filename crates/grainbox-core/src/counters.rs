//! Counts of events by kind, for the summary, the app's readouts and the benchmarks.

use serde::ser::{Serialize, SerializeStruct, Serializer};

use crate::effects::{LocalKind, PerLocalKind};

/// Events processed since the simulation started, by kind.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EventCounters {
    /// Disk-disk collisions.
    pub disk_disk: u64,
    /// Contacts with each kind of local (walls, base), indexed by [`LocalKind`].
    pub locals: PerLocalKind<u64>,
    /// Cell crossings.
    pub cell: u64,
    /// Predicted events found stale when they came up (a partner had changed).
    pub stale: u64,
    /// System events ([`crate::effects::Systems`]: deferred parameter changes, releases of
    /// the disks at rest by the piston, friction ticks) and time-origin shifts.
    pub system: u64,
    /// Jams resolved ([`crate::jam`]): not events, and not in [`EventCounters::total`].
    pub jams: u64,
}

impl EventCounters {
    /// Contacts with locals of `kind`.
    pub fn local(&self, kind: LocalKind) -> u64 {
        self.locals[kind as usize]
    }

    /// Contacts with every local.
    pub fn local_contacts(&self) -> u64 {
        self.locals.iter().sum()
    }

    /// All events of every kind.
    pub fn total(&self) -> u64 {
        self.disk_disk + self.local_contacts() + self.cell + self.stale + self.system
    }

    /// Every event that is not a collision, a wall contact or a cell crossing.
    pub fn other(&self) -> u64 {
        self.stale + self.system
    }
}

/// A flat object: `disk_disk`, one key per local kind ([`LocalKind::counter_name`]),
/// `cell`, `stale`, `system`.
impl Serialize for EventCounters {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("EventCounters", 4 + LocalKind::COUNT)?;
        s.serialize_field("disk_disk", &self.disk_disk)?;
        for kind in LocalKind::ALL {
            s.serialize_field(kind.counter_name(), &self.local(kind))?;
        }
        s.serialize_field("cell", &self.cell)?;
        s.serialize_field("stale", &self.stale)?;
        s.serialize_field("system", &self.system)?;
        s.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counters_serialise_flat_with_one_key_per_local_kind() {
        let c = EventCounters {
            disk_disk: 1,
            cell: 2,
            ..EventCounters::default()
        };
        let json = serde_json::to_string(&c).expect("serialises");
        assert_eq!(
            json,
            r#"{"disk_disk":1,"side_wall":0,"base":0,"top":0,"cell":2,"stale":0,"system":0}"#
        );
    }
}
