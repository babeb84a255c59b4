// `swarm report`: runs every shipped scenario and the formation sweep with the selected runner
// (this same binary, `sim` or `run --lockstep`) and the saturation study with `sim`, then calls
// report/plot.py, which draws the figures and writes the results page with the claims table from
// the logs and summaries.
// --log-source mcap: the logs plot.py reads are each distributed run's run.mcap, exported to the
// log.csv format (runlog::WriteLogCsv) as runs/NAME/log-from-mcap.csv (the study's stay log.csv).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "interrupt.hpp"
#include "swarm/launch/child.hpp"
#include "swarm/runlog/run_file.hpp"

#ifndef SWARM_SOURCE_DIR
#define SWARM_SOURCE_DIR ""
#endif

namespace swarm::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct ReportOptions {
  std::string out_dir = "docs/results";
  std::string runner = "run";
  bool quick = false;
  int domain_base = 40;
  int jobs = 1;
  std::string script;     // default: SWARM_SOURCE_DIR/report/plot.py
  std::string scenarios;  // default: SWARM_SOURCE_DIR/scenarios
  std::string python = "/usr/bin/python3";
  std::string log_source = "csv";  // csv, or mcap: each run's run.mcap
};

// One scenario to run. Sweep and study runs also carry their coordinates.
struct Job {
  std::string name;
  std::string group;  // "shipped", "sweep" or "study"
  fs::path scenario;
  fs::path source;  // the shipped file a quick copy was made from (else = scenario)
  fs::path out;
  double side_m = 0.0;
  std::string controller;
  double alpha_bar = 0.0;
  std::string scenario_name;  // study: the shipped scenario
  double rate_hz = 0.0;       // study
  std::string mode;           // study: a StudyMode tag
  // Filled by the run.
  fs::path log;  // the log plot.py reads (empty: out/log.csv)
  bool ok = false;
  std::string status = "not run";
  double wall_s = 0.0;
};

constexpr double kQuickShippedDuration = 5.0;
constexpr double kSweepDuration = 40.0;
constexpr double kQuickSweepDuration = 10.0;

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteText(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// A copy of a shipped scenario with its top-level `duration:` capped (comments kept). A capped
// copy drops its `schedule:` section: its updates would fall after the shortened run's end,
// which the loader refuses.
std::string CapDuration(const std::string& yaml, double cap_s, const fs::path& file) {
  static const std::regex kDuration(R"(^duration:\s*([-+0-9.eE]+)(.*)$)");
  std::istringstream in(yaml);
  std::ostringstream out;
  bool capped = false;
  bool in_schedule = false;
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, kDuration)) {
      const double d = std::stod(m[1].str());
      if (d > cap_s) {
        line = "duration: " + Fixed(cap_s, 1) + "  # --quick: capped from " + m[1].str();
        capped = true;
      }
    }
    lines.push_back(line);
  }
  for (const std::string& line : lines) {
    const bool top_level = !line.empty() && line[0] != ' ' && line[0] != '#';
    if (top_level) in_schedule = capped && line.rfind("schedule:", 0) == 0;
    if (in_schedule) continue;
    out << line << '\n';
  }
  return "# Shortened copy of " + file.string() + " for `swarm report --quick`.\n" + out.str();
}

// The sweep's scenario: four single integrators from a tight, slightly irregular square of side
// 1 m to the square of side s (robot k to corner k), Table I ranges.
std::string SweepYaml(const std::string& name, double side, const std::string& controller,
                      double alpha_bar, double duration) {
  const double h = side / 2.0;
  std::ostringstream y;
  y << "# Formation sweep of `swarm report`: square of side " << Fixed(side, 2) << " m under "
    << controller << (controller == "bounded" ? " (alpha_bar = " + Fixed(alpha_bar, 0) + ")" : "")
    << ".\n"
    << "# Start: square of side 1.0 m about the origin, robot 1's corner moved by a few cm (a\n"
    << "# symmetric start is a saddle). Table I ranges; generated, do not edit.\n"
    << "name: " << name << "\n"
    << "model: single_integrator\n"
    << "controller: " << controller << "\n"
    << "parameters: {kc: 1.0, kf: 1.0, ka: 0.1,\n"
    << "             alpha: 0.0, alpha_bar: " << Fixed(alpha_bar, 1)
    << ", rho1: 0.7, rho2: 2.3, R: 0.7, r: 0.4}\n"
    << "limits: {v_max: 0.5}\n"
    << "rate: 100\n"
    << "duration: " << Fixed(duration, 1) << "\n"
    << "robots:\n"
    << "  - {id: 1, start: [-0.53, -0.47, 0.0], goal: [" << Fixed(-h, 4) << ", " << Fixed(-h, 4)
    << "]}\n"
    << "  - {id: 2, start: [0.5, -0.5, 0.0], goal: [" << Fixed(h, 4) << ", " << Fixed(-h, 4)
    << "]}\n"
    << "  - {id: 3, start: [0.5, 0.5, 0.0], goal: [" << Fixed(h, 4) << ", " << Fixed(h, 4) << "]}\n"
    << "  - {id: 4, start: [-0.5, 0.5, 0.0], goal: [" << Fixed(-h, 4) << ", " << Fixed(h, 4)
    << "]}\n";
  return y.str();
}

// The saturation study (docs/controllers.md, "Saturation and the guard"): every shipped scenario
// at 100 Hz and 1 kHz under four ways of meeting the limits, and without limits (with and
// without the guard).
struct StudyMode {
  const char* tag;
  const char* saturation;  // limits.saturation, or nullptr for the default
  const char* guard;       // the guard map, or nullptr for none
  bool unlimited;          // the file's limits dropped
};
constexpr StudyMode kStudyModes[] = {
    {"per_robot", nullptr, nullptr, false},  {"per_robot_guard", nullptr, "{}", false},
    {"common_guard", "common", "{}", false}, {"common_descent", "common", "{descent: true}", false},
    {"unlimited", nullptr, nullptr, true},   {"unlimited_guard", nullptr, "{}", true}};
// The cases --quick keeps: far or far-apart goals, where the modes differ.
const std::vector<std::string> kQuickStudyScenarios = {"disconnected_goals", "remark2_offset",
                                                       "far_goals"};

// A copy of a shipped scenario (flow-style `limits: {...}` or none, as every shipped file has)
// renamed, at another rate and with the mode's saturation, guard and limits. An integration step
// longer than the new tick period is dropped (one sub-step a tick).
std::string StudyYaml(const std::string& yaml, const std::string& name, double rate_hz,
                      const StudyMode& mode, const fs::path& file) {
  static const std::regex kName(R"(^name:.*$)");
  static const std::regex kRate(R"(^rate:.*$)");
  static const std::regex kStep(R"(^integration_step:\s*([-+0-9.eE]+).*$)");
  static const std::regex kLimits(R"(^limits:\s*\{(.*)$)");
  std::istringstream in(yaml);
  std::ostringstream out;
  bool rate = false;
  bool limits = false;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, kName)) {
      line = "name: " + name;
    } else if (std::regex_match(line, kRate)) {
      line = "rate: " + Fixed(rate_hz, 0);
      rate = true;
    } else if (std::regex_match(line, m, kStep)) {
      if (std::stod(m[1].str()) > 1.0 / rate_hz) continue;
    } else if (std::regex_match(line, m, kLimits)) {
      limits = true;
      if (mode.unlimited) continue;
      if (mode.saturation) {
        line = "limits: {saturation: " + std::string(mode.saturation) + ", " + m[1].str();
      }
    } else if (line.rfind("limits:", 0) == 0) {
      throw std::runtime_error(file.string() + ": the study needs `limits: {...}` in flow style");
    }
    out << line << '\n';
  }
  if (!rate) out << "rate: " << Fixed(rate_hz, 0) << '\n';
  if (!limits && mode.saturation) out << "limits: {saturation: " << mode.saturation << "}\n";
  if (mode.guard) out << "guard: " << mode.guard << '\n';
  return "# Saturation study of `swarm report`: " + file.filename().string() + " at " +
         Fixed(rate_hz, 0) + " Hz, mode " + mode.tag + ". Generated, do not edit.\n" + out.str();
}

std::string JsonString(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      o += buf;
      continue;
    }
    o += c;
  }
  return o + "\"";
}

void WriteManifest(const fs::path& path, const ReportOptions& o, const fs::path& out,
                   const fs::path& source_dir, const std::vector<Job>& jobs) {
  std::ostringstream j;
  j << "{\n  \"runner\": " << JsonString(o.runner) << ",\n"
    << "  \"quick\": " << (o.quick ? "true" : "false") << ",\n"
    << "  \"out_dir\": " << JsonString(out.string()) << ",\n"
    << "  \"source_dir\": " << JsonString(source_dir.string()) << ",\n"
    << "  \"runs\": [\n";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& r = jobs[i];
    j << "    {\"name\": " << JsonString(r.name) << ", \"group\": " << JsonString(r.group)
      << ", \"scenario\": " << JsonString(r.scenario.string())
      << ", \"source\": " << JsonString(r.source.string())
      << ", \"out\": " << JsonString(r.out.string()) << ", \"ok\": " << (r.ok ? "true" : "false")
      << ", \"status\": " << JsonString(r.status) << ", \"wall_s\": " << Fixed(r.wall_s, 3);
    if (!r.log.empty()) j << ", \"log\": " << JsonString(r.log.string());
    if (r.group == "sweep") {
      j << ", \"side\": " << Fixed(r.side_m, 4) << ", \"controller\": " << JsonString(r.controller)
        << ", \"alpha_bar\": " << Fixed(r.alpha_bar, 3);
    }
    if (r.group == "study") {
      j << ", \"study_scenario\": " << JsonString(r.scenario_name)
        << ", \"rate\": " << Fixed(r.rate_hz, 0) << ", \"mode\": " << JsonString(r.mode);
    }
    j << "}" << (i + 1 < jobs.size() ? "," : "") << "\n";
  }
  j << "  ]\n}\n";
  WriteText(path, j.str());
}

fs::path SelfExe() { return fs::read_symlink("/proc/self/exe"); }

std::vector<Job> PlanJobs(const ReportOptions& o, const fs::path& out, const fs::path& scen_dir) {
  std::vector<Job> jobs;
  std::vector<fs::path> shipped;
  for (const auto& e : fs::directory_iterator(scen_dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") shipped.push_back(e.path());
  }
  if (shipped.empty()) throw std::runtime_error("no scenarios (*.yaml) in " + scen_dir.string());
  std::sort(shipped.begin(), shipped.end());
  if (o.quick) fs::create_directories(out / "quick-scenarios");
  for (const fs::path& file : shipped) {
    Job j;
    j.name = file.stem().string();
    j.group = "shipped";
    j.source = file;
    j.scenario = file;
    if (o.quick) {
      j.scenario = out / "quick-scenarios" / file.filename();
      WriteText(j.scenario, CapDuration(ReadText(file), kQuickShippedDuration, file));
    }
    j.out = out / "runs" / j.name;
    jobs.push_back(j);
  }

  const std::vector<double> sides =
      o.quick ? std::vector<double>{0.5, 1.5, 3.0}
              : std::vector<double>{0.5, 0.75, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0};
  struct Law {
    std::string controller;
    double alpha_bar;
    std::string tag;
  };
  // alpha_bar is unused by lambda2-max but must be > alpha in the file.
  const std::vector<Law> laws = {{"lambda2_max", 1.0, "lambda2"},
                                 {"bounded", 1.0, "bounded_ab1"},
                                 {"bounded", 2.0, "bounded_ab2"},
                                 {"bounded", 20.0, "bounded_ab20"}};
  fs::create_directories(out / "sweep");
  for (double s : sides) {
    for (const Law& law : laws) {
      Job j;
      j.name = "sweep_s" + Fixed(s, 2) + "_" + law.tag;
      j.group = "sweep";
      j.scenario = out / "sweep" / (j.name + ".yaml");
      j.source = j.scenario;
      j.out = out / "sweep" / "runs" / j.name;
      j.side_m = s;
      j.controller = law.controller;
      j.alpha_bar = law.alpha_bar;
      WriteText(j.scenario, SweepYaml(j.name, s, law.controller, law.alpha_bar,
                                      o.quick ? kQuickSweepDuration : kSweepDuration));
      jobs.push_back(j);
    }
  }

  fs::create_directories(out / "study");
  for (const fs::path& file : shipped) {
    const std::string stem = file.stem().string();
    if (o.quick && std::find(kQuickStudyScenarios.begin(), kQuickStudyScenarios.end(), stem) ==
                       kQuickStudyScenarios.end()) {
      continue;
    }
    std::string text = ReadText(file);
    if (o.quick) text = CapDuration(text, kQuickShippedDuration, file);
    for (double rate : {100.0, 1000.0}) {
      for (const StudyMode& mode : kStudyModes) {
        Job j;
        j.name = stem + "_" + Fixed(rate, 0) + "hz_" + mode.tag;
        j.group = "study";
        j.scenario = out / "study" / (j.name + ".yaml");
        j.source = file;
        j.out = out / "study" / "runs" / j.name;
        j.scenario_name = stem;
        j.rate_hz = rate;
        j.mode = mode.tag;
        WriteText(j.scenario, StudyYaml(text, j.name, rate, mode, file));
        jobs.push_back(j);
      }
    }
  }
  return jobs;
}

std::vector<std::string> RunnerArgv(const ReportOptions& o, const Job& j, int domain) {
  const std::string exe = SelfExe().string();
  // The study runs in-process whatever the runner: 120 runs, each of which a lockstep `swarm
  // run` reproduces bit for bit (tests/integration/lockstep_step_test.cpp), at a fraction of
  // the cost.
  if (o.runner == "sim" || j.group == "study") {
    return {exe, "sim", j.scenario.string(), "--out", j.out.string(), "--quiet"};
  }
  return {exe,          "run",      j.scenario.string(),   "--out", j.out.string(),
          "--lockstep", "--domain", std::to_string(domain)};
}

// Runs every job, at most o.jobs at a time; false when interrupted.
bool RunAll(const ReportOptions& o, std::vector<Job>& jobs) {
  struct Running {
    std::size_t index;
    std::unique_ptr<launch::Child> child;
    Clock::time_point start;
  };
  std::vector<Running> running;
  std::size_t next = 0;
  std::size_t done = 0;
  constexpr int kMaxDomain = 232;
  while (done < jobs.size()) {
    if (Interrupted()) return false;  // ~Child stops whoever still runs
    while (running.size() < static_cast<std::size_t>(o.jobs) && next < jobs.size()) {
      Job& j = jobs[next];
      fs::remove_all(j.out);
      fs::create_directories(j.out);
      const int span = kMaxDomain - o.domain_base + 1;
      const int domain = o.domain_base + static_cast<int>(next % static_cast<std::size_t>(span));
      running.push_back(
          {next,
           std::make_unique<launch::Child>(j.name, RunnerArgv(o, j, domain), j.out / "runner.log"),
           Clock::now()});
      ++next;
    }
    for (auto it = running.begin(); it != running.end();) {
      if (auto st = it->child->Poll()) {
        Job& j = jobs[it->index];
        j.wall_s = std::chrono::duration<double>(Clock::now() - it->start).count();
        j.ok = st->Ok() && fs::exists(j.out / "summary.json");
        j.status = st->Ok() ? (j.ok ? "ok" : "no summary.json") : st->Describe();
        ++done;
        std::fprintf(stderr, "swarm report: [%zu/%zu] %-28s %7.1f s  %s%s\n", done, jobs.size(),
                     j.name.c_str(), j.wall_s, j.status.c_str(),
                     j.ok ? "" : (" (see " + (j.out / "runner.log").string() + ")").c_str());
        it = running.erase(it);
      } else {
        ++it;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// --log-source mcap: every distributed run's log.csv again, from its run.mcap. The study runs
// in-process (no recorder, no run.mcap): its logs stay log.csv.
void ExportMcapLogs(std::vector<Job>& jobs) {
  for (Job& j : jobs) {
    if (!j.ok || j.group == "study") continue;
    j.log = j.out / "log-from-mcap.csv";
    try {
      runlog::WriteLogCsv(j.out / "run.mcap", j.log);
    } catch (const std::exception& e) {
      j.ok = false;
      j.status = std::string("run.mcap: ") + e.what();
      std::fprintf(stderr, "swarm report: %s: %s\n", j.name.c_str(), j.status.c_str());
    }
  }
}

int RunReport(const ReportOptions& o) {
  if (o.log_source == "mcap" && o.runner != "run") {
    std::fprintf(stderr,
                 "swarm report: --log-source mcap needs --runner run (swarm sim writes no "
                 "run.mcap)\n");
    return kExitBadInput;
  }
  const fs::path source_dir = SWARM_SOURCE_DIR;
  const fs::path scen_dir = o.scenarios.empty() ? source_dir / "scenarios" : fs::path(o.scenarios);
  const fs::path script = o.script.empty() ? source_dir / "report" / "plot.py" : fs::path(o.script);
  if (!fs::exists(script)) {
    std::fprintf(stderr, "swarm report: no plot script %s (give --script PATH)\n", script.c_str());
    return kExitBadInput;
  }
  if (!fs::is_directory(scen_dir)) {
    std::fprintf(stderr, "swarm report: no scenario folder %s (give --scenarios DIR)\n",
                 scen_dir.c_str());
    return kExitBadInput;
  }
  const fs::path out = fs::absolute(o.out_dir).lexically_normal();
  fs::create_directories(out);
  // Only what this command writes is replaced; anything else in DIR stays.
  for (const char* sub : {"runs", "sweep", "study", "quick-scenarios"}) fs::remove_all(out / sub);

  CatchInterrupts();
  std::vector<Job> jobs = PlanJobs(o, out, scen_dir);
  std::fprintf(stderr, "swarm report: %zu runs with `swarm %s` into %s%s\n", jobs.size(),
               o.runner == "sim" ? "sim" : "run --lockstep", out.c_str(),
               o.quick ? " (quick)" : "");
  const auto start = Clock::now();
  if (!RunAll(o, jobs)) {
    std::fprintf(stderr, "swarm report: interrupted\n");
    return kExitInterrupted;
  }
  if (o.log_source == "mcap") ExportMcapLogs(jobs);
  int failed = 0;
  for (const Job& j : jobs) failed += j.ok ? 0 : 1;
  std::fprintf(stderr, "swarm report: runs done in %.1f s (%d failed)\n",
               std::chrono::duration<double>(Clock::now() - start).count(), failed);

  const fs::path manifest = out / "manifest.json";
  WriteManifest(manifest, o, out, source_dir, jobs);
  const fs::path plot_log = out / "plot.log";
  fs::remove(plot_log);
  launch::Child plot("plot", {o.python, script.string(), "--manifest", manifest.string()},
                     plot_log);
  std::optional<launch::ExitStatus> st;
  while (!(st = plot.Poll())) {
    if (Interrupted()) return kExitInterrupted;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (!st->Ok()) {
    std::fprintf(stderr, "swarm report: %s %s ended with %s:\n%s", o.python.c_str(), script.c_str(),
                 st->Describe().c_str(), ReadText(plot_log).c_str());
    return kExitFailure;
  }
  std::fprintf(stderr, "swarm report: wrote %s (figures, claims table)\n",
               (out / "README.md").c_str());
  return failed == 0 ? kExitOk : kExitFailure;
}

}  // namespace

CommandMain AddReportCommand(CLI::App& app) {
  auto opt = std::make_shared<ReportOptions>();
  CLI::App* cmd = app.add_subcommand(
      "report",
      "Reproduce the paper: run every shipped scenario, the formation sweep and the "
      "saturation study, draw the figures and write DIR/README.md with the claims "
      "table.");
  cmd->add_option("--out", opt->out_dir,
                  "Output directory (runs/, sweep/, study/, PNGs, README.md)")
      ->capture_default_str();
  cmd->add_option("--runner", opt->runner,
                  "run: `swarm run --lockstep` (separate DDS processes); sim: in-process")
      ->check(CLI::IsMember({"run", "sim"}))
      ->capture_default_str();
  cmd->add_option("--log-source", opt->log_source,
                  "csv: each run's log.csv; mcap: each run's run.mcap (needs --runner run)")
      ->check(CLI::IsMember({"csv", "mcap"}))
      ->capture_default_str();
  cmd->add_flag("--quick", opt->quick,
                "Short runs: shipped scenarios capped at 5 s, sweep sides 0.5, 1.5, 3.0 for 10 s, "
                "saturation study on disconnected_goals, remark2_offset and far_goals for 5 s");
  cmd->add_option("--domain-base", opt->domain_base,
                  "First DDS domain id (run k uses base + k) for --runner run")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", opt->jobs, "Runs at a time")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  cmd->add_option("--script", opt->script,
                  "Plot and page script (default: the source tree's "
                  "report/plot.py)");
  cmd->add_option("--scenarios", opt->scenarios,
                  "Folder of shipped scenarios (default: the source tree's scenarios/)");
  cmd->add_option("--python", opt->python, "Python with matplotlib, numpy, yaml")
      ->capture_default_str();
  return [opt, cmd]() -> int { return cmd->parsed() ? RunReport(*opt) : -1; };
}

}  // namespace swarm::cli
