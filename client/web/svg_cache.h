#pragma once
// SVGs of plan revisions, rendered once per content (Graphviz's library, client/render_image.h)
// and kept in a cache bounded by bytes (least recently used out first). A revision is keyed on
// (request id, revision) and holds the picture of one plan_hash: when the source's plan of that
// revision has another hash (the server republished it, e.g. with the robots dispatch chose),
// the next get() renders it again and replaces the old picture. A background thread renders
// the revisions announced with prefetch(), so that a page asking for a new revision's SVG
// usually gets it at once; get() renders on the caller's thread when it is not there yet, and
// two callers wanting the same revision wait for one rendering.
//
// Thread safety: every method may be called from any thread. Ownership: the cache owns its
// thread; the plan source must outlive it.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include "client/error.h"
#include "client/web/plan_hash.h"

namespace kvp::client::web {

class SvgCache {
 public:
  /// Gives the stored plan of (request id, revision) and its hash (plan null when not held).
  /// Called without the cache's lock held.
  using PlanSource = std::function<HeldPlan(const std::string&, uint32_t)>;
  struct Svg {
    std::shared_ptr<const std::string> text;
    uint64_t hash = 0;  // plan_hash of the plan it shows
  };

  explicit SvgCache(PlanSource source, size_t max_bytes = 64u << 20);
  SvgCache(const SvgCache&) = delete;
  SvgCache& operator=(const SvgCache&) = delete;
  ~SvgCache();

  /// The SVG of the revision's current plan (with the contract ids, svg_ids.h);
  /// kInvalidArgument when the plan is not held, kTool when Graphviz fails.
  Result<Svg> get(const std::string& id, uint32_t revision);
  /// Queues a background rendering.
  void prefetch(const std::string& id, uint32_t revision);

  size_t bytes() const;
  size_t renders() const;  // renderings done (a cache hit renders nothing)

 private:
  using Key = std::pair<std::string, uint32_t>;
  void run();

  PlanSource source_;
  size_t max_bytes_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  struct Entry {
    Svg svg;
    std::list<Key>::iterator lru;
  };
  void erase_locked(std::map<Key, Entry>::iterator it);

  std::map<Key, Entry> entries_;
  std::list<Key> lru_;  // front: most recently used
  std::set<Key> rendering_;
  std::deque<Key> queue_;
  size_t bytes_ = 0;
  size_t renders_ = 0;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace kvp::client::web
