#include "io/checkpoint.hpp"

#include <array>
#include <cstdio>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/paths.hpp"

namespace ryudo::io {

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc) {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = c & 1 ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) crc = table[(crc ^ p[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

std::string digest(const std::string& bytes) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx:%zu", static_cast<unsigned long long>(h), bytes.size());
  return buf;
}

std::string ByteReader::get_string() {
  const auto n = get<std::uint32_t>();
  need(n);
  std::string s = b_.substr(pos_, n);
  pos_ += n;
  return s;
}

void ByteReader::fail(const std::string& what) const {
  throw InputError(ctx_, "", "corrupt checkpoint data: " + what, "a checkpoint written by ryudo");
}

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp) {
  // one buffer sized up front, each section appended in one piece, the file's crc appended to the same buffer:
  // one copy of the state while writing (it grew char by char and was copied once more before)
  std::size_t size = 8 + 4 + (4 + cp.program_version.size()) + (4 + cp.law_table.size()) + 4 + 4 + 4;
  for (const auto& [name, data] : cp.sections) size += 4 + name.size() + 8 + data.size() + 4;
  ByteWriter w;
  w.reserve(size);
  for (char c : std::string("RYUDOCKP")) w.put(c);
  w.put<std::uint32_t>(kCheckpointFormat);
  w.put_string(cp.program_version);
  w.put_string(cp.law_table);
  w.put<std::uint32_t>(static_cast<std::uint32_t>(cp.sections.size()));
  for (const auto& [name, data] : cp.sections) {
    w.put_string(name);
    w.put<std::uint64_t>(data.size());
    w.put_bytes(data.data(), data.size());
    w.put<std::uint32_t>(crc32(data.data(), data.size()));
  }
  for (char c : std::string("END!")) w.put(c);
  std::string out = w.take();
  const std::uint32_t total = crc32(out.data(), out.size());
  out.append(reinterpret_cast<const char*>(&total), 4);
  write_file_atomic(path, out);
}

Checkpoint parse_checkpoint(const std::string& bytes, const std::string& name, const std::string& expected_law_table) {
  auto refuse = [&](const std::string& what, const std::string& expected) {
    throw InputError(name, "", what, expected);
  };
  if (bytes.size() < 8 + 4 + 4 + 4 || bytes.compare(0, 8, "RYUDOCKP") != 0)
    refuse("not a ryudo checkpoint (no RYUDOCKP header)", "a checkpoint written by ryudo");
  if (bytes.size() < 8 || bytes.compare(bytes.size() - 8, 4, "END!") != 0)
    refuse("the checkpoint is truncated (no end marker)", "a complete checkpoint (the run may have been killed while writing it)");
  std::uint32_t stored;
  std::memcpy(&stored, bytes.data() + bytes.size() - 4, 4);
  if (crc32(bytes.data(), bytes.size() - 4) != stored) refuse("the checkpoint's checksum does not match (corrupt file)", "an intact checkpoint");
  const std::string body = bytes.substr(0, bytes.size() - 8);
  ByteReader r(body, name);
  for (int i = 0; i < 8; ++i) r.get<char>();
  const auto fmt = r.get<std::uint32_t>();
  if (fmt < 1 || fmt > kCheckpointFormat)  // the container of formats 1 and 2 is the same; their run content is not
    refuse("checkpoint format " + std::to_string(fmt) + " is not this program's", "format " + std::to_string(kCheckpointFormat));
  Checkpoint cp;
  cp.format = fmt;
  cp.program_version = r.get_string();
  cp.law_table = r.get_string();
  if (!expected_law_table.empty() && cp.law_table != expected_law_table)
    refuse("the checkpoint was written with another contact-law table ('" + cp.law_table + "')",
           "'" + expected_law_table + "' (this program's)");
  const auto n = r.get<std::uint32_t>();
  for (std::uint32_t i = 0; i < n; ++i) {
    std::string sname = r.get_string();
    const auto len = r.get<std::uint64_t>();
    std::string data;
    data.reserve(len < body.size() ? len : 0);
    if (len > body.size()) r.fail("section '" + sname + "' is longer than the file");
    for (std::uint64_t k = 0; k < len; ++k) data.push_back(r.get<char>());
    const auto c = r.get<std::uint32_t>();
    if (crc32(data.data(), data.size()) != c) r.fail("section '" + sname + "' fails its checksum");
    cp.sections.emplace(std::move(sname), std::move(data));
  }
  if (!r.done()) r.fail("trailing bytes after the last section");
  return cp;
}

Checkpoint read_checkpoint(const std::filesystem::path& path, const std::string& expected_law_table) {
  // a FIFO, a device or a folder is refused before it is opened (reading /dev/zero or a FIFO never ends);
  // the size cap only guards against a file that cannot be a checkpoint of a model this machine could run
  return parse_checkpoint(read_input_file(path, "checkpoint", std::uintmax_t(64) << 30, "a checkpoint_*.bin file of a run"),
                          path.string(), expected_law_table);
}

}  // namespace ryudo::io
