#include "engine/sweep_executor.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "engine/simulator.h"

namespace wiresim {

namespace {

// What the workers share: the next run to take, and the results not yet handed over. `next` has
// a cache line of its own: the workers' fetch_add on it does not invalidate the line the mutex
// and the results live on, which the calling thread reads.
struct WorkQueue {
  alignas(64) std::atomic<size_t> next{0};
  alignas(64) std::mutex mutex;
  std::condition_variable ready;
  std::deque<RunResult> results;
  int workers_left = 0;
  bool interrupted = false;
};

void Work(const SweepRunner& runner, const std::vector<long>& runs, const ExecuteOptions& options,
          WorkQueue& q) {
  SweepWorker worker;
  while (true) {
    if (options.interrupt && *options.interrupt) break;
    const size_t k = q.next.fetch_add(1);
    if (k >= runs.size()) break;
    RunResult r;
    try {
      r = runner.Run(runs[k], options.interrupt, options.rebind ? &worker : nullptr);
    } catch (const InterruptedError&) {
      std::lock_guard<std::mutex> lock(q.mutex);
      q.interrupted = true;
      break;
    } catch (const std::exception& e) {
      // Anything a run throws beyond its own statuses (out of memory mid-run) fails that run.
      r = RunResult{};
      r.run = runs[k];
      r.status = RunStatus::kFailed;
      r.message = e.what();
      r.metrics.assign(runner.sweep().metrics.size(), std::nullopt);
    }
    // No wake-up per run: the calling thread collects the results in batches, every 100 ms
    // (1 ms when it serves MPI ranks), instead of taking a core from a worker for every run.
    std::lock_guard<std::mutex> lock(q.mutex);
    q.results.push_back(std::move(r));
  }
  std::lock_guard<std::mutex> lock(q.mutex);
  --q.workers_left;
  q.ready.notify_one();
}

}  // namespace

bool ExecuteRuns(const SweepRunner& runner, const std::vector<long>& runs,
                 const ExecuteOptions& options, const std::function<void(RunResult)>& on_result) {
  WorkQueue q;
  const int jobs = std::max(1, std::min<int>(options.jobs, static_cast<int>(runs.size())));
  q.workers_left = jobs;
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back([&] { Work(runner, runs, options, q); });
  std::exception_ptr error;
  auto take = [&]() -> long {
    if (options.interrupt && *options.interrupt) return -1;
    const size_t k = q.next.fetch_add(1);
    return k < runs.size() ? runs[k] : -1;
  };
  const auto wait = std::chrono::milliseconds(options.serve ? 1 : 100);
  auto last_tick = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(q.mutex);
  while (true) {
    q.ready.wait_for(lock, wait, [&q] { return q.workers_left == 0; });
    std::deque<RunResult> batch;
    batch.swap(q.results);
    const bool finished = q.workers_left == 0;
    lock.unlock();
    try {
      for (RunResult& r : batch) on_result(std::move(r));
      if (options.serve) options.serve(take);
      const auto now = std::chrono::steady_clock::now();
      if (options.tick && (!options.serve || now - last_tick > std::chrono::milliseconds(100))) {
        options.tick();
        last_tick = now;
      }
    } catch (...) {
      // A write error: stop the workers, then report it.
      if (!error) error = std::current_exception();
      q.next.store(runs.size());
    }
    lock.lock();
    if (finished && q.results.empty()) break;
  }
  lock.unlock();
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
  return !q.interrupted && !(options.interrupt && *options.interrupt);
}

}  // namespace wiresim
