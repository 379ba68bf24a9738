"""ROS 2 launch file for users who have ROS 2: starts `gelsim node` on a shipped scene.

    ros2 launch launch_configs/gelsim_node.launch.py scene:=launch_configs/walker_floor_lit.yaml \
        namespace:=walker1 rate:=1 set:="solver.dt_s=0.002;field.frequency_hz=0.5"

Arguments (`name:=value`; each becomes the `gelsim node` flag named in brackets):
- scene: scene file (default: walker_floor_lit.yaml beside this file, so `ros2 launch`
  works from any directory; a relative path given is taken from where it runs)
- namespace [--namespace]: the robot's namespace (default walker1)
- rate [--rate]: real-time factor, max, or lockstep (which needs ipc:=true)
- node_name [--node-name]: the ROS 2 node name (default gelsim; give each node on a
  domain its own)
- set [--set]: scene changes KEY=VALUE, separated by ';' (default: none)
- duration [--duration]: sim time to run, s (default: until Ctrl-C)
- domain_id [--domain-id]: DDS domain (default: ROS_DOMAIN_ID, which gelsim reads itself,
  else 0)
- record: true or false [--no-record] (default true)
- record_dir [--record-dir]: folder of the recording `<namespace>-<UTC start>.mcap`
  (default `recordings`, relative to where `ros2 launch` runs); Ctrl-C finishes the file
- ipc: true or false [--ipc]: also serve the iceoryx2 lockstep services (default false)

`gelsim` must be on PATH (`cargo install --path .`). It speaks DDS itself, so the node
shows up in `ros2 node list` and its topics in `ros2 topic list` with any RMW that
uses DDS on the same ROS_DOMAIN_ID. A bad argument stops the launch with an error naming
it; `gelsim node` checks the values it is given before anything runs.
"""

import os

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
from launch.substitutions import LaunchConfiguration

HERE = os.path.dirname(os.path.abspath(__file__))

# (name, default, description) of every argument.
ARGUMENTS = [
    ("scene", os.path.join(HERE, "walker_floor_lit.yaml"), "gelsim scene file (YAML)"),
    ("namespace", "walker1", "the robot's namespace"),
    ("rate", "1", "real-time factor, max, or lockstep (needs ipc:=true)"),
    ("node_name", "gelsim", "ROS 2 node name (each node on a domain needs its own)"),
    ("set", "", "scene changes KEY=VALUE separated by ';', e.g. solver.dt_s=0.002;field.frequency_hz=0.5"),
    ("duration", "", "sim time to run, s (empty: until Ctrl-C)"),
    ("domain_id", "", "DDS domain id (empty: ROS_DOMAIN_ID, else 0)"),
    ("record", "true", "record to an MCAP file in record_dir: true or false"),
    ("record_dir", "recordings", "folder of the node's MCAP recording"),
    ("ipc", "false", "also serve the iceoryx2 lockstep services: true or false"),
]


def flag(value, name):
    """A true/false launch argument as a bool; anything else stops the launch."""
    if value.lower() in ("true", "1"):
        return True
    if value.lower() in ("false", "0"):
        return False
    raise ValueError(f"launch argument {name}:={value}: must be true or false")


def gelsim_command(values):
    """The `gelsim node` command line for the launch arguments `values` (name -> text)."""
    cmd = ["gelsim", "node", values["scene"], "--namespace", values["namespace"],
           "--rate", values["rate"], "--node-name", values["node_name"]]
    for change in values["set"].split(";"):
        if change.strip():
            cmd += ["--set", change.strip()]
    for name in ("duration", "domain_id"):
        if values[name]:
            cmd += ["--" + name.replace("_", "-"), values[name]]
    if flag(values["record"], "record"):
        cmd += ["--record-dir", values["record_dir"]]
    else:
        cmd.append("--no-record")
    if flag(values["ipc"], "ipc"):
        cmd.append("--ipc")
    return cmd


def launch_setup(context, *args, **kwargs):
    values = {name: LaunchConfiguration(name).perform(context) for name, _, _ in ARGUMENTS}
    return [ExecuteProcess(cmd=gelsim_command(values), output="screen")]


def generate_launch_description():
    return LaunchDescription(
        [
            DeclareLaunchArgument(name, default_value=default, description=description)
            for name, default, description in ARGUMENTS
        ]
        + [OpaqueFunction(function=launch_setup)]
    )
