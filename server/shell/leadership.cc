#include "server/shell/leadership.h"

#include <algorithm>
#include <limits>
#include <tuple>

#include <spdlog/spdlog.h>

#include "idl/msg/time.h"

namespace kvp::server {
namespace {

// Ranking of the runs that may claim: higher priority, earlier start, lower incarnation.
auto rank(const msg::ServerPresence& p) {
  return std::make_tuple(-static_cast<int64_t>(p.priority), p.started.sec, p.started.nanosec,
                         p.incarnation);
}

}  // namespace

dds::Result<Leadership> Leadership::create(const dds::Participant& participant,
                                           StandbyConfig config, uint64_t incarnation) {
  auto profile = msg::Topic<msg::ServerPresence>::qos();
  profile.liveliness_lease = config.lease;
  auto w = dds::Writer<msg::ServerPresence>::create(participant, profile);
  if (!w) return std::unexpected(w.error());
  // The reader requests no lease of its own: any lease a peer offers matches, and each peer
  // is declared gone after the lease it offers.
  auto reader_profile = msg::Topic<msg::ServerPresence>::qos();
  reader_profile.liveliness_lease = 0;
  reader_profile.history_depth = 4;
  auto r = dds::Reader<msg::ServerPresence>::create(participant, reader_profile);
  if (!r) return std::unexpected(r.error());
  Leadership l(config, std::move(*w), std::move(*r));
  l.self_.incarnation = incarnation;
  l.self_.priority = config.priority;
  l.self_.started = msg::now();
  l.started_ = Clock::now();
  return l;
}

uint64_t Leadership::active_peer() const {
  for (const auto& [inc, p] : peers_) {
    if (p.alive && p.last.state == msg::ServerState::kActive) return inc;
  }
  return 0;
}

size_t Leadership::standby_peers() const {
  size_t n = 0;
  for (const auto& [inc, p] : peers_) n += p.alive && p.last.state != msg::ServerState::kActive;
  return n;
}

bool Leadership::i_rank_first() const {
  for (const auto& [inc, p] : peers_) {
    if (p.alive && p.last.state != msg::ServerState::kActive && rank(p.last) < rank(self_)) {
      return false;
    }
  }
  return true;
}

void Leadership::announce(Clock::time_point now) {
  self_.state = state_;
  self_.epoch = epoch_;
  self_.stamp = msg::now();
  if (auto ok = writer_.write(self_); !ok) spdlog::error("server presence: {}", ok.error().message);
  next_announce_ = now + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(config_.announce_period));
}

int32_t clock_epoch_floor(std::chrono::system_clock::time_point now) {
  // 2020-01-01T00:00:00Z: int32 seconds from then last until 2088.
  constexpr std::chrono::sys_seconds kBase{std::chrono::seconds(1577836800)};
  const auto s = std::chrono::duration_cast<std::chrono::seconds>(now - kBase).count();
  return static_cast<int32_t>(std::clamp<int64_t>(s, 0, std::numeric_limits<int32_t>::max() - 1));
}

void Leadership::raise_epoch_floor(int32_t epoch) {
  max_epoch_seen_ = std::max(max_epoch_seen_, epoch);
}

void Leadership::claim(Clock::time_point now, const char* why) {
  state_ = msg::ServerState::kActive;
  // Above every epoch seen, and above the wall clock's floor: a run that never saw the one
  // before it (a restart after a crash) must still be stronger than the dead run's writers,
  // which its peers keep until that run's participant lease (10 s) ends; with equal strength
  // DDS gives the instance to the writer of the lower GUID, so half the restarts were ignored
  // by agents and clients until then (a resumed request's end could be missed for good).
  epoch_ = std::max(
      {max_epoch_seen_ + 1, epoch_ + 1, clock_epoch_floor(std::chrono::system_clock::now())});
  max_epoch_seen_ = epoch_;
  spdlog::info("server run {:016x}: active (epoch {}): {}", self_.incarnation, epoch_, why);
  announce(now);
}

Leadership::Change Leadership::poll(Clock::time_point now,
                                    std::optional<Clock::time_point> last_heard_other) {
  if (auto got = reader_.take(64)) {
    for (auto& s : *got) {
      const uint64_t inc = s.data.incarnation;
      if (inc == self_.incarnation) continue;
      if (!s.info.valid_data) {
        auto it = peers_.find(inc);
        if (it != peers_.end() && s.info.instance_state != DDS_IST_ALIVE && it->second.alive) {
          it->second.alive = false;
          if (it->second.last.state == msg::ServerState::kActive) {
            active_lost_at_ = now;
            spdlog::warn("server run {:016x}: the active server run {:016x} (epoch {}) is gone",
                         self_.incarnation, inc, it->second.last.epoch);
          }
        }
        continue;
      }
      auto& peer = peers_[inc];
      peer.last = s.data;
      peer.alive = true;
      max_epoch_seen_ = std::max(max_epoch_seen_, s.data.epoch);
    }
  }
  Change change = Change::kNone;
  const uint64_t active = active_peer();
  switch (state_) {
    case msg::ServerState::kStarting:
      if (active != 0) {
        state_ = msg::ServerState::kStandby;
        spdlog::info("server run {:016x}: standby for the active run {:016x}", self_.incarnation,
                     active);
      } else if (now - started_ >= std::chrono::duration<double>(config_.claim_after)) {
        if (i_rank_first()) {
          claim(now, "no active server on the domain");
          change = Change::kBecameActive;
        } else {
          state_ = msg::ServerState::kStandby;
          spdlog::info("server run {:016x}: standby (another run ranks first)", self_.incarnation);
        }
      }
      break;
    case msg::ServerState::kStandby:
      if (active == 0 && i_rank_first()) {
        // A witness: something else on the domain was heard after the active run was lost
        // (agents heartbeat every 0.2 s). A run cut off from everything hears nobody.
        const bool witnessed =
            !last_heard_other || !active_lost_at_ || *last_heard_other > *active_lost_at_;
        if (witnessed) {
          claim(now, "the active server's liveliness was lost");
          change = Change::kBecameActive;
        }
      }
      break;
    case msg::ServerState::kActive:
      for (const auto& [inc, p] : peers_) {
        if (!p.alive || p.last.state != msg::ServerState::kActive) continue;
        if (p.last.epoch > epoch_ || (p.last.epoch == epoch_ && rank(p.last) < rank(self_))) {
          spdlog::warn(
              "server run {:016x}: server run {:016x} is active with epoch {} (this run "
              "has {}): stepping down",
              self_.incarnation, inc, p.last.epoch, epoch_);
          state_ = msg::ServerState::kStandby;
          change = Change::kSteppedDown;
          break;
        }
      }
      break;
  }
  if (change != Change::kNone || now >= next_announce_) announce(now);
  return change;
}

}  // namespace kvp::server
