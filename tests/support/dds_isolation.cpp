// Linked into every GoogleTest executable (swarm_add_gtest): gives each TEST its own Cyclone
// discovery tag. ctest runs the TESTs of one executable as separate processes side by side
// (`ctest -j`), all with the executable's tag (tests/CMakeLists.txt), so two TESTs that joined
// the same domain id met each other's participants. Before each TEST starts, the tag in
// CYCLONEDDS_URI gets the TEST's name appended; the participants it creates and the programs it
// starts (which inherit the environment) then meet only each other.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <optional>
#include <string>

namespace {

constexpr const char* kVariable = "CYCLONEDDS_URI";
constexpr const char* kTagEnd = "</Tag>";

/// `uri` with ".SUITE.NAME" added to its discovery tag; nullopt if it has no tag (a URI the
/// user set by hand, or none: left as it is).
std::optional<std::string> WithTestTag(const std::string& uri, const testing::TestInfo& test) {
  const std::size_t end = uri.find(kTagEnd);
  if (end == std::string::npos) return std::nullopt;
  std::string suffix = std::string(".") + test.test_suite_name() + "." + test.name();
  // Parameterized names carry '/' and user text; keep the tag to plain characters.
  for (char& c : suffix) {
    const bool plain = std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_';
    if (!plain) c = '_';
  }
  return std::string(uri).insert(end, suffix);
}

class PerTestDiscoveryTag : public testing::EmptyTestEventListener {
 public:
  PerTestDiscoveryTag() {
    if (const char* uri = std::getenv(kVariable)) base_ = uri;
  }

  void OnTestStart(const testing::TestInfo& test) override {
    if (!base_) return;
    if (const auto tagged = WithTestTag(*base_, test)) ::setenv(kVariable, tagged->c_str(), 1);
  }

  void OnTestEnd(const testing::TestInfo&) override {
    if (base_) ::setenv(kVariable, base_->c_str(), 1);
  }

 private:
  std::optional<std::string> base_;
};

// Registered before main(): gtest_main's RUN_ALL_TESTS then reports to it like any listener.
[[maybe_unused]] const bool kRegistered = [] {
  testing::UnitTest::GetInstance()->listeners().Append(new PerTestDiscoveryTag);
  return true;
}();

}  // namespace
