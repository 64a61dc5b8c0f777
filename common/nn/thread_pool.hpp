#pragma once
// A fixed set of worker threads for one network. The thread count is always explicit: actors run their
// policy on 1 thread, the learner on as many as it owns; nothing here reads the number of cores.
//
// parallel_for hands out task indices from a shared counter. Layers cut their work into tasks whose
// boundaries depend only on the problem size (never on the thread count) and combine per-task partial sums
// in task order, so results are bit-identical for any number of threads.
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace surveyor::nn {

class ThreadPool {
 public:
  // threads >= 1; threads - 1 workers are started and the calling thread is the last one.
  explicit ThreadPool(int threads = 1);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  [[nodiscard]] int threads() const { return threads_; }

  // Runs fn(task, worker) for every task in [0, tasks), worker in [0, threads()), and returns when all are
  // done. The first exception a task throws is rethrown here (the remaining tasks still run).
  // Not reentrant: a task must not call parallel_for on the same pool.
  void parallel_for(int tasks, const std::function<void(int task, int worker)>& fn);

 private:
  void worker_loop(int worker);
  void run_tasks(int worker);

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  std::uint64_t generation_ = 0;  // bumped per parallel_for; workers wait for a new one
  bool stopping_ = false;
  int busy_workers_ = 0;

  // The current job (valid while busy_workers_ > 0 or the caller runs tasks).
  const std::function<void(int, int)>* job_ = nullptr;
  int job_tasks_ = 0;
  int next_task_ = 0;  // guarded by mutex_ (tasks are coarse, so the lock is not contended)
  std::exception_ptr error_;
};

}  // namespace surveyor::nn
