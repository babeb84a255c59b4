#pragma once
// The property of `swarm deploy`'s output that the deployment harnesses check: every emitted
// launch script and unit runs exactly the programs it names with exactly the deployment's
// arguments, whatever characters the paths and arguments hold. Checked structurally: each host
// is emitted twice, as given and as a "shadow" with every free-form string replaced by a plain
// one; the two must agree line for line except on the lines that carry those strings (bin=,
// start, ExecStart=, Environment=, WorkingDirectory=, the header comment), and those must read
// back, by bash's and systemd's quoting rules (tests/support/emitted_words.hpp), as the words
// the deployment asks for. So no value can add a line, end a quote, or expand; emitted plain
// or secured alike.

#include <sstream>
#include <string>
#include <vector>

#include "check.hpp"
#include "support/emitted_words.hpp"
#include "swarm/deploy/emit.hpp"

namespace swarm::fuzz {

namespace detail {

inline std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::stringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline bool StartsWith(const std::string& s, const std::string& prefix) {
  return s.rfind(prefix, 0) == 0;
}

/// `d` with every free-form string plain: same hosts, processes and numbers.
inline deploy::Deployment Shadow(const deploy::Deployment& d) {
  deploy::Deployment s = d;
  s.source = "shadow.yaml";
  s.bin_dir = "/b";
  s.install_dir = "/i";
  for (deploy::HostSpec& h : s.hosts) {
    for (deploy::ProcessSpec& p : h.run) {
      if (!p.out.empty()) p.out = std::string(p.out.front() == '/' ? 1 : 0, '/') + "o";
      for (std::string& a : p.args) a.assign(1, 'a');
    }
  }
  return s;
}

/// The words `p` must run with, from the shadow's words for it (which hold no free-form text):
/// its program under bin_dir, paths in the host's directory re-rooted from `shadow_root` to
/// `root`, and the recorder's --out and the extra arguments replaced by the real ones.
inline std::vector<std::string> Expected(const deploy::Deployment& d, const deploy::ProcessSpec& p,
                                         std::vector<std::string> words,
                                         const std::string& shadow_root, const std::string& root) {
  words[0] = d.bin_dir + "/" + deploy::ProgramName(p.kind);
  for (std::size_t i = 1; i < words.size(); ++i) {
    if (words[i - 1] == "--out" && (words[i] == "/o" || words[i] == shadow_root + "/o")) {
      words[i] = p.out.front() == '/' ? p.out : root + "/" + p.out;
    } else if (StartsWith(words[i], shadow_root + "/")) {
      words[i] = root + words[i].substr(shadow_root.size());
    }
  }
  FUZZ_CHECK(words.size() >= p.args.size(), "the extra arguments are there");
  std::copy(p.args.begin(), p.args.end(), words.end() - static_cast<std::ptrdiff_t>(p.args.size()));
  return words;
}

}  // namespace detail

/// Checks every file `swarm deploy` emits for `d` (a deployment LoadDeploymentFile accepted).
inline void CheckEmitted(const deploy::Deployment& d) {
  using detail::StartsWith;
  const deploy::Deployment shadow = detail::Shadow(d);
  constexpr const char* kHere = "/HERE";  // where launch.sh will be
  // Plain and secured (--keys <host dir>/keys --identity NAME added to every process).
  for (std::size_t e = 0; e < 2 * d.hosts.size(); ++e) {
    const std::size_t h = e / 2;
    const bool secured = e % 2 == 1;
    const deploy::HostFiles files = deploy::EmitHost(d, d.hosts[h], secured);
    const deploy::HostFiles plain = deploy::EmitHost(shadow, shadow.hosts[h], secured);
    FUZZ_CHECK(files.size() == plain.size(), "the same files");
    const std::string root = d.install_dir + "/" + d.hosts[h].name;
    const std::string shadow_root = shadow.install_dir + "/" + d.hosts[h].name;
    for (const auto& [name, text] : files) {
      const auto other = plain.find(name);
      FUZZ_CHECK(other != plain.end(), "the same file names");
      const std::vector<std::string> lines = detail::Lines(text);
      const std::vector<std::string> shadow_lines = detail::Lines(other->second);
      FUZZ_CHECK(lines.size() == shadow_lines.size(), "no value adds or removes a line");
      const bool launch = name == "launch.sh";
      const bool unit = StartsWith(name, "systemd/");
      std::size_t starts = 0;  // launch.sh: start lines so far, one per process in order
      for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::string& line = lines[i];
        const std::string& s = shadow_lines[i];
        if (launch && StartsWith(line, "start ")) {
          FUZZ_CHECK(starts < d.hosts[h].run.size(), "one start line per process");
          const deploy::ProcessSpec& p = d.hosts[h].run[starts++];
          const auto words =
              testing::ShellWords(line.substr(6), {{"bin", d.bin_dir}, {"here", kHere}});
          const auto plain_words =
              testing::ShellWords(s.substr(6), {{"bin", shadow.bin_dir}, {"here", kHere}});
          FUZZ_CHECK(words && plain_words && words->size() == plain_words->size() &&
                         words->at(0) == plain_words->at(0),
                     "a start line is plain words: the process's name, then its command");
          const std::vector<std::string> command(words->begin() + 1, words->end());
          const std::vector<std::string> plain(plain_words->begin() + 1, plain_words->end());
          FUZZ_CHECK(command == detail::Expected(d, p, plain, kHere, kHere),
                     "bash runs the process's program with its arguments, nothing else");
          continue;
        }
        if (line == s) continue;
        if (StartsWith(line, "# Generated by ") || StartsWith(line, "<!-- Generated by ")) {
          continue;  // the deployment file's name, made comment-safe
        }
        if (name == "README.txt") continue;  // read by people, not run
        FUZZ_CHECK(launch || unit, "only scripts, units and comments carry free-form text");
        if (launch && StartsWith(line, "bin=")) {
          const auto words = testing::ShellWords(line.substr(4), {});
          FUZZ_CHECK(words && *words == std::vector<std::string>{d.bin_dir}, "bin= is bin_dir");
        } else if (unit && StartsWith(line, "ExecStart=")) {
          const auto words = testing::UnitWords(line.substr(10), true);
          const auto plain = testing::UnitWords(s.substr(10), true);
          FUZZ_CHECK(words && plain, "ExecStart= is quoted words");
          // The unit's process: one with this program whose expected words these are (agents
          // differ in their ids, which the shadow keeps).
          bool matched = false;
          for (const deploy::ProcessSpec& p : d.hosts[h].run) {
            // A unit with fewer words than p has extra arguments is another process's.
            matched |= plain->at(0) == shadow.bin_dir + "/" + deploy::ProgramName(p.kind) &&
                       plain->size() >= p.args.size() &&
                       *words == detail::Expected(d, p, *plain, shadow_root, root);
          }
          FUZZ_CHECK(matched,
                     "systemd runs the process's program with its arguments, nothing else");
        } else if (unit && StartsWith(line, "Environment=")) {
          const auto words = testing::UnitWords(line.substr(12), false);
          FUZZ_CHECK(words && *words == std::vector<std::string>{"CYCLONEDDS_URI=file://" + root +
                                                                 "/cyclonedds.xml"},
                     "Environment= sets CYCLONEDDS_URI to this host's file");
        } else if (unit && StartsWith(line, "WorkingDirectory=")) {
          std::string dir;
          const std::string value = line.substr(17);
          for (std::size_t k = 0; k < value.size(); ++k) {
            FUZZ_CHECK(value[k] != '%' || (k + 1 < value.size() && value[k + 1] == '%'),
                       "specifiers escaped");
            dir += value[k];
            if (value[k] == '%') ++k;
          }
          FUZZ_CHECK(dir == root, "WorkingDirectory= is install_dir/HOST");
        } else {
          FUZZ_CHECK(false, ("a line that differs from the shadow's: " + line).c_str());
        }
      }
      FUZZ_CHECK(!launch || starts == d.hosts[h].run.size(), "every process is started");
    }
    // The XML comment holds the deployment file's name: no "--" may end it early.
    const std::string& xml = files.at("cyclonedds.xml");
    const std::size_t open = xml.find("<!--"), close = xml.find("-->");
    FUZZ_CHECK(open != std::string::npos && close != std::string::npos &&
                   xml.find("--", open + 4) == close,
               "one XML comment, ended only by -->");
  }
}

}  // namespace swarm::fuzz
