// libFuzzer target: the VTK .vtu parser and the mesh validation (mesh_readers.hpp).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "anisometric/adapt/io/mesh_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)anisometric::validate_mesh_data(anisometric::parse_vtu({reinterpret_cast<const char*>(data), size}));
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
