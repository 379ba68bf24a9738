//! Light sources and the photon flux they deliver to each face of a segment
//! (DESIGN.md §4.1: incident flux = intensity × max(0, −n·d)).

use nalgebra::Vector3;

/// A circular footprint in the world x–y plane; outside it the source delivers nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spot {
    /// Centre (x, y), m.
    pub center_m: [f64; 2],
    /// Radius, m.
    pub radius_m: f64,
}

/// A collimated light source.
#[derive(Debug, Clone, PartialEq)]
pub struct LightSource {
    /// Name used by commands and logs.
    pub name: String,
    /// Unit propagation direction d (the light travels along it).
    pub direction: Vector3<f64>,
    /// Intensity on a surface facing the beam, W/m².
    pub intensity_w_per_m2: f64,
    /// Optional footprint.
    pub spot: Option<Spot>,
    /// On from this sim time, s.
    pub start_s: f64,
    /// Off from this sim time, s (infinite: never).
    pub stop_s: f64,
}

impl LightSource {
    /// Intensity (W/m²) reaching a point at sim time `t_s`, before the face angle.
    pub fn intensity_at(&self, point_m: &Vector3<f64>, t_s: f64) -> f64 {
        if t_s < self.start_s || t_s >= self.stop_s {
            return 0.0;
        }
        if let Some(spot) = &self.spot {
            let dx = point_m.x - spot.center_m[0];
            let dy = point_m.y - spot.center_m[1];
            if dx * dx + dy * dy > spot.radius_m * spot.radius_m {
                return 0.0;
            }
        }
        self.intensity_w_per_m2
    }
}

/// Irradiance (W/m²) on the top and bottom faces of a segment whose top-face normal is
/// `top_normal` and whose centre is at `point_m`, summed over `sources`.
pub fn face_irradiance(
    sources: &[LightSource],
    point_m: &Vector3<f64>,
    top_normal: &Vector3<f64>,
    t_s: f64,
) -> (f64, f64) {
    sources.iter().fold((0.0, 0.0), |(top, bottom), s| {
        let i = s.intensity_at(point_m, t_s);
        let cos = s.direction.dot(top_normal);
        // A beam travelling against the top normal strikes the top face, and vice versa.
        (top + i * (-cos).max(0.0), bottom + i * cos.max(0.0))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn source(direction: Vector3<f64>) -> LightSource {
        LightSource {
            name: "s".into(),
            direction,
            intensity_w_per_m2: 100.0,
            spot: None,
            start_s: 0.0,
            stop_s: f64::INFINITY,
        }
    }

    #[test]
    fn lit_face_follows_the_beam_direction() {
        let up = Vector3::z();
        let down_beam = source(-Vector3::z());
        assert_eq!(
            face_irradiance(&[down_beam], &Vector3::zeros(), &up, 0.0),
            (100.0, 0.0)
        );
        let up_beam = source(Vector3::z());
        assert_eq!(
            face_irradiance(std::slice::from_ref(&up_beam), &Vector3::zeros(), &up, 0.0),
            (0.0, 100.0)
        );
        // 60° incidence on the bottom face: cos = 0.5.
        let slanted = source(Vector3::new(3f64.sqrt() / 2.0, 0.0, 0.5));
        let (top, bottom) = face_irradiance(&[slanted, up_beam], &Vector3::zeros(), &up, 0.0);
        assert_eq!(top, 0.0);
        assert!((bottom - 150.0).abs() < 1e-12);
    }

    #[test]
    fn spot_and_schedule_limit_the_source() {
        let mut s = source(Vector3::z());
        s.spot = Some(Spot {
            center_m: [0.01, 0.0],
            radius_m: 0.002,
        });
        s.start_s = 1.0;
        s.stop_s = 2.0;
        let inside = Vector3::new(0.011, 0.0, 0.0);
        assert_eq!(s.intensity_at(&inside, 1.5), 100.0);
        assert_eq!(s.intensity_at(&Vector3::zeros(), 1.5), 0.0);
        assert_eq!(s.intensity_at(&inside, 0.5), 0.0);
        assert_eq!(s.intensity_at(&inside, 2.0), 0.0);
    }
}
