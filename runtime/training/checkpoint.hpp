// Checkpoints of a training run: the learners' weights and where the run stands, so that a run
// can be continued (--resume) or a trained controller replayed (--load).
//
// Format (version 1), all integers and doubles little-endian:
//   "DYSONCKP"                      8 bytes, the magic
//   u32 format version              1
//   u32 network name length, then the name's bytes (no terminator)
//   u64 iterations completed        the training progress (TrainingProgress)
//   u64 time-limit iterations in a row
//   f64 best iteration duration     seconds
//   u32 learner count
//   per learner: u32 name length, the name's bytes, u64 weight count
//   per learner, in the same order: its weights as f64, bit-exact
//   u64 FNV-1a 64 of every byte before it
//
// Written atomically: FILE.partial is written, fsync'd and renamed over FILE (and the directory
// fsync'd), so a crash or a full disk leaves the previous checkpoint, never half a new one. A
// file that is not a checkpoint, truncated, corrupt (checksum), of a future format version, or
// for another network or other learners (names, order, sizes) is refused with a RunError naming
// the file and what is wrong; the network's weights are then left untouched.
#pragma once

#include <cstdint>
#include <string>

#include "runtime/network.hpp"

namespace dyson::runtime::training {

inline constexpr std::uint32_t checkpoint_format_version = 1;

// Where a training run stands after its last completed iteration.
struct TrainingProgress {
  std::uint64_t iterations_completed = 0;
  std::uint64_t unfailed_streak = 0;  // consecutive iterations, up to the last, that did not fail
  double best_duration = 0.0;         // the longest iteration so far, simulated seconds

  bool operator==(const TrainingProgress&) const = default;
};

// Saves the weights of `network.learners()` and `progress` to `path`. Throws RunError (with the
// path and the system's reason) if it cannot; `path` then still holds what it held before.
void save_checkpoint(const std::string& path, Network& network, const TrainingProgress& progress);

// Checks `path` against `network` and, only if everything matches, copies the weights into the
// network's learners. Returns the progress recorded in it.
TrainingProgress load_checkpoint(const std::string& path, Network& network);

}  // namespace dyson::runtime::training
