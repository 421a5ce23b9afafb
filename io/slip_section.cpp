#include "io/slip_section.hpp"

#include "core/error.hpp"
#include "io/spec.hpp"

namespace ryudo::io {

SlipSectionFile read_slip_section(const std::filesystem::path& path) {
  SlipSectionFile s;
  s.file = path.string();
  const SpecTable t = read_spec(path, "a TOML section file (docs/slip.md)");
  t.allow({"name", "unit_weight_water_N_per_m3", "kh_liquefaction", "water_table", "river_water", "H_m", "crest_x_m", "layers",
           "barriers", "structures", "improved", "search"});
  s.name = t.str("name");
  s.unit_weight_water_N_per_m3 = t.num("unit_weight_water_N_per_m3", s.unit_weight_water_N_per_m3);
  s.kh_liquefaction = t.num("kh_liquefaction", s.kh_liquefaction);
  s.water_table = t.points("water_table");
  s.river_water = t.points("river_water");
  s.H_m = t.num("H_m");
  s.crest_x_m = t.num("crest_x_m");
  if (!t.has("layers")) throw InputError(s.file, "layers", "missing", "[[layers]] tables with polygon and strength");
  for (const auto& lt : t.tables("layers")) {
    lt.allow({"name", "polygon", "unit_weight_N_per_m3", "phi_deg", "c_Pa", "du_ratio", "R_L20"});
    SlipSectionFile::Layer L;
    L.name = lt.str("name");
    L.polygon = lt.points("polygon");
    L.unit_weight_N_per_m3 = lt.num("unit_weight_N_per_m3");
    L.phi_deg = lt.num("phi_deg");
    L.c_Pa = lt.num("c_Pa");
    L.du_ratio = lt.num("du_ratio");
    L.R_L20 = lt.num("R_L20");
    s.layers.push_back(std::move(L));
  }
  for (const auto& bt : t.tables("barriers")) {
    bt.allow({"name", "line"});
    s.barriers.push_back({bt.str("name"), bt.points("line")});
  }
  for (const auto& bt : t.tables("structures")) {
    bt.allow({"name", "line"});
    s.structures.push_back({bt.str("name"), bt.points("line")});
  }
  s.improved = t.strs("improved");
  if (const auto st = t.table("search")) {
    st->allow({"xc_min_m", "xc_max_m", "yc_min_m", "yc_max_m", "yt_min_m", "yt_max_m", "nx", "ny", "nt"});
    SlipSectionFile::Search so;
    so.xc_min_m = st->num("xc_min_m");
    so.xc_max_m = st->num("xc_max_m");
    so.yc_min_m = st->num("yc_min_m");
    so.yc_max_m = st->num("yc_max_m");
    so.yt_min_m = st->num("yt_min_m");
    so.yt_max_m = st->num("yt_max_m");
    so.nx = st->num("nx");
    so.ny = st->num("ny");
    so.nt = st->num("nt");
    s.search = so;
  }
  return s;
}

}  // namespace ryudo::io
