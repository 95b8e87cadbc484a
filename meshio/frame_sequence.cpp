// Frame sequences: a folder of frames or a printf-style pattern.
#include "meshio_internal.h"

#include <cstdio>
#include <utility>

namespace d3dmc::meshio {
namespace {

using namespace detail;

struct FramePattern {
  std::string prefix;  // with "%%" already turned into "%"
  std::string suffix;
  bool zero_pad = false;
  int width = 0;
};

// Returns nothing when the text has no conversion at all (only literal text and "%%").
std::optional<FramePattern> parse_frame_pattern(const std::string& text) {
  FramePattern pattern;
  bool has_conversion = false;
  std::string* part = &pattern.prefix;
  for (size_t i = 0; i < text.size();) {
    if (text[i] != '%') {
      *part += text[i++];
      continue;
    }
    if (i + 1 < text.size() && text[i + 1] == '%') {
      *part += '%';
      i += 2;
      continue;
    }
    const size_t start = i++;
    bool zero_pad = false;
    if (i < text.size() && text[i] == '0') {
      zero_pad = true;
      ++i;
    }
    int width = 0;
    const size_t width_start = i;
    while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) {
      if (width <= 1000) width = width * 10 + (text[i] - '0');  // capped; only the limit check below matters
      ++i;
    }
    if (i >= text.size() || text[i] != 'd' || (i > width_start && text[width_start] == '0')) {
      const size_t shown_end = std::min(text.size(), i + 1);
      fail("frame pattern '" + text + "': unsupported conversion " + quote_token(text.substr(start, shown_end - start)) +
           " (use %d, %Nd or %0Nd, and %% for a literal percent sign)");
    }
    ++i;
    if (has_conversion) fail("frame pattern '" + text + "': more than one conversion");
    if (width > 32) fail("frame pattern '" + text + "': field width above 32");
    has_conversion = true;
    pattern.zero_pad = zero_pad;
    pattern.width = width;
    part = &pattern.suffix;
  }
  if (!has_conversion) return std::nullopt;
  return pattern;
}

std::string expand(const FramePattern& pattern, int index) {
  char number[48];
  std::snprintf(number, sizeof number, pattern.zero_pad ? "%0*d" : "%*d", pattern.width, index);
  return pattern.prefix + number + pattern.suffix;
}

bool is_existing_file(const std::string& path) {
  std::error_code ignored;
  return fs::is_regular_file(path, ignored);
}

std::vector<std::string> list_folder(const std::string& folder) {
  std::vector<std::string> names;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::error_code entry_error;
    if (!it->is_regular_file(entry_error)) continue;
    if (format_from_extension(it->path())) names.push_back(it->path().filename().string());
  }
  if (error) fail(folder + ": cannot list folder: " + error.message());
  if (names.empty()) fail(folder + ": folder has no .obj or .ply files");
  // Plain name order: frame numbers must be zero-padded to sort in frame order.
  std::sort(names.begin(), names.end());
  std::vector<std::string> paths;
  paths.reserve(names.size());
  for (const std::string& name : names) paths.push_back((fs::path(folder) / name).string());
  return paths;
}

}  // namespace

std::vector<std::string> list_sequence(const std::string& input) {
  std::error_code ignored;
  if (fs::is_directory(input, ignored)) return list_folder(input);

  if (const auto pattern = parse_frame_pattern(input)) {
    int index = 0;
    if (!is_existing_file(expand(*pattern, index))) index = 1;
    if (!is_existing_file(expand(*pattern, index))) {
      fail(input + ": no first frame (neither " + expand(*pattern, 0) + " nor " + expand(*pattern, 1) + " exists)");
    }
    std::vector<std::string> frames;
    for (std::string frame = expand(*pattern, index); is_existing_file(frame); frame = expand(*pattern, ++index)) {
      frames.push_back(frame);
      if (index == std::numeric_limits<int>::max()) break;
    }
    return frames;
  }

  if (is_existing_file(input)) return {input};
  fail(input + ": no such file, folder or frame pattern");
}

std::string format_pattern(const std::string& pattern, int index) {
  const auto parsed = parse_frame_pattern(pattern);
  if (!parsed) fail("frame pattern '" + pattern + "': no %d conversion");
  return expand(*parsed, index);
}

std::vector<std::string> pattern_files(const std::string& pattern) {
  const auto parsed = parse_frame_pattern(pattern);
  if (!parsed) fail("frame pattern '" + pattern + "': no %d conversion");
  if (parsed->suffix.find('/') != std::string::npos) return {};
  const size_t slash = parsed->prefix.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : parsed->prefix.substr(0, slash + 1);
  const std::string name_prefix = slash == std::string::npos ? parsed->prefix : parsed->prefix.substr(slash + 1);
  std::vector<std::pair<long long, std::string>> found;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::error_code kind_error;
    if (it->is_directory(kind_error)) continue;
    const std::string name = it->path().filename().string();
    if (name.size() <= name_prefix.size() + parsed->suffix.size() || name.compare(0, name_prefix.size(), name_prefix) != 0 ||
        name.compare(name.size() - parsed->suffix.size(), parsed->suffix.size(), parsed->suffix) != 0)
      continue;
    std::string number = name.substr(name_prefix.size(), name.size() - name_prefix.size() - parsed->suffix.size());
    const size_t first = number.find_first_not_of(' ');
    if (first == std::string::npos || number.size() - first > 10 ||
        number.find_first_not_of("0123456789", first) != std::string::npos)
      continue;
    const long long index = std::stoll(number.substr(first));
    if (index > std::numeric_limits<int>::max()) continue;
    const std::string path = expand(*parsed, int(index));
    if (fs::path(path).filename().string() != name) continue;
    found.emplace_back(index, path);
  }
  std::sort(found.begin(), found.end());
  std::vector<std::string> paths;
  for (auto& [index, path] : found) paths.push_back(path);
  return paths;
}

}  // namespace d3dmc::meshio
