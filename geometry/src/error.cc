#include "geometry/error.h"

namespace kvp::geometry {

std::string_view to_string(ErrorCode code) {
  switch (code) {
    case ErrorCode::kInvalidArgument:
      return "invalid argument";
    case ErrorCode::kNonFinite:
      return "non-finite value";
    case ErrorCode::kNonUnitQuaternion:
      return "non-unit quaternion";
    case ErrorCode::kInvalidPose:
      return "invalid pose";
    case ErrorCode::kTooFewPoints:
      return "too few points";
    case ErrorCode::kDegenerate:
      return "degenerate";
    case ErrorCode::kEmptyMesh:
      return "empty mesh";
    case ErrorCode::kNonManifold:
      return "non-manifold mesh";
    case ErrorCode::kUnknownFormat:
      return "unknown format";
    case ErrorCode::kIoError:
      return "i/o error";
    case ErrorCode::kNotFound:
      return "not found";
    case ErrorCode::kDuplicateName:
      return "duplicate name";
    case ErrorCode::kDecompositionFailed:
      return "decomposition failed";
    case ErrorCode::kInternal:
      return "internal error";
    case ErrorCode::kParseError:
      return "parse error";
  }
  return "unknown error";
}

std::string Error::what() const {
  std::string s(to_string(code));
  if (!message.empty()) {
    s += ": ";
    s += message;
  }
  return s;
}

}  // namespace kvp::geometry
