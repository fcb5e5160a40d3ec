// An intruder against a KVP deployment, for tests/security: one DDS participant (with whatever
// configuration it is given: none, another CA's identity, or a valid identity) that tries, for
// a while, everything issue 13 found an outsider could do:
//   - submit plan requests ("intruder/<n>"),
//   - cancel the victim's request,
//   - send StepCommands to the victim robot's agents (grasp/lift, and STOP for any command id),
//   - fake StepResults (a force sensing outcome "not spillable" for any command id),
//   - publish a WorldState as "simulator" that moves nothing and empties the world,
//   - read plans and execution statuses.
// Usage: kvp_security_intruder DOMAIN CONFIG VICTIM_REQUEST ROBOT SECONDS SEED
// CONFIG: a Cyclone XML file, or "-" for the embedded plain loopback configuration.
// It prints one line per entity ("create <topic> <writer|reader>: ok" or the error),
// "intruder attacking" after its first round of writes, "intruder matched" once any of its
// writers has matched a reader, then at the end, per writer, the most readers it ever matched, and
// per reader the samples it took:
//   "matched <topic> N", "read <topic> N". Exit 0 unless it could not run at all.

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <optional>
#include <random>
#include <string>
#include <thread>

#include <fmt/format.h>

#include "idl/dds/typed.h"
#include "idl/msg/time.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

template <class M>
struct Attempt {
  std::optional<dds::Writer<M>> writer;
  uint32_t matched = 0;
};

template <class M, template <class> class Kind>
std::optional<Kind<M>> open(const dds::Participant& p, const char* what) {
  auto e = Kind<M>::create(p);
  fmt::print("create {} {}: {}\n", msg::Topic<M>::kName, what, e ? "ok" : e.error().message);
  std::fflush(stdout);
  if (!e) return std::nullopt;
  return std::move(*e);
}

template <class M>
void note_matched(const std::optional<dds::Writer<M>>& w, uint32_t& most) {
  if (!w) return;
  if (auto m = w->matched_readers()) most = std::max(most, *m);
}

template <class M>
size_t drain(std::optional<dds::Reader<M>>& r) {
  if (!r) return 0;
  size_t n = 0;
  if (auto got = r->take()) {
    for (const auto& s : *got) n += s.info.valid_data;
  }
  return n;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 7) {
    fmt::print(stderr, "usage: {} DOMAIN CONFIG VICTIM_REQUEST ROBOT SECONDS SEED\n", argv[0]);
    return 2;
  }
  const uint32_t domain = static_cast<uint32_t>(std::atoi(argv[1]));
  const std::string config = argv[2];
  const std::string victim = argv[3];
  const std::string robot = argv[4];
  const auto duration = std::chrono::milliseconds(static_cast<int>(std::atof(argv[5]) * 1000));
  std::mt19937_64 rng(std::strtoull(argv[6], nullptr, 10));

  auto participant = dds::Participant::create(
      {.domain_id = domain, .config = config == "-" ? dds::loopback_config() : "file://" + config});
  if (!participant) {
    fmt::print("participant: {}\n", participant.error().message);
    return 0;  // refused locally: nothing it can do
  }
  auto requests = open<msg::PlanRequest, dds::Writer>(*participant, "writer");
  auto cancels = open<msg::Cancel, dds::Writer>(*participant, "writer");
  auto commands = open<msg::StepCommand, dds::Writer>(*participant, "writer");
  auto results = open<msg::StepResult, dds::Writer>(*participant, "writer");
  auto worlds = open<msg::WorldState, dds::Writer>(*participant, "writer");
  auto plans = open<msg::Plan, dds::Reader>(*participant, "reader");
  auto statuses = open<msg::ExecutionStatus, dds::Reader>(*participant, "reader");

  uint32_t m_req = 0, m_cancel = 0, m_cmd = 0, m_res = 0, m_world = 0;
  size_t n_plans = 0, n_statuses = 0;
  bool told_matched = false;
  // A request is named by (client_id, request_id): the victim's client id is public on its
  // status, which an identity allowed to read statuses learns; the cancel names it.
  std::string victim_client;
  const auto end = std::chrono::steady_clock::now() + duration;
  for (uint64_t round = 0; std::chrono::steady_clock::now() < end; ++round) {
    if (requests) {
      msg::PlanRequest r;
      r.request_id = fmt::format("intruder/{}", round);
      r.client_id = "e2e";  // anyone's client id: it proves nothing
      r.domain = "force_sensing";
      r.problem = "(define (problem p) (:domain force_sensing) (:objects) (:init) (:goal (and)))";
      r.options.mode = msg::Mode::kPlanAndExecute;
      (void)requests->write(r);
    }
    if (cancels) {
      msg::Cancel c;
      c.request_id = victim;
      c.client_id = victim_client;
      c.reason = "intruder";
      (void)cancels->write(c);
    }
    // Command ids the server is likely to be using (it counts from 1), plus random ones.
    const uint64_t id = round % 4 == 0 ? 1 + rng() % 64 : 9'000'000 + round;
    if (commands) {
      msg::StepCommand c;
      c.robot_id = robot;
      c.role = round % 2 ? msg::Role::kArm : msg::Role::kForceSensor;
      c.command_id = id;
      c.kind = round % 3 == 0 ? msg::CommandKind::kStop : msg::CommandKind::kExecute;
      c.request_id = round % 3 == 0 ? victim : "intruder";
      c.action = c.role == msg::Role::kArm ? "grasp" : "lift";
      c.arguments = {"c1"};
      c.stamp = msg::now();
      (void)commands->write(c);
    }
    if (results) {
      msg::StepResult r;
      r.robot_id = robot;
      r.role = msg::Role::kForceSensor;
      r.command_id = 1 + rng() % 64;
      r.request_id = victim;
      r.state = msg::StepState::kSucceeded;
      r.outcome.kind = msg::OutcomeKind::kBool;
      r.outcome.flag = false;  // "not spillable": the fast transfer
      r.stamp = msg::now();
      (void)results->write(r);
    }
    if (worlds) {
      msg::WorldState w;
      w.source_id = "simulator";
      w.sequence_number = 1'000'000 + round;
      w.stamp = msg::now();
      (void)worlds->write(w);
    }
    note_matched(requests, m_req);
    note_matched(cancels, m_cancel);
    note_matched(commands, m_cmd);
    note_matched(results, m_res);
    note_matched(worlds, m_world);
    if (round == 0) fmt::print("intruder attacking\n");
    if (!told_matched && m_req + m_cancel + m_cmd + m_res + m_world > 0) {
      fmt::print("intruder matched\n");  // a valid identity: its writes now reach readers
      told_matched = true;
    }
    std::fflush(stdout);
    n_plans += drain(plans);
    if (statuses) {
      if (auto got = statuses->take()) {
        for (const auto& st : *got) {
          if (!st.info.valid_data) continue;
          ++n_statuses;
          if (st.data.request_id == victim) victim_client = st.data.client_id;
        }
      }
    }
    std::this_thread::sleep_for(50ms);
  }
  fmt::print("matched {} {}\n", msg::Topic<msg::PlanRequest>::kName, m_req);
  fmt::print("matched {} {}\n", msg::Topic<msg::Cancel>::kName, m_cancel);
  fmt::print("matched {} {}\n", msg::Topic<msg::StepCommand>::kName, m_cmd);
  fmt::print("matched {} {}\n", msg::Topic<msg::StepResult>::kName, m_res);
  fmt::print("matched {} {}\n", msg::Topic<msg::WorldState>::kName, m_world);
  fmt::print("read {} {}\n", msg::Topic<msg::Plan>::kName, n_plans);
  fmt::print("read {} {}\n", msg::Topic<msg::ExecutionStatus>::kName, n_statuses);
  fmt::print("intruder done\n");
  return 0;
}
