//! Scene files: the valid base parses; each kind of mistake is rejected with a message that
//! names the key and the allowed range.

use std::path::Path;

use gelsim::scene::{Clamp, FieldSpec, Plane, Program, Robot, Scene, SceneError, Sense, Switch};

/// A valid scene; every bad scene below is this text with one edit.
const BASE: &str = r#"
name: "strip, lit"
duration_s: 60
robot:
  kind: strip
  length_m: 0.03
  width_m: 0.005
  thickness_m: 0.0005
  segments: 20
  clamp: root
material:
  preset: sp1
lights:
  - name: bottom
    direction: [0, 0, 2]
    intensity_w_per_m2: 960
    start_s: 0
    stop_s: 600
  - name: side
    direction: [1, 0, 0]
    intensity_mw_per_cm2: 23.5
    spot: {center_m: [0, 0], radius_m: 0.004}
field:
  kind: rotating
  amplitude_t: 0.01
  frequency_hz: 1
  plane: xy
solver:
  dt_s: 0.001
  chemistry_dt_s: 0.1
"#;

/// BASE with the one occurrence of `from` replaced by `to`.
fn edit(from: &str, to: &str) -> String {
    assert_eq!(
        BASE.matches(from).count(),
        1,
        "{from:?} must occur once in BASE"
    );
    BASE.replacen(from, to, 1)
}

/// The error's one-line message; panics if the scene loads.
fn error(text: &str) -> String {
    match Scene::from_yaml_str(text) {
        Ok(_) => panic!("scene should be rejected:\n{text}"),
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.contains('\n'), "message must be one line: {msg}");
            msg
        }
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    for part in parts {
        assert!(msg.contains(part), "{msg:?} should mention {part:?}");
    }
}

// ---- the valid scenes ----

#[test]
fn base_parses() {
    let scene = Scene::from_yaml_str(BASE).unwrap();
    assert_eq!(scene.name, "strip, lit");
    assert_eq!(scene.duration_s, 60.0);
    let Robot::Strip(strip) = &scene.robot else {
        panic!("expected a strip")
    };
    assert_eq!((strip.length_m, strip.segments), (0.03, 20));
    assert_eq!(strip.clamp, Clamp::Root);
    assert_eq!(scene.lights.len(), 2);
    assert_eq!(
        scene.lights[0].direction,
        [0.0, 0.0, 1.0],
        "normalised on load"
    );
    assert_eq!(scene.lights[0].intensity_w_per_m2(), 960.0);
    assert_eq!(scene.material().name, "sp1");
}

#[test]
fn milliwatt_per_square_centimetre_is_ten_watt_per_square_metre() {
    let scene = Scene::from_yaml_str(BASE).unwrap();
    assert!((scene.lights[1].intensity_w_per_m2() - 235.0).abs() < 1e-12);
    let yaml = scene.to_yaml();
    assert!(
        !yaml.contains("intensity_mw_per_cm2"),
        "echo is in W/m²:\n{yaml}"
    );
}

#[test]
fn defaults_apply() {
    let scene = Scene::from_yaml_str(BASE).unwrap();
    let Robot::Strip(strip) = &scene.robot else {
        panic!("expected a strip")
    };
    assert_eq!(strip.wire_angle_deg, 0.0);
    assert_eq!(strip.position_m, [0.0; 3]);
    assert_eq!(strip.heading_deg, 0.0);
    assert_eq!(scene.description, None);
    assert_eq!(scene.lights[1].start_s, 0.0);
    assert_eq!(scene.lights[1].stop_s, None);
    assert_eq!(scene.environment.gravity_m_per_s2, [0.0, 0.0, -9.80665]);
    assert_eq!(scene.solver.chemistry_layers, 40);
    assert_eq!(scene.solver.first_layer_m, 1e-6);
    assert_eq!(scene.solver.newton_tolerance, 1e-9);
    assert_eq!(scene.solver.max_newton_iterations, 50);
    assert_eq!(scene.models.photochemistry, Switch::Auto);
    assert_eq!(scene.models.gravity, Switch::Auto);
    let FieldSpec::Rotating(r) = &scene.field else {
        panic!("expected a rotating field")
    };
    assert_eq!((r.phase_deg, r.sense), (0.0, Sense::Ccw));
    assert_eq!(r.plane(), Some(Plane::Xy));
    assert_eq!(r.basis(), ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]));

    let no_field = edit(
        "field:\n  kind: rotating\n  amplitude_t: 0.01\n  frequency_hz: 1\n  plane: xy\n",
        "",
    );
    assert_eq!(
        Scene::from_yaml_str(&no_field).unwrap().field,
        FieldSpec::Off
    );
}

#[test]
fn round_trip_through_yaml_is_equal() {
    for scene in [
        Scene::from_yaml_str(BASE).unwrap(),
        Scene::load(Path::new("tests/data/walker_lit.yaml")).unwrap(),
        Scene::load(Path::new("tests/data/strip_program.yaml")).unwrap(),
    ] {
        let yaml = scene.to_yaml();
        let again = Scene::from_yaml_str(&yaml)
            .unwrap_or_else(|e| panic!("echo must re-parse: {e}\n{yaml}"));
        assert_eq!(again, scene, "{yaml}");
    }
}

#[test]
fn fixtures_load_and_normalise() {
    let walker = Scene::load(Path::new("tests/data/walker_lit.yaml")).unwrap();
    assert!(matches!(walker.robot, Robot::Walker(_)));
    assert_eq!(walker.models.photochemistry, Switch::On);
    assert!((walker.lights[0].intensity_w_per_m2() - 235.0).abs() < 1e-12);

    let program = Scene::load(Path::new("tests/data/strip_program.yaml")).unwrap();
    let FieldSpec::Program(Program { steps, repeat }) = &program.field else {
        panic!("expected a program")
    };
    assert!(*repeat);
    assert_eq!(steps.len(), 4);
    let FieldSpec::Oscillating(o) = &steps[1].field else {
        panic!("expected an oscillating step")
    };
    assert_eq!(o.axis, [0.0, 0.0, 1.0]);
    let FieldSpec::Rotating(r) = &steps[2].field else {
        panic!("expected a rotating step")
    };
    assert_eq!(r.sense, Sense::Cw);
    assert_eq!(
        r.basis(),
        ([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
        "Gram–Schmidt"
    );
    assert_eq!(program.material().name, "pa");
}

#[test]
fn material_overrides_apply() {
    let text = edit(
        "preset: sp1\n",
        "preset: sp1\n  shear_modulus_pa: 3000\n  swelling_time_s: 100\n",
    );
    let m = Scene::from_yaml_str(&text).unwrap().material();
    assert_eq!(m.reference_shear_modulus_pa, Some(3000.0));
    assert_eq!(m.swelling_time_s, 100.0);
    assert_eq!(
        m.quantum_yield,
        gelsim::model::material::Material::sp1().quantum_yield
    );
}

// ---- bad scenes: one kind each ----

#[test]
fn length_out_of_range_names_key_value_and_range() {
    let msg = error(&edit("length_m: 0.03", "length_m: -0.01"));
    assert_eq!(msg, "robot.length_m = -0.01: must be in (0, 1] m");
}

#[test]
fn unknown_key_in_another_unit_gets_a_hint() {
    let msg = error(&edit("length_m: 0.03", "length_mm: 30"));
    assert_mentions(
        &msg,
        &[
            "unknown field `length_mm`",
            "lengths are in metres: use `length_m`",
            "line",
        ],
    );
    let e = Scene::from_yaml_str(&edit("length_m: 0.03", "length_mm: 30")).unwrap_err();
    let SceneError::Syntax { line, hint, .. } = e else {
        panic!("expected a syntax error")
    };
    assert!(line.is_some());
    assert!(hint.is_some());
}

#[test]
fn unitless_intensity_key_lists_the_accepted_keys() {
    let msg = error(&edit("intensity_w_per_m2: 960", "intensity: 960"));
    assert_mentions(
        &msg,
        &[
            "unknown field `intensity`",
            "`intensity_w_per_m2` or `intensity_mw_per_cm2`",
        ],
    );
}

#[test]
fn unknown_top_level_key_is_rejected() {
    let msg = error(&edit("duration_s: 60", "duration_s: 60\nduration_min: 1"));
    assert_mentions(
        &msg,
        &[
            "unknown field `duration_min`",
            "times are in seconds: use `duration_s`",
        ],
    );
}

#[test]
fn missing_required_key() {
    let msg = error(&edit("duration_s: 60\n", ""));
    assert_mentions(&msg, &["missing field `duration_s`"]);
}

#[test]
fn wrong_type() {
    let msg = error(&edit("segments: 20", "segments: many"));
    assert_mentions(&msg, &["segments", "invalid type"]);
    let msg = error(&edit("segments: 20", "segments: 2.5"));
    assert_mentions(&msg, &["segments"]);
}

#[test]
fn non_finite_number() {
    let msg = error(&edit("width_m: 0.005", "width_m: .nan"));
    assert_eq!(
        msg,
        "robot.width_m = NaN: must be a finite number in (0, 1] m"
    );
    let msg = error(&edit("duration_s: 60", "duration_s: .inf"));
    assert_mentions(&msg, &["duration_s = inf", "(0, 1e6] s"]);
}

#[test]
fn zero_segments() {
    let msg = error(&edit("segments: 20", "segments: 0"));
    assert_eq!(msg, "robot.segments = 0: must be an integer in [1, 2000]");
}

#[test]
fn zero_direction() {
    let msg = error(&edit("direction: [0, 0, 2]", "direction: [0, 0, 0]"));
    assert_eq!(
        msg,
        "lights[0].direction = [0, 0, 0]: must be a non-zero vector"
    );
}

#[test]
fn both_intensity_keys() {
    let msg = error(&edit(
        "intensity_w_per_m2: 960",
        "intensity_w_per_m2: 960\n    intensity_mw_per_cm2: 96",
    ));
    assert_mentions(
        &msg,
        &[
            "lights[0]",
            "exactly one of intensity_w_per_m2",
            "both given",
        ],
    );
}

#[test]
fn neither_intensity_key() {
    let msg = error(&edit("    intensity_w_per_m2: 960\n", ""));
    assert_mentions(&msg, &["lights[0]", "exactly one of", "neither given"]);
}

#[test]
fn intensity_out_of_range_in_the_unit_written() {
    let msg = error(&edit(
        "intensity_mw_per_cm2: 23.5",
        "intensity_mw_per_cm2: 2e5",
    ));
    assert_eq!(
        msg,
        "lights[1].intensity_mw_per_cm2 = 2e5: must be in [0, 1e5] mW/cm²"
    );
    let msg = error(&edit("intensity_w_per_m2: 960", "intensity_w_per_m2: -1"));
    assert_eq!(
        msg,
        "lights[0].intensity_w_per_m2 = -1: must be in [0, 1e6] W/m²"
    );
}

#[test]
fn duplicate_light_names() {
    let msg = error(&edit("name: side", "name: bottom"));
    assert_eq!(
        msg,
        "lights[1].name = \"bottom\": duplicate light name (also lights[0].name)"
    );
}

#[test]
fn stop_not_after_start() {
    let msg = error(&edit("start_s: 0", "start_s: 600"));
    assert_eq!(
        msg,
        "lights[0].stop_s = 600: must be in (600, 1e6] s (after start_s)"
    );
}

#[test]
fn chemistry_step_shorter_than_mechanics_step() {
    let msg = error(&edit("chemistry_dt_s: 0.1", "chemistry_dt_s: 0.0005"));
    assert_eq!(
        msg,
        "solver.chemistry_dt_s = 0.0005: must be in [0.001, 100] s (at least solver.dt_s)"
    );
}

#[test]
fn first_layer_not_thinner_than_the_sheet() {
    let msg = error(&edit(
        "chemistry_dt_s: 0.1",
        "chemistry_dt_s: 0.1\n  first_layer_m: 0.0005",
    ));
    assert_eq!(
        msg,
        "solver.first_layer_m = 0.0005: must be in (0, 0.0005) m (thinner than robot.thickness_m)"
    );
}

#[test]
fn material_overrides_have_upper_bounds() {
    let msg = error(&edit(
        "preset: sp1",
        "preset: sp1\n  reinforcement_gamma: 1e6\n  damping_time_s: 1e9",
    ));
    assert_mentions(
        &msg,
        &[
            "2 problems",
            "material.reinforcement_gamma = 1e6: must be in [0, 10000]",
            "material.damping_time_s = 1e9: must be in [0, 1000] s",
        ],
    );
}

#[test]
fn unknown_integrator_lists_the_integrators() {
    let msg = error(&edit(
        "chemistry_dt_s: 0.1",
        "chemistry_dt_s: 0.1\n  integrator: rk4",
    ));
    assert_mentions(
        &msg,
        &[
            "solver.integrator",
            "rk4",
            "`auto`, `backward_euler`, `bdf2`",
        ],
    );
}

#[test]
fn unknown_preset_lists_the_presets() {
    let msg = error(&edit("preset: sp1", "preset: sp9"));
    assert_eq!(
        msg,
        "material.preset = \"sp9\": unknown preset; expected one of sp1, sp1_walker, sp2, sp2_walker, pa"
    );
}

#[test]
fn material_override_out_of_range() {
    let msg = error(&edit(
        "preset: sp1\n",
        "preset: sp1\n  quantum_yield: 1.5\n",
    ));
    assert_eq!(msg, "material.quantum_yield = 1.5: must be in (0, 1]");
}

#[test]
fn empty_program() {
    let field = "field:\n  kind: rotating\n  amplitude_t: 0.01\n  frequency_hz: 1\n  plane: xy\n";
    let msg = error(&edit(field, "field:\n  kind: program\n  steps: []\n"));
    assert_eq!(msg, "field.steps = []: must list at least one step");
}

#[test]
fn nested_program_and_bad_step() {
    let field = "field:\n  kind: rotating\n  amplitude_t: 0.01\n  frequency_hz: 1\n  plane: xy\n";
    let program = "field:\n  kind: program\n  steps:\n    - {duration_s: 0, field: {kind: off}}\n    - {duration_s: 1, field: {kind: program, steps: []}}\n";
    let msg = error(&edit(field, program));
    assert_mentions(
        &msg,
        &[
            "field.steps[0].duration_s = 0: must be in (0, 1e6] s",
            "field.steps[1].field.kind = program: a program step must not itself be a program",
        ],
    );
}

#[test]
fn parallel_basis_vectors() {
    let msg = error(&edit(
        "plane: xy",
        "basis_u: [1, 0, 0]\n  basis_v: [-2, 0, 0]",
    ));
    assert_eq!(
        msg,
        "field.basis_v = [-1, 0, 0]: must not be parallel to basis_u"
    );
}

#[test]
fn plane_and_basis_together() {
    let msg = error(&edit(
        "plane: xy",
        "plane: xy\n  basis_u: [1, 0, 0]\n  basis_v: [0, 1, 0]",
    ));
    assert_mentions(&msg, &["field: give exactly one of `plane`"]);
}

#[test]
fn field_too_strong() {
    let msg = error(&edit("amplitude_t: 0.01", "amplitude_t: 2"));
    assert_eq!(msg, "field.amplitude_t = 2: must be in [0, 1] T");
    let field = "field:\n  kind: rotating\n  amplitude_t: 0.01\n  frequency_hz: 1\n  plane: xy\n";
    let msg = error(&edit(
        field,
        "field: {kind: constant, vector_t: [1, 1, 0]}\n",
    ));
    assert_mentions(&msg, &["field.vector_t = [1, 1, 0]", "<= 1 T"]);
}

#[test]
fn unknown_kind() {
    let msg = error(&edit("kind: strip", "kind: snake"));
    assert_mentions(&msg, &["unknown variant `snake`", "strip", "walker"]);
}

#[test]
fn empty_name() {
    let msg = error(&edit("name: \"strip, lit\"", "name: \"\""));
    assert_eq!(msg, "name = \"\": must be a non-empty name");
}

#[test]
fn non_finite_gravity() {
    let msg = error(&edit(
        "solver:",
        "environment:\n  gravity_m_per_s2: [0, 0, -.inf]\nsolver:",
    ));
    assert_eq!(
        msg,
        "environment.gravity_m_per_s2[2] = -inf: must be a finite number m/s²"
    );
}

#[test]
fn several_range_errors_are_reported_together() {
    let text = edit("length_m: 0.03", "length_m: -0.01")
        .replace("segments: 20", "segments: 0")
        .replace("dt_s: 0.001", "dt_s: 2")
        .replace("radius_m: 0.004", "radius_m: 0");
    let err = Scene::from_yaml_str(&text).unwrap_err();
    let keys: Vec<&str> = err.violations().iter().map(|v| v.key.as_str()).collect();
    assert_eq!(
        keys,
        [
            "robot.length_m",
            "robot.segments",
            "lights[1].spot.radius_m",
            "solver.dt_s"
        ]
    );
    assert_mentions(
        &err.to_string(),
        &["4 problems: robot.length_m = -0.01", "; solver.dt_s = 2"],
    );
}

#[test]
fn file_errors_name_the_path() {
    let missing = Path::new("tests/data/no_such_scene.yaml");
    let msg = Scene::load(missing).unwrap_err().to_string();
    assert_mentions(
        &msg,
        &["cannot read scene file", "tests/data/no_such_scene.yaml"],
    );

    let dir = std::env::temp_dir().join(format!("gelsim-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, edit("segments: 20", "segments: 0")).unwrap();
    let msg = Scene::load(&bad).unwrap_err().to_string();
    std::fs::remove_dir_all(&dir).unwrap();
    assert_mentions(&msg, &["bad.yaml: robot.segments = 0"]);
}

#[test]
fn walker_limits_and_thickness_cross_check() {
    let walker = std::fs::read_to_string("tests/data/walker_lit.yaml").unwrap();
    let text = walker
        .replace("segments_per_limb: 12", "segments_per_limb: 501")
        .replace("models:", "solver:\n  first_layer_m: 0.001\nmodels:");
    let msg = error(&text);
    assert_mentions(
        &msg,
        &[
            "robot.segments_per_limb = 501: must be an integer in [1, 500]",
            "solver.first_layer_m = 0.001: must be in (0, 0.0005) m",
        ],
    );
}

#[test]
fn zero_oscillation_axis_and_extra_keys_on_off() {
    let program = std::fs::read_to_string("tests/data/strip_program.yaml").unwrap();
    let msg = error(&program.replace("axis: [0, 0, 2]", "axis: [0, 0, 0]"));
    assert_eq!(
        msg,
        "field.steps[1].field.axis = [0, 0, 0]: must be a non-zero vector"
    );
    let msg = error(&program.replace("{kind: off}", "{kind: off, amplitude_t: 1}"));
    assert_mentions(
        &msg,
        &[
            "field.steps[3].field",
            "unknown field `amplitude_t`",
            "line",
        ],
    );
}

#[test]
fn pre_exposure_is_bounded_by_its_number_of_chemistry_steps() {
    // 1e6 chemistry steps at the scene's 0.1 s: at most 1e5 s; at 0.001 s, at most 1000 s.
    let text = edit("chemistry_dt_s: 0.1", "chemistry_dt_s: 0.001")
        .replace("solver:", "initial: {pre_exposure_s: 2000}\nsolver:");
    assert_eq!(
        error(&text),
        "initial.pre_exposure_s = 2000: must be in [0, 1000] s (at most 1e6 steps of \
         solver.chemistry_dt_s)"
    );
}
