#include "cli/dynamics_command.hpp"

#include <nlohmann/json.hpp>

#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "dynamics/aba.hpp"
#include "dynamics/configuration.hpp"
#include "dynamics/contact.hpp"
#include "dynamics/data.hpp"
#include "dynamics/json_position.hpp"
#include "dynamics/model_error.hpp"
#include "dynamics/step.hpp"
#include "dynamics/terrain.hpp"
#include "dynamics/urdf_loader.hpp"

namespace dyson::cli {
namespace {

using json = nlohmann::ordered_json;
namespace dyn = dyson::dynamics;

using CommandError = DynamicsCommandError;

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError(path + ": error: cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// state[key] as a vector of `size` numbers, or `fallback` when the key is absent.
Eigen::VectorXd read_vector(const json& state, const char* key, Eigen::Index size,
                            const char* size_name, const Eigen::VectorXd& fallback,
                            const std::string& file, const dyn::Model& model) {
  if (!state.contains(key)) return fallback;
  const json& value = state.at(key);
  if (!value.is_array())
    throw CommandError(file + ": error: '" + key + "' must be an array of numbers");
  if (static_cast<Eigen::Index>(value.size()) != size)
    throw CommandError(file + ": error: '" + key + "' has " + std::to_string(value.size()) +
                       " entries, but model '" + model.name + "' has " + size_name + " = " +
                       std::to_string(size));
  Eigen::VectorXd vector(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    const json& entry = value[static_cast<std::size_t>(i)];
    if (!entry.is_number())
      throw CommandError(file + ": error: '" + key + "'[" + std::to_string(i) +
                         "] is not a number");
    vector[i] = entry.get<double>();
  }
  return vector;
}

struct State {
  Eigen::VectorXd q, v, tau;
};

State read_state(const std::string& file, std::string_view text, const dyn::Model& model) {
  State s{dyn::neutral_configuration(model), Eigen::VectorXd::Zero(model.nv),
          Eigen::VectorXd::Zero(model.nv)};
  if (file.empty()) return s;
  json state;
  try {
    state = json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 3: ...":
    // keep the part after the position.
    std::string what = e.what();
    const auto colon = what.find(": ", what.find("parse error"));
    throw CommandError(file + ":" + dyn::json_line_col(text, e.byte) + ": error: malformed JSON" +
                       (colon == std::string::npos ? "" : what.substr(colon)));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double's range ("1e400"): the parser reports no position for it.
    // e.what() is "[json.exception.out_of_range.406] number overflow parsing '1e400'".
    const std::string what = e.what();
    const auto bracket = what.find("] ");
    throw CommandError(file + ": error: malformed JSON: " +
                       (bracket == std::string::npos ? what : what.substr(bracket + 2)));
  }
  if (!state.is_object())
    throw CommandError(file +
                       ": error: expected an object {\"q\": [...], \"v\": [...], "
                       "\"tau\": [...]}");
  for (const auto& item : state.items())
    if (item.key() != "q" && item.key() != "v" && item.key() != "tau")
      throw CommandError(file + ": error: unknown key '" + item.key() +
                         "' (expected q, v and tau)");
  s.q = read_vector(state, "q", model.nq, "nq", s.q, file, model);
  s.v = read_vector(state, "v", model.nv, "nv", s.v, file, model);
  s.tau = read_vector(state, "tau", model.nv, "nv", s.tau, file, model);
  for (const Eigen::VectorXd* x : {&s.q, &s.v, &s.tau})
    if (!x->allFinite()) throw CommandError(file + ": error: the state has a non-finite number");
  for (int i = 0; i < model.num_bodies(); ++i) {
    const dyn::Joint& joint = model.bodies[i].joint;
    if (!dyn::has_quaternion(joint.type)) continue;
    const int at = joint.q_index + (joint.type == dyn::JointType::floating ? 3 : 0);
    const double norm = s.q.segment<4>(at).norm();
    if (norm < 1e-9)
      throw CommandError(file + ": error: the quaternion of joint '" + model.joint_names[i] +
                         "' (q[" + std::to_string(at) + "..]) is zero");
  }
  dyn::normalize_configuration(model, s.q);
  return s;
}

// qdd as JSON, or the error that it is not finite: a finite but huge state (v = 1e300) overflows,
// and JSON would print null for it.
json accelerations_json(const Eigen::VectorXd& qdd, const std::string& state_file) {
  if (!qdd.allFinite())
    throw CommandError((state_file.empty() ? std::string("dyson") : state_file) +
                       ": error: the accelerations at this state are not finite (a number in "
                       "q, v or tau is too large)");
  return json(std::vector<double>(qdd.data(), qdd.data() + qdd.size()));
}

json vector_json(const Eigen::Ref<const Eigen::VectorXd>& x) {
  return json(std::vector<double>(x.data(), x.data() + x.size()));
}

json joints_json(const dyn::Model& model) {
  json joints = json::array();
  for (int i = 0; i < model.num_bodies(); ++i) {
    const dyn::Joint& joint = model.bodies[i].joint;
    joints.push_back({{"name", model.joint_names[i]},
                      {"type", dyn::to_string(joint.type)},
                      {"body", model.bodies[i].name},
                      {"q_index", joint.q_index},
                      {"nq", joint.nq},
                      {"v_index", joint.v_index},
                      {"nv", joint.nv}});
  }
  return joints;
}

json run(const dyn::Model& model, const std::string& state_file, std::string_view state_text,
         bool with_contacts) {
  const State s = read_state(state_file, state_text, model);
  json result = {{"model", model.name}, {"nq", model.nq}, {"nv", model.nv}};
  result["joints"] = joints_json(model);
  if (!with_contacts) {
    dyn::Data data(model);
    dyn::aba(model, data, s.q, s.v, s.tau);
    result["forces"] = "tau only (no joint limits, friction or contacts)";
    result["qdd"] = accelerations_json(data.qdd, state_file);
    return result;
  }
  const dyn::Terrain terrain;  // the ground plane, table 7.1
  const dyn::ContactModel contacts(model, terrain.ground);
  const dyn::MultibodySystem system{model, terrain, contacts, {}};
  dyn::StepWorkspace workspace(system);
  dyn::MultibodyState state = dyn::make_state(system, workspace);
  state.q = s.q;
  state.v = s.v;
  dyn::commit_contacts(system, workspace, state);
  dyn::accelerations(system, workspace, state.contact, state.q, state.v, s.tau);
  result["forces"] = "tau, joint limits and friction, contacts on the ground plane";
  result["qdd"] = accelerations_json(workspace.data.qdd, state_file);
  json points = json::array();
  for (int i = 0; i < contacts.num_points(); ++i) {
    const dyn::ContactOutput::Point& p = workspace.contact.points[i];
    points.push_back({{"name", contacts.points()[i].name},
                      {"body", model.bodies[contacts.points()[i].body].name},
                      {"in_contact", p.in_contact},
                      {"depth", p.depth},
                      {"position", vector_json(p.position)},
                      {"normal_force", p.normal_force},
                      {"planar_force", vector_json(p.planar_force)}});
  }
  result["contacts"] = points;
  return result;
}

}  // namespace

std::string dynamics_report(const dynamics::Model& model, const std::string& state_file,
                            std::string_view state_text, bool contacts) {
  return run(model, state_file, state_text, contacts).dump(2);
}

CLI::App* add_dynamics_command(CLI::App& app, DynamicsCommandOptions& options) {
  auto* cmd = app.add_subcommand(
      "dynamics", "print a robot model's joint accelerations (and contact forces) as JSON");
  cmd->add_option("model", options.model_file, "the robot model (URDF with Dyson's extension)")
      ->required();
  cmd->add_option("--state", options.state_file,
                  "JSON {\"q\": [...], \"v\": [...], \"tau\": [...]} (default: neutral, at rest)");
  cmd->add_flag("--contacts", options.contacts,
                "include joint limits, friction and ground contact, and print the contact forces");
  return cmd;
}

int run_dynamics_command(const DynamicsCommandOptions& options, std::ostream& out,
                         std::ostream& err) {
  try {
    const dyn::Model model = dyn::load_urdf_file(options.model_file);
    const std::string state_text =
        options.state_file.empty() ? std::string() : read_file(options.state_file);
    out << dynamics_report(model, options.state_file, state_text, options.contacts) << "\n";
    return 0;
  } catch (const CommandError& e) {
    err << e.what() << "\n";
  } catch (const dyn::ModelError& e) {
    err << e.what() << "\n";  // already "<file>: error: ..."
  } catch (const std::exception& e) {
    err << "dyson: error: " << e.what() << "\n";
  }
  return 1;
}

}  // namespace dyson::cli
