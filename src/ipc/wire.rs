//! Fixed-size `#[repr(C)]` payloads of the gelsim iceoryx2 services, shared by server and
//! clients through this crate, and their conversion to and from [`Command`] and
//! [`Observation`] (exact: every f64 is copied, never recomputed).
//!
//! Capacities are constants; a command or observation that does not fit is refused with
//! the field and the limit. Flags are `u8` (0 = no, anything else = yes) and kinds are
//! `u32` codes, so no byte pattern read from shared memory is undefined behaviour.

use crate::scene::{
    Command, Constant, FieldSpec, Light, Oscillating, Plane, PlaneAsGiven, Program, ProgramStep,
    Rotating, Sense, Spot,
};
use crate::sim::lockstep::Advance;
use crate::sim::observation::{LimbShape, Observation, PieceState};
use iceoryx2::prelude::ZeroCopySend;

/// Bytes of a light or limb name.
pub const NAME_BYTES: usize = 32;
/// Bytes of an error message in a reply.
pub const MESSAGE_BYTES: usize = 1024;
/// Commands in one `step` request.
pub const MAX_COMMANDS: usize = 8;
/// Steps of a field program.
pub const MAX_PROGRAM_STEPS: usize = 16;
/// Limbs in an observation.
pub const MAX_LIMBS: usize = 8;
/// Pieces (segments) in an observation; `gelsim serve` refuses larger robots.
pub const MAX_PIECES: usize = 256;

/// A value that does not fit the wire form, or a wire value that is not a valid one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{field} = {value}: {problem}")]
pub struct WireError {
    /// Path of the field, e.g. `commands[1].field.steps`.
    pub field: String,
    /// The offending value.
    pub value: String,
    /// What is allowed.
    pub problem: String,
}

fn wire_error(field: &str, value: impl ToString, problem: impl Into<String>) -> WireError {
    WireError {
        field: field.to_string(),
        value: value.to_string(),
        problem: problem.into(),
    }
}

/// UTF-8 text of at most `N` bytes.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Text<const N: usize> {
    len: u32,
    bytes: [u8; N],
}

// SAFETY: plain old data (an integer and a byte array), no pointers, `#[repr(C)]`.
unsafe impl<const N: usize> ZeroCopySend for Text<N> {}

impl<const N: usize> Default for Text<N> {
    fn default() -> Self {
        Text {
            len: 0,
            bytes: [0; N],
        }
    }
}

impl<const N: usize> Text<N> {
    /// `s`, or an error naming `field` if it is longer than `N` bytes.
    pub fn new(s: &str, field: &str) -> Result<Self, WireError> {
        if s.len() > N {
            return Err(wire_error(
                field,
                format!("{s:?}"),
                format!("{} bytes; at most {N} fit the wire", s.len()),
            ));
        }
        Ok(Self::truncated(s))
    }

    /// `s`, cut at a character boundary to at most `N` bytes.
    pub fn truncated(s: &str) -> Self {
        let mut end = s.len().min(N);
        while !s.is_char_boundary(end) {
            end -= 1;
        }
        let mut text = Self::default();
        text.bytes[..end].copy_from_slice(&s.as_bytes()[..end]);
        text.len = end as u32;
        text
    }

    /// The text, or an error naming `field` if the bytes are not valid UTF-8 of at most `N`.
    pub fn to_str(&self, field: &str) -> Result<&str, WireError> {
        let bytes = self
            .bytes
            .get(..self.len as usize)
            .ok_or_else(|| wire_error(field, self.len, format!("length must be <= {N}")))?;
        std::str::from_utf8(bytes)
            .map_err(|e| wire_error(field, format!("{bytes:?}"), format!("not UTF-8: {e}")))
    }
}

/// A light or limb name.
pub type Name = Text<NAME_BYTES>;
/// An error message.
pub type Message = Text<MESSAGE_BYTES>;

fn flag(b: bool) -> u8 {
    u8::from(b)
}

fn option<T: Copy>(has: u8, value: T) -> Option<T> {
    (has != 0).then_some(value)
}

/// `count` checked against `capacity` for field `field`.
fn count(field: &str, count: u32, capacity: usize) -> Result<usize, WireError> {
    let n = count as usize;
    if n > capacity {
        Err(wire_error(field, n, format!("at most {capacity}")))
    } else {
        Ok(n)
    }
}

/// `items` (more than `capacity` is an error naming `field`) into a fixed array.
fn fill<T, W: Copy + Default, const N: usize>(
    field: &str,
    items: &[T],
    mut convert: impl FnMut(usize, &T) -> Result<W, WireError>,
) -> Result<(u32, [W; N]), WireError> {
    if items.len() > N {
        return Err(wire_error(
            field,
            format!("{} entries", items.len()),
            format!("at most {N} fit the wire"),
        ));
    }
    let mut out = [W::default(); N];
    for (i, item) in items.iter().enumerate() {
        out[i] = convert(i, item)?;
    }
    Ok((items.len() as u32, out))
}

/// No field.
pub const FIELD_OFF: u32 = 0;
/// A constant field (`vector_t`).
pub const FIELD_CONSTANT: u32 = 1;
/// A rotating field.
pub const FIELD_ROTATING: u32 = 2;
/// An oscillating field.
pub const FIELD_OSCILLATING: u32 = 3;

/// One field that is not a program ([`FieldSpec`] without `Program`); units as there.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
pub struct WireField {
    /// `FIELD_OFF`, `FIELD_CONSTANT`, `FIELD_ROTATING` or `FIELD_OSCILLATING`.
    pub kind: u32,
    /// Rotating: 0 ccw, 1 cw.
    pub sense: u32,
    /// Rotating: 0 none (basis given), 1 xy, 2 yz, 3 zx.
    pub plane: u32,
    /// Rotating: `basis_u` given.
    pub has_basis_u: u8,
    /// Rotating: `basis_v` given.
    pub has_basis_v: u8,
    /// Constant: B, T.
    pub vector_t: [f64; 3],
    /// Rotating, oscillating: amplitude, T.
    pub amplitude_t: f64,
    /// Rotating, oscillating: frequency, Hz.
    pub frequency_hz: f64,
    /// Rotating, oscillating: phase at the start, degrees.
    pub phase_deg: f64,
    /// Rotating, oscillating: constant bias, T.
    pub offset_t: [f64; 3],
    /// Oscillating: direction.
    pub axis: [f64; 3],
    /// Rotating: direction of B at phase 0.
    pub basis_u: [f64; 3],
    /// Rotating: second in-plane direction.
    pub basis_v: [f64; 3],
}

impl WireField {
    fn from_spec(spec: &FieldSpec, field: &str) -> Result<Self, WireError> {
        let mut w = WireField::default();
        match spec {
            FieldSpec::Off => w.kind = FIELD_OFF,
            FieldSpec::Constant(c) => {
                w.kind = FIELD_CONSTANT;
                w.vector_t = c.vector_t;
            }
            FieldSpec::Rotating(r) => {
                let given = r.plane_as_given();
                w.kind = FIELD_ROTATING;
                w.amplitude_t = r.amplitude_t;
                w.frequency_hz = r.frequency_hz;
                w.phase_deg = r.phase_deg;
                w.sense = match r.sense {
                    Sense::Ccw => 0,
                    Sense::Cw => 1,
                };
                w.offset_t = r.offset_t;
                w.plane = match given.plane {
                    None => 0,
                    Some(Plane::Xy) => 1,
                    Some(Plane::Yz) => 2,
                    Some(Plane::Zx) => 3,
                };
                w.has_basis_u = flag(given.basis_u.is_some());
                w.basis_u = given.basis_u.unwrap_or_default();
                w.has_basis_v = flag(given.basis_v.is_some());
                w.basis_v = given.basis_v.unwrap_or_default();
            }
            FieldSpec::Oscillating(o) => {
                w.kind = FIELD_OSCILLATING;
                w.axis = o.axis;
                w.amplitude_t = o.amplitude_t;
                w.frequency_hz = o.frequency_hz;
                w.phase_deg = o.phase_deg;
                w.offset_t = o.offset_t;
            }
            FieldSpec::Program(_) => {
                return Err(wire_error(
                    &format!("{field}.kind"),
                    "program",
                    "a program step must not itself be a program",
                ));
            }
        }
        Ok(w)
    }

    fn decode(&self, field: &str) -> Result<FieldSpec, WireError> {
        Ok(match self.kind {
            FIELD_OFF => FieldSpec::Off,
            FIELD_CONSTANT => FieldSpec::Constant(Constant {
                vector_t: self.vector_t,
            }),
            FIELD_ROTATING => {
                let sense = match self.sense {
                    0 => Sense::Ccw,
                    1 => Sense::Cw,
                    other => {
                        return Err(wire_error(
                            &format!("{field}.sense"),
                            other,
                            "must be 0 (ccw) or 1 (cw)",
                        ));
                    }
                };
                let plane = match self.plane {
                    0 => None,
                    1 => Some(Plane::Xy),
                    2 => Some(Plane::Yz),
                    3 => Some(Plane::Zx),
                    other => {
                        return Err(wire_error(
                            &format!("{field}.plane"),
                            other,
                            "must be 0 (none), 1 (xy), 2 (yz) or 3 (zx)",
                        ));
                    }
                };
                FieldSpec::Rotating(Rotating::new(
                    self.amplitude_t,
                    self.frequency_hz,
                    self.phase_deg,
                    sense,
                    self.offset_t,
                    PlaneAsGiven {
                        plane,
                        basis_u: option(self.has_basis_u, self.basis_u),
                        basis_v: option(self.has_basis_v, self.basis_v),
                    },
                ))
            }
            FIELD_OSCILLATING => FieldSpec::Oscillating(Oscillating {
                axis: self.axis,
                amplitude_t: self.amplitude_t,
                frequency_hz: self.frequency_hz,
                phase_deg: self.phase_deg,
                offset_t: self.offset_t,
            }),
            other => {
                return Err(wire_error(
                    &format!("{field}.kind"),
                    other,
                    "must be 0 (off), 1 (constant), 2 (rotating) or 3 (oscillating)",
                ));
            }
        })
    }
}

/// One step of a field program.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
pub struct WireProgramStep {
    /// How long the step lasts, s.
    pub duration_s: f64,
    /// The field during the step.
    pub field: WireField,
}

/// A [`FieldSpec`]: one field (`program` = 0, in `steps[0].field`) or a program of
/// `n_steps` steps.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
pub struct WireFieldSpec {
    /// 0: a single field; otherwise a program.
    pub program: u8,
    /// Program: start again after the last step.
    pub repeat: u8,
    /// Program: steps used.
    pub n_steps: u32,
    /// The steps (a single field in `steps[0].field`).
    pub steps: [WireProgramStep; MAX_PROGRAM_STEPS],
}

impl WireFieldSpec {
    fn from_spec(spec: &FieldSpec, field: &str) -> Result<Self, WireError> {
        let mut w = WireFieldSpec::default();
        match spec {
            FieldSpec::Program(p) => {
                let path = format!("{field}.steps");
                (w.n_steps, w.steps) = fill(&path, &p.steps, |i, s: &ProgramStep| {
                    Ok(WireProgramStep {
                        duration_s: s.duration_s,
                        field: WireField::from_spec(&s.field, &format!("{path}[{i}].field"))?,
                    })
                })?;
                w.program = 1;
                w.repeat = flag(p.repeat);
            }
            single => w.steps[0].field = WireField::from_spec(single, field)?,
        }
        Ok(w)
    }

    fn decode(&self, field: &str) -> Result<FieldSpec, WireError> {
        if self.program == 0 {
            return self.steps[0].field.decode(field);
        }
        let path = format!("{field}.steps");
        let n = count(&format!("{path}.len"), self.n_steps, MAX_PROGRAM_STEPS)?;
        let steps = self.steps[..n]
            .iter()
            .enumerate()
            .map(|(i, s)| {
                Ok(ProgramStep {
                    duration_s: s.duration_s,
                    field: s.field.decode(&format!("{path}[{i}].field"))?,
                })
            })
            .collect::<Result<_, WireError>>()?;
        Ok(FieldSpec::Program(Program {
            steps,
            repeat: self.repeat != 0,
        }))
    }
}

/// A [`Light`] as given (validation happens in the simulation); units as there.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
pub struct WireLight {
    /// Source name.
    pub name: Name,
    /// `intensity_w_per_m2` given.
    pub has_intensity_w_per_m2: u8,
    /// `intensity_mw_per_cm2` given.
    pub has_intensity_mw_per_cm2: u8,
    /// `spot` given.
    pub has_spot: u8,
    /// `stop_s` given.
    pub has_stop: u8,
    /// Propagation direction.
    pub direction: [f64; 3],
    /// Intensity, W/m².
    pub intensity_w_per_m2: f64,
    /// Intensity, mW/cm².
    pub intensity_mw_per_cm2: f64,
    /// Spot centre (x, y), m.
    pub spot_center_m: [f64; 2],
    /// Spot radius, m.
    pub spot_radius_m: f64,
    /// Switch-on time, s.
    pub start_s: f64,
    /// Switch-off time, s.
    pub stop_s: f64,
}

impl WireLight {
    fn from_light(light: &Light, field: &str) -> Result<Self, WireError> {
        let (w, mw) = light.intensity_as_given();
        Ok(WireLight {
            name: Name::new(&light.name, &format!("{field}.name"))?,
            has_intensity_w_per_m2: flag(w.is_some()),
            has_intensity_mw_per_cm2: flag(mw.is_some()),
            has_spot: flag(light.spot.is_some()),
            has_stop: flag(light.stop_s.is_some()),
            direction: light.direction,
            intensity_w_per_m2: w.unwrap_or_default(),
            intensity_mw_per_cm2: mw.unwrap_or_default(),
            spot_center_m: light.spot.as_ref().map_or([0.0; 2], |s| s.center_m),
            spot_radius_m: light.spot.as_ref().map_or(0.0, |s| s.radius_m),
            start_s: light.start_s,
            stop_s: light.stop_s.unwrap_or_default(),
        })
    }

    fn decode(&self, field: &str) -> Result<Light, WireError> {
        let spot = option(self.has_spot, ()).map(|()| Spot {
            center_m: self.spot_center_m,
            radius_m: self.spot_radius_m,
        });
        let mut light = Light::new(
            self.name.to_str(&format!("{field}.name"))?,
            self.direction,
            0.0,
            spot,
        )
        .with_intensity_as_given(
            option(self.has_intensity_w_per_m2, self.intensity_w_per_m2),
            option(self.has_intensity_mw_per_cm2, self.intensity_mw_per_cm2),
        );
        light.start_s = self.start_s;
        light.stop_s = option(self.has_stop, self.stop_s);
        Ok(light)
    }
}

/// A light command.
pub const COMMAND_LIGHT: u32 = 0;
/// A field command.
pub const COMMAND_FIELD: u32 = 1;

/// A [`Command`]: `light` or `field`, by `kind`.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
pub struct WireCommand {
    /// `COMMAND_LIGHT` or `COMMAND_FIELD`.
    pub kind: u32,
    /// The light (`COMMAND_LIGHT`).
    pub light: WireLight,
    /// The field (`COMMAND_FIELD`).
    pub field: WireFieldSpec,
}

impl WireCommand {
    fn from_command(command: &Command, field: &str) -> Result<Self, WireError> {
        let mut w = WireCommand::default();
        match command {
            Command::Light(light) => {
                w.kind = COMMAND_LIGHT;
                w.light = WireLight::from_light(light, &format!("{field}.light"))?;
            }
            Command::Field(spec) => {
                w.kind = COMMAND_FIELD;
                w.field = WireFieldSpec::from_spec(spec, &format!("{field}.field"))?;
            }
        }
        Ok(w)
    }

    fn decode(&self, field: &str) -> Result<Command, WireError> {
        match self.kind {
            COMMAND_LIGHT => Ok(Command::Light(
                self.light.decode(&format!("{field}.light"))?,
            )),
            COMMAND_FIELD => Ok(Command::Field(
                self.field.decode(&format!("{field}.field"))?,
            )),
            other => Err(wire_error(
                &format!("{field}.kind"),
                other,
                "must be 0 (light) or 1 (field)",
            )),
        }
    }
}

/// Advance by a number of mechanics steps (`steps`).
pub const ADVANCE_STEPS: u32 = 0;
/// Advance by sim time (`duration_s`).
pub const ADVANCE_DURATION: u32 = 1;

/// Request of the `step` service: apply the commands, then advance.
#[repr(C)]
#[derive(Debug, Clone, Copy, ZeroCopySend)]
#[type_name("gelsim::ipc::StepRequest.v1")]
pub struct StepRequest {
    /// Chosen by the client, echoed in the reply.
    pub call_id: u64,
    /// `ADVANCE_STEPS` or `ADVANCE_DURATION`.
    pub advance: u32,
    /// Mechanics steps (`ADVANCE_STEPS`).
    pub steps: u32,
    /// Sim time, s (`ADVANCE_DURATION`).
    pub duration_s: f64,
    /// Commands used.
    pub n_commands: u32,
    /// The commands, applied in order.
    pub commands: [WireCommand; MAX_COMMANDS],
}

impl StepRequest {
    /// The wire form of a lockstep `step` call (`call_id` 0).
    pub fn new(commands: &[Command], advance: Advance) -> Result<Self, WireError> {
        let (n_commands, commands) = fill("commands", commands, |i, c| {
            WireCommand::from_command(c, &format!("commands[{i}]"))
        })?;
        let (advance, steps, duration_s) = match advance {
            Advance::Steps(n) => (ADVANCE_STEPS, n, 0.0),
            Advance::Duration(d_s) => (ADVANCE_DURATION, 0, d_s),
        };
        Ok(StepRequest {
            call_id: 0,
            advance,
            steps,
            duration_s,
            n_commands,
            commands,
        })
    }

    /// The commands and the advance.
    pub fn decode(&self) -> Result<(Vec<Command>, Advance), WireError> {
        let n = count("commands.len", self.n_commands, MAX_COMMANDS)?;
        let commands = self.commands[..n]
            .iter()
            .enumerate()
            .map(|(i, c)| c.decode(&format!("commands[{i}]")))
            .collect::<Result<_, _>>()?;
        let advance = match self.advance {
            ADVANCE_STEPS => Advance::Steps(self.steps),
            ADVANCE_DURATION => Advance::Duration(self.duration_s),
            other => {
                return Err(wire_error(
                    "advance",
                    other,
                    "must be 0 (steps) or 1 (duration_s)",
                ));
            }
        };
        Ok((commands, advance))
    }
}

/// Request of the `reset` service (no parameters).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[type_name("gelsim::ipc::ResetRequest.v1")]
pub struct ResetRequest {
    /// Chosen by the client, echoed in the reply.
    pub call_id: u64,
}

/// Request of the `snapshot` service (no parameters).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[type_name("gelsim::ipc::SnapshotRequest.v1")]
pub struct SnapshotRequest {
    /// Chosen by the client, echoed in the reply.
    pub call_id: u64,
}

/// Request of the `restore` service.
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
#[type_name("gelsim::ipc::RestoreRequest.v1")]
pub struct RestoreRequest {
    /// Chosen by the client, echoed in the reply.
    pub call_id: u64,
    /// Handle from a `snapshot` reply.
    pub handle: u64,
}

/// One limb's shape ([`LimbShape`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
pub struct WireLimb {
    /// Limb name.
    pub name: Name,
    /// Tip position, m.
    pub tip_m: [f64; 3],
    /// Mean bend curvature, 1/m.
    pub bend_curvature_per_m: f64,
}

/// Pose of one piece ([`PieceState`]).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default, ZeroCopySend)]
pub struct WirePiece {
    /// Centre, m.
    pub position_m: [f64; 3],
    /// Orientation [x, y, z, w].
    pub orientation_xyzw: [f64; 4],
}

/// An [`Observation`]; also the payload of the `state` stream. Fields as there.
#[repr(C)]
#[derive(Debug, Clone, Copy, ZeroCopySend)]
#[type_name("gelsim::ipc::WireObservation.v2")]
pub struct WireObservation {
    /// Sim time, s.
    pub time_s: f64,
    /// Centroid, m.
    pub centroid_m: [f64; 3],
    /// Centroid displacement since t = 0, m.
    pub displacement_m: [f64; 3],
    /// Centroid velocity, world frame, m/s.
    pub velocity_m_per_s: [f64; 3],
    /// Base angular velocity, world frame, rad/s.
    pub angular_velocity_rad_per_s: [f64; 3],
    /// Distance travelled in the x–y plane, m.
    pub travelled_m: f64,
    /// Path length of the centroid, m.
    pub path_length_m: f64,
    /// Base orientation [x, y, z, w].
    pub orientation_xyzw: [f64; 4],
    /// Heading, rad.
    pub heading_rad: f64,
    /// Leg span, m.
    pub leg_span_m: f64,
    /// Arm span, m (when `has_arm_span`).
    pub arm_span_m: f64,
    /// Applied field, T.
    pub field_t: [f64; 3],
    /// Mean SP fraction.
    pub mean_sp_fraction: f64,
    /// `arm_span_m` given.
    pub has_arm_span: u8,
    /// Limbs used.
    pub n_limbs: u32,
    /// Pieces used.
    pub n_pieces: u32,
    /// Limb shapes.
    pub limbs: [WireLimb; MAX_LIMBS],
    /// Piece poses.
    pub pieces: [WirePiece; MAX_PIECES],
}

impl WireObservation {
    /// The wire form of `obs`, or which part does not fit.
    pub fn new(obs: &Observation) -> Result<Self, WireError> {
        let (n_limbs, limbs) = fill("limbs", &obs.limbs, |i, l: &LimbShape| {
            Ok(WireLimb {
                name: Name::new(&l.name, &format!("limbs[{i}].name"))?,
                tip_m: l.tip_m,
                bend_curvature_per_m: l.bend_curvature_per_m,
            })
        })?;
        let (n_pieces, pieces) = fill("pieces", &obs.pieces, |_, p: &PieceState| {
            Ok(WirePiece {
                position_m: p.position_m,
                orientation_xyzw: p.orientation_xyzw,
            })
        })?;
        Ok(WireObservation {
            time_s: obs.time_s,
            centroid_m: obs.centroid_m,
            displacement_m: obs.displacement_m,
            velocity_m_per_s: obs.velocity_m_per_s,
            angular_velocity_rad_per_s: obs.angular_velocity_rad_per_s,
            travelled_m: obs.travelled_m,
            path_length_m: obs.path_length_m,
            orientation_xyzw: obs.orientation_xyzw,
            heading_rad: obs.heading_rad,
            leg_span_m: obs.leg_span_m,
            arm_span_m: obs.arm_span_m.unwrap_or_default(),
            field_t: obs.field_t,
            mean_sp_fraction: obs.mean_sp_fraction,
            has_arm_span: flag(obs.arm_span_m.is_some()),
            n_limbs,
            n_pieces,
            limbs,
            pieces,
        })
    }

    /// The observation.
    pub fn decode(&self) -> Result<Observation, WireError> {
        let n_limbs = count("limbs.len", self.n_limbs, MAX_LIMBS)?;
        let n_pieces = count("pieces.len", self.n_pieces, MAX_PIECES)?;
        let limbs = self.limbs[..n_limbs]
            .iter()
            .enumerate()
            .map(|(i, l)| {
                Ok(LimbShape {
                    name: l.name.to_str(&format!("limbs[{i}].name"))?.to_string(),
                    tip_m: l.tip_m,
                    bend_curvature_per_m: l.bend_curvature_per_m,
                })
            })
            .collect::<Result<_, WireError>>()?;
        Ok(Observation {
            time_s: self.time_s,
            centroid_m: self.centroid_m,
            displacement_m: self.displacement_m,
            velocity_m_per_s: self.velocity_m_per_s,
            angular_velocity_rad_per_s: self.angular_velocity_rad_per_s,
            travelled_m: self.travelled_m,
            path_length_m: self.path_length_m,
            orientation_xyzw: self.orientation_xyzw,
            heading_rad: self.heading_rad,
            leg_span_m: self.leg_span_m,
            arm_span_m: option(self.has_arm_span, self.arm_span_m),
            limbs,
            field_t: self.field_t,
            mean_sp_fraction: self.mean_sp_fraction,
            pieces: self.pieces[..n_pieces]
                .iter()
                .map(|p| PieceState {
                    position_m: p.position_m,
                    orientation_xyzw: p.orientation_xyzw,
                })
                .collect(),
        })
    }
}

/// The call succeeded.
pub const STATUS_OK: u32 = 0;
/// Command `command_index` was rejected (`message` says why); the commands before it were
/// applied and no step was taken.
pub const STATUS_REJECTED: u32 = 1;
/// The request could not be decoded (`message` names the field); nothing was applied.
pub const STATUS_MALFORMED: u32 = 2;
/// The simulation cannot go on (e.g. it diverged), or the snapshot handle is unknown.
pub const STATUS_FAILED: u32 = 3;

/// Reply of `step`, `reset` and `restore`: the observation after the call.
#[repr(C)]
#[derive(Debug, Clone, Copy, ZeroCopySend)]
#[type_name("gelsim::ipc::ObservationReply.v2")]
pub struct ObservationReply {
    /// `call_id` of the request.
    pub call_id: u64,
    /// `STATUS_OK`, `STATUS_REJECTED`, `STATUS_MALFORMED` or `STATUS_FAILED`.
    pub status: u32,
    /// `STATUS_REJECTED`: position of the rejected command in the call.
    pub command_index: u32,
    /// Commands the server has rejected since it started, all clients.
    pub rejected_commands: u64,
    /// Why the call failed (empty on success).
    pub message: Message,
    /// The observation (`STATUS_OK` only).
    pub observation: WireObservation,
}

/// Reply of `snapshot`.
#[repr(C)]
#[derive(Debug, Clone, Copy, ZeroCopySend)]
#[type_name("gelsim::ipc::SnapshotReply.v1")]
pub struct SnapshotReply {
    /// `call_id` of the request.
    pub call_id: u64,
    /// `STATUS_OK` or `STATUS_FAILED`.
    pub status: u32,
    /// Handle of the saved state, kept by the server (`STATUS_OK`).
    pub handle: u64,
    /// Why the call failed (empty on success).
    pub message: Message,
}

/// A request or reply carrying the client's call id. A client that replaces a dead one
/// can inherit its iceoryx2 channel, and its request ids restart at 0: without the call id,
/// the server's late reply to the dead client's request would pass for the new one's.
pub trait CallId {
    /// The call id.
    fn call_id(&self) -> u64;
    /// Set the call id.
    fn set_call_id(&mut self, call_id: u64);
}

macro_rules! call_id {
    ($($t:ty),*) => {$(
        impl CallId for $t {
            fn call_id(&self) -> u64 {
                self.call_id
            }
            fn set_call_id(&mut self, call_id: u64) {
                self.call_id = call_id;
            }
        }
    )*};
}

call_id!(
    StepRequest,
    ResetRequest,
    SnapshotRequest,
    RestoreRequest,
    ObservationReply,
    SnapshotReply
);

#[cfg(test)]
mod tests {
    use super::*;

    fn roundtrip(commands: &[Command]) -> Vec<Command> {
        StepRequest::new(commands, Advance::Steps(3))
            .unwrap()
            .decode()
            .unwrap()
            .0
    }

    fn field(yaml: &str) -> Command {
        Command::Field(serde_norway::from_str(yaml).unwrap())
    }

    #[test]
    fn commands_cross_the_wire_as_given() {
        let lit_mw: Light = serde_norway::from_str(
            "{name: top, direction: [0, 0.3, -2], intensity_mw_per_cm2: 96, \
             spot: {center_m: [0.001, -0.002], radius_m: 0.004}, start_s: 1.5, stop_s: 9.25}",
        )
        .unwrap();
        let commands = vec![
            Command::Light(lit_mw),
            Command::Light(Light::new("below", [0.0, 0.0, 1.0], 960.0, None)),
            field("{kind: rotating, amplitude_t: 0.0145, frequency_hz: 0.7, plane: zx, sense: cw}"),
            field(
                "{kind: rotating, amplitude_t: 0.01, frequency_hz: 1, phase_deg: 30, \
                 basis_u: [1, 1, 0], basis_v: [0, 0, 2], offset_t: [0.001, 0, 0]}",
            ),
            field("{kind: rotating, amplitude_t: 0.01, frequency_hz: 1, basis_u: [1, 0, 0]}"),
            field("{kind: oscillating, axis: [0, 0, 1], amplitude_t: 0.005, frequency_hz: 1}"),
            field(
                "{kind: program, repeat: true, steps: [{duration_s: 2, field: {kind: off}}, \
                 {duration_s: 0.5, field: {kind: constant, vector_t: [0, 0.01, 0]}}]}",
            ),
            field("{kind: off}"),
        ];
        assert_eq!(roundtrip(&commands), commands);
    }

    #[test]
    fn what_does_not_fit_is_refused_with_the_field_and_the_limit() {
        let light = Command::Light(Light::new("a", [0.0, 0.0, -1.0], 1.0, None));
        let e = StepRequest::new(&vec![light; MAX_COMMANDS + 1], Advance::Steps(1)).unwrap_err();
        assert_eq!(e.field, "commands");
        assert!(e.problem.contains("at most 8"), "{e}");

        let long = Command::Light(Light::new("x".repeat(40), [0.0, 0.0, -1.0], 1.0, None));
        let e = StepRequest::new(&[long], Advance::Steps(1)).unwrap_err();
        assert_eq!(e.field, "commands[0].light.name");
        assert!(e.problem.contains("at most 32"), "{e}");

        let steps = (0..17)
            .map(|_| "{duration_s: 1, field: {kind: off}}")
            .collect::<Vec<_>>()
            .join(", ");
        let e = StepRequest::new(
            &[field(&format!("{{kind: program, steps: [{steps}]}}"))],
            Advance::Steps(1),
        )
        .unwrap_err();
        assert_eq!(e.field, "commands[0].field.steps");
    }

    #[test]
    fn malformed_wire_values_name_the_field() {
        let mut request = StepRequest::new(&[field("{kind: off}")], Advance::Steps(1)).unwrap();
        request.commands[0].field.steps[0].field.kind = 9;
        let e = request.decode().unwrap_err();
        assert_eq!(e.field, "commands[0].field.kind");
        assert_eq!(e.value, "9");
        request.n_commands = 99;
        assert_eq!(request.decode().unwrap_err().field, "commands.len");
    }

    #[test]
    fn messages_are_cut_at_a_character_boundary() {
        let m = Text::<4>::truncated("aéé");
        assert_eq!(m.to_str("m").unwrap(), "aé");
    }
}
