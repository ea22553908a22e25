#include "engine/Simd.h"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <optional>
#include <string>

namespace dysmal::simd {

namespace {

std::optional<Isa> parse(std::string_view s) {
  if (s == "sse2") return Isa::kSse2;
  if (s == "avx2") return Isa::kAvx2;
  if (s == "avx512" || s == "avx512f") return Isa::kAvx512;
  if (s == "reference") return Isa::kReference;
  return std::nullopt;
}

Isa best() {
  if (supported(Isa::kAvx512)) return Isa::kAvx512;
  if (supported(Isa::kAvx2)) return Isa::kAvx2;
  return Isa::kSse2;
}

Isa initial() {
  const char* want = std::getenv("DYSMAL_SIMD");
  if (!want || !*want) return best();
  const std::optional<Isa> isa = parse(want);
  if (isa && supported(*isa)) return *isa;
  const Isa fallback = best();
  spdlog::warn("DYSMAL_SIMD={}: {}; the kernels run on {}", want,
               isa ? "this processor lacks that instruction set"
                   : "not an instruction set (sse2, avx2, avx512 or reference)",
               name(fallback));
  return fallback;
}

Isa& current() {
  static Isa isa = initial();
  return isa;
}

}  // namespace

Isa active() {
  return current();
}

const char* name(Isa isa) {
  switch (isa) {
    case Isa::kAvx512:
      return "avx512f";
    case Isa::kAvx2:
      return "avx2";
    case Isa::kReference:
      return "reference";
    case Isa::kSse2:
      break;
  }
  return "sse2";
}

bool supported(Isa isa) {
  switch (isa) {
    case Isa::kSse2:
    case Isa::kReference:
      return true;
#ifdef DYSMAL_X86_VARIANTS
    case Isa::kAvx2:
      return __builtin_cpu_supports("avx2");
    case Isa::kAvx512:
      return __builtin_cpu_supports("avx512f");
#else
    default:
      return false;
#endif
  }
  return false;
}

bool select(std::string_view isa) {
  const std::optional<Isa> want = parse(isa);
  if (!want || !supported(*want)) return false;
  current() = *want;
  return true;
}

}  // namespace dysmal::simd
