#include <catch2/catch.hpp>
#include "analysis/simulate.h"
TEST_CASE("placeholder", "[analysis]") { REQUIRE(true); }
