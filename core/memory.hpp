#pragma once
#include <cstddef>
namespace ryudo {
// Peak resident set size of this process in bytes (0 if unknown).
std::size_t peak_rss_bytes();
// Physical memory of the machine in bytes (0 if unknown).
std::size_t physical_memory_bytes();
}  // namespace ryudo
