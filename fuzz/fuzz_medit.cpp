// libFuzzer target: the medit .mesh/.sol parser and the mesh validation (mesh_readers.hpp).
// The input is the .mesh text, then optionally a NUL byte and the .sol text.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string_view>

#include "anisometric/adapt/io/mesh_readers.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view all(reinterpret_cast<const char*>(data), size);
  const std::size_t nul = all.find('\0');
  const std::string_view mesh = all.substr(0, nul), sol = nul == std::string_view::npos ? std::string_view() : all.substr(nul + 1);
  try {
    (void)anisometric::validate_mesh_data(anisometric::parse_medit(mesh, sol));
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
