// The canonical output of spec clause 8.6 from decoded frames: the frame record (every field a
// little-endian 32-bit word: vertex_count, face_count, the faces, mesh_index, mesh_time, the
// lattice positions), which the conformance hashes are taken over.

export function canonicalRecord(frame) {
  const v = frame.vertexCount;
  const f = frame.faceCount;
  const bytes = new Uint8Array(16 + 12 * (v + f));
  const view = new DataView(bytes.buffer);
  let at = 0;
  const put = (value) => {
    view.setUint32(at, value >>> 0, true);
    at += 4;
  };
  put(v);
  put(f);
  for (let i = 0; i < 3 * f; i++) put(frame.faces[i]);
  put(frame.index);
  put(frame.time);
  for (let i = 0; i < 3 * v; i++) put(frame.lattice[i]);
  return bytes;
}
