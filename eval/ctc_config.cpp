#include "ctc_config.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

#include "encoder.h"

namespace d3dmc::eval {

namespace {

namespace fs = std::filesystem;

constexpr double kInfinity = std::numeric_limits<double>::infinity();

}  // namespace

const std::vector<CodecSpec>& codec_catalog() {
  static const std::vector<CodecSpec> catalog = {
      {Codec::d3dmc,
       "d3dmc",
       {{"lambda", 0, 1, false, "RDO trade-off J = D + lambda R (rdo modes)"},
        {"qbits", 5, 15, true, "motion vector quantization bits (0 in the encoder: its own choice; above 11 with tools)"},
        {"threshold", 0, kInfinity, false, "fixed mode: mean error allowed per cell, input units"},
        {"position_bits", 1, 24, true, "lattice resolution of the positions (default 14)"},
        {"gom", 0, kInfinity, true, "meshes per group of meshes (default 0: one GOM)"},
        {"draco_speed", 0, 10, true, "Draco speed of the I-mesh (default 0)"},
        {"frame_hash", 0, 1, true, "write frame_hash units (default 0: the rate carries no hashes)"},
        {"squared_error", 0, 1, true, "RDO distortion: 1 squared error (the encoder's default), 0 Euclidean (the paper's)"}},
       {"lambda", "qbits", "threshold"},
       "the d3dmc encoder; the stream is decoded by the normative decoder"},
      {Codec::draco_static,
       "draco-static",
       {{"qbits", 1, 30, true, "Draco position quantization bits"},
        {"speed", 0, 10, true, "Draco encoder and decoder speed (default 5)"}},
       {"qbits"},
       "every frame a static Draco Edgebreaker mesh, plus the vertex order once"},
      {Codec::draco_keyframe,
       "draco-keyframe",
       {{"qbits", 1, 30, true, "Draco quantization bits of the keyframe attributes"},
        {"speed", 0, 10, true, "Draco encoder and decoder speed (default 5)"},
        {"group", 1, 85, true, "vertices per keyframe attribute (default 85, 255 components)"}},
       {"qbits"},
       "Draco's KeyframeAnimationEncoder over the position track, plus connectivity"},
      {Codec::meshopt,
       "meshopt",
       {{"qbits", 1, 16, true, "position quantization bits on the sequence's bounding box"},
        {"level", 0, 9, true, "deflate level over the meshopt buffers (default 9)"}},
       {"qbits"},
       "meshopt vertex codec over per-frame deltas of quantized positions, then deflate"},
      {Codec::zlib_delta,
       "zlib",
       {{"qbits", 1, 16, true, "position quantization bits on the sequence's bounding box"},
        {"level", 0, 9, true, "deflate level (default 9)"}},
       {"qbits"},
       "deflate over quantized positions and per-frame deltas"},
  };
  return catalog;
}

const CodecSpec& codec_spec(Codec codec) {
  for (const CodecSpec& spec : codec_catalog())
    if (spec.codec == codec) return spec;
  throw std::logic_error("codec missing from the catalog");
}

const std::vector<std::string>& bd_metric_names() {
  static const std::vector<std::string> names = {"d_m", "D_A", "hausdorff", "kg", "rmse"};
  return names;
}

const CtcConfig* Ctc::find_config(const std::string& name) const {
  for (const CtcConfig& c : configs)
    if (c.name == name) return &c;
  return nullptr;
}

const CtcSequence* Ctc::find_sequence(const std::string& name) const {
  for (const CtcSequence& s : sequences)
    if (s.name == name) return &s;
  return nullptr;
}

size_t Ctc::job_count() const {
  size_t points = 0;
  for (const CtcConfig& c : configs) points += c.point_values.size();
  return points * sequences.size();
}

namespace {

void resolve_sequence_paths(Ctc* ctc, const std::string& root) {
  for (CtcSequence& s : ctc->sequences) {
    const fs::path raw(s.raw_path);
    s.path = (raw.is_absolute() ? raw : fs::path(root) / raw).lexically_normal().string();
  }
}

std::string trim(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  const size_t last = s.find_last_not_of(" \t\r");
  return s.substr(first, last - first + 1);
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> words;
  std::string w;
  while (in >> w) words.push_back(w);
  return words;
}

bool valid_name(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  return true;
}

bool parse_number(const std::string& text, double* value) {
  if (text.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (errno != 0 || end != text.c_str() + text.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

struct Entry {
  std::string value;
  int line = 0;
};

// One [kind name] block of key = value lines, in file order.
struct Section {
  std::string kind;
  std::string name;
  int line = 0;
  std::map<std::string, Entry> entries;
};

class Parser {
 public:
  Parser(const std::string& source, const std::string& base_dir) : source_(source), base_dir_(base_dir) {}

  Ctc parse(const std::string& text) {
    read_sections(text);
    Ctc ctc;
    ctc.source = source_;
    ctc.base_dir = base_dir_;
    ctc.bd_metrics = {"D_A", "d_m"};
    bool have_general = false;
    for (Section& section : sections_) {
      if (section.kind == "ctc") {
        if (have_general) fail(section.line, "a second [ctc] section");
        have_general = true;
        read_general(section, &ctc);
      } else if (section.kind == "sequence") {
        if (ctc.find_sequence(section.name)) fail(section.line, "sequence '" + section.name + "' is defined twice");
        ctc.sequences.push_back(read_sequence(section));
      } else {
        if (ctc.find_config(section.name)) fail(section.line, "configuration '" + section.name + "' is defined twice");
        ctc.configs.push_back(read_config(section));
      }
    }
    if (!have_general) fail(0, "no [ctc] section (it names the anchor)");
    if (ctc.sequences.empty()) fail(0, "no [sequence NAME] section");
    if (ctc.configs.empty()) fail(0, "no [config NAME] section");
    if (!ctc.find_config(ctc.anchor)) fail(anchor_line_, "the anchor '" + ctc.anchor + "' is not a configuration");
    // A data root written in the file starts at the file's folder.
    resolve_sequence_paths(&ctc, (fs::path(base_dir_) / ctc.data_root).string());
    return ctc;
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw CtcError(source_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + message);
  }

  void read_sections(const std::string& text) {
    std::istringstream in(text);
    std::string raw;
    int line = 0;
    while (std::getline(in, raw)) {
      ++line;
      const size_t hash = raw.find('#');
      const std::string s = trim(hash == std::string::npos ? raw : raw.substr(0, hash));
      if (s.empty()) continue;
      if (s.front() == '[') {
        if (s.back() != ']') fail(line, "a section header must end with ']'");
        const std::vector<std::string> words = split_words(s.substr(1, s.size() - 2));
        Section section;
        section.line = line;
        if (words.size() == 1 && words[0] == "ctc") {
          section.kind = "ctc";
        } else if (words.size() == 2 && (words[0] == "sequence" || words[0] == "config")) {
          if (!valid_name(words[1]))
            fail(line, "the name '" + words[1] + "' may only hold letters, digits, '-', '_' and '.'");
          section.kind = words[0];
          section.name = words[1];
        } else {
          fail(line, "expected [ctc], [sequence NAME] or [config NAME], not '" + s + "'");
        }
        sections_.push_back(section);
        continue;
      }
      const size_t equals = s.find('=');
      if (equals == std::string::npos) fail(line, "expected 'key = value' or a [section], not '" + s + "'");
      const std::string key = trim(s.substr(0, equals));
      const std::string value = trim(s.substr(equals + 1));
      if (key.empty()) fail(line, "a key is missing before '='");
      if (value.empty()) fail(line, "'" + key + "' has no value");
      if (sections_.empty()) fail(line, "'" + key + "' comes before any [section]");
      Section& current = sections_.back();
      if (current.entries.count(key)) fail(line, "'" + key + "' is given twice in " + where(current));
      current.entries[key] = {value, line};
    }
  }

  static std::string where(const Section& section) {
    return section.kind == "ctc" ? "[ctc]" : "[" + section.kind + " " + section.name + "]";
  }

  void check_keys(const Section& section, const std::set<std::string>& allowed) const {
    for (const auto& [key, entry] : section.entries)
      if (!allowed.count(key)) fail(entry.line, "unknown key '" + key + "' in " + where(section));
  }

  const Entry& required(const Section& section, const std::string& key) const {
    const auto it = section.entries.find(key);
    if (it == section.entries.end()) fail(section.line, where(section) + " needs '" + key + " = ...'");
    return it->second;
  }

  double number(const Entry& entry, const std::string& key, double min, double max, bool integer) const {
    double v = 0;
    if (!parse_number(entry.value, &v)) fail(entry.line, "'" + key + "' must be a number, not '" + entry.value + "'");
    if (integer && v != std::floor(v)) fail(entry.line, "'" + key + "' must be a whole number, not '" + entry.value + "'");
    if (v < min || v > max) {
      std::ostringstream range;
      range << "'" << key << "' must be in [" << min << ", " << max << "], not " << entry.value;
      fail(entry.line, range.str());
    }
    return v;
  }

  void read_general(const Section& section, Ctc* ctc) {
    check_keys(section, {"title", "fps", "anchor", "bd_metrics", "data_root", "famc_root"});
    const auto& e = section.entries;
    if (e.count("title")) ctc->title = e.at("title").value;
    if (e.count("fps")) ctc->fps = number(e.at("fps"), "fps", 1e-3, 1e6, false);
    if (e.count("data_root")) ctc->data_root = e.at("data_root").value;
    // Like data_root, relative to the file's folder.
    if (e.count("famc_root"))
      ctc->famc_root = (fs::path(base_dir_) / e.at("famc_root").value).lexically_normal().string();
    const Entry& anchor = required(section, "anchor");
    ctc->anchor = anchor.value;
    anchor_line_ = anchor.line;
    if (e.count("bd_metrics")) {
      const Entry& m = e.at("bd_metrics");
      ctc->bd_metrics = split_words(m.value);
      for (const std::string& name : ctc->bd_metrics)
        if (std::find(bd_metric_names().begin(), bd_metric_names().end(), name) == bd_metric_names().end())
          fail(m.line, "unknown BD metric '" + name + "' (d_m, D_A, hausdorff, kg, rmse)");
    }
  }

  CtcSequence read_sequence(const Section& section) const {
    check_keys(section, {"path", "frames"});
    CtcSequence s;
    s.name = section.name;
    s.line = section.line;
    s.raw_path = required(section, "path").value;
    if (section.entries.count("frames"))
      s.max_frames = size_t(number(section.entries.at("frames"), "frames", 0, 1e9, true));
    return s;
  }

  CtcConfig read_config(const Section& section) const {
    CtcConfig c;
    c.name = section.name;
    c.line = section.line;
    const Entry& codec_entry = required(section, "codec");
    const CodecSpec* spec = nullptr;
    for (const CodecSpec& s : codec_catalog())
      if (s.name == codec_entry.value) spec = &s;
    if (!spec) fail(codec_entry.line, "unknown codec '" + codec_entry.value + "' (d3dmc, draco-static, draco-keyframe, meshopt, zlib)");
    c.codec = spec->codec;
    std::set<std::string> allowed = {"codec", "label", "knob", "points"};
    if (c.codec == Codec::d3dmc) {
      allowed.insert("mode");
      allowed.insert("tools");
    }
    for (const ParamSpec& p : spec->params) allowed.insert(p.name);
    check_keys(section, allowed);
    c.label = section.entries.count("label") ? section.entries.at("label").value : c.name;

    if (c.codec == Codec::d3dmc) {
      const Entry& mode = required(section, "mode");
      enc::Mode parsed;
      if (!enc::parse_mode(mode.value, &parsed))
        fail(mode.line, "unknown d3dmc mode '" + mode.value + "' (direct, fixed, rdo-ti, rdo-ti-direct, rdo)");
      c.mode = mode.value;
      const auto tools = section.entries.find("tools");
      if (tools != section.entries.end()) {
        enc::CodingTools parsed_tools;
        std::string error;
        if (!enc::parse_tools(tools->second.value, &parsed_tools, &error))
          fail(tools->second.line, "'tools = " + tools->second.value + "': " + error);
        c.tools = tools->second.value;
      }
    }

    const Entry& knob = required(section, "knob");
    if (std::find(spec->knobs.begin(), spec->knobs.end(), knob.value) == spec->knobs.end()) {
      std::string knobs;
      for (const std::string& k : spec->knobs) knobs += (knobs.empty() ? "" : ", ") + k;
      fail(knob.line, "codec " + spec->name + " has no knob '" + knob.value + "' (" + knobs + ")");
    }
    c.knob = knob.value;
    if (c.codec == Codec::d3dmc) {
      const bool rdo = c.mode != "direct" && c.mode != "fixed";
      if (c.knob == "lambda" && !rdo) fail(knob.line, "lambda is a knob of the rdo modes only, not of " + c.mode);
      if (c.knob == "threshold" && c.mode != "fixed") fail(knob.line, "threshold is a knob of the fixed mode only");
    }

    const ParamSpec* knob_spec = nullptr;
    for (const ParamSpec& p : spec->params) {
      if (p.name == c.knob) knob_spec = &p;
      const auto it = section.entries.find(p.name);
      if (it == section.entries.end()) continue;
      if (p.name == c.knob) fail(it->second.line, "'" + p.name + "' is this configuration's knob: give its values in 'points'");
      c.params[p.name] = number(it->second, p.name, p.min, p.max, p.integer);
    }

    const Entry& points = required(section, "points");
    for (const std::string& word : split_words(points.value)) {
      Entry one = {word, points.line};
      const double v = number(one, c.knob, knob_spec->min, knob_spec->max, knob_spec->integer);
      if (std::find(c.point_values.begin(), c.point_values.end(), v) != c.point_values.end())
        fail(points.line, "the point " + word + " is given twice");
      c.point_text.push_back(word);
      c.point_values.push_back(v);
    }
    return c;
  }

  std::string source_;
  std::string base_dir_;
  std::vector<Section> sections_;
  int anchor_line_ = 0;
};

}  // namespace

Ctc parse_ctc(const std::string& text, const std::string& source, const std::string& base_dir) {
  return Parser(source, base_dir).parse(text);
}

Ctc read_ctc(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw CtcError(path + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  const fs::path folder = fs::path(path).parent_path();
  return parse_ctc(text.str(), path, folder.empty() ? "." : folder.string());
}

void set_data_root(Ctc* ctc, const std::string& data_root) {
  ctc->data_root = data_root;
  resolve_sequence_paths(ctc, data_root);
}

void set_famc_root(Ctc* ctc, const std::string& famc_root) { ctc->famc_root = famc_root; }

}  // namespace d3dmc::eval
