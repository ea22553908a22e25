// The one choice of instruction set for every vectorised kernel (the film law's passes, the
// ring loops of tension and pressure, the outline redistribution). Each kernel's file builds
// its loop body once per instruction set (SSE2, AVX2, AVX-512F, with the target attribute
// below) and asks pick() for the variant to run. The choice is made once, on first use, from
// the environment variable DYSMAL_SIMD (sse2, avx2, avx512 or reference; for checking and
// measuring) or else the best the processor has; select() changes it (tests and benchmarks).
//
// "reference" runs the readable kernels, one node or candidate at a time: the ring loops of
// tension and pressure as the textbook loops (in-order sums, which round otherwise than the
// vector sums: each force within 1e-12 of the largest, tests/test_vector_passes.cc), and the
// film and redistribution loops unvectorised (their values by the same operations, so the
// same bits). A whole run on them checks the vector path (tests/test_simd.cc); it is slower.
//
// Every vector variant gives the same bits: the kernels' files are compiled with -ffp-contract=off,
// so no variant fuses a multiply and an add that the others round twice, and they use only the
// IEEE operations (+, -, *, /, sqrt, min, max, rounding), each correctly rounded in every
// instruction set (forces/FilmKernel.cc says why each compile flag).
#pragma once

#include <string_view>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define DYSMAL_X86_VARIANTS 1
#define DYSMAL_TARGET_AVX2 __attribute__((target("avx2")))
#define DYSMAL_TARGET_AVX512 __attribute__((target("avx512f")))
#endif
// The readable kernels' builds: the loops left scalar (GCC), one element at a time.
#if defined(__GNUC__) && !defined(__clang__)
#define DYSMAL_SCALAR __attribute__((optimize("no-tree-vectorize")))
#else
#define DYSMAL_SCALAR
#endif

// The builds of one kernel body (an always_inline function `body`): the functions name_sse2,
// name_avx2 and name_avx512 (the last two where the build has x86 variants; else the SSE2 one
// stands for them), and `table`, their simd::Variants<Fn> with `reference` as the readable
// kernel. PARAMS is the parenthesised parameter list, ARGS the parenthesised argument names.
#ifdef DYSMAL_X86_VARIANTS
#define DYSMAL_VECTOR_BUILDS(Fn, table, name, body, reference, Ret, PARAMS, ARGS) \
  Ret name##_sse2 PARAMS {                                                        \
    return body ARGS;                                                             \
  }                                                                               \
  DYSMAL_TARGET_AVX2 Ret name##_avx2 PARAMS {                                     \
    return body ARGS;                                                             \
  }                                                                               \
  DYSMAL_TARGET_AVX512 Ret name##_avx512 PARAMS {                                 \
    return body ARGS;                                                             \
  }                                                                               \
  constexpr simd::Variants<Fn> table {                                            \
    name##_sse2, name##_avx2, name##_avx512, reference                            \
  }
#else
#define DYSMAL_VECTOR_BUILDS(Fn, table, name, body, reference, Ret, PARAMS, ARGS) \
  Ret name##_sse2 PARAMS {                                                        \
    return body ARGS;                                                             \
  }                                                                               \
  constexpr simd::Variants<Fn> table {                                            \
    name##_sse2, name##_sse2, name##_sse2, reference                              \
  }
#endif
// The readable build of the same body, name_reference: its loops left scalar.
#define DYSMAL_SCALAR_BUILD(name, body, Ret, PARAMS, ARGS) \
  DYSMAL_SCALAR Ret name##_reference PARAMS {              \
    return body ARGS;                                      \
  }

namespace dysmal::simd {

enum class Isa { kSse2, kAvx2, kAvx512, kReference };

// The instruction set every kernel runs now.
Isa active();
// "sse2", "avx2", "avx512f" or "reference".
const char* name(Isa isa);
inline const char* active_name() {
  return name(active());
}
// Whether this build and this processor can run `isa`.
bool supported(Isa isa);
// Makes the named instruction set ("sse2", "avx2", "avx512", "avx512f" or "reference") the active
// one; false, and no change, when the name is unknown or the processor lacks it.
bool select(std::string_view isa);

// One kernel's variants; where the build has no x86 variants the three vector ones are the SSE2
// one (the portable build of the same body). `reference` is the readable kernel.
template <class Fn>
struct Variants {
  Fn sse2, avx2, avx512, reference;
};

template <class Fn>
Fn pick(const Variants<Fn>& v) {
  switch (active()) {
    case Isa::kAvx512:
      return v.avx512;
    case Isa::kAvx2:
      return v.avx2;
    case Isa::kReference:
      return v.reference;
    case Isa::kSse2:
      break;
  }
  return v.sse2;
}

}  // namespace dysmal::simd
