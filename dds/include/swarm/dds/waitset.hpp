#pragma once
/// @file WaitSet: block until readers have data or a guard condition fires.

#include <dds/dds.h>

#include <algorithm>
#include <cstddef>
#include <span>
#include <vector>

#include "swarm/dds/entity.hpp"
#include "swarm/dds/pubsub.hpp"
#include "swarm/dds/qos.hpp"

namespace swarm::dds {

/// What WaitSet::wait saw: a view of the waitset's own buffer, valid until its next wait().
/// Timing out is an ordinary outcome, not an error.
struct WaitResult {
  /// The tokens of the conditions that were triggered, in no particular order.
  std::span<const dds_attach_t> fired;
  bool timed_out() const noexcept { return fired.empty(); }
  bool contains(dds_attach_t token) const noexcept {
    return std::find(fired.begin(), fired.end(), token) != fired.end();
  }
};

/// A waitset in a participant. Each attached condition may carry a caller-chosen token that
/// wait() reports when it fires (most loops only need to wake, and take from every reader).
/// Conditions deleted while attached (e.g. with their reader) detach themselves. wait() does not
/// allocate. Move-only.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);

  /// Fires while `reader` holds samples (its read condition).
  template <class T>
  void attach(const Reader<T>& reader, dds_attach_t token = 0) {
    attach_entity(reader.read_condition(), token);
  }
  void attach(const GuardCondition& guard, dds_attach_t token = 0) {
    attach_entity(guard.handle(), token);
  }
  /// Fires when the set of writers matched to `reader` changes, so a loop waiting for its
  /// peers need not poll. Narrows the reader's status mask to that status (listeners still
  /// run: Cyclone calls them whatever the mask). The status stays triggered until read:
  /// every wake must call reader.matched_publications().
  template <class T>
  void attach_matched(const Reader<T>& reader, dds_attach_t token = 0) {
    attach_matched_entity(reader.handle(), token);
  }
  template <class T>
  void detach(const Reader<T>& reader) {
    detach_entity(reader.read_condition());
  }
  void detach(const GuardCondition& guard) { detach_entity(guard.handle()); }

  /// Blocks until at least one attached condition is triggered or `timeout` passes
  /// (Duration::max() waits forever). Returns immediately if one is already triggered.
  WaitResult wait(Duration timeout);

  /// Low level: attach/detach any condition or entity handle.
  void attach_entity(dds_entity_t entity, dds_attach_t token);
  void attach_matched_entity(dds_entity_t reader, dds_attach_t token);
  void detach_entity(dds_entity_t entity);

  dds_entity_t handle() const noexcept { return entity_.handle(); }

 private:
  Entity entity_;
  std::vector<dds_attach_t> fired_;  // one slot per attached condition, sized by attach
};

}  // namespace swarm::dds
