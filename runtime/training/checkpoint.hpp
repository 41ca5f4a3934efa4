// Checkpoints of a training run: the learners' configurations and weights and where the run
// stands, so that a run can be continued (--resume) or a trained controller replayed (--load).
//
// Format (version 2), all integers and doubles little-endian:
//   "DYSONCKP"                      8 bytes, the magic
//   u32 format version              2
//   u32 network name length, then the name's bytes (no terminator)
//   u64 iterations completed        the training progress (TrainingProgress)
//   u64 time-limit iterations in a row
//   f64 best iteration duration     seconds
//   u32 learner count
//   per learner: u32 name length, the name's bytes, u64 weight count,
//                u32 setting count, per setting (Learner::configuration(), in its order):
//                u32 length + bytes of its name, u32 length + bytes of its value
//   per learner, in the same order: its weights as f64, bit-exact
//   u64 FNV-1a 64 of every byte before it
// Version 1 is the same without the settings (no u32 setting count and no settings).
//
// Written atomically: FILE.partial is written, fsync'd and renamed over FILE (and the directory
// fsync'd), so a crash or a full disk leaves the previous checkpoint, never half a new one. A
// file that is not a checkpoint, truncated, corrupt (checksum), of a future format version, or
// for another network or other learners (names, order, configuration, sizes) is refused with a
// RunError naming the file and what is wrong (for a configuration, the learner and its first
// setting that differs: "learner 'f1': n_a is 20 in the checkpoint, 16 in this network"); the
// network's weights are then left untouched. Version 1 files (before configurations were
// recorded) still load, checked for names and sizes only, with a warning: save them again to
// record the configuration (docs/fox.md, "Checkpoints").
#pragma once

#include <cstdint>
#include <string>

#include "runtime/network.hpp"

namespace dyson::runtime::training {

inline constexpr std::uint32_t checkpoint_format_version = 2;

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
// network's learners. Returns the progress recorded in it. A version 1 checkpoint sets
// `*warning` (if not null) to what could not be checked. With `weights_only` (--load: the
// weights, not the run, are taken over), learners that differ only in learning settings
// (LearnerSetting::learning) load too, and `*warning` lists the differences; otherwise (--resume)
// every setting must match. Otherwise `*warning` is left empty.
TrainingProgress load_checkpoint(const std::string& path, Network& network,
                                 std::string* warning = nullptr, bool weights_only = false);

}  // namespace dyson::runtime::training
