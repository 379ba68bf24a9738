//! The chemistry stage: one photochemistry column per photoactive segment, swelling
//! equilibrium per layer, and the rest shape relaxing toward its eigenstrain (DESIGN §4.1–4.3).
//! Runs at its own step, much longer than the mechanics step.

use crate::model::eigenstrain::{RestShapeState, section_eigenstrain};
use crate::model::integrator::Configuration;
use crate::model::layers::LayerGrid;
use crate::model::light::{LightSource, face_irradiance};
use crate::model::material::Material;
use crate::model::photochem::{PhotoColumn, PhotoKinetics};
use crate::model::swelling::SwellingLaw;
use nalgebra::Vector3;

/// State and constants of the chemistry stage.
#[derive(Debug, Clone)]
pub struct Chemistry {
    grid: LayerGrid,
    kinetics: PhotoKinetics,
    swelling: Option<SwellingLaw>,
    material: Material,
    /// Column of each segment (`None` for the rigid hub).
    columns: Vec<Option<PhotoColumn>>,
    /// Rest shape of each segment.
    rest: Vec<RestShapeState>,
    /// Chemistry step, s.
    pub dt_s: f64,
    /// Sim time of the next chemistry update, s.
    next_s: f64,
    log_strain: Vec<f64>,
    modulus: Vec<f64>,
}

impl Chemistry {
    /// A dark, flat start. `swelling` false keeps the rest shape flat (chemistry only).
    pub fn new(
        material: &Material,
        grid: LayerGrid,
        photoactive: &[bool],
        dt_s: f64,
        swelling: bool,
    ) -> Self {
        let layers = grid.layer_count();
        Chemistry {
            kinetics: PhotoKinetics::from_material(material),
            swelling: swelling.then(|| SwellingLaw::new(material)),
            material: material.clone(),
            columns: photoactive
                .iter()
                .map(|&a| a.then(|| PhotoColumn::new(&grid)))
                .collect(),
            rest: vec![RestShapeState::flat(); photoactive.len()],
            grid,
            dt_s,
            next_s: 0.0,
            log_strain: vec![0.0; layers],
            modulus: vec![0.0; layers],
        }
    }

    /// Rest shape of every segment.
    pub fn rest(&self) -> &[RestShapeState] {
        &self.rest
    }

    /// Mean SP fraction of each segment's column (0 for the hub).
    pub fn mean_sp(&self) -> Vec<f64> {
        self.columns
            .iter()
            .map(|c| c.as_ref().map_or(0.0, |c| c.mean_sp(&self.grid)))
            .collect()
    }

    /// Advance if the chemistry clock is due at sim time `t_s`. Returns true when the
    /// rest shapes changed (the mechanics must then be re-derived).
    pub fn advance_if_due(
        &mut self,
        t_s: f64,
        lights: &[LightSource],
        config: &Configuration,
    ) -> bool {
        if t_s + 1e-12 < self.next_s {
            return false;
        }
        self.next_s += self.dt_s;
        let dt = self.dt_s;
        for (i, column) in self.columns.iter_mut().enumerate() {
            let Some(column) = column else { continue };
            let top_normal = config.orientation[i] * Vector3::z();
            let (top, bottom) = face_irradiance(lights, &config.position_m[i], &top_normal, t_s);
            let flux_top = self.material.photon_flux_einstein(top);
            let flux_bottom = self.material.photon_flux_einstein(bottom);
            column.step(&self.grid, &self.kinetics, flux_top, flux_bottom, dt);
            if let Some(law) = &self.swelling {
                for (k, r) in column.sp().iter().enumerate() {
                    self.log_strain[k] = law.log_strain(*r);
                    self.modulus[k] = law.shear_modulus_pa(*r);
                }
                let target = section_eigenstrain(
                    &self.grid,
                    &self.log_strain,
                    &self.modulus,
                    law.reference_shear_modulus_pa(),
                );
                self.rest[i].relax_toward(&target, dt, self.material.swelling_time_s);
            }
        }
        self.swelling.is_some()
    }
}
