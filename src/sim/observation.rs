//! What leaves the simulation: pose, leg span, limb shapes (DESIGN §2: one Observation type).

use crate::model::body::Body;
use crate::model::integrator::{BodyState, Configuration, Mechanics};
use nalgebra::{UnitQuaternion, Vector3};
use serde::Serialize;

/// One limb's shape.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LimbShape {
    /// Limb name.
    pub name: String,
    /// Tip (free end) position, m.
    pub tip_m: [f64; 3],
    /// Mean bend curvature: turning angle of the tangent from root to tip over the
    /// limb's arc length, 1/m.
    pub bend_curvature_per_m: f64,
}

/// Pose of one rigid piece.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PieceState {
    /// Centre, m.
    pub position_m: [f64; 3],
    /// Orientation as [x, y, z, w].
    pub orientation_xyzw: [f64; 4],
}

/// How far the body has gone since t = 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Odometry {
    start_m: Vector3<f64>,
    last_m: Vector3<f64>,
    path_length_m: f64,
}

impl Odometry {
    /// Start at `centroid_m`.
    pub fn new(centroid_m: Vector3<f64>) -> Self {
        Odometry {
            start_m: centroid_m,
            last_m: centroid_m,
            path_length_m: 0.0,
        }
    }

    /// Account for the centroid's move to `centroid_m` (once per step).
    pub fn update(&mut self, centroid_m: Vector3<f64>) {
        self.path_length_m += (centroid_m - self.last_m).norm();
        self.last_m = centroid_m;
    }
}

/// The observable state at one instant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Observation {
    /// Sim time, s.
    pub time_s: f64,
    /// Mass-weighted centroid, m.
    pub centroid_m: [f64; 3],
    /// Centroid displacement since t = 0, m.
    pub displacement_m: [f64; 3],
    /// Centroid velocity (mass-weighted mean of the pieces' velocities), world frame, m/s.
    pub velocity_m_per_s: [f64; 3],
    /// Angular velocity of the base piece (see `orientation_xyzw`), world frame, rad/s.
    pub angular_velocity_rad_per_s: [f64; 3],
    /// Distance travelled: centroid displacement since t = 0 in the world x–y plane, m.
    pub travelled_m: f64,
    /// Length of the centroid's path since t = 0 (includes rocking), m.
    pub path_length_m: f64,
    /// Base orientation (hub, or the middle segment of a strip) as [x, y, z, w].
    pub orientation_xyzw: [f64; 4],
    /// Heading: yaw of the base x axis about world z, rad.
    pub heading_rad: f64,
    /// Distance between the walking-leg tips (walker) or the strip's ends, m.
    pub leg_span_m: f64,
    /// Distance between the side-arm tips (walker only), m.
    pub arm_span_m: Option<f64>,
    /// Limb shapes.
    pub limbs: Vec<LimbShape>,
    /// Applied field, T.
    pub field_t: [f64; 3],
    /// Mean SP fraction over all photoactive segments.
    pub mean_sp_fraction: f64,
    /// Pose of every piece (hub first for a walker, root to tip for a strip).
    pub pieces: Vec<PieceState>,
}

impl Observation {
    /// The first field that is not finite, by name (`None` for a sound observation).
    /// Adapters check it before writing a message: no NaN or infinity leaves the sim.
    pub fn first_non_finite(&self) -> Option<String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let scalars = [
            self.time_s,
            self.travelled_m,
            self.path_length_m,
            self.heading_rad,
            self.leg_span_m,
            self.arm_span_m.unwrap_or(0.0),
            self.mean_sp_fraction,
        ];
        let fields: [(&str, &[f64]); 7] = [
            ("centroid_m", &self.centroid_m),
            ("displacement_m", &self.displacement_m),
            ("velocity_m_per_s", &self.velocity_m_per_s),
            (
                "angular_velocity_rad_per_s",
                &self.angular_velocity_rad_per_s,
            ),
            ("orientation_xyzw", &self.orientation_xyzw),
            ("field_t", &self.field_t),
            ("time_s, distances, heading, spans or SP", &scalars),
        ];
        if let Some((name, _)) = fields.iter().find(|(_, v)| !finite(v)) {
            return Some((*name).to_string());
        }
        if let Some(l) = self
            .limbs
            .iter()
            .find(|l| !(finite(&l.tip_m) && l.bend_curvature_per_m.is_finite()))
        {
            return Some(format!("limb {}", l.name));
        }
        self.pieces
            .iter()
            .position(|p| !(finite(&p.position_m) && finite(&p.orientation_xyzw)))
            .map(|i| format!("pose of piece {i}"))
    }
}

/// Mass-weighted centroid of `body` in `config`, m.
pub fn centroid_m(body: &Body, config: &Configuration) -> Vector3<f64> {
    body.mass_weighted_mean(&config.position_m)
}

/// Measure `state` of `body`.
pub fn observe(
    body: &Body,
    mech: &Mechanics,
    state: &BodyState,
    odometry: &Odometry,
    time_s: f64,
    field_t: Vector3<f64>,
    mean_sp_fraction: f64,
) -> Observation {
    let config = &state.config;
    let centroid = centroid_m(body, config);
    let velocity = body.mass_weighted_mean(&state.velocity_m_per_s);
    let displacement = centroid - odometry.start_m;
    let base = match body.limbs.as_slice() {
        [strip] => strip.segments[strip.segments.len() / 2],
        _ => 0,
    };
    let q: UnitQuaternion<f64> = config.orientation[base];
    let x_axis = q * Vector3::x();
    let limbs: Vec<LimbShape> = body
        .limbs
        .iter()
        .map(|limb| {
            let first = limb.segments[0];
            let last = *limb.segments.last().expect("limbs are non-empty");
            let tip = config.position_m[last]
                + config.orientation[last] * Vector3::new(0.5 * mech.length_m[last], 0.0, 0.0);
            let root_tangent = config.orientation[first] * Vector3::x();
            let tip_tangent = config.orientation[last] * Vector3::x();
            let turning = root_tangent.angle(&tip_tangent);
            let arc: f64 = limb.segments.iter().map(|&i| mech.length_m[i]).sum();
            // The root and tip tangents sit at segment centres: the turning spans the
            // arc less one half-segment at each end.
            let span = arc - 0.5 * (mech.length_m[first] + mech.length_m[last]);
            LimbShape {
                name: limb.name.clone(),
                tip_m: tip.into(),
                bend_curvature_per_m: if span > 0.0 { turning / span } else { 0.0 },
            }
        })
        .collect();
    let tip = |name: &str| {
        limbs
            .iter()
            .find(|l| l.name == name)
            .map(|l| Vector3::from(l.tip_m))
    };
    let (leg_span_m, arm_span_m) = match (tip("leg_front"), tip("leg_back")) {
        (Some(a), Some(b)) => (
            (a - b).norm(),
            tip("arm_left")
                .zip(tip("arm_right"))
                .map(|(l, r)| (l - r).norm()),
        ),
        _ => {
            let strip = &body.limbs[0];
            let first = strip.segments[0];
            let root = config.position_m[first]
                - config.orientation[first] * Vector3::new(0.5 * mech.length_m[first], 0.0, 0.0);
            ((Vector3::from(limbs[0].tip_m) - root).norm(), None)
        }
    };
    Observation {
        time_s,
        centroid_m: centroid.into(),
        displacement_m: displacement.into(),
        velocity_m_per_s: velocity.into(),
        angular_velocity_rad_per_s: state.angular_velocity_rad_per_s[base].into(),
        travelled_m: displacement.xy().norm(),
        path_length_m: odometry.path_length_m,
        orientation_xyzw: [q.i, q.j, q.k, q.w],
        heading_rad: x_axis.y.atan2(x_axis.x),
        leg_span_m,
        arm_span_m,
        limbs,
        field_t: field_t.into(),
        mean_sp_fraction,
        pieces: config
            .position_m
            .iter()
            .zip(&config.orientation)
            .map(|(x, q)| PieceState {
                position_m: (*x).into(),
                orientation_xyzw: [q.i, q.j, q.k, q.w],
            })
            .collect(),
    }
}
