//! Steering the swimmer by moving its secondary light (thesis §5.5). The lit wing
//! stiffens and thrusts less, so the swimmer turns: its swim direction (the normal of its
//! chord, +z when level) tilts toward the lit end, and it then swims that way (fig. 5.7b:
//! it "steers towards the light"). Every control period the spot goes on the end that
//! turns the swim direction toward the tilt wanted, which leans toward the target x in
//! proportion to the distance left, up to a largest tilt.

use crate::scene::{Command, Light, Spot};
use crate::sim::lockstep::{Advance, Lockstep};
use crate::sim::observation::PieceState;

/// The moving light and how often it is re-placed.
#[derive(Debug, Clone, PartialEq)]
pub struct PhototaxisSettings {
    /// Name of the light source to move (replaces the scene's source of that name).
    pub light: String,
    /// Propagation direction, dimensionless.
    pub direction: [f64; 3],
    /// Intensity, W/m².
    pub intensity_w_per_m2: f64,
    /// Spot radius, m.
    pub radius_m: f64,
    /// Time between placements, s.
    pub period_s: f64,
    /// Tilt of the swim direction wanted per metre of distance to the target, rad/m.
    pub tilt_per_m: f64,
    /// Largest tilt wanted, rad.
    pub max_tilt_rad: f64,
    /// Run length, s.
    pub duration_s: f64,
}

impl PhototaxisSettings {
    /// Move the scene's spot light `light` (its name, direction, intensity and radius),
    /// re-placed every 2 s (two field cycles of the shipped swimmer), wanting a tilt of
    /// 30° at 5 mm or more from the target and proportionally less closer in, for 60 s.
    /// `None` for a light without a spot.
    pub fn following(light: &Light) -> Option<Self> {
        let spot = light.spot.as_ref()?;
        let max_tilt_rad = 30f64.to_radians();
        Some(PhototaxisSettings {
            light: light.name.clone(),
            direction: light.direction,
            intensity_w_per_m2: light.intensity_w_per_m2(),
            radius_m: spot.radius_m,
            period_s: 2.0,
            tilt_per_m: max_tilt_rad / 5e-3,
            max_tilt_rad,
            duration_s: 60.0,
        })
    }
}

/// The state after one control period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Sim time, s.
    pub time_s: f64,
    /// Centroid, m (x toward a wing, z up).
    pub centroid_m: [f64; 3],
    /// Spot centre x over the period, m.
    pub spot_x_m: f64,
}

/// Steer `sim` toward world x = `target_x_m`, one sample per control period.
pub fn steer<L: Lockstep>(
    sim: &mut L,
    target_x_m: f64,
    settings: &PhototaxisSettings,
    mut progress: impl FnMut(&Sample),
) -> Result<Vec<Sample>, L::Error> {
    let s = settings;
    let mut obs = sim.step(&[], Advance::Steps(0))?;
    let mut samples = Vec::new();
    while obs.time_s + 0.5 * s.period_s < s.duration_s {
        let x = obs.centroid_m[0];
        let wanted = (s.tilt_per_m * (target_x_m - x)).clamp(-s.max_tilt_rad, s.max_tilt_rad);
        let n = obs.pieces.len();
        // Lighting the last end tilts the swim direction toward +x (more tilt). With an
        // odd count both halves hold the middle piece, so neither is empty.
        let lit = if wanted > tilt_rad(&obs.pieces) {
            &obs.pieces[n / 2..]
        } else {
            &obs.pieces[..n.div_ceil(2)]
        };
        let mean = |k: usize| lit.iter().map(|p| p.position_m[k]).sum::<f64>() / lit.len() as f64;
        let spot_x_m = mean(0);
        let light = Light::new(
            s.light.clone(),
            s.direction,
            s.intensity_w_per_m2,
            Some(Spot {
                center_m: [spot_x_m, mean(1)],
                radius_m: s.radius_m,
            }),
        );
        obs = sim.step(&[Command::Light(light)], Advance::Duration(s.period_s))?;
        let sample = Sample {
            time_s: obs.time_s,
            centroid_m: obs.centroid_m,
            spot_x_m,
        };
        progress(&sample);
        samples.push(sample);
    }
    Ok(samples)
}

/// Mean distance of the centroid from `target_x_m` along x over the second half of
/// `samples`, m (how well a steered run holds its target once it got there).
pub fn second_half_mean_error_m(samples: &[Sample], target_x_m: f64) -> f64 {
    let tail = &samples[samples.len() / 2..];
    tail.iter()
        .map(|s| (s.centroid_m[0] - target_x_m).abs())
        .sum::<f64>()
        / tail.len() as f64
}

/// Tilt of the strip's swim direction in the x–z plane, rad from +z toward +x: the normal
/// of the chord from its first piece to its last (+z for a level strip, chord along +x).
pub fn tilt_rad(pieces: &[PieceState]) -> f64 {
    let (Some(a), Some(b)) = (pieces.first(), pieces.last()) else {
        return 0.0;
    };
    let chord_rad = (b.position_m[2] - a.position_m[2]).atan2(b.position_m[0] - a.position_m[0]);
    -chord_rad
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strip(ends: [[f64; 2]; 2]) -> Vec<PieceState> {
        let piece = |[x, z]: [f64; 2]| PieceState {
            position_m: [x, 0.0, z],
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
        };
        ends.into_iter().map(piece).collect()
    }

    #[test]
    fn tilt_is_the_chord_normal_from_z_toward_x() {
        assert_eq!(tilt_rad(&strip([[-1.0, 0.0], [1.0, 0.0]])), 0.0);
        // Last end down by as much as it is out: the swim direction leans 45° toward +x.
        let t = tilt_rad(&strip([[-1.0, 1.0], [1.0, -1.0]]));
        assert!((t - std::f64::consts::FRAC_PI_4).abs() < 1e-15, "{t}");
    }
}
