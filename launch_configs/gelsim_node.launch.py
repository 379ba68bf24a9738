"""ROS 2 launch file for users who have ROS 2: starts `gelsim node` on a shipped scene.

    ros2 launch launch_configs/gelsim_node.launch.py scene:=launch_configs/walker_floor_lit.yaml \
        namespace:=walker1 rate:=1

The node records to `<record_dir>/<namespace>-<UTC start>.mcap` (default folder
`recordings`, relative to where `ros2 launch` runs); Ctrl-C finishes the file.
`gelsim` must be on PATH (`cargo install --path .`). It speaks DDS itself, so the node
shows up in `ros2 node list` and its topics in `ros2 topic list` with any RMW that
uses DDS on the same ROS_DOMAIN_ID.
"""

from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess
from launch.substitutions import EnvironmentVariable, LaunchConfiguration


def generate_launch_description():
    scene = LaunchConfiguration("scene")
    namespace = LaunchConfiguration("namespace")
    rate = LaunchConfiguration("rate")
    domain = LaunchConfiguration("domain_id")
    record_dir = LaunchConfiguration("record_dir")
    return LaunchDescription(
        [
            DeclareLaunchArgument(
                "scene",
                default_value="launch_configs/walker_floor_lit.yaml",
                description="gelsim scene file (YAML)",
            ),
            DeclareLaunchArgument("namespace", default_value="walker1"),
            DeclareLaunchArgument(
                "rate", default_value="1", description="real-time factor, or max"
            ),
            DeclareLaunchArgument(
                "domain_id",
                default_value=EnvironmentVariable("ROS_DOMAIN_ID", default_value="0"),
            ),
            DeclareLaunchArgument(
                "record_dir",
                default_value="recordings",
                description="folder of the node's MCAP recording",
            ),
            ExecuteProcess(
                cmd=[
                    "gelsim",
                    "node",
                    scene,
                    "--namespace",
                    namespace,
                    "--rate",
                    rate,
                    "--domain-id",
                    domain,
                    "--record-dir",
                    record_dir,
                ],
                output="screen",
            ),
        ]
    )
