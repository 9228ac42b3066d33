#include "core/error.hpp"
#include "geometry/knot_vector.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace mortise;

TEST(KnotVector, CountsAndSpans) {
  const KnotVector kv(2, {0, 0, 0, 0.25, 0.5, 0.5, 1, 1, 1});
  EXPECT_EQ(kv.n_basis(), 6);
  EXPECT_EQ(kv.n_elements(), 3);
  EXPECT_EQ(kv.unique_knots(), (std::vector<double>{0, 0.25, 0.5, 1}));
  EXPECT_EQ(kv.multiplicity(0.5), 2);
  EXPECT_EQ(kv.continuity_at(0.5), 0);
  EXPECT_EQ(kv.continuity_at(0.25), 1);
  EXPECT_EQ(kv.find_span(0.0), 2);
  EXPECT_EQ(kv.find_span(0.1), 2);
  EXPECT_EQ(kv.find_span(0.25), 3);
  EXPECT_EQ(kv.find_span(0.5), 5);
  EXPECT_EQ(kv.find_span(0.7), 5);
  EXPECT_EQ(kv.find_span(1.0), 5); // the last span is closed on the right
  EXPECT_EQ(std::vector<int>(kv.element_spans().begin(), kv.element_spans().end()),
            (std::vector<int>{2, 3, 5}));
}

TEST(KnotVector, Uniform) {
  const KnotVector kv = KnotVector::uniform(3, 4);
  EXPECT_EQ(kv.n_basis(), 7);
  EXPECT_EQ(kv.n_elements(), 4);
  EXPECT_DOUBLE_EQ(kv[5], 0.5);
}

TEST(KnotVector, RejectsInvalid) {
  EXPECT_THROW(KnotVector(2, {0, 0, 1, 1}), Error);                // too few knots
  EXPECT_THROW(KnotVector(1, {0, 0, 0.6, 0.4, 1, 1}), Error);      // decreasing
  EXPECT_THROW(KnotVector(2, {0, 0, 0.5, 1, 1, 1}), Error);        // not open at the start
  EXPECT_THROW(KnotVector(1, {0, 0, 0.5, 0.5, 0.5, 1, 1}), Error); // multiplicity > degree
  EXPECT_THROW(KnotVector(1, {1, 1, 1, 1}), Error);                // zero-length domain
  EXPECT_THROW(KnotVector(-1, {0, 1}), Error);                     // negative degree
  try { // (no signed overflow in the message's p + 1: UBSan)
    KnotVector(std::numeric_limits<int>::max(), {0, 0, 1, 1});
    ADD_FAILURE() << "accepted degree INT_MAX";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("too high; expected degree <= 64"), std::string::npos)
        << e.what();
  }
  try {
    KnotVector(1, {0, 0, 0.6, 0.4, 1, 1});
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("must not decrease"), std::string::npos) << e.what();
  }
}
