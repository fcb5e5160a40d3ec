#include "server/shell/slot_ring.h"

namespace kvp::server {

uint32_t SlotRing::slot(const std::string& request_id) {
  if (auto it = owner_.find(request_id); it != owner_.end()) return it->second.slot;
  uint32_t slot = next_;
  if (finished_.size() > kept_) {
    auto oldest = owner_.find(finished_.front());
    slot = oldest->second.slot;
    owner_.erase(oldest);
    finished_.pop_front();
  } else {
    ++next_;
  }
  owner_.emplace(request_id, Owner{slot, false});
  return slot;
}

void SlotRing::adopt(const std::string& request_id, uint32_t slot, bool is_finished) {
  if (owner_.contains(request_id)) return;
  owner_.emplace(request_id, Owner{slot, false});
  if (slot >= next_) next_ = slot + 1;
  if (is_finished) finished(request_id);
}

void SlotRing::finished(const std::string& request_id) {
  auto it = owner_.find(request_id);
  if (it == owner_.end() || it->second.finished) return;
  it->second.finished = true;
  finished_.push_back(request_id);
}

}  // namespace kvp::server
