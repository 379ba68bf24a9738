//! `ros2msg` schema text of a message type, as rosbag2 writes it into an MCAP schema
//! record (and as Foxglove, Rerun, `mcap-ros2-support` and `rosbags` parse it): the type's
//! own `.msg` text, then for each message type it depends on (depth first, each once) a
//! line of 80 `=`, a line `MSG: pkg/Name` and that type's text.
//!
//! The text is generated from the field and constant tables of [`RosMessage`] (so it
//! cannot drift from the structs), written the way the shipped `.msg` files write it:
//! constants first (`byte OK=0`), then fields (`std_msgs/Header header`), a type of the
//! same package unqualified (`Pose pose` in geometry_msgs/PoseStamped), comments left out.
//! `tests/ros_msgs.rs` checks every type's text against the upstream Jazzy definitions
//! and against `msgs/msg/*.msg`.

use super::messages::{Definition, RosMessage};

/// Field defaults of the standard types (the only ones the recorded types have):
/// (package, message, field, default).
const FIELD_DEFAULTS: &[(&str, &str, &str, &str)] = &[
    ("geometry_msgs", "Quaternion", "x", "0"),
    ("geometry_msgs", "Quaternion", "y", "0"),
    ("geometry_msgs", "Quaternion", "z", "0"),
    ("geometry_msgs", "Quaternion", "w", "1"),
];

/// The separator rosbag2 puts before each dependency.
pub const SEPARATOR: &str =
    "================================================================================";

/// `ty` as written in a `.msg` file of `package`: a message type of the same package
/// without its package (`geometry_msgs/Pose[]` in geometry_msgs → `Pose[]`).
fn local_type(package: &str, ty: &str) -> String {
    match ty.split_once('/') {
        Some((pkg, rest)) if pkg == package => rest.to_string(),
        _ => ty.to_string(),
    }
}

/// The `.msg` text of one definition (no comments; one `\n`-terminated line per entry).
pub fn msg_text(def: &Definition) -> String {
    let mut text = String::new();
    for (name, ty, value) in &def.constants {
        text.push_str(&format!("{ty} {name}={value}\n"));
    }
    for (name, ty) in &def.fields {
        text.push_str(&format!("{} {name}", local_type(def.package, ty)));
        if let Some((.., default)) = FIELD_DEFAULTS
            .iter()
            .find(|(p, m, f, _)| *p == def.package && *m == def.name && f == name)
        {
            text.push_str(&format!(" {default}"));
        }
        text.push('\n');
    }
    text
}

/// Every message definition `M` needs: `M` first, then its dependencies depth first.
pub fn definitions<M: RosMessage>() -> Vec<Definition> {
    let mut out = Vec::new();
    M::collect_definitions(&mut out);
    out
}

/// The `ros2msg` schema of `M` (what an MCAP schema record of the ROS 2 profile holds).
pub fn ros2msg<M: RosMessage>() -> String {
    let defs = definitions::<M>();
    let mut text = String::new();
    for (i, def) in defs.iter().enumerate() {
        if i > 0 {
            text.push_str(SEPARATOR);
            text.push('\n');
            text.push_str(&format!("MSG: {}/{}\n", def.package, def.name));
        }
        text.push_str(&msg_text(def));
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ros::messages::{DiagnosticArray, PoseStamped, Quaternion, RosType};

    #[test]
    fn pose_stamped_schema_is_the_rosbag2_text() {
        let expected = format!(
            "std_msgs/Header header\nPose pose\n\
             {SEPARATOR}\nMSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n\
             {SEPARATOR}\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n\
             {SEPARATOR}\nMSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n\
             {SEPARATOR}\nMSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n\
             {SEPARATOR}\nMSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"
        );
        assert_eq!(ros2msg::<PoseStamped>(), expected);
        assert_eq!(SEPARATOR.len(), 80);
    }

    #[test]
    fn each_dependency_appears_once() {
        let defs = definitions::<DiagnosticArray>();
        let names: Vec<String> = defs
            .iter()
            .map(|d| format!("{}/{}", d.package, d.name))
            .collect();
        assert_eq!(
            names,
            [
                "diagnostic_msgs/DiagnosticArray",
                "std_msgs/Header",
                "builtin_interfaces/Time",
                "diagnostic_msgs/DiagnosticStatus",
                "diagnostic_msgs/KeyValue",
            ]
        );
        assert!(ros2msg::<DiagnosticArray>().starts_with("std_msgs/Header header\n"));
        assert!(ros2msg::<DiagnosticArray>().contains("\nbyte OK=0\n"));
        let mut q = Vec::new();
        Quaternion::collect_definitions(&mut q);
        assert_eq!(q.len(), 1);
    }
}
