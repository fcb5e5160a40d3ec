#include "idl/dds/waitset.h"

namespace kvp::dds {

Result<WaitSet> WaitSet::create(const Participant& participant) {
  WaitSet ws;
  auto w = check_entity(dds_create_waitset(participant.handle()), "dds_create_waitset");
  if (!w) return std::unexpected(w.error());
  ws.waitset_ = Entity(*w);
  auto g =
      check_entity(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition");
  if (!g) return std::unexpected(g.error());
  ws.guard_ = Entity(*g);
  if (auto ok = check(dds_waitset_attach(ws.waitset_.get(), ws.guard_.get(), kWakeToken),
                      "dds_waitset_attach guard");
      !ok)
    return std::unexpected(ok.error());
  return ws;
}

Result<void> WaitSet::attach_reader(dds_entity_t reader, intptr_t token) {
  if (auto ok = check(
          dds_set_status_mask(reader, DDS_DATA_AVAILABLE_STATUS | DDS_LIVELINESS_CHANGED_STATUS |
                                          DDS_SUBSCRIPTION_MATCHED_STATUS),
          "dds_set_status_mask");
      !ok)
    return ok;
  auto ok = check(dds_waitset_attach(waitset_.get(), reader, token), "dds_waitset_attach");
  if (ok) readers_.push_back(reader);
  return ok;
}

Result<std::vector<intptr_t>> WaitSet::wait(std::chrono::nanoseconds timeout) {
  std::vector<dds_attach_t> triggered(16);
  const dds_return_t n = dds_waitset_wait(waitset_.get(), triggered.data(), triggered.size(),
                                          static_cast<dds_duration_t>(timeout.count()));
  if (n < 0) return std::unexpected(make_error(n, "dds_waitset_wait"));
  for (dds_entity_t r : readers_) {
    (void)dds_get_liveliness_changed_status(r, nullptr);
    (void)dds_get_subscription_matched_status(r, nullptr);
  }
  std::vector<intptr_t> out;
  for (int i = 0; i < n && i < static_cast<int>(triggered.size()); ++i) {
    out.push_back(static_cast<intptr_t>(triggered[i]));
  }
  return out;
}

void WaitSet::wake() { (void)dds_set_guardcondition(guard_.get(), true); }
void WaitSet::reset_wake() { (void)dds_set_guardcondition(guard_.get(), false); }

}  // namespace kvp::dds
