// Map patches without DDS: what a patch carries, what it refuses, and how a reader puts the
// versions together from full maps and patches that arrive in any order.
#include "session/map_patch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "dds/cdr_codec.h"

namespace bionic::session {
namespace {

// A 4 × 3 map of session "s" from "kriging", version `version`, every cell `value`. Every
// field is set apart from its default, so that a patch's header that left one out would not
// give the same map.
msg::MapEstimate Map(uint64_t version, double value = 1.0) {
  msg::MapEstimate map;
  map.session_id("s");
  map.version(version);
  map.measurement_count(static_cast<uint32_t>(version * 10));
  map.distinct_locations(static_cast<uint32_t>(version * 9));
  map.computed_unix_ms(1765760000000LL);
  map.provisional(true);
  map.variogram().model("spherical");
  map.variogram().nugget(0.01);
  map.variogram().psill(0.2);
  map.variogram().range_m(30.0);
  map.variogram().shape(0.5);
  map.variogram_fitted(true);
  map.variogram_converged(true);
  map.neighbourhood_nmax(64);
  map.width_cells(4);
  map.height_cells(3);
  map.cell_size_m(2.0);
  map.producer("kriging");
  map.estimate(std::vector<double>(12, value));
  map.variance(std::vector<double>(12, 0.5));
  msg::MapTrigger trigger;
  trigger.agent_id("a");
  trigger.agent_seq(static_cast<uint32_t>(version));
  map.triggers({trigger});
  return map;
}

// The next version of `map` with cells 2 and 7 changed, a NaN among them.
msg::MapEstimate Next(const msg::MapEstimate& map) {
  msg::MapEstimate next = map;
  next.version(map.version() + 1);
  next.measurement_count(map.measurement_count() + 1);
  next.computed_unix_ms(map.computed_unix_ms() + 100);
  next.triggers()[0].agent_seq(map.triggers()[0].agent_seq() + 1);
  next.estimate()[2] = map.estimate()[2] + 0.25;
  next.estimate()[7] = std::numeric_limits<double>::quiet_NaN();
  next.variance()[7] = 0.75;
  return next;
}

TEST(MapPatch, APatchCarriesTheChangedCellsAndGivesTheNewVersionExactly) {
  msg::MapEstimate v1 = Map(1);
  v1.estimate()[5] = std::numeric_limits<double>::quiet_NaN();  // unchanged NaN: not a change
  const msg::MapEstimate v2 = Next(v1);
  const auto patch = MakePatch(v1, v2, 12);
  ASSERT_TRUE(patch.has_value());
  EXPECT_EQ(patch->session_id(), "s");
  EXPECT_EQ(patch->base_version(), 1u);
  EXPECT_EQ(patch->cells(), (std::vector<uint32_t>{2, 7}));
  EXPECT_EQ(PatchBytes(*patch), 40u);
  EXPECT_TRUE(patch->header().estimate().empty()) << "the header carries no layers";
  msg::MapEstimate applied = v1;
  ASSERT_TRUE(ApplyPatch(*patch, &applied).ok());
  EXPECT_EQ(dds::ToCdr(applied), dds::ToCdr(v2)) << "every field and bit of the new version";

  // Signed zero counts as a change, as any other bit does.
  msg::MapEstimate v3 = v2;
  v3.version(3);
  v3.estimate()[0] = -0.0;
  msg::MapEstimate v2_zero = v2;
  v2_zero.estimate()[0] = 0.0;
  ASSERT_TRUE(MakePatch(v2_zero, v3, 12).has_value());
  EXPECT_EQ(MakePatch(v2_zero, v3, 12)->cells(), (std::vector<uint32_t>{0}));
}

TEST(MapPatch, TooManyChangesOrAnotherGridGoWhole) {
  const msg::MapEstimate v1 = Map(1);
  EXPECT_FALSE(MakePatch(v1, Next(v1), 1).has_value()) << "2 cells changed, 1 allowed";
  EXPECT_TRUE(MakePatch(v1, Next(v1), 2).has_value());
  msg::MapEstimate other = Next(v1);
  other.producer("kriging-1");
  EXPECT_FALSE(MakePatch(v1, other, 12).has_value()) << "another producer";
  other = Next(v1);
  other.width_cells(3);
  other.height_cells(4);
  EXPECT_FALSE(MakePatch(v1, other, 12).has_value()) << "another grid of as many cells";
  other = Next(v1);
  other.estimate().pop_back();
  EXPECT_FALSE(MakePatch(v1, other, 12).has_value()) << "a layer of the wrong size";
}

TEST(MapPatch, AMalformedOrMisplacedPatchLeavesTheMapAsItWas) {
  const msg::MapEstimate v1 = Map(1);
  const msg::MapPatch good = *MakePatch(v1, Next(v1), 12);
  const std::vector<uint8_t> before = dds::ToCdr(v1);
  const auto refused = [&](msg::MapPatch patch, const std::string& why) {
    msg::MapEstimate map = v1;
    const Status status = ApplyPatch(patch, &map);
    EXPECT_FALSE(status.ok()) << why;
    EXPECT_EQ(dds::ToCdr(map), before) << why;
    return status.code();
  };
  msg::MapPatch patch = good;
  patch.base_version(2);
  EXPECT_EQ(refused(patch, "another base"), Status::Code::kFailedPrecondition);
  patch = good;
  patch.cells()[1] = 12;
  EXPECT_EQ(refused(patch, "a cell off the grid"), Status::Code::kInvalidArgument);
  patch = good;
  std::swap(patch.cells()[0], patch.cells()[1]);
  refused(patch, "cells out of order");
  patch = good;
  patch.variance().pop_back();
  refused(patch, "fewer variances than cells");
  patch = good;
  patch.header().width_cells(6);
  patch.header().height_cells(2);
  refused(patch, "another grid");
  patch = good;
  patch.header().version(1);
  refused(patch, "a version that does not rise");
}

TEST(MapAssembler, PutsVersionsTogetherInWhateverOrderTheyArrive) {
  const msg::MapEstimate v1 = Map(1), v2 = Next(v1), v3 = Next(v2), v4 = Next(v3);
  const msg::MapPatch p12 = *MakePatch(v1, v2, 12), p23 = *MakePatch(v2, v3, 12);
  const msg::MapPatch p34 = *MakePatch(v3, v4, 12);
  MapAssembler maps;
  // The patches come before the full map they continue (two topics): they wait.
  EXPECT_EQ(maps.OnPatch(p23), nullptr);
  EXPECT_EQ(maps.OnPatch(p12), nullptr);
  EXPECT_EQ(maps.Find("s"), nullptr);
  const msg::MapEstimate* map = maps.OnMap(v1);
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(dds::ToCdr(*map), dds::ToCdr(v3)) << "v1, then both waiting patches";
  // v2 whole, older than v3: dropped; so is v3 whole, and a patch already applied.
  EXPECT_EQ(maps.OnMap(v2), nullptr);
  EXPECT_EQ(maps.OnMap(v3), nullptr);
  EXPECT_EQ(maps.OnPatch(p23), nullptr);
  map = maps.OnPatch(p34);
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(dds::ToCdr(*map), dds::ToCdr(v4));
  EXPECT_EQ(maps.refused_patches(), 0u);

  // A reader that missed a patch keeps its map until the next full one.
  const msg::MapEstimate v5 = Next(v4), v6 = Next(v5);
  EXPECT_EQ(maps.OnPatch(*MakePatch(v5, v6, 12)), nullptr);
  EXPECT_EQ(maps.Find("s")->version(), 4u);
  map = maps.OnMap(v5);
  ASSERT_NE(map, nullptr);
  EXPECT_EQ(map->version(), 6u) << "v5 whole, then the patch that waited for it";
}

TEST(MapAssembler, HoldsABoundedNumberOfSessionsAndWaitingPatches) {
  MapAssemblerOptions options;
  options.max_sessions = 2;
  options.max_waiting_patches = 2;
  std::string error;
  ASSERT_TRUE(options.IsValid(&error)) << error;
  MapAssembler maps(options);
  msg::MapEstimate a = Map(1), b = Map(1), c = Map(1);
  a.session_id("a");
  b.session_id("b");
  c.session_id("c");
  ASSERT_NE(maps.OnMap(a), nullptr);
  ASSERT_NE(maps.OnMap(b), nullptr);
  ASSERT_NE(maps.OnMap(c), nullptr);
  EXPECT_EQ(maps.sessions(), 2u);
  EXPECT_EQ(maps.Find("a"), nullptr) << "the one updated longest ago made room";
  EXPECT_NE(maps.Find("c"), nullptr);
  maps.Forget("c");
  EXPECT_EQ(maps.Find("c"), nullptr);

  // Three patches wait for v1 of session "s"; the oldest goes, so v1 leads nowhere.
  const msg::MapEstimate v1 = Map(1), v2 = Next(v1), v3 = Next(v2), v4 = Next(v3);
  EXPECT_EQ(maps.OnPatch(*MakePatch(v1, v2, 12)), nullptr);
  EXPECT_EQ(maps.OnPatch(*MakePatch(v2, v3, 12)), nullptr);
  EXPECT_EQ(maps.OnPatch(*MakePatch(v3, v4, 12)), nullptr);
  EXPECT_EQ(maps.OnMap(v1)->version(), 1u);
  EXPECT_EQ(maps.OnMap(v2)->version(), 4u) << "v2 whole picks up the two that stayed";

  msg::MapPatch malformed = *MakePatch(v4, Next(v4), 12);
  malformed.estimate().clear();
  EXPECT_EQ(maps.OnPatch(malformed), nullptr);
  EXPECT_EQ(maps.refused_patches(), 1u);
  EXPECT_EQ(maps.Find("s")->version(), 4u);

  options.max_waiting_patches = 0;
  EXPECT_FALSE(options.IsValid(&error));
  EXPECT_NE(error.find("MapAssemblerOptions.max_sessions"), std::string::npos) << error;
}

}  // namespace
}  // namespace bionic::session
