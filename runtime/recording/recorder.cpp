#include "runtime/recording/recorder.hpp"

#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include "dynamics/model.hpp"
#include "runtime/plant/plant_model.hpp"
#include "runtime/recording/scene.hpp"
#include "runtime/run_error.hpp"

namespace dyson::runtime::recording {
namespace {

template <class T>
void put(std::byte* at, T value) {
  std::memcpy(at, &value, sizeof value);
}

// The floats of `values` at `at`; none for an empty vector, whose data() may be null (which
// memcpy must not be given, even for zero bytes: a plant without contact points).
void put_floats(std::byte* at, const std::vector<float>& values) {
  if (!values.empty()) std::memcpy(at, values.data(), sizeof(float) * values.size());
}

std::unique_ptr<SignalDrivenModel> display_model(const RecorderSettings& settings,
                                                 const Network& network,
                                                 const plant::PlantModel* plant) {
  if (settings.model_path.empty()) {
    if (!settings.joint_bindings.empty()) throw RunError("--record-joint needs --record-model");
    return nullptr;
  }
  if (plant != nullptr) {
    throw RunError(fmt::format(
        "--record-model: '{}' has a plant of its own, which the recording draws; --record-model "
        "is for plants written in DND",
        network.name()));
  }
  return std::make_unique<SignalDrivenModel>(settings.model_path, settings.joint_bindings, network);
}

FrameLayout layout_for(const plant::PlantModel* plant, const SignalDrivenModel* display,
                       std::size_t signals) {
  FrameLayout layout;
  if (display != nullptr) {
    layout.bodies = static_cast<std::size_t>(display->model().num_bodies());
    layout.positions = static_cast<std::size_t>(display->model().nq);
  } else if (const dynamics::Model* model =
                 plant != nullptr ? plant->rigid_body_model() : nullptr) {
    layout.bodies = static_cast<std::size_t>(model->num_bodies());
    layout.contacts = model->contact_points.size();
    layout.positions = static_cast<std::size_t>(model->nq);
  }
  layout.signals = signals;
  return layout;
}

std::string header_for(const RecorderSettings& settings, const Network& network,
                       const plant::PlantModel* plant, const SignalDrivenModel* display,
                       const FrameLayout& layout, std::string& warnings) {
  if (!(settings.rate > 0.0) || !std::isfinite(settings.rate)) {
    throw RunError("--record-rate must be a positive number of frames per second");
  }
  SceneInputs scene;
  scene.system = network.name();
  if (plant != nullptr) {
    scene.model = plant->rigid_body_model();
    scene.terrain = plant->terrain();
  }
  if (network.plant() != nullptr && network.plant()->urdf_path != nullptr) {
    scene.urdf_path = network.plant()->urdf_path;
  }
  if (display != nullptr) {
    scene.model = &display->model();
    scene.urdf_path = display->urdf_path();
    scene.with_contacts = false;  // drawn, not simulated: nothing touches the ground
  }
  scene.signals = settings.signals;
  scene.record_rate = settings.rate;
  scene.training = settings.training;
  return scene_header(scene, layout, warnings);
}

}  // namespace

std::vector<SignalInfo> system_signals(const Network& network) {
  std::vector<SignalInfo> own;
  for (const SignalInfo& s : network.signals()) {
    if (std::string_view(s.name).find('.') == std::string_view::npos) own.push_back(s);
  }
  return own;
}

Recorder::Recorder(const RecorderSettings& settings, const Network& network,
                   plant::PlantModel* plant, std::string& warnings)
    : display_(display_model(settings, network, plant)),
      layout_(layout_for(plant, display_.get(), settings.signals.size())),
      rate_(settings.rate),
      signals_(settings.signals.begin(), settings.signals.end()),
      plant_(layout_.bodies > 0 ? plant : nullptr),
      network_states_(network.num_states()),
      nq_(layout_.positions),
      path_(settings.path),
      header_(header_for(settings, network, plant, display_.get(), layout_, warnings)),
      resume_(settings.resume),
      record_(kRecordHeadBytes + layout_.frame_bytes()),
      bodies_(kFloatsPerBody * layout_.bodies),
      contacts_(kFloatsPerContact * layout_.contacts),
      display_q_(display_ ? layout_.positions : 0) {
  put(record_.data(), static_cast<std::uint32_t>(RecordTag::frame));
  put(record_.data() + 4, static_cast<std::uint32_t>(layout_.frame_bytes()));
}

void Recorder::open() {
  writer_.emplace(
      resume_ && iteration_ > 1
          ? RecordingWriter::continuing(path_, header_, static_cast<std::uint32_t>(iteration_ - 1))
          : RecordingWriter(path_, header_));
}

void Recorder::begin_iteration(std::int64_t iteration) {
  iteration_ = iteration;
  if (!writer_) open();
  next_frame_ = 0;
  last_time_ = -1.0;
}

void Recorder::record(double t, std::span<const double> x) {
  // Due at k / rate; the tolerance keeps a step that lands on the instant up to rounding.
  if (t * rate_ < static_cast<double>(next_frame_) - 1e-9) return;
  write_frame(t, x);
  next_frame_ = static_cast<std::int64_t>(std::floor(t * rate_ + 1e-9)) + 1;
}

void Recorder::end_iteration(double t, std::span<const double> x, IterationEnd end) {
  if (t != last_time_) write_frame(t, x);  // opens the file if no frame did yet
  std::byte record[kRecordHeadBytes + kIterationEndBytes] = {};
  put(record, static_cast<std::uint32_t>(RecordTag::iteration_end));
  put(record + 4, static_cast<std::uint32_t>(kIterationEndBytes));
  put(record + 8, static_cast<std::uint32_t>(iteration_));
  put(record + 12, static_cast<std::uint32_t>(end));
  put(record + 16, t);
  writer_->append(record);
}

void Recorder::write_frame(double t, std::span<const double> x) {
  if (!writer_) open();
  std::byte* frame = record_.data() + kRecordHeadBytes;
  put(frame + FrameLayout::time_offset, t);
  put(frame + FrameLayout::iteration_offset, static_cast<std::uint32_t>(iteration_));
  if (plant_ != nullptr) {
    const double* q = x.data() + network_states_;
    plant_->record_frame(q, q + nq_, bodies_.data(), contacts_.data());
    put_floats(frame + FrameLayout::poses_offset, bodies_);
    put_floats(frame + layout_.contacts_offset(), contacts_);
    std::byte* positions = frame + layout_.positions_offset();
    for (std::size_t i = 0; i < nq_; ++i) put(positions + 4 * i, static_cast<float>(q[i]));
  } else if (display_) {
    display_->pose(display_q_.data(), bodies_.data());
    put_floats(frame + FrameLayout::poses_offset, bodies_);
    std::byte* positions = frame + layout_.positions_offset();
    for (std::size_t i = 0; i < display_q_.size(); ++i) {
      put(positions + 4 * i, static_cast<float>(display_q_[i]));
    }
  }
  std::byte* values = frame + layout_.signals_offset();
  for (std::size_t k = 0; k < signals_.size(); ++k) {
    const SignalInfo& s = signals_[k];
    const double value = s.type == SignalType::real           ? *static_cast<const double*>(s.value)
                         : *static_cast<const bool*>(s.value) ? 1.0
                                                              : 0.0;
    put(values + 8 * k, value);
  }
  writer_->append(record_);
  last_time_ = t;
  ++frames_;
}

}  // namespace dyson::runtime::recording
