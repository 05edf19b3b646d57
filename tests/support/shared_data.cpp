#include "support/shared_data.h"

namespace st::test {

std::filesystem::path OraclePath(const std::string& name) { return SharedPath("oracle/" + name); }

}  // namespace st::test
