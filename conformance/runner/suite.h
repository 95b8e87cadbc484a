// The conformance suite on disk: stream folders with their expected hashes, reject folders with
// the error class a conforming decoder reports.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace d3dmc::conformance {

enum class CaseKind { stream, reject };

struct SuiteCase {
  CaseKind kind = CaseKind::stream;
  std::string name;             // the folder name
  std::filesystem::path folder;
  std::string qualified_name() const;  // "streams/NAME" or "reject/NAME", as --only accepts
};

// Every folder of DIR/streams and DIR/reject, streams first, each kind sorted by name.
std::vector<SuiteCase> discover_suite(const std::filesystem::path& suite_dir);

struct ExpectedFrame {
  uint32_t mesh_index = 0;
  std::string md5;  // 32 lower-case hex digits
};

struct ExpectedHashes {
  std::vector<ExpectedFrame> frames;
  std::string stream_md5;
};

// The error classes of clause 10, in the order of the spec.
const std::vector<std::string>& error_class_names();

// Each throws std::runtime_error naming the file and line when the folder is malformed.
ExpectedHashes read_expected_md5(const std::filesystem::path& file);
std::string read_expected_error(const std::filesystem::path& file);
// The text of decode_args, whitespace folded to single spaces; empty when the file is absent.
std::string read_decode_args(const std::filesystem::path& folder);
// What decode_args asks of the in-process reference decoder: --start N (or --start=N) and
// --verify, as d3dmc-dec reads them. Other words are added to *ignored.
struct ReferenceArgs {
  uint32_t start_mesh_index = 0;
  bool verify = false;
  int level = 0;  // --level N (clause 10.4); 0: the reference decoder's default
};
ReferenceArgs reference_args(const std::string& decode_args, std::string* ignored);

std::vector<uint8_t> read_binary(const std::filesystem::path& file);

}  // namespace d3dmc::conformance
