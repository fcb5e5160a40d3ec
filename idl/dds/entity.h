#pragma once
// RAII ownership of one Cyclone entity handle. Deleting an entity deletes its children, so a
// parent must outlive the C++ objects of its children only in the sense that deleting a child
// twice is harmless here: dds_delete of an already-deleted handle returns an error we ignore.

#include <utility>

#include <dds/dds.h>

namespace kvp::dds {

/// Owns a dds_entity_t; move-only. Thread safety: as Cyclone's entity calls (thread-safe), but
/// moving or destroying an Entity while another thread uses it is a race.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept {
    if (this != &other) {
      reset();
      handle_ = std::exchange(other.handle_, 0);
    }
    return *this;
  }
  ~Entity() { reset(); }

  dds_entity_t get() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }

  void reset() {
    if (handle_ > 0) (void)dds_delete(handle_);
    handle_ = 0;
  }

 private:
  dds_entity_t handle_ = 0;
};

}  // namespace kvp::dds
