#include "server/shell/server.h"

#include <algorithm>
#include <deque>
#include <mutex>
#include <unordered_map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "idl/msg/incarnation.h"
#include "idl/msg/time.h"
#include "idl/msg/validate.h"
#include "server/shell/follower.h"
#include "server/shell/journal.h"
#include "server/shell/request_origin.h"
#include "server/shell/robot_distances.h"
#include "server/shell/slot_ring.h"
#include "server/shell/worker_pool.h"

namespace kvp::server {

struct Server::Impl final : Outbox {
  Impl(ServerConfig cfg, std::shared_ptr<Planner> p, dds::Participant part)
      : config(std::move(cfg)),
        planner(std::move(p)),
        participant(std::move(part)),
        engine(std::make_unique<Engine>(*this, config.engine, config.robots)),
        pool(config.workers) {}

  ServerConfig config;
  std::shared_ptr<Planner> planner;
  dds::Participant participant;
  std::unique_ptr<Engine> engine;  // replaced by a fresh one when this run steps down
  std::optional<dds::Reader<msg::PlanRequest>> requests;
  std::optional<dds::Reader<msg::Cancel>> cancels;
  std::optional<dds::Reader<msg::WorldState>> worlds;
  std::optional<dds::Reader<msg::StepResult>> results;
  std::optional<dds::Reader<msg::AgentStatus>> agents;
  // Written only by the active server: created when this run becomes active, with its epoch as
  // exclusive-ownership strength, and deleted when it steps down.
  std::optional<dds::Writer<msg::Plan>> plans;
  std::optional<dds::Writer<msg::ExecutionStatus>> statuses;
  std::optional<dds::Writer<msg::StepCommand>> commands;
  // Read only while not active: the active server's output, followed.
  std::optional<dds::Reader<msg::Plan>> plans_in;
  std::optional<dds::Reader<msg::ExecutionStatus>> statuses_in;
  std::optional<Leadership> leadership;
  Follower follower{config.engine.finished_kept};
  std::optional<std::chrono::steady_clock::time_point> last_agent_heard;
  SlotRing slots{config.instances_kept};  // the instance key of each request's plan and status
  std::optional<Journal> journal;
  std::optional<Journal::Recovered> recovered;  // read at create(), acted on at start()
  std::optional<dds::WaitSet> waitset;
  RequestOrigins origins{RequestOrigins::Subjects{}};  // who wrote each request (DDS Security)
  ServerCounters* counters = nullptr;

  WorldView world;  // owned by the I/O thread; jobs get a copy
  std::mutex done_mutex;
  std::deque<PlanJobResult> done;  // finished jobs, handed from workers to the I/O thread
  // WorkerPool last: destroyed first, so no job outlives the members it uses.
  WorkerPool pool;

  // --- Outbox (called on the I/O thread by the engine)
  void send_command(const msg::StepCommand& c) override {
    if (!commands) return;  // not active: a standby never commands
    counters->commands.fetch_add(1);
    if (auto ok = commands->write(c); !ok) spdlog::error("step command: {}", ok.error().message);
  }
  static std::string slot_key(const std::string& client_id, const std::string& request_id) {
    return to_string(RequestKey{client_id, request_id});
  }
  void publish_plan(const msg::Plan& p) override {
    if (!plans) return;
    counters->plans.fetch_add(1);
    msg::Plan keyed = p;
    keyed.slot = slots.slot(slot_key(p.client_id, p.request_id));
    if (auto ok = plans->write(keyed); !ok) spdlog::error("plan: {}", ok.error().message);
  }
  void publish_status(const msg::ExecutionStatus& s) override {
    if (!statuses) return;
    // Journaled before it is written: what a restart resumes from is never behind the wire.
    if (journal) {
      const RequestKey key{s.client_id, s.request_id};
      if (msg::is_terminal(s.state)) {
        journal->ended(s, engine->fingerprint(key));
      } else {
        msg::ExecutionStatus keyed = s;
        keyed.slot = slots.slot(slot_key(s.client_id, s.request_id));
        journal->progress(keyed, engine->request(key));
      }
    }
    write_status(s);
  }

  // Writes a status under its request's slot (slot_ring.h).
  void write_status(const msg::ExecutionStatus& s) {
    msg::ExecutionStatus keyed = s;
    const auto key = slot_key(s.client_id, s.request_id);
    keyed.slot = slots.slot(key);
    if (auto ok = statuses->write(keyed); !ok) spdlog::error("status: {}", ok.error().message);
    if (msg::is_terminal(s.state)) slots.finished(key);
    counters->slots.store(slots.slots());
  }

  // What the journal says an earlier run of this server left, acted on when this run becomes
  // active: its finished requests are remembered (and their last status is offered again to late
  // joiners, not journaled again); the ones it was running are resumed from their last journaled
  // progress, unless the wire (a server that was active meanwhile) knows them better.
  void recover(const Journal::Recovered& r, Engine::TimePoint now) {
    for (size_t i = 0; i < r.ended.size(); ++i) {
      auto s = r.ended[i];
      if (engine->status({s.client_id, s.request_id})) continue;
      engine->remember_finished(s, i < r.fingerprints.size() ? r.fingerprints[i] : 0);
      s.stamp = msg::now();
      write_status(s);
    }
    size_t resumed = 0, lost = 0;
    for (size_t i = 0; i < r.interrupted.size(); ++i) {
      auto s = r.interrupted[i];
      const RequestKey key{s.client_id, s.request_id};
      if (engine->status(key)) continue;  // known from the wire
      const auto& request = r.interrupted_requests[i];
      if (request) {
        slots.adopt(to_string(key), s.slot, false);
        engine->adopt(*request, s, std::nullopt, now);
        ++resumed;
        continue;
      }
      // An older journal without the request: nothing to resume from.
      s.state = msg::RequestState::kAborted;
      s.reason = "kvp-server stopped while the request ran; its journal holds no request to resume";
      s.revision = std::max<uint32_t>(s.revision, 1);
      s.stamp = msg::now();
      engine->remember_finished(s);
      publish_status(s);
      ++lost;
    }
    counters->recovered.store(r.ended.size());
    counters->interrupted.store(r.interrupted.size());
    counters->resumed.fetch_add(resumed);
    if (!r.ended.empty() || !r.interrupted.empty()) {
      spdlog::info(
          "journal {}: {} finished requests remembered, {} interrupted ones resumed, {} "
          "ABORTED{}",
          journal->path(), r.ended.size(), resumed, lost,
          r.skipped_lines ? fmt::format(" ({} bad lines skipped)", r.skipped_lines) : "");
    }
  }

  // This run becomes the active server: writers with its epoch as strength, then every request
  // the follower knows: finished ones remembered and offered again, live ones resumed, new ones
  // started, pending cancels applied; then what the journal of an earlier run left.
  dds::Result<void> take_over(Engine::TimePoint now) {
    const int32_t strength = leadership->epoch();
    if (journal) journal->claimed(strength);
    auto open = [&](auto& member, auto tag) -> dds::Result<void> {
      using M = typename decltype(tag)::type;
      auto profile = msg::Topic<M>::qos();
      profile.ownership_strength = strength;
      auto w = dds::Writer<M>::create(participant, profile);
      if (!w) return std::unexpected(w.error());
      member.emplace(std::move(*w));
      return {};
    };
    if (auto ok = open(commands, std::type_identity<msg::StepCommand>{}); !ok) return ok;
    if (auto ok = open(plans, std::type_identity<msg::Plan>{}); !ok) return ok;
    if (auto ok = open(statuses, std::type_identity<msg::ExecutionStatus>{}); !ok) return ok;
    plans_in.reset();
    statuses_in.reset();
    size_t resumed = 0, started = 0, finished = 0;
    std::vector<Follower::Entry> fresh;  // requests no server has answered yet
    auto entries = follower.entries();
    // Requests with a step that may be running first: they hold their robot and their command.
    std::stable_partition(entries.begin(), entries.end(), [](const Follower::Entry& e) {
      return e.status && has_step_in_flight(*e.status);
    });
    for (auto& e : entries) {
      const auto key = to_string(e.key);
      if (e.status && msg::is_terminal(e.status->state)) {
        slots.adopt(key, e.status->slot, true);
        engine->remember_finished(*e.status);
        auto again = *e.status;
        again.stamp = msg::now();
        write_status(again);
        ++finished;
        continue;
      }
      if (!e.request) {
        if (e.status) {
          spdlog::error(
              "request {} of {}: its request never reached this server; it cannot be "
              "resumed here",
              e.key.request_id, e.key.client_id);
        }
        continue;
      }
      if (e.status && e.status->server_incarnation != 0) {
        slots.adopt(key, e.status->slot, false);
        if (e.plan && e.plan->revision == e.status->revision) {
          msg::Plan again = *e.plan;
          again.stamp = msg::now();
          publish_plan(again);  // late joiners find the plan the request follows
        }
        engine->adopt(*e.request, *e.status, e.plan, now);
        ++resumed;
        if (e.cancel) engine->on_cancel(*e.cancel, now);
      } else {
        fresh.push_back(std::move(e));
      }
    }
    follower.clear();
    counters->resumed.fetch_add(resumed);
    // The journal before the requests no server answered: a request this server was running
    // before it restarted is resumed from it, not started again from its client's sample.
    if (recovered) {
      recover(*recovered, now);
      recovered.reset();
    }
    for (auto& e : fresh) {
      engine->on_request(*e.request, now);  // a resumed or finished one is recognised
      if (e.cancel) engine->on_cancel(*e.cancel, now);
      ++started;
    }
    const auto lost = leadership->active_lost_at();
    spdlog::info("server run {:016x}: took over{}: {} requests resumed, {} new, {} finished known",
                 engine->incarnation(),
                 lost ? fmt::format(" {:.3f} s after the active server was seen gone",
                                    std::chrono::duration<double>(now - *lost).count())
                      : "",
                 resumed, started, finished);
    counters->takeovers.fetch_add(1);
    counters->active.store(true);
    return {};
  }

  // Another run is active with a newer epoch: stop writing at once and follow it again.
  void step_down() {
    commands.reset();
    plans.reset();
    statuses.reset();
    // Requests of this run are the new active server's now; a fresh engine forgets them
    // without answering (it writes nothing: no writers).
    engine = std::make_unique<Engine>(*this, config.engine, config.robots);
    counters->active.store(false);
    if (auto ok = open_followers(); !ok) spdlog::error("standby: {}", ok.error().message);
  }

  dds::Result<void> open_followers() {
    auto p = dds::Reader<msg::Plan>::create(participant);
    if (!p) return std::unexpected(p.error());
    auto st = dds::Reader<msg::ExecutionStatus>::create(participant);
    if (!st) return std::unexpected(st.error());
    plans_in.emplace(std::move(*p));
    statuses_in.emplace(std::move(*st));
    return {};
  }

  void follow() {
    if (statuses_in) {
      if (auto got = statuses_in->take(256)) {
        for (auto& s : *got) {
          if (s.info.valid_data) follower.on_status(s.data);
        }
      }
    }
    if (plans_in) {
      if (auto got = plans_in->take(64)) {
        for (auto& s : *got) {
          if (s.info.valid_data) follower.on_plan(s.data);
        }
      }
    }
  }

  std::optional<std::string> world_contradiction(const msg::PlanRequest& request,
                                                 const std::vector<ExecutedStep>& history,
                                                 const std::vector<std::string>& exclude) override {
    try {
      return planner->world_contradiction(request, history, exclude, world);
    } catch (const std::exception& e) {
      spdlog::error("world check of {}: {}", request.request_id, e.what());
      return std::nullopt;
    }
  }
  std::map<std::string, double> robot_distances(
      const std::vector<std::string>& robots, const std::vector<std::string>& task_names) override {
    return server::robot_distances(world, robots, task_names);
  }
  void start_planning(PlanJob job) override {
    auto snapshot = std::make_shared<WorldView>(world);
    pool.post([this, job = std::move(job), snapshot] {
      PlanJobResult result;
      try {
        result = planner->plan(job, *snapshot);
      } catch (const std::exception& e) {
        result.plan.status = msg::PlanStatus::kInvalid;
        result.plan.reason = fmt::format("internal error while planning: {}", e.what());
      }
      result.request_id = job.request_id;
      result.client_id = job.client_id;
      result.revision = job.revision;
      {
        std::lock_guard lock(done_mutex);
        done.push_back(std::move(result));
      }
      waitset->wake();
    });
  }

  void answer_invalid(const msg::PlanRequest& r, const std::string& reason) {
    counters->rejected_requests.fetch_add(1);
    // Nothing to answer to without a usable name.
    if (r.request_id.empty() || r.request_id.size() > msg::kMaxIdBytes) return;
    if (r.client_id.empty() || r.client_id.size() > msg::kMaxIdBytes) return;
    if (!leadership->active()) return;                        // the active server answers it
    if (engine->status({r.client_id, r.request_id})) return;  // a duplicate already answered
    engine->refuse(r, "invalid request: " + reason);
  }

  void drain(Engine::TimePoint now) {
    if (auto got = requests->take(64, [&](const msg::PlanRequest& r, const std::string& why) {
          answer_invalid(r, why);
        })) {
      for (auto& s : *got) {
        if (!s.info.valid_data) continue;
        counters->requests.fetch_add(1);
        origins.on_request(s.data, requests->handle(), s.info.publication_handle);
        if (leadership->active()) {
          engine->on_request(s.data, now);
        } else {
          follower.on_request(s.data);
        }
      }
    }
    if (auto got = cancels->take()) {
      for (auto& s : *got) {
        if (s.info.valid_data &&
            origins.allow_cancel(s.data, cancels->handle(), s.info.publication_handle)) {
          if (leadership->active()) {
            engine->on_cancel(s.data, now);
          } else {
            follower.on_cancel(s.data);
          }
        }
      }
    }
    if (auto got = worlds->take(16, [&](const msg::WorldState&, const std::string&) {
          counters->rejected_world_states.fetch_add(1);
        })) {
      for (auto& s : *got) {
        if (!s.info.valid_data) {
          // A source that is gone (disposed, or its writer lost) shows nothing any more: plans
          // must not start from a world that a restarted simulator no longer has.
          if (s.info.instance_state != DDS_IST_ALIVE) world.erase(s.data.source_id);
          continue;
        }
        const auto& src = config.world_sources;
        if (std::find(src.begin(), src.end(), s.data.source_id) != src.end()) {
          world[s.data.source_id] = std::move(s.data);
        }
      }
    }
    // Results before heartbeats: a heartbeat saying the agent ended a step must not overtake
    // that step's result taken in the same round.
    if (auto got = results->take()) {
      for (auto& s : *got) {
        if (s.info.valid_data) engine->on_step_result(s.data, now);
      }
    }
    if (auto got = agents->take()) {
      for (auto& s : *got) {
        if (s.info.valid_data) {
          last_agent_heard = now;
          engine->on_agent_status(s.data, now);
        } else if (s.info.instance_state != DDS_IST_ALIVE) {
          // Disposed (clean shutdown) or no live writer left (killed): the agent is gone.
          engine->on_agent_lost(s.data.robot_id, s.data.role, now);
        }
      }
    }
    std::deque<PlanJobResult> finished;
    {
      std::lock_guard lock(done_mutex);
      finished.swap(done);
    }
    for (auto& r : finished) engine->on_plan(std::move(r), now);
    if (!leadership->active()) follow();
    switch (leadership->poll(now, last_agent_heard)) {
      case Leadership::Change::kBecameActive:
        if (auto ok = take_over(now); !ok) {
          spdlog::error("taking over: {}", ok.error().message);
        }
        break;
      case Leadership::Change::kSteppedDown:
        step_down();
        break;
      case Leadership::Change::kNone:
        break;
    }
  }
};

Server::Server(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {
  impl_->counters = &counters_;
}

Server::~Server() { stop(); }

dds::Result<std::unique_ptr<Server>> Server::create(ServerConfig config,
                                                    std::shared_ptr<Planner> planner) {
  auto origins = RequestOrigins::from_environment();
  if (!origins) {
    return std::unexpected(dds::Error{DDS_RETCODE_ERROR, "KVP_SECURITY_IDENTITIES unreadable"});
  }
  auto participant = dds::Participant::create(config.dds);
  if (!participant) return std::unexpected(participant.error());
  auto impl =
      std::make_unique<Impl>(std::move(config), std::move(planner), std::move(*participant));
  impl->origins = std::move(*origins);
  auto& p = impl->participant;
#define KVP_OPEN(member, Kind, Type)           \
  {                                            \
    auto e = dds::Kind<msg::Type>::create(p);  \
    if (!e) return std::unexpected(e.error()); \
    impl->member.emplace(std::move(*e));       \
  }
  KVP_OPEN(cancels, Reader, Cancel)
  KVP_OPEN(worlds, Reader, WorldState)
  KVP_OPEN(results, Reader, StepResult)
#undef KVP_OPEN
  if (auto ok = impl->open_followers(); !ok) return std::unexpected(ok.error());
  {
    auto l = Leadership::create(p, impl->config.standby, impl->engine->incarnation());
    if (!l) return std::unexpected(l.error());
    impl->leadership.emplace(std::move(*l));
  }
  {
    // Request no liveliness lease of our own (infinite): any lease an agent offers is then
    // compatible, and each agent is declared lost after the lease it offers (its --lease).
    auto profile = msg::Topic<msg::AgentStatus>::qos();
    profile.liveliness_lease = 0;
    auto e = dds::Reader<msg::AgentStatus>::create(p, profile);
    if (!e) return std::unexpected(e.error());
    impl->agents.emplace(std::move(*e));
  }
  {
    // Keep every request sample: a client may send several under one (client_id, slot) key,
    // e.g. one that leaves the slot at 0 (idl/README.md, "Keys").
    auto profile = msg::Topic<msg::PlanRequest>::qos();
    profile.history_depth = 0;
    auto e = dds::Reader<msg::PlanRequest>::create(p, profile);
    if (!e) return std::unexpected(e.error());
    impl->requests.emplace(std::move(*e));
  }
  if (!impl->config.journal.empty()) {
    Journal::Recovered recovered;
    auto j = Journal::open(impl->config.journal, impl->config.engine.finished_kept, &recovered);
    if (!j) return std::unexpected(dds::Error{DDS_RETCODE_ERROR, j.error()});
    impl->journal.emplace(std::move(*j));
    // Claims of this run go above the epoch an earlier run of this server held.
    impl->leadership->raise_epoch_floor(recovered.epoch);
    impl->recovered.emplace(std::move(recovered));
  }
  auto ws = dds::WaitSet::create(p);
  if (!ws) return std::unexpected(ws.error());
  impl->waitset.emplace(std::move(*ws));
  const dds_entity_t readers[] = {impl->requests->handle(), impl->cancels->handle(),
                                  impl->worlds->handle(),   impl->results->handle(),
                                  impl->agents->handle(),   impl->leadership->reader_handle()};
  for (intptr_t i = 0; i < 6; ++i) {
    if (auto ok = impl->waitset->attach_reader(readers[i], i); !ok) {
      return std::unexpected(ok.error());
    }
  }
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

void Server::start() {
  if (running_.exchange(true)) return;
  io_ = std::jthread([this](std::stop_token stop) {
    Impl& s = *impl_;
    const auto tick = std::chrono::duration<double>(s.config.tick_period);
    auto next_tick = std::chrono::steady_clock::now();
    while (!stop.stop_requested()) {
      (void)s.waitset->wait(std::chrono::duration_cast<std::chrono::nanoseconds>(tick));
      s.waitset->reset_wake();
      const auto now = std::chrono::steady_clock::now();
      try {
        s.drain(now);
        if (now >= next_tick) {
          s.engine->on_tick(now);
          next_tick = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(tick);
        }
      } catch (const std::exception& e) {
        spdlog::error("server loop: {}", e.what());  // keep serving the others
      }
    }
    // A request survives this run when something resumes it: a standby that takes over, or
    // this server restarted with its journal. Otherwise it ends ABORTED, so that no client
    // waits for a server that is gone.
    const size_t live = s.engine->active_requests();
    if (s.leadership->active() && live > 0 && (s.journal || s.leadership->standby_peers() > 0)) {
      spdlog::info("server shutting down: {} running requests left to {}", live,
                   s.leadership->standby_peers() > 0 ? "a standby server" : "the journal");
    } else {
      s.engine->abort_all("server shutting down", std::chrono::steady_clock::now());
    }
  });
  spdlog::info(
      "kvp-server up on DDS domain {} (run {:016x}; active after {:.1f} s unless another "
      "server is)",
      impl_->participant.domain_id(), impl_->engine->incarnation(),
      impl_->config.standby.claim_after);
}

void Server::set_deafmute(bool deaf, bool mute, double seconds) {
  const dds_return_t rc = dds_domain_set_deafmute(impl_->participant.handle(), deaf, mute,
                                                  static_cast<dds_duration_t>(seconds * 1e9));
  if (rc < 0) spdlog::error("dds_domain_set_deafmute: {}", dds_strretcode(rc));
}

void Server::stop() {
  if (!running_.exchange(false)) return;
  io_.request_stop();
  impl_->waitset->wake();
  io_.join();
}

}  // namespace kvp::server
