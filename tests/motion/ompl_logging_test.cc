// OMPL's messages go through spdlog (at debug, never at info), and the planner that runs is the
// configured one: SimpleSetup::setup() before setPlanner() used to pick OMPL's default
// (LBKPIECE1, "No planner specified. Using default.") for every arm plan.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <spdlog/sinks/base_sink.h>
#include <spdlog/spdlog.h>

#include <mutex>
#include <string>
#include <vector>

#include "geometry/motion/arm_planner.h"
#include "geometry/motion/ompl_logging.h"
#include "geometry/motion/robot_collision.h"
#include "geometry/shapes.h"
#include "test_models.h"

namespace kvp::geometry {
namespace {

struct Line {
  spdlog::level::level_enum level;
  std::string text;
};

class CaptureSink : public spdlog::sinks::base_sink<std::mutex> {
 public:
  std::vector<Line> lines() {
    std::lock_guard lock(mutex_);
    return lines_;
  }

 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    lines_.push_back({msg.level, std::string(msg.payload.data(), msg.payload.size())});
  }
  void flush_() override {}

 private:
  std::vector<Line> lines_;
};

class OmplLogging : public ::testing::Test {
 protected:
  void SetUp() override {
    previous_ = spdlog::default_logger();
    sink_ = std::make_shared<CaptureSink>();
    auto logger = std::make_shared<spdlog::logger>("capture", sink_);
    logger->set_level(spdlog::level::debug);
    spdlog::set_default_logger(logger);
    geometry_ = std::make_unique<RobotGeometry>(*RobotGeometry::create(model_));
    chain_ = std::make_unique<KinematicChain>(*KinematicChain::create(model_, "arm"));
  }
  void TearDown() override { spdlog::set_default_logger(previous_); }

  Eigen::VectorXd arm(double a) const {
    Eigen::VectorXd q = model_.home_configuration();
    chain_->insert((Eigen::VectorXd(5) << a, 0.0, -0.3, 0.0, 0.0).finished(), q);
    return q;
  }
  std::vector<Line> ompl_lines() {
    std::vector<Line> out;
    for (auto& l : sink_->lines())
      if (l.text.starts_with("ompl: ")) out.push_back(l);
    return out;
  }
  // A wall between start and goal: the straight motion fails and the planner must search.
  ArmPlan plan_around_wall(PlannerType planner) {
    scene_ = Scene{};
    auto wall = ConvexSet::create({*make_box({0.3, 0.01, 0.2})}, make_translation(0.6, 0, 0.35));
    auto floor = ConvexSet::create({*make_box({2, 2, 0.05})}, make_translation(0, 0, -0.05));
    EXPECT_TRUE(scene_.add("wall", *wall));
    EXPECT_TRUE(scene_.add("floor", *floor));
    RobotCollisionChecker checker(*geometry_, &scene_);
    PlanOptions options;
    options.planner = planner;
    options.time_limit = 10.0;
    options.try_direct = true;
    auto plan = plan_arm_path(*chain_, arm(0.6), arm(-0.6), checker, options);
    EXPECT_TRUE(plan.has_value());
    return plan ? *plan : ArmPlan{};
  }

  RobotModel model_ = testing::katana();
  std::unique_ptr<RobotGeometry> geometry_;
  std::unique_ptr<KinematicChain> chain_;
  Scene scene_;
  std::shared_ptr<CaptureSink> sink_;
  std::shared_ptr<spdlog::logger> previous_;
};

TEST_F(OmplLogging, TheConfiguredPlannerRunsAndItsMessagesAreDebugLines) {
  for (PlannerType planner : {PlannerType::kRRT, PlannerType::kRRTConnect, PlannerType::kKPIECE1}) {
    SCOPED_TRACE(std::string(to_string(planner)));
    const std::size_t before = ompl_lines().size();
    const ArmPlan plan = plan_around_wall(planner);
    ASSERT_EQ(plan.status, PlanStatus::kSolved) << to_string(plan.status);
    const auto lines = ompl_lines();
    ASSERT_GT(lines.size(), before) << "OMPL's messages did not reach spdlog";
    bool own = false;
    for (std::size_t i = before; i < lines.size(); ++i) {
      const Line& l = lines[i];
      EXPECT_EQ(l.level, spdlog::level::debug) << l.text;
      EXPECT_EQ(l.text.find("No planner specified"), std::string::npos) << l.text;
      EXPECT_EQ(l.text.find("LBKPIECE1"), std::string::npos) << l.text;
      own |= l.text.starts_with(fmt::format("ompl: {}: ", to_string(planner)));
    }
    EXPECT_TRUE(own) << "no message of the configured planner " << to_string(planner);
  }
}

TEST_F(OmplLogging, NothingFromOmplWhenSpdlogLogsInfo) {
  spdlog::default_logger()->set_level(spdlog::level::info);
  const ArmPlan plan = plan_around_wall(PlannerType::kRRTConnect);
  ASSERT_EQ(plan.status, PlanStatus::kSolved) << to_string(plan.status);
  EXPECT_TRUE(ompl_lines().empty()) << ompl_lines().front().text;
}

}  // namespace
}  // namespace kvp::geometry
