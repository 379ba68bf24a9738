#!/usr/bin/env python3
"""A stand-in for gelsim's ROS 2 node, for the peer's self-test (no Rust node needed).

    python loopback_node.py --domain N --ns /walker1 --seconds S --out node.json

Publishes what the node publishes, with the node's QoS (reliable, keep-last 10,
volatile; XCDR1), at 20 Hz: rt/<ns>/pose, rt/<ns>/leg_span, rt/<ns>/body_state, rt/tf,
rt/clock, rt/diagnostics, with sample values that are a known function of the step
index k (pose.position.x = 0.001 k, stamp = k * 0.05 s, leg_span_m = 0.01 + 0.0001 k,
arm_span_m = NaN ...). Subscribes to the command topics (reliable, volatile) and
writes what it received to the JSON file in the peer's "topics" format.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import peer  # noqa: E402


def node_writer_qos():
    from cyclonedds.core import Policy, Qos
    from cyclonedds.util import duration

    return Qos(
        Policy.Reliability.Reliable(max_blocking_time=duration(seconds=1)),
        Policy.Durability.Volatile,
        Policy.History.KeepLast(10),
        peer.xcdr1_qos_policy(),
    )


def messages(k: int, ns: str):
    import ros_types as t

    stamp = t.Time(sec=(k * 50) // 1000, nanosec=((k * 50) % 1000) * 1_000_000)
    frame = "world"
    pose = t.Pose(position=t.Point(0.001 * k, -0.002 * k, 0.0005), orientation=t.Quaternion(0, 0, 0, 1))
    limbs = [
        t.LimbState(name="leg_front", tip=t.Point(0.005, 0.0, 0.0), bend_curvature_per_m=10.0 + k),
        t.LimbState(name="leg_back", tip=t.Point(-0.005, 0.0, 0.0), bend_curvature_per_m=-10.0 - k),
    ]
    base = ns.strip("/") or "robot"
    return {
        peer.topic_name(ns, "pose"): (t.PoseStamped, t.PoseStamped(t.Header(stamp, frame), pose)),
        peer.topic_name(ns, "leg_span"): (
            t.LegSpan,
            t.LegSpan(t.Header(stamp, frame), leg_span_m=0.01 + 0.0001 * k, arm_span_m=math.nan),
        ),
        peer.topic_name(ns, "body_state"): (
            t.BodyState,
            t.BodyState(
                header=t.Header(stamp, frame),
                pose=pose,
                heading_rad=0.1,
                leg_span_m=0.01 + 0.0001 * k,
                arm_span_m=math.nan,
                travelled_m=0.001 * k,
                path_length_m=0.001 * k,
                field_t=t.Vector3(0.0, 0.0, 0.012),
                mean_sp_fraction=0.5,
                limbs=limbs,
                pieces=[pose, pose],
            ),
        ),
        "rt/tf": (
            t.TFMessage,
            t.TFMessage(
                [
                    t.TransformStamped(
                        t.Header(stamp, frame),
                        child_frame_id=f"{base}/base",
                        transform=t.Transform(t.Vector3(0.001 * k, -0.002 * k, 0.0005), t.Quaternion()),
                    )
                ]
            ),
        ),
        "rt/clock": (t.Clock, t.Clock(stamp)),
        "rt/diagnostics": (
            t.DiagnosticArray,
            t.DiagnosticArray(
                t.Header(stamp, ""),
                [
                    t.DiagnosticStatus(
                        level=t.DiagnosticStatus.OK,
                        name=f"gelsim: {base}",
                        message="ok",
                        hardware_id="sim",
                        values=[t.KeyValue("step", str(k))],
                    )
                ],
            ),
        ),
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--domain", type=int, required=True)
    parser.add_argument("--ns", default="")
    parser.add_argument("--seconds", type=float, required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)

    peer.configure_network(None, 20)
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.sub import DataReader
    from cyclonedds.topic import Topic

    participant = DomainParticipant(args.domain)
    writers = {}
    for name, (idl_type, _) in messages(0, args.ns).items():
        writers[name] = DataWriter(participant, Topic(participant, name, idl_type), qos=node_writer_qos())
    readers = []
    result = {"topics": {}, "errors": [], "published": {}}
    for leaf, idl_type in peer.command_types().items():
        name = peer.topic_name(args.ns, leaf)
        reader = DataReader(participant, Topic(participant, name, idl_type), qos=peer.reader_qos())
        result["topics"][name] = {"type": peer.typename_of(idl_type), "count": 0, "samples": []}
        readers.append((name, reader))

    start = time.monotonic()
    k = 0
    while time.monotonic() - start < args.seconds:
        for name, (_, sample) in messages(k, args.ns).items():
            writers[name].write(sample)
        result["published"][name] = k + 1
        k += 1
        now = time.monotonic() - start
        for name, reader in readers:
            try:
                samples = reader.take(N=64)
            except Exception as error:
                result["errors"].append(f"{name}: {type(error).__name__}: {error}")
                continue
            for sample in samples:
                info = getattr(sample, "sample_info", None)
                if info is not None and not info.valid_data:
                    continue  # the peer's writer going away
                result["topics"][name]["samples"].append({"t_recv_s": now, "data": peer.to_jsonable(sample)})
                result["topics"][name]["count"] += 1
        time.sleep(0.05)
    result["steps"] = k
    with open(args.out, "w") as handle:
        json.dump(result, handle, indent=1, allow_nan=False)
    print(f"loopback node: {k} steps; received "
          f"{ {n: e['count'] for n, e in result['topics'].items()} }", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
