#include "swarm/dds/waitset.hpp"

#include <algorithm>

#include "swarm/dds/error.hpp"

namespace swarm::dds {

WaitSet::WaitSet(const Participant& participant)
    : entity_(dds_create_waitset(participant.handle()), "dds_create_waitset") {}

void WaitSet::attach_entity(dds_entity_t entity, dds_attach_t token) {
  Check(dds_waitset_attach(entity_.handle(), entity, token), "dds_waitset_attach");
  fired_.resize(fired_.size() + 1);
}

void WaitSet::attach_matched_entity(dds_entity_t reader, dds_attach_t token) {
  Check(dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS), "dds_set_status_mask");
  attach_entity(reader, token);
}

void WaitSet::detach_entity(dds_entity_t entity) {
  Check(dds_waitset_detach(entity_.handle(), entity), "dds_waitset_detach");
  if (fired_.size() > 1) fired_.pop_back();
}

WaitResult WaitSet::wait(Duration timeout) {
  if (fired_.empty()) fired_.resize(1);  // dds_waitset_wait needs room for one
  const dds_return_t n =
      Check(dds_waitset_wait(entity_.handle(), fired_.data(), fired_.size(), ToDds(timeout)),
            "dds_waitset_wait");
  return WaitResult{std::span<const dds_attach_t>(
      fired_.data(), std::min<std::size_t>(static_cast<std::size_t>(n), fired_.size()))};
}

}  // namespace swarm::dds
