#include "support/shared_data.h"

namespace st::test {

std::filesystem::path SharedRoot() {
  if (const char* env = std::getenv("STEREOTOON_SHARED")) return env;
  return std::filesystem::path(STEREOTOON_SOURCE_DIR) / ".." / "shared";
}

std::filesystem::path OraclePath(const std::string& name) { return SharedRoot() / "oracle" / name; }

}  // namespace st::test
