//! Scene → runnable parts: body and placement, light sources, field program.

use crate::model::body::{Attachment, Body, Placement, Sheet, WalkerGeometry};
use crate::model::collision::Obstacle;
use crate::model::eigenstrain::RestShapeState;
use crate::model::field::FieldProgram;
use crate::model::fluid::{Bubble, FluidLoads};
use crate::model::integrator::Scheme;
use crate::model::light::{LightSource, Spot};
use crate::model::material::Material;
use crate::scene::{
    Clamp, Environment, FieldSpec, Floor, Integrator, Light, M3_PER_MICROLITRE, Magnetization,
    Robot,
};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};

/// The rod network of a robot.
pub fn body(robot: &Robot, material: &Material) -> Body {
    match robot {
        Robot::Strip(s) => {
            let mut body = Body::strip(
                material,
                Sheet {
                    thickness_m: s.thickness_m,
                    wire_angle_rad: s.wire_angle_deg.to_radians(),
                },
                s.length_m,
                s.width_m,
                s.segments as usize,
                s.clamp == Clamp::Root,
            );
            if s.magnetization == Magnetization::Mirrored {
                body.mirror_strip_magnetization();
            }
            body.scale_second_half_moduli(s.second_half_modulus_factor);
            body
        }
        Robot::Walker(w) => Body::walker(
            material,
            Sheet {
                thickness_m: w.thickness_m,
                wire_angle_rad: w.wire_angle_deg.to_radians(),
            },
            &WalkerGeometry {
                hub_length_m: w.hub_length_m,
                hub_width_m: w.hub_width_m,
                leg_length_m: w.leg_length_m,
                arm_length_m: w.arm_length_m,
                limb_width_m: w.limb_width_m,
                segments_per_limb: w.segments_per_limb as usize,
            },
        ),
    }
}

/// Initial placement of `body` in its rest shape `rest`, and its clamps moved with it.
///
/// A clamped strip is placed by its root. A free body is placed by its mass centroid at
/// `position_m`; on a floor the placement is in the floor's frame and `position_m[2]`
/// is the clearance of the body's lowest corner above the surface.
pub fn place(
    robot: &Robot,
    body: &mut Body,
    rest: &[RestShapeState],
    floor: Option<&Floor>,
) -> Placement {
    let (position_m, heading_deg, clamped) = match robot {
        Robot::Strip(s) => (s.position_m, s.heading_deg, s.clamp == Clamp::Root),
        Robot::Walker(w) => (w.position_m, w.heading_deg, false),
    };
    let mut placement = body.rest_placement(rest);
    if !clamped && matches!(robot, Robot::Strip(_)) {
        level_chord(body, rest, &mut placement);
    }
    if !clamped {
        let centroid = body.mass_weighted_mean(&placement.position_m);
        let lowest = body
            .corners_m(&placement, rest)
            .iter()
            .map(|c| c.z)
            .fold(f64::INFINITY, f64::min);
        let z0 = if floor.is_some() { lowest } else { centroid.z };
        let shift = Vector3::new(centroid.x, centroid.y, z0);
        placement.position_m.iter_mut().for_each(|x| *x -= shift);
    }
    let pose = pose(position_m, heading_deg);
    let pose = match floor {
        Some(f) => floor_frame(f) * pose,
        None => pose,
    };
    for (x, q) in placement
        .position_m
        .iter_mut()
        .zip(placement.orientation.iter_mut())
    {
        // `pose * vector` would only rotate: positions are points.
        *x = pose.transform_point(&Point3::from(*x)).coords;
        *q = pose.rotation * *q;
    }
    for joint in &mut body.joints {
        if let Attachment::World { position_m, frame } = &mut joint.parent {
            *position_m = pose.transform_point(&Point3::from(*position_m)).coords;
            *frame = pose.rotation * *frame;
        }
    }
    placement
}

/// Turn a free strip's rest placement so that the chord from its root end to its tip
/// end lies along +x: a symmetric bend then sits level, as a free symmetric strip does.
/// Built from the root piece, the placement would keep that piece flat and tilt the rest
/// of the strip, so that light strikes the two halves differently during pre-exposure
/// (a one-sided bend), and by half a piece's turn more at each coarser resolution (an
/// O(1/N) error in the rest shape).
fn level_chord(body: &Body, rest: &[RestShapeState], placement: &mut Placement) {
    let Some(strip) = body.limbs.first() else {
        return;
    };
    let (Some(&first), Some(&last)) = (strip.segments.first(), strip.segments.last()) else {
        return;
    };
    let end = |i: usize, sign: f64| {
        let half = 0.5 * body.segments[i].current_length_m(&rest[i]);
        placement.position_m[i] + placement.orientation[i] * Vector3::new(sign * half, 0.0, 0.0)
    };
    let chord = end(last, 1.0) - end(first, -1.0);
    let Some(turn) = UnitQuaternion::rotation_between(&chord, &Vector3::x()) else {
        return;
    };
    for (x, q) in placement
        .position_m
        .iter_mut()
        .zip(placement.orientation.iter_mut())
    {
        *x = turn * *x;
        *q = turn * *q;
    }
}

fn pose(position_m: [f64; 3], heading_deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(position_m)),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading_deg.to_radians()),
    )
}

/// The floor's frame: origin on the surface at x = y = 0, z along its normal.
fn floor_frame(floor: &Floor) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, floor.height_m),
        // Rotating by −incline about y tilts the normal to (−sin a, 0, cos a): the
        // surface rises along +x.
        UnitQuaternion::from_axis_angle(&Vector3::y_axis(), -floor.incline_deg.to_radians()),
    )
}

/// Static obstacles of the environment: the floor plane, then every box.
pub fn obstacles(env: &Environment) -> Vec<Obstacle> {
    let floor = env.floor.iter().map(|f| {
        let frame = floor_frame(f);
        Obstacle::Plane {
            point_m: frame.translation.vector,
            normal: frame.rotation * Vector3::z(),
            friction: f.friction,
        }
    });
    let boxes = env.obstacles.iter().map(|b| Obstacle::Box {
        center_m: Vector3::from(b.center_m),
        half_extents_m: 0.5 * Vector3::from(b.size_m),
        orientation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), b.yaw_deg.to_radians()),
        friction: b.friction,
    });
    floor.chain(boxes).collect()
}

/// The mechanics step's time discretisation.
pub fn scheme(integrator: Integrator) -> Scheme {
    match integrator {
        Integrator::BackwardEuler => Scheme::BackwardEuler,
        Integrator::Auto | Integrator::Bdf2 => Scheme::Bdf2,
    }
}

/// Runtime light source of a scene light.
pub fn light_source(light: &Light) -> LightSource {
    LightSource {
        name: light.name.clone(),
        direction: Vector3::from(light.direction),
        intensity_w_per_m2: light.intensity_w_per_m2(),
        spot: light.spot.as_ref().map(|s| Spot {
            center_m: s.center_m,
            radius_m: s.radius_m,
        }),
        start_s: light.start_s,
        stop_s: light.stop_s.unwrap_or(f64::INFINITY),
    }
}

/// Runtime field program of a scene field.
pub fn field_program(spec: &FieldSpec) -> FieldProgram {
    match spec {
        FieldSpec::Off => FieldProgram::Off,
        FieldSpec::Constant(c) => FieldProgram::Constant(Vector3::from(c.vector_t)),
        FieldSpec::Rotating(r) => {
            let (u, v) = r.basis();
            FieldProgram::Rotating {
                amplitude_t: r.amplitude_t,
                frequency_hz: r.frequency_hz,
                phase_rad: r.phase_deg.to_radians(),
                u: Vector3::from(u),
                v: r.sense.sign() * Vector3::from(v),
                offset_t: Vector3::from(r.offset_t),
            }
        }
        FieldSpec::Oscillating(o) => FieldProgram::Oscillating {
            amplitude_t: o.amplitude_t,
            frequency_hz: o.frequency_hz,
            phase_rad: o.phase_deg.to_radians(),
            axis: Vector3::from(o.axis),
            offset_t: Vector3::from(o.offset_t),
        },
        FieldSpec::Program(p) => FieldProgram::Piecewise {
            steps: p
                .steps
                .iter()
                .map(|s| (s.duration_s, field_program(&s.field)))
                .collect(),
            repeat: p.repeat,
        },
    }
}

/// Fluid loads of the scene's medium and bubble for `body` at the piece lengths
/// `length_m` (m), or `None` when dry.
pub fn fluid_loads(
    environment: &Environment,
    robot: &Robot,
    body: &Body,
    length_m: &[f64],
) -> Option<FluidLoads> {
    let medium = environment.medium.resolve()?;
    let bubble = environment.bubble.as_ref().map(|b| {
        // Default: the top of the body's middle — a walker's hub centre, a strip's
        // midpoint (for an even count the root end of piece n/2, a joint).
        let top = 0.5 * robot.thickness_m();
        let (centre, default_offset) = match robot {
            Robot::Strip(s) if s.segments % 2 == 0 => {
                let half_piece = 0.5 * s.length_m / f64::from(s.segments);
                (s.segments / 2, [-half_piece, 0.0, top])
            }
            Robot::Strip(s) => (s.segments / 2, [0.0, 0.0, top]),
            Robot::Walker(_) => (0, [0.0, 0.0, top]),
        };
        let default_offset = if b.segment.is_some() {
            [0.0, 0.0, top]
        } else {
            default_offset
        };
        Bubble::new(
            &medium,
            b.volume_ul * M3_PER_MICROLITRE,
            b.segment.unwrap_or(centre) as usize,
            Vector3::from(b.offset_m.unwrap_or(default_offset)),
        )
    });
    Some(FluidLoads::new(medium, bubble, body, length_m))
}
