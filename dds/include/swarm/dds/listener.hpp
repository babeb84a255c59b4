#pragma once
/// @file DataAvailable: act on a reader's samples on the Cyclone thread that delivers them.
///
/// A waitset loop costs two thread wake-ups per sample: Cyclone's receive thread stores it and
/// signals the waitset, then the loop's thread wakes and takes it. A data-available listener
/// runs on the receive thread itself, so the sample is acted on without the second wake-up
/// (docs/benchmarks.md, "Issue 15"). The price is concurrency: the callback runs on a Cyclone
/// thread while the owner's own thread goes on, so whatever both touch needs a lock, and a slow
/// callback holds up every later sample the thread would deliver.

#include <dds/dds.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>

#include "swarm/dds/entity.hpp"
#include "swarm/dds/pubsub.hpp"

namespace swarm::dds {

/// Calls `callback()` each time samples arrive at one reader, on the Cyclone thread that
/// delivers them (on one host: a receive thread). Cyclone never runs it twice at once for one
/// reader; it may run at the same time as the owner's thread and as other readers' callbacks.
/// The callback should take what it needs (Reader::take), must not block for long, and must not
/// delete this object or the reader. An exception it throws is kept (the first one) and
/// rethrown by Rethrow(), so the owner's thread can fail as if it had thrown there.
///
/// Samples that arrived before construction do not call it: call Drain() once after
/// constructing. Destruction (or the owner's reset of a std::optional holding it) removes the
/// listener and waits until a call in progress returns, so it must not happen while holding a
/// lock the callback takes; destroy it before the reader (declare it after) and before the state
/// the callback uses. A reader with a DataAvailable should not stay attached to a WaitSet: its
/// read condition still fires for every sample, waking that thread for nothing. Not copyable or
/// movable (Cyclone holds its address).
class DataAvailable {
 public:
  template <class T>
  DataAvailable(const Reader<T>& reader, std::function<void()> callback)
      : DataAvailable(reader.handle(), std::move(callback)) {}
  /// For an untyped reader (a built-in topic's, e.g. DCPSParticipant).
  DataAvailable(const Entity& reader, std::function<void()> callback)
      : DataAvailable(reader.handle(), std::move(callback)) {}
  ~DataAvailable();
  DataAvailable(const DataAvailable&) = delete;
  DataAvailable& operator=(const DataAvailable&) = delete;

  /// Calls the callback on this thread (what arrived before construction); the same rules and
  /// exception handling as a call from Cyclone.
  void Drain() { Invoke(); }
  /// Rethrows the first exception the callback threw, if any.
  void Rethrow() const;

 private:
  DataAvailable(dds_entity_t reader, std::function<void()> callback);
  static void OnDataAvailable(dds_entity_t reader, void* self);
  void Invoke() noexcept;
  /// Inside a catch block: keeps the exception being handled if it is the first.
  void Keep(const char* what) noexcept;

  dds_entity_t reader_;
  std::function<void()> callback_;
  /// Orders, for ThreadSanitizer, what Cyclone's own locks already order but TSan cannot see
  /// in Debian's uninstrumented libddsc (scripts/tsan.supp): construction before the first
  /// call, each call before the next (on whichever Cyclone thread), the last call before
  /// destruction. Released at the end of each call, acquired at the start and in the destructor.
  std::atomic<std::uint64_t> calls_{0};
  mutable std::mutex failure_mu_;
  std::exception_ptr failure_;  // guarded by failure_mu_
};

}  // namespace swarm::dds
