// The grounded Task API used without the text language (the example of knowledge/task.h).
#include <gtest/gtest.h>

#include "knowledge/planner.h"
#include "knowledge/semantics.h"
#include "knowledge/validator.h"

namespace kvp::knowledge {
namespace {

class NoExterns : public ExternOracle {
 public:
  std::optional<StateFootprint> footprint(const Task&, ExternAtomId) const override {
    return StateFootprint{};
  }
  ExternResult evaluate(const Task&, ExternAtomId, const KnowledgeState&) override {
    return {true, ""};
  }
};

TEST(TaskApi, HeaderExampleBuildsAndPlans) {
  TaskBuilder b;
  TypeId loc_t = b.add_type("location");
  ObjectId l1 = b.add_object("l1", loc_t), l2 = b.add_object("l2", loc_t);
  TermId close = b.term("isCloseTo", {});
  AtomId empty = b.atom("handEmpty", {});
  GroundAction move;
  move.name = "moveCloseTo";
  move.args = {l2};
  move.pre = {Condition::not_k_eq(close, l2)};
  move.effects = {Effect::set_value(close, l2)};
  b.add_action(std::move(move));
  b.init_value(close, l1);
  b.init_atom(empty, true);
  b.add_goal(Condition::k_eq(close, l2));
  Task task = std::move(b).build();
  EXPECT_EQ(task.action_name(0), "moveCloseTo(l2)");
  EXPECT_EQ(task.condition_name(task.goal()[0]), "K(isCloseTo = l2)");
  NoExterns oracle;
  PlanResult r = plan(task, oracle);
  ASSERT_EQ(r.status, PlanStatus::kSolved);
  EXPECT_EQ(r.plan.first_path(), std::vector<ActionId>{0});
  EXPECT_TRUE(validate(task, r.plan, oracle).ok);
}

TEST(TaskApi, BuilderInternsAndRejectsDanglingIds) {
  TaskBuilder b;
  TypeId t = b.add_type("t");
  EXPECT_EQ(b.add_type("t"), t);
  ObjectId x = b.add_object("x", t);
  EXPECT_EQ(b.atom("p", {x}), b.atom("p", {x}));
  EXPECT_EQ(b.find_atom("p", {x}), b.atom("p", {x}));
  EXPECT_FALSE(b.find_atom("q", {x}));
  b.add_goal(Condition::k(42));
  EXPECT_THROW((void)std::move(b).build(), std::logic_error);
}

}  // namespace
}  // namespace kvp::knowledge
