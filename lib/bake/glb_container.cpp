#include "bake/glb_container.h"

namespace st {
namespace {
void Append32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}
}  // namespace

Result<std::vector<std::uint8_t>> AssembleGlb(std::string text, std::vector<std::uint8_t> bin) {
  while (text.size() % 4) text.push_back(' ');
  while (bin.size() % 4) bin.push_back(0);
  const std::size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
  if (total > 0xFFFFFFFFu) return ProcessingError(".glb would exceed 4 GiB");
  std::vector<std::uint8_t> out;
  out.reserve(total);
  Append32(out, 0x46546C67u);  // "glTF"
  Append32(out, 2);
  Append32(out, static_cast<std::uint32_t>(total));
  Append32(out, static_cast<std::uint32_t>(text.size()));
  Append32(out, 0x4E4F534Au);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  if (!bin.empty()) {
    Append32(out, static_cast<std::uint32_t>(bin.size()));
    Append32(out, 0x004E4942u);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
  }
  return out;
}

}  // namespace st
