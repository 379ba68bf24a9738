//! Scene → runnable parts: body and placement, light sources, field program.

use crate::model::body::{Attachment, Body, Placement, Sheet, WalkerGeometry};
use crate::model::field::FieldProgram;
use crate::model::fluid::{Bubble, FluidLoads};
use crate::model::light::{LightSource, Spot};
use crate::model::material::Material;
use crate::scene::{Clamp, Environment, FieldSpec, Light, M3_PER_MICROLITRE, Robot};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// Body and its initial flat placement in the world.
pub fn body_and_placement(robot: &Robot, material: &Material) -> (Body, Placement) {
    let (mut body, mut placement, pose) = match robot {
        Robot::Strip(s) => {
            let sheet = Sheet {
                thickness_m: s.thickness_m,
                wire_angle_rad: s.wire_angle_deg.to_radians(),
            };
            let clamped = s.clamp == Clamp::Root;
            let body = Body::strip(
                material,
                sheet,
                s.length_m,
                s.width_m,
                s.segments as usize,
                clamped,
            );
            let mut placement = body.strip_placement();
            if !clamped {
                // A free strip is placed by its centre.
                placement
                    .position_m
                    .iter_mut()
                    .for_each(|p| p.x -= 0.5 * s.length_m);
            }
            (body, placement, pose(s.position_m, s.heading_deg))
        }
        Robot::Walker(w) => {
            let sheet = Sheet {
                thickness_m: w.thickness_m,
                wire_angle_rad: w.wire_angle_deg.to_radians(),
            };
            let geometry = WalkerGeometry {
                hub_length_m: w.hub_length_m,
                hub_width_m: w.hub_width_m,
                leg_length_m: w.leg_length_m,
                arm_length_m: w.arm_length_m,
                limb_width_m: w.limb_width_m,
                segments_per_limb: w.segments_per_limb as usize,
            };
            let body = Body::walker(material, sheet, &geometry);
            let placement = body.tree_placement();
            (body, placement, pose(w.position_m, w.heading_deg))
        }
    };
    for (x, q) in placement
        .position_m
        .iter_mut()
        .zip(placement.orientation.iter_mut())
    {
        *x = pose * *x;
        *q = pose.rotation * *q;
    }
    for joint in &mut body.joints {
        if let Attachment::World { position_m, frame } = &mut joint.parent {
            *position_m = pose * *position_m;
            *frame = pose.rotation * *frame;
        }
    }
    (body, placement)
}

fn pose(position_m: [f64; 3], heading_deg: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(Vector3::from(position_m)),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), heading_deg.to_radians()),
    )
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
        let centre = match robot {
            Robot::Strip(s) => s.segments / 2,
            Robot::Walker(_) => 0,
        };
        let top = [0.0, 0.0, 0.5 * robot.thickness_m()];
        Bubble::new(
            &medium,
            b.volume_ul * M3_PER_MICROLITRE,
            b.segment.unwrap_or(centre) as usize,
            Vector3::from(b.offset_m.unwrap_or(top)),
        )
    });
    Some(FluidLoads::new(medium, bubble, body, length_m))
}
