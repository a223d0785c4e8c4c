// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Worker pool: a queue of simulations, futures keyed by journal key, affinity-aware hand-out to
// ranks, first-error cancellation.
#include "calibrate/scheduler.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace cordem::calibrate {

namespace {

std::exception_ptr cancelled_error() { return std::make_exception_ptr(std::runtime_error("campaign cancelled")); }

std::exception_ptr failure(const Task& task, const std::string& what) {
  return std::make_exception_ptr(std::runtime_error(fmt::format("simulation failed ({}): {}", task.label, what)));
}

}  // namespace

Scheduler::Scheduler(int jobs, TaskEvaluator evaluate, Journal& journal, Progress& progress)
    : evaluate_(std::move(evaluate)), journal_(journal), progress_(progress) {
  ranks_.push_back(RankWork{0, "", std::max(jobs, 1), 0});
  for (int i = 0; i < std::max(jobs, 1); ++i) workers_.emplace_back([this] { work(); });
}

Scheduler::~Scheduler() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : workers_) t.join();
}

std::vector<std::string> Scheduler::run(const std::vector<Task>& tasks) {
  std::vector<std::shared_future<std::string>> futures;
  futures.reserve(tasks.size());
  {
    const std::lock_guard lock(mutex_);
    for (const auto& t : tasks) {
      if (auto it = known_.find(t.key); it != known_.end()) {
        futures.push_back(it->second);
        continue;
      }
      if (auto text = journal_.find_text(t.key)) {
        std::promise<std::string> done;
        done.set_value(*text);
        futures.push_back(known_[t.key] = done.get_future().share());
        ++from_journal_;
        progress_.finished(true);
        continue;
      }
      const std::uint64_t id = next_id_++;
      Pending& p = pending_[id];
      p.task = t;
      futures.push_back(known_[t.key] = p.promise.get_future().share());
      if (cancelled_) {
        p.promise.set_exception(cancelled_error());
        pending_.erase(id);
      } else {
        queue_.push_back(id);
      }
    }
  }
  wake_.notify_all();
  std::vector<std::string> out;
  out.reserve(futures.size());
  for (auto& f : futures) out.push_back(f.get());
  return out;
}

void Scheduler::cancel() {
  std::vector<std::promise<std::string>> dropped;
  {
    const std::lock_guard lock(mutex_);
    cancelled_ = true;
    for (std::uint64_t id : queue_) {
      dropped.push_back(std::move(pending_.at(id).promise));
      pending_.erase(id);
    }
    queue_.clear();
  }
  for (auto& p : dropped) p.set_exception(cancelled_error());
}

std::exception_ptr Scheduler::first_error() const {
  const std::lock_guard lock(mutex_);
  return first_error_;
}

long Scheduler::simulations_run() const {
  const std::lock_guard lock(mutex_);
  long n = 0;
  for (const auto& r : ranks_) n += r.simulations_run;
  return n;
}

long Scheduler::simulations_from_journal() const {
  const std::lock_guard lock(mutex_);
  return from_journal_;
}

std::vector<RankWork> Scheduler::ranks() const {
  const std::lock_guard lock(mutex_);
  return ranks_;
}

void Scheduler::attach_rank(int rank, const std::string& host, int jobs) {
  const std::lock_guard lock(mutex_);
  if (rank != static_cast<int>(ranks_.size())) throw std::logic_error("ranks must attach in order 1, 2, ...");
  ranks_.push_back(RankWork{rank, host, jobs, 0});
}

void Scheduler::set_local_host(const std::string& host) {
  const std::lock_guard lock(mutex_);
  ranks_.front().host = host;
}

std::optional<std::size_t> Scheduler::pick(int rank) const {
  if (queue_.empty()) return std::nullopt;
  // One rank: plain first-in first-out, as the single-process campaign always did.
  if (ranks_.size() == 1) return 0;
  // Preference tiers (lower is better); the first task of the best tier, in queue order, wins.
  // 0: this rank already ran the member (approach cached); 1: a new member of a group this rank
  // holds (rig cached); 2: a new member of a group nobody holds yet; 3: a new member of a group
  // another rank holds (this rank repeats that rig solve rather than stay idle); 4: a member
  // another rank holds, of a group this rank holds (repeats only the approach). A member held
  // elsewhere of a group this rank does not hold is left for its holder: taking it over would
  // repeat a rig solve for one simulation.
  constexpr int kNone = 5;
  int best_tier = kNone;
  std::size_t best = 0;
  for (std::size_t i = 0; i < queue_.size() && best_tier > 0; ++i) {
    const Affinity& a = pending_.at(queue_[i]).task.affinity;
    const auto members = member_ranks_.find(a);
    const auto groups = group_ranks_.find(a.group);
    const bool member_here = members != member_ranks_.end() && members->second.contains(rank);
    const bool member_taken = members != member_ranks_.end() && !members->second.empty();
    const bool group_here = groups != group_ranks_.end() && groups->second.contains(rank);
    const bool group_taken = groups != group_ranks_.end() && !groups->second.empty();
    int tier = kNone;
    if (member_here) tier = 0;
    else if (!member_taken && group_here) tier = 1;
    else if (!member_taken && !group_taken) tier = 2;
    else if (!member_taken) tier = 3;
    else if (group_here) tier = 4;
    if (tier < best_tier) best_tier = tier, best = i;
  }
  if (best_tier == kNone) return std::nullopt;
  return best;
}

std::optional<Scheduler::Dispatch> Scheduler::take_locked(int rank) {
  const auto index = pick(rank);
  if (!index) return std::nullopt;
  const std::uint64_t id = queue_[*index];
  queue_.erase(queue_.begin() + static_cast<std::ptrdiff_t>(*index));
  const Task& t = pending_.at(id).task;
  group_ranks_[t.affinity.group].insert(rank);
  member_ranks_[t.affinity].insert(rank);
  return Dispatch{id, t.payload};
}

std::optional<Scheduler::Dispatch> Scheduler::try_take(int rank) {
  const std::lock_guard lock(mutex_);
  return take_locked(rank);
}

void Scheduler::complete(std::uint64_t id, int rank, const std::string& result) {
  std::unique_lock lock(mutex_);
  auto it = pending_.find(id);
  if (it == pending_.end()) return;  // failed meanwhile: its waiter already has the error
  Pending p = std::move(it->second);
  pending_.erase(it);
  lock.unlock();
  // The journal entry first: a kill right after still keeps this simulation.
  journal_.record_text(p.task.key, p.task.description, result);
  lock.lock();
  ++ranks_.at(static_cast<std::size_t>(rank)).simulations_run;
  lock.unlock();
  progress_.finished(false);
  // The same text a later run reads back from the journal.
  p.promise.set_value(p.task.description + result);
}

void Scheduler::fail_locked(std::uint64_t id, std::exception_ptr error, std::unique_lock<std::mutex>& lock) {
  auto it = pending_.find(id);
  if (it == pending_.end()) return;
  Pending p = std::move(it->second);
  pending_.erase(it);
  if (!first_error_) first_error_ = error;
  lock.unlock();
  p.promise.set_exception(error);
  cancel();
}

void Scheduler::fail(std::uint64_t id, const std::string& message) {
  std::unique_lock lock(mutex_);
  auto it = pending_.find(id);
  if (it == pending_.end()) return;
  fail_locked(id, failure(it->second.task, message), lock);
}

void Scheduler::work() {
  for (;;) {
    Dispatch d;
    {
      std::unique_lock lock(mutex_);
      std::optional<Dispatch> next;
      wake_.wait(lock, [&] { return (next = take_locked(0)).has_value() || stopping_; });
      if (!next) return;  // stopping and nothing for this rank
      d = std::move(*next);
    }
    // A take can make other queued tasks of the same group eligible for this rank's threads.
    wake_.notify_all();
    std::string result;
    try {
      result = evaluate_(d.payload);
    } catch (...) {
      std::string what = "unknown error";
      try {
        throw;
      } catch (const std::exception& e) {
        what = e.what();
      } catch (...) {
      }
      fail(d.id, what);
      continue;
    }
    complete(d.id, 0, result);
  }
}

}  // namespace cordem::calibrate
