//! The light sources of one robot over time, as a replay sees them: the scene's own
//! switch-on and switch-off times, and the light commands the simulation accepted.

use crate::ros::messages::LightCommand;
use crate::scene::Scene;
use std::collections::BTreeMap;

/// One light source while it is on.
#[derive(Debug, Clone, PartialEq)]
pub struct LightOn {
    /// Propagation direction, world frame (as given, any length).
    pub direction: [f64; 3],
    /// Intensity on a face it hits head-on, W/m².
    pub intensity_w_per_m2: f64,
}

/// A change of one source: on with a new state, or off (`None`).
pub type LightChange = (String, Option<LightOn>);

/// The light sources of one robot, advanced in time order.
#[derive(Debug, Clone, Default)]
pub struct LightTrack {
    /// The scene's scheduled changes, by time (s), not yet reached.
    scheduled: Vec<(f64, String, Option<LightOn>)>,
    /// The last known direction per source (a command without one keeps it).
    directions: BTreeMap<String, [f64; 3]>,
    /// Received light commands awaiting their outcome, by input index.
    pending: BTreeMap<usize, LightCommand>,
    /// Index the next received light command gets (as the recorder counts them).
    next_input: usize,
}

impl LightTrack {
    /// The schedule of `scene`'s lights (none without a scene).
    pub fn new(scene: Option<&Scene>) -> Self {
        let mut track = LightTrack::default();
        for light in scene.map_or(&[][..], |s| &s.lights) {
            let on = LightOn {
                direction: light.direction,
                intensity_w_per_m2: light.intensity_w_per_m2(),
            };
            track.directions.insert(light.name.clone(), light.direction);
            track
                .scheduled
                .push((light.start_s, light.name.clone(), Some(on)));
            if let Some(stop_s) = light.stop_s {
                track.scheduled.push((stop_s, light.name.clone(), None));
            }
        }
        // Latest first, so the due ones pop off the end in time order.
        track.scheduled.sort_by(|a, b| b.0.total_cmp(&a.0));
        track
    }

    /// The scheduled changes due by sim time `t_s`, in time order.
    pub fn due(&mut self, t_s: f64) -> Vec<LightChange> {
        let mut out = Vec::new();
        while self.scheduled.last().is_some_and(|(at, _, _)| *at <= t_s) {
            let (_, name, on) = self.scheduled.pop().expect("checked above");
            out.push((name, on));
        }
        out
    }

    /// A light command was received (its outcome follows).
    pub fn received(&mut self, command: LightCommand) {
        self.pending.insert(self.next_input, command);
        self.next_input += 1;
    }

    /// The outcome of received command `input_index`: the change it made if accepted.
    pub fn outcome(&mut self, input_index: usize, accepted: bool) -> Option<LightChange> {
        let command = self.pending.remove(&input_index)?;
        if !accepted {
            return None;
        }
        let direction = if command.has_direction {
            command.direction.into()
        } else {
            self.directions
                .get(&command.source)
                .copied()
                .unwrap_or([0.0, 0.0, 1.0])
        };
        self.directions.insert(command.source.clone(), direction);
        Some((
            command.source,
            Some(LightOn {
                direction,
                intensity_w_per_m2: command.intensity_w_per_m2,
            }),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The shipped lit strip, its light `top` on from `start_s` to `stop_s`.
    fn scene_with_light(start_s: f64, stop_s: Option<f64>) -> Scene {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/launch_configs/strip_lit.yaml");
        let mut scene = Scene::load(std::path::Path::new(path)).expect("shipped scene loads");
        scene.lights[0].start_s = start_s;
        scene.lights[0].stop_s = stop_s;
        scene
    }

    #[test]
    fn the_scene_schedule_comes_due_in_time_order() {
        let scene = scene_with_light(1.0, Some(3.0));
        let mut track = LightTrack::new(Some(&scene));
        assert!(track.due(0.5).is_empty());
        let on = track.due(1.0);
        assert_eq!(on.len(), 1);
        assert_eq!(on[0].0, "top");
        assert_eq!(on[0].1.as_ref().map(|l| l.intensity_w_per_m2), Some(960.0));
        assert!(track.due(2.0).is_empty());
        assert_eq!(track.due(10.0), vec![("top".to_string(), None)]);
        assert!(track.due(20.0).is_empty());
    }

    #[test]
    fn only_accepted_commands_change_a_light_and_keep_its_direction_when_given_none() {
        let scene = scene_with_light(0.0, None);
        let mut track = LightTrack::new(Some(&scene));
        let command = |intensity, direction: Option<[f64; 3]>| LightCommand {
            source: "top".into(),
            intensity_w_per_m2: intensity,
            has_direction: direction.is_some(),
            direction: direction.unwrap_or_default().into(),
            ..Default::default()
        };
        track.received(command(500.0, None));
        track.received(command(f64::NAN, None));
        track.received(command(50.0, Some([1.0, 0.0, 0.0])));
        let first = track.outcome(0, true).expect("accepted");
        assert_eq!(
            first.1,
            Some(LightOn {
                direction: [0.0, 0.0, -1.0],
                intensity_w_per_m2: 500.0
            })
        );
        assert_eq!(track.outcome(1, false), None);
        let third = track.outcome(2, true).expect("accepted");
        assert_eq!(third.1.map(|l| l.direction), Some([1.0, 0.0, 0.0]));
        // An outcome without a received input (a sample that did not deserialise).
        assert_eq!(track.outcome(7, true), None);
    }
}
