#pragma once
// Reading back the words of what `swarm deploy` emits, by the rules of the program that will
// read them, written here independently of the emitter (deploy/src/emit.cpp): a bash command
// line in the subset the emitter may use, and a systemd unit setting. Anything outside the
// subset, or any expansion the emitter should have escaped, is nullopt: the tests and the
// fuzz/ harnesses treat it as a failure.

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarm::testing {

/// The words of a bash command line made of: bare words of inert characters
/// [A-Za-z0-9_-.,/:=@+], single-quoted strings, the escape \', and double-quoted strings whose
/// only expansions are $NAME of `vars` (substituted). Words are separated by single spaces.
/// Anything else (an unquoted metacharacter, $, `, a tab or newline, another expansion) is
/// nullopt.
inline std::optional<std::vector<std::string>> ShellWords(
    std::string_view line, const std::map<std::string, std::string>& vars) {
  const auto inert = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
           std::string_view("_-.,/:=@+").find(c) != std::string_view::npos;
  };
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < line.size()) {
    if (line[i] == ' ') {
      ++i;
      continue;
    }
    std::string word;
    while (i < line.size() && line[i] != ' ') {
      const char c = line[i];
      if (inert(c)) {
        word += c;
        ++i;
      } else if (c == '\'') {
        const std::size_t end = line.find('\'', i + 1);
        if (end == std::string_view::npos) return std::nullopt;
        word += line.substr(i + 1, end - i - 1);
        i = end + 1;
      } else if (c == '\\' && i + 1 < line.size() && line[i + 1] == '\'') {
        word += '\'';
        i += 2;
      } else if (c == '"') {
        for (++i; i < line.size() && line[i] != '"'; ++i) {
          if (line[i] == '$') {
            std::size_t end = i + 1;
            while (end < line.size() &&
                   ((line[end] >= 'a' && line[end] <= 'z') || line[end] == '_')) {
              ++end;
            }
            const auto var = vars.find(std::string(line.substr(i + 1, end - i - 1)));
            if (var == vars.end()) return std::nullopt;
            word += var->second;
            i = end - 1;
          } else if (std::string_view("`\\!").find(line[i]) != std::string_view::npos) {
            return std::nullopt;
          } else {
            word += line[i];
          }
        }
        if (i == line.size()) return std::nullopt;
        ++i;  // the closing quote
      } else {
        return std::nullopt;
      }
    }
    words.push_back(word);
  }
  return words;
}

/// The words of a unit's ExecStart= (`command`) or Environment= value as systemd reads them
/// (systemd.syntax(7) "Quoting": words separated by spaces, double or single quotes around a
/// whole word, C escapes; then specifiers, where "%%" is "%"; and in a command line's
/// arguments, not its program, variables, where "$$" is "$"). An escape other than \\ \" \',
/// or any other specifier or variable, is nullopt: the emitter must escape them all.
inline std::optional<std::vector<std::string>> UnitWords(std::string_view value, bool command) {
  std::vector<std::string> words;
  std::size_t i = 0;
  while (i < value.size()) {
    if (value[i] == ' ') {
      ++i;
      continue;
    }
    const char quote = value[i] == '"' || value[i] == '\'' ? value[i++] : 0;
    std::string w;
    for (; i < value.size() && (quote ? value[i] != quote : value[i] != ' '); ++i) {
      if (value[i] != '\\') {
        w += value[i];
        continue;
      }
      if (++i == value.size() ||
          std::string_view("\\\"'").find(value[i]) == std::string_view::npos) {
        return std::nullopt;
      }
      w += value[i];
    }
    if (quote) {
      if (i == value.size()) return std::nullopt;
      ++i;
      if (i < value.size() && value[i] != ' ') return std::nullopt;  // quotes wrap a whole word
    }
    std::string expanded;
    for (std::size_t k = 0; k < w.size(); ++k) {
      if (w[k] == '%' || (command && !words.empty() && w[k] == '$')) {
        if (k + 1 == w.size() || w[k + 1] != w[k]) return std::nullopt;
        ++k;
      }
      expanded += w[k];
    }
    words.push_back(expanded);
  }
  return words;
}

}  // namespace swarm::testing
