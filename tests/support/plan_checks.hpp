#pragma once
// Checks of a plan's shape shared by the planner's unit tests and the GL
// tests that render the same plans.
#include <gtest/gtest.h>

#include "lighting/planner.hpp"

namespace lucent::test {

// Surface 0 batched beside one spot (docs/planner.md, "Batches"): the
// spot's own map pass first, then the batch of every other light that
// reaches it, none faded.
inline void expectSpotBesideBatch(const render::Plan& p, int spot) {
  using render::PassKind;
  const render::SurfacePlan& sp = p.surfaces[0];
  ASSERT_EQ(sp.kind, PassKind::batch);
  ASSERT_EQ(sp.pass_count, 2);
  const render::PlannedPass& own = p.passes[sp.first_pass];
  const render::PlannedPass& batch = p.passes[sp.first_pass + 1];
  EXPECT_EQ(own.kind, PassKind::map);
  EXPECT_EQ(own.spots, 1);
  ASSERT_EQ(own.count, 1);
  EXPECT_EQ(p.lights[own.first].light, spot);
  EXPECT_EQ(batch.kind, PassKind::batch);
  EXPECT_EQ(batch.count, sp.reaching - 1);
  for (int k = batch.first; k < batch.first + batch.count; ++k) EXPECT_NE(p.lights[k].light, spot);
  EXPECT_EQ(p.totals.faded, 0);
}

}  // namespace lucent::test
