//! The body as RViz/Foxglove draw it: one CUBE marker per rigid piece, coloured by its
//! rest curvature (blue when flat, red from 500 1/m up).

use super::messages::{ColorRGBA, Header, Marker, MarkerArray, Pose, Quaternion, Vector3};
use crate::sim::Simulation;

/// Rest curvature shown fully red, 1/m (the walker's legs under strong light).
const RED_CURVATURE_PER_M: f64 = 500.0;

fn color(curvature_per_m: f64) -> ColorRGBA {
    let s = (curvature_per_m.abs() / RED_CURVATURE_PER_M).min(1.0) as f32;
    ColorRGBA {
        r: s,
        g: 0.3 * (1.0 - s),
        b: 1.0 - s,
        a: 0.9,
    }
}

/// Markers of every piece of `sim`'s body in namespace `ns`, stamped and framed by
/// `header` (the world frame).
pub fn body_markers(sim: &Simulation, ns: &str, header: &Header) -> MarkerArray {
    let config = sim.configuration();
    let lengths = &sim.mechanics().length_m;
    let rest = sim.rest_shapes();
    let markers = sim
        .body()
        .segments
        .iter()
        .enumerate()
        .map(|(i, seg)| {
            let x = config.position_m[i];
            let q = config.orientation[i];
            Marker {
                header: header.clone(),
                ns: ns.trim_start_matches('/').to_string(),
                id: i as i32,
                r#type: Marker::CUBE,
                action: Marker::ADD,
                pose: Pose {
                    position: [x.x, x.y, x.z].into(),
                    orientation: Quaternion::from_xyzw([q.i, q.j, q.k, q.w]),
                },
                scale: Vector3 {
                    x: lengths[i],
                    y: seg.width_m,
                    z: seg.thickness_m,
                },
                color: color(rest[i].curvature_per_m),
                ..Marker::default()
            }
        })
        .collect();
    MarkerArray { markers }
}
