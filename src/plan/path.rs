//! Distances in the plane between a trajectory and a polyline of waypoints.

/// A point in the world x–y plane, m.
pub type Point = [f64; 2];

/// Distance from `p` to the segment `a`–`b`, m.
pub fn distance_to_segment(p: Point, a: Point, b: Point) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    let ap = [p[0] - a[0], p[1] - a[1]];
    let len2 = ab[0] * ab[0] + ab[1] * ab[1];
    let t = if len2 > 0.0 {
        ((ap[0] * ab[0] + ap[1] * ab[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    distance(p, [a[0] + t * ab[0], a[1] + t * ab[1]])
}

/// Distance from `p` to the nearest point of the polyline through `vertices`, m.
pub fn distance_to_polyline(p: Point, vertices: &[Point]) -> f64 {
    match vertices {
        [] => f64::INFINITY,
        [only] => distance(p, *only),
        _ => vertices
            .windows(2)
            .map(|w| distance_to_segment(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min),
    }
}

/// Euclidean distance, m.
pub fn distance(a: Point, b: Point) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Mean and largest distance of a trajectory from a reference polyline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathError {
    /// Mean over the samples, m.
    pub mean_m: f64,
    /// Largest, m.
    pub max_m: f64,
}

impl PathError {
    /// Error of `trajectory` against the polyline through `reference`.
    pub fn of(trajectory: &[Point], reference: &[Point]) -> Self {
        let d: Vec<f64> = trajectory
            .iter()
            .map(|p| distance_to_polyline(*p, reference))
            .collect();
        PathError {
            mean_m: d.iter().sum::<f64>() / d.len().max(1) as f64,
            max_m: d.iter().copied().fold(0.0, f64::max),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_a_corner_path() {
        let l = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
        assert_eq!(distance_to_polyline([0.5, 0.25], &l), 0.25);
        assert_eq!(distance_to_polyline([1.5, 0.5], &l), 0.5);
        // Beyond the end, the distance is to the end point.
        assert_eq!(distance_to_polyline([1.0, 4.0], &l), 3.0);
        let e = PathError::of(&[[0.5, 0.25], [1.5, 0.5]], &l);
        assert_eq!((e.mean_m, e.max_m), (0.375, 0.5));
    }
}
