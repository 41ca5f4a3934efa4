#include "compiler/jit/jit_network.hpp"

#include "compiler/diagnostics.hpp"
#include "compiler/jit/jit_engine.hpp"
#include "compiler/jit/kernel_abi.hpp"
#include "compiler/jit/network_kernels.hpp"
#include "compiler/jit/network_layout.hpp"
#include "runtime/fox/fox_settings.hpp"

#include <algorithm>
#include <cstdlib>
#include <deque>
#include <string>
#include <thread>
#include <vector>

namespace dyson::compiler::jit {

namespace {

using runtime::PlantIO;

// What reset() needs to build a FOX unit as the generated code does (cpp_emitter's
// fox_construction): its settings in the order the fox_settings kernel writes their values.
struct FoxDescription {
  std::string name;
  std::size_t num_inputs = 0;
  std::vector<runtime::fox::FoxSetting> settings;
  double period = 0;  // > 0: under a module sample rate
  bool hold = false;
};

// The size (expression nodes) up to which a network is compiled with LLVM's full optimisation;
// a larger one is compiled quickly (jit_engine.hpp's quick compile), so that its first
// step comes soon (docs/jit.md has the figures). The hopper has about 1,000 nodes, the biped
// 2,600, the 2,200-block chain 11,000, the 22,000-block one 108,000.
constexpr std::size_t kOptimisedNodes = 20000;

// Modules per compile thread: smaller modules balance the threads and hold less memory at once
// (the 22,000-block chain: 1.24 s and 227 MB with one module per thread, 1.06 s and 171 MB with
// four).
constexpr int kShardsPerThread = 4;

// One compile thread per core, up to 8.
int compile_threads() {
  return static_cast<int>(std::clamp(std::thread::hardware_concurrency(), 1u, 8u));
}

class JitNetwork final : public runtime::Network {
 public:
  JitNetwork(const ir::Network& network, const JitNetworkOptions& options)
      : name_(network.name),
        layout_(network),
        reals_(std::make_unique<double[]>(static_cast<std::size_t>(layout_.num_reals))),
        bools_(std::make_unique<bool[]>(static_cast<std::size_t>(layout_.num_bools))),
        crossing_(network.crossings.size(), 0) {
    describe(network);
    JitEngine::set_subject("system '" + network.name + "' (" + network.location.line_string() +
                           ")");
    // A test's way to see what a user sees when the JIT refuses a network (docs/jit.md).
    if (std::getenv("DYSON_JIT_FAULT") != nullptr) {
      throw JitError("JIT: refused on purpose ($DYSON_JIT_FAULT is set)");
    }
    const int threads = options.threads < 0 ? compile_threads() : options.threads;
    NetworkKernels kernels =
        network_kernels(network, layout_, std::max(threads, 1) * kShardsPerThread);
    JitSettings settings;
    settings.threads = threads;
    settings.optimised = kernels.nodes <= kOptimisedNodes;
    settings.cache_directory = options.cache_directory;
    engine_ = std::make_unique<JitEngine>(settings);
    for (const Callback& c : kernel_callbacks()) engine_->define(c.name, c.address);
    for (auto& m : kernels.modules) engine_->add(std::move(m.module), std::move(m.context));
    std::vector<std::string> wanted{
        kernel::bind,       kernel::initial_state, kernel::initial_plant_state,
        kernel::evaluate,   kernel::derivatives,   kernel::zero_crossings,
        kernel::time_rates, kernel::fox_settings,  kernel::reset,
        kernel::update};
    wanted.insert(wanted.end(), kernels.functions.begin(), kernels.functions.end());
    const auto addresses = engine_->lookup(wanted);
    Kernel** kernels_in_order[] = {
        &bind_,           &initial_state_, &initial_plant_state_, &evaluate_, &derivatives_,
        &zero_crossings_, &time_rates_,    &fox_settings_,        &reset_,    &update_};
    for (std::size_t k = 0; k < std::size(kernels_in_order); ++k) {
      *kernels_in_order[k] = reinterpret_cast<Kernel*>(addresses[k]);
    }
  }

  const char* name() const override { return name_.c_str(); }

  void bind_parameters(runtime::ParameterSource& source) override {
    KernelContext context;
    context.source = &source;
    context.parameters = bindings_.data();
    run(bind_, 0, nullptr, {}, nullptr, context);
  }

  std::size_t num_states() const override { return state_names_.size(); }
  void initial_state(double* x) const override {
    KernelContext context;
    run(initial_state_, 0, x, {}, nullptr, context);
  }
  std::span<const char* const> state_names() const override { return state_names_; }

  const runtime::PlantDescription* plant() const override { return has_plant_ ? &plant_ : nullptr; }
  void initial_plant_state(double* q, double* v) const override {
    PlantIO io;
    io.q = q;
    io.v = v;
    KernelContext context;
    run(initial_plant_state_, 0, nullptr, io, nullptr, context);
  }

  void evaluate(double t, const double* x, PlantIO& io) override {
    last_t_ = t;
    last_x_ = x;
    last_io_ = io;
    KernelContext context;
    run(evaluate_, t, const_cast<double*>(x), io, nullptr, context);
  }
  void derivatives(double* dxdt) const override {
    KernelContext context;
    run(derivatives_, last_t_, const_cast<double*>(last_x_), last_io_, dxdt, context);
  }

  void reset() override {
    if (!has_discrete_time_) return;
    build_fox_units();
    KernelContext context;
    run(reset_, 0, nullptr, {}, nullptr, context);
  }
  void set_control_period(double dt) override { control_period_ = dt; }
  bool update(double t, double* x, bool periodic) override {
    if (!has_discrete_time_) return false;
    bools_[static_cast<std::size_t>(layout_.periodic)] = periodic;
    KernelContext context;
    context.units = unit_pointers_.data();
    return run(update_, t, x, {}, nullptr, context) != 0;
  }

  std::span<const runtime::SignalInfo> signals() const override { return signals_; }

  std::size_t num_zero_crossings() const override { return crossing_.size(); }
  void zero_crossings(double* g) const override {
    KernelContext context;
    run(zero_crossings_, last_t_, const_cast<double*>(last_x_), last_io_, g, context);
  }
  void set_crossing_directions(const int* directions) override {
    for (std::size_t k = 0; k < crossing_.size(); ++k) {
      crossing_[k] = directions != nullptr ? rising_[k] * directions[k] : 0;
    }
  }
  std::size_t num_time_events() const override { return num_time_events_; }
  void crossing_time_rates(double* rates) const override {
    if (num_time_events_ == 0) return;
    KernelContext context;
    run(time_rates_, last_t_, const_cast<double*>(last_x_), last_io_, rates, context);
  }

  std::span<runtime::Learner* const> learners() override { return learners_; }

 private:
  // Calls a kernel on this network's arrays; rethrows what a callback caught.
  std::int32_t run(Kernel* kernel, double t, double* x, const PlantIO& io, double* out,
                   KernelContext& context) const {
    const std::int32_t result = kernel(reals_.get(), bools_.get(), crossing_.data(), t, x, io.q,
                                       io.v, io.tau, io.measurements, out, &context);
    if (context.error) std::rethrow_exception(context.error);
    return result;
  }

  // The names, tables and descriptions the runtime reads, copied out of the IR.
  void describe(const ir::Network& network) {
    for (const auto& p : network.parameters) {
      bindings_.push_back({text(p.name), p.type == ir::Type::integer});
    }
    for (const auto& s : network.states) state_names_.push_back(text(s.name));
    for (std::size_t i = 0; i < network.signals.size(); ++i) {
      const auto& sig = network.signals[i];
      const Slot& slot = layout_.signals[i];
      const void* address =
          slot.boolean ? static_cast<const void*>(&bools_[static_cast<std::size_t>(slot.index)])
                       : static_cast<const void*>(&reals_[static_cast<std::size_t>(slot.index)]);
      signals_.push_back({text(sig.name),
                          slot.boolean ? runtime::SignalType::boolean : runtime::SignalType::real,
                          address, text(sig.location.line_string())});
    }
    for (const auto& c : network.crossings) {
      rising_.push_back(ir::rising_direction(c));
      if (c.time_rate) ++num_time_events_;
    }
    has_discrete_time_ = ir::has_discrete_time(network);
    for (const auto& f : network.foxes) {
      FoxDescription d{f.name, f.inputs.size(), {}, f.period, f.hold != nullptr};
      for (const auto& [key, value] : f.settings) {
        const auto setting = runtime::fox::find_fox_setting(key);
        if (!setting) throw InternalError("JIT: FOX unit '" + f.name + "' has no setting " + key);
        d.settings.push_back(*setting);
      }
      foxes_.push_back(std::move(d));
    }
    units_.resize(foxes_.size());
    unit_pointers_.resize(foxes_.size(), nullptr);
    learners_.resize(foxes_.size(), nullptr);
    if (network.plant) describe_plant(*network.plant);
  }

  void describe_plant(const ir::Plant& p) {
    has_plant_ = true;
    for (const auto& m : p.measurements)
      measurements_.push_back({text(m.target), text(m.quantity)});
    plant_ = {text(p.name),
              text(p.model_display_path),
              text(p.model_text),
              static_cast<std::size_t>(p.num_positions),
              static_cast<std::size_t>(p.num_velocities),
              measurements_.empty() ? nullptr : measurements_.data(),
              measurements_.size(),
              p.terrain_text.empty() ? nullptr : text(p.terrain_display_path),
              p.terrain_text.empty() ? nullptr : text(p.terrain_text)};
  }

  // A copy that lives as long as the network (a deque does not move its elements).
  const char* text(const std::string& s) {
    texts_.push_back(s);
    return texts_.back().c_str();
  }

  // At the first reset, as the generated reset() does: the control period is known then. The
  // fox_settings kernel writes each unit's input ranges (min, max, resolution per input), then
  // its settings' values; fox_config() takes them from there.
  void build_fox_units() {
    if (foxes_.empty() || units_.front()) return;
    std::size_t total = 0;
    for (const auto& f : foxes_) total += 3 * f.num_inputs + f.settings.size();
    std::vector<double> values(total);
    KernelContext context;
    run(fox_settings_, 0, nullptr, {}, values.data(), context);
    std::size_t next = 0;
    for (std::size_t i = 0; i < foxes_.size(); ++i) {
      const FoxDescription& f = foxes_[i];
      std::vector<runtime::fox::FoxInputSetting> inputs;
      for (std::size_t k = 0; k < f.num_inputs; ++k, next += 3) {
        inputs.push_back({values[next], values[next + 1], values[next + 2]});
      }
      std::vector<runtime::fox::FoxSettingValue> settings;
      for (const runtime::fox::FoxSetting setting : f.settings) {
        settings.emplace_back(setting, values[next++]);
      }
      const double dt = f.period > 0 ? f.period : control_period_;
      units_[i] = runtime::fox::make_fox_unit(
          f.name, runtime::fox::fox_config(f.name, inputs, settings, dt, f.hold));
      unit_pointers_[i] = units_[i].get();
      learners_[i] = units_[i].get();
    }
  }

  std::string name_;
  NetworkLayout layout_;
  std::unique_ptr<double[]> reals_;
  std::unique_ptr<bool[]> bools_;
  std::vector<std::int32_t> crossing_;  // forced comparison values (0: as computed)
  std::vector<int> rising_;             // per crossing: +1 for > and >=, -1 for < and <=
  std::size_t num_time_events_ = 0;
  bool has_discrete_time_ = false;

  std::deque<std::string> texts_;  // every name the tables below point into
  std::vector<ParameterBinding> bindings_;
  std::vector<const char*> state_names_;
  std::vector<runtime::SignalInfo> signals_;
  bool has_plant_ = false;
  std::vector<runtime::plant::MeasurementRequest> measurements_;
  runtime::PlantDescription plant_{};

  std::vector<FoxDescription> foxes_;
  std::vector<std::unique_ptr<runtime::fox::FoxUnit>> units_;
  std::vector<runtime::fox::FoxUnit*> unit_pointers_;
  std::vector<runtime::Learner*> learners_;
  double control_period_ = 0;

  double last_t_ = 0;
  const double* last_x_ = nullptr;
  PlantIO last_io_;

  std::unique_ptr<JitEngine> engine_;  // owns the kernels' code
  Kernel* bind_ = nullptr;
  Kernel* initial_state_ = nullptr;
  Kernel* initial_plant_state_ = nullptr;
  Kernel* evaluate_ = nullptr;
  Kernel* derivatives_ = nullptr;
  Kernel* zero_crossings_ = nullptr;
  Kernel* time_rates_ = nullptr;
  Kernel* fox_settings_ = nullptr;
  Kernel* reset_ = nullptr;
  Kernel* update_ = nullptr;
};

}  // namespace

std::unique_ptr<runtime::Network> make_jit_network(const ir::Network& network,
                                                   const JitNetworkOptions& options) {
  return std::make_unique<JitNetwork>(network, options);
}

}  // namespace dyson::compiler::jit
