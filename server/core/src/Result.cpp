#include <warpvis/core/Result.h>

namespace warpvis {

const char* toString(ErrorCode code) {
  switch (code) {
    case ErrorCode::InvalidArgument: return "invalid argument";
    case ErrorCode::NotFound: return "not found";
    case ErrorCode::BadData: return "bad data";
    case ErrorCode::LimitExceeded: return "limit exceeded";
    case ErrorCode::Unavailable: return "unavailable";
    case ErrorCode::Internal: return "internal error";
    case ErrorCode::Cancelled: return "cancelled";
  }
  return "unknown error";
}

}  // namespace warpvis
