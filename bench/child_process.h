// Benchmarks that run the command-line tools: a child process's exit status, wall time and peak
// resident memory (from its rusage). run() measures through a fresh copy of the benchmark
// itself (its main must start with `if (argc > 2 && argv[1] == "--measure") return
// measure_main(argc, argv);`), so that the benchmark's own memory is not counted in the child:
// a forked child starts with its parent's pages.
#pragma once

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

namespace d3dmc::bench {

struct Run {
  int status;
  double seconds;      // wall time
  double peak_mb;
  double cpu_seconds;  // user and system time of the child: what other load on the machine changes least
};

// Runs argv with stdout and stderr discarded; peak memory from the child's rusage.
inline Run measure(const std::vector<std::string>& argv) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    std::vector<char*> args;
    for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double cpu = double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                     1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, seconds, double(usage.ru_maxrss) / 1024.0, cpu};
}

// The same from a fresh, small copy of this program, so that the memory this process holds
// is not counted in the child (a forked child starts with its parent's pages).
inline Run run(const std::vector<std::string>& argv) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return {-1, 0, 0, 0};
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(pipe_fds[1], 1);
    close(pipe_fds[0]);
    std::vector<std::string> all = {"/proc/self/exe", "--measure"};
    all.insert(all.end(), argv.begin(), argv.end());
    std::vector<char*> args;
    for (const std::string& a : all) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  char text[256] = {0};
  const ssize_t n = read(pipe_fds[0], text, sizeof text - 1);
  close(pipe_fds[0]);
  waitpid(pid, nullptr, 0);
  Run r{-1, 0, 0, 0};
  if (n > 0) std::sscanf(text, "%d %lf %lf %lf", &r.status, &r.seconds, &r.peak_mb, &r.cpu_seconds);
  return r;
}

// The --measure entry point: measures argv[2..] and prints status, seconds, peak MB and CPU seconds.
inline int measure_main(int argc, char** argv) {
  const Run r = measure(std::vector<std::string>(argv + 2, argv + argc));
  std::printf("%d %.6f %.3f %.6f\n", r.status, r.seconds, r.peak_mb, r.cpu_seconds);
  return 0;
}

}  // namespace d3dmc::bench
