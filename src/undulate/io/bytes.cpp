#include "undulate/io/bytes.hpp"

#include <cstdio>
#include <cstring>

#include "undulate/core/error.hpp"

namespace undulate::io {

std::string digest(std::string_view bytes) {
  // Four independent multiply–xorshift chains over 8-byte words (no chain waits on another's
  // multiplications: a few tenths of a nanosecond a byte), then the tail bytes FNV-1a style.
  constexpr std::uint64_t kMultiplier = 0x9E3779B97F4A7C15ull;
  auto mix = [](std::uint64_t h, std::uint64_t word) {
    h = (h ^ word) * kMultiplier;
    return h ^ (h >> 29);
  };
  std::uint64_t chains[4] = {14695981039346656037ull ^ bytes.size(), 1, 2, 3};
  std::size_t i = 0;
  for (; i + 32 <= bytes.size(); i += 32) {
    for (int k = 0; k < 4; ++k) {
      std::uint64_t word;
      std::memcpy(&word, bytes.data() + i + 8 * k, sizeof word);
      chains[k] = mix(chains[k], word);
    }
  }
  std::uint64_t hash = chains[0];
  for (int k = 1; k < 4; ++k) hash = mix(hash, chains[k]);
  for (; i < bytes.size(); ++i) {
    hash ^= static_cast<unsigned char>(bytes[i]);
    hash *= 1099511628211ull;
  }
  hash = mix(hash, hash >> 32);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

void ByteWriter::number(double value) {
  char raw[sizeof value];
  std::memcpy(raw, &value, sizeof value);
  bytes_.append(raw, sizeof raw);
}

void ByteWriter::count(std::uint64_t value) {
  char raw[sizeof value];
  std::memcpy(raw, &value, sizeof value);
  bytes_.append(raw, sizeof raw);
}

void ByteWriter::text(std::string_view value) {
  count(value.size());
  bytes_.append(value);
}

void ByteReader::read(void* out, std::size_t size) {
  if (bytes_.size() < size) throw ComputationError("a result record ends early");
  std::memcpy(out, bytes_.data(), size);
  bytes_.remove_prefix(size);
}

double ByteReader::number() {
  double value = 0.0;
  read(&value, sizeof value);
  return value;
}

std::uint64_t ByteReader::count() {
  std::uint64_t value = 0;
  read(&value, sizeof value);
  return value;
}

std::string ByteReader::text() {
  const std::uint64_t size = count();
  if (bytes_.size() < size) throw ComputationError("a result record ends early");
  std::string value(bytes_.substr(0, size));
  bytes_.remove_prefix(size);
  return value;
}

void ByteReader::finish() const {
  if (!bytes_.empty()) throw ComputationError("a result record has bytes left over");
}

}  // namespace undulate::io
