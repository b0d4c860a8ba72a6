#pragma once

#include <utility>

#include "undulate/mechanics/vector_isa.hpp"

// One copy of a kernel per instruction set (mechanics/vector_isa.hpp). Not installed: run_on
// trusts its caller to pass a supported VectorIsa (vector_isa()'s), as the library's own code does.
namespace undulate::mechanics::detail {

/// W doubles in one GCC vector, a kernel copy's lanes (its registers' width, or a multiple).
template <int W>
struct LaneVector {
  typedef double type __attribute__((vector_size(W * sizeof(double))));
};
template <int W>
using Lanes = typename LaneVector<W>::type;

#if defined(__x86_64__) && defined(__GNUC__)
template <auto Kernel, class... Args>
[[gnu::target("avx2,fma,avx512f,avx512vl,avx512bw,avx512dq,avx512cd")]] decltype(auto) on_avx512(
    Args&&... args) {
  return Kernel(std::forward<Args>(args)...);
}
template <auto Kernel, class... Args>
[[gnu::target("avx2,fma")]] decltype(auto) on_avx2_fma(Args&&... args) {
  return Kernel(std::forward<Args>(args)...);
}
#endif

/// Baseline(args...), Avx2(args...) or Avx512(args...) compiled for `isa`: each kernel, an
/// always_inline function, is compiled into one function for its instruction set (a kernel may
/// differ by copy, e.g. in its vector width). `isa` must be supported.
template <auto Baseline, auto Avx2 = Baseline, auto Avx512 = Avx2, class... Args>
decltype(auto) run_on([[maybe_unused]] VectorIsa isa, Args&&... args) {
#if defined(__x86_64__) && defined(__GNUC__)
  switch (isa) {
    case VectorIsa::avx512:
      return on_avx512<Avx512>(std::forward<Args>(args)...);
    case VectorIsa::avx2_fma:
      return on_avx2_fma<Avx2>(std::forward<Args>(args)...);
    case VectorIsa::baseline:
      break;
  }
#endif
  return Baseline(std::forward<Args>(args)...);
}

}  // namespace undulate::mechanics::detail
