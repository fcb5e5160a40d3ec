#pragma once
/// @file
/// The one JSON form of a plan: idl/schema/kvp-plan-1.schema.json, written and read here with
/// nlohmann-json. Every producer writes through to_json(): `kvp plan/export/status --format
/// json` (client/), `kvp-plan` on KVP and PDDL (server/tools/), hence the demo's files.
///
/// The model is the wire's (idl/msg/types.h): a msg::Plan, optionally where its execution
/// stands (msg::ExecutionStatus), an input error, and producer-specific `details`. Step ids are
/// always written with the revision they belong to, as `ref` "r<revision>:<step_id>" (step_ref),
/// so that steps of two revisions are never mixed up after a replanning.
///
///   kvp::schema::PlanDocument doc{.producer = "kvp export", .plan = plan};
///   std::string text = kvp::schema::to_json(doc).dump(2);
///   auto back = kvp::schema::from_json(nlohmann::json::parse(text));  // expected<doc, reason>
///
/// No DDS: only the value types and enumeration names of idl/msg/. Pure functions, thread-safe.

#include <cstdint>
#include <expected>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "idl/msg/types.h"

namespace kvp::schema {

/// The `schema` member of every document; the schema file is kvp-plan-1.schema.json. A change
/// that a reader of version 1 cannot read makes a new file and a new id.
inline constexpr std::string_view kPlanSchemaId = "kvp-plan-1";

/// An input that could not be read: where (file, 1-based line and column; 0 when unknown).
struct InputError {
  std::string file;
  int line = 0, column = 0;
  std::string message;
  bool operator==(const InputError&) const = default;
};

struct PlanDocument {
  std::string producer;  ///< what wrote it: "kvp plan", "kvp export", "kvp status", "kvp-plan"
  msg::Plan plan;        ///< the tree (revision 0 and no request id for a plan from files)
  std::optional<msg::ExecutionStatus> execution;  ///< where the execution stands, if asked
  std::optional<InputError> error;                ///< the input error of a PLAN_INVALID
  /// Producer-specific figures (statistics, validation, timings): an object, not checked by the
  /// schema beyond that.
  nlohmann::json details = nlohmann::json::object();
};

/// "r<revision>:<step_id>", e.g. "r2:3": how a step is named in every output.
std::string step_ref(uint32_t revision, uint32_t step_id);
/// The inverse of step_ref; nullopt for anything else.
std::optional<std::pair<uint32_t, uint32_t>> parse_step_ref(std::string_view ref);

/// The document as kvp-plan-1 JSON (enumerations by their idl/msg/names.h names). Branches of
/// a status with revision 0 (an older server) are written with the status's revision.
nlohmann::json to_json(const PlanDocument& doc);

/// Reads a kvp-plan-1 document, checking what the schema says about the tree (children after
/// parents, known enumerations, refs of the right revision); the reason names the first bad
/// field, e.g. "plan.nodes[2].edges[0].child: 1 is not a later node".
std::expected<PlanDocument, std::string> from_json(const nlohmann::json& json);

}  // namespace kvp::schema
