#include "swarm/dds/qos.hpp"

#include <utility>

#include "swarm/dds/error.hpp"

namespace swarm::dds {

dds_duration_t ToDds(Duration d) noexcept {
  if (d >= Duration::max() || d.count() >= DDS_INFINITY) return DDS_INFINITY;
  return d.count() < 0 ? 0 : static_cast<dds_duration_t>(d.count());
}

Qos::~Qos() {
  if (qos_) dds_delete_qos(qos_);
}
Qos::Qos(const Qos& other) : qos_(other.qos_ ? dds_create_qos() : nullptr) {
  if (qos_) Check(dds_copy_qos(qos_, other.qos_), "dds_copy_qos");
}
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) {
    Qos copy(other);
    std::swap(qos_, copy.qos_);
  }
  return *this;
}
Qos::Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
Qos& Qos::operator=(Qos&& other) noexcept {
  std::swap(qos_, other.qos_);
  return *this;
}

dds_qos_t* Qos::mut() {
  if (!qos_) qos_ = dds_create_qos();
  return qos_;
}

Qos& Qos::reliable(Duration max_blocking) {
  dds_qset_reliability(mut(), DDS_RELIABILITY_RELIABLE, ToDds(max_blocking));
  return *this;
}
Qos& Qos::best_effort() {
  dds_qset_reliability(mut(), DDS_RELIABILITY_BEST_EFFORT, 0);
  return *this;
}
Qos& Qos::keep_last(int32_t depth) {
  if (depth < 1)
    throw Error("dds_qset_history", DDS_RETCODE_BAD_PARAMETER,
                "keep_last depth " + std::to_string(depth) + " < 1");
  dds_qset_history(mut(), DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}
Qos& Qos::keep_all() {
  dds_qset_history(mut(), DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}
Qos& Qos::volatile_durability() {
  dds_qset_durability(mut(), DDS_DURABILITY_VOLATILE);
  return *this;
}
Qos& Qos::transient_local(int32_t history_depth) {
  dds_qset_durability(mut(), DDS_DURABILITY_TRANSIENT_LOCAL);
  // Cyclone keeps the durability service's history (default keep-last 1) for late joiners.
  dds_qset_durability_service(mut(), 0, DDS_HISTORY_KEEP_LAST, history_depth, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return *this;
}
Qos& Qos::deadline(Duration period) {
  dds_qset_deadline(mut(), ToDds(period));
  return *this;
}
Qos& Qos::liveliness_automatic(Duration lease) {
  dds_qset_liveliness(mut(), DDS_LIVELINESS_AUTOMATIC, ToDds(lease));
  return *this;
}
Qos& Qos::liveliness_manual_by_topic(Duration lease) {
  dds_qset_liveliness(mut(), DDS_LIVELINESS_MANUAL_BY_TOPIC, ToDds(lease));
  return *this;
}
Qos& Qos::ownership_exclusive() {
  dds_qset_ownership(mut(), DDS_OWNERSHIP_EXCLUSIVE);
  return *this;
}
Qos& Qos::ownership_shared() {
  dds_qset_ownership(mut(), DDS_OWNERSHIP_SHARED);
  return *this;
}
Qos& Qos::ownership_strength(int32_t strength) {
  dds_qset_ownership_strength(mut(), strength);
  return *this;
}
Qos& Qos::userdata(const std::string& data) {
  dds_qset_userdata(mut(), data.data(), data.size());
  return *this;
}
Qos& Qos::partition(const std::vector<std::string>& names) {
  std::vector<const char*> ptrs;
  ptrs.reserve(names.size());
  for (const std::string& n : names) ptrs.push_back(n.c_str());
  dds_qset_partition(mut(), static_cast<uint32_t>(ptrs.size()), ptrs.data());
  return *this;
}
Qos& Qos::property(const std::string& name, const std::string& value) {
  dds_qset_prop(mut(), name.c_str(), value.c_str());
  return *this;
}
Qos& Qos::lifespan(Duration d) {
  dds_qset_lifespan(mut(), ToDds(d));
  return *this;
}

}  // namespace swarm::dds
