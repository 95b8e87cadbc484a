// The bridge from the decoder's WebAssembly build to Draco's own WebAssembly decoder (npm's
// draco3d): the two calls of decoder/draco_decode.h, made through Draco's JavaScript API.
// Draco decodes with the same C++ function as the native build (DecodeBufferToGeometry, default
// options); positions are read at every point's mapped index as int32 and faces in Draco's order.

export function dracoBridge(draco) {
  const decoder = new draco.Decoder();
  let last = null;

  function int8(bytes) {
    return new Int8Array(bytes.buffer, bytes.byteOffset, bytes.length);
  }

  // Copies `count` values that Draco writes through `fill(ptr, bytes)` out of Draco's memory.
  function readArray(count, ArrayType, heapName, fill) {
    const bytes = count * 4;
    const ptr = draco._malloc(Math.max(bytes, 4));
    try {
      if (!fill(ptr, bytes)) return null;
      return new ArrayType(draco[heapName].buffer, ptr, count).slice();
    } finally {
      draco._free(ptr);
    }
  }

  return {
    // 1 point cloud, 2 triangular mesh, 0 another type, -1 when Draco cannot read the header.
    geometryType(bytes) {
      const buffer = new draco.DecoderBuffer();
      try {
        buffer.Init(int8(bytes), bytes.length);
        const type = decoder.GetEncodedGeometryType_Deprecated(buffer);
        if (type === draco.POINT_CLOUD) return 1;
        if (type === draco.TRIANGULAR_MESH) return 2;
        return type === draco.INVALID_GEOMETRY_TYPE ? -1 : 0;
      } finally {
        draco.destroy(buffer);
      }
    },

    decode(bytes, pointCloud) {
      last = null;
      const geometry = pointCloud ? new draco.PointCloud() : new draco.Mesh();
      try {
        const status = pointCloud
          ? decoder.DecodeArrayToPointCloud(int8(bytes), bytes.length, geometry)
          : decoder.DecodeArrayToMesh(int8(bytes), bytes.length, geometry);
        if (!status.ok()) {
          last = { error: status.error_msg() || 'the payload does not decode' };
          return last;
        }
        const result = { error: '', hasPosition: false, position3Int32: false, pointCount: geometry.num_points() };
        const id = decoder.GetAttributeId(geometry, draco.POSITION);
        if (id >= 0) {
          result.hasPosition = true;
          const attribute = decoder.GetAttribute(geometry, id);
          result.position3Int32 = attribute.num_components() === 3 && attribute.data_type() === draco.DT_INT32;
          if (result.position3Int32) {
            result.positions = readArray(3 * result.pointCount, Int32Array, 'HEAP32', (ptr, size) =>
              decoder.GetAttributeDataArrayForAllPoints(geometry, attribute, draco.DT_INT32, size, ptr));
            if (!result.positions) last = { error: 'Draco could not read the POSITION values' };
          }
        }
        if (!pointCloud && !(last && last.error)) {
          result.corners = readArray(3 * geometry.num_faces(), Uint32Array, 'HEAPU32', (ptr, size) =>
            decoder.GetTrianglesUInt32Array(geometry, size, ptr));
          if (!result.corners) last = { error: 'Draco could not read the faces' };
        }
        if (last && last.error) return last;
        last = result;
        return last;
      } finally {
        draco.destroy(geometry);
      }
    },

    take() {
      const result = last;
      last = null;
      return result || { error: 'no Draco result' };
    },
  };
}
