#include "sweep.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <numeric>
#include <stdexcept>
#include <thread>

namespace d3dmc::eval {

namespace {

using Clock = std::chrono::steady_clock;

int thread_count(const SweepOptions& options, size_t work_items) {
  int n = options.threads > 0 ? options.threads : int(std::thread::hardware_concurrency());
  n = std::max(1, n);
  return int(std::min<size_t>(size_t(n), std::max<size_t>(1, work_items)));
}

// Runs task(i) for every i in order[] on n threads; the first exception stops the others from
// starting new items and is rethrown here.
void run_parallel(const std::vector<size_t>& order, int threads, const std::function<void(size_t)>& task) {
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex error_mutex;
  auto worker = [&]() {
    for (;;) {
      if (failed) return;
      const size_t k = next++;
      if (k >= order.size()) return;
      try {
        task(order[k]);
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!failed) error = std::current_exception();
        failed = true;
        return;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

std::string clock_text(double seconds) {
  const long s = long(std::lround(std::max(0.0, seconds)));
  char text[32];
  std::snprintf(text, sizeof text, "%ld:%02ld", s / 60, s % 60);
  return text;
}

struct Job {
  size_t sequence = 0, config = 0, point = 0;
  double cost = 0;  // a rough guess, for the order of work and the ETA
};

// The RD searches cost several times what the other coders do.
double codec_weight(const CtcConfig& c) {
  if (c.codec != Codec::d3dmc) return 0.3;
  if (c.mode == "direct" || c.mode == "fixed") return 1;
  return c.mode == "rdo-ti" ? 5 : 3;
}

}  // namespace

std::vector<LoadedSequence> load_sequences(const Ctc& ctc, const SweepOptions& options) {
  std::vector<LoadedSequence> sequences(ctc.sequences.size());
  std::vector<size_t> order(sequences.size());
  std::iota(order.begin(), order.end(), 0);
  std::mutex print_mutex;
  const Clock::time_point start = Clock::now();
  run_parallel(order, thread_count(options, order.size()), [&](size_t i) {
    sequences[i] = load_sequence(ctc.sequences[i], ctc.fps);
    if (options.progress) {
      std::lock_guard<std::mutex> lock(print_mutex);
      *options.progress << "loaded " << sequences[i].name << ": " << sequences[i].frames.size() << " frames of "
                        << sequences[i].frames[0].positions.size() << " vertices ("
                        << clock_text(std::chrono::duration<double>(Clock::now() - start).count()) << ")" << std::endl;
    }
  });
  return sequences;
}

std::vector<PointResult> run_sweep(const Ctc& ctc, const std::vector<LoadedSequence>& sequences,
                                   const SweepOptions& options) {
  if (sequences.size() != ctc.sequences.size()) throw std::invalid_argument("the sequences do not match the CTC");
  std::vector<Job> jobs;
  for (size_t s = 0; s < sequences.size(); ++s)
    for (size_t c = 0; c < ctc.configs.size(); ++c)
      for (size_t p = 0; p < ctc.configs[c].point_values.size(); ++p) {
        const double vertex_frames = double(sequences[s].frames.size()) * double(sequences[s].frames[0].positions.size());
        jobs.push_back({s, c, p, vertex_frames * codec_weight(ctc.configs[c])});
      }
  // The longest first, so that no thread is left with a long point at the end. Of equal costs,
  // the configurations take turns point by point, so that configurations compared by their
  // times run at about the same moments, under the same load.
  std::vector<size_t> order(jobs.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (jobs[a].cost != jobs[b].cost) return jobs[a].cost > jobs[b].cost;
    return jobs[a].point < jobs[b].point;
  });
  const double total_cost = std::accumulate(jobs.begin(), jobs.end(), 0.0, [](double sum, const Job& j) { return sum + j.cost; });

  std::vector<PointResult> results(jobs.size());
  std::mutex progress_mutex;
  size_t done = 0;
  double done_cost = 0;
  const Clock::time_point start = Clock::now();
  const int threads = thread_count(options, jobs.size());
  if (options.progress)
    *options.progress << "sweep: " << jobs.size() << " points (" << sequences.size() << " sequences, "
                      << ctc.configs.size() << " configurations) on " << threads << " threads" << std::endl;
  run_parallel(order, threads, [&](size_t i) {
    const Job& job = jobs[i];
    const CtcConfig& config = ctc.configs[job.config];
    const std::string name = sequences[job.sequence].name + " " + config.name + " " + config.point_name(job.point);
    try {
      results[i] = run_point(sequences[job.sequence], config, job.point, ctc.fps);
    } catch (const std::exception& e) {
      throw std::runtime_error(name + ": " + e.what());
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    done_cost += job.cost;
    if (!options.progress) return;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    const double eta = done_cost > 0 ? elapsed * (total_cost - done_cost) / done_cost : 0;
    const PointResult& r = results[i];
    char line[512];
    std::snprintf(line, sizeof line, "[%3zu/%zu] %s elapsed, ETA %s  %-44s %8.3f bpvf  d_m %.3e  D_A %.3e  (enc %.2f s, dec %.2f s)",
                  done, jobs.size(), clock_text(elapsed).c_str(), clock_text(eta).c_str(), name.c_str(), r.bpvf, r.d_m,
                  r.d_a, r.encode_s, r.decode_s);
    *options.progress << line << std::endl;
  });
  return results;
}

}  // namespace d3dmc::eval
