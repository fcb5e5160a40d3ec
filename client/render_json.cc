#include "client/render.h"
#include "idl/schema/plan_json.h"

namespace kvp::client {

// The client writes and reads plans only through the project's one plan schema
// (idl/schema/plan_json.h), so `kvp plan/export/status --format json` and kvp-plan agree.
nlohmann::json plan_to_json(const msg::Plan& plan, const msg::ExecutionStatus* status,
                            const std::string& producer) {
  schema::PlanDocument doc;
  doc.producer = producer;
  doc.plan = plan;
  if (status) doc.execution = *status;
  return schema::to_json(doc);
}

Result<msg::Plan> plan_from_json(const nlohmann::json& json) {
  auto doc = schema::from_json(json);
  if (!doc) return fail(ErrorCode::kInvalidArgument, doc.error());
  return std::move(doc->plan);
}

}  // namespace kvp::client
