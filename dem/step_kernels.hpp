#pragma once
// The model's internal operations that the step and the measures share (friend access via
// Model::Impl): the law table (law_table.cpp), the contact store and its carry-over across
// neighbour-list rebuilds (contact_store.hpp/.cpp), the cell grid, Morton renumbering, the
// candidate lists and the parallel gather (neighbour.cpp), the per-disc pore-pressure ratio
// (measures.cpp). Not a public header.
#include <cstdint>
#include <vector>

#include "core/timer.hpp"
#include "dem/model_impl.hpp"

namespace ryudo::dem {

struct StepKernels {
  Model& M;
  Model::Impl& I;
  StepKernels(Model& m, Model::Impl& i) : M(m), I(i) {}
  void build_law_table();
  LawRef law(int a, int b) const;
  // the states to carry across a rebuild (contact_store.cpp)
  void save_scan(int t, int nt);
  void save_sort(int nt);
  void save_copy(int t, int nt);
  void reorder_and_grid(double cell);
  struct Grid { double x0, y0, h; int nx, ny; double hx; } grid_{};  // hx: cell width in x (h unless periodic)
  std::vector<unsigned char> tmp_bytes_;
  int cell_of(double x, double y) const;
  template <class G>
  bool fill_pair(G& g, std::size_t k, int i, int j, int law_index, double sh);  // sh: periodic image shift
  template <class G>
  bool fill_wall(G& g, std::size_t k, int i, int wk, int law_index);
  // The neighbour-list rebuild, in phases so that the parallel step's threads share its candidate
  // search and the filling of the lists (bit-identical lists for any thread count: each thread takes
  // the discs of its chunk range, and the groups' lists are its candidates in thread order = disc
  // order). rebuild() runs them in order on the calling thread.
  //  rebuild_begin      one thread: law table, skin, the per-disc pore-pressure ratio
  //  save_scan, save_sort, save_copy: the states to carry (thread t of nt, one thread, thread t)
  //  rebuild_grid       one thread: wrap, Morton order and grid
  //  rebuild_search     thread t of nt: the pair and wall candidates of its discs, into its scratch
  //  rebuild_place      one thread: each group's lists sized, each thread's offsets in them
  //  rebuild_fill       thread t of nt: its candidates written in place; its discs' x0 and packed copies
  //  rebuild_end        one thread: bonds' slots, output arrays, the parallel gather lists, counters
  // Errors of a search (a material pair without a law) are kept per thread and thrown by place.
  void rebuild();
  void rebuild_begin(int nt);  // nt: the threads that run the search and fill
  void rebuild_grid();
  void rebuild_search(int t, int nt);
  void rebuild_place(int nt);
  void rebuild_fill(int t, int nt);
  void rebuild_end();
  std::size_t disc_lo(int t, int nt) const;  // thread t's first disc slot (chunk ranges, as build_split)
  double rb_rmax_ = 0, rb_skin_ = 0;
  Stopwatch rb_sw_;  // from rebuild_begin to rebuild_end (StepTimes::rebuild)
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
