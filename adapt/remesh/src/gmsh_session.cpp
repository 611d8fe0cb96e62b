#include "anisometric/adapt/remesh/gmsh_session.hpp"

#include <gmsh.h>

#include <exception>

namespace anisometric::gmsh_session {

namespace {
bool initialized = false;
int verbosity = 0;
std::string last_gmsh_error() {
  std::string e;
  try {
    gmsh::logger::getLastError(e);
  } catch (...) {
  }
  return e;
}
}  // namespace

void ensure_initialized() {
  if (initialized) return;
  gmsh::initialize(0, nullptr, false);
  initialized = true;
  gmsh::option::setNumber("General.Terminal", verbosity > 0 ? 1 : 0);
  gmsh::option::setNumber("General.Verbosity", verbosity);
  gmsh::option::setNumber("General.AbortOnError", 2);
}

void set_verbosity(int level) {
  verbosity = level;
  if (initialized) {
    gmsh::option::setNumber("General.Terminal", verbosity > 0 ? 1 : 0);
    gmsh::option::setNumber("General.Verbosity", verbosity);
  }
}

void guarded(const std::string& what, const std::function<void()>& body) {
  std::string message;
  try {
    ensure_initialized();
    body();
    return;
  } catch (const GmshError&) {
    throw;
  } catch (const std::string& s) {
    message = s;
  } catch (const char* s) {
    message = s;
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "unknown error";
  }
  const std::string last = last_gmsh_error();
  if (!last.empty() && message.find(last) == std::string::npos) message += " (" + last + ")";
  throw GmshError("gmsh: " + what + " failed: " + message);
}

}  // namespace anisometric::gmsh_session
