"""The Python module against the decoder: every frame's canonical-record MD5 (clause 8.6:
vertex_count, face_count, the faces, mesh_index, mesh_time, the positions, little-endian 32-bit
words), computed from what the module returns, equals the one d3dmc-dec prints.
    python3 python_test.py DECODER STREAM"""
import hashlib
import re
import struct
import subprocess
import sys

import d3dmc

decoder_path, stream = sys.argv[1], sys.argv[2]
printed = subprocess.run([decoder_path, stream], check=True, capture_output=True, text=True).stdout
expected = [(int(i), int(t), md5) for i, t, md5 in re.findall(r"frame +(\d+) +time +(\d+) +md5 ([0-9a-f]+)", printed)]
assert expected, printed

got = []
with d3dmc.Decoder(stream) as decoder:
    info = decoder.info
    assert info["frame_count"] == len(expected), info
    step, origin = info["lattice_step"], info["lattice_origin"]
    for frame in decoder:
        lattice = [tuple(int(v) for v in row) for row in frame.lattice]
        faces = [tuple(int(v) for v in row) for row in frame.faces]
        record = struct.pack("<II", len(lattice), len(faces))
        record += b"".join(struct.pack("<III", *f) for f in faces)
        record += struct.pack("<II", frame.index, frame.time)
        record += b"".join(struct.pack("<iii", *p) for p in lattice)
        got.append((frame.index, frame.time, hashlib.md5(record).hexdigest()))
        x = float(frame.positions[0][0])
        assert abs(x - (origin[0] + step * lattice[0][0])) <= 1e-4 * max(1.0, abs(x)), (x, lattice[0])
assert got == expected, (got, expected)

with open(stream, "rb") as f:
    data = f.read()
try:
    list(d3dmc.Decoder(data[: len(data) // 2]))
    raise AssertionError("a truncated stream decoded")
except d3dmc.Error as error:
    assert "truncated" in str(error), error
print("python module: %d frames match d3dmc-dec (numpy %s)" % (len(got), "used" if d3dmc.numpy is not None else "absent"))
