#!/usr/bin/env python3
"""Reads a gelsim MCAP recording with two independent readers and prints a JSON report.

    python read_mcap.py FILE.mcap              (needs mcap, mcap-ros2-support, rosbags)
    python read_mcap.py --partial FILE.mcap    (a file whose writer was killed)

Full mode:
1. `mcap` + `mcap-ros2-support`: the header profile, every schema (encoding ros2msg) and
   channel (encoding cdr, offered_qos_profiles metadata), attachments, metadata records;
   every message on every channel decoded from its ros2msg schema.
2. `rosbags`: its own MCAP storage reader (ros2 profile, footer and summary), every
   connection's schema text parsed by its msg parser and registered (a) into an empty
   typestore, so the file alone suffices, and (b) into the ROS 2 Humble typestore, which
   refuses a standard type whose definition differs from the shipped one; every message
   deserialised from CDR.
Both counts per topic, the last pose and the last leg span are reported.

Partial mode: the file has no summary or footer; records are streamed from the start with
`mcap`'s StreamReader and decoded until the first incomplete record, which is reported.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections import Counter
from pathlib import Path


def fail(msg: str) -> None:
    print(f"FAIL: {msg}", file=sys.stderr)
    sys.exit(1)


def vec(v) -> list[float]:
    return [v.x, v.y, v.z]


def read_mcap_ros2(path: Path) -> dict:
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory

    out: dict = {}
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        out["profile"] = reader.get_header().profile
        out["library"] = reader.get_header().library
        summary = reader.get_summary()
        if summary is None:
            fail("no summary section")
        out["schemas"] = {s.name: s.encoding for s in summary.schemas.values()}
        channels = {}
        for c in summary.channels.values():
            channels[c.topic] = {
                "type": summary.schemas[c.schema_id].name,
                "message_encoding": c.message_encoding,
                "qos": c.metadata.get("offered_qos_profiles", ""),
            }
        out["channels"] = channels
        out["schema_texts"] = {s.name: s.data.decode() for s in summary.schemas.values()}
        counts: Counter = Counter()
        last: dict = {}
        outcomes: list = []
        previous_time = -1
        # In the order the file holds them, so the check below tests the writer's order.
        for schema, channel, message, decoded in reader.iter_decoded_messages(log_time_order=False):
            counts[channel.topic] += 1
            if message.log_time != message.publish_time:
                fail(f"{channel.topic}: log time {message.log_time} != publish time")
            if message.log_time < previous_time:
                fail("messages not written in log-time order")
            previous_time = message.log_time
            if not message.data.startswith(b"\x00\x01\x00\x00"):
                fail(f"{channel.topic}: payload header {message.data[:4].hex()}")
            last[channel.topic] = (message.log_time, decoded)
            if channel.topic.endswith("/command_outcomes"):
                for st in decoded.status:
                    outcomes.append({"level": st.level if isinstance(st.level, int) else st.level[0],
                                     "input": st.name, "message": st.message,
                                     "values": {kv.key: kv.value for kv in st.values}})
        out["counts"] = dict(counts)
        out["command_outcomes"] = outcomes
        out["last_log_time_ns"] = previous_time
        pose = [v for k, v in last.items() if k.endswith("/pose")]
        if pose:
            t, p = pose[0]
            out["last_pose"] = {
                "log_time_ns": t,
                "stamp_ns": p.header.stamp.sec * 1_000_000_000 + p.header.stamp.nanosec,
                "frame_id": p.header.frame_id,
                "position_m": [p.pose.position.x, p.pose.position.y, p.pose.position.z],
            }
        odom = [v for k, v in last.items() if k.endswith("/odom")]
        if odom:
            t, o = odom[0]
            out["last_odom"] = {
                "log_time_ns": t,
                "frame_id": o.header.frame_id,
                "child_frame_id": o.child_frame_id,
                "position_m": vec(o.pose.pose.position),
                "linear_m_per_s": vec(o.twist.twist.linear),
                "angular_rad_per_s": vec(o.twist.twist.angular),
                "covariances": list(o.pose.covariance) + list(o.twist.covariance),
            }
        span = [v for k, v in last.items() if k.endswith("/leg_span")]
        if span:
            out["last_leg_span_m"] = span[0][1].leg_span_m
        field = [v for k, v in last.items() if k.endswith("/applied_field")]
        if field:
            out["last_applied_field_t"] = vec(field[0][1].magnetic_field)
    with path.open("rb") as f:
        reader = make_reader(f)
        out["attachments"] = {a.name: a.data.decode() for a in reader.iter_attachments()}
    with path.open("rb") as f:
        reader = make_reader(f)
        out["metadata"] = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return out


def read_rosbags(path: Path) -> dict:
    from rosbags.rosbag2.storage_mcap import McapReader
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    storage = McapReader(path)
    storage.open()  # reads the footer, the summary and the index
    connections = storage.connections
    if not connections:
        fail("rosbags: no connections")
    own = get_typestore(Stores.EMPTY)
    humble = get_typestore(Stores.ROS2_HUMBLE)
    for c in connections:
        types = get_types_from_msg(c.msgdef.data, c.msgtype)
        own.register(types)
        # Raises when a standard type's text differs from what Humble ships.
        humble.register(types)
    counts: Counter = Counter()
    qos = {}
    last_pose = None
    for c in connections:
        ext = getattr(c, "ext", None)
        if ext is not None:
            qos[c.topic] = [str(q) for q in getattr(ext, "offered_qos_profiles", [])]
    for c, timestamp, raw in storage.messages(connections):
        msg = own.deserialize_cdr(raw, c.msgtype)
        humble.deserialize_cdr(raw, c.msgtype)
        counts[c.topic] += 1
        if c.topic.endswith("/pose"):
            last_pose = (timestamp, [msg.pose.position.x, msg.pose.position.y, msg.pose.position.z])
    types = {c.topic: c.msgtype for c in connections}
    storage.close()
    out = {"counts": dict(counts), "types": types, "qos": qos}
    if last_pose:
        out["last_pose"] = {"log_time_ns": last_pose[0], "position_m": last_pose[1]}
    return out


def read_partial(path: Path) -> dict:
    from mcap.records import Channel, Chunk, Message, Schema
    from mcap.stream_reader import StreamReader, breakup_chunk
    from mcap_ros2.decoder import DecoderFactory

    factory = DecoderFactory()
    schemas: dict = {}
    channels: dict = {}
    decoders: dict = {}
    counts: Counter = Counter()
    last_time = None
    error = None

    def handle(record) -> None:
        nonlocal last_time
        if isinstance(record, Schema):
            schemas[record.id] = record
        elif isinstance(record, Channel):
            channels[record.id] = record
        elif isinstance(record, Message):
            channel = channels[record.channel_id]
            schema = schemas[channel.schema_id]
            if channel.id not in decoders:
                decoders[channel.id] = factory.decoder_for(channel.message_encoding, schema)
            decoders[channel.id](record.data)
            counts[channel.topic] += 1
            last_time = record.log_time if last_time is None else max(last_time, record.log_time)

    with path.open("rb") as f:
        reader = StreamReader(f, validate_crcs=True)
        try:
            for record in reader.records:
                if isinstance(record, Chunk):
                    for inner in breakup_chunk(record, validate_crc=True):
                        handle(inner)
                else:
                    handle(record)
        except Exception as e:  # noqa: BLE001 - the incomplete tail is expected
            error = f"{type(e).__name__}: {e}"
    return {"counts": dict(counts), "last_log_time_ns": last_time, "stopped_by": error}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("file", type=Path)
    ap.add_argument("--partial", action="store_true")
    args = ap.parse_args()
    if args.partial:
        report = {"partial": read_partial(args.file)}
    else:
        report = {"mcap_ros2": read_mcap_ros2(args.file), "rosbags": read_rosbags(args.file)}
        a, b = report["mcap_ros2"]["counts"], report["rosbags"]["counts"]
        if a != b:
            fail(f"readers disagree on counts: {a} vs {b}")
    print(json.dumps(report, indent=1, default=lambda v: None if isinstance(v, float) and math.isnan(v) else str(v)))


if __name__ == "__main__":
    main()
