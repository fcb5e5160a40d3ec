// Integration tests of the client library against the FAKE server (fake_server.cc, standing in
// for server/ in these tests only), a separate process over real loopback DDS. Each test uses
// its own DDS domain id in 60..79 so that ctest may run them in parallel.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "fake.h"
#include "idl/dds/participant.h"
#include "idl/dds/typed.h"

using namespace kvp;
using namespace kvp::client;
using namespace kvp::client::testing;

namespace {

enum Domain : uint32_t {
  kPlanOnly = 60,
  kExecute = 61,
  kFalseBranch = 62,
  kCancel = 63,
  kInvalid = 64,
  kNoServer = 65,
  kSilent = 66,
  kFollow = 67,
  kFollowAfterEnd = 68,
  kServerLost = 69,
  kNoDds = 70,  // tests that never hear a server
  kSlots = 71,
  kCallbacks = 72,
};

constexpr auto kWait = 20s;  // generous bound of a future that must become ready

template <class T>
bool ready(const std::shared_future<T>& f, std::chrono::milliseconds timeout = kWait) {
  return f.wait_for(timeout) == std::future_status::ready;
}

bool has_branch(const msg::ExecutionStatus& s, uint32_t step, bool flag) {
  return std::any_of(s.branches.begin(), s.branches.end(), [&](const msg::BranchTaken& b) {
    return b.step_id == step && b.outcome.kind == msg::OutcomeKind::kBool && b.outcome.flag == flag;
  });
}

msg::NodeState node_state(const msg::ExecutionStatus& s, uint32_t step) {
  for (const auto& n : s.nodes) {
    if (n.step_id == step) return n.state;
  }
  return msg::NodeState::kPending;
}

}  // namespace

TEST(Client, PlanOnlyRequestGetsAPlanAndSucceeds) {
  auto server = start_fake_server(kPlanOnly);
  ASSERT_TRUE(server);
  auto client = make_client(kPlanOnly);
  ASSERT_TRUE(client);
  auto handle = client->request(plan_request("mobile-manipulation", false));
  ASSERT_TRUE(handle) << handle.error().message;
  EXPECT_TRUE(handle->request_id().starts_with(client->client_id() + "/"));

  ASSERT_TRUE(ready(handle->plan()));
  const auto& plan = handle->plan().get();
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->request_id, handle->request_id());
  EXPECT_EQ(plan->status, msg::PlanStatus::kSolved);
  EXPECT_EQ(plan->revision, 1u);
  ASSERT_EQ(plan->nodes.size(), 7u);
  EXPECT_EQ(plan->nodes[1].action, "sense-spillable");

  ASSERT_TRUE(ready(handle->result()));
  const auto& outcome = handle->result().get();
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->state, msg::RequestState::kSucceeded);
  ASSERT_TRUE(outcome->plan);
  EXPECT_EQ(*outcome->plan, *plan);
  EXPECT_TRUE(handle->done());
}

TEST(Client, ExecutionReportsStatusUpdatesAndTheBranchTaken) {
  auto server = start_fake_server(kExecute);
  ASSERT_TRUE(server);
  auto client = make_client(kExecute);
  ASSERT_TRUE(client);

  std::mutex mutex;
  std::vector<msg::ExecutionStatus> seen;
  std::atomic<int> plans{0}, dones{0};
  std::atomic<bool> callback_thread_differs{true};
  const auto caller = std::this_thread::get_id();
  Callbacks cb;
  cb.on_plan = [&](const msg::Plan&) { ++plans; };
  cb.on_status = [&](const msg::ExecutionStatus& s) {
    if (std::this_thread::get_id() == caller) callback_thread_differs = false;
    std::lock_guard lock(mutex);
    seen.push_back(s);
  };
  cb.on_done = [&](const Result<Outcome>& r) {
    EXPECT_TRUE(r);
    ++dones;
  };
  auto handle = client->request(plan_request("mobile-manipulation", true), cb);
  ASSERT_TRUE(handle) << handle.error().message;
  ASSERT_TRUE(ready(handle->result()));
  const auto& outcome = handle->result().get();
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->state, msg::RequestState::kSucceeded);
  EXPECT_FLOAT_EQ(outcome->status.progress, 1.0f);
  EXPECT_TRUE(has_branch(outcome->status, 102, true));
  EXPECT_EQ(node_state(outcome->status, 103), msg::NodeState::kDone);
  EXPECT_EQ(node_state(outcome->status, 105), msg::NodeState::kSkipped);

  // The statuses along the way: executing the sensing step, then the true branch.
  const auto history = handle->status_history();
  auto sensing = std::find_if(history.begin(), history.end(), [](const msg::ExecutionStatus& s) {
    return s.state == msg::RequestState::kExecuting && s.active_steps == std::vector<uint32_t>{101};
  });
  ASSERT_NE(sensing, history.end());
  auto branched = std::find_if(history.begin(), history.end(), [](const msg::ExecutionStatus& s) {
    return s.state == msg::RequestState::kExecuting && s.active_steps == std::vector<uint32_t>{103};
  });
  ASSERT_NE(branched, history.end());
  EXPECT_TRUE(has_branch(*branched, 102, true));
  EXPECT_GT(branched->progress, sensing->progress);

  std::this_thread::sleep_for(100ms);  // callbacks run right after the future is set
  EXPECT_EQ(dones.load(), 1);
  EXPECT_EQ(plans.load(), 1);
  EXPECT_TRUE(callback_thread_differs);
  {
    std::lock_guard lock(mutex);
    EXPECT_EQ(seen.size(), history.size());
  }

  // Replanning after a failed step: every revision reaches on_plan, the outcome has the last.
  std::vector<uint32_t> revisions;
  Callbacks replan_cb;
  replan_cb.on_plan = [&](const msg::Plan& p) {
    std::lock_guard lock(mutex);
    revisions.push_back(p.revision);
  };
  auto replanned = client->request(plan_request("replan", true), replan_cb);
  ASSERT_TRUE(replanned);
  ASSERT_TRUE(ready(replanned->result()));
  const auto& again = replanned->result().get();
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->state, msg::RequestState::kSucceeded);
  EXPECT_EQ(again->status.revision, 2u);
  ASSERT_TRUE(again->plan);
  EXPECT_EQ(again->plan->revision, 2u);
  EXPECT_EQ(replanned->plan().get()->revision, 1u);  // the first revision
  EXPECT_TRUE(replanned->wait_for_status(
      [](const msg::ExecutionStatus& s) {
        return s.revision == 2 && s.reason.find("replanned") != std::string::npos;
      },
      0ms));
  std::this_thread::sleep_for(100ms);
  std::lock_guard lock(mutex);
  EXPECT_EQ(revisions, (std::vector<uint32_t>{1, 2}));
}

TEST(Client, SensingOutcomeSelectsTheOtherBranch) {
  auto server = start_fake_server(kFalseBranch);
  ASSERT_TRUE(server);
  auto client = make_client(kFalseBranch);
  ASSERT_TRUE(client);
  auto handle = client->request(plan_request("force-sensing", true, "(poured cup1) spill=false"));
  ASSERT_TRUE(handle);
  ASSERT_TRUE(ready(handle->result()));
  const auto& outcome = handle->result().get();
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->state, msg::RequestState::kSucceeded);
  EXPECT_TRUE(has_branch(outcome->status, 102, false));
  EXPECT_EQ(node_state(outcome->status, 105), msg::NodeState::kDone);
  EXPECT_EQ(node_state(outcome->status, 103), msg::NodeState::kSkipped);
}

TEST(Client, CancelEndsCanceled) {
  auto server = start_fake_server(kCancel, 300);
  ASSERT_TRUE(server);
  auto client = make_client(kCancel);
  ASSERT_TRUE(client);
  auto handle = client->request(plan_request("mobile-manipulation", true));
  ASSERT_TRUE(handle);
  auto executing = handle->wait_for_status(
      [](const msg::ExecutionStatus& s) { return s.state == msg::RequestState::kExecuting; },
      kWait);
  ASSERT_TRUE(executing);
  ASSERT_TRUE(client->cancel(handle->request_id(), "test cancel"));
  ASSERT_TRUE(ready(handle->result()));
  const auto& outcome = handle->result().get();
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->state, msg::RequestState::kCanceled);
  EXPECT_EQ(outcome->reason, "test cancel");
  EXPECT_TRUE(handle->wait_for_status(
      [](const msg::ExecutionStatus& s) { return s.state == msg::RequestState::kCanceling; }, 0ms));
}

TEST(Client, InvalidRequestFailsWithTheReason) {
  auto server = start_fake_server(kInvalid);
  ASSERT_TRUE(server);
  auto client = make_client(kInvalid);
  ASSERT_TRUE(client);
  auto handle = client->request(plan_request("bad", false));
  ASSERT_TRUE(handle);
  ASSERT_TRUE(ready(handle->plan()));
  const auto& plan = handle->plan().get();
  ASSERT_TRUE(plan) << plan.error().message;
  EXPECT_EQ(plan->status, msg::PlanStatus::kInvalid);
  EXPECT_EQ(plan->reason, "unknown domain 'bad'");
  ASSERT_TRUE(ready(handle->result()));
  const auto& outcome = handle->result().get();
  ASSERT_TRUE(outcome);
  EXPECT_EQ(outcome->state, msg::RequestState::kFailed);
  EXPECT_EQ(outcome->reason, "unknown domain 'bad'");
}

TEST(Client, NoServerEndsInATimeOutErrorWithoutHanging) {
  Timeouts t;
  t.answer = 500ms;
  auto client = make_client(kNoServer, t);
  ASSERT_TRUE(client);
  std::atomic<int> done_errors{0};
  Callbacks cb;
  cb.on_done = [&](const Result<Outcome>& r) {
    if (!r && r.error().code == ErrorCode::kTimeout) ++done_errors;
  };
  const auto start = std::chrono::steady_clock::now();
  auto handle = client->request(plan_request("mobile-manipulation", true), cb);
  ASSERT_TRUE(handle);
  ASSERT_TRUE(ready(handle->result(), 5s));
  const auto elapsed = std::chrono::steady_clock::now() - start;
  EXPECT_GE(elapsed, 450ms);
  EXPECT_LT(elapsed, 3s);
  const auto& outcome = handle->result().get();
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.error().code, ErrorCode::kTimeout);
  EXPECT_NE(outcome.error().message.find("no answer"), std::string::npos);
  ASSERT_TRUE(ready(handle->plan(), 0ms));
  EXPECT_FALSE(handle->plan().get());
  std::this_thread::sleep_for(100ms);
  EXPECT_EQ(done_errors.load(), 1);
}

TEST(Client, ServerThatNeverAnswersTimesOut) {
  auto server = start_fake_server(kSilent);
  ASSERT_TRUE(server);
  Timeouts t;
  t.answer = 700ms;
  auto client = make_client(kSilent, t);
  ASSERT_TRUE(client);
  ASSERT_TRUE(client->wait_for_server(5s));
  auto handle = client->request(plan_request("silent", false));
  ASSERT_TRUE(handle);
  ASSERT_TRUE(ready(handle->result(), 5s));
  ASSERT_FALSE(handle->result().get());
  EXPECT_EQ(handle->result().get().error().code, ErrorCode::kTimeout);
}

TEST(Client, FollowsARequestStartedByAnotherClient) {
  auto server = start_fake_server(kFollow, 200);
  ASSERT_TRUE(server);
  auto owner = make_client(kFollow);
  auto watcher = make_client(kFollow);
  ASSERT_TRUE(owner && watcher);
  ASSERT_NE(owner->client_id(), watcher->client_id());
  auto started = owner->request(plan_request("mobile-manipulation", true));
  ASSERT_TRUE(started);
  ASSERT_TRUE(started->wait_for_status(
      [](const msg::ExecutionStatus& s) { return s.state == msg::RequestState::kExecuting; },
      kWait));

  // A late joiner: the plan and status come from the server's transient-local history.
  auto followed = watcher->follow(started->request_id());
  ASSERT_TRUE(followed);
  ASSERT_TRUE(ready(followed->plan()));
  ASSERT_TRUE(followed->plan().get());
  EXPECT_EQ(followed->plan().get()->nodes.size(), 7u);
  ASSERT_TRUE(ready(followed->result()));
  const auto& outcome = followed->result().get();
  ASSERT_TRUE(outcome) << outcome.error().message;
  EXPECT_EQ(outcome->state, msg::RequestState::kSucceeded);
  EXPECT_EQ(outcome->status.client_id, owner->client_id());

  const auto known = watcher->requests();
  auto it = std::find_if(known.begin(), known.end(), [&](const RequestInfo& r) {
    return r.request_id == started->request_id();
  });
  ASSERT_NE(it, known.end());
  EXPECT_EQ(it->client_id, owner->client_id());
  EXPECT_EQ(it->state, msg::RequestState::kSucceeded);
  EXPECT_TRUE(it->has_plan);
}

TEST(Client, FollowAfterTheEndGetsTheOutcomeAndListsRequests) {
  auto server = start_fake_server(kFollowAfterEnd);
  ASSERT_TRUE(server);
  auto owner = make_client(kFollowAfterEnd);
  ASSERT_TRUE(owner);
  auto a = owner->request(plan_request("mobile-manipulation", false));
  auto b = owner->request(plan_request("bad", false));
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(ready(a->result()) && ready(b->result()));

  auto late = make_client(kFollowAfterEnd);
  ASSERT_TRUE(late);
  auto followed = late->follow(b->request_id());
  ASSERT_TRUE(followed);
  ASSERT_TRUE(ready(followed->result()));
  ASSERT_TRUE(followed->result().get());
  EXPECT_EQ(followed->result().get()->state, msg::RequestState::kFailed);
  EXPECT_EQ(followed->result().get()->reason, "unknown domain 'bad'");

  // requests() is what has been heard so far: the history of both arrives shortly.
  auto heard_of_both = [&] {
    std::vector<std::string> ids;
    for (const auto& r : late->requests()) ids.push_back(r.request_id);
    return std::find(ids.begin(), ids.end(), a->request_id()) != ids.end() &&
           std::find(ids.begin(), ids.end(), b->request_id()) != ids.end();
  };
  const auto end = std::chrono::steady_clock::now() + 5s;
  while (!heard_of_both() && std::chrono::steady_clock::now() < end) {
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_TRUE(heard_of_both());

  Timeouts quick;
  quick.answer = 500ms;
  auto unknown = late->follow("nobody/1", {}, quick);
  ASSERT_TRUE(unknown);
  ASSERT_TRUE(ready(unknown->result(), 5s));
  ASSERT_FALSE(unknown->result().get());
  EXPECT_EQ(unknown->result().get().error().code, ErrorCode::kTimeout);
}

TEST(Client, LostServerEndsTheRequestWithAnError) {
  // A short participant lease on the fake server, so that its death is noticed in about 1 s
  // (Cyclone's default lease is 10 s).
  std::string full = kvp::dds::loopback_config();
  const auto at = full.find("<Discovery>");
  ASSERT_NE(at, std::string::npos);
  full.insert(at + 11, "<LeaseDuration>1s</LeaseDuration>");
  auto server = start_fake_server(kServerLost, 1000, full);
  ASSERT_TRUE(server);
  auto client = make_client(kServerLost);
  ASSERT_TRUE(client);
  // No standby here: the client waits `takeover` for another server, then reports it lost.
  Timeouts t;
  t.takeover = 1s;
  auto handle = client->request(plan_request("mobile-manipulation", true), {}, t);
  ASSERT_TRUE(handle);
  ASSERT_TRUE(handle->wait_for_status(
      [](const msg::ExecutionStatus& s) { return s.state == msg::RequestState::kExecuting; },
      kWait));
  const auto killed = std::chrono::steady_clock::now();
  server->kill();
  ASSERT_TRUE(ready(handle->result(), 10s));
  const auto& outcome = handle->result().get();
  ASSERT_FALSE(outcome);
  EXPECT_EQ(outcome.error().code, ErrorCode::kServerLost);
  EXPECT_NE(outcome.error().message.find("no standby server took it over"), std::string::npos)
      << outcome.error().message;
  EXPECT_LT(std::chrono::steady_clock::now() - killed, 5s);

  // Following the orphaned request afterwards ends at once too, not after a time-out.
  Timeouts no_answer_limit;
  no_answer_limit.answer = 0ms;
  no_answer_limit.takeover = 1s;
  auto again = client->follow(handle->request_id(), {}, no_answer_limit);
  ASSERT_TRUE(again);
  ASSERT_TRUE(ready(again->result(), 2s));
  ASSERT_FALSE(again->result().get());
  EXPECT_EQ(again->result().get().error().code, ErrorCode::kServerLost);
}

TEST(Client, RefusesAnInvalidRequestBeforeSending) {
  auto client = make_client(kNoDds);
  ASSERT_TRUE(client);
  auto r = plan_request("", false);
  auto handle = client->request(r);
  ASSERT_FALSE(handle);
  EXPECT_EQ(handle.error().code, ErrorCode::kInvalidArgument);
  EXPECT_NE(handle.error().message.find("plan_request.domain"), std::string::npos);

  r = plan_request("mobile-manipulation", false);
  r.request_id = "fixed-id";
  Timeouts none;
  none.answer = 0ms;
  ASSERT_TRUE(client->request(r, {}, none));
  auto again = client->request(r, {}, none);
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("already in use"), std::string::npos);
}

TEST(Client, ShutdownEndsPendingRequests) {
  auto client = make_client(kNoDds);
  ASSERT_TRUE(client);
  Timeouts none;
  none.answer = 0ms;  // would wait forever for an answer
  auto handle = client->request(plan_request("mobile-manipulation", true), {}, none);
  ASSERT_TRUE(handle);
  client.reset();
  ASSERT_TRUE(ready(handle->result(), 0ms));
  ASSERT_FALSE(handle->result().get());
  EXPECT_EQ(handle->result().get().error().code, ErrorCode::kShutdown);
}

TEST(Client, ShutdownFromACallbackDoesNotDeadlock) {
  Timeouts t;
  t.answer = 200ms;
  auto client = make_client(kNoDds, t);
  ASSERT_TRUE(client);
  std::promise<void> called;
  Callbacks cb;
  cb.on_done = [&](const Result<Outcome>&) {
    client->shutdown();
    called.set_value();
  };
  Timeouts never;
  never.answer = 0ms;
  auto first = client->request(plan_request("mobile-manipulation", false), cb);
  auto pending = client->request(plan_request("mobile-manipulation", false), {}, never);
  ASSERT_TRUE(first && pending);
  ASSERT_EQ(called.get_future().wait_for(5s), std::future_status::ready);
  auto later = client->request(plan_request("mobile-manipulation", false));
  ASSERT_FALSE(later);
  EXPECT_EQ(later.error().code, ErrorCode::kShutdown);
  client.reset();  // joins the thread, ends the pending request
  ASSERT_TRUE(ready(pending->result(), 0ms));
  EXPECT_EQ(pending->result().get().error().code, ErrorCode::kShutdown);
}

TEST(Client, RejectsAnOutOfRangeDomain) {
  ClientOptions o;
  o.domain_id = 231;
  auto c = Client::create(o);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, ErrorCode::kInvalidArgument);
}

TEST(Client, ReusesTheSlotsOfEndedRequestsAndDisposesThem) {
  auto server = start_fake_server(kSlots);
  ASSERT_TRUE(server);
  auto watcher = dds::Participant::create({.domain_id = kSlots});
  ASSERT_TRUE(watcher);
  auto keep_all = msg::Topic<msg::PlanRequest>::qos();
  keep_all.history_depth = 0;
  auto requests = dds::Reader<msg::PlanRequest>::create(*watcher, keep_all);
  ASSERT_TRUE(requests);
  auto client = make_client(kSlots);
  ASSERT_TRUE(client);

  std::set<uint32_t> slots;
  std::map<uint32_t, bool> disposed;  // per slot: whether its instance is disposed now
  auto drain = [&] {
    if (auto got = requests->take()) {
      for (auto& s : *got) {
        // A sample taken after the dispose carries the state; once all were taken, an
        // invalid sample (key only) does.
        if (s.info.valid_data) {
          EXPECT_EQ(s.data.client_id, client->client_id());
          slots.insert(s.data.slot);
        }
        disposed[s.data.slot] = s.info.instance_state == DDS_IST_NOT_ALIVE_DISPOSED;
      }
    }
  };
  auto all_disposed = [&] {
    return !disposed.empty() &&
           std::all_of(disposed.begin(), disposed.end(), [](const auto& d) { return d.second; });
  };
  // Two rounds of three requests open at once: the second round reuses the first's slots.
  for (int round = 0; round < 2; ++round) {
    std::vector<RequestHandle> open;
    for (int i = 0; i < 3; ++i) {
      auto h = client->request(plan_request("mobile-manipulation", false));
      ASSERT_TRUE(h) << h.error().message;
      open.push_back(*h);
    }
    for (auto& h : open) {
      ASSERT_TRUE(ready(h.result()));
      ASSERT_TRUE(h.result().get()) << h.result().get().error().message;
    }
    const auto until = std::chrono::steady_clock::now() + 5s;
    do {
      drain();
      std::this_thread::sleep_for(20ms);
    } while (!all_disposed() && std::chrono::steady_clock::now() < until);
    EXPECT_TRUE(all_disposed()) << "round " << round;
  }
  EXPECT_EQ(slots, (std::set<uint32_t>{0, 1, 2}));

  // A late joiner (a server starting now) finds no request to take up: all were disposed.
  auto late = dds::Reader<msg::PlanRequest>::create(*watcher, keep_all);
  ASSERT_TRUE(late);
  std::this_thread::sleep_for(500ms);
  auto got = late->take();
  ASSERT_TRUE(got);
  for (const auto& s : *got) EXPECT_FALSE(s.info.valid_data) << s.data.request_id;
}

// Issue 12, item 9: an embedder's callbacks may capture locals of the thread that waits for the
// result, so none may run once result() is ready. Many plan-only requests from four threads at
// once; each callback checks whether its request's result was already delivered.
TEST(Client, CallbacksNeverRunAfterTheResultIsDelivered) {
  auto server = start_fake_server(kCallbacks, 1);
  ASSERT_TRUE(server);
  Timeouts t;
  t.answer = 20s;
  auto client = make_client(kCallbacks, t);
  ASSERT_TRUE(client && client->wait_for_server(20s));
  std::atomic<int> late{0}, calls{0}, succeeded{0};
  auto worker = [&](int thread) {
    for (int i = 0; i < 60; ++i) {
      // What a callback of this request may touch: valid until the result is delivered.
      auto delivered = std::make_shared<std::atomic<bool>>(false);
      Callbacks cb;
      cb.on_plan = [&, delivered](const msg::Plan&) {
        calls.fetch_add(1);
        std::this_thread::sleep_for(std::chrono::microseconds(200));  // widen any window
        if (delivered->load()) late.fetch_add(1);
      };
      cb.on_status = [&, delivered](const msg::ExecutionStatus&) {
        calls.fetch_add(1);
        if (delivered->load()) late.fetch_add(1);
      };
      cb.on_done = [&, delivered](const Result<Outcome>&) {
        if (delivered->load()) late.fetch_add(1);
      };
      auto req = plan_request("mobile-manipulation", false);
      req.request_id = fmt::format("cb-{}-{}", thread, i);
      auto handle = client->request(req, cb);
      ASSERT_TRUE(handle);
      const auto& result = handle->result().get();
      delivered->store(true);
      if (result && result->succeeded()) succeeded.fetch_add(1);
    }
  };
  std::vector<std::thread> threads;
  for (int i = 0; i < 4; ++i) threads.emplace_back(worker, i);
  for (auto& th : threads) th.join();
  client.reset();
  EXPECT_EQ(succeeded.load(), 240);
  EXPECT_GT(calls.load(), 240);
  EXPECT_EQ(late.load(), 0) << "callbacks ran after their request's result was delivered";
}
