#include "swarm/config/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>

namespace swarm::config {
namespace {

/// How many YAML documents `text` holds, counting no further than `limit`. yaml-cpp 0.7
/// (Debian 12) has YAML::LoadAll loop forever on a stream such as "," (an endless run of null
/// documents; yaml-cpp issue #1040, fixed upstream by pull request #1319), so the documents
/// are counted with an event pass that stops at `limit` before LoadAll runs. A syntax error is
/// left to LoadAll, which reports it with its place.
int DocumentsUpTo(const std::string& text, int limit) {
  struct Ignore : YAML::EventHandler {
    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                         YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                    YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
  } ignore;
  std::stringstream in(text);
  YAML::Parser parser(in);
  int documents = 0;
  try {
    while (documents < limit && parser.HandleNextDocument(ignore)) ++documents;
  } catch (const YAML::Exception&) {
    return 0;
  }
  return documents;
}

std::string ComposeWhat(const std::string& file, const std::string& field, const std::string& value,
                        const std::string& problem, int line, int column) {
  std::string out = file;
  if (line > 0) out += ":" + std::to_string(line) + ":" + std::to_string(column);
  out += ": ";
  if (!field.empty()) {
    out += field;
    if (!value.empty()) out += " = " + value;
    out += ": " + problem;
  } else {
    out += problem;
    if (!value.empty()) out += ": `" + value + "`";
  }
  return out;
}

constexpr std::size_t kMaxValueChars = 80;

std::string OneLine(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  if (s.size() > kMaxValueChars) s = s.substr(0, kMaxValueChars - 3) + "...";
  return s;
}

std::string List(std::initializer_list<const char*> items) {
  std::string list;
  for (const char* k : items) list += std::string(list.empty() ? "" : ", ") + k;
  return list;
}

std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// The known key closest to `name` if it is a likely typo (edit distance <= 2).
std::optional<std::string> Closest(const std::string& name,
                                   std::initializer_list<const char*> known) {
  std::optional<std::string> best;
  std::size_t best_distance = 3;
  for (const char* k : known) {
    const std::size_t d = EditDistance(name, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best;
}

/// Offset of the first byte of `text` that is not part of a well-formed UTF-8 sequence
/// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF), or npos.
std::size_t FirstInvalidUtf8(std::string_view text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char c = s[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n || s[i + 1] < lo || s[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k) {
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
    }
    i += len;
  }
  return std::string_view::npos;
}

/// The text of line `line` (0-based) of `text`, trimmed, for syntax-error messages.
std::string LineOf(const std::string& text, int line) {
  std::istringstream in(text);
  std::string current;
  for (int i = 0; std::getline(in, current); ++i) {
    if (i == line) {
      const auto first = current.find_first_not_of(" \t\r");
      const auto last = current.find_last_not_of(" \t\r");
      return first == std::string::npos ? "" : OneLine(current.substr(first, last - first + 1));
    }
  }
  return "";
}

}  // namespace

ConfigError::ConfigError(std::string file, std::string field, std::string value,
                         std::string problem, int line, int column)
    : std::runtime_error(ComposeWhat(file, field, value, problem, line, column)),
      file_(std::move(file)),
      field_(std::move(field)),
      value_(std::move(value)),
      problem_(std::move(problem)),
      line_(line),
      column_(column) {}

std::string Render(const YAML::Node& node) {
  if (!node.IsDefined()) return "";
  if (node.IsNull()) return "null";
  if (node.IsScalar()) return OneLine(node.Scalar());
  YAML::Emitter e;
  e.SetSeqFormat(YAML::Flow);
  e.SetMapFormat(YAML::Flow);
  e << node;
  return OneLine(e.good() ? std::string(e.c_str()) : std::string("<unprintable>"));
}

std::string FormatNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

// ---------------------------------------------------------------------------------------------
Map::Map(const Reader& reader, YAML::Node node, std::string path, YAML::Node fallback)
    : reader_(&reader),
      node_(std::move(node)),
      path_(std::move(path)),
      fallback_(std::move(fallback)) {}

std::string Map::Child(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

YAML::Node Map::Optional(const std::string& key) const {
  const auto it = values_.find(key);
  return it == values_.end() ? YAML::Node(YAML::NodeType::Undefined) : it->second.value;
}

YAML::Node Map::Required(const std::string& key, const std::string& why) const {
  const auto it = values_.find(key);
  if (it == values_.end()) {
    reader_->Fail(node_, Child(key), "", why.empty() ? "is required" : "is required (" + why + ")",
                  fallback_);
  }
  return it->second.value;
}

// ---------------------------------------------------------------------------------------------
YAML::Node Reader::LoadFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw ConfigError(path, "", "", "cannot read the file: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int err = errno;
    throw ConfigError(
        path, "", "",
        std::string("cannot open the file: ") + (err != 0 ? std::strerror(err) : "unknown error"));
  }
  // Read in blocks and stop one block past the limit: enough to tell "too large" without
  // reading a mistaken multi-gigabyte path whole, and without a 16 MiB buffer for every file
  // (it was zeroed and touched: a 14 MB start-up peak and ~10 % of a short run's CPU per process).
  std::string text;
  std::array<char, 64 * 1024> block{};
  while (text.size() <= kMaxFileBytes &&
         in.read(block.data(), static_cast<std::streamsize>(block.size())).gcount() > 0) {
    text.append(block.data(), static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw ConfigError(path, "", "", "cannot read the file: I/O error");
  return LoadText(text, path);
}

YAML::Node Reader::LoadText(const std::string& text, const std::string& source_name) {
  if (text.size() > kMaxFileBytes) {
    throw ConfigError(source_name, "", "",
                      "is larger than " + std::to_string(kMaxFileBytes >> 20) +
                          " MiB (the limit of every swarm file; is it the right file?)");
  }
  if (const std::size_t bad = FirstInvalidUtf8(text); bad != std::string_view::npos) {
    const std::size_t line_start = text.rfind('\n', bad == 0 ? 0 : bad - 1);
    const std::size_t begin = line_start == std::string::npos || bad == 0 ? 0 : line_start + 1;
    const int line = static_cast<int>(std::count(text.begin(), text.begin() + begin, '\n')) + 1;
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[bad]));
    throw ConfigError(source_name, "", byte, "is not valid UTF-8", line,
                      static_cast<int>(bad - begin) + 1);
  }
  if (DocumentsUpTo(text, 3) == 3) {
    throw ConfigError(source_name, "", "",
                      "must hold exactly one YAML document, found more than 2 (a stray ',' "
                      "alone on a line reads as endless empty documents)");
  }
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    if (e.mark.is_null()) throw ConfigError(source_name, "", "", "YAML syntax error: " + e.msg);
    throw ConfigError(source_name, "", LineOf(text, e.mark.line), "YAML syntax error: " + e.msg,
                      e.mark.line + 1, e.mark.column + 1);
  }
  if (documents.empty() || documents.front().IsNull()) {
    throw ConfigError(source_name, "", "", "is empty (expected a YAML mapping of fields)");
  }
  if (documents.size() > 1) {
    throw ConfigError(
        source_name, "", "",
        "must hold exactly one YAML document, found " + std::to_string(documents.size()));
  }
  const YAML::Node& root = documents.front();
  if (!root.IsMap()) {
    const YAML::Mark mark = root.Mark();
    throw ConfigError(source_name, "", Render(root), "the file must be a YAML mapping of fields",
                      mark.is_null() ? 0 : mark.line + 1, mark.is_null() ? 0 : mark.column + 1);
  }
  return root;
}

void Reader::Fail(const YAML::Node& node, const std::string& field, const std::string& value,
                  const std::string& problem, const YAML::Node& fallback) const {
  YAML::Mark mark = YAML::Mark::null_mark();
  if (node.IsDefined()) mark = node.Mark();
  if ((mark.is_null() || mark.line < 0) && fallback.IsDefined()) mark = fallback.Mark();
  if (mark.is_null() || mark.line < 0) throw ConfigError(file_, field, value, problem);
  throw ConfigError(file_, field, value, problem, mark.line + 1, mark.column + 1);
}

Map Reader::Fields(const YAML::Node& map, const std::string& field,
                   std::initializer_list<const char*> known, const YAML::Node& fallback) const {
  if (!map.IsMap()) {
    Fail(map, field, map.IsDefined() && !map.IsNull() ? Render(map) : "", "must be a mapping",
         fallback);
  }
  Map out(*this, map, field, fallback);
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;
    if (!key.IsScalar()) Fail(key, field, Render(key), "field names must be plain strings", map);
    const std::string name = key.Scalar();
    const std::string path = out.Child(name);
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return name == k; })) {
      std::string problem = "unknown field (known: " + List(known) + ")";
      if (const auto best = Closest(name, known)) problem += "; did you mean '" + *best + "'?";
      Fail(key, path, Render(it->second), problem, map);
    }
    // Nothing may be null; the null node's own mark points past the key, so name the key.
    if (it->second.IsNull()) Fail(key, path, "null", "has no value", map);
    const auto [pos, inserted] = out.values_.emplace(name, Map::Entry{key, it->second});
    if (!inserted) {
      const YAML::Mark first = pos->second.key.Mark();
      std::string problem = "duplicate field";
      if (!first.is_null())
        problem += " (first given at line " + std::to_string(first.line + 1) + ")";
      Fail(key, path, Render(it->second), problem, map);
    }
  }
  return out;
}

YAML::Node Reader::Required(const YAML::Node& map, const std::string& key,
                            const std::string& field) const {
  const YAML::Node node = map[key];
  if (!node) Fail(map, field, "", "is required");
  return node;
}

double Reader::Number(const YAML::Node& node, const std::string& field) const {
  if (node.IsNull()) Fail(node, field, "null", "must be a number, but has no value");
  if (!node.IsScalar()) Fail(node, field, Render(node), "must be a number");
  const std::string& tag = node.Tag();
  if (tag == "!") Fail(node, field, Render(node), "must be a number, not a quoted string");
  if (tag != "?" && tag != "tag:yaml.org,2002:float" && tag != "tag:yaml.org,2002:int") {
    Fail(node, field, Render(node), "must be a number, not a value tagged " + tag);
  }
  std::string_view text = node.Scalar();
  std::string_view body = text;
  if (!body.empty() && (body.front() == '+' || body.front() == '-')) body.remove_prefix(1);
  static constexpr std::string_view kSpecial[] = {".inf", ".Inf", ".INF", ".nan",    ".NaN",
                                                  ".NAN", "inf",  "nan",  "infinity"};
  if (std::find(std::begin(kSpecial), std::end(kSpecial), body) != std::end(kSpecial)) {
    Fail(node, field, Render(node), "must be a finite number");
  }
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec == std::errc::result_out_of_range) {
    Fail(node, field, Render(node), "is out of the range of a double");
  }
  if (ec != std::errc() || ptr != text.data() + text.size() || text.empty()) {
    Fail(node, field, Render(node), "must be a number");
  }
  if (!std::isfinite(value)) Fail(node, field, Render(node), "must be a finite number");
  return value;
}

double Reader::Positive(const YAML::Node& node, const std::string& field) const {
  const double v = Number(node, field);
  if (!(v > 0)) Fail(node, field, Render(node), "must be > 0");
  return v;
}

double Reader::InRange(const YAML::Node& node, const std::string& field, double lo,
                       double hi) const {
  const double v = Number(node, field);
  if (v < lo || v > hi) {
    std::ostringstream range;
    range << "must be from " << lo << " to " << hi;
    Fail(node, field, Render(node), range.str());
  }
  return v;
}

std::vector<double> Reader::Numbers(const YAML::Node& node, const std::string& field, std::size_t n,
                                    const char* shape) const {
  if (!node.IsSequence())
    Fail(node, field, Render(node), std::string("must be a sequence ") + shape);
  if (node.size() != n) {
    Fail(node, field, Render(node),
         "must be a sequence of " + std::to_string(n) + " numbers " + shape + ", got " +
             std::to_string(node.size()));
  }
  std::vector<double> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(Number(node[i], field + "[" + std::to_string(i) + "]"));
  }
  return out;
}

int Reader::Int(const YAML::Node& node, const std::string& field) const {
  if (node.IsNull()) Fail(node, field, "null", "must be an integer >= 0, but has no value");
  if (!node.IsScalar() || node.Tag() == "!") {
    Fail(node, field, Render(node), "must be an integer >= 0");
  }
  std::string_view text = node.Scalar();
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() ||
      !std::all_of(text.begin(), text.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    Fail(node, field, Render(node), "must be an integer >= 0");
  }
  long long value = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || ptr != text.data() + text.size() || value > INT_MAX) {
    Fail(node, field, Render(node), "must be an integer between 0 and " + std::to_string(INT_MAX));
  }
  return static_cast<int>(value);
}

int Reader::IntInRange(const YAML::Node& node, const std::string& field, int lo, int hi) const {
  const int v = Int(node, field);
  if (v < lo || v > hi) {
    Fail(node, field, Render(node),
         "must be from " + std::to_string(lo) + " to " + std::to_string(hi));
  }
  return v;
}

int Reader::DomainId(const YAML::Node& node, const std::string& field) const {
  const int v = Int(node, field);
  if (v > 232) Fail(node, field, Render(node), "must be a DDS domain id from 0 to 232");
  return v;
}

bool Reader::Bool(const YAML::Node& node, const std::string& field) const {
  if (node.IsScalar() && node.Tag() != "!") {
    if (node.Scalar() == "true") return true;
    if (node.Scalar() == "false") return false;
  }
  Fail(node, field, Render(node), "must be true or false");
}

std::string Reader::String(const YAML::Node& node, const std::string& field) const {
  if (!node.IsDefined() || node.IsNull()) {
    Fail(node, field, "null", "must be a non-empty string, but has no value");
  }
  if (!node.IsScalar()) Fail(node, field, Render(node), "must be a string");
  if (node.Scalar().empty()) Fail(node, field, "\"\"", "must be a non-empty string");
  return node.Scalar();
}

std::string Reader::OneOf(const YAML::Node& node, const std::string& field,
                          std::initializer_list<const char*> choices) const {
  const std::string s = String(node, field);
  if (std::none_of(choices.begin(), choices.end(), [&](const char* c) { return s == c; })) {
    Fail(node, field, s, "must be one of " + List(choices));
  }
  return s;
}

const YAML::Node& Reader::Sequence(const YAML::Node& node, const std::string& field) const {
  if (!node.IsSequence() || node.size() == 0) {
    Fail(node, field, Render(node), "must be a non-empty sequence");
  }
  return node;
}

}  // namespace swarm::config
