#include <doctest/doctest.h>
#include "tests/Helpers.h"
using namespace dysmal;
TEST_CASE("smoke: a single bubble pipeline loads and steps") {
  auto lp = testing::load(testing::single_bubble(20));
  lp.sim->start();
  lp.sim->run_steps(10);
  CHECK(lp.sim->state.step == 10);
}
