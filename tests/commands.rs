//! Drive commands at run time (the interface every adapter uses): they take effect at the
//! next step, a bad one is rejected with the field and the allowed range, and the run
//! goes on unchanged.

use gelsim::scene::{Command, FieldSpec, Light, MAX_LIGHT_SOURCES, Scene};
use gelsim::sim::submodels::Drive;
use gelsim::sim::{CommandError, Simulation};

/// A free strip in vacuum with one light source named `bottom`, initially dark.
const DARK: &str = r#"
name: commanded strip
duration_s: 10
robot: {kind: strip, length_m: 0.01, width_m: 0.002, thickness_m: 0.0005, segments: 8}
material: {preset: sp1, swelling_time_s: 2}
lights:
  - {name: bottom, direction: [0, 0, 1], intensity_w_per_m2: 0}
environment: {gravity_m_per_s2: [0, 0, 0]}
solver: {dt_s: 0.01, chemistry_dt_s: 0.1}
"#;

fn commanded() -> Simulation {
    Simulation::from_scene_for(&Scene::from_yaml_str(DARK).unwrap(), Drive::Commanded).unwrap()
}

fn field(yaml: &str) -> FieldSpec {
    serde_norway::from_str(yaml).unwrap()
}

#[test]
fn commanded_scene_models_what_commands_can_switch_on() {
    let sim = commanded();
    assert!(sim.submodels().photochemistry.active);
    assert!(sim.submodels().magnetics.active);
    // Run as written, the same scene models neither.
    let scripted = Simulation::from_scene(&Scene::from_yaml_str(DARK).unwrap()).unwrap();
    assert!(!scripted.submodels().photochemistry.active);
    assert!(!scripted.submodels().magnetics.active);
}

#[test]
fn a_light_command_bends_the_strip() {
    let mut sim = commanded();
    sim.run_until(1.0, |_| {}).unwrap();
    assert!(
        sim.rest_shapes()[4].curvature_per_m.abs() < 1e-20,
        "dark: flat"
    );
    sim.apply(Command::Light(Light::new(
        "bottom",
        [0.0, 0.0, 2.0],
        960.0,
        None,
    )))
    .unwrap();
    sim.run_until(20.0, |_| {}).unwrap();
    // Lit from below, it curls toward the light (κ < 0 curls toward the bottom face).
    assert!(sim.rest_shapes()[4].curvature_per_m < -10.0);
}

/// A light command for a source the scene does not have adds it (documented in
/// gelsim_msgs/LightCommand): the new source lights the strip from its side, the scene's
/// own source is kept, and a second command for the new name changes it, adding no other.
#[test]
fn a_light_command_for_a_new_source_adds_it() {
    let mut sim = commanded();
    sim.apply(Command::Light(Light::new(
        "top",
        [0.0, 0.0, -3.0],
        960.0,
        None,
    )))
    .unwrap();
    assert_eq!(sim.light_names().collect::<Vec<_>>(), ["bottom", "top"]);
    assert_eq!(sim.light_direction("top"), Some([0.0, 0.0, -1.0]));
    assert_eq!(sim.light_direction("bottom"), Some([0.0, 0.0, 1.0]));
    sim.run_until(20.0, |_| {}).unwrap();
    // Lit from above it curls the other way from a_light_command_bends_the_strip's
    // (κ > 0 curls toward the top face).
    let kappa = sim.rest_shapes()[4].curvature_per_m;
    assert!(kappa > 10.0, "{kappa}");
    sim.apply(Command::Light(Light::new(
        "top",
        [0.0, 0.0, -1.0],
        0.0,
        None,
    )))
    .unwrap();
    assert_eq!(sim.light_names().count(), 2, "changed, not added again");
}

#[test]
fn a_field_command_starts_at_the_next_step_with_its_own_time_origin() {
    let mut sim = commanded();
    sim.run_until(0.5, |_| {}).unwrap();
    sim.apply(Command::Field(field(
        "{kind: rotating, amplitude_t: 0.01, frequency_hz: 1, plane: xy}",
    )))
    .unwrap();
    assert_eq!(
        sim.observe().field_t,
        [0.0; 3],
        "nothing changes before the next step"
    );
    sim.step().unwrap();
    // One step (10 ms) into the program: B = A (cos φ, sin φ, 0), φ = 2π f dt.
    let phi = 2.0 * std::f64::consts::PI * 0.01;
    let b = sim.observe().field_t;
    assert!((b[0] - 0.01 * phi.cos()).abs() < 1e-15 && (b[1] - 0.01 * phi.sin()).abs() < 1e-15);
}

#[test]
fn bad_commands_are_rejected_with_field_and_range_and_change_nothing() {
    let mut sim = commanded();
    sim.run_until(0.2, |_| {}).unwrap();
    let before = sim.observe();
    let err = sim
        .apply(Command::Light(Light::new(
            "bottom",
            [0.0, 0.0, 1.0],
            f64::NAN,
            None,
        )))
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "light.intensity_w_per_m2 = NaN: must be a finite number in [0, 1e6] W/m²"
    );
    let err = sim
        .apply(Command::Field(field(
            "{kind: rotating, amplitude_t: 5, frequency_hz: 1, plane: xy}",
        )))
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "field.amplitude_t = 5: must be in [0, 1] T"
    );
    let err = sim
        .apply(Command::Light(Light::new(
            "bottom",
            [0.0, 0.0, 0.0],
            10.0,
            None,
        )))
        .unwrap_err();
    assert!(matches!(err, CommandError::Invalid(_)));
    assert!(err.to_string().starts_with("light.direction"), "{err}");
    // Nothing changed: the run goes on as before.
    assert_eq!(sim.observe(), before);
    sim.run_until(0.4, |_| {}).unwrap();
}

/// Commands may add light sources up to MAX_LIGHT_SOURCES in all; one more is refused,
/// naming the sources to set instead, and changes nothing; an existing one is still set.
#[test]
fn commands_add_light_sources_up_to_the_limit() {
    let mut sim = commanded();
    let light = |name: String, w: f64| Command::Light(Light::new(&name, [0.0, 0.0, 1.0], w, None));
    for k in 1..MAX_LIGHT_SOURCES {
        sim.apply(light(format!("extra{k}"), 0.0)).unwrap();
    }
    assert_eq!(sim.light_names().count(), MAX_LIGHT_SOURCES);
    sim.step().unwrap();
    let before = sim.observe();
    let err = sim.apply(light("one_more".into(), 10.0)).unwrap_err();
    assert!(matches!(err, CommandError::Unavailable(_)));
    let text = err.to_string();
    assert!(
        text.starts_with(&format!(
            "light.source \"one_more\": the robot has {MAX_LIGHT_SOURCES} light sources (bottom, extra1,"
        )) && text.ends_with("the most it takes; set one of them instead"),
        "{text}"
    );
    assert_eq!(sim.light_names().count(), MAX_LIGHT_SOURCES);
    assert_eq!(sim.observe(), before);
    sim.apply(light("extra3".into(), 10.0)).unwrap();
}

/// A scene may hold at most MAX_LIGHT_SOURCES light sources.
#[test]
fn a_scene_with_too_many_light_sources_is_refused() {
    let lights: String = (0..=MAX_LIGHT_SOURCES)
        .map(|k| format!("  - {{name: l{k}, direction: [0, 0, 1], intensity_w_per_m2: 0}}\n"))
        .collect();
    let yaml = DARK.replace(
        "  - {name: bottom, direction: [0, 0, 1], intensity_w_per_m2: 0}\n",
        &lights,
    );
    let err = Scene::from_yaml_str(&yaml).unwrap_err().to_string();
    assert!(
        err.contains(&format!(
            "lights = {} sources: must hold at most {MAX_LIGHT_SOURCES} light sources",
            MAX_LIGHT_SOURCES + 1
        )),
        "{err}"
    );
}

#[test]
fn commands_the_scene_cannot_model_are_refused() {
    let mut scripted = Simulation::from_scene(&Scene::from_yaml_str(DARK).unwrap()).unwrap();
    let err = scripted
        .apply(Command::Field(field(
            "{kind: constant, vector_t: [0, 0, 0.01]}",
        )))
        .unwrap_err();
    assert!(matches!(err, CommandError::Unavailable(_)));
    assert!(err.to_string().contains("models.magnetics"), "{err}");
}

/// A light command acts the same whenever it lands: a rest shape frozen in the dark does
/// not replay the chemistry steps it skipped.
#[test]
fn a_light_command_acts_the_same_whenever_it_arrives() {
    let after_command = |at_s: f64| {
        let mut sim = commanded();
        sim.run_until(at_s, |_| {}).unwrap();
        sim.apply(Command::Light(Light::new(
            "bottom",
            [0.0, 0.0, 1.0],
            960.0,
            None,
        )))
        .unwrap();
        sim.run_until(at_s + 0.5, |_| {}).unwrap();
        (
            sim.observe().mean_sp_fraction,
            sim.rest_shapes()[4].curvature_per_m,
        )
    };
    let (early, late) = (after_command(1.0), after_command(20.0));
    // Same exposure (0.5 s, 5 chemistry steps) from the same dark state.
    assert_eq!(early, late, "{early:?} vs {late:?}");
}
