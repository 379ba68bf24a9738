#!/usr/bin/env python3
"""Checks that ros_types.py serialises exactly as ROS 2 does (XCDR1, CDR_LE).

    python check_layout.py [--msgs DIR]        (needs cyclonedds and rosbags)

1. PoseStamped with known values: the bytes begin with the CDR_LE encapsulation header
   00 01 00 00 and follow the hand-computed ROS 2 layout (float64 aligned to 8 from the
   end of the header, so 4 bytes of padding after an odd-length frame_id).
2. A DataWriter made with the peer's QoS serialises with XCDR1 (use_version_2 False).
3. Every type of ros_types.ALL_TYPES, filled with deterministic non-zero values (strings of
   varying length, sequences of 2, NaN-free floats), is serialised by cyclonedds and by
   the independent pure-Python CDR serializer of `rosbags` (its ROS 2 Humble typestore,
   plus gelsim_msgs registered from msgs/msg/*.msg): the bytes must be identical, and
   cyclonedds must decode rosbags' bytes back to the same message.
Prints one line per type and exits non-zero on any mismatch.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import struct
import sys
import typing
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import peer  # noqa: E402
import ros_types as t  # noqa: E402


def check_pose_stamped_bytes() -> None:
    msg = t.PoseStamped(
        header=t.Header(stamp=t.Time(sec=7, nanosec=5), frame_id="map"),
        pose=t.Pose(position=t.Point(1.0, 2.0, 3.0), orientation=t.Quaternion(0.0, 0.0, 0.5, 0.75)),
    )
    data = msg.serialize()
    assert data[:4] == bytes([0, 1, 0, 0]), f"encapsulation header {data[:4].hex()} is not CDR_LE"
    body = struct.pack("<iIi4s", 7, 5, 4, b"map\0")  # 16 bytes: float64s need no padding
    body += struct.pack("<7d", 1.0, 2.0, 3.0, 0.0, 0.0, 0.5, 0.75)
    assert data[4:] == body, f"PoseStamped layout differs:\n {data[4:].hex()}\n {body.hex()}"
    # An odd-length frame_id: the position must be padded to 8 from the header's end.
    data = t.PoseStamped(header=t.Header(frame_id="odom")).serialize()
    assert len(data) == 4 + 12 + 5 + 7 + 56, len(data)
    assert data[4 + 12 : 4 + 17] == b"odom\0" and data[4 + 17 : 4 + 24] == b"\0" * 7
    print("PoseStamped: CDR_LE header 00 01 00 00 and ROS 2 layout (76 bytes): ok")


def check_writer_uses_xcdr1() -> None:
    peer.configure_network(None, 20)
    from cyclonedds.domain import DomainParticipant
    from cyclonedds.pub import DataWriter
    from cyclonedds.topic import Topic

    participant = DomainParticipant(int(os.environ.get("GELSIM_PEER_CHECK_DOMAIN", "0")))
    writer = DataWriter(participant, Topic(participant, "rt/layout_check", t.PoseStamped), qos=peer.writer_qos())
    assert writer._use_version_2 is False, f"writer would use XCDR2 ({writer._use_version_2!r})"
    for idl_type in t.ALL_TYPES:
        idl_type.__idl__.populate()
        assert idl_type.__idl__.default_version == 1, f"{idl_type.__name__} defaults to XCDR2"
    print("DataWriter with the peer's QoS serialises XCDR1; every type defaults to XCDR1: ok")


def sample_of(cls, seed: int):
    """A deterministic instance of `cls` with non-zero, varied values."""
    hints = typing.get_type_hints(cls, include_extras=True)
    values = {}
    for i, f in enumerate(dataclasses.fields(cls)):
        values[f.name] = value_of(hints[f.name], seed * 7 + i)
    return cls(**values)


def value_of(hint, seed: int):
    kind, base, tag = t.unwrap_hint(hint)
    if kind == "sequence":
        return [value_of(base, seed + j) for j in range(2)]
    if kind == "array":
        return [value_of(base, seed + j) for j in range(tag)]
    if kind == "struct":
        return sample_of(base, seed)
    if base is float:
        return seed * 1.25 + 0.125
    if base is bool:
        return seed % 2 == 1
    if base is str:
        return "s" * (seed % 5) + str(seed)
    if base is int:
        # byte: 0..99, as rosbags packs `byte` signed (same octet on the wire).
        return {"int8": -(seed % 100), "int32": -seed * 1000, "byte": seed % 100}.get(tag, seed % 200)
    raise TypeError(f"no sample value for {hint!r}")


def ros_name(cls) -> str:
    pkg, _, _, name = cls.__idl_typename__.split("::")
    return f"{pkg}/msg/{name.rstrip('_')}"


def to_rosbags(value, store):
    import numpy as np

    if dataclasses.is_dataclass(value):
        rcls = store.types[ros_name(type(value))]
        hints = typing.get_type_hints(type(value), include_extras=True)
        kwargs = {}
        for f in dataclasses.fields(value):
            item = getattr(value, f.name)
            kind, base, _ = t.unwrap_hint(hints[f.name])
            if kind in ("sequence", "array") and t.unwrap_hint(base)[0] == "primitive":
                tag = t.unwrap_hint(base)[2]
                dtype = {"float64": np.float64, "uint8": np.uint8, "byte": np.uint8}.get(tag)
                kwargs[f.name] = np.array(item, dtype=dtype) if dtype else list(item)
            else:
                kwargs[f.name] = to_rosbags(item, store)
        return rcls(**kwargs)
    if isinstance(value, list):
        return [to_rosbags(v, store) for v in value]
    return value


def typestore(msgs_dir: Path):
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = {}
    for path in sorted(msgs_dir.glob("*.msg")):
        types.update(get_types_from_msg(path.read_text(), f"gelsim_msgs/msg/{path.stem}"))
    store.register(types)
    return store


def check_against_rosbags(msgs_dir: Path) -> int:
    store = typestore(msgs_dir)
    failures = 0
    for seed, cls in enumerate(t.ALL_TYPES, start=1):
        msg = sample_of(cls, seed)
        ours = msg.serialize()
        theirs = bytes(store.serialize_cdr(to_rosbags(msg, store), ros_name(cls)))
        back = cls.deserialize(theirs)
        same_back = peer.to_jsonable(back) == peer.to_jsonable(msg)
        ok = ours == theirs and same_back
        failures += not ok
        print(f"{cls.__idl_typename__:48} {len(ours):4} bytes  {'ok' if ok else 'MISMATCH'}")
        if ours != theirs:
            print(f"  cyclonedds {ours.hex()}\n  rosbags    {theirs.hex()}")
        if not same_back:
            print(f"  decoding rosbags' bytes gave {back!r}")
    return failures


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--msgs", type=Path, default=HERE.parent.parent / "msgs" / "msg")
    args = parser.parse_args()
    check_pose_stamped_bytes()
    check_writer_uses_xcdr1()
    failures = check_against_rosbags(args.msgs)
    print(f"{len(t.ALL_TYPES) - failures} types match rosbags, {failures} differ")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
