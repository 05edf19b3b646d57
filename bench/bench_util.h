// Shared by the Google Benchmark programs in bench/: where the shared test meshes are.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <string>

namespace st::bench {

// ../shared/assets/meshes beside the checkout, or $STEREOTOON_SHARED_MESHES (as the tests).
inline std::filesystem::path MeshPath(const std::string& name) {
  if (const char* env = std::getenv("STEREOTOON_SHARED_MESHES"))
    return std::filesystem::path(env) / name;
  return std::filesystem::path(STEREOTOON_SOURCE_DIR) / ".." / "shared" / "assets" / "meshes" /
         name;
}

}  // namespace st::bench
