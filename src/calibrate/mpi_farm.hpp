// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// The MPI task farm (docs/cluster.md): rank 0 keeps the drivers and the journal and hands tasks
// to every rank; the other ranks evaluate them on their own threads and send the results back.
#pragma once

#include "calibrate/scheduler.hpp"

#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace cordem::calibrate {

/// True when this cordem was built with MPI (CMake option CORDEM_MPI).
bool built_with_mpi();

/// This process's place in an MPI job. A process no launcher started is rank 0 of 1 and never
/// initialises MPI, so a plain run stays what it always was. In a build without MPI, a launch as
/// several processes is refused: each copy would run the whole campaign into the same files.
class MpiSession {
 public:
  /// `command` names the subcommand in messages.
  explicit MpiSession(const std::string& command);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  /// Worker threads a rank runs when --jobs is not given: its node's cores shared among the
  /// ranks on that node.
  int default_jobs() const { return default_jobs_; }
  const std::string& host() const { return host_; }
  /// Rank 0's `text`, on every rank (collective).
  std::string broadcast(const std::string& text) const;
  /// Stops every rank at once (a worker that cannot serve leaves rank 0 waiting otherwise).
  [[noreturn]] void abort(int code) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  int default_jobs_ = 1;
  std::string host_;
  bool initialised_ = false;
};

/// Rank 0: while it lives, a thread hands the scheduler's queued tasks to the free slots of the
/// other ranks and completes them with what comes back. Its destructor tells every rank to stop
/// and waits until each has (their running simulations finish first).
class RemoteRanks {
 public:
  RemoteRanks(const MpiSession& session, Scheduler& scheduler);
  ~RemoteRanks();
  RemoteRanks(const RemoteRanks&) = delete;
  RemoteRanks& operator=(const RemoteRanks&) = delete;

 private:
  void loop();
  const MpiSession& session_;
  Scheduler& scheduler_;
  std::vector<int> free_slots_;  // by rank
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

/// Ranks above 0: evaluates tasks from rank 0 on `jobs` threads until rank 0 says stop.
void serve_tasks(const MpiSession& session, const TaskEvaluator& evaluate, int jobs);

/// Length-prefixed strings in one text (what rank 0 broadcasts to set the workers up), and back;
/// unpack throws std::runtime_error on a malformed text.
std::string pack_strings(const std::vector<std::string>& items);
std::vector<std::string> unpack_strings(const std::string& text);

}  // namespace cordem::calibrate
