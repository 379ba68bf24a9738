//! Light sources: direction, intensity, footprint and on/off times.

use std::collections::HashMap;

use serde::{Deserialize, Serialize};

use super::validate::{Bound, Checker, Range};

/// Intensity, W/m².
const INTENSITY_W_PER_M2: Range = Range::closed(0.0, 1e6, "W/m²");
/// Intensity, mW/cm² (the same limit, 1 mW/cm² = 10 W/m²).
const INTENSITY_MW_PER_CM2: Range = Range::closed(0.0, 1e5, "mW/cm²");
/// Spot radius, m.
const RADIUS_M: Range = Range::open_closed(0.0, 10.0, "m");
/// Spot centre coordinates, m.
const CENTER_M: Range = Range::symmetric(1e3, "m");
/// Latest time a light may switch, s.
const MAX_TIME_S: f64 = 1e6;
/// Most light sources a robot takes, the scene's and those commands add: each adds its
/// absorption to every photochemistry column at every chemistry step (eq. 2.5), so a
/// publisher that keeps naming new sources would otherwise slow the run without bound.
pub const MAX_LIGHT_SOURCES: usize = 16;

/// 1 mW/cm² in W/m².
pub const W_PER_M2_PER_MW_PER_CM2: f64 = 10.0;

/// One light source (a collimated beam, optionally limited to a spot).
///
/// A loaded scene holds the intensity in W/m² only ([`Light::intensity_w_per_m2`]) and a
/// unit direction; the file may give the intensity in mW/cm² instead.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Light {
    /// Unique, non-empty name.
    pub name: String,
    /// Propagation direction (the light travels along it), unit vector after loading.
    pub direction: [f64; 3],
    /// Intensity, W/m², [0, 1e6]; after loading always set.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) intensity_w_per_m2: Option<f64>,
    /// Intensity, mW/cm² (×10 → W/m²); after loading always `None`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub(super) intensity_mw_per_cm2: Option<f64>,
    /// Footprint in the world x–y plane; `None` lights everything.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spot: Option<Spot>,
    /// Switch-on time, s, [0, 1e6]; default 0.
    #[serde(default)]
    pub start_s: f64,
    /// Switch-off time, s, in (start_s, 1e6]; `None` = stays on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stop_s: Option<f64>,
}

/// A circular footprint in the world x–y plane.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Spot {
    /// Centre (x, y), m, each |x| <= 1e3.
    pub center_m: [f64; 2],
    /// Radius, m, (0, 10].
    pub radius_m: f64,
}

impl Light {
    /// Intensity, W/m².
    pub fn intensity_w_per_m2(&self) -> f64 {
        self.intensity_w_per_m2
            .or(self
                .intensity_mw_per_cm2
                .map(|i| i * W_PER_M2_PER_MW_PER_CM2))
            .unwrap_or(0.0)
    }

    /// The intensity as given: (W/m², mW/cm²); a valid light has exactly one.
    pub fn intensity_as_given(&self) -> (Option<f64>, Option<f64>) {
        (self.intensity_w_per_m2, self.intensity_mw_per_cm2)
    }

    /// This light with its intensity as given in W/m² and in mW/cm² (checked, like every
    /// field, by `Command::validate`).
    pub fn with_intensity_as_given(
        mut self,
        intensity_w_per_m2: Option<f64>,
        intensity_mw_per_cm2: Option<f64>,
    ) -> Self {
        self.intensity_w_per_m2 = intensity_w_per_m2;
        self.intensity_mw_per_cm2 = intensity_mw_per_cm2;
        self
    }

    /// Check and normalise: unit direction, intensity in W/m².
    pub(crate) fn check(&mut self, c: &mut Checker) {
        if self.name.trim().is_empty() {
            c.fail(
                "name",
                Some(format!("{:?}", self.name)),
                "must be a non-empty name",
            );
        }
        c.direction("direction", &mut self.direction);
        match (self.intensity_w_per_m2, self.intensity_mw_per_cm2) {
            (Some(w), None) => {
                c.range("intensity_w_per_m2", w, INTENSITY_W_PER_M2);
            }
            (None, Some(mw)) => {
                if c.range("intensity_mw_per_cm2", mw, INTENSITY_MW_PER_CM2) {
                    self.intensity_w_per_m2 = Some(mw * W_PER_M2_PER_MW_PER_CM2);
                    self.intensity_mw_per_cm2 = None;
                }
            }
            (both, _) => {
                let which = if both.is_some() {
                    "both given"
                } else {
                    "neither given"
                };
                c.fail(
                    "",
                    None,
                    format!(
                        "give exactly one of intensity_w_per_m2 (W/m²) or \
                         intensity_mw_per_cm2 (mW/cm²); {which}"
                    ),
                );
            }
        }
        if let Some(spot) = &self.spot {
            c.within("spot", |c| {
                c.components("center_m", &spot.center_m, CENTER_M);
                c.range("radius_m", spot.radius_m, RADIUS_M);
            });
        }
        let start_ok = c.range("start_s", self.start_s, Range::closed(0.0, MAX_TIME_S, "s"));
        if let Some(stop) = self.stop_s {
            let lo = if start_ok { self.start_s } else { 0.0 };
            let after_start = Range::new(Bound::Open(lo), Bound::Closed(MAX_TIME_S), "s")
                .because("after start_s");
            c.range("stop_s", stop, after_start);
        }
    }
}

/// Check every light, that names are unique, and that there are at most
/// [`MAX_LIGHT_SOURCES`].
pub(crate) fn check_all(lights: &mut [Light], c: &mut Checker) {
    if lights.len() > MAX_LIGHT_SOURCES {
        c.fail(
            "lights",
            Some(format!("{} sources", lights.len())),
            format!("must hold at most {MAX_LIGHT_SOURCES} light sources"),
        );
    }
    let mut first_index: HashMap<String, usize> = HashMap::new();
    for (i, light) in lights.iter_mut().enumerate() {
        c.within(format!("lights[{i}]"), |c| {
            light.check(c);
            if let Some(first) = first_index.get(&light.name) {
                c.fail(
                    "name",
                    Some(format!("{:?}", light.name)),
                    format!("duplicate light name (also lights[{first}].name)"),
                );
            } else {
                first_index.insert(light.name.clone(), i);
            }
        });
    }
}
