//! The Rust message types match their ROS interface definitions field for field:
//! gelsim's own types against `msgs/msg/*.msg` (parsed here, so a changed `.msg` fails),
//! and the standard types against the upstream ROS 2 Jazzy definitions (embedded below,
//! comments stripped; Humble has the same fields).

use std::collections::BTreeSet;
use std::path::Path;

use gelsim::ros::messages::*;

/// A parsed `.msg` definition.
#[derive(Debug, Default)]
struct MsgDef {
    /// (name, fully qualified type), in order.
    fields: Vec<(String, String)>,
    /// (name, type, value).
    constants: Vec<(String, String, String)>,
}

const PRIMITIVES: &[&str] = &[
    "bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
    "uint32", "int64", "uint64", "string", "wstring",
];

/// `T`, `T[]`, `T[N]`, `T[<=N]` with `T` a primitive, `pkg/Name`, `pkg/msg/Name` or a
/// `Name` of the package `pkg` itself → the qualified form `pkg/Name[...]`.
fn qualify(pkg: &str, ty: &str) -> String {
    let (base, suffix) = ty.split_at(ty.find('[').unwrap_or(ty.len()));
    let base = if PRIMITIVES.contains(&base) || base.starts_with("string<=") {
        base.to_string()
    } else {
        match base.split('/').collect::<Vec<_>>().as_slice() {
            [name] => format!("{pkg}/{name}"),
            [p, name] | [p, "msg", name] => format!("{p}/{name}"),
            _ => panic!("bad type {ty:?}"),
        }
    };
    format!("{base}{suffix}")
}

/// Parse `.msg` text of package `pkg`: comments and blank lines ignored, `TYPE NAME=VALUE`
/// is a constant, `TYPE name [default]` a field.
fn parse(pkg: &str, text: &str) -> MsgDef {
    let mut def = MsgDef::default();
    for raw in text.lines() {
        let line = raw.split('#').next().unwrap().trim();
        if line.is_empty() {
            continue;
        }
        let (ty, rest) = line
            .split_once(char::is_whitespace)
            .unwrap_or_else(|| panic!("{pkg}: no name in {raw:?}"));
        let rest = rest.trim();
        if let Some((name, value)) = rest.split_once('=') {
            def.constants.push((
                name.trim().to_string(),
                ty.to_string(),
                value.trim().to_string(),
            ));
        } else {
            // A field, possibly with a default value after the name.
            let name = rest.split_whitespace().next().unwrap();
            def.fields.push((name.to_string(), qualify(pkg, ty)));
        }
    }
    def
}

/// The Rust side of one message type.
struct Table {
    package: &'static str,
    name: &'static str,
    fields: Vec<(&'static str, String)>,
    constants: Vec<(&'static str, String, String)>,
    /// Its own text in the `ros2msg` schema (`gelsim::ros::schema`).
    schema_text: String,
}

fn table<M: RosMessage>() -> Table {
    Table {
        package: M::PACKAGE,
        name: M::NAME,
        fields: M::fields(),
        constants: M::constants(),
        schema_text: gelsim::ros::schema::msg_text(&gelsim::ros::schema::definitions::<M>()[0]),
    }
}

/// `.msg` text without comments, blank lines and repeated blanks: what the generated
/// schema text must equal.
fn normalised(text: &str) -> String {
    text.lines()
        .map(|l| {
            l.split('#')
                .next()
                .unwrap()
                .split_whitespace()
                .collect::<Vec<_>>()
                .join(" ")
        })
        .filter(|l| !l.is_empty())
        .map(|l| l + "\n")
        .collect()
}

/// Same numeric value (integers exactly), or the same text.
fn same_value(a: &str, b: &str) -> bool {
    match (a.parse::<i128>(), b.parse::<i128>()) {
        (Ok(x), Ok(y)) => x == y,
        _ => match (a.parse::<f64>(), b.parse::<f64>()) {
            (Ok(x), Ok(y)) => x == y,
            _ => a == b,
        },
    }
}

/// Every difference between a `.msg` definition and a Rust table (empty = they match).
fn differences(def: &MsgDef, rust: &Table) -> Vec<String> {
    let who = format!("{}/{}", rust.package, rust.name);
    let mut out = Vec::new();
    let n = def.fields.len().max(rust.fields.len());
    for i in 0..n {
        match (def.fields.get(i), rust.fields.get(i)) {
            (Some((mn, mt)), Some((rn, rt))) if mn == rn && mt == rt => {}
            (m, r) => out.push(format!("{who} field #{i}: .msg has {m:?}, Rust has {r:?}")),
        }
    }
    for (name, ty, value) in &def.constants {
        match rust.constants.iter().find(|(n, ..)| n == name) {
            Some((_, rt, rv)) if rt == ty && same_value(rv, value) => {}
            other => out.push(format!(
                "{who} constant {name}: .msg has {ty} = {value}, Rust has {other:?}"
            )),
        }
    }
    for (name, ..) in &rust.constants {
        if !def.constants.iter().any(|(n, ..)| n == name) {
            out.push(format!("{who} constant {name}: in Rust only"));
        }
    }
    out
}

/// gelsim_msgs types, one per `msgs/msg/*.msg` file.
fn gelsim_tables() -> Vec<Table> {
    vec![
        table::<LightCommand>(),
        table::<FieldStep>(),
        table::<FieldCommand>(),
        table::<LegSpan>(),
        table::<LimbState>(),
        table::<BodyState>(),
    ]
}

fn msg_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("msgs/msg")
}

fn msg_text(name: &str) -> String {
    std::fs::read_to_string(msg_dir().join(format!("{name}.msg"))).unwrap()
}

#[test]
fn every_msg_file_has_a_rust_type_and_back() {
    let files: BTreeSet<String> = std::fs::read_dir(msg_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "msg"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    let rust: BTreeSet<String> = gelsim_tables().iter().map(|t| t.name.to_string()).collect();
    assert_eq!(
        files, rust,
        "msgs/msg/*.msg against the Rust gelsim_msgs types"
    );
    assert!(gelsim_tables().iter().all(|t| t.package == "gelsim_msgs"));
    // ... and the package builds them all.
    let cmake = std::fs::read_to_string(msg_dir().join("../CMakeLists.txt")).unwrap();
    for name in &files {
        assert!(
            cmake.contains(&format!("\"msg/{name}.msg\"")),
            "msgs/CMakeLists.txt does not list msg/{name}.msg"
        );
    }
}

#[test]
fn gelsim_msgs_match_their_msg_files_field_for_field() {
    let mut all = Vec::new();
    for t in gelsim_tables() {
        let def = parse("gelsim_msgs", &msg_text(t.name));
        assert!(!def.fields.is_empty(), "{}: no fields parsed", t.name);
        all.extend(differences(&def, &t));
        // The MCAP schema text is the .msg file's, comments left out.
        if t.schema_text != normalised(&msg_text(t.name)) {
            all.push(format!("{} schema text:\n{}", t.name, t.schema_text));
        }
    }
    assert!(all.is_empty(), "\n{}", all.join("\n"));
}

#[test]
fn field_step_constants_equal_the_rust_constants() {
    let def = parse("gelsim_msgs", &msg_text("FieldStep"));
    assert_eq!(def.constants.len(), 4);
    for (name, ty, value) in &def.constants {
        assert_eq!(ty, "uint8", "{name}");
        let rust = match name.as_str() {
            "OFF" => FieldStep::OFF,
            "CONSTANT" => FieldStep::CONSTANT,
            "ROTATING" => FieldStep::ROTATING,
            "OSCILLATING" => FieldStep::OSCILLATING,
            other => panic!("FieldStep.msg constant {other} has no Rust constant"),
        };
        assert_eq!(value.parse::<u8>().unwrap(), rust, "FieldStep::{name}");
    }
}

#[test]
fn the_comparison_fails_when_a_msg_file_changes() {
    let text = msg_text("FieldStep");
    let rust = table::<FieldStep>();
    assert!(differences(&parse("gelsim_msgs", &text), &rust).is_empty());
    let edits: [(&str, &str); 7] = [
        ("float64 amplitude_t", "float32 amplitude_t"), // type
        ("float64 frequency_hz", "float64 freq_hz"),    // name
        ("int8 sense", "uint8 sense"),                  // signedness
        ("geometry_msgs/Vector3 axis", "Vector3 axis"), // package (now gelsim_msgs)
        ("uint8 ROTATING=2", "uint8 ROTATING=5"),       // constant value
        ("uint8 kind\n", "uint8 kind\nbool extra\n"),   // a field more
        ("int8 sense\n", ""),                           // a field less
    ];
    for (from, to) in edits {
        assert!(text.contains(from), "{from:?}");
        let changed = text.replacen(from, to, 1);
        assert!(
            !differences(&parse("gelsim_msgs", &changed), &rust).is_empty(),
            "not detected: {from:?} -> {to:?}"
        );
    }
    // Swapping two fields is detected too.
    let swapped = text
        .replacen("float64 amplitude_t", "@", 1)
        .replacen("float64 frequency_hz", "float64 amplitude_t", 1)
        .replacen('@', "float64 frequency_hz", 1);
    assert!(!differences(&parse("gelsim_msgs", &swapped), &rust).is_empty());
}

#[test]
fn standard_types_match_the_upstream_jazzy_definitions() {
    let rust = [
        table::<Time>(),
        table::<Duration>(),
        table::<Header>(),
        table::<ColorRGBA>(),
        table::<Clock>(),
        table::<Vector3>(),
        table::<Point>(),
        table::<Quaternion>(),
        table::<Pose>(),
        table::<PoseStamped>(),
        table::<Transform>(),
        table::<TransformStamped>(),
        table::<TFMessage>(),
        table::<Twist>(),
        table::<PoseWithCovariance>(),
        table::<TwistWithCovariance>(),
        table::<Odometry>(),
        table::<MagneticField>(),
        table::<CompressedImage>(),
        table::<KeyValue>(),
        table::<DiagnosticStatus>(),
        table::<DiagnosticArray>(),
        table::<UVCoordinate>(),
        table::<MeshFile>(),
        table::<Marker>(),
        table::<MarkerArray>(),
    ];
    assert_eq!(rust.len(), UPSTREAM.len());
    let mut all = Vec::new();
    for (pkg, name, text) in UPSTREAM {
        let t = rust
            .iter()
            .find(|t| t.package == pkg && t.name == name)
            .unwrap_or_else(|| panic!("no Rust type for {pkg}/{name}"));
        all.extend(differences(&parse(pkg, text), t));
        // The MCAP schema text is the shipped definition's, comments left out.
        if t.schema_text != normalised(text) {
            all.push(format!("{pkg}/{name} schema text:\n{}", t.schema_text));
        }
    }
    assert!(all.is_empty(), "\n{}", all.join("\n"));
}

#[test]
fn type_names_are_the_ros_2_forms() {
    assert_eq!(BodyState::type_name(), "gelsim_msgs/msg/BodyState");
    assert_eq!(TFMessage::type_name(), "tf2_msgs/msg/TFMessage");
    assert_eq!(
        MarkerArray::dds_type_name(),
        "visualization_msgs::msg::dds_::MarkerArray_"
    );
}

/// Upstream definitions, comments stripped: `ros2/common_interfaces` jazzy (5283bd97),
/// `ros2/rcl_interfaces` jazzy (003987e: builtin_interfaces, rosgraph_msgs),
/// `ros2/geometry2` jazzy (646342c6: tf2_msgs).
const UPSTREAM: [(&str, &str, &str); 26] = [
    (
        "builtin_interfaces",
        "Time",
        "
        int32 sec
        uint32 nanosec
",
    ),
    (
        "builtin_interfaces",
        "Duration",
        "
        int32 sec
        uint32 nanosec
",
    ),
    (
        "std_msgs",
        "Header",
        "
        builtin_interfaces/Time stamp
        string frame_id
",
    ),
    (
        "std_msgs",
        "ColorRGBA",
        "
        float32 r
        float32 g
        float32 b
        float32 a
",
    ),
    (
        "rosgraph_msgs",
        "Clock",
        "
        builtin_interfaces/Time clock
",
    ),
    (
        "geometry_msgs",
        "Vector3",
        "
        float64 x
        float64 y
        float64 z
",
    ),
    (
        "geometry_msgs",
        "Point",
        "
        float64 x
        float64 y
        float64 z
",
    ),
    (
        "geometry_msgs",
        "Quaternion",
        "
        float64 x 0
        float64 y 0
        float64 z 0
        float64 w 1
",
    ),
    (
        "geometry_msgs",
        "Pose",
        "
        Point position
        Quaternion orientation
",
    ),
    (
        "geometry_msgs",
        "PoseStamped",
        "
        std_msgs/Header header
        Pose pose
",
    ),
    (
        "geometry_msgs",
        "Transform",
        "
        Vector3 translation
        Quaternion rotation
",
    ),
    (
        "geometry_msgs",
        "TransformStamped",
        "
        std_msgs/Header header
        string child_frame_id
        Transform transform
",
    ),
    (
        "tf2_msgs",
        "TFMessage",
        "
        geometry_msgs/TransformStamped[] transforms
",
    ),
    (
        "geometry_msgs",
        "Twist",
        "
        Vector3 linear
        Vector3 angular
",
    ),
    (
        "geometry_msgs",
        "PoseWithCovariance",
        "
        Pose pose
        float64[36] covariance
",
    ),
    (
        "geometry_msgs",
        "TwistWithCovariance",
        "
        Twist twist
        float64[36] covariance
",
    ),
    (
        "nav_msgs",
        "Odometry",
        "
        std_msgs/Header header
        string child_frame_id
        geometry_msgs/PoseWithCovariance pose
        geometry_msgs/TwistWithCovariance twist
",
    ),
    (
        "sensor_msgs",
        "MagneticField",
        "
        std_msgs/Header header
        geometry_msgs/Vector3 magnetic_field
        float64[9] magnetic_field_covariance
",
    ),
    (
        "sensor_msgs",
        "CompressedImage",
        "
        std_msgs/Header header
        string format
        uint8[] data
",
    ),
    (
        "diagnostic_msgs",
        "KeyValue",
        "
        string key
        string value
",
    ),
    (
        "diagnostic_msgs",
        "DiagnosticStatus",
        "
        byte OK=0
        byte WARN=1
        byte ERROR=2
        byte STALE=3
        byte level
        string name
        string message
        string hardware_id
        KeyValue[] values
",
    ),
    (
        "diagnostic_msgs",
        "DiagnosticArray",
        "
        std_msgs/Header header
        DiagnosticStatus[] status
",
    ),
    (
        "visualization_msgs",
        "UVCoordinate",
        "
        float32 u
        float32 v
",
    ),
    (
        "visualization_msgs",
        "MeshFile",
        "
        string filename
        uint8[] data
",
    ),
    (
        "visualization_msgs",
        "Marker",
        "
        int32 ARROW=0
        int32 CUBE=1
        int32 SPHERE=2
        int32 CYLINDER=3
        int32 LINE_STRIP=4
        int32 LINE_LIST=5
        int32 CUBE_LIST=6
        int32 SPHERE_LIST=7
        int32 POINTS=8
        int32 TEXT_VIEW_FACING=9
        int32 MESH_RESOURCE=10
        int32 TRIANGLE_LIST=11
        int32 ARROW_STRIP=12
        int32 ADD=0
        int32 MODIFY=0
        int32 DELETE=2
        int32 DELETEALL=3
        std_msgs/Header header
        string ns
        int32 id
        int32 type
        int32 action
        geometry_msgs/Pose pose
        geometry_msgs/Vector3 scale
        std_msgs/ColorRGBA color
        builtin_interfaces/Duration lifetime
        bool frame_locked
        geometry_msgs/Point[] points
        std_msgs/ColorRGBA[] colors
        string texture_resource
        sensor_msgs/CompressedImage texture
        UVCoordinate[] uv_coordinates
        string text
        string mesh_resource
        MeshFile mesh_file
        bool mesh_use_embedded_materials
",
    ),
    (
        "visualization_msgs",
        "MarkerArray",
        "
        Marker[] markers
",
    ),
];
