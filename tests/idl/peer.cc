// The other process of the idl integration tests. Modes:
//   peer publish DOMAIN KEY      write one sample of every topic type with KEY, then stay up
//   peer publish-plan DOMAIN KEY write plan revisions 1 and 2 with KEY, then stay up
//   peer echo DOMAIN             write back every sample whose key starts with "to-peer/",
//                                the key's prefix replaced by "from-peer/"
//   peer heartbeat DOMAIN ROBOT  publish AgentStatus every heartbeat period until killed
//   peer invalid DOMAIN KEY      write invalid samples (bad enum, empty id), then a valid one
// Every mode exits by itself after 60 s so a lost test never leaves it running.

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>
#include <tuple>

#include <fmt/format.h>

#include "idl/dds/typed.h"
#include "idl/dds/waitset.h"
#include "samples.h"

using namespace kvp;
using namespace std::chrono_literals;

namespace {

constexpr auto kLifetime = 60s;

template <class M>
dds::Writer<M> writer(const dds::Participant& p) {
  auto w = dds::Writer<M>::create(p);
  if (!w) {
    fmt::print(stderr, "peer: {}\n", w.error().message);
    std::exit(2);
  }
  return std::move(*w);
}

template <class M>
void write_or_die(dds::Writer<M>& w, const M& m) {
  if (auto ok = w.write(m); !ok) {
    fmt::print(stderr, "peer: {}\n", ok.error().message);
    std::exit(2);
  }
}

std::string rekey(const std::string& key) { return "from-peer/" + key.substr(8); }

template <class M, class KeyOf>
void echo_one(dds::Reader<M>& r, dds::Writer<M>& w, KeyOf key_of) {
  auto samples = r.take();
  if (!samples) return;
  for (auto& s : *samples) {
    if (!s.info.valid_data) continue;
    std::string& key = key_of(s.data);
    if (!key.starts_with("to-peer/")) continue;
    key = rekey(key);
    if constexpr (requires { s.data.slot; }) s.data.slot = test::sample_slot(key);
    // A volatile sample reaches only readers this writer knows: the sender's reader (besides
    // our own) may be discovered a little after its writer was, so wait for it.
    w.wait_for_readers(2, 10s);
    write_or_die(w, s.data);
  }
}

int publish(const dds::Participant& p, const std::string& key) {
  auto w1 = writer<msg::WorldState>(p);
  auto w2 = writer<msg::PlanRequest>(p);
  auto w3 = writer<msg::Plan>(p);
  auto w4 = writer<msg::StepCommand>(p);
  auto w5 = writer<msg::StepResult>(p);
  auto w6 = writer<msg::ExecutionStatus>(p);
  auto w7 = writer<msg::AgentStatus>(p);
  auto w8 = writer<msg::Cancel>(p);
  // Volatile topics reach only readers matched at write time: wait for them.
  w4.wait_for_readers(1, 10s);
  w5.wait_for_readers(1, 10s);
  w7.wait_for_readers(1, 10s);
  write_or_die(w1, test::sample_world(key));
  write_or_die(w2, test::sample_request(key));
  write_or_die(w3, test::sample_plan(key, 1));
  write_or_die(w3, test::sample_plan(key, 2));  // late joiners must get revision 2 only
  write_or_die(w4, test::sample_command(key));
  write_or_die(w5, test::sample_result(key));
  write_or_die(w6, test::sample_status(key));
  write_or_die(w7, test::sample_agent(key));
  write_or_die(w8, test::sample_cancel(key));
  fmt::print("published\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(kLifetime);
  return 0;
}

int publish_plan(const dds::Participant& p, const std::string& key) {
  auto w = writer<msg::Plan>(p);
  write_or_die(w, test::sample_plan(key, 1));
  write_or_die(w, test::sample_plan(key, 2));
  fmt::print("published\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(kLifetime);
  return 0;
}

int echo(const dds::Participant& p) {
  auto r1 = dds::Reader<msg::WorldState>::create(p).value();
  auto r2 = dds::Reader<msg::PlanRequest>::create(p).value();
  auto r3 = dds::Reader<msg::Plan>::create(p).value();
  auto r4 = dds::Reader<msg::StepCommand>::create(p).value();
  auto r5 = dds::Reader<msg::StepResult>::create(p).value();
  auto r6 = dds::Reader<msg::ExecutionStatus>::create(p).value();
  auto r7 = dds::Reader<msg::AgentStatus>::create(p).value();
  auto r8 = dds::Reader<msg::Cancel>::create(p).value();
  auto w1 = writer<msg::WorldState>(p);
  auto w2 = writer<msg::PlanRequest>(p);
  auto w3 = writer<msg::Plan>(p);
  auto w4 = writer<msg::StepCommand>(p);
  auto w5 = writer<msg::StepResult>(p);
  auto w6 = writer<msg::ExecutionStatus>(p);
  auto w7 = writer<msg::AgentStatus>(p);
  auto w8 = writer<msg::Cancel>(p);
  auto ws = dds::WaitSet::create(p).value();
  const dds_entity_t readers[] = {r1.handle(), r2.handle(), r3.handle(), r4.handle(),
                                  r5.handle(), r6.handle(), r7.handle(), r8.handle()};
  for (intptr_t i = 0; i < 8; ++i) (void)ws.attach_reader(readers[i], i);
  fmt::print("echoing\n");
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + kLifetime;
  while (std::chrono::steady_clock::now() < end) {
    (void)ws.wait(100ms);
    echo_one(r1, w1, [](msg::WorldState& m) -> std::string& { return m.source_id; });
    echo_one(r2, w2, [](msg::PlanRequest& m) -> std::string& { return m.request_id; });
    echo_one(r3, w3, [](msg::Plan& m) -> std::string& { return m.request_id; });
    echo_one(r4, w4, [](msg::StepCommand& m) -> std::string& { return m.robot_id; });
    echo_one(r5, w5, [](msg::StepResult& m) -> std::string& { return m.robot_id; });
    echo_one(r6, w6, [](msg::ExecutionStatus& m) -> std::string& { return m.request_id; });
    echo_one(r7, w7, [](msg::AgentStatus& m) -> std::string& { return m.robot_id; });
    echo_one(r8, w8, [](msg::Cancel& m) -> std::string& { return m.request_id; });
  }
  return 0;
}

int heartbeat(const dds::Participant& p, const std::string& robot) {
  auto w = writer<msg::AgentStatus>(p);
  fmt::print("beating\n");
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + kLifetime;
  while (std::chrono::steady_clock::now() < end) {
    write_or_die(w, test::sample_agent(robot));
    std::this_thread::sleep_for(std::chrono::duration<double>(msg::kHeartbeatPeriod));
  }
  return 0;
}

int invalid(const dds::Participant& p, const std::string& key) {
  auto w = writer<msg::Plan>(p);
  auto c = writer<msg::StepCommand>(p);
  w.wait_for_readers(1, 10s);
  c.wait_for_readers(1, 10s);
  auto bad_enum = test::sample_plan(key + "/bad-enum");
  bad_enum.nodes[2].role = static_cast<msg::Role>(9);
  auto empty_id = test::sample_command("");
  auto bad_status = test::sample_plan(key + "/bad-status");
  bad_status.status = static_cast<msg::PlanStatus>(200);
  (void)w.write_unchecked(bad_enum);
  (void)c.write_unchecked(empty_id);
  (void)w.write_unchecked(bad_status);
  write_or_die(w, test::sample_plan(key + "/good"));
  fmt::print("published\n");
  std::fflush(stdout);
  std::this_thread::sleep_for(kLifetime);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    fmt::print(stderr, "usage: peer publish|echo|heartbeat|invalid DOMAIN [KEY]\n");
    return 2;
  }
  const std::string mode = argv[1];
  const auto domain = static_cast<uint32_t>(std::stoul(argv[2]));
  const std::string key = argc > 3 ? argv[3] : "";
  auto p = dds::Participant::create({.domain_id = domain});
  if (!p) {
    fmt::print(stderr, "peer: {}\n", p.error().message);
    return 2;
  }
  if (mode == "publish") return publish(*p, key);
  if (mode == "publish-plan") return publish_plan(*p, key);
  if (mode == "echo") return echo(*p);
  if (mode == "heartbeat") return heartbeat(*p, key);
  if (mode == "invalid") return invalid(*p, key);
  fmt::print(stderr, "peer: unknown mode {}\n", mode);
  return 2;
}
