//! ROS 2 message types as plain Rust structs (the wire form `ros2-client` serialises as CDR,
//! field by field in declaration order).
//!
//! Every struct is declared once, with `ros_message!`, which generates the struct and
//! its [`RosMessage`] description (package, name, field table, constants) from the same
//! tokens, so the topic type name and the `.msg` parity test (`tests/ros_msgs.rs`) cannot
//! drift from the struct. The ROS type of each field is derived from its Rust type by
//! [`RosType`] (`f64` → `float64`, `Vec<T>` → `T[]`, `[T; N]` → `T[N]`, a message →
//! `pkg/Name`); only where one Rust type stands for two ROS types (`byte` and `uint8` are
//! both `u8`) the field names its ROS type with `as "byte"`.
//!
//! Standard types follow the ROS 2 Jazzy definitions (`ros2/common_interfaces` branch
//! `jazzy`, commit 5283bd97); their field lists are the same in Humble. gelsim's own types
//! follow `msgs/msg/*.msg`. Units are SI (REP-103); frames follow REP-105.
//!
//! This module is pure data: it knows nothing of the simulation (see `super::convert`).

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

/// The ROS interface type name of a Rust wire type, e.g. `float64`, `geometry_msgs/Point[]`.
pub trait RosType {
    /// The type as written in a `.msg` file, fully qualified (`pkg/Name`) for messages.
    fn ros_type() -> String;

    /// Append the definition of every message type this type is or contains (itself
    /// first, then its fields' types depth first), each once; primitives add nothing.
    fn collect_definitions(_out: &mut Vec<Definition>) {}
}

/// One message type's definition: what a `.msg` file says, without comments.
#[derive(Debug, Clone, PartialEq)]
pub struct Definition {
    /// Interface package, e.g. `geometry_msgs`.
    pub package: &'static str,
    /// Message name, e.g. `PoseStamped`.
    pub name: &'static str,
    /// Fields in wire order: (name, fully qualified ROS type).
    pub fields: Vec<(&'static str, String)>,
    /// Constants: (name, ROS type, value as text).
    pub constants: Vec<(&'static str, String, String)>,
}

macro_rules! primitive {
    ($($rust:ty => $ros:literal),* $(,)?) => {
        $(impl RosType for $rust {
            fn ros_type() -> String {
                $ros.to_string()
            }
        })*
    };
}

primitive! {
    bool => "bool",
    u8 => "uint8",
    i8 => "int8",
    u16 => "uint16",
    i16 => "int16",
    u32 => "uint32",
    i32 => "int32",
    u64 => "uint64",
    i64 => "int64",
    f32 => "float32",
    f64 => "float64",
    String => "string",
}

impl<T: RosType> RosType for Vec<T> {
    fn ros_type() -> String {
        format!("{}[]", T::ros_type())
    }

    fn collect_definitions(out: &mut Vec<Definition>) {
        T::collect_definitions(out);
    }
}

impl<T: RosType, const N: usize> RosType for [T; N] {
    fn ros_type() -> String {
        format!("{}[{N}]", T::ros_type())
    }

    fn collect_definitions(out: &mut Vec<Definition>) {
        T::collect_definitions(out);
    }
}

/// A ROS 2 message type: where it lives and what it holds, in wire order.
pub trait RosMessage:
    RosType + Serialize + DeserializeOwned + Clone + std::fmt::Debug + PartialEq
{
    /// Interface package, e.g. `geometry_msgs`.
    const PACKAGE: &'static str;
    /// Message name, e.g. `PoseStamped`.
    const NAME: &'static str;

    /// Fields in wire order: (name, ROS type as in a `.msg` file, fully qualified).
    fn fields() -> Vec<(&'static str, String)>;

    /// Constants: (name, ROS type, value as text).
    fn constants() -> Vec<(&'static str, String, String)>;

    /// The topic type name, `pkg/msg/Name` (what `ros2 topic info` shows).
    fn type_name() -> String {
        format!("{}/msg/{}", Self::PACKAGE, Self::NAME)
    }

    /// The DDS type name, `pkg::msg::dds_::Name_` (what a plain DDS peer must use).
    fn dds_type_name() -> String {
        format!("{}::msg::dds_::{}_", Self::PACKAGE, Self::NAME)
    }
}

/// The ROS type of a field: the one its Rust type implies, or the one named with `as`.
macro_rules! field_ros_type {
    ($rust:ty) => {
        <$rust as RosType>::ros_type()
    };
    ($rust:ty, $ros:literal) => {
        String::from($ros)
    };
}

/// Declare a message: the struct (with `Debug, Clone, PartialEq, Serialize, Deserialize`),
/// its associated constants, and its [`RosType`] and [`RosMessage`] impls.
///
/// ```text
/// ros_message! {
///     /// Doc.
///     #[derive(Default)]
///     "pkg" Name {
///         /// Field doc.
///         field: f64,
///         level: u8 as "byte",
///     }
///     const {
///         /// Constant doc.
///         OK: u8 as "byte" = 0,
///     }
/// }
/// ```
macro_rules! ros_message {
    (
        $(#[$attr:meta])*
        $pkg:literal $name:ident {
            $( $(#[$fattr:meta])* $field:ident : $fty:ty $(as $fros:literal)? ),* $(,)?
        }
        $(const {
            $( $(#[$cattr:meta])* $cname:ident : $cty:ty $(as $cros:literal)? = $cval:expr ),* $(,)?
        })?
    ) => {
        $(#[$attr])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        pub struct $name {
            $( $(#[$fattr])* pub $field: $fty, )*
        }

        $(impl $name {
            $( $(#[$cattr])* pub const $cname: $cty = $cval; )*
        })?

        impl RosType for $name {
            fn ros_type() -> String {
                format!("{}/{}", $pkg, stringify!($name))
            }

            fn collect_definitions(out: &mut Vec<Definition>) {
                let name = stringify!($name);
                if out.iter().any(|d| d.package == $pkg && d.name == name) {
                    return;
                }
                out.push(Definition {
                    package: $pkg,
                    name,
                    fields: <Self as RosMessage>::fields(),
                    constants: <Self as RosMessage>::constants(),
                });
                $( <$fty as RosType>::collect_definitions(out); )*
            }
        }

        impl RosMessage for $name {
            const PACKAGE: &'static str = $pkg;
            const NAME: &'static str = stringify!($name);

            fn fields() -> Vec<(&'static str, String)> {
                vec![$(
                    (
                        stringify!($field).trim_start_matches("r#"),
                        field_ros_type!($fty $(, $fros)?),
                    ),
                )*]
            }

            fn constants() -> Vec<(&'static str, String, String)> {
                vec![$($(
                    (
                        stringify!($cname),
                        field_ros_type!($cty $(, $cros)?),
                        Self::$cname.to_string(),
                    ),
                )*)?]
            }
        }
    };
}

// ---------------------------------------------------------------------------------------
// builtin_interfaces, std_msgs, rosgraph_msgs

ros_message! {
    /// builtin_interfaces/Time: a point in time (sim time in gelsim), `sec` + `nanosec`
    /// with `nanosec` in [0, 1e9).
    #[derive(Default, Copy)]
    "builtin_interfaces" Time {
        /// Whole seconds, s.
        sec: i32,
        /// Nanoseconds past `sec`, ns, [0, 1e9).
        nanosec: u32,
    }
}

ros_message! {
    /// builtin_interfaces/Duration: a span of time, `sec` + `nanosec` with `nanosec` in
    /// [0, 1e9) (so −0.5 s is sec = −1, nanosec = 5e8). Zero means "forever" for a
    /// Marker's lifetime.
    #[derive(Default, Copy)]
    "builtin_interfaces" Duration {
        /// Whole seconds, s.
        sec: i32,
        /// Nanoseconds past `sec`, ns, [0, 1e9).
        nanosec: u32,
    }
}

const NS_PER_S: f64 = 1e9;

/// Seconds → (sec, nanosec): rounded to the nearest nanosecond, carried into `sec` when
/// the rounding reaches 1e9 ns, floor-based for negative times, saturated at the i32
/// range (NaN → 0).
fn split_seconds(t_s: f64) -> (i32, u32) {
    if t_s.is_nan() {
        return (0, 0);
    }
    let mut sec = t_s.floor();
    // t − floor(t) is exact for |t| < 2^52, so only the final rounding loses anything.
    let mut ns = ((t_s - sec) * NS_PER_S).round();
    if ns >= NS_PER_S {
        sec += 1.0;
        ns -= NS_PER_S;
    }
    if sec > f64::from(i32::MAX) {
        (i32::MAX, 999_999_999)
    } else if sec < f64::from(i32::MIN) {
        (i32::MIN, 0)
    } else {
        (sec as i32, ns as u32)
    }
}

fn join_seconds(sec: i32, nanosec: u32) -> f64 {
    f64::from(sec) + f64::from(nanosec) / NS_PER_S
}

impl Time {
    /// The time `t_s` seconds after the epoch (sim time: after t = 0), to the nearest ns.
    pub fn from_seconds(t_s: f64) -> Self {
        let (sec, nanosec) = split_seconds(t_s);
        Time { sec, nanosec }
    }

    /// Seconds since the epoch, s.
    pub fn to_seconds(self) -> f64 {
        join_seconds(self.sec, self.nanosec)
    }
}

impl Duration {
    /// A span of `t_s` seconds, to the nearest ns.
    pub fn from_seconds(t_s: f64) -> Self {
        let (sec, nanosec) = split_seconds(t_s);
        Duration { sec, nanosec }
    }

    /// The span, s.
    pub fn to_seconds(self) -> f64 {
        join_seconds(self.sec, self.nanosec)
    }
}

ros_message! {
    /// std_msgs/Header: stamp (sim time) and coordinate frame of the data.
    #[derive(Default)]
    "std_msgs" Header {
        /// When the data hold (sim time).
        stamp: Time,
        /// Frame the data are expressed in (REP-105 name, e.g. `world`, `walker/base_link`).
        frame_id: String,
    }
}

ros_message! {
    /// std_msgs/ColorRGBA: a colour, each channel in [0, 1].
    #[derive(Default, Copy)]
    "std_msgs" ColorRGBA {
        /// Red, [0, 1].
        r: f32,
        /// Green, [0, 1].
        g: f32,
        /// Blue, [0, 1].
        b: f32,
        /// Opacity, [0, 1] (0 is invisible).
        a: f32,
    }
}

ros_message! {
    /// rosgraph_msgs/Clock: the sim clock, published on `/clock` when running on sim time.
    #[derive(Default, Copy)]
    "rosgraph_msgs" Clock {
        /// Current sim time.
        clock: Time,
    }
}

// ---------------------------------------------------------------------------------------
// geometry_msgs, tf2_msgs

ros_message! {
    /// geometry_msgs/Vector3: a free vector (its unit is the field's: m, T, …).
    #[derive(Default, Copy)]
    "geometry_msgs" Vector3 {
        /// x component.
        x: f64,
        /// y component.
        y: f64,
        /// z component.
        z: f64,
    }
}

ros_message! {
    /// geometry_msgs/Point: a position, m.
    #[derive(Default, Copy)]
    "geometry_msgs" Point {
        /// x, m.
        x: f64,
        /// y, m.
        y: f64,
        /// z, m.
        z: f64,
    }
}

ros_message! {
    /// geometry_msgs/Quaternion: an orientation (x, y, z, w); the default is the identity,
    /// as in the `.msg` (`float64 w 1`).
    #[derive(Copy)]
    "geometry_msgs" Quaternion {
        /// x (i) component.
        x: f64,
        /// y (j) component.
        y: f64,
        /// z (k) component.
        z: f64,
        /// w (real) component.
        w: f64,
    }
}

impl Default for Quaternion {
    fn default() -> Self {
        Quaternion {
            x: 0.0,
            y: 0.0,
            z: 0.0,
            w: 1.0,
        }
    }
}

ros_message! {
    /// geometry_msgs/Pose: position (m) and orientation.
    #[derive(Default, Copy)]
    "geometry_msgs" Pose {
        /// Position, m.
        position: Point,
        /// Orientation.
        orientation: Quaternion,
    }
}

ros_message! {
    /// geometry_msgs/PoseStamped: a pose in `header.frame_id` at `header.stamp`.
    #[derive(Default)]
    "geometry_msgs" PoseStamped {
        /// Stamp and frame.
        header: Header,
        /// The pose.
        pose: Pose,
    }
}

ros_message! {
    /// geometry_msgs/Transform: translation (m) and rotation of a child frame in its parent.
    #[derive(Default, Copy)]
    "geometry_msgs" Transform {
        /// Child origin in the parent frame, m.
        translation: Vector3,
        /// Child orientation in the parent frame.
        rotation: Quaternion,
    }
}

ros_message! {
    /// geometry_msgs/TransformStamped: `child_frame_id` in `header.frame_id`.
    #[derive(Default)]
    "geometry_msgs" TransformStamped {
        /// Stamp and parent frame.
        header: Header,
        /// Child frame (e.g. `walker/base_link`).
        child_frame_id: String,
        /// The transform parent → child.
        transform: Transform,
    }
}

ros_message! {
    /// tf2_msgs/TFMessage: what `/tf` carries.
    #[derive(Default)]
    "tf2_msgs" TFMessage {
        /// The transforms.
        transforms: Vec<TransformStamped>,
    }
}

ros_message! {
    /// geometry_msgs/Twist: a velocity, linear (m/s) and angular (rad/s).
    #[derive(Default, Copy)]
    "geometry_msgs" Twist {
        /// Linear velocity, m/s.
        linear: Vector3,
        /// Angular velocity, rad/s.
        angular: Vector3,
    }
}

/// A 6×6 covariance, row major, as `float64[36]` (x, y, z, rotation about x, y, z).
/// Serde handles arrays only up to 32 elements, so this wraps the array and is written
/// as a tuple, which is how CDR lays out a fixed-size array.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Covariance(pub [f64; 36]);

impl Default for Covariance {
    fn default() -> Self {
        Covariance([0.0; 36])
    }
}

impl RosType for Covariance {
    fn ros_type() -> String {
        <[f64; 36] as RosType>::ros_type()
    }
}

impl Serialize for Covariance {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeTuple;
        let mut tuple = serializer.serialize_tuple(36)?;
        for x in &self.0 {
            tuple.serialize_element(x)?;
        }
        tuple.end()
    }
}

impl<'de> Deserialize<'de> for Covariance {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Elements;
        impl<'de> serde::de::Visitor<'de> for Elements {
            type Value = Covariance;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("36 float64")
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(
                self,
                mut seq: A,
            ) -> Result<Covariance, A::Error> {
                let mut out = [0.0; 36];
                for (i, x) in out.iter_mut().enumerate() {
                    *x = seq
                        .next_element()?
                        .ok_or_else(|| serde::de::Error::invalid_length(i, &self))?;
                }
                Ok(Covariance(out))
            }
        }
        deserializer.deserialize_tuple(36, Elements)
    }
}

ros_message! {
    /// geometry_msgs/PoseWithCovariance: a pose and its uncertainty (gelsim's is exact:
    /// all zeros).
    #[derive(Default)]
    "geometry_msgs" PoseWithCovariance {
        /// The pose.
        pose: Pose,
        /// Its covariance (m², rad²).
        covariance: Covariance,
    }
}

ros_message! {
    /// geometry_msgs/TwistWithCovariance: a twist and its uncertainty (gelsim's is
    /// exact: all zeros).
    #[derive(Default)]
    "geometry_msgs" TwistWithCovariance {
        /// The twist.
        twist: Twist,
        /// Its covariance ((m/s)², (rad/s)²).
        covariance: Covariance,
    }
}

// ---------------------------------------------------------------------------------------
// nav_msgs

ros_message! {
    /// nav_msgs/Odometry: the pose in `header.frame_id` and the twist in
    /// `child_frame_id` (REP-105).
    #[derive(Default)]
    "nav_msgs" Odometry {
        /// Stamp and the pose's frame.
        header: Header,
        /// The twist's frame (e.g. `walker/base_link`).
        child_frame_id: String,
        /// Pose of `child_frame_id` in `header.frame_id`.
        pose: PoseWithCovariance,
        /// Velocity of `child_frame_id`, in its own axes.
        twist: TwistWithCovariance,
    }
}

// ---------------------------------------------------------------------------------------
// sensor_msgs

ros_message! {
    /// sensor_msgs/MagneticField: a magnetic flux density, T.
    #[derive(Default)]
    "sensor_msgs" MagneticField {
        /// Stamp and the frame the vector is expressed in.
        header: Header,
        /// B, T.
        magnetic_field: Vector3,
        /// Row-major covariance about x, y, z, T²; all zeros = unknown.
        magnetic_field_covariance: [f64; 9],
    }
}

ros_message! {
    /// sensor_msgs/CompressedImage (a Marker's texture).
    #[derive(Default)]
    "sensor_msgs" CompressedImage {
        /// Acquisition stamp and camera frame.
        header: Header,
        /// `jpeg`, `png`, …
        format: String,
        /// The compressed image bytes.
        data: Vec<u8>,
    }
}

// ---------------------------------------------------------------------------------------
// diagnostic_msgs

ros_message! {
    /// diagnostic_msgs/KeyValue: one named value of a diagnostic status.
    #[derive(Default)]
    "diagnostic_msgs" KeyValue {
        /// What the value is (say the unit, e.g. `real_time_factor`, `newton_iterations`).
        key: String,
        /// The value, as text.
        value: String,
    }
}

ros_message! {
    /// diagnostic_msgs/DiagnosticStatus: the state of one component.
    #[derive(Default)]
    "diagnostic_msgs" DiagnosticStatus {
        /// [`DiagnosticStatus::OK`], `WARN`, `ERROR` or `STALE` (a ROS `byte`).
        level: u8 as "byte",
        /// Component name.
        name: String,
        /// Human-readable summary.
        message: String,
        /// Hardware (or, here, simulated robot) identifier.
        hardware_id: String,
        /// Named values.
        values: Vec<KeyValue>,
    }
    const {
        /// Working as expected.
        OK: u8 as "byte" = 0,
        /// Working, with a problem worth knowing.
        WARN: u8 as "byte" = 1,
        /// Not working.
        ERROR: u8 as "byte" = 2,
        /// No recent information.
        STALE: u8 as "byte" = 3,
    }
}

ros_message! {
    /// diagnostic_msgs/DiagnosticArray: what `/diagnostics` carries.
    #[derive(Default)]
    "diagnostic_msgs" DiagnosticArray {
        /// Stamp.
        header: Header,
        /// One status per component.
        status: Vec<DiagnosticStatus>,
    }
}

// ---------------------------------------------------------------------------------------
// visualization_msgs (complete Humble/Jazzy field list)

ros_message! {
    /// visualization_msgs/UVCoordinate: texture coordinates of a triangle-list vertex.
    #[derive(Default, Copy)]
    "visualization_msgs" UVCoordinate {
        /// u, [0, 1].
        u: f32,
        /// v, [0, 1].
        v: f32,
    }
}

ros_message! {
    /// visualization_msgs/MeshFile: an embedded mesh file.
    #[derive(Default)]
    "visualization_msgs" MeshFile {
        /// File name (its extension tells the format).
        filename: String,
        /// File contents.
        data: Vec<u8>,
    }
}

ros_message! {
    /// visualization_msgs/Marker: one shape for RViz or Foxglove (the field list of Humble
    /// and Jazzy; Jazzy adds the `ARROW_STRIP` constant only).
    #[derive(Default)]
    "visualization_msgs" Marker {
        /// Stamp and frame.
        header: Header,
        /// Namespace; (ns, id) identifies the marker.
        ns: String,
        /// Id within `ns`.
        id: i32,
        /// Shape: [`Marker::ARROW`] …
        r#type: i32,
        /// [`Marker::ADD`], `DELETE` or `DELETEALL`.
        action: i32,
        /// Pose in `header.frame_id`, m.
        pose: Pose,
        /// Size, m (meaning depends on `type`; 1 = 1 m).
        scale: Vector3,
        /// Colour (a = 0 is invisible).
        color: ColorRGBA,
        /// How long the marker stays; zero = forever.
        lifetime: Duration,
        /// Re-transform into `header.frame_id` every frame.
        frame_locked: bool,
        /// Vertices of list and strip types, m.
        points: Vec<Point>,
        /// Per-vertex colours (empty = `color`).
        colors: Vec<ColorRGBA>,
        /// Texture URI (`resource://`, `file://`, `package://`) or empty.
        texture_resource: String,
        /// Embedded texture (`texture_resource` = `embedded://…`).
        texture: CompressedImage,
        /// Texture coordinates, one per point.
        uv_coordinates: Vec<UVCoordinate>,
        /// Text of `TEXT_VIEW_FACING`.
        text: String,
        /// Mesh URI of `MESH_RESOURCE`.
        mesh_resource: String,
        /// Embedded mesh (`mesh_resource` = `embedded://…`).
        mesh_file: MeshFile,
        /// Use the mesh's own materials.
        mesh_use_embedded_materials: bool,
    }
    const {
        /// An arrow.
        ARROW: i32 = 0,
        /// A box.
        CUBE: i32 = 1,
        /// A sphere.
        SPHERE: i32 = 2,
        /// A cylinder.
        CYLINDER: i32 = 3,
        /// A polyline through `points`.
        LINE_STRIP: i32 = 4,
        /// Line segments between pairs of `points`.
        LINE_LIST: i32 = 5,
        /// A box at each of `points`.
        CUBE_LIST: i32 = 6,
        /// A sphere at each of `points`.
        SPHERE_LIST: i32 = 7,
        /// A square at each of `points`.
        POINTS: i32 = 8,
        /// Text facing the viewer.
        TEXT_VIEW_FACING: i32 = 9,
        /// A mesh.
        MESH_RESOURCE: i32 = 10,
        /// Triangles, three `points` each.
        TRIANGLE_LIST: i32 = 11,
        /// Arrows along `points` (Jazzy and later; Humble viewers ignore it).
        ARROW_STRIP: i32 = 12,
        /// Add or replace.
        ADD: i32 = 0,
        /// Same as ADD.
        MODIFY: i32 = 0,
        /// Remove (ns, id).
        DELETE: i32 = 2,
        /// Remove all markers (of `ns`, if given).
        DELETEALL: i32 = 3,
    }
}

ros_message! {
    /// visualization_msgs/MarkerArray.
    #[derive(Default)]
    "visualization_msgs" MarkerArray {
        /// The markers.
        markers: Vec<Marker>,
    }
}

// ---------------------------------------------------------------------------------------
// gelsim_msgs (msgs/msg/*.msg is the source of truth; tests/ros_msgs.rs compares)

ros_message! {
    /// gelsim_msgs/LightCommand: set (or add) one light source of the scene; takes effect at
    /// the next step and stays until the next command for the same source.
    #[derive(Default)]
    "gelsim_msgs" LightCommand {
        /// Stamp (informational) and frame (world).
        header: Header,
        /// Name of the light source (the scene's `lights[].name`).
        source: String,
        /// Intensity on a face it hits head-on, W/m² (1 mW/cm² = 10 W/m²), [0, 1e6].
        intensity_w_per_m2: f64,
        /// Whether `direction` is given (false: the source keeps its direction).
        has_direction: bool,
        /// Propagation direction, world frame, any length (normalised on receipt).
        direction: Vector3,
        /// Whether the spot is given (false: lights everything).
        has_spot: bool,
        /// Spot centre x, world frame, m.
        spot_center_x_m: f64,
        /// Spot centre y, world frame, m.
        spot_center_y_m: f64,
        /// Spot radius, m, (0, 10].
        spot_radius_m: f64,
    }
}

ros_message! {
    /// gelsim_msgs/FieldStep: one uniform magnetic field B(t), or one step of a program.
    #[derive(Default)]
    "gelsim_msgs" FieldStep {
        /// [`FieldStep::OFF`], `CONSTANT`, `ROTATING` or `OSCILLATING`.
        kind: u8,
        /// How long the step is held, s (programs only).
        duration_s: f64,
        /// Amplitude of the rotating or oscillating part, T, [0, 1].
        amplitude_t: f64,
        /// Frequency, Hz, [0, 1000].
        frequency_hz: f64,
        /// Phase at the step's start, rad.
        phase_rad: f64,
        /// ROTATING: direction of B at phase 0.
        basis_u: Vector3,
        /// ROTATING: second in-plane direction (made orthonormal to `basis_u`).
        basis_v: Vector3,
        /// ROTATING: +1 turns `basis_u` toward `basis_v`, −1 the other way.
        sense: i8,
        /// OSCILLATING: direction of the oscillation.
        axis: Vector3,
        /// CONSTANT: the field; ROTATING, OSCILLATING: a constant bias added, T.
        offset_t: Vector3,
    }
    const {
        /// No field.
        OFF: u8 = 0,
        /// B = offset_t.
        CONSTANT: u8 = 1,
        /// B turns in the plane of basis_u, basis_v.
        ROTATING: u8 = 2,
        /// B = offset_t + amplitude sin(2π f t + phase) axis.
        OSCILLATING: u8 = 3,
    }
}

ros_message! {
    /// gelsim_msgs/FieldCommand: replace the applied field (one field, or a program).
    #[derive(Default)]
    "gelsim_msgs" FieldCommand {
        /// Stamp (informational).
        header: Header,
        /// The field, when `program` is empty.
        field: FieldStep,
        /// Timed steps (used when non-empty).
        program: Vec<FieldStep>,
        /// Repeat the program after its last step.
        repeat: bool,
    }
}

ros_message! {
    /// gelsim_msgs/LegSpan: span of a walker's limbs or of a strip's ends.
    #[derive(Default)]
    "gelsim_msgs" LegSpan {
        /// Sim time and frame.
        header: Header,
        /// Leg-tip distance (walker) or end-to-end distance (strip), m.
        leg_span_m: f64,
        /// Arm-tip distance, m; NaN when the body has no arms.
        arm_span_m: f64,
    }
}

ros_message! {
    /// gelsim_msgs/LimbState: shape of one limb.
    #[derive(Default)]
    "gelsim_msgs" LimbState {
        /// Limb name (e.g. `leg_front`).
        name: String,
        /// Tip position, world frame, m.
        tip: Point,
        /// Mean bend curvature (tangent turning over arc length), 1/m.
        bend_curvature_per_m: f64,
    }
}

ros_message! {
    /// gelsim_msgs/BodyState: the full observable state at one instant.
    #[derive(Default)]
    "gelsim_msgs" BodyState {
        /// Sim time and world frame.
        header: Header,
        /// Centroid and base orientation, world frame, m.
        pose: Pose,
        /// Yaw of the base x axis about world z, rad.
        heading_rad: f64,
        /// Leg span, m.
        leg_span_m: f64,
        /// Arm span, m; NaN without arms.
        arm_span_m: f64,
        /// Centroid displacement since t = 0 in the x–y plane, m.
        travelled_m: f64,
        /// Centroid path length since t = 0, m.
        path_length_m: f64,
        /// Applied field, world frame, T.
        field_t: Vector3,
        /// Mean spiropyran fraction of the photoactive pieces, [0, 1].
        mean_sp_fraction: f64,
        /// Limb shapes.
        limbs: Vec<LimbState>,
        /// Pose of every rigid piece, world frame (hub first, or root to tip).
        pieces: Vec<Pose>,
    }
}

// ---------------------------------------------------------------------------------------
// Small constructors

impl From<[f64; 3]> for Vector3 {
    fn from([x, y, z]: [f64; 3]) -> Self {
        Vector3 { x, y, z }
    }
}

impl From<Vector3> for [f64; 3] {
    fn from(v: Vector3) -> Self {
        [v.x, v.y, v.z]
    }
}

impl From<[f64; 3]> for Point {
    fn from([x, y, z]: [f64; 3]) -> Self {
        Point { x, y, z }
    }
}

impl Quaternion {
    /// From `[x, y, z, w]` (gelsim's `orientation_xyzw` order).
    pub fn from_xyzw([x, y, z, w]: [f64; 4]) -> Self {
        Quaternion { x, y, z, w }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_rounds_to_the_nearest_nanosecond_and_carries() {
        assert_eq!(
            Time::from_seconds(1.9999999999),
            Time { sec: 2, nanosec: 0 }
        );
        assert_eq!(
            Time::from_seconds(1.25),
            Time {
                sec: 1,
                nanosec: 250_000_000
            }
        );
        assert_eq!(
            Time::from_seconds(0.0000000016),
            Time { sec: 0, nanosec: 2 }
        );
        // 0.1 s steps summed in f64 drift below the decimal value; rounding hides it.
        let t: f64 = (0..30).map(|_| 0.1).sum();
        assert_eq!(Time::from_seconds(t), Time { sec: 3, nanosec: 0 });
        assert_eq!(Time::from_seconds(f64::NAN), Time::default());
    }

    #[test]
    fn negative_spans_keep_nanosec_positive() {
        assert_eq!(
            Duration::from_seconds(-0.5),
            Duration {
                sec: -1,
                nanosec: 500_000_000
            }
        );
        assert_eq!(Duration::from_seconds(-0.5).to_seconds(), -0.5);
        assert_eq!(
            Duration::from_seconds(-1e-10),
            Duration { sec: 0, nanosec: 0 }
        );
    }

    #[test]
    fn out_of_range_times_saturate() {
        assert_eq!(Time::from_seconds(1e12).sec, i32::MAX);
        assert_eq!(Time::from_seconds(1e12).nanosec, 999_999_999);
        assert_eq!(
            Time::from_seconds(-1e12),
            Time {
                sec: i32::MIN,
                nanosec: 0
            }
        );
    }

    #[test]
    fn names_and_field_tables_come_from_the_declaration() {
        assert_eq!(PoseStamped::type_name(), "geometry_msgs/msg/PoseStamped");
        assert_eq!(
            FieldCommand::dds_type_name(),
            "gelsim_msgs::msg::dds_::FieldCommand_"
        );
        assert_eq!(
            MagneticField::fields(),
            vec![
                ("header", "std_msgs/Header".to_string()),
                ("magnetic_field", "geometry_msgs/Vector3".to_string()),
                ("magnetic_field_covariance", "float64[9]".to_string()),
            ]
        );
        assert_eq!(Marker::fields()[3], ("type", "int32".to_string()));
        assert_eq!(DiagnosticStatus::fields()[0], ("level", "byte".to_string()));
        assert_eq!(
            DiagnosticStatus::constants()[2],
            ("ERROR", "byte".to_string(), "2".to_string())
        );
        assert_eq!(Quaternion::default().w, 1.0);
        assert!(Vector3::constants().is_empty());
    }
}
