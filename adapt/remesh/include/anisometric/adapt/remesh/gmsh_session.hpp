#pragma once
// One gmsh API session per process, initialised on first use, and the conversion of gmsh's
// errors (it throws std::string, or sets a last error) into GmshError, so the program
// reports them and never aborts.
#include <functional>
#include <stdexcept>
#include <string>

namespace anisometric {

class GmshError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace gmsh_session {
// Initialise gmsh (once) with quiet terminal output, AbortOnError = 2 (throw).
void ensure_initialized();
// Verbosity: 0 silent (errors captured, not printed), up to 5.
void set_verbosity(int level);
// Run `body` with gmsh errors turned into GmshError("gmsh: <what> failed: <message>").
void guarded(const std::string& what, const std::function<void()>& body);
}  // namespace gmsh_session

}  // namespace anisometric
