// Takes a run's frames at a rate of simulated time and appends them to a recording
// (docs/recording.md): the simulator tells it the state after every step, and it keeps the first
// step at or after each multiple of 1 / rate, with that step's exact time, plus every
// iteration's first and last instant (the fall itself). The frame buffer is sized once: the
// per-step path allocates nothing.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "runtime/network.hpp"
#include "runtime/recording/format.hpp"
#include "runtime/recording/signal_driven_model.hpp"
#include "runtime/recording/writer.hpp"
#include "runtime/simulation/simulator.hpp"

namespace dyson::runtime::plant {
class PlantModel;
}

namespace dyson::runtime::recording {

struct RecorderSettings {
  std::string path;
  double rate = 60.0;  // frames per simulated second
  bool training = false;
  std::span<const SignalInfo> signals;  // recorded with every frame
  // For a network without a plant: a URDF to draw, posed by "JOINT=SIGNAL" bindings
  // (signal_driven_model.hpp). Empty: none.
  std::string model_path;
  std::span<const std::string> joint_bindings;
  // A resumed run: an existing recording of the same run is continued after the iterations the
  // checkpoint holds (RecordingWriter::continuing), not overwritten.
  bool resume = false;
};

// What a recording stores by default: the system's own signals, not those inside its instances
// (the biped has thousands).
std::vector<SignalInfo> system_signals(const Network& network);

class Recorder final : public simulation::StateRecorder {
 public:
  // Builds the header; the file is written from the first begin_iteration() (when a resumed
  // run's first iteration is known). `plant` may be null (a network without one: frames carry only
  // time and signals, unless settings.model_path gives a model to draw). Mesh files that cannot
  // be embedded are reported in `warnings`. Throws RunError for a model path with a plant.
  Recorder(const RecorderSettings& settings, const Network& network, plant::PlantModel* plant,
           std::string& warnings);

  // The next frame is the iteration's t = 0.
  void begin_iteration(std::int64_t iteration);
  // StateRecorder: a frame if one is due at t (x = [network states | q | v]).
  void record(double t, std::span<const double> x) override;
  // The iteration's last instant (if not just recorded) and its end record.
  void end_iteration(double t, std::span<const double> x, IterationEnd end);
  // Syncs and closes the file.
  void close() {
    if (writer_) writer_->close();
  }

  const std::string& path() const { return path_; }
  std::int64_t frames() const { return frames_; }
  const FrameLayout& layout() const { return layout_; }

 private:
  void open();
  void write_frame(double t, std::span<const double> x);

  std::unique_ptr<SignalDrivenModel> display_;  // null unless settings.model_path
  FrameLayout layout_;
  double rate_;
  std::vector<SignalInfo> signals_;
  plant::PlantModel* plant_;
  std::size_t network_states_ = 0;
  std::size_t nq_ = 0;
  std::string path_;
  std::string header_;
  bool resume_ = false;
  std::optional<RecordingWriter> writer_;  // from the first begin_iteration()
  std::vector<std::byte> record_;          // record head + frame payload
  std::vector<float> bodies_, contacts_;
  std::vector<double> display_q_;
  std::int64_t iteration_ = 1;
  std::int64_t next_frame_ = 0;  // the index k of the next frame instant k / rate
  double last_time_ = -1.0;      // of the last frame written in this iteration
  std::int64_t frames_ = 0;
};

}  // namespace dyson::runtime::recording
