#pragma once
// Runs third-party code that may abort, crash or allocate without bound (gmsh's BAMG: an
// exception thrown inside its OpenMP region calls std::terminate, assertion failures in
// bamg::Triangles::FindTriangleContening, an octree that grows to gigabytes) in a forked
// child process, so that the program reports a failure instead of dying.
//   body: runs in the child; returns the result bytes, or throws (its what() is reported).
//   The child's stdout/stderr are captured; the result comes back through a pipe.
// Throws IsolatedFailure("<what>: <reason>") when the child throws, is killed by a signal,
// exceeds `max_rss_bytes` of resident memory (killed) or exits without a result; the reason
// quotes the last error line the child printed. The child must not start threads of its
// own pools that the parent already used (libgomp: gmsh is run with one thread there).
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <string>

namespace anisometric {

class IsolatedFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Default memory bound: half the machine's RAM, at most 16 GiB.
std::size_t default_isolation_memory_limit();

std::string run_isolated(const std::string& what, const std::function<std::string()>& body,
                         std::size_t max_rss_bytes = default_isolation_memory_limit());

}  // namespace anisometric
