#pragma once
// Improved ground built into a settled state (#21 item 2): `[modifiers.NAME] kind = "improve"`.
// At install, after settling (as the ground is treated in the field, after it exists), every free soil
// disc whose centre lies inside the zone (`polygon = [[x, y], ...]` in m, or `group` = a gmsh physical
// surface) takes the material `material` names (a `[materials.NAME]` table with `group = ""`: no packing
// region of its own, so the zone changes nothing before install), and every pair of such discs within
// 0.05 R̄ of touching gets a parallel bond (dem::Model::bond_pairs) with the bond modifier's keys
// (bond_tensile_Pa, bond_shear_Pa: unbreakable when left out; bond_kn_N_per_m: the material's kn;
// bond_ks_N_per_m: = bond kn). Install: (1) the discs inside every enabled zone take the material
// (dem::Model::set_disc_material: positions and contact histories kept, the pair laws follow at once; a
// contact whose law kind changes starts afresh); (2) the section comes to rest again under the improved
// material (local damping stages.load.local_damping until the unbalanced ratio is back at what it was
// before the improvement, or stages.settle.tolerance if that is larger; at least 0.1 s, at most
// stages.load.t_max_s / 2) — also when every improve modifier of the
// case is switched off (enabled = false), so the rows of a layout set differ only in their zones;
// (3) the bonds form, unloaded, in that state. Layouts that differ only in their zones therefore
// branch from one settled state (`ryudo run --from`, `ryudo sweep`).
// area_ratio < 1 with pattern = "walls" and wall_width_m (docs/sweep.md): only the discs in n vertical walls inside the
// zone take the material (n = round(area_ratio × zone width / wall_width_m), each area_ratio × width / n wide, centred
// in n equal bays); summary.json improved.NAME.area_ratio_requested / _geometric / _achieved, walls, wall_width_m,
// wall_spacing_m. Walls and gaps narrower than 4 radius_m are refused before any work.
// A pile inside a zone (its proxies' centres in the improved part): the zone's discs touching a proxy are bonded to
// it with the zone's bond keys (include_pile, default true); summary.json improved_pile_bonds.
// The rough base (stages.shake.rough_base) is chosen at the start of the install, in the host soil (Built::rough_base,
// stages.cpp rough_base_choice): its discs stay host soil and the shake fixes exactly them.
// summary.json: improved_discs, improved_discs_skipped (centres inside but left out: the rough base's, fixed discs, and discs a
// scale_stiffness modifier gave a material of its own; each zone with some says so in run.log), improved_area_m2
// (disc area inside the zones), improved_bonds,
// improved_bonds_broken, improved_relax_s and improved_relax_unbalanced_ratio (step 2), improved_tau_ratio_max and _mean (per bond of the zones at the end: τ/τ_bond
// of an intact bond, 1 for a broken one; only when bond_shear_Pa is given); the zone's soil at the end (the contact laws' forces on
// its discs, bonds apart: Love–Weber mean stress): improved.NAME.soil_tau_Pa and, with the material's tau_max_Pa,
// improved.NAME.soil_tau_ratio, improved_soil_tau_ratio_max and _mean (docs/sweep.md).
#include <cstddef>
#include <memory>
#include <vector>

#include "core/vec2.hpp"
#include "coupling/extension.hpp"
#include "io/case.hpp"
#include "io/geometry.hpp"
#include "io/spec_material.hpp"
#include "io/spec_modifier.hpp"

namespace ryudo::coupling {

// Every check of the improve modifiers against the case and its geometry, before any work: a polygon
// with fewer than 3 points, of no area, self-intersecting or with a vertex outside the model's bounding
// box, a zone that overlaps no packed region, neither or both of polygon and group, a material table
// missing or with a packing region of its own, keys of another modifier kind, a bond strength <= 0;
// a polygon or material key on a modifier of another kind. Throws InputError naming the file and the key.
// A material with group = "" that no improve modifier names is only warned about (a spare improved
// material that a sweep variant names with --set modifiers.NAME.material=...).
void check_improve_modifiers(const io::CaseFile& cs, const io::Geometry& geo, bool warn_unused = true);  // sweep plan: false
// The same on the case's typed keys (io::read_modifier_keys, io::read_materials: the case's own materials,
// geometry.periodic_x, whether it has [piles.*]); `cs` names the file, key and line of an error.
void check_improve_modifiers(const io::CaseFile& cs, const std::vector<io::ModifierKeys>& mods,
                             const std::vector<io::MaterialSpec>& mats, bool periodic_x, bool has_piles, const io::Geometry& geo,
                             bool warn_unused = true);
// The same with the case's geometry (box or gmsh file) read here: `ryudo schema --check`. make_plan calls the
// above (warn_unused = false) before `ryudo run`/`resume` open the output folder, and for `ryudo info`.
void check_improve_modifiers(const io::CaseFile& cs);

// The improve extension, or nullptr when the case has no improve modifier (checks first).
std::unique_ptr<RunExtension> make_improve(const Plan& plan);

// Geometry helpers (tests): even-odd point in polygon; the first pair of non-adjacent edges that cross
// or touch (edge k runs from p[k] to p[k + 1 mod n]), false when there is none.
bool polygon_contains(const std::vector<Vec2>& poly, Vec2 q);
bool polygon_self_intersects(const std::vector<Vec2>& poly, std::size_t* edge_a = nullptr, std::size_t* edge_b = nullptr);
double polygon_area(const std::vector<Vec2>& poly);  // signed (counter-clockwise > 0)

}  // namespace ryudo::coupling
