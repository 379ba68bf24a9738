#!/usr/bin/env python3
"""An independent ROS 2 / DDS peer for gelsim's integration tests (Cyclone DDS via PyPI
`cyclonedds`, no ROS 2 install).

    python peer.py --domain N --ns /walker1 --seconds S \
        [--field JSON] [--light JSON] [--magnetic-field x,y,z] \
        [--raw-bytes TOPIC:HEX ...] [--truncated-field] --out result.json

Joins DDS domain N, publishes the given commands (reliable, transient-local, keep-last 1)
on rt/<ns>/field (gelsim_msgs/FieldCommand), rt/<ns>/light (gelsim_msgs/LightCommand)
and rt/<ns>/magnetic_field (sensor_msgs/MagneticField), every 100 ms until a reader has
been matched for 200 ms or `--publish-for` seconds (default 1) have passed, and for S
seconds records every sample of rt/<ns>/pose, rt/<ns>/odom, rt/<ns>/leg_span, rt/<ns>/body_state,
rt/<ns>/markers, rt/<ns>/command_outcomes, rt/tf, rt/clock and rt/diagnostics (reliable,
volatile, keep-all) into the JSON file.

JSON arguments (Python's json, so NaN / Infinity / -Infinity literals are allowed, for
robustness tests): objects keyed by the .msg field names; a Vector3/Point may be given as
[x, y, z]; FieldStep.kind may be a number or "OFF" / "CONSTANT" / "ROTATING" /
"OSCILLATING"; omitted fields take their zero value. For a LightCommand, giving
`direction` sets has_direction and giving any spot_* field sets has_spot, unless those
flags are given explicitly. Examples:

    --field '{"field": {"kind": "CONSTANT", "offset_t": [0, 0, 0.012]}}'
    --field '{"program": [{"kind": "ROTATING", "duration_s": 2, "amplitude_t": 0.012,
              "frequency_hz": 0.5, "basis_u": [1,0,0], "basis_v": [0,0,1], "sense": 1}],
              "repeat": true}'
    --light '{"source": "uv", "intensity_w_per_m2": 400, "direction": [0, 0, -1]}'

Malformed samples: `--raw-bytes field:DEADBEEF01` publishes a sample on rt/<ns>/field,
under the FieldCommand type name, whose CDR body (what follows the 4-byte encapsulation
header, which is always CDR_LE 00 01 00 00) is exactly those bytes (TOPIC is field, light
or magnetic_field; repeatable). Cyclone's writer pads the payload with zeros to a
multiple of 4 bytes, and refuses to send a bad encapsulation header, so only the body can
be malformed. It is sent through a struct of one `uint8[len]` member that carries the
target's type name, so it matches a reader that matches by type name alone (RustDDS
sends no XTypes type information); another Cyclone reader does not match it.
`--truncated-field` publishes a header-plus-one-byte struct under the FieldCommand type
name. NaN or absurd values go through --field / --light / --magnetic-field.

Network: unless CYCLONEDDS_URI is set (or --cyclonedds-uri given), Cyclone is confined
to the loopback interface with multicast off and unicast discovery to 127.0.0.1
(participant indices 0..--max-participants), so tests never send beyond this machine.

Output: see `OUTPUT FORMAT` below (also printed by --help).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import sys
import time
from pathlib import Path

OUTPUT_FORMAT = """\
OUTPUT FORMAT (result.json; every non-finite float is written as null):
{
  "domain": int, "namespace": "/walker1", "seconds": float,
  "started_unix_s": float, "finished_unix_s": float,
  "published": {                       # per command topic; a list of such objects
                                       # when several things went on one topic
    "rt/walker1/field": {
      "type": "gelsim_msgs::msg::dds_::FieldCommand_",
      "kind": "sample" | "raw" | "truncated",
      "writes": int,                   # how many times it was written
      "matched_readers": int,          # most readers matched at once
      "first_match_s": float | null,   # seconds from start to the first match
      "sample": {...} | null,          # the message as written (kind "sample")
      "hex": "0001..." | null          # the serialized bytes (kind "raw" / "truncated"),
                                       # header included, before the writer's padding
    }, ...
  },
  "topics": {                          # every subscribed topic, even when empty
    "rt/walker1/pose": {
      "type": "geometry_msgs::msg::dds_::PoseStamped_",
      "count": int,
      "matched_writers": int,          # most writers matched at once
      "samples": [
        {"t_recv_s": float,            # seconds from start at reception
         "source_timestamp_ns": int,   # DDS source timestamp
         "stamp_s": float | null,      # header.stamp (or clock) in seconds, if any
         "data": {...}}                # the whole message, .msg field names
      ]
    }, ...
  },
  "errors": [str, ...]                 # samples that failed to decode, etc.
}
"""

# How long --until-stamp keeps listening after its sample, s.
UNTIL_STAMP_GRACE_S = 0.5

LOOPBACK_CONFIG = """<CycloneDDS><Domain id="any"><General>
<Interfaces><NetworkInterface name="lo"/></Interfaces>
<AllowMulticast>false</AllowMulticast></General>
<Discovery><ParticipantIndex>auto</ParticipantIndex>
<MaxAutoParticipantIndex>{max_index}</MaxAutoParticipantIndex>
<Peers><Peer address="127.0.0.1"/></Peers></Discovery></Domain></CycloneDDS>"""


def configure_network(uri: str | None, max_participants: int) -> None:
    """Point Cyclone at loopback only, before any participant exists."""
    if uri is not None:
        os.environ["CYCLONEDDS_URI"] = uri
    elif not os.environ.get("CYCLONEDDS_URI"):
        os.environ["CYCLONEDDS_URI"] = LOOPBACK_CONFIG.format(max_index=max_participants)


# Imported after the helpers above so that `--help` works without cyclonedds.
def _dds():
    from cyclonedds.core import Policy, Qos
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic
    from cyclonedds.util import duration

    return Policy, Qos, DomainParticipant, DataWriter, DataReader, Topic, duration


def xcdr1_qos_policy():
    from cyclonedds.core import Policy

    return Policy.DataRepresentation(use_cdrv0_representation=True)


def writer_qos():
    """Commands: reliable, transient-local, keep-last 1, XCDR1."""
    from cyclonedds.core import Policy, Qos
    from cyclonedds.util import duration

    return Qos(
        Policy.Reliability.Reliable(max_blocking_time=duration(seconds=1)),
        Policy.Durability.TransientLocal,
        Policy.History.KeepLast(1),
        xcdr1_qos_policy(),
    )


def reader_qos(late_joiner=False):
    """Node outputs: reliable + volatile (matches reliable writers of any durability),
    keep-all so nothing is lost between polls, XCDR1. A late joiner asks for
    transient-local durability: the writers' history is delivered on match."""
    from cyclonedds.core import Policy, Qos
    from cyclonedds.util import duration

    return Qos(
        Policy.Reliability.Reliable(max_blocking_time=duration(seconds=1)),
        Policy.Durability.TransientLocal if late_joiner else Policy.Durability.Volatile,
        Policy.History.KeepAll,
        xcdr1_qos_policy(),
    )


# --- JSON <-> messages --------------------------------------------------------------


def _finite_or_none(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def to_jsonable(value):
    """A message (or part of one) as plain JSON values; NaN/inf become null."""
    if dataclasses.is_dataclass(value):
        return {f.name: to_jsonable(getattr(value, f.name)) for f in dataclasses.fields(value)}
    if isinstance(value, (list, tuple)):
        return [to_jsonable(v) for v in value]
    if isinstance(value, (bytes, bytearray)):
        return value.hex()
    return _finite_or_none(value)


def from_json(cls, obj):
    """Build message `cls` from a JSON object (see the module doc)."""
    import typing

    from ros_types import FieldStep, Point, Vector3

    if cls in (Vector3, Point) and isinstance(obj, (list, tuple)):
        if len(obj) != 3:
            raise ValueError(f"{cls.__name__} needs 3 numbers, got {obj!r}")
        return cls(*[float(v) for v in obj])
    if not isinstance(obj, dict):
        raise ValueError(f"{cls.__name__}: expected an object, got {obj!r}")
    hints = typing.get_type_hints(cls, include_extras=True)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = set(obj) - names
    if unknown:
        raise ValueError(f"{cls.__name__} has no field(s) {sorted(unknown)}; fields: {sorted(names)}")
    kwargs = {}
    for name, raw in obj.items():
        hint = hints[name]
        kwargs[name] = _convert(hint, raw, f"{cls.__name__}.{name}")
    if cls is FieldStep and isinstance(obj.get("kind"), str):
        kwargs["kind"] = getattr(FieldStep, obj["kind"].upper())
    return cls(**kwargs)


def _convert(hint, raw, where):
    from ros_types import unwrap_hint

    kind, base, length = unwrap_hint(hint)
    if kind in ("sequence", "array"):
        if not isinstance(raw, list):
            raise ValueError(f"{where}: expected a list")
        if kind == "array" and len(raw) != length:
            raise ValueError(f"{where}: expected {length} values, got {len(raw)}")
        return [_convert(base, v, where) for v in raw]
    if kind == "struct":
        return from_json(base, raw)
    if base is float:
        return float(raw)
    if base is bool:
        return bool(raw)
    if base is int:
        return raw if isinstance(raw, str) else int(raw)  # str: FieldStep kind name
    if base is str:
        return str(raw)
    raise ValueError(f"{where}: unsupported type {hint!r}")


def field_command(obj):
    from ros_types import FieldCommand

    return from_json(FieldCommand, obj)


def light_command(obj):
    from ros_types import LightCommand

    obj = dict(obj)
    if "direction" in obj:
        obj.setdefault("has_direction", True)
    if any(k.startswith("spot_") for k in obj):
        obj.setdefault("has_spot", True)
    return from_json(LightCommand, obj)


def magnetic_field(text, frame_id):
    from ros_types import Header, MagneticField, Vector3

    parts = [float(p) for p in text.split(",")]
    if len(parts) != 3:
        raise ValueError(f"--magnetic-field needs x,y,z, got {text!r}")
    return MagneticField(header=Header(frame_id=frame_id), magnetic_field=Vector3(*parts))


def stamp_seconds(sample):
    header = getattr(sample, "header", None)
    stamp = header.stamp if header is not None else getattr(sample, "clock", None)
    if stamp is None:
        return None
    return stamp.sec + stamp.nanosec * 1e-9


# --- topics -------------------------------------------------------------------------


def topic_name(ns: str, leaf: str) -> str:
    ns = ns.strip("/")
    return f"rt/{ns}/{leaf}" if ns else f"rt/{leaf}"


def command_types():
    import ros_types as t

    return {"field": t.FieldCommand, "light": t.LightCommand, "magnetic_field": t.MagneticField}


def subscriptions(ns: str):
    import ros_types as t

    return [
        (topic_name(ns, "pose"), t.PoseStamped),
        (topic_name(ns, "odom"), t.Odometry),
        (topic_name(ns, "leg_span"), t.LegSpan),
        (topic_name(ns, "body_state"), t.BodyState),
        (topic_name(ns, "markers"), t.MarkerArray),
        (topic_name(ns, "command_outcomes"), t.DiagnosticArray),
        ("rt/tf", t.TFMessage),
        ("rt/clock", t.Clock),
        ("rt/diagnostics", t.DiagnosticArray),
    ]


class Command:
    """One thing to publish: a sample, or raw bytes under a type's name."""

    def __init__(self, participant, name, idl_type, kind, sample=None, payload=None):
        _, _, _, DataWriter, _, Topic, _ = _dds()
        self.name = name
        self.idl_type = idl_type
        self.kind = kind
        self.sample = sample
        self.payload = payload  # the bytes written, for the report (raw / truncated)
        self.topic = Topic(participant, name, idl_type)
        self.writer = DataWriter(participant, self.topic, qos=writer_qos())
        self.writes = 0
        self.matched = 0
        self.first_match_s = None
        self.matched_since = None

    def write(self):
        self.writer.write(self.sample)
        self.writes += 1

    def poll_match(self, now_s):
        count = self.writer.get_publication_matched_status().current_count
        self.matched = max(self.matched, count)
        if count > 0 and self.first_match_s is None:
            self.first_match_s = now_s
        if count > 0 and self.matched_since is None:
            self.matched_since = now_s
        return count

    def report(self):
        return {
            "type": typename_of(self.idl_type),
            "kind": self.kind,
            "writes": self.writes,
            "matched_readers": self.matched,
            "first_match_s": self.first_match_s,
            "sample": to_jsonable(self.sample) if self.payload is None else None,
            "hex": self.payload.hex() if self.payload is not None else None,
        }


def typename_of(idl_type):
    return idl_type.__idl_typename__


def run(args) -> dict:
    configure_network(args.cyclonedds_uri, args.max_participants)
    _, _, DomainParticipant, _, DataReader, Topic, _ = _dds()
    import ros_types as t

    start = time.monotonic()
    result = {
        "domain": args.domain,
        "namespace": args.ns,
        "seconds": args.seconds,
        "started_unix_s": time.time(),
        "published": {},
        "topics": {},
        "errors": [],
    }
    participant = DomainParticipant(args.domain)

    # Readers first, so that nothing the node publishes early is missed.
    readers = []
    for name, idl_type in subscriptions(args.ns):
        topic = Topic(participant, name, idl_type)
        reader = DataReader(participant, topic, qos=reader_qos(args.late_joiner))
        entry = {"type": typename_of(idl_type), "count": 0, "matched_writers": 0, "samples": []}
        result["topics"][name] = entry
        readers.append((name, reader, entry))

    commands = []
    types = command_types()
    if args.field is not None:
        commands.append(
            Command(participant, topic_name(args.ns, "field"), t.FieldCommand, "sample",
                    sample=field_command(json.loads(args.field)))
        )
    if args.light is not None:
        commands.append(
            Command(participant, topic_name(args.ns, "light"), t.LightCommand, "sample",
                    sample=light_command(json.loads(args.light)))
        )
    if args.magnetic_field is not None:
        commands.append(
            Command(participant, topic_name(args.ns, "magnetic_field"), t.MagneticField, "sample",
                    sample=magnetic_field(args.magnetic_field, args.frame_id))
        )
    if args.truncated_field:
        bad = t.TruncatedFieldCommand(kind=t.FieldStep.CONSTANT)
        commands.append(
            Command(participant, topic_name(args.ns, "field"), t.TruncatedFieldCommand, "truncated",
                    sample=bad, payload=bad.serialize())
        )
    for spec in args.raw_bytes or []:
        leaf, _, hexdata = spec.partition(":")
        if leaf not in types:
            raise SystemExit(f"--raw-bytes: topic must be one of {sorted(types)}, got {leaf!r}")
        raw_type = t.raw_struct(typename_of(types[leaf]), len(bytes.fromhex(hexdata)))
        sample = raw_type(body=list(bytes.fromhex(hexdata)))
        commands.append(
            Command(participant, topic_name(args.ns, leaf), raw_type, "raw",
                    sample=sample, payload=sample.serialize())
        )

    next_write = 0.0
    done_publishing = not commands
    deadline = args.seconds
    # The latest sim-time stamp received on any topic, for --until-stamp.
    latest_stamp = float("-inf")
    while True:
        now = time.monotonic() - start
        if not done_publishing and now >= next_write:
            for command in commands:
                command.poll_match(now)
            settled = all(
                c.matched_since is not None and now - c.matched_since >= 0.2 and c.writes > 0
                for c in commands
            )
            if now >= args.publish_for or settled:
                done_publishing = True
                if args.ready_file:
                    Path(args.ready_file).write_text(f"{now}\n")
            else:
                for command in commands:
                    command.write()
                next_write = now + 0.1
        for name, reader, entry in readers:
            entry["matched_writers"] = max(
                entry["matched_writers"], reader.get_subscription_matched_status().current_count
            )
            try:
                samples = reader.take(N=256)
            except Exception as error:  # a sample that does not decode
                result["errors"].append(f"{name}: {type(error).__name__}: {error}")
                continue
            for sample in samples:
                info = getattr(sample, "sample_info", None)
                if info is not None and not info.valid_data:
                    continue
                stamp = stamp_seconds(sample)
                if stamp is not None:
                    latest_stamp = max(latest_stamp, stamp)
                entry["samples"].append(
                    {
                        "t_recv_s": now,
                        "source_timestamp_ns": info.source_timestamp if info is not None else None,
                        "stamp_s": stamp,
                        "data": to_jsonable(sample),
                    }
                )
                entry["count"] += 1
        if args.until_stamp is not None and latest_stamp >= args.until_stamp:
            # What the node sent with that sample is still on its way: a grace period.
            deadline = min(deadline, now + UNTIL_STAMP_GRACE_S)
        if now >= deadline and done_publishing:
            break
        time.sleep(0.01)

    for command in commands:
        command.poll_match(time.monotonic() - start)
        prior = result["published"].get(command.name)
        report = command.report()
        if prior is None:
            result["published"][command.name] = report
        else:  # several things on one topic (e.g. raw bytes twice): keep a list
            result["published"][command.name] = (prior if isinstance(prior, list) else [prior]) + [report]
    result["finished_unix_s"] = time.time()
    return result


def parse_args(argv=None):
    parser = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog=OUTPUT_FORMAT,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--domain", type=int, required=True, help="DDS domain id (0..232)")
    parser.add_argument("--ns", default="", help="node namespace, e.g. /walker1")
    parser.add_argument("--seconds", type=float, required=True, help="how long to listen")
    parser.add_argument("--until-stamp", type=float,
                        help="stop listening earlier, half a second after a sample stamped "
                             "at this sim time or later has arrived, s")
    parser.add_argument("--ready-file",
                        help="write this file once the commands are sent (matched for 200 ms) "
                             "or --publish-for has passed")
    parser.add_argument("--field", help="FieldCommand as JSON")
    parser.add_argument("--light", help="LightCommand as JSON")
    parser.add_argument("--magnetic-field", help="MagneticField x,y,z in T")
    parser.add_argument("--frame-id", default="world", help="header.frame_id of --magnetic-field")
    parser.add_argument("--raw-bytes", action="append", metavar="TOPIC:HEX",
                        help="publish a sample whose CDR body (after the 00 01 00 00 header) is HEX "
                        "on a command topic (field, light, magnetic_field)")
    parser.add_argument("--truncated-field", action="store_true",
                        help="publish a too-short struct under the FieldCommand type name")
    parser.add_argument("--publish-for", type=float, default=1.0,
                        help="repeat commands for at most this long, s (default 1)")
    parser.add_argument("--cyclonedds-uri", help="Cyclone config (default: loopback only)")
    parser.add_argument("--max-participants", type=int, default=20,
                        help="unicast discovery probes participant indices 0..N (default 20)")
    parser.add_argument("--late-joiner", action="store_true",
                        help="subscribe transient-local: receive the samples published before joining")
    parser.add_argument("--out", required=True, help="result JSON path")
    return parser.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    result = run(args)
    tmp = args.out + ".tmp"
    with open(tmp, "w") as handle:
        json.dump(result, handle, indent=1, allow_nan=False)
    os.replace(tmp, args.out)
    counts = {name: entry["count"] for name, entry in result["topics"].items()}
    writes = {
        name: (entry["writes"] if isinstance(entry, dict) else [e["writes"] for e in entry])
        for name, entry in result["published"].items()
    }
    print(f"peer: received {counts}; wrote {writes}; errors {len(result['errors'])}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
