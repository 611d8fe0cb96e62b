#include "anisometric/adapt/io/staged_output.hpp"

#include <unistd.h>

#include <fstream>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

namespace anisometric {

namespace fs = std::filesystem;

namespace {

// Creates and removes a probe file in `dir`: the only reliable test that files can be created.
bool can_create_in(const fs::path& dir) {
  const fs::path probe = dir / fmt::format(".anisometric-probe-{}", ::getpid());
  { std::ofstream out(probe); if (!out) return false; }
  std::error_code ec;
  fs::remove(probe, ec);
  return true;
}

// rename, or across file systems copy to a temporary next to `to` then rename.
void move_file(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  fs::rename(from, to, ec);
  if (!ec) return;
  const fs::path temp = to.parent_path() / fmt::format(".{}.tmp{}", to.filename().string(), ::getpid());
  fs::copy_file(from, temp, fs::copy_options::overwrite_existing);
  fs::rename(temp, to);
  fs::remove(from, ec);
}

}  // namespace

StagedOutput::StagedOutput(const fs::path& folder, std::vector<fs::path> extra_files)
    : folder_(fs::absolute(folder).lexically_normal()), extra_(std::move(extra_files)) {
  if (folder_.filename().empty()) folder_ = folder_.parent_path();
  if (fs::exists(folder_) && !fs::is_directory(folder_))
    throw std::invalid_argument(fmt::format("--out '{}' exists and is not a folder", folder.string()));
  fs::path parent = folder_.parent_path();
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw std::invalid_argument(fmt::format("cannot create the folder of --out '{}': {}", folder.string(), ec.message()));
  if (fs::exists(folder_) && !can_create_in(folder_))
    throw std::invalid_argument(fmt::format("--out folder '{}' is not writable", folder.string()));
  for (const fs::path& f : extra_) {
    const fs::path where = fs::absolute(f).parent_path();
    if (fs::is_directory(f)) throw std::invalid_argument(fmt::format("output file '{}' is a folder", f.string()));
    if (!fs::is_directory(where)) throw std::invalid_argument(fmt::format("output file '{}': folder '{}' does not exist", f.string(), where.string()));
    if (!can_create_in(where)) throw std::invalid_argument(fmt::format("output file '{}': cannot create files in '{}'", f.string(), where.string()));
  }
  staging_ = parent / fmt::format(".{}.staging-{}", folder_.filename().string(), ::getpid());
  fs::remove_all(staging_, ec);
  if (!fs::create_directory(staging_, ec) || ec)
    throw std::invalid_argument(fmt::format("cannot create files next to --out '{}' (in '{}')", folder.string(), parent.string()));
}

StagedOutput::~StagedOutput() {
  std::error_code ec;
  if (!committed_) fs::remove_all(staging_, ec);
}

fs::path StagedOutput::staged(std::size_t i) const {
  return staging_ / fmt::format(".extra-{}{}", i, extra_.at(i).extension().string());
}

void StagedOutput::commit(const std::function<bool(const std::string&)>& is_stale) {
  std::error_code ec;
  std::vector<fs::path> extra_staged;
  for (std::size_t i = 0; i < extra_.size(); ++i) extra_staged.push_back(staged(i));
  if (!fs::exists(folder_)) {
    // the usual case of a new folder: one atomic rename (extra files moved out first)
    const fs::path side = staging_.parent_path() / (staging_.filename().string() + "-extra");
    fs::create_directory(side);
    for (fs::path& e : extra_staged) {
      const fs::path moved = side / e.filename();
      fs::rename(e, moved);
      e = moved;
    }
    fs::rename(staging_, folder_);
    committed_ = true;
    for (std::size_t i = 0; i < extra_.size(); ++i) move_file(extra_staged[i], extra_[i]);
    fs::remove_all(side, ec);
    return;
  }
  std::set<std::string> written;
  for (const auto& e : fs::directory_iterator(staging_)) {
    const std::string name = e.path().filename().string();
    if (name.starts_with(".extra-")) continue;
    written.insert(name);
    fs::rename(e.path(), folder_ / name);
  }
  for (const auto& e : fs::directory_iterator(folder_)) {
    const std::string name = e.path().filename().string();
    if (!written.count(name) && is_stale(name)) fs::remove(e.path(), ec);
  }
  for (std::size_t i = 0; i < extra_.size(); ++i) move_file(extra_staged[i], extra_[i]);
  committed_ = true;
  fs::remove_all(staging_, ec);
}

}  // namespace anisometric
