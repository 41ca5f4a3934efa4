#include "cli/diff_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <map>
#include <optional>
#include <ostream>
#include <span>
#include <stdexcept>
#include <utility>

#include "cli/trace_compare/trace_table.hpp"
#include "cli/trace_compare/tube.hpp"

namespace dyson::cli {
namespace {

namespace tc = trace_compare;

// A user error of the command, already worded "...: error: ...".
class DiffError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The signals to compare: those named, which both files must have, or every one both have
// (in A's order); notes name the columns only one file has.
std::vector<std::string> compared_signals(const DiffCommandOptions& options,
                                          const tc::TraceTable& a, const tc::TraceTable& b,
                                          std::ostream& out) {
  for (const auto* table : {&a, &b}) {
    const auto* other = table == &a ? &b : &a;
    for (const auto& name : table->signal_names) {
      if (!other->signal(name)) {
        out << fmt::format("note: the column '{}' is only in {}\n", name, table->path);
      }
    }
  }
  if (!options.signals.empty()) {
    for (const auto& name : options.signals) {
      for (const auto* table : {&a, &b}) {
        if (!table->signal(name)) {
          throw DiffError(
              fmt::format("{}: error: no column '{}' (named by --signals)", table->path, name));
        }
      }
    }
    return options.signals;
  }
  std::vector<std::string> common;
  for (const auto& name : a.signal_names) {
    if (b.signal(name)) common.push_back(name);
  }
  if (common.empty()) {
    throw DiffError(
        fmt::format("dyson diff: error: {} and {} have no signal in common", a.path, b.path));
  }
  return common;
}

std::string instant(bool iterations, double iteration, double time) {
  return iterations ? fmt::format("iteration {:g}, t = {:.9g} s", iteration, time)
                    : fmt::format("t = {:.9g} s", time);
}

// A signal's tube checked over every iteration of B, each against A's iteration of the same
// number: the first failure in B's order, the largest distance and difference.
struct SignalResult {
  tc::TubeResult worst;               // max_* over all iterations; first_violation/nan: the first
  double violation_iteration = 0.0;   // where first_violation or nan is
  double distance_iteration = 0.0;    // where max_distance is
  double difference_iteration = 0.0;  // where max_difference is
};

SignalResult compare_signal(const std::string& name, const tc::TraceTable& a,
                            const tc::TraceTable& b, const tc::Tolerance& tolerance) {
  std::map<double, tc::IterationRows> reference_rows;
  for (const auto& rows : a.iterations()) reference_rows[rows.iteration] = rows;
  const auto& a_values = *a.signal(name);
  const auto& b_values = *b.signal(name);
  SignalResult result;
  for (const auto& rows : b.iterations()) {
    const auto found = reference_rows.find(rows.iteration);
    if (found == reference_rows.end()) {
      throw DiffError(
          fmt::format("{}: error: iteration {:g} is not in {}", b.path, rows.iteration, a.path));
    }
    const auto& ref = found->second;
    const auto span = [](const std::vector<double>& v, const tc::IterationRows& r) {
      return std::span<const double>(v).subspan(r.begin, r.end - r.begin);
    };
    tc::TubeResult one;
    try {
      one = tc::check_tube({span(a.time, ref), span(a_values, ref)},
                           {span(b.time, rows), span(b_values, rows)}, tolerance);
    } catch (const tc::TubeError& e) {
      throw DiffError(fmt::format(
          "{}: error: '{}'{}: {} (of {})", b.path, name,
          b.has_iteration ? fmt::format(", iteration {:g}", rows.iteration) : std::string(),
          e.what(), a.path));
    }
    auto& worst = result.worst;
    if (worst.inside() && !one.inside()) {
      worst.first_violation = one.first_violation;
      worst.nan = one.nan;
      result.violation_iteration = rows.iteration;
    }
    if (one.max_distance > worst.max_distance) {
      worst.max_distance = one.max_distance;
      worst.max_distance_time = one.max_distance_time;
      result.distance_iteration = rows.iteration;
    }
    if (one.max_difference > worst.max_difference) {
      worst.max_difference = one.max_difference;
      worst.max_difference_time = one.max_difference_time;
      result.difference_iteration = rows.iteration;
    }
    if (one.nan) break;  // the values after a NaN say nothing more
  }
  return result;
}

std::string report_line(const std::string& name, const SignalResult& r, bool iterations,
                        const tc::TraceTable& a, const tc::TraceTable& b) {
  const auto& w = r.worst;
  if (w.nan) {
    return fmt::format("{}: NaN at {} in {}", name,
                       instant(iterations, r.violation_iteration, w.nan->time),
                       w.nan->in_reference ? a.path : b.path);
  }
  if (const auto& v = w.first_violation) {
    return fmt::format(
        "{}: outside the tube at {} by {:.6g} (value {:.6g}, tube [{:.6g}, {:.6g}]); largest "
        "distance outside {:.6g} at {}",
        name, instant(iterations, r.violation_iteration, v->time), v->distance, v->value, v->lower,
        v->upper, w.max_distance, instant(iterations, r.distance_iteration, w.max_distance_time));
  }
  return fmt::format("{}: inside the tube; largest difference {:.6g} at {}", name, w.max_difference,
                     instant(iterations, r.difference_iteration, w.max_difference_time));
}

}  // namespace

CLI::App* add_diff_command(CLI::App& app, DiffCommandOptions& options) {
  auto* cmd = app.add_subcommand(
      "diff", "compare two traces (CSV): B must stay in a tube around A; exit 1 if not");
  cmd->add_option("A", options.reference, "the reference trace")->required();
  cmd->add_option("B", options.tested, "the trace compared with it")->required();
  cmd->add_option("--signals", options.signals,
                  "the signals to compare, comma-separated (default: every one both have)")
      ->delimiter(',');
  cmd->add_option("--abs", options.abs, "the tube's absolute value tolerance")
      ->capture_default_str();
  cmd->add_option("--rel", options.rel,
                  "the tube's value tolerance relative to |A's value| (0.01: 1%)")
      ->capture_default_str();
  cmd->add_option("--time", options.time, "the tube's half-width in time, in seconds")
      ->capture_default_str();
  return cmd;
}

int run_diff_command(const DiffCommandOptions& options, std::ostream& out, std::ostream& err) {
  try {
    const tc::Tolerance tolerance{options.abs, options.rel, options.time};
    for (const auto& [flag, value] :
         {std::pair{"--abs", options.abs}, std::pair{"--rel", options.rel},
          std::pair{"--time", options.time}}) {
      if (!std::isfinite(value) || value < 0.0) {
        throw DiffError(fmt::format(
            "dyson diff: error: {} must be a finite number, not negative (not {})", flag, value));
      }
    }
    const auto a = tc::read_trace_table(options.reference);
    const auto b = tc::read_trace_table(options.tested);
    if (a.has_iteration != b.has_iteration) {
      const auto& with = a.has_iteration ? a : b;
      const auto& without = a.has_iteration ? b : a;
      throw DiffError(fmt::format(
          "dyson diff: error: {} is a training run's trace (an `iteration` column) but {} is not",
          with.path, without.path));
    }
    if (a.time.empty()) throw DiffError(a.path + ": error: the reference trace has no rows");
    const auto names = compared_signals(options, a, b, out);
    // Checked first, so that an error leaves no half report.
    std::vector<SignalResult> results;
    for (const auto& name : names) results.push_back(compare_signal(name, a, b, tolerance));
    bool all_inside = true;
    for (std::size_t i = 0; i < names.size(); ++i) {
      out << report_line(names[i], results[i], a.has_iteration, a, b) << "\n";
      all_inside &= results[i].worst.inside();
    }
    return all_inside ? 0 : 1;
  } catch (const DiffError& e) {
    err << e.what() << "\n";
  } catch (const tc::TraceTableError& e) {
    err << e.what() << "\n";
  }
  return 2;
}

}  // namespace dyson::cli
