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
use std::path::Path;
use std::process::{Command as Process, Output};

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
/// defaults unless given as `name:=value`, an `OpaqueFunction` is called with them (as
/// `ros2 launch` calls it with its context), and the one command line is printed as JSON.
/// The file runs as `ros2 launch` loads it, as a module whose `__file__` is its path.
const LAUNCH_STUB: &str = r#"
import json, sys, types
path = sys.argv[1]
overrides = dict(a.split(":=", 1) for a in sys.argv[2:])
class LaunchConfiguration:
    def __init__(self, name): self.name = name
    def perform(self, context): return context[self.name]
class DeclareLaunchArgument:
    def __init__(self, name, default_value=None, description=""): self.name, self.default = name, default_value
class ExecuteProcess:
    def __init__(self, cmd, output=None): self.cmd = cmd
class OpaqueFunction:
    def __init__(self, function): self.function = function
class LaunchDescription:
    def __init__(self, entities): self.entities = entities
launch = types.ModuleType("launch"); launch.LaunchDescription = LaunchDescription
actions = types.ModuleType("launch.actions")
actions.DeclareLaunchArgument, actions.ExecuteProcess = DeclareLaunchArgument, ExecuteProcess
actions.OpaqueFunction = OpaqueFunction
subs = types.ModuleType("launch.substitutions"); subs.LaunchConfiguration = LaunchConfiguration
sys.modules.update({"launch": launch, "launch.actions": actions, "launch.substitutions": subs})
spec = {"__file__": path, "__name__": "gelsim_node_launch"}
exec(compile(open(path).read(), path, "exec"), spec)
entities = spec["generate_launch_description"]().entities
context = {e.name: overrides.get(e.name, e.default)
           for e in entities if isinstance(e, DeclareLaunchArgument)}
unknown = set(overrides) - set(context)
assert not unknown, f"not launch arguments: {unknown}"
processes = []
for e in entities:
    if isinstance(e, OpaqueFunction):
        processes += e.function(context)
    elif isinstance(e, ExecuteProcess):
        processes.append(e)
(process,) = processes
assert all(isinstance(a, str) for a in process.cmd), process.cmd
print(json.dumps(process.cmd))
"#;

/// The launch file's `gelsim node` command line for `args` (`name:=value`), evaluated in
/// `cwd` as `ros2 launch` would evaluate it there; Err with the output if it fails.
fn launch_command(cwd: &Path, args: &[&str]) -> Result<Vec<String>, String> {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("launch_configs/gelsim_node.launch.py");
    let out = Process::new("python3")
        .current_dir(cwd)
        .args(["-c", LAUNCH_STUB])
        .arg(&file)
        .args(args)
        .output()
        .expect("python3");
    if out.status.success() {
        Ok(serde_json::from_slice(&out.stdout).unwrap())
    } else {
        Err(text(&out))
    }
}

/// `gelsim node` run as the launch file starts it: from `cwd`, with ROS_DOMAIN_ID as
/// `ros2 launch` passes its environment on (domain 231 is used by no other test).
fn launched(cwd: &Path, argv: &[String]) -> Output {
    assert_eq!(argv[..2], ["gelsim", "node"], "{argv:?}");
    gelsim()
        .current_dir(cwd)
        .args(&argv[1..])
        .env("ROS_DOMAIN_ID", "231")
        .output()
        .unwrap()
}

#[test]
fn the_launch_line_runs_gelsim_node() {
    let line = &readme_lines("ros2 launch")[0];
    let words: Vec<&str> = line.split_whitespace().collect();
    assert_eq!(
        words[..3],
        ["ros2", "launch", "launch_configs/gelsim_node.launch.py"],
        "{line}"
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    // From the repository root, as the README's line runs, for a moment of sim time.
    let dir = scratch("readme_ros2", "launch");
    let record_dir = format!("record_dir:={}", dir.join("recordings").display());
    let mut args = words[3..].to_vec();
    args.extend([record_dir.as_str(), "duration:=0.2"]);
    let argv = launch_command(root, &args).unwrap();
    let run = launched(root, &argv);
    assert!(run.status.success(), "{argv:?}: {}", text(&run));
    // No --domain-id: the node takes ROS_DOMAIN_ID from the environment.
    assert!(!argv.iter().any(|a| a == "--domain-id"), "{argv:?}");
    assert!(text(&run).contains("on DDS domain 231\n"), "{}", text(&run));
    let recorded = std::fs::read_dir(dir.join("recordings")).unwrap().count();
    assert_eq!(recorded, 1, "one recording in the launch's record_dir");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Every launch argument becomes its `gelsim node` flag; the default scene is found from
/// any directory, and the changes, the duration and `record:=false` act as those flags do.
#[test]
fn launch_arguments_become_gelsim_node_flags() {
    let root = env!("CARGO_MANIFEST_DIR");
    let dir = scratch("readme_ros2", "launch_args");
    let argv = launch_command(
        &dir,
        &[
            "set:=solver.dt_s=0.002; field.frequency_hz=0.5;",
            "duration:=0.2",
            "record:=false",
            "namespace:=w2",
        ],
    )
    .unwrap();
    let scene = format!("{root}/launch_configs/walker_floor_lit.yaml");
    assert_eq!(
        argv,
        [
            "gelsim",
            "node",
            &scene,
            "--namespace",
            "w2",
            "--rate",
            "1",
            "--node-name",
            "gelsim",
            "--set",
            "solver.dt_s=0.002",
            "--set",
            "field.frequency_hz=0.5",
            "--duration",
            "0.2",
            "--no-record",
        ]
    );
    let run = launched(&dir, &argv);
    let log = text(&run);
    assert!(run.status.success(), "{argv:?}: {log}");
    assert!(
        log.contains("walker_floor_lit.yaml: changed by solver.dt_s=0.002, field.frequency_hz=0.5"),
        "{log}"
    );
    assert!(log.contains("stopped at t = 0.200 s sim"), "{log}");
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        0,
        "record:=false: nothing recorded"
    );
    // The rest (not run: a lockstep node waits for a client's step).
    let argv = launch_command(
        &dir,
        &[
            "rate:=lockstep",
            "node_name:=lab_sim",
            "ipc:=True",
            "domain_id:=7",
            "record_dir:=/tmp/r",
        ],
    )
    .unwrap();
    assert_eq!(
        argv[3..],
        [
            "--namespace",
            "walker1",
            "--rate",
            "lockstep",
            "--node-name",
            "lab_sim",
            "--domain-id",
            "7",
            "--record-dir",
            "/tmp/r",
            "--ipc",
        ]
    );
    // A switch that is neither true nor false stops the launch, naming it.
    let err = launch_command(&dir, &["record:=maybe"]).unwrap_err();
    assert!(
        err.contains("launch argument record:=maybe: must be true or false"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}
