#include "output_files.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <set>

#include "mesh_io.h"

namespace d3dmc::cli {

namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------------------------------------
// Temporaries to remove when a signal ends the process. The list is changed only with the
// signals blocked, so the handler always sees a consistent list.

char** g_temporaries = nullptr;
size_t g_count = 0;
size_t g_capacity = 0;

class SignalsBlocked {
 public:
  SignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&set, s);
    sigprocmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalsBlocked() { sigprocmask(SIG_SETMASK, &old_, nullptr); }

 private:
  sigset_t old_;
};

void register_temporary(const std::string& path) {
  SignalsBlocked blocked;
  if (g_count == g_capacity) {
    const size_t capacity = g_capacity ? 2 * g_capacity : 64;
    char** grown = static_cast<char**>(std::realloc(g_temporaries, capacity * sizeof(char*)));
    if (!grown) throw std::bad_alloc();
    g_temporaries = grown;
    g_capacity = capacity;
  }
  g_temporaries[g_count++] = ::strdup(path.c_str());
}

void unregister_temporary(const std::string& path) {
  SignalsBlocked blocked;
  for (size_t i = 0; i < g_count; ++i)
    if (g_temporaries[i] && path == g_temporaries[i]) {
      std::free(g_temporaries[i]);
      g_temporaries[i] = g_temporaries[--g_count];
      return;
    }
}

extern "C" void remove_temporaries_and_die(int signal_number) {
  for (size_t i = 0; i < g_count; ++i)
    if (g_temporaries[i]) ::unlink(g_temporaries[i]);
  ::signal(signal_number, SIG_DFL);
  ::raise(signal_number);
}

std::string error_text(int error_number) { return std::strerror(error_number); }

// A name in the target's folder that no other run uses, keeping the extension that names the
// format: out/frame_0001.obj -> out/.frame_0001.obj.1234-7.partial.obj. Created here (O_EXCL),
// so the name is ours.
std::string create_temporary(const fs::path& target) {
  static unsigned counter = 0;
  for (int attempt = 0; attempt < 100; ++attempt) {
    const std::string name = "." + target.filename().string() + "." + std::to_string(::getpid()) + "-" +
                             std::to_string(counter++) + ".partial" + target.extension().string();
    const fs::path temporary = target.parent_path() / name;
    // Registered before it exists, so that a signal in between cannot leave it behind.
    register_temporary(temporary.string());
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return temporary.string();
    }
    const int error = errno;
    unregister_temporary(temporary.string());
    if (error != EEXIST) throw OutputError("cannot create a file in the folder of " + target.string() + ": " + error_text(error));
  }
  throw OutputError("cannot create a temporary file beside " + target.string());
}

bool same_file(const std::string& a, const std::string& b) {
  std::error_code error;
  return fs::equivalent(a, b, error) && !error;
}

}  // namespace

void install_signal_cleanup() {
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) {
    struct sigaction action {};
    action.sa_handler = remove_temporaries_and_die;
    sigemptyset(&action.sa_mask);
    for (int t : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&action.sa_mask, t);
    sigaction(s, &action, nullptr);
  }
}

bool is_stdout_path(const std::string& path) {
  return path == "-" || path == "/dev/stdout" || path == "/dev/fd/1" || path == "/proc/self/fd/1";
}

OutputSet::OutputSet(Overwrite policy, std::vector<std::string> inputs) : policy_(policy), inputs_(std::move(inputs)) {}

OutputSet::~OutputSet() {
  for (const Pending& p : pending_) {
    ::unlink(p.temporary.c_str());
    unregister_temporary(p.temporary);
  }
}

void OutputSet::forget_inputs() {
  std::vector<std::string>().swap(inputs_);
  inputs_forgotten_ = true;
}

void OutputSet::check_not_input(const std::string& path, const std::string& shown) {
  if (inputs_forgotten_) throw std::logic_error("an output was added after the inputs were forgotten: " + shown);
  for (const std::string& input : inputs_)
    if (same_file(path, input)) throw OutputError("the output " + shown + " is the input " + input + "; not overwritten");
}

bool OutputSet::allowed_to_replace(const std::string& path) {
  if (policy_ == Overwrite::yes) return true;
  if (policy_ == Overwrite::no) return false;
  if (!isatty(STDIN_FILENO) || !isatty(STDERR_FILENO)) return false;
  // One question for the whole set.
  if (!asked_) {
    std::fprintf(stderr, "%s exists. Overwrite the existing outputs? [y/N] ", path.c_str());
    std::string answer;
    std::getline(std::cin, answer);
    answer_ = answer == "y" || answer == "Y" || answer == "yes";
    asked_ = true;
  }
  return answer_;
}

std::string OutputSet::add(const std::string& path, bool create_folders) {
  if (is_stdout_path(path)) {
    uses_stdout_ = true;
    return "-";
  }
  if (path.empty()) throw OutputError("an output path is empty");
  // A link is written through: what is replaced is the file it names.
  fs::path target = path;
  std::error_code error;
  for (int hops = 0; fs::is_symlink(fs::symlink_status(target, error)); ++hops) {
    if (hops >= 40) throw OutputError(path + ": too many levels of symbolic links");
    const fs::path link = fs::read_symlink(target, error);
    if (error) throw OutputError(path + ": cannot read the link: " + error.message());
    target = link.is_absolute() ? link : target.parent_path() / link;
  }
  struct stat info;
  if (::stat(target.c_str(), &info) == 0) {
    if (S_ISDIR(info.st_mode)) throw OutputError(path + " is a directory; not written");
    check_not_input(target.string(), path);
    if (!S_ISREG(info.st_mode)) return target.string();  // a pipe, a device or a socket: written directly
    if (!allowed_to_replace(path))
      throw OutputError(path + " exists; not overwritten (-y overwrites existing outputs)");
  } else if (errno != ENOENT) {
    throw OutputError("cannot write " + path + ": " + error_text(errno));
  } else if (target.has_parent_path() && !fs::is_directory(target.parent_path(), error)) {
    if (!create_folders) throw OutputError("cannot write " + path + ": the folder " + target.parent_path().string() + " does not exist");
    fs::create_directories(target.parent_path(), error);
    if (error) throw OutputError("cannot create the folder " + target.parent_path().string() + ": " + error.message());
  }
  for (const Pending& p : pending_)
    if (p.target == target.string()) throw OutputError(path + " is written twice by this command");
  const std::string temporary = create_temporary(target);
  pending_.push_back({temporary, target.string()});
  return temporary;
}

size_t OutputSet::add_pattern(const std::string& pattern) {
  const std::vector<std::string> existing = meshio::pattern_files(pattern);
  for (const std::string& file : existing) check_not_input(file, file);
  if (!existing.empty() && !allowed_to_replace(existing.front()))
    throw OutputError(std::to_string(existing.size()) + " files of the frame pattern " + pattern + " exist (" +
                      existing.front() + (existing.size() > 1 ? " ... " + existing.back() : std::string()) +
                      "); not overwritten (-y replaces the whole set)");
  stale_candidates_.insert(stale_candidates_.end(), existing.begin(), existing.end());
  return existing.size();
}

void OutputSet::commit() {
  // Every target was checked when it was added; a rename within one folder is atomic.
  std::set<std::string> written;
  while (!pending_.empty()) {
    const Pending p = pending_.front();
    if (::rename(p.temporary.c_str(), p.target.c_str()) != 0) {
      const int error = errno;
      throw OutputError("cannot rename " + p.temporary + " to " + p.target + ": " + error_text(error));
    }
    unregister_temporary(p.temporary);
    pending_.erase(pending_.begin());
    written.insert(p.target);
  }
  removed_stale_.clear();
  for (const std::string& file : stale_candidates_) {
    bool rewritten = false;
    for (const std::string& w : written) rewritten = rewritten || same_file(file, w);
    if (rewritten) continue;
    if (::unlink(file.c_str()) != 0 && errno != ENOENT)
      throw OutputError("cannot remove the stale frame " + file + ": " + error_text(errno));
    removed_stale_.push_back(file);
  }
  stale_candidates_.clear();
}

}  // namespace d3dmc::cli
