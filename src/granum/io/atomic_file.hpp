// Atomic file output: write to a temporary file beside the target, flush, then rename over it.
// A run killed at any instant leaves either the old file or the new one, never half a file.
#pragma once
#include <filesystem>
#include <string_view>

namespace granum::io {

// Throws std::runtime_error naming the path on failure.
void write_atomically(const std::filesystem::path& path, std::string_view contents);

}  // namespace granum::io
