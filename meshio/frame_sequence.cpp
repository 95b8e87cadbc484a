// Frame sequences: a folder of frames or a printf-style pattern.
#include "meshio_internal.h"

#include <cstdio>
#include <map>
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

// A file name as text, a number (the last run of digits of its stem) and more text.
struct NumberedName {
  std::string before;
  std::string after;  // the rest of the stem; the extension may differ between frames
  unsigned long long number = 0;
};

std::optional<NumberedName> split_number(const std::string& name) {
  // frame_0001.obj.gz: the number is in frame_0001
  const fs::path file = compression_of(name) == Compression::none ? fs::path(name) : fs::path(name).stem();
  const std::string stem = file.stem().string();
  const size_t last = stem.find_last_of("0123456789");
  if (last == std::string::npos) return std::nullopt;
  size_t first = last;
  while (first > 0 && std::isdigit(static_cast<unsigned char>(stem[first - 1]))) --first;
  if (last + 1 - first > 18) return std::nullopt;
  return NumberedName{stem.substr(0, first), stem.substr(last + 1), std::stoull(stem.substr(first, last + 1 - first))};
}

std::string missing_frames_text(unsigned long long from, unsigned long long to) {
  return from == to ? "frame " + std::to_string(from) + " is missing"
                    : "frames " + std::to_string(from) + " to " + std::to_string(to) + " are missing";
}

void check_frame_numbers(const std::string& folder, std::vector<std::pair<unsigned long long, std::string>>& numbered,
                         bool allow_gaps) {
  std::sort(numbered.begin(), numbered.end());
  for (size_t i = 1; i < numbered.size(); ++i) {
    const auto& [previous, previous_name] = numbered[i - 1];
    const auto& [number, name] = numbered[i];
    if (number == previous)
      fail(folder + ": " + previous_name + " and " + name + " are both frame " + std::to_string(number));
    if (number != previous + 1 && !allow_gaps)
      fail(folder + ": " + missing_frames_text(previous + 1, number - 1) + " (" + previous_name + " is followed by " +
           name + "); --allow-gaps takes the frames there are, in order");
  }
}

std::string group_pattern(const NumberedName& name) { return name.before + "<N>" + name.after; }

// The frames of a folder: the largest group of mesh files whose names differ only in one number
// (the last run of digits of the stem), in the order of that number; the numbers must run without
// a gap (unless allowed) or a repeat. Every other mesh file is skipped and said so. With no
// such group of two or more, every mesh file is a frame, in name order.
SequenceListing choose_frames(const std::string& folder, std::vector<std::string> names, bool allow_gaps) {
  std::sort(names.begin(), names.end());
  std::map<std::pair<std::string, std::string>, std::vector<std::pair<unsigned long long, std::string>>> groups;
  for (const std::string& name : names)
    if (const auto split = split_number(name)) groups[{split->before, split->after}].emplace_back(split->number, name);
  const std::vector<std::pair<unsigned long long, std::string>>* best = nullptr;
  const std::vector<std::pair<unsigned long long, std::string>>* tie = nullptr;
  for (const auto& [key, members] : groups) {
    if (!best || members.size() > best->size()) {
      best = &members;
      tie = nullptr;
    } else if (members.size() == best->size()) {
      tie = &members;
    }
  }
  SequenceListing listing;
  if (!best || best->size() < 2) {
    listing.frames = names;
    return listing;
  }
  if (tie) {
    fail(folder + ": two sets of " + std::to_string(best->size()) + " numbered frames, " +
         group_pattern(*split_number(best->front().second)) + " and " + group_pattern(*split_number(tie->front().second)) +
         " (" + best->front().second + ", " + tie->front().second + "); give a pattern such as " +
         (fs::path(folder) / (split_number(best->front().second)->before + "%d" + fs::path(best->front().second).extension().string())).string());
  }
  std::vector<std::pair<unsigned long long, std::string>> numbered = *best;
  check_frame_numbers(folder, numbered, allow_gaps);
  const std::string pattern = group_pattern(*split_number(numbered.front().second));
  for (const auto& entry : numbered) listing.frames.push_back(entry.second);
  for (const std::string& name : names) {
    if (std::find(listing.frames.begin(), listing.frames.end(), name) != listing.frames.end()) continue;
    const auto split = split_number(name);
    listing.skipped.push_back({name, split ? "numbered as " + group_pattern(*split) + ", not as the frames (" + pattern + ")"
                                           : "has no frame number (the frames are " + pattern + ")"});
  }
  return listing;
}

SequenceListing list_folder(const std::string& folder, const SequenceOptions& options) {
  std::vector<std::string> names;
  std::vector<std::string> others;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::error_code entry_error;
    if (!it->is_regular_file(entry_error)) continue;
    if (format_from_extension(it->path())) names.push_back(it->path().filename().string());
    else others.push_back(it->path().filename().string());
  }
  if (error) fail(folder + ": cannot list folder: " + error.message());
  if (names.empty()) fail(folder + ": folder has no .obj or .ply files");
  SequenceListing listing = choose_frames(folder, names, options.allow_gaps);
  for (std::string& name : listing.frames) name = (fs::path(folder) / name).string();
  for (auto& skipped : listing.skipped) skipped.file = (fs::path(folder) / skipped.file).string();
  std::sort(others.begin(), others.end());
  for (const std::string& name : others)
    listing.ignored.push_back((fs::path(folder) / name).string());
  return listing;
}

// The files of a pattern, for any index, in index order (none when the conversion is in a
// folder name).
std::vector<std::pair<long long, std::string>> pattern_entries(const FramePattern& pattern) {
  if (pattern.suffix.find('/') != std::string::npos) return {};
  const size_t slash = pattern.prefix.rfind('/');
  const std::string folder = slash == std::string::npos ? "." : pattern.prefix.substr(0, slash + 1);
  const std::string name_prefix = slash == std::string::npos ? pattern.prefix : pattern.prefix.substr(slash + 1);
  std::vector<std::pair<long long, std::string>> found;
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    std::error_code kind_error;
    if (it->is_directory(kind_error)) continue;
    const std::string name = it->path().filename().string();
    if (name.size() <= name_prefix.size() + pattern.suffix.size() || name.compare(0, name_prefix.size(), name_prefix) != 0 ||
        name.compare(name.size() - pattern.suffix.size(), pattern.suffix.size(), pattern.suffix) != 0)
      continue;
    std::string number = name.substr(name_prefix.size(), name.size() - name_prefix.size() - pattern.suffix.size());
    const size_t first = number.find_first_not_of(' ');
    if (first == std::string::npos || number.size() - first > 10 ||
        number.find_first_not_of("0123456789", first) != std::string::npos)
      continue;
    const long long index = std::stoll(number.substr(first));
    if (index > std::numeric_limits<int>::max()) continue;
    const std::string path = expand(pattern, int(index));
    if (fs::path(path).filename().string() != name) continue;
    found.emplace_back(index, path);
  }
  std::sort(found.begin(), found.end());
  return found;
}

std::vector<std::string> list_pattern(const std::string& input, const FramePattern& pattern,
                                      const SequenceOptions& options) {
  int index = 0;
  if (!is_existing_file(expand(pattern, index))) index = 1;
  if (!is_existing_file(expand(pattern, index))) {
    if (options.allow_gaps) {
      std::vector<std::string> frames;
      for (auto& [number, path] : pattern_entries(pattern))
        if (is_existing_file(path)) frames.push_back(path);
      if (!frames.empty()) return frames;
    }
    fail(input + ": no first frame (neither " + expand(pattern, 0) + " nor " + expand(pattern, 1) + " exists)");
  }
  const int first_index = index;
  std::vector<std::string> frames;
  for (std::string frame = expand(pattern, index); is_existing_file(frame); frame = expand(pattern, ++index)) {
    frames.push_back(frame);
    if (index == std::numeric_limits<int>::max()) return frames;
  }
  // `index` is the first one missing: a file of the pattern beyond it is a gap.
  std::vector<std::pair<long long, std::string>> later;
  for (auto& entry : pattern_entries(pattern))
    if (entry.first > index && is_existing_file(entry.second)) later.push_back(std::move(entry));
  if (later.empty()) return frames;
  if (!options.allow_gaps)
    fail(input + ": " + missing_frames_text(index, later.front().first - 1) + " (no " + expand(pattern, index) +
         ") but " + later.front().second +
         (later.size() > 1 ? " and " + std::to_string(later.size() - 1) + " more exist" : " exists") + "; --allow-gaps takes the frames there are, in order");
  for (auto& [number, path] : later)
    if (number >= first_index) frames.push_back(path);
  return frames;
}

}  // namespace

SequenceListing scan_sequence(const std::string& input, const SequenceOptions& options) {
  std::error_code ignored;
  if (fs::is_directory(input, ignored)) return list_folder(input, options);
  SequenceListing listing;
  if (const auto pattern = parse_frame_pattern(input)) {
    listing.frames = list_pattern(input, *pattern, options);
    return listing;
  }
  if (is_existing_file(input)) {
    listing.frames = {input};
    return listing;
  }
  fail(input + ": no such file, folder or frame pattern");
}

std::vector<std::string> list_sequence(const std::string& input, const SequenceOptions& options) {
  return scan_sequence(input, options).frames;
}

std::string format_pattern(const std::string& pattern, int index) {
  const auto parsed = parse_frame_pattern(pattern);
  if (!parsed) fail("frame pattern '" + pattern + "': no %d conversion");
  return expand(*parsed, index);
}

std::vector<std::string> pattern_files(const std::string& pattern) {
  const auto parsed = parse_frame_pattern(pattern);
  if (!parsed) fail("frame pattern '" + pattern + "': no %d conversion");
  std::vector<std::string> paths;
  for (auto& [index, path] : pattern_entries(*parsed)) paths.push_back(std::move(path));
  return paths;
}

}  // namespace d3dmc::meshio
