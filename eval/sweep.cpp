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

std::vector<SweepPoint> sweep_points(const Ctc& ctc) {
  std::vector<SweepPoint> out;
  for (size_t s = 0; s < ctc.sequences.size(); ++s)
    for (size_t c = 0; c < ctc.configs.size(); ++c)
      for (size_t p = 0; p < ctc.configs[c].point_values.size(); ++p)
        out.push_back({s, c, p, ctc.sequences[s].name + " " + ctc.configs[c].name + " " + ctc.configs[c].point_name(p)});
  return out;
}

std::vector<size_t> select_points(size_t count, const std::string& points, const std::string& shard) {
  auto whole = [](const std::string& text, const std::string& what) {
    if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument(what + ": '" + text + "' is not a whole number");
    return size_t(std::stoull(text));
  };
  std::vector<uint8_t> chosen(count, points.empty() ? 1 : 0);
  if (!points.empty()) {
    size_t begin = 0;
    while (begin <= points.size()) {
      const size_t end = std::min(points.find(',', begin), points.size());
      const std::string item = points.substr(begin, end - begin);
      const size_t dash = item.find('-');
      const size_t first = whole(dash == std::string::npos ? item : item.substr(0, dash), "--points");
      const size_t last = dash == std::string::npos ? first : whole(item.substr(dash + 1), "--points");
      if (last < first) throw std::invalid_argument("--points: the range " + item + " runs backwards");
      if (last >= count)
        throw std::invalid_argument("--points: point " + std::to_string(last) + " is beyond the sweep's " +
                                    std::to_string(count) + " points (0-" + std::to_string(count - 1) + ")");
      for (size_t k = first; k <= last; ++k) chosen[k] = 1;
      begin = end + 1;
    }
  }
  if (!shard.empty()) {
    const size_t slash = shard.find('/');
    if (slash == std::string::npos) throw std::invalid_argument("--shard: '" + shard + "' is not i/n");
    const size_t i = whole(shard.substr(0, slash), "--shard"), n = whole(shard.substr(slash + 1), "--shard");
    if (n == 0 || i >= n) throw std::invalid_argument("--shard " + shard + ": i must be below n, and n at least 1");
    for (size_t k = 0; k < count; ++k)
      if (k % n != i) chosen[k] = 0;
  }
  std::vector<size_t> out;
  for (size_t k = 0; k < count; ++k)
    if (chosen[k]) out.push_back(k);
  return out;
}

std::vector<PointResult> merge_sweep_parts(const Ctc& ctc, const std::vector<std::vector<PointResult>>& parts) {
  const std::vector<SweepPoint> points = sweep_points(ctc);
  std::vector<const PointResult*> found(points.size(), nullptr);
  for (const std::vector<PointResult>& part : parts)
    for (const PointResult& row : part) {
      const std::string name = row.sequence + " " + row.config + " " + row.point;
      const auto it = std::find_if(points.begin(), points.end(), [&](const SweepPoint& p) { return p.name == name; });
      if (it == points.end()) throw std::runtime_error("the row '" + name + "' is no point of " + ctc.source);
      const size_t k = size_t(it - points.begin());
      if (found[k]) throw std::runtime_error("point " + std::to_string(k) + " (" + name + ") is in two parts");
      found[k] = &row;
    }
  std::vector<PointResult> out;
  for (size_t k = 0; k < points.size(); ++k) {
    if (!found[k])
      throw std::runtime_error("point " + std::to_string(k) + " (" + points[k].name + ") is in no part");
    out.push_back(*found[k]);
  }
  return out;
}

std::vector<LoadedSequence> load_sequences(const Ctc& ctc, const SweepOptions& options) {
  std::vector<LoadedSequence> sequences(ctc.sequences.size());
  std::vector<uint8_t> needed(sequences.size(), options.selection.empty() ? 1 : 0);
  const std::vector<SweepPoint> points = sweep_points(ctc);
  for (const size_t k : options.selection) needed.at(points.at(k).sequence) = 1;
  std::vector<size_t> order;
  for (size_t i = 0; i < sequences.size(); ++i)
    if (needed[i]) order.push_back(i);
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
  const std::vector<SweepPoint> points = sweep_points(ctc);
  std::vector<size_t> selection = options.selection;
  if (selection.empty()) {
    selection.resize(points.size());
    std::iota(selection.begin(), selection.end(), 0);
  }
  for (const size_t k : selection) {
    const SweepPoint& point = points.at(k);
    const LoadedSequence& sequence = sequences[point.sequence];
    if (sequence.frames.empty()) throw std::invalid_argument("the sequence of point " + point.name + " is not loaded");
    const double vertex_frames = double(sequence.frames.size()) * double(sequence.frames[0].positions.size());
    jobs.push_back({point.sequence, point.config, point.point, vertex_frames * codec_weight(ctc.configs[point.config])});
  }
  size_t sequences_used = 0;
  for (const LoadedSequence& sequence : sequences) sequences_used += !sequence.frames.empty();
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
    *options.progress << "sweep: " << jobs.size() << " points (" << sequences_used << " sequences, "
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
