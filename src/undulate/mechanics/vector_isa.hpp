#pragma once

#include <utility>

/// The vector instruction sets the hottest loops of the nonlinear force balance are compiled for
/// (the segment integrals, their chain rule to the wrench, the exact shape derivative), chosen
/// once at run time (docs/mechanics.md "Quadrature of the trunk").
namespace undulate::mechanics {

/// baseline: what the build targets (SSE2 on x86-64; the only copy elsewhere); avx2_fma:
/// x86-64-v3 (AVX2 and fused multiply–add); avx512: x86-64-v4 (AVX-512: eight segments a
/// register, and 32 registers for a segment rule's accumulators). The copies fuse multiplies and
/// adds where their instruction set can, so their results differ in the last bits (about 1e-15
/// relative); each is deterministic, for any thread or rank count.
enum class VectorIsa { baseline, avx2_fma, avx512 };

/// The widest the processor and the operating system support, or the one the environment
/// variable UNDULATE_VECTOR_ISA names (baseline, avx2 or avx512: to compare machines bit for
/// bit); InputError for another name or one the processor lacks. Decided at the first call.
VectorIsa vector_isa();

/// Whether this processor can run `isa`'s copies.
bool supports(VectorIsa isa);

/// "baseline", "avx2" or "avx512".
const char* name(VectorIsa isa);

namespace detail {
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
}  // namespace detail

/// Kernel(args...) in `isa`'s copy: Kernel, an always_inline function, is compiled into one
/// function per instruction set. `isa` must be supported (as vector_isa()'s is).
template <auto Kernel, class... Args>
decltype(auto) run_on(VectorIsa isa, Args&&... args) {
#if defined(__x86_64__) && defined(__GNUC__)
  switch (isa) {
    case VectorIsa::avx512:
      return detail::on_avx512<Kernel>(std::forward<Args>(args)...);
    case VectorIsa::avx2_fma:
      return detail::on_avx2_fma<Kernel>(std::forward<Args>(args)...);
    case VectorIsa::baseline:
      break;
  }
#endif
  return Kernel(std::forward<Args>(args)...);
}

}  // namespace undulate::mechanics
