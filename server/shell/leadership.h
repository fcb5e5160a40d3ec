#pragma once
// Which of several kvp-server runs on one DDS domain is the active one (server/README.md,
// "Standby servers"). Built on DDS's own mechanisms, not on a lock file or a consensus protocol:
// - each run announces itself on rt/kvp/server_presence with AUTOMATIC liveliness (`lease`);
//   a run whose liveliness is lost (killed, cut off) is gone for everyone;
// - exactly one claims ACTIVE, with an epoch above every epoch seen and at least the wall
//   clock's seconds since 2020 (clock_epoch_floor: a restarted run that never saw the dead one
//   is still stronger than it); the active server's
//   command, plan and status writers use exclusive ownership with the epoch as strength, so
//   agents and clients follow the newest active server even while an older one, cut off by a
//   partition, still believes it is active (its samples lose to the stronger writer);
// - a starting run listens `claim_after` before it may claim, so two runs started together
//   (or one started beside an active one) see each other first; among the runs that may claim,
//   the one with the highest priority, then the earliest start, then the lowest incarnation
//   does; every run ranks them the same way from the same presence samples;
// - a standby takes over only when the active run's liveliness is lost AND something else on
//   the domain (an agent's heartbeat) was heard after that: a standby cut off from the domain
//   (deaf) sees everyone vanish and must not claim;
// - an active run that sees another active run with a higher epoch (or the same epoch and a
//   better rank) steps down at once.
//
// Not thread-safe: the server's I/O thread owns it.

#include <chrono>
#include <map>
#include <optional>

#include "idl/dds/typed.h"
#include "idl/msg/topics.h"

namespace kvp::server {

/// server.yaml `standby:` (seconds).
struct StandbyConfig {
  double lease = msg::kServerLease;  ///< presence liveliness lease: how fast a dead active is seen
  double announce_period = msg::kServerPresencePeriod;  ///< s between presence samples
  double claim_after = 1.5;  ///< s a starting run listens for an active one before it may claim
  int32_t priority = 0;      ///< higher claims (and takes over) first
};

/// The lowest epoch a claim at wall-clock time `now` takes: seconds since 2020-01-01 UTC, so
/// that a later claim is stronger than an earlier one even when the later run never saw the
/// earlier (clocks a second or more apart; a clock set back loses that guarantee).
int32_t clock_epoch_floor(std::chrono::system_clock::time_point now);

class Leadership {
 public:
  using Clock = std::chrono::steady_clock;
  enum class Change { kNone, kBecameActive, kSteppedDown };

  static dds::Result<Leadership> create(const dds::Participant& participant, StandbyConfig config,
                                        uint64_t incarnation);

  /// Takes presence samples, announces this run when due, and decides. `last_heard_other`:
  /// when an agent was last heard; `others_known`: whether any agent was ever heard (a domain
  /// without agents needs no witness).
  Change poll(Clock::time_point now, std::optional<Clock::time_point> last_heard_other);

  msg::ServerState state() const { return state_; }
  bool active() const { return state_ == msg::ServerState::kActive; }
  int32_t epoch() const { return epoch_; }
  /// An epoch an earlier run of this server held (its journal): the next claim is above it.
  void raise_epoch_floor(int32_t epoch);
  uint64_t incarnation() const { return self_.incarnation; }
  /// Alive peers that are not active (standbys, starting runs).
  size_t standby_peers() const;
  /// The active peer's incarnation (0: none alive).
  uint64_t active_peer() const;
  /// When the active peer was last seen lost (for the takeover time in the log).
  std::optional<Clock::time_point> active_lost_at() const { return active_lost_at_; }
  dds_entity_t reader_handle() const { return reader_.handle(); }

 private:
  struct Peer {
    msg::ServerPresence last;
    bool alive = true;
  };
  Leadership(StandbyConfig c, dds::Writer<msg::ServerPresence> w,
             dds::Reader<msg::ServerPresence> r)
      : config_(c), writer_(std::move(w)), reader_(std::move(r)) {}
  void announce(Clock::time_point now);
  bool i_rank_first() const;  // among the runs that may claim
  void claim(Clock::time_point now, const char* why);

  StandbyConfig config_;
  dds::Writer<msg::ServerPresence> writer_;
  dds::Reader<msg::ServerPresence> reader_;
  msg::ServerPresence self_;
  msg::ServerState state_ = msg::ServerState::kStarting;
  int32_t epoch_ = 0;
  int32_t max_epoch_seen_ = 0;
  Clock::time_point started_{};
  Clock::time_point next_announce_{};
  std::optional<Clock::time_point> active_lost_at_;
  std::map<uint64_t, Peer> peers_;
};

}  // namespace kvp::server
