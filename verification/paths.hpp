#pragma once
// Where `ryudo verify` finds the project's cases and writes its results, whatever the working folder:
// the cases from $RYUDO_ROOT, else an install's share/ryudo beside the executable (`cmake --install`,
// io::install_data_dir), else the source tree the binary was built from (RYUDO_SOURCE_ROOT, a
// compile definition), else an error naming both; the results under the output root `ryudo verify
// --out` sets ($RYUDO_OUT, else ./out).
#include <filesystem>
#include <string>

namespace ryudo::verification {

// The project root holding cases/. Throws InputError naming RYUDO_ROOT and the build's source tree
// when neither holds a cases/ folder.
std::filesystem::path project_root();
// A file of the project (e.g. "cases/single_pile/case1.toml") under project_root().
std::filesystem::path project_file(const std::string& rel);
// The output root: $RYUDO_OUT (set by `ryudo verify --out`), else "out".
std::filesystem::path out_root();

}  // namespace ryudo::verification
