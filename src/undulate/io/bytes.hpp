#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace undulate::io {

/// A stable 64-bit digest of bytes, in hex (not cryptographic; the same on every machine): what
/// a journal line or an output file held when it was written, to tell it from one edited or
/// damaged since. Bytes may come in pieces (a file read in chunks); one byte changed anywhere
/// always changes it (every step is a bijection), other edits almost surely.
class Digest {
 public:
  Digest& update(std::string_view bytes);
  std::string hex() const;

 private:
  void block(const unsigned char* bytes);
  std::uint64_t chains_[4] = {14695981039346656037ull, 1, 2, 3};
  unsigned char pending_[32] = {};
  std::size_t pending_size_ = 0;
  std::uint64_t length_ = 0;
};

/// Digest of `bytes` in one piece.
std::string digest(std::string_view bytes);

/// A flat byte record of a result that may cross processes (the tasks of io/task_runner.hpp):
/// numbers bit for bit, counts as 64-bit words, text with its length.
class ByteWriter {
 public:
  void number(double value);
  void count(std::uint64_t value);
  void text(std::string_view value);
  /// The record so far (the writer is left empty).
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads a ByteWriter's record back in the order it was written; ComputationError when the
/// record ends early or has bytes left at finish().
class ByteReader {
 public:
  explicit ByteReader(std::string_view bytes) : bytes_(bytes) {}
  double number();
  std::uint64_t count();
  std::string text();
  void finish() const;

 private:
  void read(void* out, std::size_t size);
  std::string_view bytes_;
};

}  // namespace undulate::io
