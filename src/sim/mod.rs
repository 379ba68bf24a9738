//! The simulation: a scene's body, chemistry and loads advanced in a fixed order
//! (chemistry when due → field at the step end → implicit mechanics step).

pub mod build;
pub mod chemistry;
pub mod lockstep;
pub mod observation;
pub mod schedule;
pub mod submodels;

use crate::model::body::Body;
use crate::model::collision::{CollisionSettings, CollisionWorld};
use crate::model::contact::{ContactLaw, ContactPoint};
use crate::model::eigenstrain::RestShapeState;
use crate::model::field::FieldProgram;
use crate::model::fluid::FluidLoads;
use crate::model::integrator::{
    BodyState, CONTACT_EVENT_SUBSTEPS, Configuration, ContactLoads, Dynamics, Energy, Loads,
    Mechanics, NewtonSettings, StepStats, Stepper, StepperHistory, energy,
};
use crate::model::layers::LayerGrid;
use crate::model::light::LightSource;
use crate::model::material::Material;
use crate::scene::{Command, Integrator, MAX_LIGHT_SOURCES, Scene, Violation};
use chemistry::Chemistry;
use nalgebra::Vector3;
use observation::{Observation, Odometry, centroid_m, observe};
use serde::Serialize;
use submodels::{Drive, SubModels};

/// Why a command was rejected (the simulation goes on unchanged).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CommandError {
    /// A value out of range or malformed, with the field and the allowed range.
    #[error("{}", .0.iter().map(|v| v.to_string()).collect::<Vec<_>>().join("; "))]
    Invalid(Vec<Violation>),
    /// The scene does not model what the command needs.
    #[error("{0}")]
    Unavailable(String),
}

/// Why a simulation cannot be built or cannot go on.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The scene asks for contradictory sub-models.
    #[error("{0}")]
    SubModels(#[from] submodels::Conflict),
    /// A quantity of the run stopped being finite: the run cannot go on.
    #[error(
        "diverged at step {step} (t = {time_s} s): {quantity} is not finite; the run stops \
         here (a smaller solver.dt_s or less extreme scene values may avoid it)"
    )]
    Diverged {
        /// Step number (1 = the first step).
        step: u64,
        /// Sim time at the end of that step, s.
        time_s: f64,
        /// Which quantity, and of which piece, e.g. `velocity of piece 3`.
        quantity: String,
    },
}

/// Running totals of the Newton solver.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct SolverHealth {
    /// Mechanics steps taken.
    pub steps: u64,
    /// Newton iterations over all steps.
    pub newton_iterations: u64,
    /// Most iterations in one step.
    pub max_newton_iterations: usize,
    /// Steps that hit the iteration cap before the tolerance.
    pub unconverged_steps: u64,
    /// Steps whose Hessian needed a Levenberg–Marquardt shift.
    pub regularised_steps: u64,
    /// Steps that Newton did not converge whole and that were taken again in parts
    /// ([`RETAKE_PARTS`]).
    pub retaken_steps: u64,
}

/// Into how many equal parts a step that Newton did not converge is cut, tried in turn:
/// down to dt/8 (a step too long for a stiff contact or a fast curl converges at a
/// fraction of it, where Newton's start is closer).
pub const RETAKE_PARTS: [usize; 3] = [2, 4, 8];

impl SolverHealth {
    fn record(&mut self, stats: &StepStats) {
        self.steps += 1;
        self.newton_iterations += stats.iterations as u64;
        self.max_newton_iterations = self.max_newton_iterations.max(stats.iterations);
        self.unconverged_steps += u64::from(!stats.converged);
        self.regularised_steps += u64::from(stats.regularised);
    }
}

/// A runnable simulation of one robot.
#[derive(Debug, Clone)]
pub struct Simulation {
    body: Body,
    mech: Mechanics,
    state: BodyState,
    stepper: Stepper,
    material: Material,
    chemistry: Option<Chemistry>,
    flat_rest: Vec<RestShapeState>,
    lights: Vec<LightSource>,
    field: FieldProgram,
    /// Sim time at which the current field program started, s.
    field_origin_s: f64,
    /// Field that acted over the last step (at its end), T.
    applied_field_t: Vector3<f64>,
    fluid: Option<FluidLoads>,
    gravity_m_per_s2: Vector3<f64>,
    collision: Option<CollisionWorld>,
    contacts: Vec<ContactPoint>,
    contact_law: ContactLaw,
    dt_s: f64,
    /// Whether a step where the pressing contacts change is cut into
    /// [`CONTACT_EVENT_SUBSTEPS`] (`solver.integrator: auto`).
    refine_contact_events: bool,
    newton: NewtonSettings,
    submodels: SubModels,
    time_s: f64,
    health: SolverHealth,
    odometry: Odometry,
}

impl Simulation {
    /// Build from a validated scene, run as written.
    pub fn from_scene(scene: &Scene) -> Result<Self, SimError> {
        Self::from_scene_for(scene, Drive::Scripted)
    }

    /// Build from a validated scene driven as `drive` says (commands need the sub-models
    /// they could switch on).
    pub fn from_scene_for(scene: &Scene, drive: Drive) -> Result<Self, SimError> {
        let submodels = SubModels::choose_for(scene, drive)?;
        let material = scene.material();
        let mut body = build::body(&scene.robot, &material);
        let n = body.segments.len();
        let flat_rest = vec![RestShapeState::flat(); n];
        let floor = scene.environment.floor.as_ref();
        let mut chemistry = submodels.photochemistry.active.then(|| {
            let grid = LayerGrid::graded_both_faces(
                scene.robot.thickness_m(),
                scene.solver.chemistry_layers as usize,
                scene.solver.first_layer_m,
            );
            Chemistry::new(
                &material,
                grid,
                &body.segments,
                scene.solver.chemistry_dt_s,
                submodels.swelling.active,
            )
        });
        let lights: Vec<LightSource> = scene.lights.iter().map(build::light_source).collect();
        if let Some(chem) = &mut chemistry {
            chem.pre_expose(&lights, scene.initial.pre_exposure_s, |rest| {
                let p = build::place(&scene.robot, &mut body.clone(), rest, floor);
                Configuration {
                    position_m: p.position_m,
                    orientation: p.orientation,
                }
            });
        }
        let rest = chemistry
            .as_ref()
            .map_or(flat_rest.clone(), |c| c.rest().to_vec());
        let placement = build::place(&scene.robot, &mut body, &rest, floor);
        let mech = Mechanics::new(&body, &rest);
        let fluid = submodels
            .fluid
            .active
            .then(|| build::fluid_loads(&scene.environment, &scene.robot, &body, &mech.length_m))
            .flatten();
        let scheme = build::scheme(scene.solver.integrator);
        let stepper = Stepper::new(&body, scheme);
        let gravity_m_per_s2 = if submodels.gravity.active {
            Vector3::from(scene.environment.gravity_m_per_s2)
        } else {
            Vector3::zeros()
        };
        let config = Configuration {
            position_m: placement.position_m,
            orientation: placement.orientation,
        };
        let collision = submodels.detects_collisions().then(|| {
            let obstacles = if submodels.contact.active {
                build::obstacles(&scene.environment)
            } else {
                Vec::new()
            };
            let settings = CollisionSettings {
                length_unit_m: scene.robot.scale_m(),
                self_contact: submodels.self_contact.active,
            };
            CollisionWorld::new(&body, &config, &mech.length_m, &obstacles, &settings)
        });
        let odometry = Odometry::new(centroid_m(&body, &config));
        let mut sim = Simulation {
            odometry,
            state: BodyState::at_rest(config),
            collision,
            contacts: Vec::new(),
            contact_law: ContactLaw {
                stiffness_n_per_m: scene.solver.contact_stiffness_n_per_m,
                stiffness_n_per_m3: scene.solver.contact_stiffness_n_per_m3,
                slip_speed_m_per_s: scene.solver.slip_speed_m_per_s,
                film_viscosity_pa_s: fluid.as_ref().map(|f| f.medium.viscosity_pa_s),
            },
            mech,
            stepper,
            material,
            chemistry,
            flat_rest,
            lights,
            field_origin_s: 0.0,
            applied_field_t: Vector3::zeros(),
            field: if submodels.magnetics.active {
                build::field_program(&scene.field)
            } else {
                FieldProgram::Off
            },
            fluid,
            gravity_m_per_s2,
            dt_s: scene.solver.dt_s,
            refine_contact_events: scene.solver.integrator == Integrator::Auto,
            newton: NewtonSettings {
                tolerance: scene.solver.newton_tolerance,
                max_iterations: scene.solver.max_newton_iterations as usize,
            },
            submodels,
            time_s: 0.0,
            health: SolverHealth::default(),
            body,
        };
        sim.applied_field_t = sim.field_at(0.0);
        Ok(sim)
    }

    /// Advance one mechanics step (and the chemistry when it is due).
    pub fn step(&mut self) -> Result<StepStats, SimError> {
        let chemistry_advanced = self
            .chemistry
            .as_mut()
            .is_some_and(|chem| chem.advance_if_due(self.time_s, &self.lights, &self.state.config));
        if let Some(chem) = self.chemistry.as_ref().filter(|_| chemistry_advanced) {
            self.mech = Mechanics::new(&self.body, chem.rest());
            if let Some(fluid) = &mut self.fluid {
                fluid.set_lengths(&self.body, &self.mech.length_m);
            }
        }
        let t_start = self.time_s;
        let t_end = t_start + self.dt_s;
        let start = (self.state.clone(), self.stepper.history());
        self.detect_contacts();
        let event = self.refine_contact_events && self.stepper.contact_event(&self.contacts);
        // A landing or a lift-off is taken in [`CONTACT_EVENT_SUBSTEPS`], under the
        // contacts just detected first.
        let mut stats = if event {
            self.step_in_parts(
                t_start,
                t_end,
                &CONTACT_EVENT_SUBSTEPS,
                false,
                false,
                chemistry_advanced,
            )
        } else {
            self.mechanics_step(t_end, self.dt_s)
        };
        // A step Newton could not converge is taken again in equal parts; one that went
        // non-finite is not, so the divergence check below names it.
        if !stats.converged && self.first_non_finite(&stats, chemistry_advanced).is_none() {
            stats = self.retake_in_parts(start, t_start, t_end, chemistry_advanced);
            self.health.retaken_steps += 1;
        }
        self.time_s = t_end;
        self.health.record(&stats);
        self.check_finite(&stats, chemistry_advanced)?;
        self.odometry
            .update(centroid_m(&self.body, &self.state.config));
        Ok(stats)
    }

    /// The step from `t_start_s` to `t_end_s` in parts of `fractions` of dt, with the
    /// contacts detected anew before each part (before the first too when
    /// `detect_first`); the stats of all of them. Stops after a part whose state is not
    /// finite (the caller's check then names the step), and after one Newton did not
    /// converge when `stop_unconverged`.
    fn step_in_parts(
        &mut self,
        t_start_s: f64,
        t_end_s: f64,
        fractions: &[f64],
        detect_first: bool,
        stop_unconverged: bool,
        chemistry_advanced: bool,
    ) -> StepStats {
        let mut t = t_start_s;
        let mut merged: Option<StepStats> = None;
        for (k, fraction) in fractions.iter().enumerate() {
            if k > 0 || detect_first {
                self.detect_contacts();
            }
            let last = k + 1 == fractions.len();
            let t_next = if last {
                t_end_s
            } else {
                t + fraction * self.dt_s
            };
            let stats = self.mechanics_step(t_next, fraction * self.dt_s);
            let stats = merged.map_or(stats, |m| m.then(stats));
            merged = Some(stats);
            if self.first_non_finite(&stats, chemistry_advanced).is_some()
                || (stop_unconverged && !stats.converged)
            {
                break;
            }
            t = t_next;
        }
        merged.expect("at least one part")
    }

    /// Take the step from `start` (state and stepper history) to `t_end_s` again, cut into
    /// each of [`RETAKE_PARTS`] equal parts in turn until every part converges; the
    /// finest cut is taken whole whatever its parts do. The stats of the cut kept.
    fn retake_in_parts(
        &mut self,
        start: (BodyState, StepperHistory),
        t_start_s: f64,
        t_end_s: f64,
        chemistry_advanced: bool,
    ) -> StepStats {
        let mut kept = None;
        for (attempt, &parts) in RETAKE_PARTS.iter().enumerate() {
            let finest = attempt + 1 == RETAKE_PARTS.len();
            self.state.clone_from(&start.0);
            self.stepper.restore_history(start.1.clone());
            let fractions = vec![1.0 / parts as f64; parts];
            let stats = self.step_in_parts(
                t_start_s,
                t_end_s,
                &fractions,
                true,
                !finest,
                chemistry_advanced,
            );
            if stats.converged || self.first_non_finite(&stats, chemistry_advanced).is_some() {
                return stats;
            }
            kept = Some(stats);
        }
        kept.expect("at least one cut")
    }

    /// Detect the contacts at the current pose (with the water the gel faces pour into
    /// their films), if the scene has solids.
    fn detect_contacts(&mut self) {
        if let Some(world) = &mut self.collision {
            world.detect(
                &self.body,
                &self.state.config,
                &self.mech.length_m,
                &self.contact_law,
                &mut self.contacts,
            );
            pour_film_water(
                &mut self.contacts,
                self.chemistry.as_ref(),
                &self.contact_law,
                &self.state.config,
            );
        }
    }

    /// One implicit mechanics step of `dt_s` ending at `t_end_s`, under the contacts last
    /// detected.
    fn mechanics_step(&mut self, t_end_s: f64, dt_s: f64) -> StepStats {
        self.applied_field_t = self.field_at(t_end_s);
        let loads = Loads {
            field_t: self.applied_field_t,
            gravity_m_per_s2: self.gravity_m_per_s2,
            contact: self.collision.is_some().then_some(ContactLoads {
                points: &self.contacts,
                law: self.contact_law,
            }),
            fluid: self.fluid.as_ref(),
        };
        self.stepper.step(
            &self.body,
            &self.mech,
            self.material.damping_time_s,
            &mut self.state,
            &loads,
            dt_s,
            Dynamics::Inertial,
            &self.newton,
        )
    }

    /// Run until sim time reaches `until_s`, calling `after_step` after every step.
    pub fn run_until(
        &mut self,
        until_s: f64,
        mut after_step: impl FnMut(&Simulation),
    ) -> Result<(), SimError> {
        while self.time_s + 0.5 * self.dt_s < until_s {
            self.step()?;
            after_step(self);
        }
        Ok(())
    }

    /// Stop the run at the first quantity of the step just taken that is not finite: the
    /// Newton solve, every piece's pose and velocities, rest shape and length, the contact
    /// forces, the applied field and the SP fractions (everything an observation is made
    /// of, so no observation of a run that passed this check holds a NaN).
    fn check_finite(&self, stats: &StepStats, chemistry_advanced: bool) -> Result<(), SimError> {
        self.first_non_finite(stats, chemistry_advanced)
            .map_or(Ok(()), |quantity| {
                Err(SimError::Diverged {
                    step: self.health.steps,
                    time_s: self.time_s,
                    quantity,
                })
            })
    }

    /// The first quantity that is not finite (the SP fractions only when the chemistry
    /// stepped: they change nowhere else).
    fn first_non_finite(&self, stats: &StepStats, chemistry_advanced: bool) -> Option<String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !stats.residual.is_finite() {
            return Some("the Newton residual (gradient of the step's potential)".into());
        }
        if stats.update_norm.is_nan() {
            return Some("the Newton update (no shift made the Newton matrix definite)".into());
        }
        let s = &self.state;
        let rest = self.rest_shapes();
        for (i, rest) in rest.iter().enumerate() {
            let checks: [(&str, &[f64]); 7] = [
                ("position", s.config.position_m[i].as_slice()),
                ("orientation", s.config.orientation[i].coords.as_slice()),
                ("velocity", s.velocity_m_per_s[i].as_slice()),
                (
                    "angular velocity",
                    s.angular_velocity_rad_per_s[i].as_slice(),
                ),
                (
                    "rest curvature",
                    std::slice::from_ref(&rest.curvature_per_m),
                ),
                (
                    "rest axial strain",
                    std::slice::from_ref(&rest.axial_strain),
                ),
                ("length", std::slice::from_ref(&self.mech.length_m[i])),
            ];
            if let Some((name, _)) = checks.iter().find(|(_, v)| !finite(v)) {
                return Some(format!("the {name} of piece {i}"));
            }
        }
        if let Some(c) = self
            .contacts
            .iter()
            .find(|c| !(c.lagged_normal_force_n.is_finite() && finite(c.normal.as_slice())))
        {
            return Some(format!("the contact force on piece {}", c.piece));
        }
        if !finite(self.applied_field_t.as_slice()) {
            return Some("the applied field".into());
        }
        let sp = self
            .chemistry
            .as_ref()
            .filter(|_| chemistry_advanced)
            .map(|c| c.mean_sp())
            .unwrap_or_default();
        sp.iter()
            .position(|r| !r.is_finite())
            .map(|i| format!("the SP fraction of piece {i}"))
    }

    /// The observable state now.
    pub fn observe(&self) -> Observation {
        let sp = self.chemistry.as_ref().map_or(0.0, |c| {
            let per_segment = c.mean_sp();
            let active: Vec<f64> = per_segment
                .iter()
                .zip(&self.body.segments)
                .filter(|(_, s)| s.photoactive)
                .map(|(v, _)| *v)
                .collect();
            active.iter().sum::<f64>() / active.len().max(1) as f64
        });
        observe(
            &self.body,
            &self.mech,
            &self.state,
            &self.odometry,
            self.time_s,
            self.applied_field_t,
            sp,
        )
    }

    /// Applied field at sim time `t_s`, T.
    fn field_at(&self, t_s: f64) -> Vector3<f64> {
        self.field.at(t_s - self.field_origin_s)
    }

    /// Apply a drive command; it takes effect at the next step. A rejected command
    /// changes nothing.
    pub fn apply(&mut self, mut command: Command) -> Result<(), CommandError> {
        command.validate().map_err(CommandError::Invalid)?;
        match command {
            Command::Light(light) => {
                let Some(chem) = &mut self.chemistry else {
                    return Err(CommandError::Unavailable(
                        "light: photochemistry is off in this scene (it has no light source \
                         and no lit start); set models.photochemistry: on"
                            .into(),
                    ));
                };
                let adds = !self.lights.iter().any(|l| l.name == light.name);
                if adds && self.lights.len() >= MAX_LIGHT_SOURCES {
                    let names: Vec<&str> = self.lights.iter().map(|l| l.name.as_str()).collect();
                    return Err(CommandError::Unavailable(format!(
                        "light.source {:?}: the robot has {MAX_LIGHT_SOURCES} light sources \
                         ({}), the most it takes; set one of them instead",
                        light.name,
                        names.join(", ")
                    )));
                }
                chem.wake(self.time_s);
                self.stepper.forget_history();
                let source = build::light_source(&light);
                // A command for a source the robot does not have adds it: documented
                // (gelsim_msgs/LightCommand, `Command::Light`), so that a planner can bring
                // in a light the scene lacks.
                match self.lights.iter_mut().find(|l| l.name == source.name) {
                    Some(existing) => *existing = source,
                    None => self.lights.push(source),
                }
            }
            Command::Field(spec) => {
                if !self.submodels.magnetics.active {
                    return Err(CommandError::Unavailable(
                        "field: magnetics is off in this scene; set models.magnetics: on".into(),
                    ));
                }
                self.field = build::field_program(&spec);
                self.field_origin_s = self.time_s;
                self.stepper.forget_history();
            }
        }
        Ok(())
    }

    /// Names of the light sources, the scene's first, then those added by commands.
    pub fn light_names(&self) -> impl Iterator<Item = &str> {
        self.lights.iter().map(|l| l.name.as_str())
    }

    /// Propagation direction of the light source `name`, if the simulation has it.
    pub fn light_direction(&self, name: &str) -> Option<[f64; 3]> {
        self.lights
            .iter()
            .find(|l| l.name == name)
            .map(|l| l.direction.into())
    }

    /// Sim time, s.
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Mechanics step, s.
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Sub-model decisions.
    pub fn submodels(&self) -> &SubModels {
        &self.submodels
    }

    /// The mechanics step's time discretisation (`solver.integrator` resolved).
    pub fn scheme(&self) -> crate::model::integrator::Scheme {
        self.stepper.scheme()
    }

    /// The scheme as the CLI reports it: its name, and how a landing or lift-off step is
    /// cut when it is (`auto`).
    pub fn scheme_description(&self) -> String {
        if self.refine_contact_events {
            let cut: Vec<String> = CONTACT_EVENT_SUBSTEPS
                .iter()
                .map(|f| format!("{f}"))
                .collect();
            format!(
                "{}, steps where contacts change cut into {} of dt",
                self.scheme(),
                cut.join(", ")
            )
        } else {
            self.scheme().to_string()
        }
    }

    /// Solver totals.
    pub fn health(&self) -> SolverHealth {
        self.health
    }

    /// The rod network.
    pub fn body(&self) -> &Body {
        &self.body
    }

    /// Current configuration.
    pub fn configuration(&self) -> &Configuration {
        &self.state.config
    }

    /// Current rest shape of every piece.
    pub fn rest_shapes(&self) -> &[RestShapeState] {
        self.chemistry
            .as_ref()
            .map_or(&self.flat_rest, |c| c.rest())
    }

    /// Sim time at which the rest shape froze because swelling settled under constant
    /// light (chemistry then costs nothing per step), s.
    pub fn rest_shape_frozen_at_s(&self) -> Option<f64> {
        self.chemistry.as_ref().and_then(|c| c.frozen_at_s())
    }

    /// Contact points found at the start of the last step.
    pub fn contacts(&self) -> &[ContactPoint] {
        &self.contacts
    }

    /// Mechanical energy now under the field acting and gravity (contact and bubble
    /// terms left out), J.
    pub fn energy(&self) -> Energy {
        let loads = Loads {
            field_t: self.applied_field_t,
            gravity_m_per_s2: self.gravity_m_per_s2,
            contact: None,
            fluid: self.fluid.as_ref(),
        };
        energy(&self.body, &self.mech, &self.state, &loads)
    }

    /// Current mechanics (lengths, joint parameters).
    pub fn mechanics(&self) -> &Mechanics {
        &self.mech
    }
}

/// Set the water the gel faces pour into each contact's squeeze film (in a liquid, with
/// chemistry): the film then resists only the gap opening beyond it.
fn pour_film_water(
    points: &mut [ContactPoint],
    chemistry: Option<&Chemistry>,
    law: &ContactLaw,
    config: &Configuration,
) {
    let Some(chem) = chemistry.filter(|_| law.film_viscosity_pa_s.is_some()) else {
        return;
    };
    let rates = chem.water_rate_m_per_s();
    for point in points {
        point.film_inflow_m_per_s = point.film_inflow_m_per_s(&config.orientation, rates);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The text of the shipped scene `launch_configs/<name>.yaml`.
    fn shipped_yaml(name: &str) -> String {
        let path = format!("{}/launch_configs/{name}.yaml", env!("CARGO_MANIFEST_DIR"));
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
    }

    /// The shipped scene `name`, built.
    fn shipped(name: &str) -> Simulation {
        Simulation::from_scene(&Scene::from_yaml_str(&shipped_yaml(name)).unwrap()).unwrap()
    }

    /// Lit from below, a sheet gives water off through its lit bottom face only (the
    /// unbleached sheet is optically thick: its top half stays dark), the rigid hub
    /// included, and the floor contacts under the hub take that rate into their film.
    #[test]
    fn the_lit_face_pours_its_water_into_the_film_it_lies_on() {
        let mut sim = shipped("walker_sp2_transient");
        sim.run_until(10.0, |_| {}).unwrap();
        let rates = sim.chemistry.as_ref().unwrap().water_rate_m_per_s();
        for (i, rate) in rates.iter().enumerate() {
            assert!(rate.bottom > 0.0, "piece {i} gives no water: {rate:?}");
            // The bleached layer is at most ΨΦt/c_ref ≈ 47 µm deep by 10 s (every photon
            // absorbed, none recovered), so at most e^{−(250 − 47)/7.2} ≈ e^{−28} of the
            // light reaches the mid-plane: the top half does not bleach.
            assert!(rate.top.abs() < 1e-9 * rate.bottom, "piece {i}: {rate:?}");
        }
        let under_hub: Vec<_> = sim
            .contacts
            .iter()
            .filter(|c| c.piece == 0 && c.partner_piece().is_none())
            .collect();
        assert!(!under_hub.is_empty(), "the hub lies on the floor at 10 s");
        for c in under_hub {
            assert_eq!(c.film_inflow_m_per_s, rates[0].bottom);
        }
    }

    /// The pruned detection (rapier's broad phase at the pieces' scale, issue 7) hands the
    /// model the very contact points, bit for bit, of rapier's `CollisionPipeline`, which
    /// kept every pair of pieces in its narrow phase (both listed by piece and partner;
    /// the old code listed them in rapier's pair order): on the lit walker on its floor and
    /// on a strip curling into a closed shape against itself (shipped `strip_curl_bright`,
    /// the stability suite's case: `strip_lit` at 4800 mW/cm² with τ_sw = 10 s), at every
    /// step, with far fewer narrow-phase pairs.
    #[test]
    fn pruned_detection_finds_the_collision_pipelines_points() {
        let curl = shipped_yaml("strip_curl_bright");
        // (scene, steps, fewest steps with contact points, whether it has a floor): the
        // walker stands on its floor but for brief hops as it rocks (984 of 1000 steps
        // touch); the strip's ends meet after about 6 s.
        for (yaml, steps, touching, has_floor) in [
            (shipped_yaml("walker_floor_lit"), 1000, 900, true),
            (curl, 800, 100, false),
        ] {
            // One detection per step, at its start: no contact-event sub-steps.
            let mut scene = Scene::from_yaml_str(&yaml).unwrap();
            scene.solver.integrator = Integrator::Bdf2;
            let mut sim = Simulation::from_scene(&scene).unwrap();
            let mut reference = sim.collision.clone().expect("detects contacts");
            let mut points = Vec::new();
            let (mut steps_touching, mut pairs, mut reference_pairs) = (0, 0, 0);
            let (mut manifolds, mut reference_manifolds) = (0, 0);
            for step in 0..steps {
                let start = sim.state.config.clone();
                sim.step().unwrap();
                // The step detected at its start, with the piece lengths it stepped with.
                reference.detect_through_collision_pipeline(
                    &sim.body,
                    &start,
                    &sim.mech.length_m,
                    &sim.contact_law,
                    &mut points,
                );
                pour_film_water(
                    &mut points,
                    sim.chemistry.as_ref(),
                    &sim.contact_law,
                    &start,
                );
                assert_eq!(points, sim.contacts, "step {step}");
                steps_touching += usize::from(!points.is_empty());
                pairs += sim.collision.as_ref().unwrap().narrow_phase_pairs();
                reference_pairs += reference.narrow_phase_pairs();
                manifolds += sim.collision.as_ref().unwrap().obstacle_manifolds();
                reference_manifolds += reference.obstacle_manifolds();
            }
            assert!(
                steps_touching >= touching,
                "{steps_touching} steps touching"
            );
            assert!(
                3 * pairs < reference_pairs,
                "{pairs} vs {reference_pairs} pairs"
            );
            if has_floor {
                // Every piece pairs with the unbounded floor in both; those that rock off it
                // get no manifold from it here (PlaneReach): 3379 against 25000 in 1000 steps.
                assert!(
                    manifolds < reference_manifolds,
                    "{manifolds} vs {reference_manifolds} floor manifolds"
                );
            }
        }
    }

    /// The guard names each kind of quantity it checks, with the piece.
    #[test]
    fn the_guard_names_the_quantity_and_the_piece() {
        let mut sim = shipped("walker_floor_dark");
        let stats = sim.step().unwrap();
        assert!(!sim.contacts().is_empty(), "the walker rests on the floor");
        let named = |sim: &Simulation| sim.first_non_finite(&stats, true);
        assert_eq!(named(&sim), None);
        type Spoil = fn(&mut Simulation);
        let corrupt: [(Spoil, &str); 4] = [
            (
                |s| s.state.velocity_m_per_s[3].x = f64::NAN,
                "the velocity of piece 3",
            ),
            (
                |s| s.state.angular_velocity_rad_per_s[2].z = f64::INFINITY,
                "the angular velocity of piece 2",
            ),
            (
                |s| s.contacts[0].lagged_normal_force_n = f64::NAN,
                "the contact force on piece",
            ),
            (|s| s.applied_field_t.y = f64::NAN, "the applied field"),
        ];
        for (spoil, name) in corrupt {
            let mut bad = sim.clone();
            spoil(&mut bad);
            let found = named(&bad).unwrap_or_default();
            assert!(found.starts_with(name), "{found:?} for {name:?}");
        }
        let diverged = StepStats {
            residual: f64::NAN,
            ..stats
        };
        assert!(
            sim.first_non_finite(&diverged, false)
                .is_some_and(|q| q.contains("Newton residual"))
        );
    }
}
