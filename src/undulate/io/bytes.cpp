#include "undulate/io/bytes.hpp"

#include <algorithm>
#include <bit>
#include <cstdio>
#include <cstring>

#include "undulate/core/error.hpp"

namespace undulate::io {

namespace {

// Four independent multiply–xorshift chains over little-endian 8-byte words (no chain waits on
// another's multiplications: a few tenths of a nanosecond a byte). Each step is a bijection of
// the chain for a fixed word and of the word for a fixed chain.
constexpr std::uint64_t kMultiplier = 0x9E3779B97F4A7C15ull;
std::uint64_t mix(std::uint64_t chain, std::uint64_t word) {
  chain = (chain ^ word) * kMultiplier;
  return chain ^ (chain >> 29);
}

std::uint64_t little_endian_word(const unsigned char* bytes) {
  std::uint64_t word;
  std::memcpy(&word, bytes, sizeof word);
  if constexpr (std::endian::native == std::endian::big) word = __builtin_bswap64(word);
  return word;
}

}  // namespace

void Digest::block(const unsigned char* bytes) {
  for (int k = 0; k < 4; ++k) chains_[k] = mix(chains_[k], little_endian_word(bytes + 8 * k));
}

Digest& Digest::update(std::string_view bytes) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  std::size_t size = bytes.size();
  length_ += size;
  if (pending_size_ > 0) {
    const std::size_t take = std::min(size, sizeof pending_ - pending_size_);
    std::memcpy(pending_ + pending_size_, data, take);
    pending_size_ += take;
    data += take;
    size -= take;
    if (pending_size_ < sizeof pending_) return *this;
    block(pending_);
    pending_size_ = 0;
  }
  for (; size >= sizeof pending_; data += sizeof pending_, size -= sizeof pending_) block(data);
  std::memcpy(pending_, data, size);
  pending_size_ = size;
  return *this;
}

std::string Digest::hex() const {
  std::uint64_t hash = chains_[0];
  for (int k = 1; k < 4; ++k) hash = mix(hash, chains_[k]);
  for (std::size_t i = 0; i < pending_size_; ++i) {  // the tail, FNV-1a style
    hash ^= pending_[i];
    hash *= 1099511628211ull;
  }
  hash = mix(hash, length_);
  hash = mix(hash, hash >> 32);
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
  return text;
}

std::string digest(std::string_view bytes) {
  return Digest().update(bytes).hex();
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
