// Errors of the geometry layer: every fallible call returns Result<T> = std::expected<T, Error>.
#pragma once

#include <expected>
#include <string>
#include <string_view>
#include <utility>

namespace kvp::geometry {

enum class ErrorCode {
  kInvalidArgument,    // a parameter out of range (negative tolerance, zero pieces, ...)
  kNonFinite,          // NaN or infinity in a coordinate, pose or parameter
  kNonUnitQuaternion,  // a quaternion whose norm is not 1 within tolerance
  kInvalidPose,        // a rotation matrix that is not orthonormal with determinant +1
  kTooFewPoints,       // fewer than 4 distinct points for a hull
  kDegenerate,         // zero-volume hull (coplanar, collinear or coincident points)
  kEmptyMesh,          // a mesh or file with no triangles
  kNonManifold,    // a mesh edge shared by more than two triangles, or open where closed is needed
  kUnknownFormat,  // a file format assimp cannot read or write
  kIoError,        // a file that cannot be read or written
  kNotFound,       // a name that is not in the scene
  kDuplicateName,  // a name already in the scene
  kDecompositionFailed,  // HACD or a hull of a piece failed
  kInternal,             // a library failed in a way the caller cannot fix
  kParseError,           // a file in a known format whose content cannot be read
};

std::string_view to_string(ErrorCode code);

struct Error {
  ErrorCode code = ErrorCode::kInternal;
  std::string message;

  // "degenerate: points are coplanar (volume 0)"
  std::string what() const;
};

template <class T>
using Result = std::expected<T, Error>;

inline std::unexpected<Error> make_error(ErrorCode code, std::string message) {
  return std::unexpected<Error>(Error{code, std::move(message)});
}

}  // namespace kvp::geometry
