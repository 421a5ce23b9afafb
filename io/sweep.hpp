#pragma once
// Sweep files (TOML, schema = 1, docs/sweep.md): base cases × axes × packing seeds, expanded into the
// rows of a manifest. Read as strictly as a case file: every key is checked, and a bad sweep file is
// refused (InputError, exit 2) naming the file, the key, its line and what was expected, before any
// run starts. Every row's case is loaded (with its --set overrides) while the sweep is read, so a bad
// override is refused here too.
//
// A row's hash covers its resolved case (every default filled in, the overrides applied) and the
// contents of every file the case names (geometry, motion, any *.file / *_file key): a row whose
// folder holds a summary.json with that hash is finished. Rows whose cases differ only in keys
// `ryudo run --from` may change share one settled state (settle_key): the first of them settles, the
// others branch from its checkpoint_settle.bin.
//
// The build's identity (the hash of the ryudo executable's bytes, Sweep::build) is recorded beside the
// hash: in the manifest and in each row's sweep_row.json. A row finished, or interrupted, by another build
// counts as left and runs again, so a rebuilt ryudo never keeps rows whose results it would not reproduce.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace ryudo::io {

class CaseFile;

struct SweepVariant {
  std::string label;
  std::vector<std::string> set;   // --set key=value, in order
  std::filesystem::path case_file;  // empty: the row's base case
};

struct SweepAxis {
  std::string name;
  std::vector<SweepVariant> variants;
  bool branch = false;  // the rows of this axis must branch from one settled state
};

struct SweepBase {
  std::string label;
  std::filesystem::path case_file;
};

struct SweepRow {
  int index = 0;
  std::string name;    // run.name of the row: OUT/<sweep>/<name>/
  std::string base;    // the base case's label
  std::filesystem::path case_file;
  std::vector<std::string> overrides;               // every --set of the row, run.name last
  std::vector<std::pair<std::string, std::string>> labels;  // axis name -> variant label
  std::optional<long> seed;                         // the seed axis' value (none: the case's own)
  std::string group;   // the name without the seed: the rows of one group differ only in the seed
  std::string hash;        // resolved case + named files
  std::string settle_key;  // what decides the settled state (keys --from may not change, their files)
  int branch_of = -1;      // the row whose settled checkpoint this row branches from; -1: settles itself
  std::string resolved;    // the resolved case text (as `ryudo run` writes resolved.toml)
};

struct Sweep {
  std::filesystem::path file;
  std::string name;
  std::vector<SweepBase> bases;
  std::vector<std::string> set;   // overrides for every row
  std::vector<long> seeds;        // empty: no seed axis
  std::vector<SweepAxis> axes;
  double t_end = -1;              // > 0: ryudo run --t-end
  int threads_per_run = 0;        // 0: cores / jobs
  int jobs = 0;                   // 0: the cores
  bool reuse_settled = true;
  std::string build;              // the identity of the ryudo that runs the rows (build_identity); in the manifest
  std::vector<SweepRow> rows;

  // Reads, validates and expands a sweep file; throws InputError (exit 2) naming file, key, line.
  static Sweep load(const std::filesystem::path& path);
  int settle_runs() const;   // rows that pack and settle (the others branch)
  std::string manifest_toml() const;
};

// Keys `ryudo run --from` may change (what comes after the settled state); the same list as
// coupling/pipeline.cpp's branch check.
bool branch_may_differ(const std::string& key);
// The resolved case as dotted key -> value text (strings without quotes), as the branch check compares.
std::map<std::string, std::string> flatten_case(const CaseFile& cs);
// Hash (two 64-bit FNV-1a in hex) of a resolved case text and the contents of every file the case
// names: keys whose last part is "file" or ends in "_file". `only_settle`: only keys --from may not change.
std::string case_hash(const CaseFile& cs, const std::string& resolved_text, bool only_settle = false);
// The same hash of a file's bytes (the build's identity: the executable's). Throws ryudo::Error when unreadable.
std::string file_hash(const std::filesystem::path& path);
// The same hash of a text (a cache key: calibrate's per-seed results).
std::string text_hash(const std::string& text);

// A flat JSON object (summary.json, sweep_row.json): key -> number, string, bool or null.
using FlatValue = std::variant<std::nullptr_t, double, bool, std::string>;
std::map<std::string, FlatValue> read_flat_json(const std::filesystem::path& path);

}  // namespace ryudo::io
