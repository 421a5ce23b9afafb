#pragma once
// Where the project's shared data lives: $RYUDO_SHARED, else the folder `shared` beside the checkout.
#include <cstdint>
#include <filesystem>
#include <string>

namespace ryudo::io {

// The data folder of an installed ryudo (`cmake --install`: <prefix>/share/ryudo, holding cases/,
// tools/ and shared/), found beside the running executable (<exe>/../share/ryudo); empty when the
// executable is not an installed one (a build folder).
std::filesystem::path install_data_dir();

// The shared data root; throws InputError naming RYUDO_SHARED if it cannot be found. Searched:
// $RYUDO_SHARED, the folder `shared` beside the source tree, beside the working folder, the source
// tree's own shared/, an install's share/ryudo/shared.
std::filesystem::path shared_root();
// Resolves a path from a case file: "${RYUDO_SHARED}/..." or "shared:..." go to shared_root(),
// a relative path is taken relative to `base_dir` (the case file's folder).
std::filesystem::path resolve_path(const std::string& text, const std::filesystem::path& base_dir);

// Reads an input file whole, refusing before it opens it what would hang or exhaust memory: a missing
// file, a folder, anything that is not a regular file (a FIFO, /dev/zero, a socket) and a file larger
// than max_bytes. `what` names the file in the message ("geometry file"), `expected` says what it should be.
std::string read_input_file(const std::filesystem::path& file, const std::string& what, std::uintmax_t max_bytes,
                            const std::string& expected);

}  // namespace ryudo::io
