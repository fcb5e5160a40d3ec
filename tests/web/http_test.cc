// kvp-web's HTTP side on 127.0.0.1 with an ephemeral port: the JSON API, the SVG, the event
// stream and the refusal to cancel without --allow-cancel. No DDS.
#include "client/web/http_server.h"

#include <gtest/gtest.h>
#include <httplib.h>

#include <random>
#include <thread>

#include <fmt/format.h>

#include "plan_gen.h"

using namespace kvp;
using namespace std::chrono_literals;
using Json = nlohmann::json;

namespace {

struct Fixture {
  client::web::FleetModel model;
  client::web::SvgCache svgs{
      [this](const std::string& id, uint32_t rev) { return model.held_plan(id, rev); }};
  std::unique_ptr<client::web::HttpServer> server;

  explicit Fixture(client::web::HttpOptions options = {}) {
    options.port = 0;
    auto s = client::web::HttpServer::start(std::move(options), model, svgs);
    if (s) server = std::move(*s);
  }
  httplib::Client http() const {
    httplib::Client c("127.0.0.1", server->port());
    c.set_read_timeout(30, 0);
    return c;
  }
};

}  // namespace

TEST(WebHttp, ServesThePageAndTheJsonApi) {
  Fixture f;
  ASSERT_TRUE(f.server);
  std::mt19937 rng(11);
  auto plan = test::web::random_plan(rng, "robot/1", 1, 40);
  f.model.on_plan(plan);
  f.model.on_status(test::web::status_of("robot/1", 0, msg::RequestState::kExecuting, 5));
  auto c = f.http();
  auto page = c.Get("/");
  ASSERT_TRUE(page);
  EXPECT_EQ(page->status, 200);
  EXPECT_NE(page->body.find("<script src=\"/app.js\">"), std::string::npos);
  EXPECT_EQ(c.Get("/app.js")->status, 200);
  EXPECT_EQ(c.Get("/app.css")->status, 200);
  auto list = Json::parse(c.Get("/api/requests")->body);
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0]["id"], "robot/1");
  EXPECT_EQ(list[0]["state"], "executing");
  auto detail = c.Get("/api/request?id=robot%2F1");
  ASSERT_EQ(detail->status, 200);
  EXPECT_EQ(Json::parse(detail->body)["id"], "robot/1");
  EXPECT_EQ(c.Get("/api/request?id=nobody")->status, 404);
  auto pj = c.Get("/api/plan?id=robot%2F1&rev=1");
  ASSERT_EQ(pj->status, 200);
  EXPECT_EQ(Json::parse(pj->body)["nodes"].size(), plan.nodes.size());
  EXPECT_EQ(c.Get("/api/plan?id=robot%2F1&rev=x")->status, 400);
  auto svg = c.Get("/api/svg?id=robot%2F1&rev=1");
  ASSERT_EQ(svg->status, 200);
  EXPECT_NE(svg->body.find(fmt::format("id=\"r1-s{}\"", plan.nodes[0].step_id)), std::string::npos);
  EXPECT_EQ(c.Get("/api/svg?id=robot%2F1&rev=2")->status, 404);
  // Rendered once: a second request is served from the cache.
  EXPECT_EQ(c.Get("/api/svg?id=robot%2F1&rev=1")->status, 200);
  EXPECT_EQ(f.svgs.renders(), 1u);
  auto health = Json::parse(c.Get("/api/health")->body);
  EXPECT_GT(health["rss_bytes"].get<size_t>(), 0u);
  EXPECT_FALSE(health["cancel_allowed"].get<bool>());
  EXPECT_EQ(c.Get("/scene.glb")->status, 404);
}

TEST(WebHttp, RefusesToCancelWithoutTheCancelRight) {
  Fixture f;
  ASSERT_TRUE(f.server);
  auto r = f.http().Post("/api/cancel?id=a");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 403);
}

TEST(WebHttp, CancelsThroughTheCancelerWhenAllowed) {
  std::vector<std::string> asked;
  client::web::HttpOptions o;
  o.cancel = [&asked](const std::string& id, const std::string&) -> client::Result<void> {
    asked.push_back(id);
    return {};
  };
  Fixture f(o);
  ASSERT_TRUE(f.server);
  auto r = f.http().Post("/api/cancel?id=c%2F7");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200);
  EXPECT_EQ(asked, std::vector<std::string>{"c/7"});
}

TEST(WebHttp, ListensOnLoopbackByDefault) {
  EXPECT_EQ(client::web::HttpOptions{}.host, "127.0.0.1");
}

TEST(WebHttp, TheEventStreamCarriesEachChange) {
  Fixture f;
  ASSERT_TRUE(f.server);
  std::string received;
  std::atomic<bool> done{false};
  std::thread reader([&] {
    auto c = f.http();
    c.Get("/api/events", [&](const char* data, size_t n) {
      received.append(data, n);
      if (received.find("\"id\":\"late\"") != std::string::npos) done = true;
      return !done;
    });
  });
  // The stream is open once the server holds it; then each change must arrive.
  for (int i = 0; i < 600 && !done; ++i) {
    f.model.on_status(test::web::status_of("late", 2, msg::RequestState::kExecuting, i));
    std::this_thread::sleep_for(50ms);
  }
  f.server->stop();
  reader.join();
  EXPECT_TRUE(done) << received;
  EXPECT_NE(received.find("event: change\ndata: "), std::string::npos);
}

// The server republishes a revision once dispatch has chosen its robots: same request, same
// revision, other content. The picture must follow (it used to keep the first one).
TEST(WebHttp, ARevisionRepublishedWithItsRobotsIsDrawnAgain) {
  Fixture f;
  ASSERT_TRUE(f.server);
  std::mt19937 rng(1807);
  auto plan = test::web::random_plan(rng, "fleet/3", 2, 60);
  for (auto& n : plan.nodes) n.robot_id.clear();
  f.model.on_plan(plan);
  auto c = f.http();
  auto first = c.Get("/api/svg?id=fleet%2F3&rev=2");
  ASSERT_EQ(first->status, 200);
  const std::string robot = fmt::format("robot{}", rng() % 1000 + 1000);
  EXPECT_EQ(first->body.find(robot), std::string::npos);
  const auto hash1 = Json::parse(c.Get("/api/plan?id=fleet%2F3&rev=2")->body)["hash"];

  for (auto& n : plan.nodes) n.robot_id = robot;
  plan.stamp.sec += 1;
  f.model.on_plan(plan);
  const auto pj = Json::parse(c.Get("/api/plan?id=fleet%2F3&rev=2")->body);
  EXPECT_NE(pj["hash"], hash1);
  EXPECT_EQ(pj["nodes"][0]["robot_id"], robot);
  const auto detail = Json::parse(c.Get("/api/request?id=fleet%2F3")->body);
  EXPECT_EQ(detail["revisions"][0]["hash"], pj["hash"]);
  auto second = c.Get("/api/svg?id=fleet%2F3&rev=2&h=" + pj["hash"].get<std::string>());
  ASSERT_EQ(second->status, 200);
  EXPECT_NE(second->body.find(robot), std::string::npos) << "the old picture was served";
  EXPECT_EQ(second->get_header_value("X-Plan-Hash"), pj["hash"]);
  EXPECT_EQ(second->get_header_value("Cache-Control"), "private, max-age=3600");
  EXPECT_EQ(f.svgs.renders(), 2u);
  // A stale hash in the URL gets the current picture, not to be kept under that URL.
  auto stale = c.Get("/api/svg?id=fleet%2F3&rev=2&h=" + hash1.get<std::string>());
  EXPECT_NE(stale->body.find(robot), std::string::npos);
  EXPECT_EQ(stale->get_header_value("Cache-Control"), "no-store");

  // Republished unchanged (a new stamp only): the same hash, no new rendering.
  plan.stamp.sec += 1;
  f.model.on_plan(plan);
  EXPECT_EQ(Json::parse(c.Get("/api/plan?id=fleet%2F3&rev=2")->body)["hash"], pj["hash"]);
  EXPECT_EQ(c.Get("/api/svg?id=fleet%2F3&rev=2")->status, 200);
  EXPECT_EQ(f.svgs.renders(), 2u);
}

// The background prefetch (what kvp-web runs for every plan sample) renders the new content
// too, so the page's fetch after the change event is a cache hit.
TEST(WebHttp, PrefetchRendersARepublishedRevision) {
  Fixture f;
  std::mt19937 rng(99);
  auto plan = test::web::random_plan(rng, "p", 1, 30);
  f.model.on_plan(plan);
  f.svgs.prefetch("p", 1);
  for (int i = 0; i < 3000 && f.svgs.renders() < 1; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_EQ(f.svgs.renders(), 1u);
  plan.nodes[0].robot_id = "late-robot";
  f.model.on_plan(plan);
  f.svgs.prefetch("p", 1);
  for (int i = 0; i < 3000 && f.svgs.renders() < 2; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(f.svgs.renders(), 2u);
  auto svg = f.svgs.get("p", 1);
  ASSERT_TRUE(svg);
  EXPECT_NE(svg->text->find("late-robot"), std::string::npos);
  EXPECT_EQ(f.svgs.renders(), 2u);
}

// A plan over svg_max_nodes is not drawn unless asked (&force=1): the page offers a download.
TEST(WebHttp, APlanOverTheDrawingLimitIsDrawnOnlyWhenForced) {
  client::web::HttpOptions o;
  std::mt19937 rng(314);
  o.svg_max_nodes = 40 + rng() % 40;
  Fixture f(o);
  ASSERT_TRUE(f.server);
  auto small = test::web::random_plan(rng, "s", 1, o.svg_max_nodes - 10);
  auto big = test::web::long_plan(rng, "b", 1, o.svg_max_nodes + 20);
  ASSERT_LE(small.nodes.size(), o.svg_max_nodes);
  ASSERT_GT(big.nodes.size(), o.svg_max_nodes);
  f.model.on_plan(small);
  f.model.on_plan(big);
  auto c = f.http();
  EXPECT_EQ(c.Get("/api/svg?id=s&rev=1")->status, 200);
  auto refused = c.Get("/api/svg?id=b&rev=1");
  ASSERT_EQ(refused->status, 413);
  EXPECT_EQ(Json::parse(refused->body)["nodes"], big.nodes.size());
  EXPECT_EQ(f.svgs.renders(), 1u);
  auto forced = c.Get("/api/svg?id=b&rev=1&force=1");
  ASSERT_EQ(forced->status, 200);
  EXPECT_NE(forced->body.find(fmt::format("id=\"r1-s{}\"", big.nodes.back().step_id)),
            std::string::npos);
  EXPECT_EQ(Json::parse(c.Get("/api/health")->body)["svg_max_nodes"], o.svg_max_nodes);
}
