// Streams that declare more than they hold: the Draco header checked against the I-mesh header
// before Draco decodes, the decoder's levels, reading unit by unit, and frames delivered as they
// are decoded rather than held.
#include <gtest/gtest.h>

#include <new>

#include "decoder.h"
#include "draco_header.h"
#include "stream_test_util.h"

using namespace d3dmc;
using namespace d3dmc::test;

namespace {

dec::DecodeError decode_error(const std::vector<uint8_t>& s, const dec::DecoderOptions& options = {},
                              const dec::FrameSink& sink = [](const dec::DecodedFrame&) {}) {
  try {
    dec::decode_stream(s.data(), s.size(), options, sink);
  } catch (const dec::DecodeError& error) {
    return error;
  }
  ADD_FAILURE() << "the stream decoded";
  return dec::DecodeError(dec::ErrorClass::bad_magic, -2, 0, 0, "none");
}

// The first I-mesh's unit index in a stream.
size_t first_i_mesh(const std::vector<Unit>& units) {
  for (size_t i = 0; i < units.size(); ++i)
    if (units[i].type == 2) return i;
  return units.size();
}

TEST(DracoHeader, CountsOfEveryConformanceIMeshAgreeWithItsHeader) {
  int checked = 0;
  for (const char* name : {"BASIC_A_1", "LARGE_A_1", "MODES_A_1", "SMALL_A_1", "ORDER_B_1", "MAP_B_1", "TOOLS_A_1"}) {
    const std::vector<uint8_t> s = conformance_stream(name);
    for (const Unit& u : split_units(s)) {
      if (u.type != 2) continue;
      const int minor = s[5];
      const uint32_t vertex_count = be32(&u.payload[8]), face_count = be32(&u.payload[12]);
      const std::vector<uint8_t> draco = draco_bytes(u.payload, minor);
      dec::DracoHeaderCounts counts;
      ASSERT_EQ(dec::read_draco_header(draco.data(), draco.size(), &counts), "") << name;
      EXPECT_EQ(counts.mesh, face_count > 0) << name;
      if (counts.mesh) {
        EXPECT_EQ(counts.faces, face_count) << name;
      }
      if (!counts.edgebreaker) {
        EXPECT_EQ(counts.points, vertex_count) << name;
      } else {
        EXPECT_LE(counts.points, 3 * uint64_t(face_count)) << name;
      }
      ++checked;
    }
  }
  EXPECT_GE(checked, 7);
}

TEST(DracoHeader, CutOrForeignHeadersAreNamed) {
  const std::vector<uint8_t> s = conformance_stream("BASIC_A_1");
  const std::vector<uint8_t> draco = draco_bytes(split_units(s)[first_i_mesh(split_units(s))].payload, s[5]);
  dec::DracoHeaderCounts counts;
  for (size_t cut = 0; cut < 16; ++cut)
    EXPECT_NE(dec::read_draco_header(draco.data(), cut, &counts), "") << cut;
  std::vector<uint8_t> old_version = draco;
  old_version[6] = 1;
  EXPECT_NE(dec::read_draco_header(old_version.data(), old_version.size(), &counts).find("version 2.1"), std::string::npos);
}

// An edgebreaker payload whose header declares `faces` faces; everything after the header kept.
std::vector<uint8_t> with_declared_faces(const std::vector<uint8_t>& draco, uint32_t faces) {
  size_t at = 12;  // "DRACO", version, type, method, flags, traversal type
  auto skip_varint = [&]() {
    while (draco[at] & 0x80) ++at;
    ++at;
  };
  skip_varint();  // encoded vertices
  const size_t faces_at = at;
  skip_varint();
  std::vector<uint8_t> out(draco.begin(), draco.begin() + long(faces_at));
  const std::vector<uint8_t> v = varint(faces);
  out.insert(out.end(), v.begin(), v.end());
  out.insert(out.end(), draco.begin() + long(at), draco.end());
  return out;
}

TEST(HostileStream, DracoHeaderClaimingMoreFacesIsRefusedBeforeDracoDecodes) {
  const std::vector<uint8_t> original = conformance_stream("BASIC_A_1");
  std::vector<Unit> units = split_units(original);
  const size_t i = first_i_mesh(units);
  const int minor = original[5];
  for (uint32_t faces : {577u, 0x0FFFFFFFu, 0xFFFFFFFFu}) {
    std::vector<Unit> bad = units;
    bad[i].payload = with_draco(units[i].payload, minor, with_declared_faces(draco_bytes(units[i].payload, minor), faces));
    const dec::DecodeError error = decode_error(join_units(original, bad));
    EXPECT_EQ(error.error_class(), dec::ErrorClass::intra_payload);
    EXPECT_EQ(error.unit_index(), int64_t(i));
    EXPECT_NE(std::string(error.what()).find("declares " + std::to_string(faces) + " faces, face_count is 576"),
              std::string::npos)
        << error.what();
  }
}

TEST(HostileStream, LevelsRefuseWhatTheyDoNotCover) {
  const std::vector<uint8_t> s = conformance_stream("BASIC_A_1");
  size_t frames = 0;
  dec::DecoderOptions level1;
  level1.limits = *level_limits(1);
  dec::decode_stream(s.data(), s.size(), level1, [&](const dec::DecodedFrame&) { ++frames; });
  EXPECT_GT(frames, 1u);

  const std::vector<Unit> units = split_units(s);
  dec::DecoderOptions few_vertices;
  few_vertices.limits.max_vertices = 289;
  dec::DecodeError e = decode_error(s, few_vertices);
  EXPECT_EQ(e.error_class(), dec::ErrorClass::limit_exceeded);
  EXPECT_EQ(e.unit_index(), int64_t(first_i_mesh(units)));

  dec::DecoderOptions few_frames;
  few_frames.limits.max_frames = uint32_t(frames - 1);
  e = decode_error(s, few_frames);
  EXPECT_EQ(e.error_class(), dec::ErrorClass::limit_exceeded);
  EXPECT_EQ(e.unit_index(), 0);

  dec::DecoderOptions small_units;
  small_units.limits.max_unit_bytes = uint32_t(units[first_i_mesh(units)].payload.size() - 1);
  e = decode_error(s, small_units);
  EXPECT_EQ(e.error_class(), dec::ErrorClass::limit_exceeded);
  EXPECT_EQ(e.unit_index(), int64_t(first_i_mesh(units)));
  EXPECT_EQ(level_limits(0), nullptr);
  EXPECT_EQ(level_limits(kLevelCount + 1), nullptr);
}

// A source of unknown length (like a pipe) that counts what it hands out.
class PipeLikeSource : public dec::StreamSource {
 public:
  PipeLikeSource(std::vector<uint8_t> data, uint64_t filler = 0) : data_(std::move(data)), filler_(filler) {}
  size_t read(uint8_t* buffer, size_t size) override {
    size_t n = 0;
    while (n < size && at_ < data_.size() + filler_) {
      buffer[n++] = at_ < data_.size() ? data_[at_] : 0;
      ++at_;
    }
    return n;
  }
  uint64_t delivered() const { return at_; }

 private:
  std::vector<uint8_t> data_;
  uint64_t filler_;
  uint64_t at_ = 0;
};

TEST(HostileStream, WrongMagicIsFoundAfterFourBytes) {
  PipeLikeSource source({'N', 'O', 'P', 'E'}, uint64_t(1) << 40);
  try {
    dec::decode_stream(source, {}, [](const dec::DecodedFrame&) {});
    FAIL();
  } catch (const dec::DecodeError& error) {
    EXPECT_EQ(error.error_class(), dec::ErrorClass::bad_magic);
  }
  EXPECT_EQ(source.delivered(), 4u);
}

TEST(HostileStream, UnitSizeBeyondTheDataIsTruncatedWithoutReadingPastTheLevel) {
  const std::vector<uint8_t> s = conformance_stream("BASIC_A_1");
  std::vector<uint8_t> bomb(s.begin(), s.begin() + 6);
  bomb.push_back(1);
  put_be32(bomb, 0x7FFFFFF0u);
  {
    PipeLikeSource source(bomb, 1000);
    try {
      dec::decode_stream(source, {}, [](const dec::DecodedFrame&) {});
      FAIL();
    } catch (const dec::DecodeError& error) {
      EXPECT_EQ(error.error_class(), dec::ErrorClass::truncated);
      EXPECT_NE(std::string(error.what()).find("1000 bytes left"), std::string::npos) << error.what();
    }
  }
  {
    // Beyond the level, refused before the payload is read.
    dec::DecoderOptions level1;
    level1.limits = *level_limits(1);
    PipeLikeSource source(bomb, uint64_t(1) << 40);
    try {
      dec::decode_stream(source, level1, [](const dec::DecodedFrame&) {});
      FAIL();
    } catch (const dec::DecodeError& error) {
      EXPECT_EQ(error.error_class(), dec::ErrorClass::limit_exceeded);
      EXPECT_EQ(error.unit_index(), 0);
    }
    EXPECT_EQ(source.delivered(), bomb.size());
  }
}

TEST(HostileStream, FramesAreDeliveredInOrderBeforeTheStreamEnds) {
  const std::vector<uint8_t> s = conformance_stream("GOM_A_1");
  PipeLikeSource source(s);
  std::vector<uint32_t> indices;
  std::vector<uint64_t> read_when_delivered;
  dec::decode_stream(source, {}, [&](const dec::DecodedFrame& f) {
    indices.push_back(f.frame.mesh_index);
    read_when_delivered.push_back(source.delivered());
  });
  ASSERT_GT(indices.size(), 2u);
  for (size_t i = 0; i < indices.size(); ++i) EXPECT_EQ(indices[i], i);
  // Frame k is out once the unit after it is read: long before the end of the stream.
  EXPECT_LT(read_when_delivered.front(), s.size() / 2);
  for (size_t i = 1; i < read_when_delivered.size(); ++i) EXPECT_GT(read_when_delivered[i], read_when_delivered[i - 1]);
}

TEST(HostileStream, AllocationFailureBecomesADecodeErrorNamingTheUnit) {
  const std::vector<uint8_t> s = conformance_stream("BASIC_A_1");
  int delivered = 0;
  const dec::DecodeError e = decode_error(s, {}, [&](const dec::DecodedFrame&) {
    if (++delivered == 3) throw std::bad_alloc();
  });
  EXPECT_EQ(e.error_class(), dec::ErrorClass::limit_exceeded);
  EXPECT_GT(e.unit_index(), 0);
  EXPECT_NE(std::string(e.what()).find("out of memory"), std::string::npos);
}

}  // namespace
