#pragma once
// Circular slip by the method of slices (theory.md §8.2).
//
// Slice i (vertical, width b, base at the arc point below its mid-x): weight W (soil and free
// water above the base), base angle α with sin α = s·(x − x_c)/R (s = +1 for a mass sliding
// toward −x, i.e. a slope facing the river side at the left, −1 toward +x), l = b / cos α,
// u = hydrostatic pore pressure at the base, Δu = excess pore pressure, y_i = y_c − y_g (lever
// arm of k_h·W about the centre; y_g is the centroid of the slice's soil).
//
// Modified Fellenius (theory.md §8.2, eq. Fs(kh) and Fs(Δu) together):
//   Fs = Σ[c l + max(0, (W − u b) cos α − k_h W_s sin α − Δu l) tan φ] / Σ[W sin α + k_h W_s y_i / R]
// Simplified Bishop (iterated):
//   Fs = Σ{[c b + max(0, W − u b − Δu b) tan φ] / m_α} / Σ[W sin α + k_h W_s y_i / R],
//   m_α = cos α + sin α tan φ / Fs   (m_α floored at min(0.2, cos α), and counted).
// W_s is the soil weight of the slice: the seismic coefficient acts on the soil, not on the free
// river water (its hydrodynamic pressure is neglected). Fs(kh) is Δu = 0; Fs(Δu) is k_h = 0.
// The effective normal force is clipped at zero (no tension on the base).
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "slip/section.hpp"

namespace ryudo::slip {

enum class Method { fellenius, bishop };
const char* to_string(Method m);
Method method_from_string(const std::string& s);  // throws InputError

// Which way the mass may slide: toward −x (left), +x (right), or the lower Fs of the two.
enum class Direction { both, toward_minus_x, toward_plus_x };

struct Circle {
  double xc = 0, yc = 0, R = 0;  // m
};

struct Options {
  Method method = Method::fellenius;
  double kh = 0;              // horizontal seismic coefficient, in [0, 1]
  bool excess_pressure = false;  // Fs(Δu): apply Δu at the slice bases
  int slices = 100;
  double min_depth = 1.0;     // m; a circle whose largest soil depth above the arc is below this is rejected
  Direction direction = Direction::both;
  // When finite: only slip masses that reach under this abscissa count (e.g. the crest centre,
  // so that the circle involves the crest whose settlement Table 4 classifies).
  double through_x = std::numeric_limits<double>::quiet_NaN();
  // When not empty: only circles whose slip surface cuts at least one of these layers count
  // (layer names; a name ending in '*' matches by prefix). E.g. {"DMM_*"}: the best circle forced
  // through the improved ground.
  std::vector<std::string> must_cut;
  int max_iterations = 100;   // Bishop
  double tolerance = 1e-9;    // Bishop, relative change of Fs
};
// Throws InputError for k_h outside [0, 1], slices < 4, a negative minimum depth.
void validate(const Options& o);
// Whether layer `name` matches the pattern p (exact, or by prefix when p ends in '*').
bool layer_matches(const std::string& p, const std::string& name);

struct Slice {
  double x = 0, b = 0, y_base = 0, y_top = 0;  // m
  double alpha = 0;          // rad, signed by the sliding direction
  double W = 0, W_soil = 0;  // N/m
  double y_centroid = 0;     // m, soil centroid
  double u = 0, du = 0;      // Pa
  double sigma_v = 0, sigma_v_eff = 0;  // Pa, at the base
  double F_L = std::numeric_limits<double>::quiet_NaN();
  double c = 0, phi = 0;     // base strength
  int layer = -1;            // index into Section::layers; -1: free water
};

struct Result {
  bool valid = false;
  std::string reason;        // why the circle was rejected
  double Fs = std::numeric_limits<double>::infinity();
  Circle circle;
  int direction = 0;         // +1: toward −x, −1: toward +x (s above)
  double x_entry = 0, x_exit = 0;  // m
  double resisting = 0, driving = 0;  // Σ numerator and Σ denominator, N/m
  int iterations = 0;
  int m_alpha_floored = 0;
  std::vector<Slice> slices;
};

// A prepared section: validated once, with its outline for fast circle intersections.
class Analyzer {
 public:
  explicit Analyzer(Section s);
  const Section& section() const { return s_; }
  double x_min() const { return x0_; }
  double x_max() const { return x1_; }
  double y_min() const { return y0_; }  // lowest point of the section
  double y_max() const { return y1_; }  // highest point of soil or water
  // Top of soil ∪ water and bottom of the section at x (NaN outside [x_min, x_max]).
  double top(double x) const;
  double bottom(double x) const;
  // Water-table elevation at x (−inf when dry).
  double water_table(double x) const;

  // Fs of one circle. An invalid circle comes back with valid = false and the reason.
  Result evaluate(const Circle& c, const Options& o) const;
  // The same, but an invalid circle is bad input: throws InputError naming the circle and why
  // (e.g. the circle leaves the section).
  Result evaluate_or_throw(const Circle& c, const Options& o) const;
  // Throws InputError when a pattern of Options::must_cut matches no layer.
  void check_layers(const Options& o) const;

 private:
  struct Seg { double xa, xb, ya, yb; };  // top or bottom piece, linear on [xa, xb]
  Section s_;
  std::vector<Seg> top_, bot_;
  double x0_ = 0, x1_ = 0, y0_ = 0, y1_ = 0;
  bool auto_water_ = false;
  void column(double x, double y_base, Slice& sl) const;
  Result evaluate_span(const Circle& c, const Options& o, double x_entry, double x_exit) const;
  double fs_for(const std::vector<Slice>& sl, const Circle& c, const Options& o, int s,
                Result& r) const;
};

// Where a slip surface runs: base length per layer (m, in the order met from the entry), and
// the section's structures (piles, sheet piles; Section::structures) the arc crosses.
struct LayerCut {
  std::string layer;  // "water" for free water
  double length = 0;  // m of slip surface
  double c = 0, phi = 0;
  bool improved = false;
};
std::vector<LayerCut> layer_cuts(const Result& r, const Section& s);
struct Crossing {
  std::string name;
  Vec2 at;
};
std::vector<Crossing> crossings(const Result& r, const std::vector<Barrier>& lines);
// "L2_embB 12.1 m, DMM_L3 (improved, c = 294 kPa) 3.0 m, ..." and "sheet_pile at (25.00, 23.95) m, ..."
std::string cuts_text(const std::vector<LayerCut>& cuts);
std::string crossings_text(const std::vector<Crossing>& x);

// Grid search for the critical circle: centres (x, y) × tangent levels (lowest point of the
// circle), then Nelder–Mead refinement from the best grid circles.
struct SearchOptions {
  // Centre box; NaN = from the section: x over [x_min, x_max], y from y_max + 0.5 m to
  // y_max + (y_max − y_min).
  double xc_min = std::numeric_limits<double>::quiet_NaN(), xc_max = xc_min;
  double yc_min = xc_min, yc_max = xc_min;
  // Tangent levels; NaN = from the section: y_min + 0.01 m to y_max − min_depth.
  double yt_min = xc_min, yt_max = xc_min;
  int nx = 25, ny = 20, nt = 24;
  int refine_starts = 4;     // best distinct grid circles refined by Nelder–Mead
  int refine_evaluations = 400;
};

struct SearchResult {
  Result critical;
  int circles_tried = 0, circles_valid = 0;
  // Centre grid: fs_grid[j * nx + i] = min Fs over tangent levels at (xs[i], ys[j]); +inf where none.
  std::vector<double> xs, ys, fs_grid;
};

// When no trial circle is valid (e.g. level ground without k_h), critical.valid is false and
// critical.reason says so. A bad box or grid throws InputError.
SearchResult search(const Analyzer& a, const Options& o, const SearchOptions& so = {});

}  // namespace ryudo::slip
