// d3dmc-conformance: runs a decoder over every folder of the conformance suite and checks its
// canonical output (clause 8.6) against the expected hashes, or that it rejects a reject stream.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "syntax.h"
#include "version.h"
#include "md5.h"
#include "process.h"
#include "records.h"
#include "reference.h"
#include "report.h"
#include "suite.h"

namespace {

namespace fs = std::filesystem;
using namespace d3dmc;
using namespace d3dmc::conformance;

const char* kUsage =
    "usage: d3dmc-conformance [options]\n"
    "  --suite DIR          the suite: DIR/streams/* and DIR/reject/* (default: the source tree's)\n"
    "  --decoder 'CMD'      decoder command run by /bin/sh; {stream} {out} {args} are replaced by the\n"
    "                       stream, the file to write the canonical output to, and decode_args\n"
    "                       (default: the reference d3dmc-dec {stream} --canonical {out} -q {args})\n"
    "  --timeout SECONDS    time limit per run of the decoder (default 60)\n"
    "  --report FILE        write the results as JSON (FILE.json) or JUnit XML (FILE.xml)\n"
    "  --only NAME          check only this folder (NAME, streams/NAME or reject/NAME); repeatable\n"
    "  --list               print the folders of the suite and exit\n"
    "Exit status: 0 every folder passed, 1 some did not, 2 usage or suite error.\n";

struct Options {
  fs::path suite = D3DMC_CONFORMANCE_DIR;
  std::string decoder;
  bool reference_decoder = true;  // the default command: the error class must match exactly
  double timeout = 60;
  fs::path report;
  std::vector<std::string> only;
  bool list = false;
};

[[noreturn]] void usage_error(const std::string& message) {
  std::fprintf(stderr, "d3dmc-conformance: %s\n%s", message.c_str(), kUsage);
  std::exit(2);
}

Options parse_options(int argc, char** argv) {
  Options options;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage_error(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--suite") options.suite = value();
    else if (arg == "--decoder") {
      options.decoder = value();
      options.reference_decoder = false;
    } else if (arg == "--timeout") {
      const std::string text = value();
      char* end = nullptr;
      options.timeout = std::strtod(text.c_str(), &end);
      if (end == text.c_str() || *end != '\0' || !(options.timeout > 0))
        usage_error("--timeout needs a positive number of seconds, not '" + text + "'");
    } else if (arg == "--report") {
      options.report = value();
      if (!is_report_extension(options.report)) usage_error("--report FILE must end in .json or .xml");
    } else if (arg == "--only") options.only.push_back(value());
    else if (arg == "--list") options.list = true;
    else if (arg == "-h" || arg == "--help") {
      std::fputs(kUsage, stdout);
      std::exit(0);
    } else if (arg == "--version") {
      d3dmc::cli::print_version("d3dmc-conformance", "tests decoders of", d3dmc::kVersionMinor);
      std::exit(0);
    } else usage_error("unknown argument " + arg);
  }
  if (options.reference_decoder)
    options.decoder = shell_word(D3DMC_REFERENCE_DECODER) + " {stream} --canonical {out} -q {args}";
  return options;
}

// One pass, so that a path containing "{out}" is not substituted again.
std::string substitute(const std::string& command, const std::string& stream, const std::string& out,
                       const std::string& args) {
  std::string result;
  for (size_t i = 0; i < command.size();) {
    if (command.compare(i, 8, "{stream}") == 0) {
      result += stream;
      i += 8;
    } else if (command.compare(i, 5, "{out}") == 0) {
      result += out;
      i += 5;
    } else if (command.compare(i, 6, "{args}") == 0) {
      result += args;
      i += 6;
    } else {
      result += command[i++];
    }
  }
  return result;
}

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// The line of a decoder's messages that most likely says why: the first naming an error class or
// "error", else the last one; printable ASCII only, for a one-line detail.
std::string message_line(const std::string& text) {
  std::vector<std::string> lines;
  for (size_t begin = 0; begin < text.size();) {
    size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) lines.push_back(line);
    begin = end + 1;
  }
  if (lines.empty()) return "";
  std::string chosen = lines.back();
  for (const std::string& line : lines) {
    std::string folded = line;
    for (char& c : folded) c = char(std::tolower(static_cast<unsigned char>(c)));
    bool telling = folded.find("error") != std::string::npos;
    for (const std::string& name : error_class_names()) telling = telling || line.find(name) != std::string::npos;
    if (telling) {
      chosen = line;
      break;
    }
  }
  for (char& c : chosen)
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) c = '?';
  if (chosen.size() > 240) chosen = chosen.substr(0, 237) + "...";
  return chosen;
}

bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

// The first error class the decoder's messages name as a word. The paths are blanked first:
// a folder called reject/truncated must not read as the class truncated.
std::string named_error_class(std::string text, const std::vector<std::string>& paths) {
  for (const std::string& path : paths)
    for (size_t at = text.find(path); !path.empty() && at != std::string::npos; at = text.find(path, at))
      text.replace(at, path.size(), std::string(path.size(), ' '));
  size_t best = std::string::npos;
  std::string found;
  for (const std::string& name : error_class_names())
    for (size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 1)) {
      const bool whole = (at == 0 || !is_word_char(text[at - 1])) &&
                         (at + name.size() == text.size() || !is_word_char(text[at + name.size()]));
      if (whole) {
        if (at < best) {
          best = at;
          found = name;
        }
        break;
      }
    }
  return found;
}

std::string seconds_text(double seconds) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g", seconds);
  return buffer;
}

// What a folder holds, read once, with the reference library's decode of its stream.
struct Prepared {
  std::string load_error;  // the folder itself is malformed
  fs::path stream_file;
  std::string args;
  ExpectedHashes expected;  // streams
  std::string expected_error;  // rejects
  ReferenceDecode reference;
  std::string disagreement;  // how the reference library contradicts the folder, if it does
};

std::string reference_disagreement(const SuiteCase& c, const Prepared& p) {
  const ReferenceDecode& r = p.reference;
  if (c.kind == CaseKind::reject) {
    if (!r.rejected) return "the reference decoder accepts it (" + std::to_string(r.frames.size()) + " frames)";
    if (r.error_class != p.expected_error)
      return "the reference decoder reports " + r.error_class + ", expected_error says " + p.expected_error;
    return "";
  }
  if (r.rejected) return "the reference decoder rejects it: " + r.error_message;
  const std::vector<ExpectedFrame>& e = p.expected.frames;
  for (size_t k = 0; k < std::min(e.size(), r.frames.size()); ++k) {
    if (r.frames[k].mesh_index != e[k].mesh_index)
      return "output frame " + std::to_string(k) + " is mesh " + std::to_string(r.frames[k].mesh_index) +
             " for the reference decoder, mesh " + std::to_string(e[k].mesh_index) + " in expected.md5";
    if (r.frame_md5[k] != e[k].md5)
      return "frame " + std::to_string(e[k].mesh_index) + ": expected.md5 says " + e[k].md5 +
             ", the reference decoder gives " + r.frame_md5[k];
  }
  if (r.frames.size() != e.size())
    return "the reference decoder outputs " + std::to_string(r.frames.size()) + " frames, expected.md5 lists " +
           std::to_string(e.size());
  if (r.stream_md5 != p.expected.stream_md5)
    return "stream md5: expected.md5 says " + p.expected.stream_md5 + ", the reference decoder gives " + r.stream_md5;
  return "";
}

Prepared prepare(const SuiteCase& c) {
  Prepared p;
  try {
    p.stream_file = fs::absolute(c.folder / "stream.d3dmc");
    if (!fs::is_regular_file(p.stream_file)) throw std::runtime_error("no stream.d3dmc");
    p.args = read_decode_args(c.folder);
    if (c.kind == CaseKind::stream) p.expected = read_expected_md5(c.folder / "expected.md5");
    else p.expected_error = read_expected_error(c.folder / "expected_error");
    std::string ignored;
    const ReferenceArgs args = reference_args(p.args, &ignored);
    if (!ignored.empty())
      std::fprintf(stderr, "d3dmc-conformance: %s: decode_args '%s' mean nothing to the reference library\n",
                   c.qualified_name().c_str(), ignored.c_str());
    p.reference = reference_decode(read_binary(p.stream_file), args.start_mesh_index, args.verify, args.level);
    p.disagreement = reference_disagreement(c, p);
  } catch (const std::exception& error) {
    p.load_error = error.what();
  }
  return p;
}

CaseResult result_of(const SuiteCase& c, Status status, const std::string& detail) {
  CaseResult r;
  r.name = c.name;
  r.kind = c.kind;
  r.status = status;
  r.detail = detail;
  return r;
}

// Compares a decoder's canonical output with expected.md5; the reference frames locate the
// first differing field once a frame hash differs.
CaseResult check_output(const SuiteCase& c, const Prepared& p, const std::vector<uint8_t>& output) {
  std::vector<RecordView> records;
  if (std::optional<std::string> defect = split_records(output, &records))
    return result_of(c, Status::error, "malformed output: " + *defect);
  const std::vector<ExpectedFrame>& expected = p.expected.frames;
  for (size_t k = 0; k < std::min(records.size(), expected.size()); ++k) {
    const std::string got = to_hex(md5(records[k].data, records[k].size));
    if (got == expected[k].md5) continue;
    const uint32_t label = expected[k].mesh_index;
    const ReferenceDecode& ref = p.reference;
    if (k < ref.frames.size() && ref.frame_md5[k] == expected[k].md5) {
      const std::vector<uint8_t> reference_record = canonical_record(ref.frames[k]);
      std::vector<RecordView> reference_view;
      split_records(reference_record, &reference_view);
      const std::string difference = first_difference(reference_view.at(0), records[k], label);
      if (!difference.empty()) return result_of(c, Status::fail, difference);
    }
    return result_of(c, Status::fail, "frame " + std::to_string(label) + ": md5 expected " + expected[k].md5 +
                                          " got " + got + " (the reference decoder does not match expected.md5 either)");
  }
  if (records.size() < expected.size())
    return result_of(c, Status::fail, "frame " + std::to_string(expected[records.size()].mesh_index) +
                                          " missing: the output has " + std::to_string(records.size()) +
                                          " frames, expected " + std::to_string(expected.size()));
  if (records.size() > expected.size())
    return result_of(c, Status::fail, "extra frame (mesh_index " + std::to_string(records[expected.size()].mesh_index()) +
                                          "): the output has " + std::to_string(records.size()) + " frames, expected " +
                                          std::to_string(expected.size()));
  const std::string stream_md5 = to_hex(md5(output.data(), output.size()));
  if (stream_md5 != p.expected.stream_md5)
    return result_of(c, Status::fail, "stream md5 expected " + p.expected.stream_md5 + " got " + stream_md5);
  return result_of(c, Status::pass, std::to_string(records.size()) + " frames");
}

CaseResult check_reject(const SuiteCase& c, const Prepared& p, const ShellResult& run, const fs::path& out,
                        const std::string& messages, bool reference_decoder) {
  std::error_code ec;
  const bool has_output = fs::exists(out, ec) && fs::file_size(out, ec) > 0;
  const std::string bytes = has_output ? std::to_string(fs::file_size(out, ec)) + " bytes of output" : "";
  if (run.code == 0)
    return result_of(c, Status::fail, "exit status 0: the stream was accepted" + (has_output ? ", " + bytes + " written" : std::string()));
  // The shell's own "cannot run" statuses: a missing decoder must not pass every reject stream.
  if (run.code == 126 || run.code == 127)
    return result_of(c, Status::error, "exit status " + std::to_string(run.code) + ": " + message_line(messages));
  if (has_output)
    return result_of(c, Status::fail, "exit status " + std::to_string(run.code) + " but " + bytes + " written");
  const std::string named = named_error_class(messages, {p.stream_file.string(), out.string()});
  if (named == p.expected_error) return result_of(c, Status::pass, "rejected: " + named);
  const std::string what = named.empty() ? "no error class named" : "reported " + named;
  if (reference_decoder)
    return result_of(c, Status::fail, what + ", expected " + p.expected_error + ": " + message_line(messages));
  return result_of(c, Status::pass, "rejected; " + what + ", expected " + p.expected_error + " (informative)");
}

CaseResult check_case(const SuiteCase& c, const Prepared& p, const Options& options, const fs::path& work) {
  if (!p.load_error.empty()) return result_of(c, Status::error, "suite folder: " + p.load_error);
  const fs::path out = work / "canonical.bin";
  const fs::path stdout_file = work / "stdout.txt", stderr_file = work / "stderr.txt";
  std::error_code ec;
  fs::remove(out, ec);
  const std::string command =
      substitute(options.decoder, shell_word(p.stream_file.string()), shell_word(out.string()), p.args);
  const ShellResult run = run_shell(command, options.timeout, stdout_file, stderr_file);
  auto finish = [&](CaseResult r) {
    r.seconds = run.seconds;
    return r;
  };
  const std::string messages = read_text(stderr_file) + read_text(stdout_file);
  switch (run.ending) {
    case ShellResult::Ending::not_started: return finish(result_of(c, Status::error, "cannot run the decoder: " + run.error));
    case ShellResult::Ending::interrupted: return finish(result_of(c, Status::error, "interrupted"));
    case ShellResult::Ending::timed_out:
      return finish(result_of(c, Status::timeout, "no exit within " + seconds_text(options.timeout) + " s; killed"));
    case ShellResult::Ending::signaled:
      return finish(result_of(c, Status::error, "killed by signal " + std::to_string(run.code) + " (" +
                                                    strsignal(run.code) + ")"));
    case ShellResult::Ending::exited: break;
  }
  if (c.kind == CaseKind::reject) return finish(check_reject(c, p, run, out, messages, options.reference_decoder));
  if (run.code != 0) {
    const std::string line = message_line(messages);
    return finish(result_of(c, Status::error, "exit status " + std::to_string(run.code) + (line.empty() ? "" : ": " + line)));
  }
  std::vector<uint8_t> output;
  if (fs::exists(out, ec)) {
    try {
      output = read_binary(out);
    } catch (const std::exception& error) {
      return finish(result_of(c, Status::error, error.what()));
    }
  } else if (!p.expected.frames.empty()) {
    return finish(result_of(c, Status::error, "exit status 0 but no output file"));
  }
  return finish(check_output(c, p, output));
}

std::vector<SuiteCase> select_cases(const std::vector<SuiteCase>& all, const std::vector<std::string>& only) {
  if (only.empty()) return all;
  std::vector<bool> chosen(all.size(), false);
  for (const std::string& name : only) {
    bool found = false;
    for (size_t i = 0; i < all.size(); ++i)
      if (all[i].name == name || all[i].qualified_name() == name) chosen[i] = found = true;
    if (!found) usage_error("no stream or reject folder named '" + name + "'");
  }
  std::vector<SuiteCase> cases;
  for (size_t i = 0; i < all.size(); ++i)
    if (chosen[i]) cases.push_back(all[i]);
  return cases;
}

}  // namespace

int main(int argc, char** argv) {
  const Options options = parse_options(argc, argv);
  std::error_code ec;
  if (!fs::is_directory(options.suite / "streams", ec) && !fs::is_directory(options.suite / "reject", ec)) {
    std::fprintf(stderr, "d3dmc-conformance: %s has neither streams/ nor reject/\n", options.suite.string().c_str());
    return 2;
  }
  const std::vector<SuiteCase> cases = select_cases(discover_suite(options.suite), options.only);
  if (options.list) {
    for (const SuiteCase& c : cases) std::printf("%s\n", c.qualified_name().c_str());
    return 0;
  }
  if (cases.empty()) {
    std::fprintf(stderr, "d3dmc-conformance: %s holds no stream or reject folder\n", options.suite.string().c_str());
    return 2;
  }
  if (options.decoder.find("{stream}") == std::string::npos || options.decoder.find("{out}") == std::string::npos)
    std::fprintf(stderr, "d3dmc-conformance: warning: the decoder command has no {stream} or no {out}\n");

  std::string work_template = (fs::temp_directory_path() / "d3dmc-conformance-XXXXXX").string();
  if (!mkdtemp(work_template.data())) {
    std::fprintf(stderr, "d3dmc-conformance: cannot create a temporary folder: %s\n", std::strerror(errno));
    return 2;
  }
  const fs::path work = work_template;
  install_interrupt_handlers();

  std::printf("suite %s\ndecoder %s\n", fs::absolute(options.suite).string().c_str(), options.decoder.c_str());
  std::fflush(stdout);

  // The suite is only meaningful if the reference library agrees with it; checked before any
  // result so that a disagreement is not mistaken for a fault of the decoder under test.
  std::vector<Prepared> prepared;
  std::vector<std::string> disagreements;
  for (const SuiteCase& c : cases) {
    prepared.push_back(prepare(c));
    if (!prepared.back().disagreement.empty())
      disagreements.push_back(c.qualified_name() + ": " + prepared.back().disagreement);
  }
  if (!disagreements.empty()) {
    std::fprintf(stderr, "\n!!!!! WARNING: THE SUITE AND THE REFERENCE DECODER DISAGREE on %zu of %zu folders !!!!!\n",
                 disagreements.size(), cases.size());
    for (const std::string& d : disagreements) std::fprintf(stderr, "!!!!!   %s\n", d.c_str());
    std::fprintf(stderr, "!!!!! regenerate the expected files or fix the reference decoder\n\n");
  }

  // A name both a stream and a reject folder carry is printed with its kind.
  std::map<std::string, int> name_uses;
  for (const SuiteCase& c : discover_suite(options.suite)) ++name_uses[c.name];

  std::vector<CaseResult> results;
  for (size_t i = 0; i < cases.size(); ++i) {
    const fs::path case_dir = work / std::to_string(i);
    fs::create_directories(case_dir, ec);
    CaseResult r = check_case(cases[i], prepared[i], options, case_dir);
    fs::remove_all(case_dir, ec);
    if (interrupted()) {
      fs::remove_all(work, ec);
      std::fprintf(stderr, "d3dmc-conformance: interrupted\n");
      return 130;
    }
    // A passing stream needs no detail on the console; a reject's informative class note does.
    const bool show_detail = r.status != Status::pass || r.detail.find("informative") != std::string::npos;
    const std::string shown = name_uses[r.name] > 1 ? cases[i].qualified_name() : r.name;
    std::printf("%s  %s%s%s\n", status_name(r.status), shown.c_str(), show_detail ? "  " : "",
                show_detail ? r.detail.c_str() : "");
    std::fflush(stdout);
    results.push_back(r);
  }
  fs::remove_all(work, ec);

  std::map<Status, size_t> counts;
  for (const CaseResult& r : results) ++counts[r.status];
  std::printf("%zu passed, %zu failed\n%zu errors, %zu timeouts\n", counts[Status::pass], counts[Status::fail],
              counts[Status::error], counts[Status::timeout]);
  if (!options.report.empty()) {
    try {
      write_report(options.report, results);
    } catch (const std::exception& error) {
      std::fprintf(stderr, "d3dmc-conformance: %s\n", error.what());
      return 2;
    }
  }
  return counts[Status::pass] == results.size() ? 0 : 1;
}
