//! The tracers on screen: each followed disk in its own colour, with a trail of its last
//! few simulated seconds that fades with age and breaks where the disk may have hit a
//! wall ([`grainbox_measure::tracers`]).

use egui::{Color32, Painter, Pos2, Shape, Stroke};

use super::transform::BoxTransform;
use super::world::World;
use grainbox_core::geometry::RADIUS;
use grainbox_measure::tracers::{TRAIL_SECONDS, Trail};

/// Points of a trail drawn with one opacity (the fade is in steps of this many).
const CHUNK: usize = 8;
/// Width of a trail, points.
const TRAIL_WIDTH: f32 = 1.5;

/// The colour of tracer `k`: hues a golden angle apart, so that neighbours differ most
/// and no two of the first 50 are alike; bright, to stand out of the white disks and
/// the dark box.
pub fn tracer_colour(k: usize) -> Color32 {
    let hue = (k as f32 * 0.381_966).fract();
    let c = egui::ecolor::Hsva::new(hue, 0.85, 1.0, 1.0);
    Color32::from(c)
}

/// Draws every tracer of `world`: its trail, then the disk, larger than the others and
/// ringed in black.
pub fn draw_tracers(painter: &Painter, world: &World, t: &BoxTransform) {
    let now = world.sim.time();
    for (k, trail) in world.tracers.trails().iter().enumerate() {
        let colour = tracer_colour(k);
        draw_trail(painter, trail, t, now, colour);
        if trail.disk < world.sim.len() {
            let (x, y, ..) = world.sim.disk(trail.disk);
            let r = (2.2 * RADIUS as f32 * t.scale).max(3.5);
            painter.circle(
                t.to_screen(x, y),
                r,
                colour,
                Stroke::new(1.0, Color32::BLACK),
            );
        }
    }
}

/// One trail: polylines of joined points, each chunk as opaque as its age allows.
fn draw_trail(painter: &Painter, trail: &Trail, t: &BoxTransform, now: f64, colour: Color32) {
    let mut line: Vec<Pos2> = Vec::with_capacity(CHUNK + 1);
    let (mut age, mut prev_t) = (0.0, now);
    let flush = |line: &mut Vec<Pos2>, age: f64| {
        if line.len() >= 2 {
            let fade = (1.0 - age / TRAIL_SECONDS).clamp(0.0, 1.0) as f32;
            let c = colour.gamma_multiply(0.05 + 0.8 * fade * fade);
            painter.add(Shape::line(
                std::mem::take(line),
                Stroke::new(TRAIL_WIDTH, c),
            ));
        }
        line.clear();
    };
    for p in &trail.points {
        let pos = t.to_screen(p.x, p.y);
        if !p.joined {
            flush(&mut line, age);
        } else if line.len() > CHUNK {
            // A new chunk starts where the last one ended, as old as its end.
            let last = line[line.len() - 1];
            flush(&mut line, age);
            line.push(last);
            age = now - prev_t;
        }
        if line.is_empty() {
            age = now - p.t;
        }
        line.push(pos);
        prev_t = p.t;
    }
    flush(&mut line, age);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_tracers_have_distinct_colours() {
        let colours: Vec<Color32> = (0..50).map(tracer_colour).collect();
        for (i, a) in colours.iter().enumerate() {
            for b in &colours[i + 1..] {
                let d = (i32::from(a.r()) - i32::from(b.r())).abs()
                    + (i32::from(a.g()) - i32::from(b.g())).abs()
                    + (i32::from(a.b()) - i32::from(b.b())).abs();
                assert!(d > 6, "{a:?} and {b:?} are alike");
            }
        }
        // The default eight differ clearly.
        for i in 0..8 {
            for j in i + 1..8 {
                let (a, b) = (colours[i], colours[j]);
                let d = (i32::from(a.r()) - i32::from(b.r())).abs()
                    + (i32::from(a.g()) - i32::from(b.g())).abs()
                    + (i32::from(a.b()) - i32::from(b.b())).abs();
                assert!(d > 60, "tracers {i} and {j}: {a:?} and {b:?}");
            }
        }
    }
}
