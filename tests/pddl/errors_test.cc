// Bad input must give one `file:line:column: error: ...` at the exact place of the defect.
#include <gtest/gtest.h>

#include <cctype>
#include <string>

#include "knowledge/pddl/load.h"
#include "test_util.h"

namespace kvp::pddl {
namespace {

using test::data;

struct Expected {
  const char* domain;
  const char* problem;  // nullptr: only the domain is loaded
  const char* failing_file;
  int line;
  int column;
  const char* message_part;
};

Error load_error(const Expected& e) {
  if (e.problem == nullptr) {
    auto text = read_text_file(data(e.domain));
    EXPECT_TRUE(text.has_value());
    auto d = load_domain_text(*text, data(e.domain));
    EXPECT_FALSE(d.has_value());
    return d ? Error{} : d.error();
  }
  auto input = load_pddl(data(e.domain), data(e.problem));
  EXPECT_FALSE(input.has_value());
  return input ? Error{} : input.error();
}

class ErrorsTest : public ::testing::TestWithParam<Expected> {};

TEST_P(ErrorsTest, ReportsExactLocation) {
  const Expected& e = GetParam();
  const Error error = load_error(e);
  EXPECT_EQ(error.file, data(e.failing_file));
  EXPECT_EQ(error.where.line, e.line) << error.to_string();
  EXPECT_EQ(error.where.column, e.column) << error.to_string();
  EXPECT_NE(error.message.find(e.message_part), std::string::npos) << error.to_string();
  const std::string expected_prefix = data(e.failing_file) + ":" + std::to_string(e.line) + ":" +
                                      std::to_string(e.column) + ": error: ";
  EXPECT_EQ(error.to_string().rfind(expected_prefix, 0), 0u) << error.to_string();
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, ErrorsTest,
    ::testing::Values(Expected{"bad_unclosed.pddl", nullptr, "bad_unclosed.pddl", 7, 1,
                               "'(' at 1:1 is never closed"},
                      Expected{"bad_extra_paren.pddl", nullptr, "bad_extra_paren.pddl", 6, 21,
                               "expected end of file"},
                      Expected{"bad_undefined_predicate.pddl", nullptr,
                               "bad_undefined_predicate.pddl", 5, 19, "undefined predicate 'q'"},
                      Expected{"bad_undefined_type.pddl", nullptr, "bad_undefined_type.pddl", 3, 24,
                               "undefined type 'blok'"},
                      Expected{"bad_undefined_variable.pddl", nullptr,
                               "bad_undefined_variable.pddl", 5, 16, "undefined variable '?y'"},
                      Expected{"bad_arity.pddl", nullptr, "bad_arity.pddl", 5, 28,
                               "predicate 'p' takes 1 argument, got 2"},
                      Expected{"bombs_domain.pddl", "bad_undefined_object.pddl",
                               "bad_undefined_object.pddl", 4, 27, "undefined object 'b2'"},
                      Expected{"bombs_domain.pddl", "bad_oneof.pddl", "bad_oneof.pddl", 4, 37,
                               "expected a literal in 'oneof' (opened at 4:20)"}),
    [](const ::testing::TestParamInfo<Expected>& info) {
      std::string name = info.param.failing_file;
      name = name.substr(0, name.find('.'));
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(ErrorsTest, MissingFileIsAnErrorNotACrash) {
  auto input = load_pddl(data("no_such_domain.pddl"), data("sense_problem.pddl"));
  ASSERT_FALSE(input.has_value());
  EXPECT_EQ(input.error().to_string(), data("no_such_domain.pddl") + ": error: cannot read file");
}

TEST(ErrorsTest, TypeMismatchIsReported) {
  const std::string domain =
      "(define (domain d) (:types a b) (:predicates (p ?x - a))\n"
      "  (:action act :parameters (?y - b) :effect (p ?y)))";
  auto d = load_domain_text(domain, "inline.pddl");
  ASSERT_FALSE(d.has_value());
  EXPECT_EQ(d.error().to_string(),
            "inline.pddl:2:48: error: '?y' has type 'b' but argument 1 of 'p' has type 'a'");
}

TEST(ErrorsTest, EveryTruncationOfAValidFileFailsCleanly) {
  // Cutting a valid file anywhere must give an error (or, at the very end, success), never a
  // crash: a cheap exhaustive robustness check over the small hand-written files.
  auto domain = read_text_file(data("bombs_domain.pddl"));
  auto problem = read_text_file(data("bombs_problem.pddl"));
  ASSERT_TRUE(domain && problem);
  ASSERT_TRUE(load_pddl_text(*domain, "d", *problem, "p").has_value());
  for (std::size_t n = 0; n + 2 < problem->size(); ++n) {
    auto r = load_pddl_text(*domain, "d", problem->substr(0, n), "p");
    if (!r) {
      EXPECT_EQ(r.error().file, "p");
      EXPECT_GT(r.error().where.line, 0);
    }
  }
}

}  // namespace
}  // namespace kvp::pddl
