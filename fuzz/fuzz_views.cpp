// libFuzzer target: the views-file parser (issue 11).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "view/views_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  st::Bounds b;
  b.min = {-1, -1, -1};
  b.max = {1, 1, 1};
  auto v = st::ParseViews(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json", b);
  if (v.ok() && !v->keyframes.empty()) (void)st::MakeStereoRig(*v, 0, b);
  return 0;
}
