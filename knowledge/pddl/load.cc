#include "knowledge/pddl/load.h"

#include <fstream>
#include <sstream>

#include "knowledge/pddl/checker.h"
#include "knowledge/pddl/parser.h"

namespace kvp::pddl {

std::expected<std::string, Error> read_text_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::unexpected(make_error(path, {}, "cannot read file"));
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

std::expected<Domain, Error> load_domain_text(std::string_view text, const std::string& file) {
  auto domain = parse_domain(text, file);
  if (!domain) return std::unexpected(domain.error());
  if (auto c = check_domain(*domain); !c) return std::unexpected(c.error());
  return domain;
}

std::expected<PddlInput, Error> load_pddl_text(std::string_view domain_text,
                                               const std::string& domain_file,
                                               std::string_view problem_text,
                                               const std::string& problem_file) {
  auto domain = load_domain_text(domain_text, domain_file);
  if (!domain) return std::unexpected(domain.error());
  auto problem = parse_problem(problem_text, problem_file);
  if (!problem) return std::unexpected(problem.error());
  auto report = check_problem(*domain, *problem);
  if (!report) return std::unexpected(report.error());
  return PddlInput{std::move(*domain), std::move(*problem), std::move(report->warnings)};
}

std::expected<PddlInput, Error> load_pddl(const std::string& domain_path,
                                          const std::string& problem_path) {
  auto d = read_text_file(domain_path);
  if (!d) return std::unexpected(d.error());
  auto p = read_text_file(problem_path);
  if (!p) return std::unexpected(p.error());
  return load_pddl_text(*d, domain_path, *p, problem_path);
}

}  // namespace kvp::pddl
