// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Runs independent simulations through the journal on this process's worker threads and, under
// MPI, on other ranks (mpi_farm.hpp), in any order; callers get results in request order.
#pragma once

#include "calibrate/journal.hpp"
#include "core/progress.hpp"

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

namespace cordem::calibrate {

/// What a model caches between simulations: the DEM model solves the rig once per group (an
/// impact condition) and runs the approach once per member of it (a repeat). The farm keeps a
/// group's members on the ranks that already hold them (docs/cluster.md).
struct Affinity {
  std::string group;
  int member = 0;
  auto operator<=>(const Affinity&) const = default;
};

/// One independent simulation. The payload is all a worker needs to compute it (it travels to
/// other ranks as text); the key names it in the journal, with `description` stored beside it.
struct Task {
  std::string key;
  std::string description;
  std::string payload;
  Affinity affinity;
  std::string label;  ///< for error messages: "60 deg, 0.9 m/s, input COR 0.4, repeat 2"
};

/// Computes a task's result from its payload, as journal-entry lines (name=value, round-trip
/// numbers). Thread-safe and deterministic: the same payload gives the same text on any rank.
using TaskEvaluator = std::function<std::string(const std::string& payload)>;

/// What one rank contributed, for timing.json.
struct RankWork {
  int rank = 0;
  std::string host;
  int jobs = 0;
  long simulations_run = 0;
};

/// A pool of `jobs` local workers (rank 0), plus remote ranks when a farm attaches them, shared
/// by every driver thread. run() blocks until its tasks are done and returns their results in
/// request order, so what a driver sees never depends on which simulation finished first or
/// where it ran. A key already finished (journal) or in flight (another driver) is not run again.
class Scheduler {
 public:
  Scheduler(int jobs, TaskEvaluator evaluate, Journal& journal, Progress& progress);
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  /// Result texts in task order. Rethrows the failure of a simulation (or a cancellation).
  std::vector<std::string> run(const std::vector<Task>& tasks);
  /// Queued simulations are dropped (their waiters get an error); running ones finish.
  void cancel();
  /// The first simulation failure, if any (the root cause when several drivers fail).
  std::exception_ptr first_error() const;
  long simulations_run() const;
  long simulations_from_journal() const;
  /// Rank 0 (this process) first, then every attached rank.
  std::vector<RankWork> ranks() const;

  /// The remote side, for mpi_farm.cpp. A rank's slots take queued tasks by affinity.
  struct Dispatch {
    std::uint64_t id = 0;
    std::string payload;
  };
  void set_local_host(const std::string& host);
  void attach_rank(int rank, const std::string& host, int jobs);
  std::optional<Dispatch> try_take(int rank);
  void complete(std::uint64_t id, int rank, const std::string& result);
  void fail(std::uint64_t id, const std::string& message);

 private:
  struct Pending {
    Task task;
    std::promise<std::string> promise;
  };
  void work();
  // Under the lock: index in queue_ of the task rank `rank` should run next, if any.
  std::optional<std::size_t> pick(int rank) const;
  std::optional<Dispatch> take_locked(int rank);
  void fail_locked(std::uint64_t id, std::exception_ptr error, std::unique_lock<std::mutex>& lock);

  TaskEvaluator evaluate_;
  Journal& journal_;
  Progress& progress_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::uint64_t> queue_;
  std::map<std::uint64_t, Pending> pending_;  // queued and running
  std::uint64_t next_id_ = 1;
  std::map<std::string, std::shared_future<std::string>> known_;
  // Affinity bookkeeping: which ranks hold a group, and the rank a member was first given to.
  std::map<std::string, std::set<int>> group_ranks_;
  std::map<Affinity, std::set<int>> member_ranks_;
  std::vector<RankWork> ranks_;
  bool stopping_ = false;
  bool cancelled_ = false;
  std::exception_ptr first_error_;
  long from_journal_ = 0;
  std::vector<std::thread> workers_;
};

}  // namespace cordem::calibrate
