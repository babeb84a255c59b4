// A VRPN tracker server's TCP stream as the bridge reads it (mocap/src/vrpn.cpp): the cookie,
// then messages framed by StreamParser (fed in chunks whose sizes the first input byte picks)
// and interpreted by a Session. Properties: framing never yields an impossible message and
// re-encodes to the bytes it came from; every message is counted exactly once (a report,
// dropped, or ignored); a report is for a configured body, finite, with a unit quaternion.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "check.hpp"
#include "swarm/mocap/vrpn.hpp"

namespace vrpn = swarm::mocap::vrpn;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 + vrpn::kCookieSize) return 0;
  const std::size_t chunk = 1 + data[0] % 97;
  data += 1;
  size -= 1;
  if (vrpn::CheckCookie(data, vrpn::kCookieSize).empty()) {
    FUZZ_CHECK(std::memcmp(data, "vrpn: ver. 07.", 14) == 0, "an accepted cookie is version 07");
  }
  data += vrpn::kCookieSize;
  size -= vrpn::kCookieSize;

  vrpn::Session session({{"Tracker0", {{0, 1}, {1, 2}}}, {"Robot3", {{0, 3}}}}, 0.01);
  vrpn::StreamParser parser;
  std::size_t fed = 0, framed = 0, handled = 0, descriptions = 0;
  for (bool bad = false; fed < size && !bad;) {
    const std::size_t n = std::min(chunk, size - fed);
    parser.Feed(data + fed, n);
    fed += n;
    vrpn::Message m;
    for (;;) {
      const auto status = parser.Next(m);
      if (status == vrpn::StreamParser::Status::kNeedMore) break;
      if (status == vrpn::StreamParser::Status::kBadFrame) {
        bad = true;  // the bridge drops the connection here
        break;
      }
      FUZZ_CHECK(m.body.size() + vrpn::kHeaderSize <= vrpn::kMaxMessageLength, "a possible length");
      const std::vector<std::uint8_t> encoded = vrpn::EncodeMessage(m);
      FUZZ_CHECK(framed + encoded.size() <= fed, "a message is made of bytes that were fed");
      FUZZ_CHECK(std::equal(encoded.begin(), encoded.begin() + 20, data + framed),
                 "the header re-encodes to its bytes (but the unused sequence number)");
      FUZZ_CHECK(std::equal(encoded.begin() + vrpn::kHeaderSize,
                            encoded.begin() + vrpn::kHeaderSize + m.body.size(),
                            data + framed + vrpn::kHeaderSize),
                 "the body is the bytes after the header");
      framed += encoded.size();
      const bool description =
          m.type == vrpn::kSenderDescription || m.type == vrpn::kTypeDescription;
      descriptions += description && vrpn::DecodeDescription(m.body).has_value();
      ++handled;
      const auto report = session.Handle(m);
      if (!report) continue;
      FUZZ_CHECK(report->robot >= 1 && report->robot <= 3, "a configured robot");
      double norm2 = 0;
      for (double q : report->report.quat) norm2 += q * q;
      FUZZ_CHECK(std::abs(norm2 - 1.0) < 1e-9, "a normalised quaternion");
      for (double p : report->report.pos) FUZZ_CHECK(std::isfinite(p), "a finite position");
    }
    FUZZ_CHECK(bad || framed + parser.buffered() == fed, "no byte lost or invented");
  }
  const vrpn::Counters& c = session.counters();
  FUZZ_CHECK(c.reports + c.Dropped() + c.ignored + descriptions == handled,
             "every message is a report, dropped, ignored or a description, once");
  return 0;
}
