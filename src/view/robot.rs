//! One robot's messages logged to Rerun (entity paths in [`super`]'s table).

use super::lights::{LightChange, LightTrack};
use super::{Log, ViewError};
use crate::ros::cdr::from_cdr;
use crate::ros::messages::{
    BodyState, ColorRGBA, DiagnosticArray, DiagnosticStatus, LegSpan, LightCommand, MagneticField,
    MarkerArray, Pose, PoseStamped,
};
use crate::scene::Scene;
use crate::sim::schedule::Every;
use rerun::{Arrows3D, Boxes3D, Color, FillMode, LineStrips3D, Mesh3D, Points3D};
use std::collections::BTreeMap;

/// Arrow length per tesla of field, m (a 15 mT field draws 3 mm, a walker's size).
pub const FIELD_ARROW_M_PER_T: f64 = 0.2;
/// Points kept of the drawn trajectory (it is thinned by half when it grows past twice
/// this).
const TRAJECTORY_POINTS: usize = 1000;
/// Sim time between redrawings of the trajectory, s: each logs the whole strip (up to
/// 2000 points), so at every body frame (10 Hz) it was a quarter of a replayed walker's
/// .rrd; its end lags the body by at most this (≈ 1 mm at walking speeds).
const TRAJECTORY_INTERVAL_S: f64 = 1.0;

/// What a topic of a robot carries (its leaf name after the namespace).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Leaf {
    /// `pose`.
    Pose,
    /// `leg_span`.
    LegSpan,
    /// `applied_field`.
    AppliedField,
    /// `body_state`.
    BodyState,
    /// `markers`.
    Markers,
    /// `light` (received commands).
    Light,
    /// `command_outcomes`.
    CommandOutcomes,
}

impl Leaf {
    /// Every leaf with its topic leaf name.
    pub const ALL: [(Leaf, &'static str); 7] = [
        (Leaf::Pose, "pose"),
        (Leaf::LegSpan, "leg_span"),
        (Leaf::AppliedField, "applied_field"),
        (Leaf::BodyState, "body_state"),
        (Leaf::Markers, "markers"),
        (Leaf::Light, "light"),
        (Leaf::CommandOutcomes, "command_outcomes"),
    ];
}

/// The logging state of one robot.
#[derive(Debug)]
pub struct RobotView {
    /// Entity name of the robot (its namespace without slashes).
    name: String,
    /// Its input topic for light commands, as outcomes name it.
    light_topic: String,
    scene: Option<Scene>,
    lights: LightTrack,
    /// Sources on now: intensity, W/m².
    lit: BTreeMap<String, f64>,
    centroid_m: Option<[f64; 3]>,
    trajectory: Vec<[f32; 3]>,
    /// When the trajectory is drawn again.
    trajectory_due: Every,
    /// Poses per trajectory point.
    stride: usize,
    poses_seen: usize,
}

fn f32x3(v: [f64; 3]) -> [f32; 3] {
    v.map(|c| c as f32)
}

fn color(c: &ColorRGBA) -> Color {
    let u = |x: f32| (x.clamp(0.0, 1.0) * 255.0).round() as u8;
    Color::from_unmultiplied_rgba(u(c.r), u(c.g), u(c.b), u(c.a))
}

fn quaternion(p: &Pose) -> rerun::Quaternion {
    let q = p.orientation;
    rerun::Quaternion::from_xyzw([q.x, q.y, q.z, q.w].map(|c| c as f32))
}

impl RobotView {
    /// A robot in namespace `ns` (`/walker`) whose scene is `scene` (when known).
    pub fn new(ns: &str, scene: Option<Scene>) -> Self {
        RobotView {
            name: entity_name(ns),
            light_topic: crate::record::topic(ns, "light"),
            lights: LightTrack::new(scene.as_ref()),
            scene,
            lit: BTreeMap::new(),
            centroid_m: None,
            trajectory: Vec::new(),
            trajectory_due: Every::period(TRAJECTORY_INTERVAL_S),
            stride: 1,
            poses_seen: 0,
        }
    }

    fn world(&self, leaf: &str) -> String {
        format!("world/{}/{leaf}", self.name)
    }

    fn plot(&self, group: &str, leaf: &str) -> String {
        format!("plots/{group}/{}/{leaf}", self.name)
    }

    /// Series names of the plots (static).
    pub fn log_series_names(&self, l: &mut Log<'_>) -> Result<(), ViewError> {
        for (group, leaf, label) in [
            ("span", "leg_m", "leg span, m"),
            ("span", "arm_m", "arm span, m"),
            ("pose", "x_m", "x, m"),
            ("pose", "y_m", "y, m"),
            ("pose", "z_m", "z, m"),
            ("heading", "heading_rad", "heading, rad"),
            ("travelled", "travelled_m", "travelled, m"),
            ("sp", "mean_sp_fraction", "mean SP fraction"),
            ("field", "x_mt", "Bx, mT"),
            ("field", "y_mt", "By, mT"),
            ("field", "z_mt", "Bz, mT"),
        ] {
            l.series(&self.plot(group, leaf), &format!("{} {label}", self.name))?;
        }
        Ok(())
    }

    /// A message (CDR `data`) of this robot's `topic`, a `leaf`, at sim time `time_s`.
    pub fn message(
        &mut self,
        l: &mut Log<'_>,
        (topic, leaf): (&str, Leaf),
        time_s: f64,
        data: &[u8],
    ) -> Result<(), ViewError> {
        fn decode<M: serde::de::DeserializeOwned>(
            topic: &str,
            time_s: f64,
            data: &[u8],
        ) -> Result<M, ViewError> {
            from_cdr(data).map_err(|e| ViewError::Decode {
                topic: topic.to_string(),
                time_s,
                problem: e.to_string(),
            })
        }
        l.at(time_s);
        match leaf {
            Leaf::Pose => self.pose(l, time_s, &decode(topic, time_s, data)?),
            Leaf::LegSpan => {
                let s: LegSpan = decode(topic, time_s, data)?;
                l.scalar(&self.plot("span", "leg_m"), s.leg_span_m)?;
                l.scalar(&self.plot("span", "arm_m"), s.arm_span_m)
            }
            Leaf::AppliedField => self.field(l, &decode(topic, time_s, data)?),
            Leaf::BodyState => self.body_state(l, &decode(topic, time_s, data)?),
            Leaf::Markers => self.body(l, time_s, &decode(topic, time_s, data)?),
            Leaf::Light => {
                let command: LightCommand = decode(topic, time_s, data)?;
                self.lights.received(command);
                Ok(())
            }
            Leaf::CommandOutcomes => {
                let outcomes: DiagnosticArray = decode(topic, time_s, data)?;
                for status in outcomes.status {
                    if status.name != self.light_topic {
                        continue;
                    }
                    let index = status
                        .values
                        .iter()
                        .find(|kv| kv.key == "input_index")
                        .and_then(|kv| kv.value.parse().ok());
                    let accepted = status.level == DiagnosticStatus::OK;
                    if let Some(change) = index.and_then(|i| self.lights.outcome(i, accepted)) {
                        self.light_change(l, change)?;
                    }
                }
                Ok(())
            }
        }
    }

    fn pose(&mut self, l: &mut Log<'_>, time_s: f64, p: &PoseStamped) -> Result<(), ViewError> {
        let q = p.pose.position;
        let here = [q.x, q.y, q.z];
        if self.centroid_m.is_none() {
            self.log_surroundings(l, here)?;
        }
        self.centroid_m = Some(here);
        for change in self.lights.due(time_s) {
            self.light_change(l, change)?;
        }
        l.scalar(&self.plot("pose", "x_m"), q.x)?;
        l.scalar(&self.plot("pose", "y_m"), q.y)?;
        l.scalar(&self.plot("pose", "z_m"), q.z)?;
        l.log(
            &self.world("centroid"),
            &Points3D::new([f32x3(here)]).with_radii([0.0002]),
        )?;
        if self.poses_seen.is_multiple_of(self.stride) {
            self.trajectory.push(f32x3(here));
            if self.trajectory.len() > 2 * TRAJECTORY_POINTS {
                self.trajectory = self.trajectory.iter().step_by(2).copied().collect();
                self.stride *= 2;
            }
        }
        self.poses_seen += 1;
        Ok(())
    }

    fn field(&mut self, l: &mut Log<'_>, f: &MagneticField) -> Result<(), ViewError> {
        let b = f.magnetic_field;
        l.scalar(&self.plot("field", "x_mt"), b.x * 1e3)?;
        l.scalar(&self.plot("field", "y_mt"), b.y * 1e3)?;
        l.scalar(&self.plot("field", "z_mt"), b.z * 1e3)?;
        let here = self.centroid_m.unwrap_or_default();
        let magnitude_mt = (b.x * b.x + b.y * b.y + b.z * b.z).sqrt() * 1e3;
        l.log(
            &self.world("field"),
            &Arrows3D::from_vectors([f32x3([b.x, b.y, b.z].map(|c| c * FIELD_ARROW_M_PER_T))])
                .with_origins([f32x3(here)])
                .with_colors([Color::from_rgb(40, 200, 80)])
                .with_labels([format!("B {magnitude_mt:.1} mT")]),
        )
    }

    fn body_state(&mut self, l: &mut Log<'_>, b: &BodyState) -> Result<(), ViewError> {
        l.scalar(&self.plot("heading", "heading_rad"), b.heading_rad)?;
        l.scalar(&self.plot("travelled", "travelled_m"), b.travelled_m)?;
        l.scalar(&self.plot("sp", "mean_sp_fraction"), b.mean_sp_fraction)?;
        for limb in &b.limbs {
            l.scalar(
                &self.plot("curvature", &limb.name),
                limb.bend_curvature_per_m,
            )?;
        }
        Ok(())
    }

    /// The body as its markers draw it (one cube per piece, coloured by rest curvature),
    /// and, every [`TRAJECTORY_INTERVAL_S`] of sim time `time_s`, the trajectory so far.
    fn body(&mut self, l: &mut Log<'_>, time_s: f64, m: &MarkerArray) -> Result<(), ViewError> {
        let pieces = &m.markers;
        l.log(
            &self.world("body"),
            &Boxes3D::from_centers_and_sizes(
                pieces.iter().map(|k| {
                    let p = k.pose.position;
                    f32x3([p.x, p.y, p.z])
                }),
                pieces.iter().map(|k| f32x3(k.scale.into())),
            )
            .with_quaternions(pieces.iter().map(|k| quaternion(&k.pose)))
            .with_colors(pieces.iter().map(|k| color(&k.color)))
            .with_fill_mode(FillMode::Solid),
        )?;
        let points = self.trajectory.len() + usize::from(self.centroid_m.is_some());
        if points >= 2 && self.trajectory_due.due(time_s) {
            self.draw_trajectory(l)?;
        }
        Ok(())
    }

    /// The trajectory so far, to the centroid last seen (at the log's current time).
    pub(super) fn draw_trajectory(&self, l: &mut Log<'_>) -> Result<(), ViewError> {
        let mut path = self.trajectory.clone();
        path.extend(self.centroid_m.map(f32x3));
        if path.len() < 2 {
            return Ok(());
        }
        l.log(
            &self.world("trajectory"),
            &LineStrips3D::new([path])
                .with_radii([0.0001])
                .with_colors([Color::from_rgb(230, 230, 230)]),
        )
    }

    /// A light source switched or changed: its arrow onto the body and its intensity (a
    /// step: the old value and the new one at the same instant).
    fn light_change(&mut self, l: &mut Log<'_>, (name, on): LightChange) -> Result<(), ViewError> {
        let series = self.plot("light", &name);
        match self.lit.get(&name) {
            Some(&before) => l.scalar(&series, before)?,
            None => l.series(&series, &format!("{} {name}, W/m²", self.name))?,
        }
        let entity = self.world(&format!("lights/{name}"));
        match on {
            Some(on) => {
                let length_m = self.scene.as_ref().map_or(0.004, |s| s.robot.scale_m());
                let norm = on.direction.iter().map(|c| c * c).sum::<f64>().sqrt();
                let d = on
                    .direction
                    .map(|c| c / norm.max(f64::MIN_POSITIVE) * length_m);
                let here = self.centroid_m.unwrap_or_default();
                let origin = [0, 1, 2].map(|k| here[k] - d[k]);
                l.log(
                    &entity,
                    &Arrows3D::from_vectors([f32x3(d)])
                        .with_origins([f32x3(origin)])
                        .with_colors([Color::from_rgb(255, 210, 40)])
                        .with_labels([format!("{name} {:.0} W/m²", on.intensity_w_per_m2)]),
                )?;
                l.scalar(&series, on.intensity_w_per_m2)?;
                self.lit.insert(name, on.intensity_w_per_m2);
            }
            None => {
                l.log(&entity, &rerun::Clear::flat())?;
                l.scalar(&series, 0.0)?;
                self.lit.insert(name, 0.0);
            }
        }
        Ok(())
    }

    /// The floor (or incline) as a square around where the robot starts, and the boxes.
    fn log_surroundings(&self, l: &mut Log<'_>, start_m: [f64; 3]) -> Result<(), ViewError> {
        let Some(scene) = &self.scene else {
            return Ok(());
        };
        // Ten body lengths each way: room for any shipped run.
        let half_m = 10.0 * scene.robot.scale_m();
        let env = &scene.environment;
        if let Some(floor) = &env.floor {
            let slope = floor.incline_deg.to_radians().tan();
            let (x0, x1) = (start_m[0] - half_m, start_m[0] + half_m);
            let (y0, y1) = (start_m[1] - half_m, start_m[1] + half_m);
            let z = |x: f64| floor.height_m + x * slope;
            let corners = [
                [x0, y0, z(x0)],
                [x1, y0, z(x1)],
                [x1, y1, z(x1)],
                [x0, y1, z(x0)],
            ]
            .map(f32x3);
            l.log_static(
                &self.world("floor"),
                &Mesh3D::new(corners)
                    .with_triangle_indices([[0, 1, 2], [0, 2, 3]])
                    .with_albedo_factor(rerun::Rgba32::from_unmultiplied_rgba(150, 120, 90, 200)),
            )?;
        }
        if !env.obstacles.is_empty() {
            let boxes = &env.obstacles;
            l.log_static(
                &self.world("obstacles"),
                &Boxes3D::from_centers_and_sizes(
                    boxes.iter().map(|o| f32x3(o.center_m)),
                    boxes.iter().map(|o| f32x3(o.size_m)),
                )
                .with_quaternions(boxes.iter().map(|o| {
                    let h = (o.yaw_deg.to_radians() / 2.0) as f32;
                    rerun::Quaternion::from_xyzw([0.0, 0.0, h.sin(), h.cos()])
                }))
                .with_fill_mode(FillMode::Solid)
                .with_colors([Color::from_rgb(120, 120, 120)]),
            )?;
        }
        Ok(())
    }
}

/// A namespace as an entity name: `/walker` → `walker` (`robot` for the root namespace).
pub fn entity_name(ns: &str) -> String {
    match ns.trim_matches('/') {
        "" => "robot".to_string(),
        name => name.replace('/', "_"),
    }
}
