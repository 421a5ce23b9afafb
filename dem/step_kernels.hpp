#pragma once
// The model's internal operations that the step and the measures share (friend access via
// Model::Impl): the law table (law_table.cpp), the contact store and its carry-over across
// neighbour-list rebuilds (contact_store.hpp/.cpp), the cell grid, Morton renumbering, the
// candidate lists and the parallel gather (neighbour.cpp), the per-disc pore-pressure ratio
// (measures.cpp). Not a public header.
#include <cstdint>
#include <vector>

#include "dem/model_impl.hpp"

namespace ryudo::dem {

struct StepKernels {
  Model& M;
  Model::Impl& I;
  StepKernels(Model& m, Model::Impl& i) : M(m), I(i) {}
  void build_law_table();
  LawRef law(int a, int b) const;
  void save_states();
  void reorder_and_grid(double cell);
  struct Grid { double x0, y0, h; int nx, ny; double hx; } grid_{};  // hx: cell width in x (h unless periodic)
  std::vector<unsigned char> tmp_bytes_;
  int cell_of(double x, double y) const;
  template <class G>
  void push_pair(G& g, int i, int j, const LawRef& ref, double sh = 0.0);  // sh: periodic image shift
  template <class G>
  void push_wall(G& g, int i, int wk, const LawRef& ref);
  void rebuild();
  template <class G>
  void sort_walls(G& g);
  void refresh_pack();
  std::size_t total_pairs() const;
  std::size_t total_walls() const;
  // Per stable id: F_b0-weighted mean u/sigma_ini over the disc's effective-stress contacts
  // (theory.md §2.5), 0 for discs without such contacts.
  void per_disc_ratio(std::vector<double>& out) const;
  void size_arrays();
  void clear_csr();
  void build_csr();
  void build_split(int nt);  // Impl::chunk_split ... for nt threads (after build_csr)
};

}  // namespace ryudo::dem
