"""ROS 2 launch file for users who have ROS 2: starts `gelsim node` on a shipped scene.

    ros2 launch launch_configs/gelsim_node.launch.py scene:=launch_configs/walker_floor_lit.yaml \
        namespace:=walker1 rate:=1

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
                ],
                output="screen",
            ),
        ]
    )
