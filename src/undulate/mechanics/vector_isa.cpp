#include "undulate/mechanics/vector_isa.hpp"

#include <cstdlib>
#include <string>
#include <string_view>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

constexpr VectorIsa kAll[] = {VectorIsa::baseline, VectorIsa::avx2_fma, VectorIsa::avx512};

// The variable's value as a message shows it: quoted, at most 40 characters, controls escaped.
std::string shown(std::string_view value) {
  std::string out = "\"";
  for (const char c : value.substr(0, 40)) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      out += '?';
    } else {
      out += c;
    }
  }
  return out + (value.size() > 40 ? "…\"" : "\"");
}

VectorIsa detect() {
  const char* variable = std::getenv("UNDULATE_VECTOR_ISA");
  if (variable != nullptr && *variable != '\0') {
    const std::string_view wanted(variable);
    for (const VectorIsa isa : kAll) {
      if (wanted != name(isa)) continue;
      if (!supports(isa)) {
        throw InputError("UNDULATE_VECTOR_ISA=" + shown(wanted) +
                         ": this processor does not support it");
      }
      return isa;
    }
    throw InputError("UNDULATE_VECTOR_ISA=" + shown(wanted) +
                     ": expected baseline, avx2 or avx512");
  }
  if (supports(VectorIsa::avx512)) return VectorIsa::avx512;
  if (supports(VectorIsa::avx2_fma)) return VectorIsa::avx2_fma;
  return VectorIsa::baseline;
}

}  // namespace

bool supports(VectorIsa isa) {
  switch (isa) {
    case VectorIsa::baseline:
      return true;
#if defined(__x86_64__) && defined(__GNUC__)
    case VectorIsa::avx2_fma:  // the copies' target attributes, detail/vector_copies.hpp
      return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
    case VectorIsa::avx512:
      return supports(VectorIsa::avx2_fma) && __builtin_cpu_supports("avx512f") &&
             __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512cd");
#else
    case VectorIsa::avx2_fma:
    case VectorIsa::avx512:
      return false;
#endif
  }
  return false;
}

const char* name(VectorIsa isa) {
  switch (isa) {
    case VectorIsa::baseline:
      return "baseline";
    case VectorIsa::avx2_fma:
      return "avx2";
    case VectorIsa::avx512:
      return "avx512";
  }
  return "unknown";
}

VectorIsa vector_isa() {
  static const VectorIsa isa = detect();
  return isa;
}

}  // namespace undulate::mechanics
