#include "cli/sweep/dispatch.hpp"

#include <mpi.h>

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <thread>

namespace dyson::cli::sweep {
namespace {

// Message tags: a worker's request for a cell (answered by kCell), a worker's result or
// interrupted cell (not answered), and a rank's last message.
constexpr int kRequest = 1;
constexpr int kCell = 2;
constexpr int kResult = 3;
constexpr int kDone = 4;
constexpr auto kPollInterval = std::chrono::milliseconds(1);

void check(int status, const char* call) {
  if (status != MPI_SUCCESS) throw std::runtime_error(fmt::format("{} failed ({})", call, status));
}

void send(const std::string& text, int rank, int tag) {
  check(MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, rank, tag, MPI_COMM_WORLD),
        "MPI_Send");
}

// The next message from `source` with `tag` (any, when MPI_ANY_*), without spinning: probes,
// sleeping between probes, with `lock` (if any) held only while probing and receiving.
std::string receive(int source, int tag, MPI_Status& status, std::mutex* lock) {
  while (true) {
    {
      std::unique_lock<std::mutex> held;
      if (lock != nullptr) held = std::unique_lock<std::mutex>(*lock);
      int arrived = 0;
      check(MPI_Iprobe(source, tag, MPI_COMM_WORLD, &arrived, &status), "MPI_Iprobe");
      if (arrived) {
        int count = 0;
        check(MPI_Get_count(&status, MPI_CHAR, &count), "MPI_Get_count");
        std::string text(static_cast<std::size_t>(count), '\0');
        check(MPI_Recv(text.data(), count, MPI_CHAR, status.MPI_SOURCE, status.MPI_TAG,
                       MPI_COMM_WORLD, &status),
              "MPI_Recv");
        return text;
      }
    }
    std::this_thread::sleep_for(kPollInterval);
  }
}

// A worker's view of rank 0's queue, from another rank.
class RemoteSource final : public CellSource {
 public:
  RemoteSource(bool threaded, const ResultsLayout& layout)
      : lock_(threaded ? &mutex_ : nullptr), layout_(layout) {}

  std::optional<std::size_t> next() override {
    MPI_Status status;
    {
      std::unique_lock<std::mutex> held;
      if (lock_ != nullptr) held = std::unique_lock<std::mutex>(*lock_);
      send("", 0, kRequest);
    }
    // Any worker may take any answer: each asked once and gets one.
    const std::string answer = receive(0, kCell, status, lock_);
    const std::size_t cell = std::stoull(answer);
    return cell == 0 ? std::nullopt : std::optional<std::size_t>(cell);
  }

  void finished(std::size_t cell, const std::optional<CellResult>& result) override {
    const std::string text = result ? "R" + layout_.row(*result) : fmt::format("I{}", cell);
    std::unique_lock<std::mutex> held;
    if (lock_ != nullptr) held = std::unique_lock<std::mutex>(*lock_);
    send(text, 0, kResult);
  }

  void stop(const std::string& error) override {
    std::unique_lock<std::mutex> held;
    if (lock_ != nullptr) held = std::unique_lock<std::mutex>(*lock_);
    send("E" + error, 0, kResult);
  }

 private:
  std::mutex mutex_;
  std::mutex* lock_;
  const ResultsLayout& layout_;
};

}  // namespace

LocalQueue::LocalQueue(std::vector<std::size_t> pending, ResultsFile& file, ResultObserver observer)
    : pending_(std::move(pending)), file_(file), observer_(std::move(observer)) {}

std::optional<std::size_t> LocalQueue::next() {
  const std::lock_guard<std::mutex> held(mutex_);
  if (!error_.empty() || handed_out_ == pending_.size()) return std::nullopt;
  return pending_[handed_out_++];
}

void LocalQueue::finished(std::size_t cell, const std::optional<CellResult>& result) {
  const std::lock_guard<std::mutex> held(mutex_);
  if (!result) {
    interrupted_.push_back(cell);
    return;
  }
  try {
    file_.append(*result);
  } catch (const ResultsError& e) {
    if (error_.empty()) error_ = e.what();
    interrupted_.push_back(cell);  // its row is not on disk: it stays to be run
    return;
  }
  results_.push_back(*result);
  if (observer_) observer_(*result, results_.size());
}

void LocalQueue::stop(const std::string& error) {
  const std::lock_guard<std::mutex> held(mutex_);
  if (error_.empty()) error_ = error;
}

void run_workers(std::size_t jobs, CellSource& source, const CellWork& work) {
  const auto worker = [&] {
    while (const auto cell = source.next()) {
      std::optional<CellResult> result;
      try {
        result = work(*cell);
      } catch (const std::exception& e) {
        source.finished(*cell, std::nullopt);
        source.stop(fmt::format("cell {}: {}", *cell, e.what()));
        return;
      }
      source.finished(*cell, result);
    }
  };
  if (jobs <= 1) {
    worker();
    return;
  }
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < jobs; ++i) threads.emplace_back(worker);
  for (std::thread& thread : threads) thread.join();
}

bool MpiSession::launched_by_mpi() {
  for (const char* variable : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"}) {
    if (std::getenv(variable) != nullptr) return true;
  }
  return false;
}

MpiSession::MpiSession(int* argc, char*** argv, bool threaded) {
  int provided = 0;
  const int wanted = threaded ? MPI_THREAD_SERIALIZED : MPI_THREAD_FUNNELED;
  check(MPI_Init_thread(argc, argv, wanted, &provided), "MPI_Init_thread");
  threaded_ = threaded && provided >= MPI_THREAD_SERIALIZED;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  MPI_Finalize();
}

int MpiSession::broadcast(int value) const {
  check(MPI_Bcast(&value, 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return value;
}

void serve_ranks(const MpiSession& session, CellSource& source, const ResultsLayout& layout) {
  int done = 0;
  while (done < session.size() - 1) {
    MPI_Status status;
    const std::string text = receive(MPI_ANY_SOURCE, MPI_ANY_TAG, status, nullptr);
    if (status.MPI_TAG == kRequest) {
      const auto cell = source.next();
      send(std::to_string(cell.value_or(0)), status.MPI_SOURCE, kCell);
    } else if (status.MPI_TAG == kResult && !text.empty() && text[0] == 'R') {
      CellResult result;
      try {
        result = layout.parse_row(std::string_view(text).substr(1, text.size() - 2));
      } catch (const ResultsError& e) {
        source.stop(fmt::format("rank {} sent a result that is not a row: {}", status.MPI_SOURCE,
                                e.what()));
        continue;
      }
      source.finished(result.cell, result);
    } else if (status.MPI_TAG == kResult && !text.empty() && text[0] == 'I') {
      source.finished(std::stoull(text.substr(1)), std::nullopt);
    } else if (status.MPI_TAG == kResult && !text.empty() && text[0] == 'E') {
      source.stop(fmt::format("rank {}: {}", status.MPI_SOURCE, text.substr(1)));
    } else if (status.MPI_TAG == kDone) {
      ++done;
    }
  }
}

void work_for_rank0(const MpiSession& session, std::size_t jobs, const CellWork& work,
                    const ResultsLayout& layout) {
  RemoteSource source(session.threaded(), layout);
  run_workers(session.threaded() ? jobs : 1, source, work);
  send("", 0, kDone);
}

}  // namespace dyson::cli::sweep
