#pragma once

/// The vector instruction sets the hottest loops of the force balance are compiled for (the
/// nonlinear laws' segment integrals, their chain rule to the wrench, the exact shape derivative;
/// a linear model's LinearConnection), chosen once at run time (docs/mechanics.md "Quadrature of
/// the trunk").
namespace undulate::mechanics {

/// baseline: what the build targets (SSE2 on x86-64; the only copy elsewhere); avx2_fma: AVX2 and
/// fused multiply–add; avx512: AVX-512 F, VL, BW, DQ and CD besides (eight segments a register,
/// and 32 registers for a segment rule's accumulators). The copies fuse multiplies and
/// adds where their instruction set can, so their results differ in the last bits (about 1e-15
/// relative); each is deterministic, for any thread or rank count.
enum class VectorIsa { baseline, avx2_fma, avx512 };

/// The widest the processor and the operating system support, or the one the environment
/// variable UNDULATE_VECTOR_ISA names (baseline, avx2 or avx512: to compare machines bit for
/// bit; empty is unset); InputError for another name or one the processor lacks, at every call
/// until the variable is usable. Decided at the first call that succeeds.
VectorIsa vector_isa();

/// Whether this processor can run `isa`'s copies.
bool supports(VectorIsa isa);

/// "baseline", "avx2" or "avx512".
const char* name(VectorIsa isa);

}  // namespace undulate::mechanics
