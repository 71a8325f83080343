"""``foxglove.FrameTransforms`` messages encoded for a whole block at once (numba), byte for byte as
Foxglove's SDK encodes them, so that a block's link poses cost one compiled call instead of an
SDK object per frame and tick.

The wire format is Protocol Buffers' (https://protobuf.dev/programming-guides/encoding/) for
Foxglove's schemas (``foxglove/FrameTransforms.proto``, ``FrameTransform.proto``, ``Vector3``,
``Quaternion``, and ``google.protobuf.Timestamp`` for the timestamp)::

    FrameTransforms { repeated FrameTransform transforms = 1; }
    FrameTransform  { Timestamp timestamp = 1; string parent_frame_id = 2; string child_frame_id = 3;
                      Vector3 translation = 4; Quaternion rotation = 5; }
    Timestamp       { int64 seconds = 1; int32 nanos = 2; }
    Vector3         { double x = 1; double y = 2; double z = 3; }
    Quaternion      { double x = 1; double y = 2; double z = 3; double w = 4; }

As the SDK (prost) writes proto3: fields in number order, a scalar equal to zero (0.0 and −0.0
alike) or an empty string left out, every sub-message written even when empty, lengths and
integers as varints, doubles as 8 little-endian bytes. ``tests/record/test_frame_transforms.py``
holds the bytes to the SDK's own ``FrameTransforms.encode``.
"""

from __future__ import annotations

import numba
import numpy as np

_jit = numba.njit(cache=True, nogil=True)


def frame_fields(names: list[str], parents: list[str]) -> tuple[np.ndarray, np.ndarray]:
    """Each frame's parent and child id fields (2 and 3), encoded, as one byte array and the
    offsets of each frame's bytes in it."""
    pieces = []
    for name, parent in zip(names, parents):
        piece = b""
        for number, text in ((2, parent), (3, name)):
            data = text.encode()
            if data:  # proto3 leaves an empty string out
                piece += bytes([number << 3 | 2]) + _varint(len(data)) + data
        pieces.append(piece)
    offsets = np.cumsum([0] + [len(p) for p in pieces])
    return np.frombuffer(b"".join(pieces), dtype=np.uint8).copy(), offsets.astype(np.int64)


def encode(
    stamps_ns: np.ndarray, pos: np.ndarray, xyzw: np.ndarray, fields: tuple[np.ndarray, np.ndarray]
) -> list[bytes]:
    """One encoded FrameTransforms per time: ``stamps_ns`` (T,) int64 ns, each frame's translation
    ``pos`` (T, L, 3), m, and rotation ``xyzw`` (T, L, 4) in its parent, the frames' id fields
    from :func:`frame_fields`."""
    data, ends = _encoded(
        np.ascontiguousarray(stamps_ns, dtype=np.int64),
        np.ascontiguousarray(pos, dtype=np.float64),
        np.ascontiguousarray(xyzw, dtype=np.float64),
        *fields,
    )
    raw = data.tobytes()
    return [raw[a:b] for a, b in zip([0, *ends[:-1].tolist()], ends.tolist())]


def _varint(value: int) -> bytes:
    out = bytearray()
    while True:
        byte, value = value & 0x7F, value >> 7
        out.append(byte | (0x80 if value else 0))
        if not value:
            return bytes(out)


@_jit
def _varint_size(value: int) -> int:
    size = 1
    while value >= 0x80:
        value >>= 7
        size += 1
    return size


@_jit
def _put_varint(out, at: int, value: int) -> int:
    while value >= 0x80:
        out[at] = (value & 0x7F) | 0x80
        value >>= 7
        at += 1
    out[at] = value
    return at + 1


@_jit
def _doubles_size(values) -> int:
    size = 0
    for v in values:
        if v != 0.0:
            size += 9
    return size


@_jit
def _put_doubles(out, at: int, values, scratch) -> int:
    """Fields 1, 2, … of the nonzero ``values``: a tag byte and 8 little-endian bytes each."""
    raw = scratch.view(np.uint8)
    for i in range(values.size):
        if values[i] != 0.0:
            out[at] = (i + 1) << 3 | 1
            scratch[0] = values[i]
            for b in range(8):
                out[at + 1 + b] = raw[b]
            at += 9
    return at


@_jit
def _transform_sizes(sec: int, nsec: int, pos, xyzw, ids: int):
    """(timestamp, translation, rotation, whole) sizes of one FrameTransform's fields and body."""
    stamp = (1 + _varint_size(sec) if sec else 0) + (1 + _varint_size(nsec) if nsec else 0)
    translation, rotation = _doubles_size(pos), _doubles_size(xyzw)
    body = 2 + stamp + ids + 1 + _varint_size(translation) + translation + 1 + _varint_size(rotation) + rotation
    return stamp, translation, rotation, body


@_jit
def _encoded(stamps, pos, xyzw, fields, offsets):
    n_times, n_frames = pos.shape[0], pos.shape[1]
    size = 0
    for k in range(n_times):
        sec, nsec = stamps[k] // 1_000_000_000, stamps[k] % 1_000_000_000
        for f in range(n_frames):
            body = _transform_sizes(sec, nsec, pos[k, f], xyzw[k, f], offsets[f + 1] - offsets[f])[3]
            size += 1 + _varint_size(body) + body
    out = np.empty(size, dtype=np.uint8)
    ends = np.empty(n_times, dtype=np.int64)
    scratch = np.empty(1, dtype=np.float64)
    at = 0
    for k in range(n_times):
        sec, nsec = stamps[k] // 1_000_000_000, stamps[k] % 1_000_000_000
        for f in range(n_frames):
            ids = offsets[f + 1] - offsets[f]
            stamp, translation, rotation, body = _transform_sizes(sec, nsec, pos[k, f], xyzw[k, f], ids)
            out[at] = 1 << 3 | 2  # transforms (1), a FrameTransform
            at = _put_varint(out, at + 1, body)
            out[at] = 1 << 3 | 2  # timestamp (1)
            at = _put_varint(out, at + 1, stamp)
            if sec:
                out[at] = 1 << 3
                at = _put_varint(out, at + 1, sec)
            if nsec:
                out[at] = 2 << 3
                at = _put_varint(out, at + 1, nsec)
            out[at : at + ids] = fields[offsets[f] : offsets[f + 1]]
            at += ids
            out[at] = 4 << 3 | 2  # translation (4)
            at = _put_doubles(out, _put_varint(out, at + 1, translation), pos[k, f], scratch)
            out[at] = 5 << 3 | 2  # rotation (5)
            at = _put_doubles(out, _put_varint(out, at + 1, rotation), xyzw[k, f], scratch)
        ends[k] = at
    return out, ends
