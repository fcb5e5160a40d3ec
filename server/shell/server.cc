#include "server/shell/server.h"

#include <deque>
#include <mutex>
#include <unordered_map>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "idl/msg/time.h"
#include "idl/msg/validate.h"
#include "server/shell/journal.h"
#include "server/shell/request_origin.h"
#include "server/shell/slot_ring.h"
#include "server/shell/worker_pool.h"

namespace kvp::server {

struct Server::Impl final : Outbox {
  Impl(ServerConfig cfg, std::shared_ptr<Planner> p, dds::Participant part)
      : config(std::move(cfg)),
        planner(std::move(p)),
        participant(std::move(part)),
        engine(*this, config.engine, config.robots),
        pool(config.workers) {}

  ServerConfig config;
  std::shared_ptr<Planner> planner;
  dds::Participant participant;
  Engine engine;
  std::optional<dds::Reader<msg::PlanRequest>> requests;
  std::optional<dds::Reader<msg::Cancel>> cancels;
  std::optional<dds::Reader<msg::WorldState>> worlds;
  std::optional<dds::Reader<msg::StepResult>> results;
  std::optional<dds::Reader<msg::AgentStatus>> agents;
  std::optional<dds::Writer<msg::Plan>> plans;
  std::optional<dds::Writer<msg::ExecutionStatus>> statuses;
  SlotRing slots{config.instances_kept};  // the instance key of each request's plan and status
  std::optional<Journal> journal;
  std::optional<Journal::Recovered> recovered;  // read at create(), acted on at start()
  std::optional<dds::Writer<msg::StepCommand>> commands;
  std::optional<dds::WaitSet> waitset;
  RequestOrigins origins{RequestOrigins::Subjects{}};  // who wrote each request (DDS Security)
  ServerCounters* counters = nullptr;
  std::unordered_map<std::string, uint32_t> journaled_revision;  // live requests' last journaled

  WorldView world;  // owned by the I/O thread; jobs get a copy
  std::mutex done_mutex;
  std::deque<PlanJobResult> done;  // finished jobs, handed from workers to the I/O thread
  // WorkerPool last: destroyed first, so no job outlives the members it uses.
  WorkerPool pool;

  // --- Outbox (called on the I/O thread by the engine)
  void send_command(const msg::StepCommand& c) override {
    counters->commands.fetch_add(1);
    if (auto ok = commands->write(c); !ok) spdlog::error("step command: {}", ok.error().message);
  }
  // The slot ring's name of a request (client_id, request_id): the two joined by a byte that
  // neither may hold in practice; distinct clients' equal request ids get distinct slots.
  static std::string slot_key(const std::string& client_id, const std::string& request_id) {
    return client_id + '\x1f' + request_id;
  }
  void publish_plan(const msg::Plan& p) override {
    counters->plans.fetch_add(1);
    msg::Plan keyed = p;
    keyed.slot = slots.slot(slot_key(p.client_id, p.request_id));
    if (auto ok = plans->write(keyed); !ok) spdlog::error("plan: {}", ok.error().message);
  }
  void publish_status(const msg::ExecutionStatus& s) override {
    write_status(s);
    if (journal) {
      // Journaled again with each new revision, so an interrupted request is known with the
      // revision it ran.
      auto& journaled = journaled_revision[slot_key(s.client_id, s.request_id)];
      if (s.state == msg::RequestState::kAccepted ||
          (!msg::is_terminal(s.state) && s.revision > journaled)) {
        journal->started(s);
        journaled = s.revision;
      }
      if (msg::is_terminal(s.state)) journaled_revision.erase(slot_key(s.client_id, s.request_id));
      if (msg::is_terminal(s.state)) {
        journal->ended(s, engine.fingerprint({s.client_id, s.request_id}));
      }
    }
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

  // What the journal says an earlier run left: its finished requests are remembered (and their
  // last status is offered again to late joiners, not journaled again); the ones it was running
  // end ABORTED now.
  void recover(const Journal::Recovered& r) {
    for (size_t i = 0; i < r.ended.size(); ++i) {
      auto s = r.ended[i];
      engine.remember_finished(s, i < r.fingerprints.size() ? r.fingerprints[i] : 0);
      s.stamp = msg::now();
      write_status(s);
    }
    for (auto s : r.interrupted) {
      s.state = msg::RequestState::kAborted;
      s.reason = "kvp-server stopped while the request ran; restarted without resuming it";
      s.revision = std::max<uint32_t>(s.revision, 1);
      s.stamp = msg::now();
      engine.remember_finished(s);
      publish_status(s);  // journals it as ended
    }
    counters->recovered.store(r.ended.size());
    counters->interrupted.store(r.interrupted.size());
    if (!r.ended.empty() || !r.interrupted.empty()) {
      spdlog::info("journal {}: {} finished requests remembered, {} interrupted ones ABORTED{}",
                   journal->path(), r.ended.size(), r.interrupted.size(),
                   r.skipped_lines ? fmt::format(" ({} bad lines skipped)", r.skipped_lines) : "");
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
    if (engine.status({r.client_id, r.request_id})) return;  // a duplicate already answered
    engine.refuse(r, "invalid request: " + reason);
  }

  void drain(Engine::TimePoint now) {
    if (auto got = requests->take(64, [&](const msg::PlanRequest& r, const std::string& why) {
          answer_invalid(r, why);
        })) {
      for (auto& s : *got) {
        if (!s.info.valid_data) continue;
        counters->requests.fetch_add(1);
        origins.on_request(s.data, requests->handle(), s.info.publication_handle);
        engine.on_request(s.data, now);
      }
    }
    if (auto got = cancels->take()) {
      for (auto& s : *got) {
        if (s.info.valid_data &&
            origins.allow_cancel(s.data, cancels->handle(), s.info.publication_handle)) {
          engine.on_cancel(s.data, now);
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
        if (s.info.valid_data) engine.on_step_result(s.data, now);
      }
    }
    if (auto got = agents->take()) {
      for (auto& s : *got) {
        if (s.info.valid_data) {
          engine.on_agent_status(s.data, now);
        } else if (s.info.instance_state != DDS_IST_ALIVE) {
          // Disposed (clean shutdown) or no live writer left (killed): the agent is gone.
          engine.on_agent_lost(s.data.robot_id, s.data.role, now);
        }
      }
    }
    std::deque<PlanJobResult> finished;
    {
      std::lock_guard lock(done_mutex);
      finished.swap(done);
    }
    for (auto& r : finished) engine.on_plan(std::move(r), now);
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
  KVP_OPEN(commands, Writer, StepCommand)
  KVP_OPEN(plans, Writer, Plan)
  KVP_OPEN(statuses, Writer, ExecutionStatus)
#undef KVP_OPEN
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
    impl->recovered.emplace(std::move(recovered));
  }
  auto ws = dds::WaitSet::create(p);
  if (!ws) return std::unexpected(ws.error());
  impl->waitset.emplace(std::move(*ws));
  const dds_entity_t readers[] = {impl->requests->handle(), impl->cancels->handle(),
                                  impl->worlds->handle(), impl->results->handle(),
                                  impl->agents->handle()};
  for (intptr_t i = 0; i < 5; ++i) {
    if (auto ok = impl->waitset->attach_reader(readers[i], i); !ok) {
      return std::unexpected(ok.error());
    }
  }
  return std::unique_ptr<Server>(new Server(std::move(impl)));
}

void Server::start() {
  if (running_.exchange(true)) return;
  if (impl_->recovered) {
    impl_->recover(*impl_->recovered);
    impl_->recovered.reset();
  }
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
          s.engine.on_tick(now);
          next_tick = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(tick);
        }
      } catch (const std::exception& e) {
        spdlog::error("server loop: {}", e.what());  // keep serving the others
      }
    }
    s.engine.abort_all("server shutting down", std::chrono::steady_clock::now());
  });
  spdlog::info("kvp-server up on DDS domain {} (run {:016x})", impl_->participant.domain_id(),
               impl_->engine.incarnation());
}

void Server::stop() {
  if (!running_.exchange(false)) return;
  io_.request_stop();
  impl_->waitset->wake();
  io_.join();
}

}  // namespace kvp::server
