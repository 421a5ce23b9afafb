#pragma once
// Checkpoint state of the piles extension (coupling/piles_state.cpp): the extension lists the
// members the rest of the run reads as one std::tie (Piles::state_tie in coupling/piles.cpp) and
// these templates write or read them in that order. PileModel writes and reads its own state
// (beam displacements, Newmark velocities and accelerations, beam loads, attached and absorbed
// discs, energies; the Newmark factorisation is rebuilt by PileModel::start, bit for bit).
//
// Supported member types: bool (one byte, 0 or 1), arithmetic and other trivially copyable values
// without bool members (no pointers), strings,
// vectors, maps, pairs, std::unique_ptr<PileModel>, and structs that expose `auto tie()`.
// Every count is checked against the bytes left before anything is allocated (InputError).
#include <algorithm>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "coupling/piles.hpp"
#include "io/checkpoint.hpp"

namespace ryudo::coupling::pile_state {

inline constexpr std::uint32_t kVersion = 1;
inline constexpr const char* kMagic = "ryudo piles state";

template <class T, class = void>
struct has_tie : std::false_type {};
template <class T>
struct has_tie<T, std::void_t<decltype(std::declval<T&>().tie())>> : std::true_type {};

// Every overload is declared before any is defined (the calls inside the templates find them by
// ordinary lookup, not by argument-dependent lookup).
template <class T> void put(io::ByteWriter& w, T& v);
template <class... Ts> void put(io::ByteWriter& w, std::tuple<Ts...>& t);
template <class A, class B> void put(io::ByteWriter& w, std::pair<A, B>& p);
template <class T> void put(io::ByteWriter& w, std::vector<T>& v);
template <class K, class V> void put(io::ByteWriter& w, std::map<K, V>& m);
inline void put(io::ByteWriter& w, std::string& s);
inline void put(io::ByteWriter& w, bool& b);
inline void put(io::ByteWriter& w, std::unique_ptr<PileModel>& p);
template <class T> void get(io::ByteReader& r, T& v);
template <class... Ts> void get(io::ByteReader& r, std::tuple<Ts...>& t);
template <class A, class B> void get(io::ByteReader& r, std::pair<A, B>& p);
template <class T> void get(io::ByteReader& r, std::vector<T>& v);
template <class K, class V> void get(io::ByteReader& r, std::map<K, V>& m);
inline void get(io::ByteReader& r, std::string& s);
inline void get(io::ByteReader& r, bool& b);
inline void get(io::ByteReader& r, std::unique_ptr<PileModel>& p);
inline void get(io::ByteReader& r, std::vector<std::unique_ptr<PileModel>>& v);

// ---- write -------------------------------------------------------------------------------------
template <class... Ts>
void put(io::ByteWriter& w, std::tuple<Ts...>& t) {
  std::apply([&](auto&... x) { (put(w, x), ...); }, t);
}
template <class A, class B>
void put(io::ByteWriter& w, std::pair<A, B>& p) {
  put(w, p.first);
  put(w, p.second);
}
template <class T>
void put(io::ByteWriter& w, std::vector<T>& v) {
  w.put<std::uint64_t>(v.size());
  for (auto& x : v) put(w, x);
}
template <class K, class V>
void put(io::ByteWriter& w, std::map<K, V>& m) {
  w.put<std::uint64_t>(m.size());
  for (auto& [k, v] : m) {
    K key = k;
    put(w, key);
    put(w, v);
  }
}
inline void put(io::ByteWriter& w, std::string& s) { w.put_string(s); }
inline void put(io::ByteWriter& w, bool& b) { w.put<std::uint8_t>(b ? 1 : 0); }
inline void put(io::ByteWriter& w, std::unique_ptr<PileModel>& p) { p->write_state(w); }
template <class T>
void put(io::ByteWriter& w, T& v) {
  if constexpr (has_tie<T>::value) {
    auto t = v.tie();
    put(w, t);
  } else {
    static_assert(std::is_trivially_copyable_v<T> && !std::is_pointer_v<T>, "no checkpoint writer for this member type");
    w.put(v);
  }
}

// ---- read --------------------------------------------------------------------------------------
// A count of entries of at least `min_bytes_each` bytes: refused when the data left cannot hold it.
inline std::uint64_t count(io::ByteReader& r, std::size_t min_bytes_each) {
  const auto n = r.get<std::uint64_t>();
  if (n > r.left() / std::max<std::size_t>(1, min_bytes_each))
    r.fail("piles state: a count of " + std::to_string(n) + " exceeds the data");
  return n;
}
template <class... Ts>
void get(io::ByteReader& r, std::tuple<Ts...>& t) {
  std::apply([&](auto&... x) { (get(r, x), ...); }, t);
}
template <class A, class B>
void get(io::ByteReader& r, std::pair<A, B>& p) {
  get(r, p.first);
  get(r, p.second);
}
template <class T>
void get(io::ByteReader& r, std::vector<T>& v) {
  const auto n = count(r, 1);
  v.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    T x{};
    get(r, x);
    v.push_back(std::move(x));
  }
}
template <class K, class V>
void get(io::ByteReader& r, std::map<K, V>& m) {
  const auto n = count(r, 1);
  m.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    K key{};
    get(r, key);
    V val{};
    get(r, val);
    if (!m.emplace(std::move(key), std::move(val)).second) r.fail("piles state: a repeated map key");
  }
}
inline void get(io::ByteReader& r, std::string& s) { s = r.get_string(); }
// a byte 0 or 1 (copying any other byte into a bool is undefined: found by fuzzing)
inline void get(io::ByteReader& r, bool& b) {
  const auto v = r.get<std::uint8_t>();
  if (v > 1) r.fail("piles state: a flag of value " + std::to_string(v));
  b = v != 0;
}
inline void get(io::ByteReader& r, std::unique_ptr<PileModel>& p) { p->read_state(r); }
// The piles are the case's (built from its specs): read into them, the count must agree.
inline void get(io::ByteReader& r, std::vector<std::unique_ptr<PileModel>>& v) {
  const auto n = r.get<std::uint64_t>();
  if (n != v.size()) r.fail("the checkpoint holds " + std::to_string(n) + " pile(s), the case " + std::to_string(v.size()));
  for (auto& p : v) get(r, p);
}
template <class T>
void get(io::ByteReader& r, T& v) {
  if constexpr (has_tie<T>::value) {
    auto t = v.tie();
    get(r, t);
  } else {
    static_assert(std::is_trivially_copyable_v<T> && !std::is_pointer_v<T>, "no checkpoint reader for this member type");
    v = r.get<T>();
  }
}

// The extension's state: a header (magic, version) and the members.
template <class Tie>
std::string save(Tie t) {
  io::ByteWriter w;
  w.put_string(kMagic);
  w.put<std::uint32_t>(kVersion);
  put(w, t);
  return w.bytes();
}
// Reads into the members; InputError (naming `context`, the checkpoint) on any mismatch. The
// PileModels are the case's (same count, built from the same specs), read in place.
template <class Tie>
void load(Tie t, const std::string& in, const std::string& context) {
  io::ByteReader r(in, context);
  if (r.get_string() != kMagic) r.fail("the piles section is not a piles state");
  const auto v = r.get<std::uint32_t>();
  if (v != kVersion) r.fail("piles state version " + std::to_string(v) + " (this program reads " + std::to_string(kVersion) + ")");
  get(r, t);
  if (!r.done()) r.fail("trailing bytes in the piles state");
}

}  // namespace ryudo::coupling::pile_state
