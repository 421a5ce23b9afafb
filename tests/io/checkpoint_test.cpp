#include <catch2/catch.hpp>

#include <random>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"

using namespace ryudo;

static io::Checkpoint sample() {
  io::Checkpoint cp;
  cp.program_version = "0.1.0";
  cp.law_table = "linear,hooke_bench";
  io::ByteWriter w;
  w.put<double>(1.25);
  w.put_vector(std::vector<double>{1, 2, 3});
  w.put_string("settle");
  cp.sections["discs"] = w.bytes();
  cp.sections["meta"] = std::string(1000, 'x');
  return cp;
}

TEST_CASE("a checkpoint round-trips its sections bit for bit") {
  const auto p = std::filesystem::path("test_out/checkpoint/a.bin");
  io::write_checkpoint(p, sample());
  auto cp = io::read_checkpoint(p, "linear,hooke_bench");
  REQUIRE(cp.sections.size() == 2);
  io::ByteReader r(cp.sections.at("discs"), "discs");
  CHECK(r.get<double>() == 1.25);
  CHECK(r.get_vector<double>() == std::vector<double>{1, 2, 3});
  CHECK(r.get_string() == "settle");
  CHECK(r.done());
  CHECK(cp.program_version == "0.1.0");
}

TEST_CASE("a checkpoint truncated at any offset, or with one byte flipped, is refused") {
  const auto p = std::filesystem::path("test_out/checkpoint/b.bin");
  io::write_checkpoint(p, sample());
  const std::string whole = read_file(p);
  std::mt19937 rng(12345);
  int refused = 0, tried = 0;
  for (size_t cut = 0; cut < whole.size(); cut += 1 + rng() % 13) {
    ++tried;
    try {
      io::parse_checkpoint(whole.substr(0, cut), "cut");
    } catch (const InputError&) {
      ++refused;
    }
  }
  CHECK(refused == tried);
  for (int k = 0; k < 200; ++k) {
    std::string bad = whole;
    bad[rng() % bad.size()] ^= static_cast<char>(1 + rng() % 255);
    CHECK_THROWS_AS(io::parse_checkpoint(bad, "flipped"), InputError);
  }
}

TEST_CASE("a checkpoint from another law table or format is refused with a clear message") {
  const auto p = std::filesystem::path("test_out/checkpoint/c.bin");
  io::write_checkpoint(p, sample());
  try {
    io::read_checkpoint(p, "linear,hooke_bench,iwan_sand");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("another contact-law table") != std::string::npos);
  }
  std::string b = read_file(p);
  b[8] = 9;  // format number
  // fix up the whole-file CRC so only the format differs
  b.resize(b.size() - 4);
  const auto c = io::crc32(b.data(), b.size());
  b.append(reinterpret_cast<const char*>(&c), 4);
  try {
    io::parse_checkpoint(b, "fmt");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("checkpoint format 9") != std::string::npos);
  }
}
