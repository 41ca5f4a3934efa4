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
#include <string>

#include <CLI/CLI.hpp>

namespace dyson::cli {

struct DynamicsCommandOptions {
  std::string model_file;
  std::string state_file;  // empty: neutral q, zero v and tau
  bool contacts = false;
};

// Registers the `dynamics` subcommand on `app`, writing its arguments into `options`; returns it
// so that main() can test ->parsed() and call run_dynamics_command().
CLI::App* add_dynamics_command(CLI::App& app, DynamicsCommandOptions& options);

// Runs the command: JSON on `out`, diagnostics on `err`. Returns the exit status (0 or 1).
int run_dynamics_command(const DynamicsCommandOptions& options, std::ostream& out,
                         std::ostream& err);

}  // namespace dyson::cli
