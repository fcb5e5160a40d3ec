#include "client/web/dds_monitor.h"

#include <spdlog/spdlog.h>

#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"

namespace kvp::client::web {

namespace {

Error dds_error(const dds::Error& e) { return Error{ErrorCode::kDds, e.message}; }

}  // namespace

struct DdsMonitor::Impl {
  dds::Participant participant;
  dds::Reader<msg::ExecutionStatus> statuses;
  dds::Reader<msg::Plan> plans;
  dds::Reader<msg::AgentStatus> agents;
  dds::Reader<msg::ServerPresence> servers;
  dds::WaitSet waitset;
  FleetModel* model;
  PlanCallback on_plan;
  std::atomic<bool> stop{false};
};

Result<std::unique_ptr<DdsMonitor>> DdsMonitor::create(MonitorOptions options, FleetModel& model,
                                                       PlanCallback on_plan) {
  if (options.domain_id > 230) {
    return std::unexpected(Error{ErrorCode::kInvalidArgument, "domain id out of range 0..230"});
  }
  auto p = dds::Participant::create({.domain_id = options.domain_id, .config = options.dds_config});
  if (!p) return std::unexpected(dds_error(p.error()));
  auto statuses = dds::Reader<msg::ExecutionStatus>::create(*p);
  if (!statuses) return std::unexpected(dds_error(statuses.error()));
  auto plans = dds::Reader<msg::Plan>::create(*p);
  if (!plans) return std::unexpected(dds_error(plans.error()));
  // No liveliness lease requested of our own (infinite): every lease a peer offers matches,
  // and each is declared gone after the lease it offers (as the server's readers do).
  auto agent_profile = msg::Topic<msg::AgentStatus>::qos();
  agent_profile.liveliness_lease = 0;
  auto agents = dds::Reader<msg::AgentStatus>::create(*p, agent_profile);
  if (!agents) return std::unexpected(dds_error(agents.error()));
  auto server_profile = msg::Topic<msg::ServerPresence>::qos();
  server_profile.liveliness_lease = 0;
  server_profile.history_depth = 4;
  auto servers = dds::Reader<msg::ServerPresence>::create(*p, server_profile);
  if (!servers) return std::unexpected(dds_error(servers.error()));
  auto ws = dds::WaitSet::create(*p);
  if (!ws) return std::unexpected(dds_error(ws.error()));
  intptr_t token = 0;
  for (dds_entity_t r :
       {statuses->handle(), plans->handle(), agents->handle(), servers->handle()}) {
    if (auto ok = ws->attach_reader(r, token++); !ok) return std::unexpected(dds_error(ok.error()));
  }
  std::unique_ptr<DdsMonitor> m(new DdsMonitor());
  m->impl_.reset(new Impl{std::move(*p), std::move(*statuses), std::move(*plans),
                          std::move(*agents), std::move(*servers), std::move(*ws), &model,
                          std::move(on_plan)});
  m->thread_ = std::thread([raw = m.get()] { raw->run(); });
  return m;
}

DdsMonitor::~DdsMonitor() {
  if (!impl_) return;
  impl_->stop = true;
  impl_->waitset.wake();
  if (thread_.joinable()) thread_.join();
}

uint64_t DdsMonitor::rejected() const {
  return impl_->statuses.rejected() + impl_->plans.rejected() + impl_->agents.rejected() +
         impl_->servers.rejected();
}

void DdsMonitor::run() {
  auto& im = *impl_;
  auto& model = *im.model;
  auto warn = [](const char* what, const dds::Error& e) {
    spdlog::warn("kvp-web: take {}: {}", what, e.message);
  };
  while (!im.stop) {
    // 200 ms at most: a stop is also signalled through the guard condition.
    if (auto w = im.waitset.wait(std::chrono::milliseconds(200)); !w) {
      spdlog::warn("kvp-web: waitset: {}", w.error().message);
    }
    im.waitset.reset_wake();
    if (im.stop) break;
    for (bool more = true; more;) {
      more = false;
      if (auto s = im.statuses.take(256); !s) {
        warn("status", s.error());
      } else {
        more |= s->size() == 256;
        for (auto& x : *s) {
          if (x.info.valid_data) model.on_status(x.data);
          if (x.info.instance_state != DDS_IST_ALIVE) model.on_status_lost(x.data.slot);
        }
      }
      if (auto s = im.plans.take(64); !s) {
        warn("plan", s.error());
      } else {
        more |= s->size() == 64;
        for (auto& x : *s) {
          if (!x.info.valid_data) continue;
          model.on_plan(x.data);
          if (im.on_plan) im.on_plan(x.data.request_id, x.data.revision);
        }
      }
      if (auto s = im.agents.take(256); !s) {
        warn("agent status", s.error());
      } else {
        more |= s->size() == 256;
        for (auto& x : *s) {
          if (x.info.valid_data) model.on_agent(x.data, true);
          if (x.info.instance_state != DDS_IST_ALIVE) model.on_agent(x.data, false);
        }
      }
      if (auto s = im.servers.take(64); !s) {
        warn("server presence", s.error());
      } else {
        more |= s->size() == 64;
        for (auto& x : *s) {
          if (x.info.valid_data) model.on_server(x.data, true);
          if (x.info.instance_state != DDS_IST_ALIVE) model.on_server(x.data, false);
        }
      }
    }
  }
}

}  // namespace kvp::client::web
