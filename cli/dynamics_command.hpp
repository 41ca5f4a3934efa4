// `dyson dynamics MODEL.urdf [--state STATE.json] [--contacts]`: a user's check of a robot model.
// Loads the URDF (with Dyson's extension), reads a state {"q": [...], "v": [...], "tau": [...]}
// (any key may be missing: q defaults to the neutral configuration, v and tau to zeros), and
// prints JSON with the model's joints and the accelerations qdd:
//  * without --contacts, qdd = ABA(q, v, tau): tau alone, no joint limits, friction or contact;
//  * with --contacts, qdd is the simulator's: tau plus the joint limit and friction efforts and
//    the contact forces of the model's contact points on the default terrain (the ground plane
//    z = 0, table 7.1), with every point inside the ground treated as freshly touched (its anchor
//    at its surface projection). The contact forces are printed per point.
// Errors (unreadable files, a bad model, malformed JSON, wrong sizes) print "...: error: ..." on
// standard error and return 1.
#pragma once

#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "dynamics/model.hpp"

namespace dyson::cli {

// A user error of the command, already worded "file[:line:col]: error: message".
class DynamicsCommandError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DynamicsCommandOptions {
  std::string model_file;
  std::string state_file;  // empty: neutral q, zero v and tau
  bool contacts = false;
};

// Registers the `dynamics` subcommand on `app`, writing its arguments into `options`; returns it
// so that main() can test ->parsed() and call run_dynamics_command().
CLI::App* add_dynamics_command(CLI::App& app, DynamicsCommandOptions& options);

// The JSON the command prints for a loaded `model` at the state `state_text` read from
// `state_file` (empty: no state file, neutral at rest; the text is then unused). Throws
// DynamicsCommandError for a bad state. run_dynamics_command() is this after loading the files;
// the fuzz target (tests/fuzz/dynamics_state_fuzz.cpp) calls it with a model loaded once.
std::string dynamics_report(const dynamics::Model& model, const std::string& state_file,
                            std::string_view state_text, bool contacts);

// Runs the command: JSON on `out`, diagnostics on `err`. Returns the exit status (0 or 1).
int run_dynamics_command(const DynamicsCommandOptions& options, std::ostream& out,
                         std::ostream& err);

}  // namespace dyson::cli
