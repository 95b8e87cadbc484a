// The canonical output of spec clause 8.6 from decoded frames: the frame record (every field a
// little-endian 32-bit word: vertex_count, face_count (plus 2^31 with texture coordinates,
// version 1.8), the faces, the texture coordinates (their count, values and the value of every
// face corner), mesh_index, mesh_time, the lattice positions), which the conformance hashes are
// taken over.

export function canonicalRecord(frame) {
  const v = frame.vertexCount;
  const f = frame.faceCount;
  const t = frame.texcoords || null;
  const bytes = new Uint8Array(16 + 12 * (v + f) + (t ? 4 + 8 * t.count + 12 * f : 0));
  const view = new DataView(bytes.buffer);
  let at = 0;
  const put = (value) => {
    view.setUint32(at, value >>> 0, true);
    at += 4;
  };
  put(v);
  put(t ? f + 0x80000000 : f);
  for (let i = 0; i < 3 * f; i++) put(frame.faces[i]);
  if (t) {
    put(t.count);
    for (let i = 0; i < 2 * t.count; i++) put(t.values[i]);
    for (let i = 0; i < 3 * f; i++) put(t.corners[i]);
  }
  put(frame.index);
  put(frame.time);
  for (let i = 0; i < 3 * v; i++) put(frame.lattice[i]);
  return bytes;
}
