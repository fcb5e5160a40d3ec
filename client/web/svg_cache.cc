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

void SvgCache::erase_locked(std::map<Key, Entry>::iterator it) {
  bytes_ -= it->second.svg.text->size();
  lru_.erase(it->second.lru);
  entries_.erase(it);
}

Result<SvgCache::Svg> SvgCache::get(const std::string& id, uint32_t revision) {
  const Key key{id, revision};
  // The plan first, outside the cache's lock (the source takes the model's).
  const HeldPlan held = source_(id, revision);
  {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !rendering_.contains(key) || stop_; });
    auto it = entries_.find(key);
    if (!held.plan) {
      // Dropped by the model (bounds): its picture goes too.
      if (it != entries_.end()) erase_locked(it);
      return std::unexpected(Error{ErrorCode::kInvalidArgument,
                                   fmt::format("no plan revision {} of {} is held", revision, id)});
    }
    if (it != entries_.end() && it->second.svg.hash == held.hash) {
      lru_.splice(lru_.begin(), lru_, it->second.lru);
      return it->second.svg;
    }
    rendering_.insert(key);
  }
  // Render without the lock: Graphviz takes seconds on a plan of thousands of steps.
  Result<Svg> result;
  if (auto svg = render_svg(*held.plan); !svg) {
    result = std::unexpected(svg.error());
  } else {
    result = Svg{std::make_shared<const std::string>(compact_svg(*svg)), held.hash};
  }
  {
    std::lock_guard lock(mutex_);
    rendering_.erase(key);
    if (result) {
      ++renders_;
      if (auto old = entries_.find(key); old != entries_.end()) erase_locked(old);
      lru_.push_front(key);
      entries_[key] = {*result, lru_.begin()};
      bytes_ += result->text->size();
      while (bytes_ > max_bytes_ && lru_.size() > 1) erase_locked(entries_.find(lru_.back()));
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
    }
    // A hit costs a lookup; a republished revision (another hash) is rendered again.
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
