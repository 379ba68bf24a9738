//! The README's ROS 2 lines, checked without a ROS 2 install (none exists for this
//! machine's Debian): every `ros2 topic pub` payload is filled in as `ros2 topic pub`
//! does (fields left out keep their zero defaults; an unknown field is an error), and the
//! node's own conversion and the scene's validation must accept the command; the launch
//! file's command line, evaluated with stand-ins for ROS 2's `launch` classes, must be
//! one that `gelsim node` runs.

#[path = "common/process.rs"]
mod process;

use gelsim::ros::convert;
use gelsim::ros::messages::{FieldCommand, LightCommand, MagneticField};
use gelsim::ros::node::WORLD_FRAME;
use gelsim::scene::{Command, Scene};
use gelsim::sim::Simulation;
use gelsim::sim::submodels::Drive;
use process::{gelsim, scratch, text};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_norway::Value;
use std::process::Command as Process;

const README: &str = include_str!("../README.md");

/// The README's shell lines that start with `prefix`, continuation lines joined.
fn readme_lines(prefix: &str) -> Vec<String> {
    README
        .replace("\\\n", " ")
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with(prefix))
        .map(String::from)
        .collect()
}

/// `ros2 topic pub --once TOPIC TYPE "YAML"` → (topic, type, YAML).
fn pub_parts(line: &str) -> (String, String, String) {
    let (head, yaml) = line.split_once('"').expect("a quoted YAML payload");
    let words: Vec<&str> = head.split_whitespace().collect();
    assert_eq!(words[..4], ["ros2", "topic", "pub", "--once"], "{line}");
    let yaml = yaml.strip_suffix('"').expect("the payload ends the line");
    (words[4].into(), words[5].into(), yaml.into())
}

/// Set every field of `given` in `into`, recursively; a field `into` lacks fails, with
/// its path.
fn fill(into: &mut Value, given: &Value, path: &str) {
    match (into, given) {
        (Value::Mapping(into), Value::Mapping(given)) => {
            for (key, value) in given {
                let name = key.as_str().expect("field names are strings");
                let field = into
                    .get_mut(name)
                    .unwrap_or_else(|| panic!("README: {path} has no field `{name}`"));
                fill(field, value, &format!("{path}.{name}"));
            }
        }
        (into, given) => *into = given.clone(),
    }
}

/// The message `ros2 topic pub` would send for `yaml`: the type's defaults, then `yaml`.
fn message<M: Default + Serialize + DeserializeOwned>(yaml: &str, type_name: &str) -> M {
    let mut value = serde_norway::to_value(M::default()).unwrap();
    let given: Value = serde_norway::from_str(yaml)
        .unwrap_or_else(|e| panic!("README: {type_name} payload is not YAML: {e}"));
    fill(&mut value, &given, type_name);
    serde_norway::from_value(value)
        .unwrap_or_else(|e| panic!("README: {type_name} payload has a wrongly typed field: {e}"))
}

/// The scene the README's launch line runs.
fn launched_scene() -> Scene {
    let line = &readme_lines("ros2 launch")[0];
    let scene = line
        .split_whitespace()
        .find_map(|w| w.strip_prefix("scene:="))
        .expect("the launch line names a scene");
    let path = format!("{}/{scene}", env!("CARGO_MANIFEST_DIR"));
    Scene::from_yaml_str(&std::fs::read_to_string(&path).unwrap()).unwrap()
}

#[test]
fn every_topic_pub_line_is_a_command_the_node_accepts() {
    let lines = readme_lines("ros2 topic pub");
    assert_eq!(lines.len(), 3, "field, light and magnetic_field: {lines:?}");
    let namespace = readme_lines("ros2 launch")[0]
        .split_whitespace()
        .find_map(|w| w.strip_prefix("namespace:="))
        .map(|ns| format!("/{ns}"))
        .expect("the launch line names a namespace");
    let mut sim = Simulation::from_scene_for(&launched_scene(), Drive::Commanded).unwrap();
    for line in &lines {
        let (topic, type_name, yaml) = pub_parts(line);
        let leaf = topic
            .strip_prefix(&format!("{namespace}/"))
            .unwrap_or_else(|| panic!("{topic} is not under the launched {namespace}"));
        let command: Command = match (leaf, type_name.as_str()) {
            ("field", "gelsim_msgs/msg/FieldCommand") => {
                convert::field_command(&message::<FieldCommand>(&yaml, &type_name), WORLD_FRAME)
                    .unwrap()
            }
            ("light", "gelsim_msgs/msg/LightCommand") => {
                let msg = message::<LightCommand>(&yaml, &type_name);
                convert::light_command(&msg, WORLD_FRAME, sim.light_direction(&msg.source)).unwrap()
            }
            ("magnetic_field", "sensor_msgs/msg/MagneticField") => convert::magnetic_field_command(
                &message::<MagneticField>(&yaml, &type_name),
                WORLD_FRAME,
            )
            .unwrap(),
            other => panic!("README publishes {other:?}, which the node does not subscribe"),
        };
        sim.apply(command)
            .unwrap_or_else(|e| panic!("README line rejected by the node: {line}: {e}"));
        // Each command takes effect at the next step.
        sim.step().unwrap();
    }
}

/// Minimal stand-ins for the `launch` classes the launch file uses: arguments keep their
/// defaults unless given as `name:=value`, and the command line is printed as JSON.
const LAUNCH_STUB: &str = r#"
import json, os, sys, types
overrides = dict(a.split(":=", 1) for a in sys.argv[2:])
class LaunchConfiguration:
    def __init__(self, name): self.name = name
class EnvironmentVariable:
    def __init__(self, name, default_value=""): self.value = os.environ.get(name, default_value)
class DeclareLaunchArgument:
    def __init__(self, name, default_value=None, description=""): self.name, self.default = name, default_value
class ExecuteProcess:
    def __init__(self, cmd, output=None): self.cmd = cmd
class LaunchDescription:
    def __init__(self, entities): self.entities = entities
launch = types.ModuleType("launch"); launch.LaunchDescription = LaunchDescription
actions = types.ModuleType("launch.actions")
actions.DeclareLaunchArgument, actions.ExecuteProcess = DeclareLaunchArgument, ExecuteProcess
subs = types.ModuleType("launch.substitutions")
subs.EnvironmentVariable, subs.LaunchConfiguration = EnvironmentVariable, LaunchConfiguration
sys.modules.update({"launch": launch, "launch.actions": actions, "launch.substitutions": subs})
spec = {}
exec(compile(open(sys.argv[1]).read(), sys.argv[1], "exec"), spec)
entities = spec["generate_launch_description"]().entities
values = {}
for e in entities:
    if isinstance(e, DeclareLaunchArgument):
        d = e.default.value if isinstance(e.default, EnvironmentVariable) else e.default
        values[e.name] = overrides.get(e.name, d)
unknown = set(overrides) - set(values)
assert not unknown, f"not launch arguments: {unknown}"
(process,) = [e for e in entities if isinstance(e, ExecuteProcess)]
print(json.dumps([values[p.name] if isinstance(p, LaunchConfiguration) else p for p in process.cmd]))
"#;

#[test]
fn the_launch_line_runs_gelsim_node() {
    let line = &readme_lines("ros2 launch")[0];
    let words: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(words[..2], ["ros2", "launch"], "{line}");
    let root = env!("CARGO_MANIFEST_DIR");
    let out = Process::new("python3")
        .args(["-c", LAUNCH_STUB, &format!("{root}/{}", words[2])])
        .args(&words[3..])
        .env("ROS_DOMAIN_ID", "231")
        .output()
        .expect("python3");
    assert!(out.status.success(), "{}", text(&out));
    let argv: Vec<String> = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(argv[..2], ["gelsim", "node"], "{argv:?}");
    // The same command, as `ros2 launch` would start it from the repository root, for a
    // moment of sim time (domain 231 is used by no other test).
    let dir = scratch("readme_ros2", "launch");
    let record_dir = argv.iter().position(|a| a == "--record-dir").unwrap() + 1;
    let mut argv = argv;
    argv[record_dir] = dir.join("recordings").display().to_string();
    let run = gelsim()
        .current_dir(root)
        .args(&argv[1..])
        .args(["--duration", "0.2"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{argv:?}: {}", text(&run));
    let recorded = std::fs::read_dir(dir.join("recordings")).unwrap().count();
    assert_eq!(recorded, 1, "one recording in the launch's record_dir");
    std::fs::remove_dir_all(&dir).unwrap();
}
