#pragma once
// Crash-safe output: a file is written under a temporary name in the same folder and renamed
// over the final name only once complete, so a failure never leaves a half-written file in
// place of a good one.
// Inputs: the final path and a writer of a temporary file next to it. Throws std::runtime_error
// when the file cannot be written or moved (the final path is then untouched), and whatever the
// writer throws.
#include <filesystem>
#include <functional>
#include <string>

namespace anisometric {

// Calls write(temp_path) then renames temp_path to `path`; on any exception the temporary
// file is removed and the exception propagates (the old `path`, if any, is untouched).
void write_atomically(const std::filesystem::path& path, const std::function<void(const std::filesystem::path&)>& write);
// The same for text content.
void write_text_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace anisometric
