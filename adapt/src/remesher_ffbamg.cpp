// Optional second backend: FreeFem's standalone BAMG (`ffbamg`), as a cross-check of gmsh.
#include <stdexcept>

#include "anisometric/adapt/remesher.hpp"

namespace anisometric {

bool ffbamg_available() { return false; }

std::unique_ptr<Remesher> make_ffbamg_remesher(const RemeshOptions&) {
  throw std::invalid_argument("the ffbamg remesher is not built in this version");
}

}  // namespace anisometric
