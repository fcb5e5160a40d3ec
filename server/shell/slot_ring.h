#pragma once
// The slots under which the server writes each request's plans and statuses: the DDS instance
// key of rt/kvp/plan and rt/kvp/execution_status (idl/README.md, "Keys").
//
// Why slots and not the request id: Cyclone 0.10.2 keeps memory for every distinct key a
// writer ever wrote while a reader was matched (0.3-1.3 KiB per key, freed by no unregister,
// dispose or writer deletion; tests/bench/README.md, "kvp-server"). With request ids as keys
// a long-running server grew without bound; with slots the number of keys is at most
// `kept` + 1 + the most requests live at once.
//
// A live request keeps its slot. A finished one keeps it until more than `kept` requests
// finished after it; then the next new request takes it over. Late joiners thus find every
// live request and at least the last `kept` finished ones.
//
// Not thread-safe: the server's I/O thread owns it.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <unordered_map>

namespace kvp::server {

class SlotRing {
 public:
  explicit SlotRing(size_t kept) : kept_(kept) {}

  /// The request's slot; a request not seen before gets the oldest reusable slot or a new one.
  uint32_t slot(const std::string& request_id);
  /// The request has ended (its terminal status is being written). Repeated calls are no-ops.
  void finished(const std::string& request_id);

  /// Takes over a request's slot from an earlier server run (a standby taking over): the
  /// request keeps the instance its clients read. No-op for a request that has a slot.
  void adopt(const std::string& request_id, uint32_t slot, bool finished);

  /// Distinct slots handed out so far: the number of instances a reader can ever see.
  size_t slots() const { return next_; }
  /// Requests that own a slot now, live or finished.
  size_t owners() const { return owner_.size(); }

 private:
  struct Owner {
    uint32_t slot;
    bool finished;
  };
  size_t kept_;
  uint32_t next_ = 0;
  std::unordered_map<std::string, Owner> owner_;
  std::deque<std::string> finished_;  // request ids in the order they finished, oldest first
};

}  // namespace kvp::server
