#include "suite.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "levels.h"

namespace d3dmc::conformance {

namespace fs = std::filesystem;

std::string SuiteCase::qualified_name() const {
  return (kind == CaseKind::stream ? "streams/" : "reject/") + name;
}

namespace {

std::vector<SuiteCase> folders_of(const fs::path& dir, CaseKind kind) {
  std::vector<SuiteCase> cases;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return cases;
  for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
    if (!entry.is_directory()) continue;
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] == '.') continue;  // editor and VCS leftovers are not cases
    cases.push_back({kind, name, entry.path()});
  }
  std::sort(cases.begin(), cases.end(),
            [](const SuiteCase& a, const SuiteCase& b) { return a.name < b.name; });
  return cases;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + file.filename().string());
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool is_md5_hex(const std::string& s) {
  return s.size() == 32 &&
         std::all_of(s.begin(), s.end(), [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); });
}

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::vector<SuiteCase> discover_suite(const fs::path& suite_dir) {
  std::vector<SuiteCase> cases = folders_of(suite_dir / "streams", CaseKind::stream);
  std::vector<SuiteCase> rejects = folders_of(suite_dir / "reject", CaseKind::reject);
  cases.insert(cases.end(), rejects.begin(), rejects.end());
  return cases;
}

const std::vector<std::string>& error_class_names() {
  static const std::vector<std::string> names = {
      "bad_magic",    "unsupported_version", "truncated",     "crc_mismatch", "unit_order",
      "out_of_range", "intra_payload",       "trailing_data", "hash_mismatch",
      "limit_exceeded"};
  return names;
}

ExpectedHashes read_expected_md5(const fs::path& file) {
  std::istringstream text(read_text(file));
  ExpectedHashes expected;
  std::string line;
  int line_number = 0;
  auto bad = [&](const std::string& why) {
    return std::runtime_error(file.filename().string() + " line " + std::to_string(line_number) + ": " + why);
  };
  while (std::getline(text, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string keyword;
    if (!(words >> keyword) || keyword[0] == '#') continue;
    if (!expected.stream_md5.empty()) throw bad("a line after the stream line");
    if (keyword == "frame") {
      std::string index_text, hex, rest;
      if (!(words >> index_text >> hex) || (words >> rest)) throw bad("expected 'frame <mesh_index> <md5>'");
      if (index_text.empty() || index_text.size() > 10 ||
          !std::all_of(index_text.begin(), index_text.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
          std::stoull(index_text) > 0xFFFFFFFFull)
        throw bad("mesh_index '" + index_text + "' is not a 32-bit number");
      if (!is_md5_hex(hex)) throw bad("'" + hex + "' is not 32 hex digits");
      expected.frames.push_back({uint32_t(std::stoul(index_text)), lower(hex)});
    } else if (keyword == "stream") {
      std::string hex, rest;
      if (!(words >> hex) || (words >> rest) || !is_md5_hex(hex)) throw bad("expected 'stream <md5>'");
      expected.stream_md5 = lower(hex);
    } else {
      throw bad("unknown keyword '" + keyword + "'");
    }
  }
  if (expected.stream_md5.empty()) throw std::runtime_error(file.filename().string() + ": no stream line");
  return expected;
}

std::string read_expected_error(const fs::path& file) {
  std::istringstream text(read_text(file));
  std::string name, rest;
  if (!(text >> name)) throw std::runtime_error(file.filename().string() + " is empty");
  if (text >> rest) throw std::runtime_error(file.filename().string() + " holds more than one word");
  const auto& names = error_class_names();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw std::runtime_error(file.filename().string() + ": '" + name + "' is not an error class of clause 10");
  return name;
}

std::string read_decode_args(const fs::path& folder) {
  const fs::path file = folder / "decode_args";
  std::error_code ec;
  if (!fs::exists(file, ec)) return "";
  std::istringstream text(read_text(file));
  std::string word, args;
  while (text >> word) args += (args.empty() ? "" : " ") + word;
  return args;
}

ReferenceArgs reference_args(const std::string& decode_args, std::string* ignored) {
  std::istringstream words(decode_args);
  std::string word;
  ReferenceArgs args;
  auto number = [](const std::string& s) -> uint32_t {
    if (s.empty() || s.size() > 10 || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; }) ||
        std::stoull(s) > 0xFFFFFFFFull)
      throw std::runtime_error("decode_args: --start needs a 32-bit number, not '" + s + "'");
    return uint32_t(std::stoul(s));
  };
  while (words >> word) {
    if (word == "--start") {
      std::string value;
      words >> value;
      args.start_mesh_index = number(value);
    } else if (word.rfind("--start=", 0) == 0) {
      args.start_mesh_index = number(word.substr(8));
    } else if (word == "--verify") {
      args.verify = true;
    } else if (word == "--level") {
      std::string value;
      words >> value;
      if (value.size() != 1 || !level_limits(value[0] - '0'))
        throw std::runtime_error("decode_args: --level needs a level of clause 10.4, not '" + value + "'");
      args.level = value[0] - '0';
    } else if (ignored) {
      *ignored += (ignored->empty() ? "" : " ") + word;
    }
  }
  return args;
}

std::vector<uint8_t> read_binary(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + file.string());
  std::vector<uint8_t> data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw std::runtime_error("cannot read " + file.string());
  return data;
}

}  // namespace d3dmc::conformance
