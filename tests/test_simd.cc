// The one instruction-set dispatch (engine/Simd.h): names, refusals, and that every vectorised
// kernel follows one choice.
#include <doctest/doctest.h>

#include <cstdlib>
#include <string>

#include "engine/Simd.h"

using namespace dysmal;

namespace {
// Back to what the process chose at start (DYSMAL_SIMD or the best the processor has).
void restore_choice() {
  const char* env = std::getenv("DYSMAL_SIMD");
  if (env && simd::select(env)) return;
  simd::select("avx512") || simd::select("avx2") || simd::select("sse2");
}
}  // namespace

TEST_CASE("simd dispatch: names, unknown names refused without a change, pick follows select") {
  CHECK(simd::supported(simd::Isa::kSse2));
  const std::string before = simd::active_name();
  CHECK_FALSE(simd::select("avx9"));
  CHECK_FALSE(simd::select(""));
  CHECK(std::string(simd::active_name()) == before);

  const simd::Variants<int> v{1, 2, 3};
  REQUIRE(simd::select("sse2"));
  CHECK(simd::active() == simd::Isa::kSse2);
  CHECK(std::string(simd::active_name()) == "sse2");
  CHECK(simd::pick(v) == 1);
  if (simd::select("avx2")) {
    CHECK(std::string(simd::active_name()) == "avx2");
    CHECK(simd::pick(v) == 2);
  }
  // "avx512" and "avx512f" name the same set; the name reported is the processor flag's.
  if (simd::select("avx512")) {
    CHECK(std::string(simd::active_name()) == "avx512f");
    CHECK(simd::pick(v) == 3);
    CHECK(simd::select("avx512f"));
  } else {
    CHECK_FALSE(simd::select("avx512f"));
  }
  restore_choice();
}
