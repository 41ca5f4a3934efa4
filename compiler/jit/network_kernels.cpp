#include "compiler/jit/network_kernels.hpp"

#include "compiler/diagnostics.hpp"
#include "compiler/jit/llvm_expression.hpp"

#include <llvm/IR/IRBuilder.h>

#include <functional>
#include <string_view>
#include <unordered_map>

namespace dyson::compiler::jit {

namespace {

using ir::Type;

// The kernel's arguments (kernel_abi.hpp), in order.
enum Arg { kReals, kBools, kCrossing, kTime, kStates, kQ, kV, kTau, kMeasurements, kOut, kContext };
constexpr unsigned kNumArgs = kContext + 1;

// A long kernel is cut into parts of this many statements, each a function of its own that
// the kernel calls in order: LLVM's optimiser, like g++'s, slows down more than linearly on one
// function of tens of thousands of statements.
constexpr int kPartStatements = 512;

// What every kernel's ABI name (network_kernels.hpp) starts with.
constexpr std::string_view kAbiPrefix = "dyson_kernel_";

// One module of the kernels, with its own context, so that shards compile on threads of their
// own (jit_engine.hpp).
struct Shard {
  explicit Shard(int k)
      : context(std::make_unique<llvm::LLVMContext>()),
        module(std::make_unique<llvm::Module>("dyson_network_" + std::to_string(k), *context)),
        builder(*context) {
    // Typed pointers (LLVM 14): doubles, bools as bytes, ints, and the opaque context.
    std::vector<llvm::Type*> args(kNumArgs, llvm::Type::getDoublePtrTy(*context));
    args[kBools] = builder.getInt8PtrTy();
    args[kCrossing] = llvm::Type::getInt32PtrTy(*context);
    args[kTime] = builder.getDoubleTy();
    args[kContext] = builder.getInt8PtrTy();
    kernel_type = llvm::FunctionType::get(builder.getInt32Ty(), args, false);
  }
  std::unique_ptr<llvm::LLVMContext> context;
  std::unique_ptr<llvm::Module> module;
  llvm::IRBuilder<> builder;
  llvm::FunctionType* kernel_type = nullptr;
};

class KernelWriter {
 public:
  KernelWriter(const ir::Network& network, const NetworkLayout& layout, int shards)
      : network_(network), layout_(layout) {
    for (int k = 0; k < std::max(shards, 1); ++k) shards_.push_back(std::make_unique<Shard>(k));
    for (std::size_t k = 0; k < network.crossings.size(); ++k) {
      crossing_index_.emplace(network.crossings[k].comparison.get(), static_cast<int>(k));
      for (const auto& copy : network.crossings[k].copies) {
        crossing_index_.emplace(copy.get(), static_cast<int>(k));
      }
    }
  }

  NetworkKernels run() {
    bind();
    initial_state();
    initial_plant_state();
    evaluate();
    derivatives();
    zero_crossings();
    time_rates();
    fox_settings();
    reset();
    update();
    NetworkKernels result;
    result.nodes = nodes_;
    for (auto& shard : shards_) {
      for (const auto& f : *shard->module) {
        if (!f.isDeclaration()) result.functions.push_back(f.getName().str());
      }
      if (shard->module->empty()) continue;
      result.modules.push_back({std::move(shard->context), std::move(shard->module)});
    }
    return result;
  }

 private:
  // --- Kernels and their parts -----------------------------------------------------------------

  llvm::Function* function(Shard& shard, const std::string& name) {
    auto* f = llvm::Function::Create(shard.kernel_type, llvm::Function::ExternalLinkage, name,
                                     *shard.module);
    // The arrays are distinct objects, so the optimiser may keep values in registers across
    // stores to the others; the runtime never passes overlapping arrays.
    for (unsigned k = 0; k < kNumArgs; ++k) {
      if (k != kTime) f->addParamAttr(k, llvm::Attribute::NoAlias);
    }
    f->addFnAttr(llvm::Attribute::NoUnwind);
    // Unwind tables all the same (call frame information, no code): with them a debugger walks
    // the stack through a kernel's frame to its caller (gdb's backtraces ended there).
    f->setHasUWTable();
    return f;
  }

  // A kernel is defined under the name a profiler or debugger shows, the network's and then
  // the kernel's ("Hopper.evaluate", its parts "Hopper.evaluate.part3": docs/jit.md), and
  // exported under its ABI name too (an alias, which the JIT keeps out of the code:
  // jit_engine.hpp's add()).
  void begin(const char* abi_name) {
    const std::string_view abi(abi_name);
    if (!abi.starts_with(kAbiPrefix)) throw InternalError("JIT: a kernel name without its prefix");
    kernel_name_ = abi_name;
    display_name_ = network_.name + "." + std::string(abi.substr(kAbiPrefix.size()));
    parts_.clear();
    part_ = nullptr;
    statements_ = 0;
  }

  // Before each statement: the current part, or a new one when it is full. Parts go to the
  // shards in turn.
  void statement() {
    if (part_ && statements_ < kPartStatements) {
      ++statements_;
      return;
    }
    if (part_) builder_->CreateRet(builder_->getInt32(0));
    Shard& shard = *shards_[next_shard_];
    next_shard_ = (next_shard_ + 1) % shards_.size();
    use(shard);
    part_ = function(shard, display_name_ + ".part" + std::to_string(parts_.size()));
    parts_.push_back(part_->getName().str());
    builder_->SetInsertPoint(llvm::BasicBlock::Create(*context_, "entry", part_));
    statements_ = 1;
  }

  void use(Shard& shard) {
    context_ = shard.context.get();
    module_ = shard.module.get();
    builder_ = &shard.builder;
  }

  // Closes the kernel: a kernel of one part is that part; else it calls its parts in order. It
  // returns `result` (a bool slot) or 0.
  void end(int result_slot = -1) {
    const auto result = [&] {
      if (result_slot < 0) return static_cast<llvm::Value*>(builder_->getInt32(0));
      return builder_->CreateZExt(
          builder_->CreateLoad(builder_->getInt8Ty(), bool_address(result_slot)),
          builder_->getInt32Ty());
    };
    if (parts_.size() == 1) {
      builder_->CreateRet(result());
      part_->setName(display_name_);
      export_kernel(part_);
      part_ = nullptr;
      return;
    }
    if (part_) builder_->CreateRet(builder_->getInt32(0));
    Shard& first = *shards_.front();
    use(first);
    llvm::Function* kernel = function(first, display_name_);
    builder_->SetInsertPoint(llvm::BasicBlock::Create(*context_, "entry", kernel));
    std::vector<llvm::Value*> args;
    for (auto& a : kernel->args()) args.push_back(&a);
    for (const std::string& name : parts_) {
      // A part is called once; in another shard it is only declared here.
      auto callee = module_->getOrInsertFunction(name, first.kernel_type);
      builder_->CreateCall(callee, args);
    }
    builder_->CreateRet(result());
    export_kernel(kernel);
    part_ = nullptr;
  }

  // The ABI name, which jit_network looks up, for `kernel`.
  void export_kernel(llvm::Function* kernel) {
    llvm::GlobalAlias::create(llvm::GlobalValue::ExternalLinkage, kernel_name_, kernel);
  }

  llvm::Value* arg(Arg k) { return builder_->GetInsertBlock()->getParent()->getArg(k); }

  // --- Values ------------------------------------------------------------------------------------

  llvm::Value* real_address(Arg array, int index) {
    return builder_->CreateConstGEP1_64(builder_->getDoubleTy(), arg(array),
                                        static_cast<std::uint64_t>(index));
  }
  llvm::Value* bool_address(int index) {
    return builder_->CreateConstGEP1_64(builder_->getInt8Ty(), arg(kBools),
                                        static_cast<std::uint64_t>(index));
  }
  llvm::Value* load_real(Arg array, int index) {
    return builder_->CreateLoad(builder_->getDoubleTy(), real_address(array, index));
  }
  llvm::Value* load_bool(int index) {
    // A bool holds 0 or 1, as C++ stores it.
    return builder_->CreateTrunc(builder_->CreateLoad(builder_->getInt8Ty(), bool_address(index)),
                                 builder_->getInt1Ty());
  }
  void store_real(Arg array, int index, llvm::Value* value) {
    builder_->CreateStore(as_double(value), real_address(array, index));
  }
  void store_bool(int index, llvm::Value* value) {
    builder_->CreateStore(builder_->CreateZExt(as_bool(value), builder_->getInt8Ty()),
                          bool_address(index));
  }
  llvm::Value* load(const Slot& s) {
    return s.boolean ? load_bool(s.index) : load_real(kReals, s.index);
  }
  void store(const Slot& s, llvm::Value* value) {
    if (s.boolean) {
      store_bool(s.index, value);
    } else {
      store_real(kReals, s.index, value);
    }
  }
  llvm::Value* zero() { return llvm::ConstantFP::get(builder_->getDoubleTy(), 0.0); }
  llvm::Value* as_double(llvm::Value* v) {
    return v->getType()->isIntegerTy(1) ? builder_->CreateUIToFP(v, builder_->getDoubleTy()) : v;
  }
  // C++'s conversion of a double to bool: x != 0 (NaN is true).
  llvm::Value* as_bool(llvm::Value* v) {
    return v->getType()->isIntegerTy(1) ? v : builder_->CreateFCmpUNE(v, zero());
  }

  // `e` at the insertion point. A fresh LlvmExpression per statement: a statement reads the
  // slots as the statements before it left them, as the C++ reads its fields.
  llvm::Value* value(const ir::Expr& e) {
    LlvmExpression expression(
        *builder_, *module_, [this](const ir::Expr& ref) { return reference(ref); },
        [this](const ir::Expr& comparison, llvm::Value* computed) {
          return crossing(comparison, computed);
        });
    llvm::Value* v = expression.emit(e);
    nodes_ += expression.size();
    return v;
  }

  llvm::Value* reference(const ir::Expr& e) {
    const ir::Ref& r = e.ref;
    const auto at = [](const std::vector<Slot>& slots, int i) {
      return slots.at(static_cast<std::size_t>(i));
    };
    switch (r.kind) {
      case ir::RefKind::parameter: return load(at(layout_.parameters, r.index));
      case ir::RefKind::signal: return load(at(layout_.signals, r.index));
      case ir::RefKind::discrete: return load(at(layout_.discrete, r.index));
      case ir::RefKind::state: return load_real(kStates, r.index);
      case ir::RefKind::time: return arg(kTime);
      case ir::RefKind::started: return load_bool(layout_.started);
      case ir::RefKind::sensor: {
        if (!network_.plant) throw InternalError("JIT: a sensor read without a plant");
        switch (static_cast<ir::SensorQuantity>(r.port)) {
          case ir::SensorQuantity::position: return load_real(kQ, r.index);
          case ir::SensorQuantity::velocity: return load_real(kV, r.index);
          case ir::SensorQuantity::measured: {
            llvm::Value* v = load_real(kMeasurements, r.index);
            const auto& m = network_.plant->measurements.at(static_cast<std::size_t>(r.index));
            return m.type == Type::boolean ? as_bool(v) : v;
          }
        }
        throw InternalError("JIT: an unknown sensor quantity");
      }
      case ir::RefKind::instance_output: break;
    }
    throw InternalError("JIT: an unelaborated reference");
  }

  // dyson::runtime::crossing(crossing_[k], value): forced == 0 ? value : forced > 0.
  llvm::Value* crossing(const ir::Expr& comparison, llvm::Value* computed) {
    const auto found = crossing_index_.find(&comparison);
    if (found == crossing_index_.end()) return computed;
    llvm::Value* forced = builder_->CreateLoad(
        builder_->getInt32Ty(),
        builder_->CreateConstGEP1_64(builder_->getInt32Ty(), arg(kCrossing),
                                     static_cast<std::uint64_t>(found->second)));
    return builder_->CreateSelect(builder_->CreateICmpEQ(forced, builder_->getInt32(0)), computed,
                                  builder_->CreateICmpSGT(forced, builder_->getInt32(0)));
  }

  // if (condition) { body }, within the current statement.
  void if_then(llvm::Value* condition, const std::function<void()>& body) {
    llvm::Function* f = builder_->GetInsertBlock()->getParent();
    auto* then = llvm::BasicBlock::Create(*context_, "then", f);
    auto* done = llvm::BasicBlock::Create(*context_, "done", f);
    builder_->CreateCondBr(as_bool(condition), then, done);
    builder_->SetInsertPoint(then);
    body();
    builder_->CreateBr(done);
    builder_->SetInsertPoint(done);
  }

  llvm::Value* call(const char* name, llvm::Type* result, const std::vector<llvm::Value*>& args) {
    std::vector<llvm::Type*> types;
    for (auto* a : args) types.push_back(a->getType());
    auto callee = module_->getOrInsertFunction(name, llvm::FunctionType::get(result, types, false));
    return builder_->CreateCall(callee, args);
  }

  llvm::Value* int32(int v) { return builder_->getInt32(static_cast<std::uint32_t>(v)); }
  llvm::Value* real_pointer(Arg array, int index) { return real_address(array, index); }

  // --- The kernels, as codegen/cpp_emitter writes them ------------------------------------------

  void bind() {
    begin(kernel::bind);
    for (std::size_t i = 0; i < network_.parameters.size(); ++i) {
      const auto& p = network_.parameters[i];
      statement();
      llvm::Value* fallback = p.default_value ? as_double(value(*p.default_value)) : zero();
      llvm::Value* bound = call("dyson_jit_parameter", builder_->getDoubleTy(),
                                {arg(kContext), int32(static_cast<int>(i)), fallback});
      store(layout_.parameters[i], bound);
    }
    end();
  }

  void initial_state() {
    begin(kernel::initial_state);
    for (std::size_t i = 0; i < network_.states.size(); ++i) {
      statement();
      store_real(kStates, static_cast<int>(i), value(*network_.states[i].initial));
    }
    end();
  }

  void initial_plant_state() {
    begin(kernel::initial_plant_state);
    if (network_.plant) {
      for (std::size_t j = 0; j < network_.plant->joints.size(); ++j) {
        const auto& joint = network_.plant->joints[j];
        const auto& slots = network_.plant_initial.at(j);
        const auto parameter = [&](int slot) {
          return as_double(load(layout_.parameters.at(static_cast<std::size_t>(slot))));
        };
        switch (joint.kind) {
          case ir::JointKind::revolute:
          case ir::JointKind::prismatic:
            statement();
            store_real(kQ, joint.q_index, parameter(slots.at(0)));
            store_real(kV, joint.v_index, parameter(slots.at(1)));
            break;
          case ir::JointKind::floating: {
            statement();
            std::vector<llvm::Value*> args;
            for (int slot : slots) args.push_back(parameter(slot));
            args.push_back(real_pointer(kQ, joint.q_index));
            args.push_back(real_pointer(kV, joint.v_index));
            call("dyson_jit_floating_base_state", builder_->getVoidTy(), args);
            break;
          }
          case ir::JointKind::spherical: break;  // identity, at rest (the neutral q)
        }
      }
    }
    end();
  }

  void evaluate() {
    begin(kernel::evaluate);
    for (int i : network_.evaluation_order) {
      const auto& sig = network_.signals.at(static_cast<std::size_t>(i));
      if (!sig.definition) throw InternalError("signal '" + sig.name + "' has no definition");
      statement();
      store(layout_.signals[static_cast<std::size_t>(i)], value(*sig.definition));
    }
    for (const auto& a : network_.actuators) {
      statement();
      store_real(kTau, a.coordinate, value(*a.value));
    }
    end();
  }

  void derivatives() {
    begin(kernel::derivatives);
    for (std::size_t i = 0; i < network_.states.size(); ++i) {
      statement();
      store_real(kOut, static_cast<int>(i), value(*network_.states[i].derivative));
    }
    end();
  }

  // lhs - rhs of each crossing comparison.
  void zero_crossings() {
    begin(kernel::zero_crossings);
    for (std::size_t k = 0; k < network_.crossings.size(); ++k) {
      const ir::Expr& e = *network_.crossings[k].comparison;
      const auto g = ir::binary(ir::Op::subtract, e.operands[0], e.operands[1], e.location);
      statement();
      store_real(kOut, static_cast<int>(k), value(*g));
    }
    end();
  }

  void time_rates() {
    begin(kernel::time_rates);
    for (std::size_t k = 0; k < network_.crossings.size(); ++k) {
      const auto& c = network_.crossings[k];
      statement();
      store_real(kOut, static_cast<int>(k), c.time_rate ? value(*c.time_rate) : zero());
    }
    end();
  }

  void fox_settings() {
    begin(kernel::fox_settings);
    int k = 0;
    for (const auto& f : network_.foxes) {
      statement();
      for (const auto& in : f.inputs) {
        store_real(kOut, k++, value(*in.min));
        store_real(kOut, k++, value(*in.max));
        store_real(kOut, k++, value(*in.resolution));
      }
      for (const auto& setting : f.settings) store_real(kOut, k++, value(*setting.second));
    }
    end();
  }

  void reset() {
    begin(kernel::reset);
    statement();
    store_bool(layout_.started, builder_->getFalse());
    for (std::size_t i = 0; i < network_.discrete_states.size(); ++i) {
      statement();
      store(layout_.discrete[i], value(*network_.discrete_states[i].initial));
    }
    end();
  }

  // A FOX unit recalls its output at this boundary's inputs; under a sample rate only at ticks.
  void fox_output(const ir::FlatDiscreteState& d, std::size_t i) {
    const auto& f = network_.foxes.at(static_cast<std::size_t>(d.fox));
    const int next = layout_.next[i];
    const auto recall = [&] {
      const int first = layout_.fox_inputs[static_cast<std::size_t>(d.fox)];
      for (std::size_t k = 0; k < f.inputs.size(); ++k) {
        store_real(kReals, first + static_cast<int>(k), value(*f.inputs[k].value));
      }
      llvm::Value* sample = f.hold ? as_bool(value(*f.hold)) : builder_->getTrue();
      store_real(kReals, next,
                 call("dyson_jit_fox_output", builder_->getDoubleTy(),
                      {arg(kContext), int32(d.fox), real_pointer(kReals, first),
                       builder_->CreateZExt(sample, builder_->getInt32Ty())}));
    };
    if (d.when) {
      store_real(kReals, next, load(layout_.discrete[i]));
      if_then(value(*d.when), recall);
    } else {
      recall();
    }
  }

  // Discrete blocks step together (every next value from this boundary's signals before any is
  // stored); integrator resets and limits; FOX units learn on the control grid.
  void update() {
    begin(kernel::update);
    statement();
    store_bool(layout_.changed, builder_->CreateNot(load_bool(layout_.started)));
    for (std::size_t i = 0; i < network_.discrete_states.size(); ++i) {
      const auto& d = network_.discrete_states[i];
      statement();
      if (d.fox >= 0) {
        fox_output(d, i);
        continue;
      }
      llvm::Value* next = value(*d.next);
      if (d.when) {
        llvm::Value* held = load(layout_.discrete[i]);
        // C++'s `when ? next : held`: a bool if both are, else a double.
        if (!(next->getType()->isIntegerTy(1) && held->getType()->isIntegerTy(1))) {
          next = as_double(next);
          held = as_double(held);
        }
        next = builder_->CreateSelect(as_bool(value(*d.when)), next, held);
      }
      store_real(kReals, layout_.next[i], next);
    }
    for (std::size_t j = 0; j < layout_.reset_states.size(); ++j) {
      const auto& st = network_.states[static_cast<std::size_t>(layout_.reset_states[j])];
      statement();
      store_bool(layout_.reset_flag[j], value(*st.reset));
      if_then(load_bool(layout_.reset_flag[j]),
              [&] { store_real(kReals, layout_.reset_to[j], value(*st.reset_to)); });
    }
    for (std::size_t k = 0; k < network_.foxes.size(); ++k) {
      const auto& f = network_.foxes[k];
      statement();
      llvm::Value* learns = load_bool(layout_.periodic);
      if (f.tick) learns = builder_->CreateAnd(learns, as_bool(value(*f.tick)));
      if_then(learns, [&] {
        call("dyson_jit_fox_learn", builder_->getVoidTy(),
             {arg(kContext), int32(static_cast<int>(k)), as_double(value(*f.error)),
              builder_->CreateZExt(as_bool(value(*f.gate)), builder_->getInt32Ty())});
      });
    }
    const auto mark_changed = [&](llvm::Value* c) {
      store_bool(layout_.changed, builder_->CreateOr(load_bool(layout_.changed), c));
    };
    for (std::size_t i = 0; i < network_.discrete_states.size(); ++i) {
      const auto& d = network_.discrete_states[i];
      const Slot& slot = layout_.discrete[i];
      statement();
      llvm::Value* next = load_real(kReals, layout_.next[i]);
      llvm::Value* v = d.type == Type::boolean ? as_bool(next) : next;
      if (d.read_by_solver) {
        llvm::Value* old = load(slot);
        mark_changed(slot.boolean ? builder_->CreateICmpNE(v, old)
                                  : builder_->CreateFCmpUNE(v, old));
      }
      store(slot, v);
    }
    for (std::size_t j = 0; j < layout_.reset_states.size(); ++j) {
      statement();
      if_then(load_bool(layout_.reset_flag[j]), [&] {
        store_real(kStates, layout_.reset_states[j], load_real(kReals, layout_.reset_to[j]));
        store_bool(layout_.changed, builder_->getTrue());
      });
    }
    for (std::size_t i = 0; i < network_.states.size(); ++i) {
      const auto& st = network_.states[i];
      const int x = static_cast<int>(i);
      const auto limit = [&](const ir::ExprPtr& bound, bool lower) {
        if (!bound) return;
        statement();
        llvm::Value* v = as_double(value(*bound));
        llvm::Value* now = load_real(kStates, x);
        if_then(lower ? builder_->CreateFCmpOLT(now, v) : builder_->CreateFCmpOGT(now, v), [&] {
          store_real(kStates, x, v);
          store_bool(layout_.changed, builder_->getTrue());
        });
      };
      limit(st.lower, true);
      limit(st.upper, false);
    }
    statement();
    store_bool(layout_.started, builder_->getTrue());
    end(layout_.changed);
  }

  const ir::Network& network_;
  const NetworkLayout& layout_;
  std::vector<std::unique_ptr<Shard>> shards_;
  std::size_t next_shard_ = 0;
  // The shard being written to.
  llvm::LLVMContext* context_ = nullptr;
  llvm::Module* module_ = nullptr;
  llvm::IRBuilder<>* builder_ = nullptr;
  std::unordered_map<const ir::Expr*, int> crossing_index_;
  std::string kernel_name_;         // being written: its ABI name (kernel::...)
  std::string display_name_;        // and the name it is defined under
  llvm::Function* part_ = nullptr;  // its part being written
  std::vector<std::string> parts_;  // of the kernel, in order
  int statements_ = 0;              // in the part
  std::size_t nodes_ = 0;           // expression nodes emitted
};

}  // namespace

NetworkKernels network_kernels(const ir::Network& network, const NetworkLayout& layout,
                               int shards) {
  return KernelWriter(network, layout, shards).run();
}

}  // namespace dyson::compiler::jit
