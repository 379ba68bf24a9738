//! Steering the swimmer by moving its secondary light (thesis §5.5): the spot sits on the
//! wing on the target's side, and the swimmer drifts toward the lit, stiffer wing. The
//! spot follows the body, re-placed every control period; the side is chosen for where
//! the swimmer will be a lead time ahead, since the wings answer with the swelling lag.

use crate::scene::{Command, Light, Spot};
use crate::sim::lockstep::{Advance, Lockstep};

/// The moving light and how often it is re-placed.
#[derive(Debug, Clone, PartialEq)]
pub struct PhototaxisSettings {
    /// Name of the light source to move (replaces the scene's source of that name).
    pub light: String,
    /// Propagation direction, dimensionless.
    pub direction: [f64; 3],
    /// Intensity, W/m².
    pub intensity_w_per_m2: f64,
    /// Distance of the spot centre from the centroid along x, m.
    pub offset_m: f64,
    /// Spot radius, m.
    pub radius_m: f64,
    /// Time between placements, s.
    pub period_s: f64,
    /// Look-ahead: the side is chosen for x + (velocity along x) × lead, s.
    pub lead_s: f64,
    /// Run length, s.
    pub duration_s: f64,
}

impl PhototaxisSettings {
    /// Move the scene's spot light `light` (its name, direction, intensity, radius, and
    /// the distance of its centre from the body's centre, which starts at x = 0),
    /// re-placed every 2 s (two field cycles of the shipped swimmer), looking ahead by the
    /// `pa` swelling time τ_sw = 15 s, for 60 s. `None` for a light without a spot.
    pub fn following(light: &Light) -> Option<Self> {
        let spot = light.spot.as_ref()?;
        Some(PhototaxisSettings {
            light: light.name.clone(),
            direction: light.direction,
            intensity_w_per_m2: light.intensity_w_per_m2(),
            offset_m: spot.center_m[0].abs(),
            radius_m: spot.radius_m,
            period_s: 2.0,
            lead_s: 15.0,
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
    let mut velocity_m_per_s = 0.0;
    while obs.time_s + 0.5 * s.period_s < s.duration_s {
        let x = obs.centroid_m[0];
        let ahead = x + velocity_m_per_s * s.lead_s;
        let spot_x_m = x + s.offset_m.copysign(target_x_m - ahead);
        let light = Light::new(
            s.light.clone(),
            s.direction,
            s.intensity_w_per_m2,
            Some(Spot {
                center_m: [spot_x_m, obs.centroid_m[1]],
                radius_m: s.radius_m,
            }),
        );
        obs = sim.step(&[Command::Light(light)], Advance::Duration(s.period_s))?;
        velocity_m_per_s = (obs.centroid_m[0] - x) / s.period_s;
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
