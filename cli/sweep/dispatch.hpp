// Who runs which cell. Workers ask a CellSource for a cell, run it, and hand back its result, one
// cell at a time: runs that differ tenfold in length balance themselves (the MPI manager-worker
// pattern). In one process the source is a LocalQueue and the workers are threads; under mpirun
// (or srun) rank 0 keeps the queue and the sweep.csv, and serves the other ranks' workers over
// MPI: a request is answered by a cell number, a result is sent as its sweep.csv row.
#pragma once

#include <cstddef>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cli/sweep/results_file.hpp"

namespace dyson::cli::sweep {

class CellSource {
 public:
  virtual ~CellSource() = default;
  // A cell to run, or nullopt when none is left (or the sweep is stopping).
  virtual std::optional<std::size_t> next() = 0;
  // The cell's result; nullopt when its run was interrupted (it stays to be run).
  virtual void finished(std::size_t cell, const std::optional<CellResult>& result) = 0;
  // Stops handing out cells: something that every cell needs is broken.
  virtual void stop(const std::string& error) = 0;
};

// The cells still to run, in order; each result appended to the results file as it arrives.
class LocalQueue final : public CellSource {
 public:
  using ResultObserver = std::function<void(const CellResult&, std::size_t done)>;
  LocalQueue(std::vector<std::size_t> pending, ResultsFile& file, ResultObserver observer);

  std::optional<std::size_t> next() override;
  void finished(std::size_t cell, const std::optional<CellResult>& result) override;
  void stop(const std::string& error) override;

  // After the workers have stopped:
  const std::vector<CellResult>& results() const { return results_; }
  const std::vector<std::size_t>& interrupted() const { return interrupted_; }
  const std::string& error() const { return error_; }

 private:
  std::mutex mutex_;
  std::vector<std::size_t> pending_;
  std::size_t handed_out_ = 0;
  ResultsFile& file_;
  ResultObserver observer_;
  std::vector<CellResult> results_;
  std::vector<std::size_t> interrupted_;
  std::string error_;
};

// Runs a cell: its result, or nullopt when the run was interrupted. May throw (a broken disk):
// the source is then stopped with the message.
using CellWork = std::function<std::optional<CellResult>(std::size_t cell)>;

// `jobs` workers taking cells from `source` until it has none; returns when all have stopped.
void run_workers(std::size_t jobs, CellSource& source, const CellWork& work);

// MPI_Init on construction (when `launched_by_mpi()`), MPI_Finalize on destruction.
class MpiSession {
 public:
  // Whether this process was started by mpirun, mpiexec or srun (their environment variables).
  static bool launched_by_mpi();

  // `threaded`: whether workers on other threads than main will call MPI (serialized).
  MpiSession(int* argc, char*** argv, bool threaded);
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  int rank() const { return rank_; }
  int size() const { return size_; }
  bool threaded() const { return threaded_; }
  // Rank 0's `value`, on every rank.
  int broadcast(int value) const;

 private:
  int rank_ = 0;
  int size_ = 1;
  bool threaded_ = false;
};

// Rank 0: answers the other ranks' requests from `source` and passes their results to it,
// until every other rank has said it is done. Polls every millisecond (MPI's blocking calls spin
// a core, which belongs to the cells).
void serve_ranks(const MpiSession& session, CellSource& source, const ResultsLayout& layout);

// Every other rank: `jobs` workers whose cells come from rank 0 and whose results go to it.
void work_for_rank0(const MpiSession& session, std::size_t jobs, const CellWork& work,
                    const ResultsLayout& layout);

}  // namespace dyson::cli::sweep
