#pragma once
// Where the project's shared data lives: $RYUDO_SHARED, else the folder `shared` beside the checkout.
#include <filesystem>
#include <string>

namespace ryudo::io {

// The shared data root; throws InputError naming RYUDO_SHARED if it cannot be found.
std::filesystem::path shared_root();
// Resolves a path from a case file: "${RYUDO_SHARED}/..." or "shared:..." go to shared_root(),
// a relative path is taken relative to `base_dir` (the case file's folder).
std::filesystem::path resolve_path(const std::string& text, const std::filesystem::path& base_dir);

}  // namespace ryudo::io
