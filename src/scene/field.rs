//! The applied magnetic field: off, constant, rotating, oscillating, or a program of steps.

use serde::{Deserialize, Deserializer, Serialize};

use super::tagged::{self, NoFields, Tagged};
use super::validate::{Checker, Range, Vector, dot, norm, normalised};

/// Field amplitude, T.
const AMPLITUDE_T: Range = Range::closed(0.0, 1.0, "T");
/// Largest |B|, T.
const MAX_FIELD_T: f64 = 1.0;
/// Drive frequency, Hz.
const FREQUENCY_HZ: Range = Range::closed(0.0, 1000.0, "Hz");
/// Phase at t = 0, degrees.
const PHASE_DEG: Range = Range::symmetric(360.0, "deg");
/// Duration of one program step, s.
const STEP_DURATION_S: Range = Range::open_closed(0.0, 1e6, "s");
/// Smallest sine of the angle between `basis_u` and `basis_v`.
const MIN_BASIS_SINE: f64 = 1e-6;

/// The applied, spatially uniform magnetic flux density B(t), chosen by `kind`.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FieldSpec {
    /// No applied field.
    #[default]
    Off,
    /// A constant field.
    Constant(Constant),
    /// A field of constant magnitude turning in a plane.
    Rotating(Rotating),
    /// A field along a fixed axis with sinusoidal magnitude, plus an offset.
    Oscillating(Oscillating),
    /// A sequence of fields, each held for a duration.
    Program(Program),
}

/// A constant field.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Constant {
    /// B, T, |B| <= 1.
    pub vector_t: [f64; 3],
}

/// A sequence of fields, each held for its duration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Program {
    /// The steps, in order; non-empty, none of them a program.
    pub steps: Vec<ProgramStep>,
    /// Start again after the last step; default false (the last field stays on).
    #[serde(default)]
    pub repeat: bool,
}

impl Tagged for FieldSpec {
    const EXPECTING: &'static str = "a magnetic field";
    const KINDS: &'static [&'static str] =
        &["off", "constant", "rotating", "oscillating", "program"];

    fn variant<'de, D: Deserializer<'de>>(kind: &str, rest: D) -> Result<Self, D::Error> {
        match kind {
            "off" => NoFields::deserialize(rest).map(|_| FieldSpec::Off),
            "constant" => Constant::deserialize(rest).map(FieldSpec::Constant),
            "rotating" => Rotating::deserialize(rest).map(FieldSpec::Rotating),
            "oscillating" => Oscillating::deserialize(rest).map(FieldSpec::Oscillating),
            _ => Program::deserialize(rest).map(FieldSpec::Program),
        }
    }
}

impl<'de> Deserialize<'de> for FieldSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        tagged::deserialize(d)
    }
}

/// B(t) = offset + A (cos φ u + s sin φ v), φ = 2π f t + phase, s = +1 (ccw) or −1 (cw).
///
/// The plane is given either by name (`plane`) or by two vectors (`basis_u`, `basis_v`);
/// after loading, [`Rotating::basis`] is orthonormal.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rotating {
    /// Amplitude |B|, T, [0, 1].
    pub amplitude_t: f64,
    /// Rotation frequency f, Hz, [0, 1000].
    pub frequency_hz: f64,
    /// Phase at t = 0, degrees, [-360, 360]; default 0 (B along u).
    #[serde(default)]
    pub phase_deg: f64,
    /// Turning sense; default ccw (u toward v).
    #[serde(default)]
    pub sense: Sense,
    /// Constant bias added to the turning field, T, |offset| <= 1; default 0 (a
    /// horizontal bias steers a walker, thesis fig. 4.3).
    #[serde(default)]
    pub offset_t: [f64; 3],
    /// Named rotation plane; exclusive with `basis_u`/`basis_v`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    plane: Option<Plane>,
    /// Direction of B at phase 0, dimensionless; unit vector after loading.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    basis_u: Option<[f64; 3]>,
    /// Second in-plane direction, dimensionless; made orthonormal to u after loading.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    basis_v: Option<[f64; 3]>,
}

/// How a rotation plane is given: by name, or by the directions u and v (a valid field
/// has exactly one of the two forms).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlaneAsGiven {
    /// Named plane.
    pub plane: Option<Plane>,
    /// Direction of B at phase 0, dimensionless.
    pub basis_u: Option<[f64; 3]>,
    /// Second in-plane direction, dimensionless.
    pub basis_v: Option<[f64; 3]>,
}

/// A coordinate plane; u and v are its first and second named axes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Plane {
    /// u = x, v = y.
    Xy,
    /// u = y, v = z.
    Yz,
    /// u = z, v = x.
    Zx,
}

/// Turning sense of a rotating field.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sense {
    /// Counter-clockwise: u turns toward v.
    #[default]
    Ccw,
    /// Clockwise: u turns away from v.
    Cw,
}

/// B(t) = offset + A sin(2π f t + phase) axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Oscillating {
    /// Direction of the oscillation, unit vector after loading.
    pub axis: [f64; 3],
    /// Amplitude A, T, [0, 1].
    pub amplitude_t: f64,
    /// Frequency f, Hz, [0, 1000].
    pub frequency_hz: f64,
    /// Phase at t = 0, degrees, [-360, 360]; default 0.
    #[serde(default)]
    pub phase_deg: f64,
    /// Constant offset, T, |offset| <= 1; default 0.
    #[serde(default)]
    pub offset_t: [f64; 3],
}

/// One step of a field program.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProgramStep {
    /// How long the step lasts, s, (0, 1e6].
    pub duration_s: f64,
    /// The field during the step (not itself a program).
    pub field: FieldSpec,
}

impl Plane {
    /// Unit axes (u, v).
    pub fn basis(self) -> ([f64; 3], [f64; 3]) {
        const X: [f64; 3] = [1.0, 0.0, 0.0];
        const Y: [f64; 3] = [0.0, 1.0, 0.0];
        const Z: [f64; 3] = [0.0, 0.0, 1.0];
        match self {
            Plane::Xy => (X, Y),
            Plane::Yz => (Y, Z),
            Plane::Zx => (Z, X),
        }
    }
}

impl Sense {
    /// +1 for ccw, −1 for cw.
    pub fn sign(self) -> f64 {
        match self {
            Sense::Ccw => 1.0,
            Sense::Cw => -1.0,
        }
    }
}

impl Rotating {
    /// A field of amplitude `amplitude_t` (T) turning at `frequency_hz` (Hz) from `basis_u`
    /// toward `basis_v` (made orthonormal by validation), phase 0, plus `offset_t` (T).
    pub fn in_basis(
        amplitude_t: f64,
        frequency_hz: f64,
        basis_u: [f64; 3],
        basis_v: [f64; 3],
        offset_t: [f64; 3],
    ) -> Self {
        Rotating {
            amplitude_t,
            frequency_hz,
            phase_deg: 0.0,
            sense: Sense::Ccw,
            offset_t,
            plane: None,
            basis_u: Some(basis_u),
            basis_v: Some(basis_v),
        }
    }

    /// Orthonormal (u, v) of the rotation plane; B starts along u and ccw turns it toward v.
    pub fn basis(&self) -> ([f64; 3], [f64; 3]) {
        match (self.plane, self.basis_u, self.basis_v) {
            (_, Some(u), Some(v)) => (u, v),
            (plane, _, _) => plane.unwrap_or(Plane::Xy).basis(),
        }
    }

    /// The named plane, if the scene gave one rather than two vectors.
    pub fn plane(&self) -> Option<Plane> {
        self.plane
    }

    /// The plane as given (after loading: the name, or an orthonormal u and v).
    pub fn plane_as_given(&self) -> PlaneAsGiven {
        PlaneAsGiven {
            plane: self.plane,
            basis_u: self.basis_u,
            basis_v: self.basis_v,
        }
    }

    /// A rotating field from its parts (units as the fields'), checked, like every field,
    /// by `Command::validate`.
    pub fn new(
        amplitude_t: f64,
        frequency_hz: f64,
        phase_deg: f64,
        sense: Sense,
        offset_t: [f64; 3],
        plane: PlaneAsGiven,
    ) -> Self {
        Rotating {
            amplitude_t,
            frequency_hz,
            phase_deg,
            sense,
            offset_t,
            plane: plane.plane,
            basis_u: plane.basis_u,
            basis_v: plane.basis_v,
        }
    }

    fn check(&mut self, c: &mut Checker) {
        c.range("amplitude_t", self.amplitude_t, AMPLITUDE_T);
        c.range("frequency_hz", self.frequency_hz, FREQUENCY_HZ);
        c.range("phase_deg", self.phase_deg, PHASE_DEG);
        c.magnitude("offset_t", &self.offset_t, MAX_FIELD_T, "T");
        match (self.plane, &mut self.basis_u, &mut self.basis_v) {
            (Some(_), None, None) => {}
            (None, Some(u), Some(v)) => {
                if c.direction("basis_u", u) && c.direction("basis_v", v) {
                    match gram_schmidt(u, v) {
                        Some(w) => *v = w,
                        None => c.fail(
                            "basis_v",
                            Some(Vector(v).to_string()),
                            "must not be parallel to basis_u",
                        ),
                    }
                }
            }
            _ => c.fail(
                "",
                None,
                "give exactly one of `plane` (xy, yz or zx) or both `basis_u` and `basis_v`",
            ),
        }
    }
}

/// v minus its component along unit u, normalised; `None` if v is (nearly) parallel to u.
fn gram_schmidt(u: &[f64; 3], v: &[f64; 3]) -> Option<[f64; 3]> {
    let along = dot(u, v);
    let w = [0, 1, 2].map(|i| v[i] - along * u[i]);
    (norm(&w) >= MIN_BASIS_SINE * norm(v)).then(|| normalised(&w))?
}

impl FieldSpec {
    /// Frequency of a periodic field (rotating or oscillating), Hz; `None` for the others.
    pub fn drive_frequency_hz(&self) -> Option<f64> {
        match self {
            FieldSpec::Rotating(r) => Some(r.frequency_hz),
            FieldSpec::Oscillating(o) => Some(o.frequency_hz),
            _ => None,
        }
        .filter(|f| *f > 0.0)
    }

    /// Check and normalise (unit axes, orthonormal bases).
    pub(crate) fn check(&mut self, c: &mut Checker) {
        match self {
            FieldSpec::Off => {}
            FieldSpec::Constant(k) => {
                c.magnitude("vector_t", &k.vector_t, MAX_FIELD_T, "T");
            }
            FieldSpec::Rotating(r) => r.check(c),
            FieldSpec::Oscillating(o) => {
                c.direction("axis", &mut o.axis);
                c.range("amplitude_t", o.amplitude_t, AMPLITUDE_T);
                c.range("frequency_hz", o.frequency_hz, FREQUENCY_HZ);
                c.range("phase_deg", o.phase_deg, PHASE_DEG);
                c.magnitude("offset_t", &o.offset_t, MAX_FIELD_T, "T");
            }
            FieldSpec::Program(Program { steps, .. }) => {
                if steps.is_empty() {
                    c.fail("steps", Some("[]".into()), "must list at least one step");
                }
                for (i, step) in steps.iter_mut().enumerate() {
                    c.within(format!("steps[{i}]"), |c| {
                        c.range("duration_s", step.duration_s, STEP_DURATION_S);
                        if matches!(step.field, FieldSpec::Program(_)) {
                            c.fail(
                                "field.kind",
                                Some("program".into()),
                                "a program step must not itself be a program",
                            );
                        } else {
                            c.within("field", |c| step.field.check(c));
                        }
                    });
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gram_schmidt_makes_v_orthonormal_to_u() {
        let u = [1.0, 0.0, 0.0];
        let v = gram_schmidt(&u, &[1.0, 1.0, 0.0]).unwrap();
        assert!((v[1] - 1.0).abs() < 1e-15 && v[0].abs() < 1e-15);
        assert_eq!(gram_schmidt(&u, &[-1.0, 0.0, 0.0]), None);
    }

    #[test]
    fn named_planes_follow_the_axis_order() {
        assert_eq!(Plane::Zx.basis(), ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0]));
    }
}
