"""ROS 2 message types as cyclonedds-python IDL structs, for an independent DDS peer.

Each struct's `typename` is the DDS name ROS 2 gives the type (`pkg::msg::dds_::Type_`),
and its fields follow the .msg file in order, with the IDL types rosidl maps them to
(float64 -> double, uint8 -> uint8, int8 -> int8, byte -> octet, string -> string,
`T[]` -> sequence<T>, `T[N]` -> T[N]).

Wire format: ROS 2 (rmw_cyclonedds, rmw_fastrtps, RustDDS/ros2-client) exchanges plain
CDR, i.e. XCDR1, little-endian, behind the 4-byte encapsulation header 00 01 00 00
(CDR_LE), with 8-byte alignment of float64 relative to the end of that header. All the
structs here are `final` (the IDL default, and what rosidl generates) and carry the
`@annotate.cdrv0` annotation, which in cyclonedds-python removes XCDR2 from the type's
supported representations, so `serialize()` uses XCDR1 even without a writer QoS. The
peer also sets `Policy.DataRepresentation(use_cdrv0_representation=True)` on every
reader and writer, so the DataWriter serialises with `use_version_2=False` and the
QoS it advertises in discovery is XCDR1 only (see `xcdr1_qos_policy`).

The gelsim_msgs constants (FieldStep.OFF ...) are plain class attributes: they are not
fields and take no space on the wire.
"""

from dataclasses import dataclass
from dataclasses import field as _f

from cyclonedds.idl import IdlStruct
from cyclonedds.idl import annotations as annotate
from cyclonedds.idl.types import (
    array,
    byte,
    float32,
    float64,
    int8,
    int32,
    sequence,
    uint8,
    uint32,
)


def _ros(cls):
    """final + XCDR1-only (cyclonedds' `cdrv0`) for a ROS 2 message struct."""
    return annotate.cdrv0(annotate.final(cls))


# --- builtin_interfaces -------------------------------------------------------------


@_ros
@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32 = 0
    nanosec: uint32 = 0

    def to_sec(self) -> float:
        return self.sec + self.nanosec * 1e-9


# --- std_msgs -----------------------------------------------------------------------


@_ros
@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time = _f(default_factory=Time)
    frame_id: str = ""


# --- geometry_msgs ------------------------------------------------------------------


@_ros
@dataclass
class Vector3(IdlStruct, typename="geometry_msgs::msg::dds_::Vector3_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@_ros
@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0


@_ros
@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64 = 0.0
    y: float64 = 0.0
    z: float64 = 0.0
    w: float64 = 1.0


@_ros
@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point = _f(default_factory=Point)
    orientation: Quaternion = _f(default_factory=Quaternion)


@_ros
@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header = _f(default_factory=Header)
    pose: Pose = _f(default_factory=Pose)


@_ros
@dataclass
class Transform(IdlStruct, typename="geometry_msgs::msg::dds_::Transform_"):
    translation: Vector3 = _f(default_factory=Vector3)
    rotation: Quaternion = _f(default_factory=Quaternion)


@_ros
@dataclass
class TransformStamped(IdlStruct, typename="geometry_msgs::msg::dds_::TransformStamped_"):
    header: Header = _f(default_factory=Header)
    child_frame_id: str = ""
    transform: Transform = _f(default_factory=Transform)


@_ros
@dataclass
class Twist(IdlStruct, typename="geometry_msgs::msg::dds_::Twist_"):
    linear: Vector3 = _f(default_factory=Vector3)
    angular: Vector3 = _f(default_factory=Vector3)


@_ros
@dataclass
class PoseWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::PoseWithCovariance_"):
    pose: Pose = _f(default_factory=Pose)
    covariance: array[float64, 36] = _f(default_factory=lambda: [0.0] * 36)


@_ros
@dataclass
class TwistWithCovariance(IdlStruct, typename="geometry_msgs::msg::dds_::TwistWithCovariance_"):
    twist: Twist = _f(default_factory=Twist)
    covariance: array[float64, 36] = _f(default_factory=lambda: [0.0] * 36)


# --- nav_msgs -----------------------------------------------------------------------


@_ros
@dataclass
class Odometry(IdlStruct, typename="nav_msgs::msg::dds_::Odometry_"):
    header: Header = _f(default_factory=Header)
    child_frame_id: str = ""
    pose: PoseWithCovariance = _f(default_factory=PoseWithCovariance)
    twist: TwistWithCovariance = _f(default_factory=TwistWithCovariance)


# --- tf2_msgs -----------------------------------------------------------------------


@_ros
@dataclass
class TFMessage(IdlStruct, typename="tf2_msgs::msg::dds_::TFMessage_"):
    transforms: sequence[TransformStamped] = _f(default_factory=list)


# --- rosgraph_msgs ------------------------------------------------------------------


@_ros
@dataclass
class Clock(IdlStruct, typename="rosgraph_msgs::msg::dds_::Clock_"):
    clock: Time = _f(default_factory=Time)


# --- sensor_msgs --------------------------------------------------------------------


@_ros
@dataclass
class MagneticField(IdlStruct, typename="sensor_msgs::msg::dds_::MagneticField_"):
    header: Header = _f(default_factory=Header)
    magnetic_field: Vector3 = _f(default_factory=Vector3)
    magnetic_field_covariance: array[float64, 9] = _f(default_factory=lambda: [0.0] * 9)


# --- diagnostic_msgs ----------------------------------------------------------------


@_ros
@dataclass
class KeyValue(IdlStruct, typename="diagnostic_msgs::msg::dds_::KeyValue_"):
    key: str = ""
    value: str = ""


@_ros
@dataclass
class DiagnosticStatus(IdlStruct, typename="diagnostic_msgs::msg::dds_::DiagnosticStatus_"):
    # `byte level` in the .msg: an octet on the wire.
    level: byte = 0
    name: str = ""
    message: str = ""
    hardware_id: str = ""
    values: sequence[KeyValue] = _f(default_factory=list)


DiagnosticStatus.OK = 0
DiagnosticStatus.WARN = 1
DiagnosticStatus.ERROR = 2
DiagnosticStatus.STALE = 3


@_ros
@dataclass
class DiagnosticArray(IdlStruct, typename="diagnostic_msgs::msg::dds_::DiagnosticArray_"):
    header: Header = _f(default_factory=Header)
    status: sequence[DiagnosticStatus] = _f(default_factory=list)


# --- gelsim_msgs (msgs/msg/*.msg) ---------------------------------------------------


@_ros
@dataclass
class LightCommand(IdlStruct, typename="gelsim_msgs::msg::dds_::LightCommand_"):
    header: Header = _f(default_factory=Header)
    source: str = ""
    intensity_w_per_m2: float64 = 0.0
    has_direction: bool = False
    direction: Vector3 = _f(default_factory=Vector3)
    has_spot: bool = False
    spot_center_x_m: float64 = 0.0
    spot_center_y_m: float64 = 0.0
    spot_radius_m: float64 = 0.0


@_ros
@dataclass
class FieldStep(IdlStruct, typename="gelsim_msgs::msg::dds_::FieldStep_"):
    kind: uint8 = 0
    duration_s: float64 = 0.0
    amplitude_t: float64 = 0.0
    frequency_hz: float64 = 0.0
    phase_rad: float64 = 0.0
    basis_u: Vector3 = _f(default_factory=Vector3)
    basis_v: Vector3 = _f(default_factory=Vector3)
    sense: int8 = 0
    axis: Vector3 = _f(default_factory=Vector3)
    offset_t: Vector3 = _f(default_factory=Vector3)


FieldStep.OFF = 0
FieldStep.CONSTANT = 1
FieldStep.ROTATING = 2
FieldStep.OSCILLATING = 3


@_ros
@dataclass
class FieldCommand(IdlStruct, typename="gelsim_msgs::msg::dds_::FieldCommand_"):
    header: Header = _f(default_factory=Header)
    field: FieldStep = _f(default_factory=FieldStep)
    program: sequence[FieldStep] = _f(default_factory=list)
    repeat: bool = False


@_ros
@dataclass
class LegSpan(IdlStruct, typename="gelsim_msgs::msg::dds_::LegSpan_"):
    header: Header = _f(default_factory=Header)
    leg_span_m: float64 = 0.0
    arm_span_m: float64 = 0.0


@_ros
@dataclass
class LimbState(IdlStruct, typename="gelsim_msgs::msg::dds_::LimbState_"):
    name: str = ""
    tip: Point = _f(default_factory=Point)
    bend_curvature_per_m: float64 = 0.0


@_ros
@dataclass
class BodyState(IdlStruct, typename="gelsim_msgs::msg::dds_::BodyState_"):
    header: Header = _f(default_factory=Header)
    pose: Pose = _f(default_factory=Pose)
    heading_rad: float64 = 0.0
    leg_span_m: float64 = 0.0
    arm_span_m: float64 = 0.0
    travelled_m: float64 = 0.0
    path_length_m: float64 = 0.0
    field_t: Vector3 = _f(default_factory=Vector3)
    mean_sp_fraction: float64 = 0.0
    limbs: sequence[LimbState] = _f(default_factory=list)
    pieces: sequence[Pose] = _f(default_factory=list)


# --- malformed on purpose (robustness tests) ----------------------------------------


@_ros
@dataclass
class TruncatedFieldCommand(IdlStruct, typename="gelsim_msgs::msg::dds_::FieldCommand_"):
    """Same DDS type name as FieldCommand, far too short a body: a header and one byte.

    A node that trusts the type name gets a sample that ends before FieldStep does; it
    must reject it, not panic or read past the end.
    """

    header: Header = _f(default_factory=Header)
    kind: uint8 = 0


# --- visualization_msgs (ROS 2 Jazzy; Humble has the same fields) --------------------


@_ros
@dataclass
class Duration(IdlStruct, typename="builtin_interfaces::msg::dds_::Duration_"):
    sec: int32 = 0
    nanosec: uint32 = 0


@_ros
@dataclass
class ColorRGBA(IdlStruct, typename="std_msgs::msg::dds_::ColorRGBA_"):
    r: float32 = 0.0
    g: float32 = 0.0
    b: float32 = 0.0
    a: float32 = 0.0


@_ros
@dataclass
class CompressedImage(IdlStruct, typename="sensor_msgs::msg::dds_::CompressedImage_"):
    header: Header = _f(default_factory=Header)
    format: str = ""
    data: sequence[uint8] = _f(default_factory=list)


@_ros
@dataclass
class UVCoordinate(IdlStruct, typename="visualization_msgs::msg::dds_::UVCoordinate_"):
    u: float32 = 0.0
    v: float32 = 0.0


@_ros
@dataclass
class MeshFile(IdlStruct, typename="visualization_msgs::msg::dds_::MeshFile_"):
    filename: str = ""
    data: sequence[uint8] = _f(default_factory=list)


@_ros
@dataclass
class Marker(IdlStruct, typename="visualization_msgs::msg::dds_::Marker_"):
    header: Header = _f(default_factory=Header)
    ns: str = ""
    id: int32 = 0
    type: int32 = 0
    action: int32 = 0
    pose: Pose = _f(default_factory=Pose)
    scale: Vector3 = _f(default_factory=Vector3)
    color: ColorRGBA = _f(default_factory=ColorRGBA)
    lifetime: Duration = _f(default_factory=Duration)
    frame_locked: bool = False
    points: sequence[Point] = _f(default_factory=list)
    colors: sequence[ColorRGBA] = _f(default_factory=list)
    texture_resource: str = ""
    texture: CompressedImage = _f(default_factory=CompressedImage)
    uv_coordinates: sequence[UVCoordinate] = _f(default_factory=list)
    text: str = ""
    mesh_resource: str = ""
    mesh_file: MeshFile = _f(default_factory=MeshFile)
    mesh_use_embedded_materials: bool = False


@_ros
@dataclass
class MarkerArray(IdlStruct, typename="visualization_msgs::msg::dds_::MarkerArray_"):
    markers: sequence[Marker] = _f(default_factory=list)


ALL_TYPES = [
    Time,
    Header,
    Vector3,
    Point,
    Quaternion,
    Pose,
    PoseStamped,
    Transform,
    TransformStamped,
    Twist,
    PoseWithCovariance,
    TwistWithCovariance,
    Odometry,
    TFMessage,
    Clock,
    MagneticField,
    KeyValue,
    DiagnosticStatus,
    DiagnosticArray,
    LightCommand,
    FieldStep,
    FieldCommand,
    LegSpan,
    LimbState,
    BodyState,
    Duration,
    ColorRGBA,
    CompressedImage,
    UVCoordinate,
    MeshFile,
    Marker,
    MarkerArray,
]


def raw_struct(typename: str, nbytes: int):
    """A struct of one `uint8[nbytes]` member under `typename`: serialises to the CDR_LE
    header followed by exactly the given bytes (alignment 1, no length prefix)."""
    from cyclonedds.idl import make_idl_struct

    cls = make_idl_struct(f"Raw{nbytes}", typename, {"body": array[uint8, nbytes]})
    return _ros(cls)


def unwrap_hint(hint):
    """What a field's type hint (typing.get_type_hints(..., include_extras=True)) is:
    ("sequence", subtype, None), ("array", subtype, length), ("struct", cls, None) or
    ("primitive", python_type, idl_tag_or_None)."""
    import typing

    from cyclonedds.idl.types import array as _array
    from cyclonedds.idl.types import sequence as _sequence

    if typing.get_origin(hint) is typing.Annotated:
        base, *extras = typing.get_args(hint)
        for extra in extras:
            if isinstance(extra, _sequence):
                return ("sequence", extra.subtype, None)
            if isinstance(extra, _array):
                return ("array", extra.subtype, extra.length)
        return ("primitive", base, extras[0] if extras and isinstance(extras[0], str) else None)
    if isinstance(hint, _sequence):
        return ("sequence", hint.subtype, None)
    if isinstance(hint, _array):
        return ("array", hint.subtype, hint.length)
    if isinstance(hint, type) and issubclass(hint, IdlStruct):
        return ("struct", hint, None)
    return ("primitive", hint, None)
