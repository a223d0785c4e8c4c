// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
// Task farm over MPI point-to-point messages; a build without MPI keeps only the launch check.
#include "calibrate/mpi_farm.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <unistd.h>

#if CORDEM_HAVE_MPI
#include <mpi.h>
#endif

namespace cordem::calibrate {

namespace {

// Processes a launcher says it started: Open MPI's mpirun, MPICH/PMI-2, and a SLURM job step
// (srun), whichever is set. 1 when none is.
long launched_processes() {
  long n = 1;
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    if (const char* v = std::getenv(name)) {
      long value = 0;
      const std::string s(v);
      const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
      if (ec == std::errc() && ptr == s.data() + s.size()) n = std::max(n, value);
    }
  }
  return n;
}

[[maybe_unused]] bool started_by_launcher() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"})
    if (std::getenv(name)) return true;
  return launched_processes() > 1;
}

// A rank above 0 proves several processes even where no variable gives their number (PMIx).
[[maybe_unused]] bool launched_as_several() {
  for (const char* name : {"PMIX_RANK", "PMI_RANK", "OMPI_COMM_WORLD_RANK", "SLURM_PROCID"})
    if (const char* v = std::getenv(name); v && std::string(v) != "0") return true;
  return launched_processes() > 1;
}

std::string local_host() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "unknown";
  return name;
}

int hardware_threads() { return static_cast<int>(std::max(1u, std::thread::hardware_concurrency())); }

}  // namespace

std::string pack_strings(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += fmt::format("{}\n{}", s.size(), s);
  return out;
}

std::vector<std::string> unpack_strings(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    std::size_t n = 0;
    const auto [ptr, ec] = std::from_chars(text.data() + pos, text.data() + std::min(nl, text.size()), n);
    if (nl == std::string::npos || ec != std::errc() || ptr != text.data() + nl || n > text.size() - nl - 1)
      throw std::runtime_error("malformed packed strings");
    out.push_back(text.substr(nl + 1, n));
    pos = nl + 1 + n;
  }
  return out;
}

#if CORDEM_HAVE_MPI

namespace {

// Messages are "<task id>\n<text>".
std::string with_id(std::uint64_t id, const std::string& text) { return fmt::format("{}\n{}", id, text); }

std::pair<std::uint64_t, std::string> split_id(const std::string& message) {
  const auto nl = message.find('\n');
  std::uint64_t id = 0;
  const auto [ptr, ec] = std::from_chars(message.data(), message.data() + std::min(nl, message.size()), id);
  if (nl == std::string::npos || ec != std::errc() || ptr != message.data() + nl)
    throw std::runtime_error("malformed task-farm message");
  return {id, message.substr(nl + 1)};
}

enum Tag : int { kTask = 1, kResult = 2, kFailure = 3, kStop = 4, kBye = 5 };

void send(const std::string& text, int to, Tag tag) {
  MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, to, tag, MPI_COMM_WORLD);
}

// A waiting message from `from` (or any rank), received; nothing when none is waiting.
struct Message {
  int source = 0;
  int tag = 0;
  std::string text;
};
std::optional<Message> receive_if_waiting(int from) {
  int waiting = 0;
  MPI_Status status;
  MPI_Iprobe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &waiting, &status);
  if (!waiting) return std::nullopt;
  int count = 0;
  MPI_Get_count(&status, MPI_CHAR, &count);
  Message m;
  m.source = status.MPI_SOURCE;
  m.tag = status.MPI_TAG;
  m.text.resize(static_cast<std::size_t>(count));
  MPI_Recv(m.text.data(), count, MPI_CHAR, m.source, m.tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

// How long a rank's message loop sleeps when nothing happened: short against any simulation,
// long enough that polling costs nothing measurable.
constexpr auto kPollInterval = std::chrono::milliseconds(1);

struct Hello {
  int jobs = 0;
  char host[MPI_MAX_PROCESSOR_NAME] = {};
};

}  // namespace

bool built_with_mpi() { return true; }

MpiSession::MpiSession(const std::string& command) : host_(local_host()) {
  default_jobs_ = hardware_threads();
  if (!started_by_launcher()) return;
  int provided = 0;
  // Serialized: rank 0's farm thread makes the calls while the main thread waits.
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided);
  initialised_ = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
  if (provided < MPI_THREAD_SERIALIZED) {
    if (rank_ == 0) fmt::print(stderr, "cordem {}: the MPI library does not support MPI_THREAD_SERIALIZED\n", command);
    abort(1);
  }
  if (launched_processes() > size_) {
    if (rank_ == 0)
      fmt::print(stderr,
                 "cordem {}: the launcher started {} processes but MPI connects only {}: each would run alone into "
                 "the same files (with srun, give --mpi=pmix or the MPI your cluster documents)\n",
                 command, launched_processes(), size_);
    abort(1);
  }
  MPI_Comm node;
  MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node);
  int on_node = 1;
  MPI_Comm_size(node, &on_node);
  MPI_Comm_free(&node);
  default_jobs_ = std::max(1, hardware_threads() / on_node);
  char name[MPI_MAX_PROCESSOR_NAME] = {};
  int length = 0;
  MPI_Get_processor_name(name, &length);
  host_.assign(name, static_cast<std::size_t>(length));
}

MpiSession::~MpiSession() {
  if (initialised_) MPI_Finalize();
}

std::string MpiSession::broadcast(const std::string& text) const {
  if (size_ == 1) return text;
  unsigned long long n = text.size();
  MPI_Bcast(&n, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  std::string out = rank_ == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
  MPI_Bcast(out.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD);
  return out;
}

void MpiSession::abort(int code) const {
  if (initialised_) MPI_Abort(MPI_COMM_WORLD, code);
  std::_Exit(code);
}

RemoteRanks::RemoteRanks(const MpiSession& session, Scheduler& scheduler)
    : session_(session), scheduler_(scheduler), free_slots_(static_cast<std::size_t>(session.size()), 0) {
  Hello mine;
  std::vector<Hello> all(static_cast<std::size_t>(session.size()));
  MPI_Gather(&mine, sizeof(Hello), MPI_BYTE, all.data(), sizeof(Hello), MPI_BYTE, 0, MPI_COMM_WORLD);
  scheduler_.set_local_host(session.host());
  for (int r = 1; r < session.size(); ++r) {
    const Hello& h = all[static_cast<std::size_t>(r)];
    scheduler_.attach_rank(r, std::string(h.host, strnlen(h.host, sizeof h.host)), h.jobs);
    free_slots_[static_cast<std::size_t>(r)] = h.jobs;
  }
  thread_ = std::thread([this] { loop(); });
}

RemoteRanks::~RemoteRanks() {
  stop_ = true;
  thread_.join();
}

void RemoteRanks::loop() {
  const int n = session_.size();
  while (!stop_) {
    bool active = false;
    while (auto m = receive_if_waiting(MPI_ANY_SOURCE)) {
      active = true;
      const auto [id, text] = split_id(m->text);
      if (m->tag == kResult) scheduler_.complete(id, m->source, text);
      else if (m->tag == kFailure) scheduler_.fail(id, fmt::format("rank {}: {}", m->source, text));
      ++free_slots_[static_cast<std::size_t>(m->source)];
    }
    for (int r = 1; r < n; ++r) {
      while (free_slots_[static_cast<std::size_t>(r)] > 0) {
        auto d = scheduler_.try_take(r);
        if (!d) break;
        send(with_id(d->id, d->payload), r, kTask);
        --free_slots_[static_cast<std::size_t>(r)];
        active = true;
      }
    }
    if (!active) std::this_thread::sleep_for(kPollInterval);
  }
  for (int r = 1; r < n; ++r) send("", r, kStop);
  // Late results are dropped: the campaign has every result it waited for, or has failed.
  for (int remaining = n - 1; remaining > 0;) {
    auto m = receive_if_waiting(MPI_ANY_SOURCE);
    if (!m) std::this_thread::sleep_for(kPollInterval);
    else if (m->tag == kBye) --remaining;
  }
}

void serve_tasks(const MpiSession& session, const TaskEvaluator& evaluate, int jobs) {
  Hello mine;
  mine.jobs = std::max(jobs, 1);
  const std::string host = session.host().substr(0, sizeof mine.host - 1);
  std::copy(host.begin(), host.end(), mine.host);
  MPI_Gather(&mine, sizeof(Hello), MPI_BYTE, nullptr, 0, MPI_BYTE, 0, MPI_COMM_WORLD);

  std::mutex mutex;
  std::condition_variable wake, sent;
  std::deque<std::pair<std::uint64_t, std::string>> inbox;
  std::deque<std::pair<Tag, std::string>> outbox;
  bool stopping = false;
  std::vector<std::thread> threads;
  for (int i = 0; i < mine.jobs; ++i) {
    threads.emplace_back([&] {
      for (;;) {
        std::pair<std::uint64_t, std::string> task;
        {
          std::unique_lock lock(mutex);
          wake.wait(lock, [&] { return stopping || !inbox.empty(); });
          if (stopping) return;
          task = std::move(inbox.front());
          inbox.pop_front();
        }
        std::pair<Tag, std::string> reply;
        try {
          reply = {kResult, with_id(task.first, evaluate(task.second))};
        } catch (const std::exception& e) {
          reply = {kFailure, with_id(task.first, e.what())};
        } catch (...) {
          reply = {kFailure, with_id(task.first, "unknown error")};
        }
        {
          const std::lock_guard lock(mutex);
          outbox.push_back(std::move(reply));
        }
        sent.notify_one();
      }
    });
  }
  for (bool stop = false; !stop;) {
    bool active = false;
    while (auto m = receive_if_waiting(0)) {
      active = true;
      if (m->tag == kStop) {
        stop = true;
        break;
      }
      {
        const std::lock_guard lock(mutex);
        inbox.push_back(split_id(m->text));
      }
      wake.notify_one();
    }
    std::deque<std::pair<Tag, std::string>> out;
    {
      std::unique_lock lock(mutex);
      if (!active && !stop) sent.wait_for(lock, kPollInterval, [&] { return !outbox.empty(); });
      out.swap(outbox);
    }
    if (!stop)
      for (const auto& [tag, text] : out) send(text, 0, tag);
  }
  {
    const std::lock_guard lock(mutex);
    stopping = true;
    inbox.clear();
  }
  wake.notify_all();
  for (auto& t : threads) t.join();
  send("", 0, kBye);
}

#else  // built without MPI

bool built_with_mpi() { return false; }

MpiSession::MpiSession(const std::string& command) : default_jobs_(hardware_threads()), host_(local_host()) {
  if (launched_as_several())
    throw std::runtime_error(fmt::format(
        "cordem {} was started by an MPI launcher ({} processes), but this cordem was built without MPI: every "
        "process would run the whole job into the same files. Rebuild with MPI (scripts/install-deps.sh installs "
        "Open MPI; CMake option CORDEM_MPI) or run a single process",
        command, launched_processes()));
}

MpiSession::~MpiSession() = default;

std::string MpiSession::broadcast(const std::string& text) const { return text; }

void MpiSession::abort(int code) const { std::_Exit(code); }

RemoteRanks::RemoteRanks(const MpiSession& session, Scheduler& scheduler) : session_(session), scheduler_(scheduler) {
  throw std::logic_error("RemoteRanks needs a build with MPI");
}

RemoteRanks::~RemoteRanks() = default;

void RemoteRanks::loop() {}

void serve_tasks(const MpiSession&, const TaskEvaluator&, int) {
  throw std::logic_error("serve_tasks needs a build with MPI");
}

#endif

}  // namespace cordem::calibrate
