#include "canonical.h"

namespace d3dmc {

namespace {

// Serializes 32-bit words little-endian through a small buffer.
class WordSink {
 public:
  explicit WordSink(Md5* md5, std::vector<uint8_t>* bytes) : md5_(md5), bytes_(bytes) {}
  ~WordSink() { flush(); }
  void put(uint32_t v) {
    if (used_ + 4 > sizeof buffer_) flush();
    buffer_[used_++] = uint8_t(v);
    buffer_[used_++] = uint8_t(v >> 8);
    buffer_[used_++] = uint8_t(v >> 16);
    buffer_[used_++] = uint8_t(v >> 24);
  }
  void flush() {
    if (md5_) md5_->update(buffer_, used_);
    if (bytes_) bytes_->insert(bytes_->end(), buffer_, buffer_ + used_);
    used_ = 0;
  }

 private:
  Md5* md5_;
  std::vector<uint8_t>* bytes_;
  uint8_t buffer_[4096];
  size_t used_ = 0;
};

void put_connectivity(WordSink& sink, uint32_t vertex_count, const std::vector<Triangle>* faces,
                      const TexCoordSet* texcoords) {
  sink.put(vertex_count);
  // 8.6.1: bit 31 of the NumFaces word is HasTexCoords (face_count is below 2^26).
  sink.put((faces ? uint32_t(faces->size()) : 0) | (texcoords ? uint32_t{1} << 31 : 0));
  if (faces)
    for (const Triangle& t : *faces)
      for (uint32_t v : t) sink.put(v);
  if (texcoords) {
    sink.put(uint32_t(texcoords->values.size()));
    for (const TexCoordPoint& p : texcoords->values)
      for (int32_t c : p) sink.put(uint32_t(c));
    for (const Triangle& t : texcoords->corners)
      for (uint32_t i : t) sink.put(i);
  }
}

void put_frame(WordSink& sink, const LatticeFrame& frame) {
  sink.put(frame.mesh_index);
  sink.put(frame.mesh_time);
  for (const LatticePoint& p : frame.positions)
    for (int32_t c : p) sink.put(uint32_t(c));
}

}  // namespace

std::vector<uint8_t> canonical_record(const LatticeFrame& frame) {
  std::vector<uint8_t> out;
  out.reserve(16 + 12 * (frame.positions.size() + (frame.faces ? frame.faces->size() : 0)));
  {
    WordSink sink(nullptr, &out);
    put_connectivity(sink, uint32_t(frame.positions.size()), frame.faces.get(), frame.texcoords.get());
    put_frame(sink, frame);
  }
  return out;
}

void hash_record(const LatticeFrame& frame, Md5* md5) {
  WordSink sink(md5, nullptr);
  put_connectivity(sink, uint32_t(frame.positions.size()), frame.faces.get(), frame.texcoords.get());
  put_frame(sink, frame);
}

void FrameHasher::set_connectivity(uint32_t vertex_count, const std::vector<Triangle>* faces,
                                   const TexCoordSet* texcoords) {
  hashed_ = false;
  faces_ = faces;
  texcoords_ = texcoords;
  vertex_count_ = vertex_count;
}

Md5Digest FrameHasher::frame_md5(const LatticeFrame& frame) const {
  if (frame.faces.get() != faces_ || frame.texcoords.get() != texcoords_ || frame.positions.size() != vertex_count_)
    return d3dmc::frame_md5(frame);
  // The frame holds the faces: they are those of set_connectivity( ), still alive.
  if (!hashed_) {
    after_connectivity_ = Md5();
    {
      WordSink sink(&after_connectivity_, nullptr);
      put_connectivity(sink, vertex_count_, faces_, texcoords_);
    }
    hashed_ = true;
  }
  Md5 md5 = after_connectivity_;
  {
    WordSink sink(&md5, nullptr);
    put_frame(sink, frame);
  }
  return md5.finish();
}

Md5Digest frame_md5(const LatticeFrame& frame) {
  Md5 md5;
  hash_record(frame, &md5);
  return md5.finish();
}

}  // namespace d3dmc
