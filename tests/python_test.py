"""The Python module against the decoder: every frame's canonical-record MD5 (clause 8.6:
vertex_count, face_count, the faces, mesh_index, mesh_time, the positions, little-endian 32-bit
words), computed from what the module returns, equals the one d3dmc-dec prints; the push decoder
fed in pieces gives the same frames; frames encoded one by one decode to their reconstruction.
    python3 python_test.py DECODER STREAM"""
import hashlib
import os
import re
import struct
import subprocess
import sys

import numpy

import d3dmc

def record_md5(frame):
    lattice = [tuple(int(v) for v in row) for row in frame.lattice]
    faces = [tuple(int(v) for v in row) for row in frame.faces]
    record = struct.pack("<II", len(lattice), len(faces))
    record += b"".join(struct.pack("<III", *f) for f in faces)
    record += struct.pack("<II", frame.index, frame.time)
    record += b"".join(struct.pack("<iii", *p) for p in lattice)
    return hashlib.md5(record).hexdigest()


decoder_path, stream = sys.argv[1], sys.argv[2]
printed = subprocess.run([decoder_path, stream], check=True, capture_output=True, text=True).stdout
expected = [(int(i), int(t), md5) for i, t, md5 in re.findall(r"frame +(\d+) +time +(\d+) +md5 ([0-9a-f]+)", printed)]
assert expected, printed

got = []
with d3dmc.Decoder(stream) as decoder:
    info = decoder.info
    assert info["frame_count"] == len(expected), info
    assert not any(info[t] for t in ("spatial_prediction", "temporal_prediction", "affine_prediction")), info
    step, origin = info["lattice_step"], info["lattice_origin"]
    for frame in decoder:
        got.append((frame.index, frame.time, record_md5(frame)))
        assert isinstance(frame.positions, numpy.ndarray) and frame.positions.dtype == numpy.float32, frame.positions
        assert frame.positions.shape == frame.lattice.shape == (len(frame.lattice), 3), frame.positions.shape
        assert frame.lattice.dtype == numpy.int32 and frame.faces.dtype == numpy.uint32 and frame.faces.shape[1] == 3
        x, first = float(frame.positions[0][0]), int(frame.lattice[0][0])
        assert abs(x - (origin[0] + step * first)) <= 1e-4 * max(1.0, abs(x)), (x, first)
assert got == expected, (got, expected)

# The tool flags of a stream with every tool of all (version 1.5), beside the paper's above.
lean = os.path.join(os.path.dirname(os.path.dirname(stream)), "LEAN_A_1", "stream.d3dmc")
with d3dmc.Decoder(lean) as decoder:
    flags = decoder.info
    assert flags["version_minor"] == 5, flags
    assert flags["spatial_prediction"] == 1 and flags["affine_prediction"] == 1, flags
    assert flags["residual_contexts"] == 1 and flags["residual_prediction"] == 0, flags
    assert flags["affine_key_geometry"] == 0, flags
key = os.path.join(os.path.dirname(os.path.dirname(stream)), "KEYAFFINE_A_1", "stream.d3dmc")
with d3dmc.Decoder(key) as decoder:
    assert decoder.info["version_minor"] == 7 and decoder.info["affine_key_geometry"] == 1, decoder.info
    assert decoder.info["texcoords"] == 0, decoder.info
    assert next(iter(decoder)).texcoords is None
# Version 1.8: texture coordinates per face corner, (n, 2) u, v and (faces, 3) indices into them.
textured = os.path.join(os.path.dirname(os.path.dirname(stream)), "TEXCOORD_A_1", "stream.d3dmc")
with d3dmc.Decoder(textured) as decoder:
    assert decoder.info["version_minor"] == 8 and decoder.info["texcoords"] == 1, decoder.info
    for frame in decoder:
        assert frame.texcoords.shape[1] == 2 and frame.texcoord_corners.shape == frame.faces.shape
        assert frame.texcoord_corners.max() < frame.texcoords.shape[0]
        assert 0.0 <= frame.texcoords.min() and frame.texcoords.max() <= 1.0, frame.texcoords

with open(stream, "rb") as f:
    data = f.read()
try:
    list(d3dmc.Decoder(data[: len(data) // 2]))
    raise AssertionError("a truncated stream decoded")
except d3dmc.Error as error:
    assert "truncated" in str(error) and error.kind == "truncated", (error, getattr(error, "kind", None))
try:
    d3dmc.Decoder(stream + ".missing")
    raise AssertionError("a missing file opened")
except d3dmc.Error as error:
    assert error.kind == "io" and "missing" in str(error), (error, error.kind)


# Push decoding, the stream fed 97 bytes at a time: the same frames, each as soon as it is complete.
push = d3dmc.PushDecoder()
pushed = []
for at in range(0, len(data), 97):
    pushed += [(f.index, f.time, record_md5(f)) for f in push.feed(data[at:at + 97])]
    if at == 0:
        assert push.info is not None and push.info["frame_count"] == len(expected), push.info
early = len(pushed)
pushed += [(f.index, f.time, record_md5(f)) for f in push.end()]
assert pushed == expected, (pushed, expected)
assert early >= len(expected) - 1, "frames came only at the end"
try:
    truncated = d3dmc.PushDecoder()
    truncated.feed(data[: len(data) // 2])
    truncated.end()
    raise AssertionError("a truncated stream ended cleanly")
except d3dmc.Error as error:
    assert "truncated" in str(error), error

# Frame by frame: a small sheet waving, encoded with the bytes taken as they complete, decodes
# to frames whose positions follow the input within the lattice step.
import math
n, count = 6, 5
triangles = []
for y in range(n - 1):
    for x in range(n - 1):
        a = y * n + x
        triangles += [(a, a + 1, a + n + 1), (a, a + n + 1, a + n)]
frames = [[(x, y, 0.5 * math.sin(0.7 * x + 0.4 * f)) for y in range(n) for x in range(n)] for f in range(count)]
encoder = d3dmc.Encoder(lambda_=1e-6, threads=1)
encoder.begin(count, (0.0, 0.0, -1.0), (n - 1.0, n - 1.0, 1.0))
stream_bytes = b""
sizes = []
for f, positions in enumerate(frames):
    # lists and numpy arrays alike
    stream_bytes += encoder.add_frame(numpy.array(positions) if f % 2 else positions, triangles)
    sizes.append(len(stream_bytes))
stream_bytes += encoder.finish()
assert sizes[0] > 0 and sizes[-1] > sizes[0], sizes  # units came out before the end
decoded = list(d3dmc.Decoder(stream_bytes))
assert len(decoded) == count, len(decoded)
step = d3dmc.Decoder(stream_bytes).info["lattice_step"]
for f, frame in enumerate(decoded):
    worst = max(abs(float(frame.positions[v][c]) - frames[f][v][c]) for v in range(n * n) for c in range(3))
    assert worst < 0.05, (f, worst, step)
try:
    d3dmc.Encoder(bogus=1)
    raise AssertionError("an unknown setting was accepted")
except TypeError:
    pass

print("python module %s: %d frames match d3dmc-dec, pulled and pushed; %d frames encoded one by one" % (d3dmc.library_version(), len(got), count))
