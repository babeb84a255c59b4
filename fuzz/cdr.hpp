#pragma once
// Cyclone DDS's receive path for one of our wire types, on untrusted bytes: what a reader does
// with a sample from the network before our code sees it. The payload starts with the 4-byte
// encapsulation header (XCDR1 or XCDR2 plain, either byte order; anything else is dropped, as
// ddsi_serdata_default does); dds_stream_normalize validates and byte-swaps it (its check of
// every received sample: lengths, bounds, booleans) and dds_stream_read_sample turns it into the
// C struct the reader hands out. Cyclone itself is not instrumented (Debian's libddsc), so the
// harness covers it only as far as its results reach our code.

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata_default.h>
#include <dds/ddsrt/endian.h>

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "check.hpp"

namespace swarm::fuzz {

/// Decodes samples of the type `desc` describes. Not copyable (the sertype points into itself).
class CdrReader {
 public:
  explicit CdrReader(const dds_topic_descriptor_t* desc) : desc_(desc) {
    type_.type.size = desc->m_size;
    type_.type.align = desc->m_align;
    type_.type.flagset = desc->m_flagset;
    type_.type.ops.nops = desc->m_nops;
    type_.type.ops.ops = const_cast<std::uint32_t*>(desc->m_ops);
    type_.opt_size_xcdr1 = dds_stream_check_optimize(&type_.type, 1);
    type_.opt_size_xcdr2 = dds_stream_check_optimize(&type_.type, 2);
  }
  CdrReader(const CdrReader&) = delete;
  CdrReader& operator=(const CdrReader&) = delete;

  /// Calls visit(const T& sample) when Cyclone accepts `data` as a sample; false when it drops it.
  template <class T, class Visit>
  bool Read(const std::uint8_t* data, std::size_t size, Visit&& visit) {
    if (size < 4 || size > 0xFFFFFFF0u || data[0] != 0) return false;
    // Encapsulation identifiers: 0x0000/0x0001 XCDR1 big/little endian, 0x0006/0x0007 XCDR2.
    std::uint32_t xcdr_version = 0;
    switch (data[1]) {
      case 0x00:
      case 0x01:
        xcdr_version = 1;
        break;
      case 0x06:
      case 0x07:
        xcdr_version = 2;
        break;
      default:
        return false;
    }
    const bool little = (data[1] & 1) != 0;
    // Normalised in place, 8-byte aligned as Cyclone's receive buffers are.
    std::vector<std::uint64_t> buffer((size - 4 + 7) / 8 + 1);
    std::memcpy(buffer.data(), data + 4, size - 4);
    const auto payload_size = static_cast<std::uint32_t>(size - 4);
    std::uint32_t actual = 0;
    const bool bswap = little != (DDSRT_ENDIAN == DDSRT_LITTLE_ENDIAN);
    if (!dds_stream_normalize(buffer.data(), payload_size, bswap, xcdr_version, &type_, false,
                              &actual)) {
      return false;
    }
    dds_istream_t in;
    dds_istream_init(&in, actual, buffer.data(), xcdr_version);
    T sample{};
    FUZZ_CHECK(sizeof sample == desc_->m_size, "the descriptor is T's");
    dds_stream_read_sample(&in, &sample, &type_);
    visit(static_cast<const T&>(sample));
    dds_stream_free_sample(&sample, desc_->m_ops);
    return true;
  }

 private:
  const dds_topic_descriptor_t* desc_;
  ddsi_sertype_default type_{};
};

}  // namespace swarm::fuzz
