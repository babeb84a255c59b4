#include "swarm/dds/listener.hpp"

#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "swarm/dds/error.hpp"

namespace swarm::dds {

namespace {
struct ListenerDeleter {
  void operator()(dds_listener_t* l) const noexcept { dds_delete_listener(l); }
};
}  // namespace

DataAvailable::DataAvailable(dds_entity_t reader, std::function<void()> callback)
    : reader_(reader), callback_(std::move(callback)) {
  calls_.store(0, std::memory_order_release);  // everything above, before the first call
  // dds_set_listener copies the callbacks, so the listener object lives only for this call.
  const std::unique_ptr<dds_listener_t, ListenerDeleter> listener(dds_create_listener(this));
  dds_lset_data_available(listener.get(), &DataAvailable::OnDataAvailable);
  Check(dds_set_listener(reader_, listener.get()), "dds_set_listener");
}

DataAvailable::~DataAvailable() {
  // Waits for a callback in progress (Cyclone's m_cb_pending_count) before it returns.
  const dds_return_t rc = dds_set_listener(reader_, nullptr);
  if (rc < 0) {
    const std::string msg = std::string("dds_set_listener(") + std::to_string(reader_) +
                            ", null) failed: " + dds_strretcode(-rc);
    LogFailure(msg.c_str());
  }
  calls_.load(std::memory_order_acquire);  // the last call, before what the owner destroys next
}

void DataAvailable::OnDataAvailable(dds_entity_t, void* self) {
  static_cast<DataAvailable*>(self)->Invoke();
}

void DataAvailable::Invoke() noexcept {
  calls_.load(std::memory_order_acquire);
  try {
    callback_();
  } catch (const std::exception& e) {
    Keep(e.what());
  } catch (...) {
    Keep("unknown exception");
  }
  calls_.fetch_add(1, std::memory_order_release);
}

void DataAvailable::Keep(const char* what) noexcept {
  // Never into Cyclone's C frames: kept for the owner's thread (Rethrow), logged once here.
  const std::lock_guard lock(failure_mu_);
  if (failure_) return;
  failure_ = std::current_exception();
  const std::string msg = std::string("data-available callback failed: ") + what;
  LogFailure(msg.c_str());
}

void DataAvailable::Rethrow() const {
  const std::lock_guard lock(failure_mu_);
  if (failure_) std::rethrow_exception(failure_);
}

}  // namespace swarm::dds
