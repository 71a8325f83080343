"""The bulk FrameTransforms encoder against Foxglove's SDK: the same bytes as ``FrameTransforms.encode``."""

from __future__ import annotations

import numpy as np
from foxglove.messages import FrameTransform, FrameTransforms, Quaternion, Timestamp, Vector3

from mrrsim.record import frame_transforms


def _sdk(stamp: int, pos, xyzw, names, parents) -> bytes:
    sec, nsec = divmod(stamp, 1_000_000_000)
    return FrameTransforms(
        transforms=[
            FrameTransform(
                timestamp=Timestamp(sec=sec, nsec=nsec),
                parent_frame_id=parent,
                child_frame_id=name,
                translation=Vector3(x=float(p[0]), y=float(p[1]), z=float(p[2])),
                rotation=Quaternion(x=float(r[0]), y=float(r[1]), z=float(r[2]), w=float(r[3])),
            )
            for name, parent, p, r in zip(names, parents, pos, xyzw)
        ]
    ).encode()


def test_every_message_has_the_sdks_bytes():
    """Zeros and −0.0 (left out), an empty parent id, names whose length needs a two-byte varint,
    non-ASCII names, and times from 0 to past an hour (seconds and nanoseconds apart)."""
    rng = np.random.default_rng(0)
    names = ["joint1", "j" * 200, "Gelenk-β", ""]
    parents = ["world", "joint1", "", "Gelenk-β"]
    stamps = np.array([0, 1, 999_999_999, 1_000_000_000, 10_000_000, 3_600_000_000_123, 2**40])
    pos = rng.normal(size=(len(stamps), len(names), 3))
    xyzw = rng.normal(size=(len(stamps), len(names), 4))
    pos[0], xyzw[0] = 0.0, -0.0
    pos[1, :, 1], xyzw[1, :, 3] = -0.0, 1.0
    pos[2] *= 1e-300  # subnormal-adjacent, still written
    encoded = frame_transforms.encode(stamps, pos, xyzw, frame_transforms.frame_fields(names, parents))
    assert len(encoded) == len(stamps)
    for k, message in enumerate(encoded):
        assert message == _sdk(int(stamps[k]), pos[k], xyzw[k], names, parents), k
