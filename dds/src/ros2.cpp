#include "swarm/dds/ros2.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace swarm::dds::ros2 {
namespace {

bool IsNameChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

/// `c` for a message: itself when printable ASCII, else its code.
std::string Show(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7F) return std::string("'") + c + "'";
  char code[16];
  std::snprintf(code, sizeof code, "byte 0x%02X", u);
  return code;
}

/// The problem of an absolute name ("/a/b") under ROS 2's token rules (not its length); ""
/// when there is none.
std::string TokenProblem(const std::string& name) {
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    if (c == '~' || c == '{' || c == '}') {
      return std::string("uses the substitution ") + Show(c) +
             ", which only a ROS node expands: give the expanded name";
    }
    if (!IsNameChar(c) && c != '/') {
      return "contains " + Show(c) + " (allowed: A-Z, a-z, 0-9, '_', '/')";
    }
  }
  if (name.back() == '/') return "ends with '/'";
  for (std::size_t i = 0; i + 1 < name.size(); ++i) {
    if (name[i] != '/') continue;
    if (name[i + 1] == '/') return "has an empty token ('//')";
    if (name[i + 1] >= '0' && name[i + 1] <= '9') {
      const std::size_t end = name.find('/', i + 1);
      const std::string token = name.substr(i + 1, std::min<std::size_t>(end - i - 1, 32));
      return "has a token starting with a digit ('" + token + "')";
    }
  }
  return "";
}

/// The problem of an absolute `name` (described by `what`) longer than `max_length`.
std::string LengthProblem(const std::string& name, std::size_t max_length, const char* what) {
  if (name.size() <= max_length) return "";
  return "is " + std::to_string(name.size()) + " characters long" + what + "; ROS 2 allows " +
         std::to_string(max_length);
}

/// TokenProblem, else LengthProblem.
std::string Problem(const std::string& name, std::size_t max_length) {
  const std::string tokens = TokenProblem(name);
  return tokens.empty() ? LengthProblem(name, max_length, "") : tokens;
}

/// `ns` made absolute: "/" for the root.
std::string AbsoluteNamespace(const std::string& ns) {
  if (ns.empty()) return "/";
  return ns.front() == '/' ? ns : "/" + ns;
}

/// The fully qualified name of a valid `name` in a valid `ns`.
std::string FullyQualified(const std::string& ns, const std::string& name) {
  if (name.front() == '/') return name;
  const std::string absolute = AbsoluteNamespace(ns);
  return (absolute == "/" ? "" : absolute) + "/" + name;
}

}  // namespace

std::string NamespaceProblem(const std::string& ns) {
  const std::string absolute = AbsoluteNamespace(ns);
  if (absolute == "/") return "";
  return Problem(absolute, kMaxNamespaceLength);
}

std::string TopicNameProblem(const std::string& ns, const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.front() == '/') return Problem(name, kMaxTopicNameLength);
  if (const std::string tokens = TokenProblem("/" + name); !tokens.empty()) return tokens;
  return LengthProblem(FullyQualified(ns, name), kMaxTopicNameLength, " with its namespace");
}

std::string TopicName(const std::string& ns, const std::string& name) {
  // Long names are cut in the message; the problem says how long they are.
  const auto quoted = [](const std::string& s) {
    return "'" + (s.size() > 80 ? s.substr(0, 77) + "..." : s) + "'";
  };
  if (const std::string problem = NamespaceProblem(ns); !problem.empty()) {
    throw std::invalid_argument("ROS 2 namespace " + quoted(ns) + " " + problem);
  }
  if (const std::string problem = TopicNameProblem(ns, name); !problem.empty()) {
    throw std::invalid_argument("ROS 2 topic name " + quoted(name) + " " + problem);
  }
  return "rt" + FullyQualified(ns, name);
}

Qos DefaultQos(int depth) { return Qos().reliable().volatile_durability().keep_last(depth); }

Qos SensorDataQos(int depth) { return Qos().best_effort().volatile_durability().keep_last(depth); }

}  // namespace swarm::dds::ros2
