// OFF reader: to be written (see read_mesh.h for the contract).
#include "mesh/read_mesh.h"

namespace st {

Result<Mesh> ReadOff(std::string_view, const std::string& name, const ReadOptions&, ReadInfo*) {
  return InvalidInput(name + ": OFF input is not implemented yet");
}

}  // namespace st
