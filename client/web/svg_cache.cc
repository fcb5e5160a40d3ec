#include "client/web/svg_cache.h"

#include <fmt/format.h>

#include "client/render_image.h"
#include "client/web/svg_ids.h"

namespace kvp::client::web {

SvgCache::SvgCache(PlanSource source, size_t max_bytes)
    : source_(std::move(source)), max_bytes_(max_bytes) {
  thread_ = std::thread([this] { run(); });
}

SvgCache::~SvgCache() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

Result<std::shared_ptr<const std::string>> SvgCache::get(const std::string& id, uint32_t revision) {
  const Key key{id, revision};
  {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !rendering_.contains(key) || stop_; });
    if (auto it = entries_.find(key); it != entries_.end()) {
      lru_.splice(lru_.begin(), lru_, it->second.second);
      return it->second.first;
    }
    rendering_.insert(key);
  }
  // Render without the lock: Graphviz takes seconds on a plan of thousands of steps.
  Result<std::shared_ptr<const std::string>> result;
  auto plan = source_(id, revision);
  if (!plan) {
    result = std::unexpected(Error{ErrorCode::kInvalidArgument,
                                   fmt::format("no plan revision {} of {} is held", revision, id)});
  } else if (auto svg = render_svg(*plan); !svg) {
    result = std::unexpected(svg.error());
  } else {
    result = std::make_shared<const std::string>(compact_svg(*svg));
  }
  {
    std::lock_guard lock(mutex_);
    rendering_.erase(key);
    if (result) {
      ++renders_;
      lru_.push_front(key);
      entries_[key] = {*result, lru_.begin()};
      bytes_ += (*result)->size();
      while (bytes_ > max_bytes_ && lru_.size() > 1) {
        auto victim = entries_.find(lru_.back());
        bytes_ -= victim->second.first->size();
        entries_.erase(victim);
        lru_.pop_back();
      }
    }
  }
  cv_.notify_all();
  return result;
}

void SvgCache::prefetch(const std::string& id, uint32_t revision) {
  {
    std::lock_guard lock(mutex_);
    if (queue_.size() >= 256) queue_.pop_front();  // a burst of plans: the newest matter
    queue_.emplace_back(id, revision);
  }
  cv_.notify_all();
}

void SvgCache::run() {
  while (true) {
    Key key;
    {
      std::unique_lock lock(mutex_);
      cv_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      key = std::move(queue_.front());
      queue_.pop_front();
      if (entries_.contains(key)) continue;
    }
    (void)get(key.first, key.second);
  }
}

size_t SvgCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

size_t SvgCache::renders() const {
  std::lock_guard lock(mutex_);
  return renders_;
}

}  // namespace kvp::client::web
