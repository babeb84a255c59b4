#pragma once
/// @file A value-type builder over dds_qos_t.

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::dds {

/// Durations are nanoseconds; anything >= std::chrono::nanoseconds::max() means infinite.
using Duration = std::chrono::nanoseconds;

/// Converts to a dds_duration_t, saturating to DDS_INFINITY.
dds_duration_t ToDds(Duration d) noexcept;

/// A QoS policy set. Unset policies keep Cyclone's defaults (writers reliable, readers
/// best-effort, volatile, keep-last 1, shared ownership). Setters chain:
///   Qos().reliable().keep_last(1).transient_local()
/// Copyable (dds_copy_qos) and movable; a moved-from Qos is the empty set and stays usable.
class Qos {
 public:
  Qos() = default;
  ~Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  Qos(Qos&& other) noexcept;
  Qos& operator=(Qos&& other) noexcept;

  /// Reliable; a writer blocks at most max_blocking when its resource limits are full
  /// (never with keep-last history).
  Qos& reliable(Duration max_blocking = std::chrono::milliseconds(100));
  Qos& best_effort();
  /// Keep the last `depth` samples per instance (depth >= 1).
  Qos& keep_last(int32_t depth);
  Qos& keep_all();
  Qos& volatile_durability();
  /// Writers keep their last `history_depth` samples (per instance) for late-joining
  /// transient-local readers.
  Qos& transient_local(int32_t history_depth = 1);
  /// Expected maximum period between samples of one instance.
  Qos& deadline(Duration period);
  /// DDS_LIVELINESS_AUTOMATIC with the given lease (a dead or frozen process).
  Qos& liveliness_automatic(Duration lease);
  /// DDS_LIVELINESS_MANUAL_BY_TOPIC: each write asserts liveliness (a stuck loop).
  Qos& liveliness_manual_by_topic(Duration lease);
  /// Exclusive ownership: per instance, readers accept samples only from the live writer
  /// with the highest strength. Readers and writers must both set it.
  Qos& ownership_exclusive();
  Qos& ownership_shared();
  /// Writer only: strength for exclusive ownership (higher wins).
  Qos& ownership_strength(int32_t strength);
  /// Samples expire this long after being written.
  Qos& lifespan(Duration d);
  /// USER_DATA: opaque bytes every peer sees in discovery (participants: who this is).
  Qos& userdata(const std::string& data);
  /// PARTITION: the partitions (names, or for readers glob patterns like "robot-*") of the
  /// implicit publisher or subscriber a writer or reader made on a participant gets. Empty:
  /// the default partition "".
  Qos& partition(const std::vector<std::string>& names);
  /// PROPERTY `name` = `value` (participants: e.g. the dds.sec.* DDS Security settings, which
  /// override the domain configuration's Security section for this participant).
  Qos& property(const std::string& name, const std::string& value);

  /// The underlying policy set, owned by this object; nullptr means "all defaults", which
  /// every dds_create_* call accepts.
  const dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* mut();  // creates the set on first use
  dds_qos_t* qos_ = nullptr;
};

}  // namespace swarm::dds
