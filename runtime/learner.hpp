// The seam between a network's learning blocks (FOX units) and the runtime's training runs and
// checkpoints: a learner has a name, a configuration, a flat array of learned weights that
// checkpoints save and load, and per-iteration state (eligibilities, held outputs) that a new
// iteration clears.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace dyson::runtime {

// One setting of a learner's configuration, both as DND writes them ("n_a", "20"; "input 1",
// "in [-1, 1] / 100"). A checkpoint records them and loads only into a learner whose settings
// are the same, text for text (numbers in their shortest round-trip form, so equal text is
// equal value). A `learning` setting says how the learner learns (its rates, eligibility,
// gates), not what its weights mean: `--load` of weights into a learner that learns differently
// (a user lowering a learning rate) is allowed with a warning; `--resume`, which continues the
// very same run, still refuses it.
struct LearnerSetting {
  std::string name;
  std::string value;
  bool learning = false;
  bool operator==(const LearnerSetting&) const = default;
};

class Learner {
 public:
  virtual ~Learner() = default;
  // The DND name of the block ("f1", "leg.k1"): checkpoints match weights by it.
  virtual const char* name() const = 0;
  // Everything that gives the weights their meaning (for a FOX unit: the inputs and their
  // quantisation, n_a, n_w, the seed, the eligibility and learning settings), in a fixed order.
  virtual std::vector<LearnerSetting> configuration() const = 0;
  // The learned weights, saved and loaded as they are; their size is fixed once built.
  virtual std::span<double> weights() = 0;
  // A new training iteration: the plant and controller start again, the weights stay.
  virtual void begin_iteration() = 0;
  // Learning on or off (off: the unit only recalls, as for the ablation of a trained controller).
  virtual void set_learning(bool enabled) = 0;
};

}  // namespace dyson::runtime
