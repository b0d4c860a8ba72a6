#include "undulate/mechanics/vector_isa.hpp"

#include <cstdlib>
#include <string>
#include <string_view>

#include "undulate/core/error.hpp"

namespace undulate::mechanics {
namespace {

constexpr VectorIsa kAll[] = {VectorIsa::baseline, VectorIsa::avx2_fma, VectorIsa::avx512};

VectorIsa detect() {
  if (const char* wanted = std::getenv("UNDULATE_VECTOR_ISA"); wanted != nullptr) {
    for (const VectorIsa isa : kAll) {
      if (std::string_view(wanted) != name(isa)) continue;
      if (!supports(isa)) {
        throw InputError(std::string("UNDULATE_VECTOR_ISA=") + wanted +
                         ": this processor does not support it");
      }
      return isa;
    }
    throw InputError(std::string("UNDULATE_VECTOR_ISA=") + wanted +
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
    case VectorIsa::avx2_fma:
      return __builtin_cpu_supports("x86-64-v3") != 0;
    case VectorIsa::avx512:
      return __builtin_cpu_supports("x86-64-v4") != 0;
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
