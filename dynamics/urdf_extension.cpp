#include "dynamics/urdf_extension.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <set>
#include <string>

#include <tinyxml2.h>

#include "dynamics/model_error.hpp"

namespace dyson::dynamics {
namespace {

using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;

class ExtensionParser {
 public:
  explicit ExtensionParser(std::string_view source) : source_(source) {}

  UrdfExtension parse(std::string_view text) {
    tinyxml2::XMLDocument document;
    if (document.Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS)
      fail(document.ErrorLineNum(), std::string("cannot parse XML: ") + document.ErrorStr());
    const XMLElement* robot = document.RootElement();
    if (!robot) fail(1, "no root element");
    find_prefix(*robot);
    check_nested(*robot, /*top_level=*/true);
    for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      if (!is_ours(name)) continue;
      const std::string_view local = name.substr(prefix_.size() + 1);
      if (local == "base")
        base(*e);
      else if (local == "joint")
        ball_joint(*e);
      else if (local == "limit")
        limit(*e);
      else if (local == "friction")
        friction(*e);
      else if (local == "contact")
        result_.contacts.push_back(body_point(*e, "contact"));
      else if (local == "probe")
        result_.probes.push_back(body_point(*e, "probe"));
      else
        fail(e->GetLineNum(), std::string("<") + e->Name() +
                                  ">: unknown element (known: base, joint, limit, friction, "
                                  "contact, probe)");
    }
    return std::move(result_);
  }

 private:
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw ModelError(source_ + ":" + std::to_string(line) + ": error: " + message);
  }
  [[noreturn]] void fail_at(const XMLElement& e, const std::string& message) const {
    fail(e.GetLineNum(), std::string("<") + e.Name() + ">: " + message);
  }

  // The prefix bound to kUrdfExtensionNamespace on <robot> ("dyson" in the documentation, but any
  // prefix works). A prefix bound to another version of the namespace is an error.
  void find_prefix(const XMLElement& robot) {
    for (const XMLAttribute* a = robot.FirstAttribute(); a; a = a->Next()) {
      const std::string_view name = a->Name(), value = a->Value();
      if (name.substr(0, 6) != "xmlns:") continue;
      if (value == kUrdfExtensionNamespace) {
        prefix_ = std::string(name.substr(6));
      } else if (value.substr(0, 15) == "urn:dyson:urdf:") {
        fail(robot.GetLineNum(), "<robot>: unsupported Dyson URDF extension version '" +
                                     std::string(value) + "' (this Dyson reads '" +
                                     std::string(kUrdfExtensionNamespace) + "')");
      }
    }
  }

  bool is_ours(std::string_view name) const {
    return !prefix_.empty() && name.size() > prefix_.size() + 1 &&
           name.substr(0, prefix_.size()) == prefix_ && name[prefix_.size()] == ':';
  }

  // Extension elements belong directly inside <robot>; extension attributes nowhere else than on
  // extension elements. An undeclared "dyson:" prefix is most likely a forgotten xmlns.
  void check_nested(const XMLElement& element, bool top_level) const {
    for (const XMLElement* e = element.FirstChildElement(); e; e = e->NextSiblingElement()) {
      const std::string_view name = e->Name();
      if (prefix_.empty() && name.substr(0, 6) == "dyson:")
        fail(e->GetLineNum(), std::string("<") + e->Name() +
                                  ">: the prefix 'dyson' is not declared; add xmlns:dyson=\"" +
                                  std::string(kUrdfExtensionNamespace) + "\" to <robot>");
      if (is_ours(name) && !top_level)
        fail_at(*e,
                "must be a direct child of <robot>, not of <" + std::string(element.Name()) + ">");
      if (!is_ours(name)) {
        for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next())
          if (is_ours(a->Name())) fail_at(*e, std::string("unknown attribute '") + a->Name() + "'");
      }
      check_nested(*e, false);
    }
  }

  // Rejects attributes not in `known` (a space-separated list).
  void check_attributes(const XMLElement& e, std::string_view known) const {
    for (const XMLAttribute* a = e.FirstAttribute(); a; a = a->Next()) {
      const std::string name = a->Name();
      bool found = false;
      for (std::size_t at = 0; at < known.size() && !found;) {
        const std::size_t end = std::min(known.find(' ', at), known.size());
        found = known.substr(at, end - at) == name;
        at = end + 1;
      }
      if (!found)
        fail_at(e, "unknown attribute '" + name + "' (known: " + std::string(known) + ")");
    }
  }

  std::string required(const XMLElement& e, const char* attribute) const {
    const char* value = e.Attribute(attribute);
    if (!value || !*value) fail_at(e, std::string("missing attribute '") + attribute + "'");
    return value;
  }

  // A number; infinities only where `allow_infinite` (limit bounds).
  double number(const XMLElement& e, const char* attribute, const char* text,
                bool allow_infinite = false) const {
    char* end = nullptr;
    errno = 0;
    const double value = std::strtod(text, &end);
    while (end && (*end == ' ' || *end == '\t' || *end == '\n')) ++end;
    if (end == text || *end != '\0' || std::isnan(value) || (!allow_infinite && std::isinf(value)))
      fail_at(e, std::string("attribute '") + attribute + "' is not a" +
                     (allow_infinite ? " " : " finite ") + "number: '" + text + "'");
    return value;
  }

  std::optional<double> optional_number(const XMLElement& e, const char* attribute,
                                        bool allow_infinite = false) const {
    const char* text = e.Attribute(attribute);
    if (!text) return std::nullopt;
    return number(e, attribute, text, allow_infinite);
  }

  std::optional<double> coefficient(const XMLElement& e, const char* attribute) const {
    const std::optional<double> value = optional_number(e, attribute);
    if (value && *value < 0.0) fail_at(e, std::string("'") + attribute + "' must be >= 0");
    return value;
  }

  // One element of each kind per joint (or contact name).
  void claim(std::set<std::string>& seen, const XMLElement& e, const std::string& name,
             const char* what) const {
    if (!seen.insert(name).second)
      fail_at(e, std::string("repeated for ") + what + " '" + name + "'");
  }

  void base(const XMLElement& e) {
    check_attributes(e, "type");
    if (result_.base_line != 0)
      fail_at(e, "repeated (the first is on line " + std::to_string(result_.base_line) + ")");
    const std::string type = required(e, "type");
    if (type == "fixed")
      result_.base = BaseType::fixed;
    else if (type == "floating")
      result_.base = BaseType::floating;
    else
      fail_at(e, "type '" + type + "' is not 'fixed' or 'floating'");
    result_.base_line = e.GetLineNum();
  }

  void ball_joint(const XMLElement& e) {
    check_attributes(e, "name type");
    const std::string name = required(e, "name"), type = required(e, "type");
    if (type != "spherical") fail_at(e, "type '" + type + "' is not 'spherical'");
    claim(ball_joint_names_, e, name, "joint");
    result_.ball_joints.push_back({name, e.GetLineNum()});
  }

  void limit(const XMLElement& e) {
    check_attributes(e, "joint lower upper stiffness damping");
    UrdfExtension::Limit limit;
    limit.joint = required(e, "joint");
    claim(limit_names_, e, limit.joint, "joint");
    limit.lower = optional_number(e, "lower", true);
    limit.upper = optional_number(e, "upper", true);
    if (limit.lower && limit.upper && !(*limit.lower <= *limit.upper)) fail_at(e, "lower > upper");
    limit.stiffness = coefficient(e, "stiffness");
    limit.damping = coefficient(e, "damping");
    limit.line = e.GetLineNum();
    result_.limits.push_back(limit);
  }

  void friction(const XMLElement& e) {
    check_attributes(e, "joint viscous coulomb");
    UrdfExtension::Friction friction;
    friction.joint = required(e, "joint");
    claim(friction_names_, e, friction.joint, "joint");
    friction.viscous = coefficient(e, "viscous");
    friction.coulomb = coefficient(e, "coulomb");
    friction.line = e.GetLineNum();
    result_.frictions.push_back(friction);
  }

  // A named point on a link: a contact point or a terrain probe (one name space for both, as
  // DND reads both as `plant.<name>.<quantity>`).
  UrdfExtension::Contact body_point(const XMLElement& e, const char* what) {
    check_attributes(e, "name link xyz");
    UrdfExtension::Contact contact;
    contact.name = required(e, "name");
    claim(point_names_, e, contact.name, what);
    contact.link = required(e, "link");
    if (const char* xyz = e.Attribute("xyz")) {
      const std::string text = xyz;
      std::size_t at = 0;
      int count = 0;
      while (at < text.size()) {
        const std::size_t start = text.find_first_not_of(" \t\n", at);
        if (start == std::string::npos) break;
        const std::size_t end = std::min(text.find_first_of(" \t\n", start), text.size());
        if (count == 3) fail_at(e, "attribute 'xyz' must have 3 numbers: '" + text + "'");
        contact.xyz[count++] = number(e, "xyz", text.substr(start, end - start).c_str());
        at = end;
      }
      if (count != 3) fail_at(e, "attribute 'xyz' must have 3 numbers: '" + text + "'");
    }
    contact.line = e.GetLineNum();
    return contact;
  }

  std::string source_;
  std::string prefix_;
  UrdfExtension result_;
  std::set<std::string> ball_joint_names_, limit_names_, friction_names_, point_names_;
};

}  // namespace

UrdfExtension parse_urdf_extension(std::string_view urdf_text, std::string_view source_name) {
  return ExtensionParser(source_name).parse(urdf_text);
}

}  // namespace dyson::dynamics
