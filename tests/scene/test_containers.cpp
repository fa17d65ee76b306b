// StaticVector and Ring: the capacity is in the type, a push that does not fit says so.
#include <doctest/doctest.h>

#include "algo/static_vector.hpp"

using namespace taskrec;

TEST_CASE("StaticVector: push_back fills to the capacity, then refuses without storing") {
  StaticVector<int, 3> v;
  CHECK(v.empty());
  CHECK(v.push_back(1));
  CHECK(v.push_back(2));
  int* third = v.emplace_back();
  REQUIRE(third != nullptr);
  *third = 3;
  CHECK(v.full());
  CHECK_FALSE(v.push_back(4));
  CHECK(v.emplace_back() == nullptr);
  CHECK(v.size() == 3);
  int sum = 0;
  for (int x : v) sum += x;
  CHECK(sum == 6);
  v.clear();
  CHECK(v.size() == 0);
}

TEST_CASE("Ring: the last N indices are kept, older ones and never stored ones are absent") {
  Ring<int, 4> r;
  CHECK(r.at(0) == nullptr);
  for (std::uint64_t k = 0; k < 10; ++k) r.put(k) = static_cast<int>(10 * k);
  for (std::uint64_t k = 0; k < 6; ++k) CHECK(r.at(k) == nullptr);
  for (std::uint64_t k = 6; k < 10; ++k) {
    REQUIRE(r.at(k) != nullptr);
    CHECK(*r.at(k) == static_cast<int>(10 * k));
  }
  CHECK(r.at(10) == nullptr);
  // Claiming an index again keeps its value; claiming a newer one in its slot clears the slot.
  r.put(9) += 1;
  CHECK(*r.at(9) == 91);
  CHECK(r.put(13) == 0);
  CHECK(r.at(9) == nullptr);
}
