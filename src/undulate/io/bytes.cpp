#include "undulate/io/bytes.hpp"

#include <cstdio>
#include <cstring>

#include "undulate/core/error.hpp"

namespace undulate::io {

std::string digest(std::string_view bytes) {
  std::uint64_t hash = 14695981039346656037ull;
  for (const unsigned char c : bytes) {
    hash ^= c;
    hash *= 1099511628211ull;
  }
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
