#pragma once
// All-or-nothing outputs of a run: everything is written into a staging folder next to the
// output folder (same file system) and moved into place only when the run has succeeded, so a
// failed run leaves the output folder, and every other output file, exactly as they were.
//   StagedOutput(folder, extra_files): checks first that `folder` can be created and written
//     and that every extra output (e.g. --output-mesh) can be created where it is asked for;
//     throws std::invalid_argument with a one-line reason otherwise, before any work is done.
//   dir(): where the run writes; staged(i): where it writes extra file i.
//   commit(is_stale): moves the staged files into `folder` (replacing same-named ones), removes
//     the folder's files for which is_stale(name) holds and that the run did not write (the
//     passes of an earlier, longer run), then moves the extra files to their places.
//   Without commit, the destructor removes the staging folder and touches nothing else.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace anisometric {

class StagedOutput {
 public:
  StagedOutput(const std::filesystem::path& folder, std::vector<std::filesystem::path> extra_files);
  ~StagedOutput();
  StagedOutput(const StagedOutput&) = delete;
  StagedOutput& operator=(const StagedOutput&) = delete;

  const std::filesystem::path& dir() const { return staging_; }
  std::filesystem::path staged(std::size_t i) const;
  void commit(const std::function<bool(const std::string&)>& is_stale);

 private:
  std::filesystem::path folder_, staging_;
  std::vector<std::filesystem::path> extra_;
  bool committed_ = false;
};

}  // namespace anisometric
