//! Translation between the simulation's types and the ROS 2 messages (pure functions, no
//! I/O). DESIGN §2: the adapter depends on `sim` and `scene`, never the reverse, and does
//! not re-derive physics: every number comes from an [`Observation`] or goes into a
//! [`Command`].
//!
//! Outgoing (sim time in every stamp, SI units, REP-105 frames):
//! [`pose_stamped`], [`leg_span`], [`body_state`], [`base_transform`] / [`tf_message`],
//! [`magnetic_field`], [`clock`].
//!
//! Incoming: [`light_command`], [`field_command`], [`magnetic_field_command`]. They check
//! only the *structure* of a message (a `header.frame_id` of the world frame, a known
//! `kind`, a `sense` of ±1, a direction to keep); ranges and finiteness are left to
//! [`Command::validate`] (run by `Simulation::apply`), which names the scene key and the
//! allowed range, so the rules live in one place.

use std::f64::consts::TAU;
use std::fmt;

use serde_norway::{Mapping, Value};

use super::messages::{
    BodyState, Clock, FieldCommand, FieldStep, Header, LegSpan, LightCommand, LimbState,
    MagneticField, Odometry, Point, Pose, PoseStamped, PoseWithCovariance, Quaternion, TFMessage,
    Time, Transform, TransformStamped, Twist, TwistWithCovariance, Vector3,
};
use crate::scene::{Command, Constant, FieldSpec, Light, Program, ProgramStep, Spot};
use crate::sim::observation::Observation;

// ---------------------------------------------------------------------------------------
// Observation → messages

/// A header stamped with sim time `time_s` in `frame_id`.
pub fn header(time_s: f64, frame_id: &str) -> Header {
    Header {
        stamp: Time::from_seconds(time_s),
        frame_id: frame_id.to_string(),
    }
}

/// The robot's base frame, `<ns>/base_link` (REP-105); `base_link` for an empty namespace.
/// Leading and trailing slashes of `ns` are dropped (`/walker/` → `walker/base_link`).
pub fn base_link_frame(ns: &str) -> String {
    let ns = ns.trim_matches('/');
    if ns.is_empty() {
        "base_link".to_string()
    } else {
        format!("{ns}/base_link")
    }
}

fn pose(position_m: [f64; 3], orientation_xyzw: [f64; 4]) -> Pose {
    Pose {
        position: Point::from(position_m),
        orientation: Quaternion::from_xyzw(orientation_xyzw),
    }
}

/// Base pose (mass centroid, base orientation) in `world_frame`.
pub fn pose_stamped(obs: &Observation, world_frame: &str) -> PoseStamped {
    PoseStamped {
        header: header(obs.time_s, world_frame),
        pose: pose(obs.centroid_m, obs.orientation_xyzw),
    }
}

/// Odometry of the robot: the pose of `<ns>/base_link` (the centroid, the base's
/// orientation) in `world_frame`, and its twist (the centroid's velocity, m/s, and the
/// base's angular velocity, rad/s) in `<ns>/base_link`'s own axes, as REP-105 has it;
/// the covariances are zero (the state is exact).
pub fn odometry(obs: &Observation, world_frame: &str, ns: &str) -> Odometry {
    let [x, y, z, w] = obs.orientation_xyzw;
    let q = nalgebra::UnitQuaternion::new_normalize(nalgebra::Quaternion::new(w, x, y, z));
    let in_base = |world: [f64; 3]| {
        let v = q.inverse_transform_vector(&world.into());
        Vector3 {
            x: v.x,
            y: v.y,
            z: v.z,
        }
    };
    Odometry {
        header: header(obs.time_s, world_frame),
        child_frame_id: base_link_frame(ns),
        pose: PoseWithCovariance {
            pose: pose(obs.centroid_m, obs.orientation_xyzw),
            ..PoseWithCovariance::default()
        },
        twist: TwistWithCovariance {
            twist: Twist {
                linear: in_base(obs.velocity_m_per_s),
                angular: in_base(obs.angular_velocity_rad_per_s),
            },
            ..TwistWithCovariance::default()
        },
    }
}

/// Leg and arm span (NaN arm span for a body without arms), stamped in `frame_id` (the
/// spans are distances, so any frame will do; `<ns>/base_link` is the natural one).
pub fn leg_span(obs: &Observation, frame_id: &str) -> LegSpan {
    LegSpan {
        header: header(obs.time_s, frame_id),
        leg_span_m: obs.leg_span_m,
        arm_span_m: obs.arm_span_m.unwrap_or(f64::NAN),
    }
}

/// The full observable state, positions and field in `world_frame`.
pub fn body_state(obs: &Observation, world_frame: &str) -> BodyState {
    BodyState {
        header: header(obs.time_s, world_frame),
        pose: pose(obs.centroid_m, obs.orientation_xyzw),
        heading_rad: obs.heading_rad,
        leg_span_m: obs.leg_span_m,
        arm_span_m: obs.arm_span_m.unwrap_or(f64::NAN),
        travelled_m: obs.travelled_m,
        path_length_m: obs.path_length_m,
        field_t: Vector3::from(obs.field_t),
        mean_sp_fraction: obs.mean_sp_fraction,
        limbs: obs
            .limbs
            .iter()
            .map(|l| LimbState {
                name: l.name.clone(),
                tip: Point::from(l.tip_m),
                bend_curvature_per_m: l.bend_curvature_per_m,
            })
            .collect(),
        pieces: obs
            .pieces
            .iter()
            .map(|p| pose(p.position_m, p.orientation_xyzw))
            .collect(),
    }
}

/// `world_frame` → `<ns>/base_link`: the base at the centroid with the base orientation.
pub fn base_transform(obs: &Observation, world_frame: &str, ns: &str) -> TransformStamped {
    TransformStamped {
        header: header(obs.time_s, world_frame),
        child_frame_id: base_link_frame(ns),
        transform: Transform {
            translation: Vector3::from(obs.centroid_m),
            rotation: Quaternion::from_xyzw(obs.orientation_xyzw),
        },
    }
}

/// What `/tf` carries for one robot: its [`base_transform`].
pub fn tf_message(obs: &Observation, world_frame: &str, ns: &str) -> TFMessage {
    TFMessage {
        transforms: vec![base_transform(obs, world_frame, ns)],
    }
}

/// The applied field, T, in `world_frame`. The covariance is all zeros ("unknown" by the
/// message's convention; the simulated field is exact).
pub fn magnetic_field(obs: &Observation, world_frame: &str) -> MagneticField {
    MagneticField {
        header: header(obs.time_s, world_frame),
        magnetic_field: Vector3::from(obs.field_t),
        magnetic_field_covariance: [0.0; 9],
    }
}

/// `/clock` at sim time `time_s`.
pub fn clock(time_s: f64) -> Clock {
    Clock {
        clock: Time::from_seconds(time_s),
    }
}

// ---------------------------------------------------------------------------------------
// Messages → Command

/// One structural problem of an incoming message, naming the ROS field.
#[derive(Debug, Clone, PartialEq)]
pub struct Malformed {
    /// ROS field path, e.g. `FieldCommand.program[2].kind`.
    pub field: String,
    /// The offending value.
    pub value: String,
    /// What is wrong or allowed.
    pub problem: String,
}

impl fmt::Display for Malformed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.problem)
    }
}

/// Why a message could not become a [`Command`]: every structural problem found (ranges
/// are checked later by [`Command::validate`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", .0.iter().map(|m| m.to_string()).collect::<Vec<_>>().join("; "))]
pub struct ConvertError(pub Vec<Malformed>);

/// The problem with a command's `header.frame_id`, if any: its vectors are taken in
/// `world_frame` as they are (the node looks up no transforms), so the frame must be that
/// one or empty (unset).
fn frame_problem(frame_id: &str, message: &str, world_frame: &str) -> Option<Malformed> {
    (!frame_id.is_empty() && frame_id != world_frame).then(|| Malformed {
        field: format!("{message}.header.frame_id"),
        value: format!("{frame_id:?}"),
        problem: format!(
            "must be \"\" or {world_frame:?}: the node takes command vectors in its world frame \
             and transforms none"
        ),
    })
}

/// A [`Command::Light`] for `msg`, whose direction and spot are in `world_frame`.
///
/// With `has_direction` false the source keeps its direction, which the caller knows (the
/// scene's `lights[].direction` or the last command for the source): pass it as
/// `current_direction`; `None` (a new source) is an error. With `has_spot` false the source
/// lights everything.
pub fn light_command(
    msg: &LightCommand,
    world_frame: &str,
    current_direction: Option<[f64; 3]>,
) -> Result<Command, ConvertError> {
    let mut problems: Vec<Malformed> =
        frame_problem(&msg.header.frame_id, "LightCommand", world_frame)
            .into_iter()
            .collect();
    let direction = if msg.has_direction {
        Some(msg.direction.into())
    } else {
        current_direction
    };
    if direction.is_none() {
        problems.push(Malformed {
            field: "LightCommand.has_direction".into(),
            value: "false".into(),
            problem: format!(
                "light source {:?} has no direction to keep; set has_direction and direction",
                msg.source
            ),
        });
    }
    let spot = msg.has_spot.then_some(Spot {
        center_m: [msg.spot_center_x_m, msg.spot_center_y_m],
        radius_m: msg.spot_radius_m,
    });
    match direction {
        Some(direction) if problems.is_empty() => Ok(Command::Light(Light::new(
            msg.source.clone(),
            direction,
            msg.intensity_w_per_m2,
            spot,
        ))),
        _ => Err(ConvertError(problems)),
    }
}

/// A [`Command::Field`] for `msg`, whose vectors are in `world_frame`: its `field` when
/// `program` is empty, otherwise the program of timed steps (`repeat` as given).
pub fn field_command(msg: &FieldCommand, world_frame: &str) -> Result<Command, ConvertError> {
    let mut problems: Vec<Malformed> =
        frame_problem(&msg.header.frame_id, "FieldCommand", world_frame)
            .into_iter()
            .collect();
    let spec = if msg.program.is_empty() {
        field_spec(&msg.field, "FieldCommand.field", &mut problems)
    } else {
        let steps: Vec<ProgramStep> = msg
            .program
            .iter()
            .enumerate()
            .filter_map(|(i, step)| {
                let field = field_spec(step, &format!("FieldCommand.program[{i}]"), &mut problems)?;
                Some(ProgramStep {
                    duration_s: step.duration_s,
                    field,
                })
            })
            .collect();
        Some(FieldSpec::Program(Program {
            steps,
            repeat: msg.repeat,
        }))
    };
    match spec {
        Some(spec) if problems.is_empty() => Ok(Command::Field(spec)),
        _ => Err(ConvertError(problems)),
    }
}

/// A raw sensor_msgs/MagneticField in `world_frame` becomes a constant field.
pub fn magnetic_field_command(
    msg: &MagneticField,
    world_frame: &str,
) -> Result<Command, ConvertError> {
    match frame_problem(&msg.header.frame_id, "MagneticField", world_frame) {
        Some(problem) => Err(ConvertError(vec![problem])),
        None => Ok(Command::Field(FieldSpec::Constant(Constant {
            vector_t: msg.magnetic_field.into(),
        }))),
    }
}

fn vector(v: &Vector3) -> Value {
    Value::Sequence(vec![v.x.into(), v.y.into(), v.z.into()])
}

/// One field step as the scene's own YAML value (`{kind: rotating, amplitude_t: …}`),
/// parsed by the scene's deserialiser. YAML values, unlike JSON, keep NaN and ±inf, so a
/// non-finite number reaches `Command::validate` and is rejected there with its key.
fn field_spec(step: &FieldStep, path: &str, problems: &mut Vec<Malformed>) -> Option<FieldSpec> {
    let mut m = Mapping::new();
    let mut put = |key: &str, value: Value| {
        m.insert(key.into(), value);
    };
    // The phase is periodic: wrap it into (−2π, 2π) (the scene accepts ±360°); NaN and
    // ±inf stay NaN and are rejected by validation.
    let phase_deg = (step.phase_rad % TAU).to_degrees();
    match step.kind {
        FieldStep::OFF => put("kind", "off".into()),
        FieldStep::CONSTANT => {
            put("kind", "constant".into());
            put("vector_t", vector(&step.offset_t));
        }
        FieldStep::ROTATING => {
            let sense = match step.sense {
                1 => "ccw",
                -1 => "cw",
                other => {
                    problems.push(Malformed {
                        field: format!("{path}.sense"),
                        value: other.to_string(),
                        problem: "must be +1 (basis_u toward basis_v) or -1".into(),
                    });
                    return None;
                }
            };
            put("kind", "rotating".into());
            put("amplitude_t", step.amplitude_t.into());
            put("frequency_hz", step.frequency_hz.into());
            put("phase_deg", phase_deg.into());
            put("sense", sense.into());
            put("offset_t", vector(&step.offset_t));
            put("basis_u", vector(&step.basis_u));
            put("basis_v", vector(&step.basis_v));
        }
        FieldStep::OSCILLATING => {
            put("kind", "oscillating".into());
            put("axis", vector(&step.axis));
            put("amplitude_t", step.amplitude_t.into());
            put("frequency_hz", step.frequency_hz.into());
            put("phase_deg", phase_deg.into());
            put("offset_t", vector(&step.offset_t));
        }
        other => {
            problems.push(Malformed {
                field: format!("{path}.kind"),
                value: other.to_string(),
                problem: "must be one of OFF=0, CONSTANT=1, ROTATING=2, OSCILLATING=3".into(),
            });
            return None;
        }
    }
    match serde_norway::from_value(Value::Mapping(m)) {
        Ok(spec) => Some(spec),
        Err(e) => {
            // Unreachable for the mappings built above; reported, not panicked on.
            problems.push(Malformed {
                field: path.to_string(),
                value: format!("kind {}", step.kind),
                problem: format!("does not map onto a scene field: {e}"),
            });
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::messages::RosMessage;
    use crate::sim::build::field_program;
    use crate::sim::observation::{LimbShape, PieceState};

    /// The world frame of these tests (the node's is `world` too).
    const WORLD: &str = "world";

    fn observation(arm_span_m: Option<f64>) -> Observation {
        Observation {
            time_s: 1.9999999999,
            centroid_m: [0.01, -0.002, 0.0005],
            displacement_m: [0.001, 0.0, 0.0],
            velocity_m_per_s: [1e-3, 2e-3, 0.0],
            angular_velocity_rad_per_s: [0.0, 0.0, 0.5],
            travelled_m: 0.001,
            path_length_m: 0.0015,
            orientation_xyzw: [0.0, 0.0, 0.5f64.sin(), 0.5f64.cos()],
            heading_rad: 1.0,
            leg_span_m: 0.012,
            arm_span_m,
            limbs: vec![LimbShape {
                name: "leg_front".into(),
                tip_m: [0.016, 0.0, 0.001],
                bend_curvature_per_m: 42.0,
            }],
            field_t: [0.01, 0.0, -0.005],
            mean_sp_fraction: 0.3,
            pieces: vec![PieceState {
                position_m: [1.0, 2.0, 3.0],
                orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            }],
        }
    }

    /// The pose is the pose topic's; the twist is turned into the base's axes (the base
    /// here is yawed by 1 rad, so a world vector turns by −1 rad about z).
    #[test]
    fn odometry_gives_the_pose_in_the_world_and_the_twist_in_the_base_frame() {
        let obs = observation(None);
        let odom = odometry(&obs, WORLD, "/walker");
        assert_eq!(odom.header, pose_stamped(&obs, WORLD).header);
        assert_eq!(odom.child_frame_id, "walker/base_link");
        assert_eq!(odom.pose.pose, pose_stamped(&obs, WORLD).pose);
        let (c, s) = (1f64.cos(), 1f64.sin());
        let linear = odom.twist.twist.linear;
        // Rounding of the quaternion rotation: a few ulps of the 2e-3 m/s components.
        let close = |a: f64, b: f64| (a - b).abs() < 1e-18;
        assert!(close(linear.x, c * 1e-3 + s * 2e-3), "{linear:?}");
        assert!(close(linear.y, -s * 1e-3 + c * 2e-3), "{linear:?}");
        assert!(close(linear.z, 0.0), "{linear:?}");
        let angular = odom.twist.twist.angular;
        assert!(
            close(angular.x, 0.0) && close(angular.y, 0.0),
            "{angular:?}"
        );
        assert!((angular.z - 0.5).abs() < 1e-15, "{angular:?}");
        assert!(odom.pose.covariance.0.iter().all(|&x| x == 0.0));
        assert!(odom.twist.covariance.0.iter().all(|&x| x == 0.0));
    }

    fn spec(yaml: &str) -> FieldSpec {
        let mut c = Command::Field(serde_norway::from_str(yaml).unwrap());
        c.validate().unwrap();
        match c {
            Command::Field(f) => f,
            Command::Light(_) => unreachable!(),
        }
    }

    fn validated(c: Result<Command, ConvertError>) -> FieldSpec {
        let mut c = c.unwrap();
        c.validate().unwrap();
        match c {
            Command::Field(f) => f,
            Command::Light(_) => panic!("not a field command"),
        }
    }

    fn rotating_step() -> FieldStep {
        FieldStep {
            kind: FieldStep::ROTATING,
            amplitude_t: 0.012,
            frequency_hz: 0.5,
            phase_rad: std::f64::consts::FRAC_PI_2,
            basis_u: [1.0, 0.0, 0.0].into(),
            basis_v: [0.0, 0.0, 2.0].into(),
            sense: -1,
            offset_t: [0.0, 0.001, 0.0].into(),
            ..FieldStep::default()
        }
    }

    #[test]
    fn observation_becomes_stamped_pose_span_state_tf_and_field() {
        let obs = observation(None);
        let p = pose_stamped(&obs, "world");
        assert_eq!(p.header.stamp, Time { sec: 2, nanosec: 0 });
        assert_eq!(p.header.frame_id, "world");
        assert_eq!(p.pose.position, Point::from(obs.centroid_m));
        assert_eq!(p.pose.orientation.w, 0.5f64.cos());

        let span = leg_span(&obs, "walker/base_link");
        assert_eq!(span.leg_span_m, 0.012);
        assert!(span.arm_span_m.is_nan(), "no arms: NaN");
        assert_eq!(leg_span(&observation(Some(0.007)), "b").arm_span_m, 0.007);

        let state = body_state(&obs, "world");
        assert!(state.arm_span_m.is_nan());
        assert_eq!(state.limbs[0].tip, Point::from([0.016, 0.0, 0.001]));
        assert_eq!(state.limbs[0].bend_curvature_per_m, 42.0);
        assert_eq!(state.pieces[0].position, Point::from([1.0, 2.0, 3.0]));
        assert_eq!(state.field_t, Vector3::from(obs.field_t));
        assert_eq!(
            (state.travelled_m, state.path_length_m, state.heading_rad),
            (0.001, 0.0015, 1.0)
        );

        let tf = tf_message(&obs, "odom", "/walker/");
        assert_eq!(tf.transforms.len(), 1);
        assert_eq!(tf.transforms[0].header.frame_id, "odom");
        assert_eq!(tf.transforms[0].child_frame_id, "walker/base_link");
        assert_eq!(
            tf.transforms[0].transform.translation,
            Vector3::from(obs.centroid_m)
        );
        assert_eq!(base_link_frame(""), "base_link");

        let b = magnetic_field(&obs, "world");
        assert_eq!(b.magnetic_field, Vector3::from([0.01, 0.0, -0.005]));
        assert_eq!(b.magnetic_field_covariance, [0.0; 9]);
        assert_eq!(clock(0.5).clock, Time::from_seconds(0.5));
        assert_eq!(MagneticField::type_name(), "sensor_msgs/msg/MagneticField");
    }

    #[test]
    fn a_rotating_field_command_is_the_scene_spelling_of_the_same_field() {
        let msg = FieldCommand {
            field: rotating_step(),
            ..FieldCommand::default()
        };
        let from_ros = validated(field_command(&msg, WORLD));
        let from_yaml = spec(
            "{kind: rotating, amplitude_t: 0.012, frequency_hz: 0.5, phase_deg: 90, \
             sense: cw, offset_t: [0, 0.001, 0], basis_u: [1, 0, 0], basis_v: [0, 0, 1]}",
        );
        assert_eq!(from_ros, from_yaml);
        // ... and so the same runtime program the simulation runs.
        assert_eq!(field_program(&from_ros), field_program(&from_yaml));
    }

    #[test]
    fn a_program_command_is_the_scene_program() {
        let msg = FieldCommand {
            field: FieldStep {
                kind: 9, // ignored: the program is used
                ..FieldStep::default()
            },
            program: vec![
                FieldStep {
                    duration_s: 2.0,
                    ..rotating_step()
                },
                FieldStep {
                    kind: FieldStep::OFF,
                    duration_s: 1.0,
                    amplitude_t: 0.5, // fine: OFF ignores it
                    ..FieldStep::default()
                },
                FieldStep {
                    kind: FieldStep::OSCILLATING,
                    duration_s: 3.0,
                    axis: [0.0, 0.0, 3.0].into(),
                    amplitude_t: 0.01,
                    frequency_hz: 2.0,
                    phase_rad: -std::f64::consts::PI,
                    ..FieldStep::default()
                },
                FieldStep {
                    kind: FieldStep::CONSTANT,
                    duration_s: 4.0,
                    offset_t: [0.0, 0.002, 0.0].into(),
                    ..FieldStep::default()
                },
            ],
            repeat: true,
            ..FieldCommand::default()
        };
        assert_eq!(
            validated(field_command(&msg, WORLD)),
            spec(
                "kind: program
repeat: true
steps:
  - duration_s: 2
    field: {kind: rotating, amplitude_t: 0.012, frequency_hz: 0.5, phase_deg: 90,
            sense: cw, offset_t: [0, 0.001, 0], basis_u: [1, 0, 0], basis_v: [0, 0, 1]}
  - {duration_s: 1, field: {kind: off}}
  - duration_s: 3
    field: {kind: oscillating, axis: [0, 0, 1], amplitude_t: 0.01, frequency_hz: 2,
            phase_deg: -180}
  - {duration_s: 4, field: {kind: constant, vector_t: [0, 0.002, 0]}}
"
            )
        );
    }

    #[test]
    fn malformed_structure_names_the_ros_field() {
        let msg = FieldCommand {
            field: FieldStep {
                kind: 7,
                ..FieldStep::default()
            },
            ..FieldCommand::default()
        };
        assert_eq!(
            field_command(&msg, WORLD).unwrap_err().to_string(),
            "FieldCommand.field.kind = 7: must be one of OFF=0, CONSTANT=1, ROTATING=2, \
             OSCILLATING=3"
        );
        let msg = FieldCommand {
            program: vec![
                FieldStep {
                    duration_s: 1.0,
                    ..rotating_step()
                },
                FieldStep {
                    sense: 0,
                    ..rotating_step()
                },
                FieldStep {
                    kind: 4,
                    ..FieldStep::default()
                },
            ],
            ..FieldCommand::default()
        };
        let err = field_command(&msg, WORLD).unwrap_err();
        assert_eq!(err.0.len(), 2, "{err}");
        assert_eq!(err.0[0].field, "FieldCommand.program[1].sense");
        assert_eq!(err.0[1].field, "FieldCommand.program[2].kind");
        // Sense matters only for a rotating field.
        let msg = FieldCommand {
            field: FieldStep {
                kind: FieldStep::OSCILLATING,
                axis: [1.0, 0.0, 0.0].into(),
                sense: 0,
                ..FieldStep::default()
            },
            ..FieldCommand::default()
        };
        validated(field_command(&msg, WORLD));
    }

    #[test]
    fn ranges_and_non_finite_values_are_left_to_the_scene_validation() {
        let msg = FieldCommand {
            field: FieldStep {
                amplitude_t: f64::NAN,
                frequency_hz: 5000.0,
                ..rotating_step()
            },
            ..FieldCommand::default()
        };
        let mut command = field_command(&msg, WORLD).expect("structurally fine");
        let violations = command.validate().unwrap_err();
        let keys: Vec<&str> = violations.iter().map(|v| v.key.as_str()).collect();
        assert_eq!(keys, ["field.amplitude_t", "field.frequency_hz"]);
        // A zero basis (an unset message) is rejected by validation too, with its key.
        let msg = FieldCommand {
            field: FieldStep {
                basis_u: Vector3::default(),
                ..rotating_step()
            },
            ..FieldCommand::default()
        };
        let violations = field_command(&msg, WORLD).unwrap().validate().unwrap_err();
        assert_eq!(violations[0].key, "field.basis_u");
    }

    #[test]
    fn phase_wraps_into_the_scene_range() {
        let msg = FieldCommand {
            field: FieldStep {
                phase_rad: 2.5 * TAU + 0.25,
                ..rotating_step()
            },
            ..FieldCommand::default()
        };
        let FieldSpec::Rotating(r) = validated(field_command(&msg, WORLD)) else {
            panic!("not rotating")
        };
        assert!((r.phase_deg - 0.5 * 360.0 - 0.25f64.to_degrees()).abs() < 1e-9);
    }

    #[test]
    fn magnetic_field_becomes_a_constant_field() {
        let msg = MagneticField {
            magnetic_field: [0.0, 0.003, 0.0].into(),
            ..MagneticField::default()
        };
        let mut c = magnetic_field_command(&msg, WORLD).unwrap();
        c.validate().unwrap();
        assert_eq!(
            c,
            Command::Field(spec("{kind: constant, vector_t: [0, 0.003, 0]}"))
        );
    }

    #[test]
    fn light_command_sets_direction_spot_and_intensity() {
        let msg = LightCommand {
            source: "bottom".into(),
            intensity_w_per_m2: 960.0,
            has_direction: true,
            direction: [0.0, 0.0, 2.0].into(),
            has_spot: true,
            spot_center_x_m: 0.001,
            spot_center_y_m: -0.002,
            spot_radius_m: 0.003,
            ..LightCommand::default()
        };
        let mut c = light_command(&msg, WORLD, Some([1.0, 0.0, 0.0])).unwrap();
        c.validate().unwrap();
        let Command::Light(light) = c else {
            panic!("not a light")
        };
        assert_eq!(light.name, "bottom");
        assert_eq!(light.direction, [0.0, 0.0, 1.0]);
        assert_eq!(light.intensity_w_per_m2(), 960.0);
        assert_eq!(
            light.spot,
            Some(Spot {
                center_m: [0.001, -0.002],
                radius_m: 0.003
            })
        );

        // Without a direction the source keeps the one the caller knows; without a spot
        // it lights everything.
        let keep = LightCommand {
            has_direction: false,
            has_spot: false,
            ..msg.clone()
        };
        let Command::Light(light) = light_command(&keep, WORLD, Some([0.0, -1.0, 0.0])).unwrap()
        else {
            panic!("not a light")
        };
        assert_eq!((light.direction, light.spot), ([0.0, -1.0, 0.0], None));
        assert_eq!(
            light_command(&keep, WORLD, None).unwrap_err().0[0].field,
            "LightCommand.has_direction"
        );

        // Out-of-range values are the scene validation's to report.
        let bad = LightCommand {
            intensity_w_per_m2: -1.0,
            spot_radius_m: 0.0,
            ..msg
        };
        let violations = light_command(&bad, WORLD, None)
            .unwrap()
            .validate()
            .unwrap_err();
        let keys: Vec<&str> = violations.iter().map(|v| v.key.as_str()).collect();
        assert_eq!(keys, ["light.intensity_w_per_m2", "light.spot.radius_m"]);
    }

    /// A command's vectors are taken in the world frame as they are, so a frame_id other
    /// than the world frame (or unset) makes it malformed, with the field named; the
    /// world frame and "" are accepted alike.
    #[test]
    fn commands_in_another_frame_are_malformed() {
        let header = |frame_id: &str| Header {
            frame_id: frame_id.into(),
            ..Header::default()
        };
        let light = |frame_id: &str| LightCommand {
            header: header(frame_id),
            source: "bottom".into(),
            has_direction: true,
            direction: [0.0, 0.0, 1.0].into(),
            ..LightCommand::default()
        };
        let field = |frame_id: &str| FieldCommand {
            header: header(frame_id),
            field: rotating_step(),
            ..FieldCommand::default()
        };
        let raw = |frame_id: &str| MagneticField {
            header: header(frame_id),
            magnetic_field: [0.0, 0.0, 0.01].into(),
            ..MagneticField::default()
        };
        for ok in ["", WORLD] {
            assert!(light_command(&light(ok), WORLD, None).is_ok(), "{ok:?}");
            assert!(field_command(&field(ok), WORLD).is_ok(), "{ok:?}");
            assert!(magnetic_field_command(&raw(ok), WORLD).is_ok(), "{ok:?}");
        }
        let rule = r#"must be "" or "world": the node takes command vectors in its world frame and transforms none"#;
        assert_eq!(
            light_command(&light("odom"), WORLD, None)
                .unwrap_err()
                .to_string(),
            format!(r#"LightCommand.header.frame_id = "odom": {rule}"#)
        );
        assert_eq!(
            field_command(&field("walker/base_link"), WORLD)
                .unwrap_err()
                .to_string(),
            format!(r#"FieldCommand.header.frame_id = "walker/base_link": {rule}"#)
        );
        // tf2 frame ids carry no leading slash: "/world" is another name.
        assert_eq!(
            magnetic_field_command(&raw("/world"), WORLD)
                .unwrap_err()
                .to_string(),
            format!(r#"MagneticField.header.frame_id = "/world": {rule}"#)
        );
        // Every problem at once: the frame and the direction a new source lacks.
        let both = LightCommand {
            has_direction: false,
            ..light("map")
        };
        let fields: Vec<String> = light_command(&both, WORLD, None)
            .unwrap_err()
            .0
            .into_iter()
            .map(|m| m.field)
            .collect();
        assert_eq!(
            fields,
            ["LightCommand.header.frame_id", "LightCommand.has_direction"]
        );
        // The world frame is the caller's: another node's "odom" world accepts "odom".
        assert!(field_command(&field("odom"), "odom").is_ok());
    }
}
