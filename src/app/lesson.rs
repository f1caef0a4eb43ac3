//! The guided lesson "Why do the grains convect?": the paper's argument in six steps, as
//! data. Each [`Step`] is a scene (with a few changes), what the view shows, a caption a
//! 16-year-old can follow, what to look at, and the [`Claim`]s its caption makes. The
//! claims are checked against that step's converged fields by `tests/lesson.rs`, so the
//! lesson never says what the simulation does not show.

use super::state::Overlays;
use grainbox_core::{Setting, SimParams};
use grainbox_measure::analysis::{Convection, SideFlow};
use grainbox_measure::fields::Fields;

/// The lesson's title.
pub const TITLE: &str = "Why do the grains convect?";

/// Something a step's caption says about the converged fields, checkable by
/// [`Claim::check`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Claim {
    /// No rolls: no convection cell stands out of the noise (the intensity² is within 3
    /// of its errors of zero, and the analysis counts no cell).
    NoRolls,
    /// Exactly this many rolls.
    Rolls(usize),
    /// The gas goes down along both side walls.
    SinksAtBothWalls,
    /// One roll fills the box: the left/right mirror symmetry of the flow is broken
    /// (symmetry below −0.5: the two halves turn the same way).
    FillsTheBox,
    /// Next to the side walls the gas is colder than in the middle (the two columns at
    /// each wall against the two middle ones, in the lowest 60 mm; by 5 standard errors).
    WallsColder,
    /// Next to the side walls the gas is denser than in the middle (as `WallsColder`).
    WallsDenser,
    /// The rolls are narrower than in the step with this index (the distance from wall to
    /// roll centre, by 3 standard errors of the difference).
    NarrowerThan(usize),
}

/// One step of the lesson.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Step {
    /// A short title.
    pub title: &'static str,
    /// The built-in scene it starts from.
    pub scene: &'static str,
    /// Changes to the scene's parameters, as (key, value) text.
    pub changes: &'static [(&'static str, &'static str)],
    /// The layers the view shows.
    pub overlays: Overlays,
    /// One or two sentences in plain words.
    pub caption: &'static str,
    /// What to look at.
    pub look: &'static str,
    /// What the caption claims, checked on the converged fields.
    pub claims: &'static [Claim],
    /// Simulated seconds of averaging the claims are checked after (and how long a class
    /// may have to wait to see them clearly).
    pub averaging: f64,
}

/// Disks, arrows and roll lines.
const FLOW: Overlays = Overlays {
    disks: true,
    cells: true,
    density: false,
    temperature: false,
};

/// The steps, in order.
pub const STEPS: [Step; 6] = [
    Step {
        title: "Bouncy walls: no rolls",
        scene: "elastic-walls",
        changes: &[],
        overlays: FLOW,
        caption: "The floor shakes the grains so that they fly about like a gas, and here the side \
                  walls are perfectly bouncy: a grain keeps all its speed when it hits one. \
                  On average the gas goes nowhere: there are no rolls.",
        look: "The arrows are faint and point every which way; no closed lines. The \
               coloured grains wander about with no pattern.",
        claims: &[Claim::NoRolls],
        averaging: 40.0,
    },
    Step {
        title: "Soft walls: two rolls",
        scene: "experiment",
        changes: &[],
        overlays: FLOW,
        caption: "Now the side walls are a little soft: a grain bounces off them slower than it \
                  came. That is enough to set the whole gas turning in two rolls, down along \
                  each wall and up in the middle.",
        look: "Follow one coloured grain: it sinks along the nearer wall and rises in the \
               middle. The arrows and the closed lines show the two rolls.",
        claims: &[Claim::Rolls(2), Claim::SinksAtBothWalls],
        averaging: 40.0,
    },
    Step {
        title: "The walls are cold",
        scene: "experiment",
        changes: &[],
        overlays: Overlays {
            disks: false,
            cells: true,
            density: false,
            temperature: true,
        },
        caption: "The colour shows the temperature, how fast the grains jiggle: next to the walls \
                  the gas is colder, because every bounce there takes energy away. Colder gas \
                  is packed tighter and so heavier: it sinks, and the hot gas in the middle \
                  rises.",
        look: "Low down, where the gas is, compare the colour beside each wall with the \
               middle: darker is colder.",
        claims: &[Claim::WallsColder, Claim::WallsDenser],
        averaging: 40.0,
    },
    Step {
        title: "Bouncy grains, soft walls",
        scene: "elastic-grains",
        changes: &[("tilt", "0.14")],
        overlays: FLOW,
        caption: "Now the grains are perfectly bouncy and only the walls take energy away (the \
                  table is tilted a bit more, so that the rolls are easier to see). The two \
                  rolls are still there: the soft walls alone are enough.",
        look: "The same two rolls, still sinking along the walls.",
        claims: &[Claim::Rolls(2), Claim::SinksAtBothWalls],
        averaging: 40.0,
    },
    Step {
        title: "Stronger gravity: narrower rolls",
        scene: "experiment",
        changes: &[("tilt", "0.3")],
        overlays: FLOW,
        caption: "Tilting the table more makes gravity along it stronger and squeezes the gas into \
                  a thinner layer near the floor. The rolls get narrower.",
        look: "How far each roll's centre (the dot) is from its wall: compare with step 2.",
        claims: &[
            Claim::Rolls(2),
            Claim::SinksAtBothWalls,
            Claim::NarrowerThan(1),
        ],
        averaging: 40.0,
    },
    Step {
        title: "Leaning walls: one roll",
        scene: "inclined-walls-rolling",
        changes: &[],
        overlays: FLOW,
        caption: "Now the walls lean inwards, the floor is a shaking piston and the beads roll on \
                  the table, as in the real experiment. The two rolls give way to one big \
                  roll that fills the box.",
        look: "One set of closed lines across the box; the coloured grains all go round \
               the same way (which way depends on how the run started).",
        claims: &[Claim::Rolls(1), Claim::FillsTheBox],
        averaging: 30.0,
    },
];

impl Step {
    /// The step's parameters: its scene's, with its changes.
    pub fn params(&self) -> Result<SimParams, String> {
        let mut p = super::state::scene_params(self.scene)
            .ok_or_else(|| format!("no scene called '{}'", self.scene))?;
        for (key, value) in self.changes {
            let s = Setting::parse(key, value).map_err(|e| e.to_string())?;
            p.apply(s).map_err(|e| e.to_string())?;
        }
        p.validate().map_err(|e| e.to_string())?;
        Ok(p)
    }
}

impl Claim {
    /// Whether the claim holds for `fields` and their analysis `c`; `earlier[k]` holds
    /// the analysis of step `k` before this one where a comparison needs it. The error
    /// says what was measured.
    pub fn check(
        &self,
        fields: &Fields,
        c: &Convection,
        earlier: &[Option<Convection>],
    ) -> Result<(), String> {
        let fail = |what: String| Err(format!("{self:?}: {what}"));
        match *self {
            Claim::NoRolls => {
                let (i2, e) = c.intensity_sq;
                if c.cells == 0 && i2 < 3.0 * e {
                    Ok(())
                } else {
                    fail(format!(
                        "{} rolls at {:?}, intensity² {i2:.1} ± {e:.1}",
                        c.cells, c.roll_centres
                    ))
                }
            }
            Claim::Rolls(n) if c.cells == n => Ok(()),
            Claim::Rolls(_) => fail(format!("{} rolls at {:?}", c.cells, c.roll_centres)),
            Claim::SinksAtBothWalls
                if c.side_flow_left == SideFlow::Down && c.side_flow_right == SideFlow::Down =>
            {
                Ok(())
            }
            Claim::SinksAtBothWalls => fail(format!(
                "left wall {}, right wall {}",
                c.side_flow_left.as_str(),
                c.side_flow_right.as_str()
            )),
            Claim::FillsTheBox if c.symmetry < -0.5 => Ok(()),
            Claim::FillsTheBox => fail(format!("symmetry {:.2}", c.symmetry)),
            Claim::WallsColder => {
                let (d, e) = fields.walls_minus_middle(&fields.temperature, &fields.stderr_t, 60.0);
                if -d > 5.0 * e {
                    Ok(())
                } else {
                    fail(format!("T(walls) − T(middle) = {d:.0} ± {e:.0} mm²/s²"))
                }
            }
            Claim::WallsDenser => {
                let (d, e) = fields.walls_minus_middle(&fields.nu, &fields.stderr_nu, 60.0);
                if d > 5.0 * e {
                    Ok(())
                } else {
                    fail(format!("ν(walls) − ν(middle) = {d:.2e} ± {e:.2e}"))
                }
            }
            Claim::NarrowerThan(k) => {
                let Some(Some(then)) = earlier.get(k) else {
                    return fail(format!("step {} was not measured before this one", k + 1));
                };
                let (w0, e0, w1, e1) = (
                    then.cell_width,
                    then.cell_width_err,
                    c.cell_width,
                    c.cell_width_err,
                );
                if w0 - w1 > 3.0 * e0.hypot(e1) {
                    Ok(())
                } else {
                    fail(format!(
                        "width {w1:.1} ± {e1:.1} mm here, {w0:.1} ± {e0:.1} mm in step {}",
                        k + 1
                    ))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_step_runs_and_compares_only_with_steps_before_it() {
        assert!((5..=8).contains(&STEPS.len()));
        for (i, s) in STEPS.iter().enumerate() {
            let p = s.params().unwrap_or_else(|e| panic!("step {}: {e}", i + 1));
            assert!(
                grainbox_core::placement::check(&p).is_ok(),
                "step {}",
                i + 1
            );
            assert!(!s.claims.is_empty(), "step {} claims nothing", i + 1);
            for c in s.claims {
                if let Claim::NarrowerThan(k) = c {
                    assert!(*k < i, "step {} compares with a later step", i + 1);
                }
            }
            // One or two sentences, short enough to read aloud.
            let sentences = s.caption.matches(". ").count() + 1;
            assert!(
                sentences <= 2 && s.caption.len() < 260,
                "step {}: {}",
                i + 1,
                s.caption
            );
        }
    }
}
