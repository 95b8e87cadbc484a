// How the command-line tools write their outputs: never half-written, never misplaced.
//  - A regular file is written under a temporary name in its own folder and renamed over its
//    target when the whole set of outputs is complete; temporaries are removed on an error and
//    on SIGINT, SIGTERM, SIGHUP and SIGPIPE.
//  - Standard output ("-", /dev/stdout), a pipe, a device or a socket is written directly.
//  - A symbolic link is written through: its target is replaced, the link stays.
//  - No output may be one of the command's inputs, or a directory; an existing output is
//    replaced only with the overwrite policy `yes` (or after a yes on a terminal).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace d3dmc::cli {

enum class Overwrite {
  ask,  // refuse, unless standard input and error are a terminal and the user answers y
  yes,  // -y: replace existing outputs (and remove stale frames of a frame pattern)
  no,   // -n: refuse existing outputs
};

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Removes registered temporaries when the process is interrupted; call once at start.
void install_signal_cleanup();

class OutputSet {
 public:
  // inputs: every file the command reads; none of them may be written.
  OutputSet(Overwrite policy, std::vector<std::string> inputs);
  ~OutputSet();  // removes every temporary that was not committed
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  // Registers an output and returns where to write it: a temporary beside the target, or the
  // special file itself ("-" for standard output). Creates missing parent folders when
  // create_folders. Throws OutputError naming the path and the reason.
  std::string add(const std::string& path, bool create_folders = false);

  // A frame pattern about to be written: files that match it already (an earlier output) are
  // refused unless the policy is yes, and are then removed at commit if this run does not write
  // them. Returns the number of matching files found.
  size_t add_pattern(const std::string& pattern);

  // Every output has been added: the list of inputs is released (a long sequence's frame names
  // are then not held twice while it is coded). A later add or add_pattern throws
  // std::logic_error, as it could no longer be checked against the inputs.
  void forget_inputs();

  // True when `add` returned a direct (not temporary) target for standard output.
  bool uses_stdout() const { return uses_stdout_; }

  // Renames every temporary over its target, then removes stale frames. Throws OutputError.
  void commit();
  // Stale frames removed by the last commit.
  const std::vector<std::string>& removed_stale() const { return removed_stale_; }

 private:
  struct Pending {
    std::string temporary;
    std::string target;
  };
  bool allowed_to_replace(const std::string& path);
  void check_not_input(const std::string& path, const std::string& shown);

  Overwrite policy_;
  std::vector<std::string> inputs_;
  bool inputs_forgotten_ = false;
  std::vector<Pending> pending_;
  std::vector<std::string> stale_candidates_;
  std::vector<std::string> removed_stale_;
  bool uses_stdout_ = false;
  bool asked_ = false;
  bool answer_ = false;
};

// Is `path` standard output ("-", /dev/stdout, /dev/fd/1, /proc/self/fd/1)?
bool is_stdout_path(const std::string& path);

}  // namespace d3dmc::cli
