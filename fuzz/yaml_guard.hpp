#pragma once
// A known hang outside the code under test, kept out of the YAML harnesses until it is fixed:
// config::Reader::LoadText calls YAML::LoadAll, and yaml-cpp 0.7 (Debian 12) loops in LoadAll
// forever, adding a null document each time round, on a stream such as "," (yaml-cpp issue
// #1040, fixed upstream by pull request #1319): every swarm YAML file with a stray ',' hangs
// its program and grows its memory without bound. Reported with that input; the harnesses
// skip such inputs (and any of three or more documents, which LoadText refuses anyway) so
// they keep fuzzing the readers behind it.

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <sstream>
#include <string>

namespace swarm::fuzz {

/// True when yaml-cpp's LoadAll would not end on `text`, or `text` has three or more documents.
inline bool LoadAllWouldLoop(const std::string& text) {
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
  try {
    for (int documents = 0; documents < 3; ++documents) {
      if (!parser.HandleNextDocument(ignore)) return false;
    }
  } catch (const YAML::Exception&) {
    return false;  // LoadText reports it
  }
  return true;
}

}  // namespace swarm::fuzz
