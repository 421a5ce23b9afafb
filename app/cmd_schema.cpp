// ryudo schema: prints the case-file schema (the table in docs/case-format.md) or checks a case file.
#include <fmt/format.h>

#include "core/error.hpp"

#include "app/commands.hpp"
#include "coupling/improve.hpp"
#include "io/case.hpp"
#include "io/geometry.hpp"
#include "io/ground.hpp"
#include "io/spec_material.hpp"
#include "io/spec_run.hpp"

namespace {
std::string check_file;
ryudo::app::CommandRegistrar reg("schema", [](CLI::App& root) {
  auto* sub = root.add_subcommand("schema", "print the case-file schema as a Markdown table, or check a case file");
  sub->add_option("--check", check_file, "validate this case file and exit (0 valid, 2 invalid)");
  return []() -> int {
    if (!check_file.empty()) {
      auto c = ryudo::io::CaseFile::load(check_file);
      // the geometry file too, through the .geo whitelist reader (nothing in it can run)
      if (ryudo::io::read_geometry_spec(c).kind == "gmsh") {
        try {
          (void)ryudo::io::load_geometry(c.file("geometry.file"));
        } catch (const ryudo::InputError& e) {
          c.fail("geometry.file", e.what(), "");
        }
      }
      // the ground-calibration file too, checked against the case's materials (as info and run check it)
      if (auto g = ryudo::io::read_case_ground(c)) {
        auto mats = ryudo::io::read_materials(c);
        (void)ryudo::io::apply_ground(c, *g, mats);
      }
      ryudo::coupling::check_improve_modifiers(c);  // sweep: the improve zones against the geometry
      fmt::print("{}: valid (schema 1, {} material(s))\n", check_file, ryudo::io::read_materials(c).size());
      return 0;
    }
    fmt::print("{}", ryudo::io::schema_markdown());
    return 0;
  };
});
}  // namespace
