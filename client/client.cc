#include "client/client.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <set>
#include <thread>
#include <unordered_map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "idl/dds/participant.h"
#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "idl/msg/time.h"
#include "idl/msg/validate.h"

namespace kvp::client {
namespace {

using namespace std::chrono_literals;

using Clock = std::chrono::steady_clock;
using detail::RequestState;

// The background thread re-checks time-outs at least this often.
constexpr auto kMaxWait = std::chrono::milliseconds(50);
// Bound of the caches of requests heard of (statuses and plans of anyone's requests): several
// times what the server keeps on the wire for late joiners (200 by default).
constexpr size_t kCacheLimit = 1024;

enum Token : intptr_t { kPlanToken = 1, kStatusToken = 2 };

std::string make_client_id() {
  char host[64] = {};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  std::random_device rd;
  return fmt::format("kvp-{}-{}-{:04x}", host[0] ? host : "host", getpid(), rd() & 0xffff);
}

Error dds_error(const dds::Error& e) { return Error{ErrorCode::kDds, e.message}; }

void run_all(const RequestState::Deferred& deferred) {
  for (const auto& f : deferred) f();
}

bool earlier(const msg::Time& a, const msg::Time& b) {
  return a.sec != b.sec ? a.sec < b.sec : a.nanosec < b.nanosec;
}

}  // namespace

struct Client::Impl {
  dds::Participant participant;
  dds::Reader<msg::Plan> plans;
  dds::Reader<msg::ExecutionStatus> statuses;
  dds::Writer<msg::PlanRequest> requests;
  dds::Writer<msg::Cancel> cancels;
  dds::WaitSet waitset;

  std::atomic<bool> stop{false};
  std::atomic<uint64_t> counter{0};

  mutable std::mutex mutex;  // guards everything below
  bool stopped = false;      // new requests are refused
  bool drained = false;      // pending requests were ended with kShutdown
  struct Tracked {
    std::shared_ptr<RequestState> state;
    bool own = false;           // sent by this client: dispose its PlanRequest_ instance when done
    std::string key_client_id;  // own: the instance key (client_id, slot) it was sent under
    uint32_t slot = 0;
  };
  std::multimap<std::string, Tracked> tracked;         // seeded, receive samples
  std::vector<std::shared_ptr<RequestState>> to_seed;  // follow(): seeded by the thread first
  std::map<std::string, RequestInfo> known;
  std::map<std::string, msg::ExecutionStatus> last_status;
  std::map<std::string, msg::Plan> last_plan;
  std::set<std::string> writers_lost;  // requests whose status instance has no writer left
  // The request each status slot (the instance key) last carried: an instance-state change
  // (the server gone) has only the key, so this names the request it is about.
  std::unordered_map<uint32_t, std::string> slot_request;
  // PlanRequest_ slots of ended requests, reused by the next ones: the writer's keys stay as
  // many as the most requests this client had open at once (idl/README.md, "Keys").
  std::vector<uint32_t> free_slots;
  uint32_t next_slot = 0;

  void trim_caches_locked();
};

void Client::Impl::trim_caches_locked() {
  while (known.size() > kCacheLimit) {
    // Forget the request with the oldest status stamp, finished ones first.
    auto victim = known.begin();
    for (auto it = known.begin(); it != known.end(); ++it) {
      const bool it_done = msg::is_terminal(it->second.state);
      const bool v_done = msg::is_terminal(victim->second.state);
      if (it_done != v_done ? it_done : earlier(it->second.stamp, victim->second.stamp))
        victim = it;
    }
    last_status.erase(victim->first);
    writers_lost.erase(victim->first);
    last_plan.erase(victim->first);
    known.erase(victim);
  }
  while (last_plan.size() > kCacheLimit) last_plan.erase(last_plan.begin());
}

Client::Client(ClientOptions options) : options_(std::move(options)) {}

Result<std::unique_ptr<Client>> Client::create(ClientOptions options) {
  if (options.domain_id > 230) {
    return fail(ErrorCode::kInvalidArgument,
                fmt::format("domain id {} is out of range 0..230", options.domain_id));
  }
  if (options.client_id.empty()) options.client_id = make_client_id();
  auto participant =
      dds::Participant::create({.domain_id = options.domain_id, .config = options.dds_config});
  if (!participant) return std::unexpected(dds_error(participant.error()));
  auto plans = dds::Reader<msg::Plan>::create(*participant);
  if (!plans) return std::unexpected(dds_error(plans.error()));
  auto statuses = dds::Reader<msg::ExecutionStatus>::create(*participant);
  if (!statuses) return std::unexpected(dds_error(statuses.error()));
  auto requests = dds::Writer<msg::PlanRequest>::create(*participant);
  if (!requests) return std::unexpected(dds_error(requests.error()));
  auto cancels = dds::Writer<msg::Cancel>::create(*participant);
  if (!cancels) return std::unexpected(dds_error(cancels.error()));
  auto waitset = dds::WaitSet::create(*participant);
  if (!waitset) return std::unexpected(dds_error(waitset.error()));
  if (auto ok = waitset->attach_reader(plans->handle(), kPlanToken); !ok)
    return std::unexpected(dds_error(ok.error()));
  if (auto ok = waitset->attach_reader(statuses->handle(), kStatusToken); !ok)
    return std::unexpected(dds_error(ok.error()));

  std::unique_ptr<Client> client(new Client(std::move(options)));
  client->impl_.reset(new Impl{std::move(*participant), std::move(*plans), std::move(*statuses),
                               std::move(*requests), std::move(*cancels), std::move(*waitset)});
  client->thread_ = std::thread([c = client.get()] { c->run(); });
  return client;
}

Client::~Client() { shutdown(); }

void Client::shutdown() {
  if (!impl_) return;
  impl_->stop = true;
  impl_->waitset.wake();
  // From a callback (the background thread itself): the thread stops after the callback; the
  // destructor joins it and ends pending requests.
  if (std::this_thread::get_id() == thread_.get_id()) {
    std::lock_guard lock(impl_->mutex);
    impl_->stopped = true;
    return;
  }
  if (thread_.joinable()) thread_.join();
  std::vector<std::shared_ptr<RequestState>> pending;
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->drained) return;
    impl_->drained = true;
    impl_->stopped = true;
    for (auto& [id, t] : impl_->tracked) pending.push_back(t.state);
    pending.insert(pending.end(), impl_->to_seed.begin(), impl_->to_seed.end());
    impl_->tracked.clear();
    impl_->to_seed.clear();
  }
  for (auto& state : pending) {
    run_all(state->fail(Error{
        ErrorCode::kShutdown,
        fmt::format("the client was shut down before request {} ended", state->request_id_)}));
  }
}

Result<RequestHandle> Client::request(msg::PlanRequest request, Callbacks callbacks,
                                      std::optional<Timeouts> timeouts) {
  if (request.client_id.empty()) request.client_id = options_.client_id;
  if (request.request_id.empty()) {
    request.request_id = fmt::format("{}/{}", options_.client_id, ++impl_->counter);
  }
  if (request.stamp == msg::Time{}) request.stamp = msg::now();
  if (auto ok = msg::validate(request); !ok) {
    return fail(ErrorCode::kInvalidArgument, "invalid request: " + ok.error());
  }
  auto state = std::make_shared<RequestState>(request.request_id, std::move(callbacks),
                                              timeouts.value_or(options_.timeouts));
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->stopped) return fail(ErrorCode::kShutdown, "the client is shut down");
    auto [first, last] = impl_->tracked.equal_range(request.request_id);
    for (auto it = first; it != last; ++it) {
      if (it->second.own && !it->second.state->done()) {
        return fail(ErrorCode::kInvalidArgument,
                    fmt::format("request id {} is already in use", request.request_id));
      }
    }
    // Forget what an earlier request with this id said, so that it is not mistaken for news.
    impl_->last_status.erase(request.request_id);
    impl_->last_plan.erase(request.request_id);
    impl_->known.erase(request.request_id);
    impl_->writers_lost.erase(request.request_id);
    if (impl_->free_slots.empty()) {
      request.slot = impl_->next_slot++;
    } else {
      request.slot = impl_->free_slots.back();
      impl_->free_slots.pop_back();
    }
    impl_->tracked.emplace(request.request_id,
                           Impl::Tracked{state, true, request.client_id, request.slot});
  }
  if (auto ok = impl_->requests.write(request); !ok) {
    // Ends the request: the I/O thread then releases its slot like any other's.
    run_all(state->fail(dds_error(ok.error())));
    return std::unexpected(dds_error(ok.error()));
  }
  return RequestHandle(state);
}

Result<void> Client::cancel(const std::string& request_id, std::string reason,
                            std::chrono::milliseconds match_timeout) {
  msg::Cancel c{request_id, options_.client_id, std::move(reason), msg::now()};
  if (auto ok = msg::validate(c); !ok) {
    return fail(ErrorCode::kInvalidArgument, "invalid cancel: " + ok.error());
  }
  // A request is named by (client_id, request_id): a cancel names the client that sent it.
  // This client's own request, or one whose status was heard (`kvp cancel` from another
  // process), or, while none was heard yet, this client's id.
  // The server's transient-local statuses arrive soon after matching: a few seconds at most.
  const auto deadline =
      std::chrono::steady_clock::now() + std::min<std::chrono::milliseconds>(match_timeout, 3s);
  for (;;) {
    {
      std::lock_guard lock(impl_->mutex);
      if (impl_->stopped) return fail(ErrorCode::kShutdown, "the client is shut down");
      bool found = false;
      auto [first, last] = impl_->tracked.equal_range(request_id);
      for (auto it = first; it != last; ++it) {
        if (it->second.own) {
          c.client_id = it->second.key_client_id;
          found = true;
        }
      }
      if (auto k = impl_->known.find(request_id); !found && k != impl_->known.end()) {
        c.client_id = k->second.client_id;
        found = true;
      }
      if (found || std::chrono::steady_clock::now() >= deadline) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  // Transient-local history dies with the writer: give the server's reader a chance to match
  // so that a cancel from a process that exits right away still arrives.
  (void)impl_->cancels.wait_for_readers(1, match_timeout);
  if (auto ok = impl_->cancels.write(c); !ok) return std::unexpected(dds_error(ok.error()));
  return {};
}

Result<RequestHandle> Client::follow(const std::string& request_id, Callbacks callbacks,
                                     std::optional<Timeouts> timeouts) {
  if (auto ok = msg::validate(msg::Cancel{request_id, "", "", {}}); !ok) {
    return fail(ErrorCode::kInvalidArgument, "invalid request id: " + ok.error());
  }
  auto state = std::make_shared<RequestState>(request_id, std::move(callbacks),
                                              timeouts.value_or(options_.timeouts));
  {
    std::lock_guard lock(impl_->mutex);
    if (impl_->stopped) return fail(ErrorCode::kShutdown, "the client is shut down");
    impl_->to_seed.push_back(state);
  }
  impl_->waitset.wake();
  return RequestHandle(state);
}

std::vector<RequestInfo> Client::requests() const {
  std::vector<RequestInfo> out;
  {
    std::lock_guard lock(impl_->mutex);
    for (const auto& [id, info] : impl_->known) {
      out.push_back(info);
      out.back().has_plan = impl_->last_plan.contains(id);
    }
  }
  std::sort(out.begin(), out.end(),
            [](const RequestInfo& a, const RequestInfo& b) { return earlier(b.stamp, a.stamp); });
  return out;
}

std::optional<msg::Plan> Client::latest_plan(const std::string& request_id) const {
  std::lock_guard lock(impl_->mutex);
  auto it = impl_->last_plan.find(request_id);
  if (it == impl_->last_plan.end()) return std::nullopt;
  return it->second;
}

bool Client::wait_for_server(std::chrono::milliseconds timeout) const {
  const auto end = Clock::now() + timeout;
  do {
    auto n = impl_->statuses.matched_writers();
    if (n && *n > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  } while (Clock::now() < end);
  return false;
}

void Client::run() {
  Impl& im = *impl_;
  while (!im.stop) {
    // Wait until data arrives, the next time-out is due, or at most kMaxWait.
    auto timeout = std::chrono::duration_cast<std::chrono::nanoseconds>(kMaxWait);
    {
      std::lock_guard lock(im.mutex);
      const auto now = Clock::now();
      for (const auto& [id, t] : im.tracked) {
        if (auto d = t.state->next_deadline()) {
          timeout = std::clamp(std::chrono::duration_cast<std::chrono::nanoseconds>(*d - now),
                               std::chrono::nanoseconds(0), timeout);
        }
      }
      if (!im.to_seed.empty()) timeout = std::chrono::nanoseconds(0);
    }
    auto woke = im.waitset.wait(timeout);
    im.waitset.reset_wake();
    if (im.stop) break;
    if (!woke) {
      spdlog::warn("kvp client: {}", woke.error().message);
      std::this_thread::sleep_for(kMaxWait);
    }
    // Reading the statuses clears them, or the waitset would keep triggering on them.
    (void)im.plans.liveliness();
    (void)im.plans.matched_writers();
    (void)im.statuses.liveliness();
    (void)im.statuses.matched_writers();

    std::vector<std::function<void()>> work;  // run outside the lock, in order
    auto add = [&work](RequestState::Deferred d) {
      for (auto& f : d) work.push_back(std::move(f));
    };

    // 1. Seed follow()ers from what was heard already; from now on they receive every sample.
    std::vector<std::pair<std::shared_ptr<RequestState>,
                          std::pair<std::optional<msg::Plan>, std::optional<msg::ExecutionStatus>>>>
        seeds;
    std::vector<std::shared_ptr<RequestState>> lost_seeds;
    {
      std::lock_guard lock(im.mutex);
      for (auto& state : im.to_seed) {
        const auto& id = state->request_id_;
        std::optional<msg::Plan> plan;
        std::optional<msg::ExecutionStatus> status;
        if (im.writers_lost.contains(id)) lost_seeds.push_back(state);
        if (auto it = im.last_plan.find(id); it != im.last_plan.end()) plan = it->second;
        if (auto it = im.last_status.find(id); it != im.last_status.end()) status = it->second;
        seeds.push_back({state, {std::move(plan), std::move(status)}});
        im.tracked.emplace(id, Impl::Tracked{state, false});
      }
      im.to_seed.clear();
    }
    for (auto& [state, seed] : seeds) {
      if (seed.first) add(state->on_plan(*seed.first));
      if (seed.second) add(state->on_status(*seed.second));
    }
    // The server of an unfinished request heard of earlier is gone: nothing more will come.
    for (auto& state : lost_seeds) add(state->on_writers_lost());

    // 2. Plans, then statuses (a terminal status waits briefly for its plan anyway).
    // The handles a sample about request `id` of client `client` goes to: a request is named
    // by (client_id, request_id), so an own request never takes another client's sample under
    // the same id. Followers (follow()) name only the id. `client` empty: a sample without it
    // (an instance-state change), for everyone tracking the id.
    auto targets = [&im](const std::string& id, const std::string& client) {
      std::vector<std::shared_ptr<RequestState>> out;
      auto [first, last] = im.tracked.equal_range(id);
      for (auto it = first; it != last; ++it) {
        if (it->second.own && !client.empty() && client != it->second.key_client_id) continue;
        out.push_back(it->second.state);
      }
      return out;
    };
    for (;;) {
      auto samples = im.plans.take();
      if (!samples || samples->empty()) break;
      for (auto& s : *samples) {
        std::vector<std::shared_ptr<RequestState>> to;
        {
          std::lock_guard lock(im.mutex);
          const auto& id = s.data.request_id;
          if (s.info.valid_data) {
            auto& cached = im.last_plan[id];
            if (cached.request_id.empty() || s.data.revision >= cached.revision) cached = s.data;
            if (auto k = im.known.find(id); k != im.known.end()) k->second.has_plan = true;
          }
          to = targets(id, s.info.valid_data ? s.data.client_id : std::string());
        }
        for (auto& state : to) {
          if (s.info.valid_data) add(state->on_plan(s.data));
        }
      }
      if (samples->size() < 64) break;
    }
    for (;;) {
      auto samples = im.statuses.take();
      if (!samples || samples->empty()) break;
      for (auto& s : *samples) {
        std::vector<std::shared_ptr<RequestState>> to;
        const bool writers_gone = s.info.instance_state != DDS_IST_ALIVE;
        {
          std::lock_guard lock(im.mutex);
          if (s.info.valid_data) {
            im.slot_request[s.data.slot] = s.data.request_id;
          } else if (auto it = im.slot_request.find(s.data.slot); it != im.slot_request.end()) {
            s.data.request_id = it->second;
          }
          const auto& id = s.data.request_id;
          if (writers_gone) {
            im.writers_lost.insert(id);
          } else {
            im.writers_lost.erase(id);
          }
          if (s.info.valid_data) {
            im.last_status[id] = s.data;
            im.known[id] = RequestInfo{id,
                                       s.data.client_id,
                                       s.data.state,
                                       s.data.revision,
                                       s.data.progress,
                                       s.data.reason,
                                       s.data.stamp,
                                       im.last_plan.contains(id),
                                       s.data.robot_id,
                                       s.data.queue_position};
            im.trim_caches_locked();
          }
          to = targets(id, s.info.valid_data ? s.data.client_id : std::string());
        }
        for (auto& state : to) {
          if (s.info.valid_data) add(state->on_status(s.data));
          if (writers_gone) add(state->on_writers_lost());
        }
      }
      if (samples->size() < 64) break;
    }

    // 3. Time-outs, and forgetting finished requests.
    {
      std::vector<std::shared_ptr<RequestState>> all;
      {
        std::lock_guard lock(im.mutex);
        for (auto& [id, t] : im.tracked) all.push_back(t.state);
      }
      const auto now = Clock::now();
      for (auto& state : all) add(state->on_tick(now));
      std::lock_guard lock(im.mutex);
      for (auto it = im.tracked.begin(); it != im.tracked.end();) {
        if (it->second.state->done()) {
          // An own request has ended: dispose its instance, so that a server starting later
          // does not take it up from the writer's history, then let the next request reuse the
          // slot. Under the lock, so that a request() that saw the dispose gets the slot.
          if (it->second.own) {
            msg::PlanRequest key;
            key.client_id = it->second.key_client_id;
            key.slot = it->second.slot;
            (void)im.requests.dispose(key);
            im.free_slots.push_back(key.slot);
          }
          it = im.tracked.erase(it);
        } else {
          ++it;
        }
      }
    }
    for (auto& f : work) f();
  }
}

}  // namespace kvp::client
