// Common test conditions (CTC): which sequences, which coder configurations and which of their
// RD points a sweep runs, the anchor of the BD comparison and its metrics. eval/README.md
// describes the file format.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace d3dmc::eval {

enum class Codec { d3dmc, draco_static, draco_keyframe, meshopt, zlib_delta };

// A fixed parameter or a knob a codec accepts, with the values it allows.
struct ParamSpec {
  std::string name;
  double min = 0;
  double max = 0;
  bool integer = false;
  std::string meaning;
};

struct CodecSpec {
  Codec codec;
  std::string name;  // as written after "codec ="
  std::vector<ParamSpec> params;
  std::vector<std::string> knobs;  // params that may vary over the points
  std::string description;
};

const std::vector<CodecSpec>& codec_catalog();
const CodecSpec& codec_spec(Codec codec);

struct CtcSequence {
  std::string name;
  std::string raw_path;  // as written
  std::string path;      // resolved: absolute, or relative to the working directory
  size_t max_frames = 0; // 0: every frame
  int line = 0;
};

struct CtcConfig {
  std::string name;
  std::string label;  // legend text; the name when not given
  Codec codec = Codec::d3dmc;
  std::string mode;   // d3dmc only: direct, fixed, rdo-ti, rdo-ti-direct or rdo
  std::string tools;  // d3dmc only: the coding tools as written ("all,-temporal"); empty: the
                      // encoder's default. Checked with enc::parse_tools.
  std::map<std::string, double> params;  // the fixed parameters given
  std::string knob;
  std::vector<std::string> point_text;   // the knob values as written
  std::vector<double> point_values;
  int line = 0;

  double param(const std::string& key, double fallback) const {
    const auto it = params.find(key);
    return it == params.end() ? fallback : it->second;
  }
  bool is_baseline() const { return codec != Codec::d3dmc; }
  // "lambda=1e-5": what the CSV's point column holds.
  std::string point_name(size_t index) const { return knob + "=" + point_text[index]; }
};

struct Ctc {
  std::string source;  // the file name, for messages
  std::string title;
  double fps = 30;
  std::string anchor;
  std::vector<std::string> bd_metrics;  // CSV column names: d_m, D_A, hausdorff, kg, rmse
  std::string base_dir;   // the CTC file's folder
  std::string data_root;  // where relative sequence paths start
  std::string famc_root;  // the folder of the FAMC anchors (famc-<sequence>.csv), resolved like
                          // data_root; empty when the CTC names none
  std::vector<CtcSequence> sequences;
  std::vector<CtcConfig> configs;

  const CtcConfig* find_config(const std::string& name) const;
  const CtcSequence* find_sequence(const std::string& name) const;
  size_t job_count() const;
};

// Every problem names the file and line: "main.ctc:12: unknown key 'lamda' in [config rdo]".
class CtcError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Parses CTC text; base_dir is where relative paths start (the file's folder).
Ctc parse_ctc(const std::string& text, const std::string& source, const std::string& base_dir);
Ctc read_ctc(const std::string& path);

// Resolves relative sequence paths against another data root (a command-line override).
void set_data_root(Ctc* ctc, const std::string& data_root);
// Points the FAMC anchors at another folder (a command-line override), as given.
void set_famc_root(Ctc* ctc, const std::string& famc_root);

// The metrics a BD computation may name (CSV column names).
const std::vector<std::string>& bd_metric_names();

}  // namespace d3dmc::eval
