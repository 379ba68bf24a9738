//! The chemistry stage: one photochemistry column per segment, swelling
//! equilibrium per layer, and the rest shape relaxing toward its eigenstrain (DESIGN §4.1–4.3).
//! Runs at its own step, much longer than the mechanics step.

use crate::model::body::Segment;
use crate::model::eigenstrain::{RestShapeState, section_eigenstrain};
use crate::model::expelled_water::{PerFace, free_swelling_water};
use crate::model::integrator::Configuration;
use crate::model::layers::LayerGrid;
use crate::model::light::{LightSource, face_irradiance};
use crate::model::material::Material;
use crate::model::photochem::{PhotoColumn, PhotoKinetics};
use crate::model::swelling::{FreeSwellingStrains, SwellingLaw};
use nalgebra::Vector3;

/// State and constants of the chemistry stage.
#[derive(Debug, Clone)]
pub struct Chemistry {
    grid: LayerGrid,
    kinetics: PhotoKinetics,
    swelling: Option<SwellingLaw>,
    material: Material,
    /// Column of each segment: the rigid hub's too, whose light sets only the water it
    /// gives off, not its shape.
    columns: Vec<PhotoColumn>,
    /// Whether each segment's rest shape follows its column (false for the rigid hub).
    reshapes: Vec<bool>,
    /// cos² of each segment's angle to the wires ([`crate::model::body::Segment`]).
    wire_alignment: Vec<f64>,
    /// Rest shape of each segment (flat for the hub).
    rest: Vec<RestShapeState>,
    /// Water each segment has given off through each face, m per unit area
    /// ([`crate::model::expelled_water`]); lags the chemistry by τ_sw as the rest shape does.
    water_m: Vec<PerFace>,
    /// Its mean rate over the last chemistry step, m/s (zero once the rest shape froze).
    water_rate_m_per_s: Vec<PerFace>,
    /// Chemistry step, s.
    pub dt_s: f64,
    /// Sim time of the next chemistry update, s.
    next_s: f64,
    log_strain: Vec<f64>,
    layer_strains: Vec<FreeSwellingStrains>,
    modulus: Vec<f64>,
    /// Sim time at which the rest shape froze, s (`None` while it still evolves).
    frozen_at_s: Option<f64>,
    /// Top-face normal of every piece when it froze: the light each face gets depends on
    /// it, so a body that turns wakes the chemistry.
    frozen_normals: Vec<Vector3<f64>>,
}

/// A frozen rest shape wakes when a piece's face normal has turned by more than this, rad
/// (the incident flux ∝ n·d then changes by at most this fraction of the intensity).
const FROZEN_TURN_RAD: f64 = 1e-3;

fn face_normals(config: &Configuration) -> Vec<Vector3<f64>> {
    config
        .orientation
        .iter()
        .map(|q| q * Vector3::z())
        .collect()
}

/// The rest shape counts as settled when, under constant light, no piece's rest strain
/// (κ₀·h, ε̄₀ and the stiffness factors) is more than this away from its target; its
/// remaining change is then far below the curvature strains (κh ~ 0.1) that matter.
const SETTLED_STRAIN: f64 = 1e-6;

impl Chemistry {
    /// A dark, flat start. `swelling` false keeps the rest shape flat (chemistry only).
    pub fn new(
        material: &Material,
        grid: LayerGrid,
        segments: &[Segment],
        dt_s: f64,
        swelling: bool,
    ) -> Self {
        let layers = grid.layer_count();
        Chemistry {
            kinetics: PhotoKinetics::from_material(material),
            swelling: swelling.then(|| SwellingLaw::new(material)),
            material: material.clone(),
            columns: segments.iter().map(|_| PhotoColumn::new(&grid)).collect(),
            reshapes: segments.iter().map(|s| s.photoactive).collect(),
            wire_alignment: segments.iter().map(|s| s.wire_alignment).collect(),
            rest: vec![RestShapeState::flat(); segments.len()],
            water_m: vec![PerFace::default(); segments.len()],
            water_rate_m_per_s: vec![PerFace::default(); segments.len()],
            grid,
            dt_s,
            next_s: 0.0,
            log_strain: vec![0.0; layers],
            layer_strains: vec![FreeSwellingStrains::default(); layers],
            modulus: vec![0.0; layers],
            frozen_at_s: None,
            frozen_normals: Vec::new(),
        }
    }

    /// Expose the body to `lights` as they are at t = 0 for `duration_s` before the run
    /// (chemistry and swelling only). Each chemistry step sees the body posed in its
    /// current rest shape by `pose` (so curling changes the light it gets); the mechanics
    /// then starts from the resulting rest shape.
    pub fn pre_expose(
        &mut self,
        lights: &[LightSource],
        duration_s: f64,
        mut pose: impl FnMut(&[RestShapeState]) -> Configuration,
    ) {
        let steps = (duration_s / self.dt_s).round() as u64;
        for _ in 0..steps {
            let config = pose(&self.rest);
            self.advance(0.0, lights, &config);
        }
    }

    /// Resume at sim time `t_s` after a change of the drive (a frozen rest shape may
    /// evolve again); the next chemistry step is due at once, then on its usual period.
    pub fn wake(&mut self, t_s: f64) {
        if self.frozen_at_s.take().is_some() {
            self.next_s = t_s;
        }
    }

    /// Sim time at which the rest shape froze (swelling settled under constant light).
    pub fn frozen_at_s(&self) -> Option<f64> {
        self.frozen_at_s
    }

    /// Rest shape of every segment.
    pub fn rest(&self) -> &[RestShapeState] {
        &self.rest
    }

    /// Rate at which each segment gives water off through each face, m/s (mean over the
    /// last chemistry step; negative while it takes water up).
    pub fn water_rate_m_per_s(&self) -> &[PerFace] {
        &self.water_rate_m_per_s
    }

    /// Mean SP fraction of each segment's column.
    pub fn mean_sp(&self) -> Vec<f64> {
        self.columns.iter().map(|c| c.mean_sp(&self.grid)).collect()
    }

    /// Advance if the chemistry clock is due at sim time `t_s`. Returns true when the
    /// rest shapes changed (the mechanics must then be re-derived).
    pub fn advance_if_due(
        &mut self,
        t_s: f64,
        lights: &[LightSource],
        config: &Configuration,
    ) -> bool {
        if self.frozen_at_s.is_some() && self.turned_since_freeze(config) {
            self.wake(t_s);
        }
        if self.frozen_at_s.is_some() || t_s + 1e-12 < self.next_s {
            return false;
        }
        self.next_s += self.dt_s;
        let largest_change = self.advance(t_s, lights, config);
        let keep = (-self.dt_s / self.material.swelling_time_s).exp();
        let constant_light = lights
            .iter()
            .all(|l| l.start_s <= t_s && l.stop_s == f64::INFINITY);
        // A step changes the rest state by (target − state)(1 − e^{−dt/τ}).
        if constant_light && largest_change < SETTLED_STRAIN * (1.0 - keep) {
            self.frozen_at_s = Some(t_s);
            self.frozen_normals = face_normals(config);
            self.water_rate_m_per_s.fill(PerFace::default());
        }
        self.swelling.is_some()
    }

    /// Whether any piece has turned since the rest shape froze.
    fn turned_since_freeze(&self, config: &Configuration) -> bool {
        face_normals(config)
            .iter()
            .zip(&self.frozen_normals)
            .any(|(n, n0)| (n - n0).norm() > FROZEN_TURN_RAD)
    }

    /// One chemistry step with the lights at `t_s`; returns the largest change of a rest
    /// strain (κ₀·h, ε̄₀, stiffness factors, water given off per thickness) over the step.
    fn advance(&mut self, t_s: f64, lights: &[LightSource], config: &Configuration) -> f64 {
        let dt = self.dt_s;
        let h = self.grid.thickness_m();
        let keep = (-dt / self.material.swelling_time_s).exp();
        let mut largest: f64 = 0.0;
        for (i, column) in self.columns.iter_mut().enumerate() {
            let top_normal = config.orientation[i] * Vector3::z();
            let (top, bottom) = face_irradiance(lights, &config.position_m[i], &top_normal, t_s);
            let flux_top = self.material.photon_flux_einstein(top);
            let flux_bottom = self.material.photon_flux_einstein(bottom);
            column.step(&self.grid, &self.kinetics, flux_top, flux_bottom, dt);
            if let Some(law) = &self.swelling {
                for (k, r) in column.sp().iter().enumerate() {
                    let strains = law.log_strains(*r);
                    self.log_strain[k] = strains.along_direction(self.wire_alignment[i]);
                    self.layer_strains[k] = strains;
                    self.modulus[k] = law.shear_modulus_pa(*r);
                }
                let water_before = self.water_m[i];
                let water_target = free_swelling_water(&self.grid, &self.layer_strains);
                self.water_m[i].relax_toward(&water_target, keep);
                let rate = self.water_m[i].rate_since(&water_before, dt);
                self.water_rate_m_per_s[i] = rate;
                largest = largest
                    .max((rate.top * dt / h).abs())
                    .max((rate.bottom * dt / h).abs());
                if !self.reshapes[i] {
                    continue;
                }
                let target = section_eigenstrain(
                    &self.grid,
                    &self.log_strain,
                    &self.modulus,
                    law.reference_shear_modulus_pa(),
                );
                let before = self.rest[i];
                self.rest[i].relax_toward(&target, dt, self.material.swelling_time_s);
                let after = &self.rest[i];
                largest = largest
                    .max((after.curvature_per_m - before.curvature_per_m).abs() * h)
                    .max((after.axial_strain - before.axial_strain).abs())
                    .max((after.bending_stiffness_factor - before.bending_stiffness_factor).abs())
                    .max((after.axial_stiffness_factor - before.axial_stiffness_factor).abs());
            } else {
                // Chemistry without swelling never freezes (nothing to settle).
                largest = f64::INFINITY;
            }
        }
        largest
    }
}
