#pragma once
#include <filesystem>
#include <string_view>

namespace micpdem {

// Writes `content` to `path` so that readers see either the old file or the complete new one:
// the bytes go to a temporary file in the same folder, which is then renamed over the target.
void write_file_atomically(const std::filesystem::path& path, std::string_view content);

}  // namespace micpdem
