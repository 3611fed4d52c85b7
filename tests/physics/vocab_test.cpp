// The shared vocabularies (crumple/vocab.hpp): every table names each value once, a name finds its
// value back, and the physics names and counts are the table's.
#include "crumple/physics/parts.hpp"
#include "crumple/vocab.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

namespace crumple {
namespace {

template <class Table>
void expectEveryNameFindsItsValue(const Table& table) {
  std::set<std::string> seen;
  for (const auto kind : table.all()) {
    const std::string name = table[kind];
    EXPECT_FALSE(name.empty());
    EXPECT_TRUE(seen.insert(name).second) << name << " names two values";
    EXPECT_EQ(table.find(name), kind) << name;
    EXPECT_TRUE(table.holds(uint64_t(kind))) << name;
  }
  EXPECT_FALSE(table.holds(table.size()));
  EXPECT_EQ(table.find(""), std::nullopt);
  EXPECT_EQ(table.find(std::string(table.spelled[0]) + " "), std::nullopt);
}

TEST(Vocabulary, EveryTableNamesEachValueOnce) {
  expectEveryNameFindsItsValue(vocab::kScenarioNames);
  expectEveryNameFindsItsValue(vocab::kZoneNames);
  expectEveryNameFindsItsValue(vocab::kPartNames);
  expectEveryNameFindsItsValue(vocab::kWheelNames);
  expectEveryNameFindsItsValue(vocab::kWheelCorners);
}

TEST(Vocabulary, JoinedListsTheNamesInOrder) {
  EXPECT_EQ(vocab::kZoneNames.joined(", "), "front, rear, left, right, roof");
  EXPECT_EQ(vocab::kWheelNames.joined("|"), "wheel_fl|wheel_fr|wheel_rl|wheel_rr");
  EXPECT_EQ(vocab::kScenarioNames.joined("|"), "race|headon|pileup|wall|tbone|rear|pull|arena|swipe|derby");
}

// Of the scenarios, the player drives the race and the derby, swipe stays off the menu, and the
// rest are crash tests to watch.
TEST(Vocabulary, TheMenuOffersTheScenariosTheMenuCanSetUp) {
  using vocab::MenuPlace, vocab::ScenarioKind;
  EXPECT_EQ(vocab::menuPlace(ScenarioKind::Race), MenuPlace::Drive);
  EXPECT_EQ(vocab::menuPlace(ScenarioKind::Derby), MenuPlace::Drive);
  EXPECT_EQ(vocab::menuPlace(ScenarioKind::Swipe), MenuPlace::None);
  for (ScenarioKind kind : {ScenarioKind::Headon, ScenarioKind::Pileup, ScenarioKind::Wall, ScenarioKind::Tbone,
                            ScenarioKind::Rear, ScenarioKind::Pull, ScenarioKind::Arena})
    EXPECT_EQ(vocab::menuPlace(kind), MenuPlace::Watch) << vocab::kScenarioNames[kind];
}

TEST(Vocabulary, PhysicsNamesAndCountsAreTheTables) {
  EXPECT_EQ(physics::kZones, 5);
  EXPECT_EQ(physics::kCrushBins, 24);
  EXPECT_EQ(physics::kPartKinds, 10);
  EXPECT_EQ(vocab::kWheels, 4);
  for (const vocab::Zone zone : vocab::kZoneNames.all()) EXPECT_STREQ(physics::zoneName(zone), vocab::kZoneNames[zone]);
  EXPECT_STREQ(physics::zoneName(vocab::Zone(vocab::kZones)), "?");
  for (const vocab::PartKind part : vocab::kPartNames.all()) {
    EXPECT_STREQ(physics::partName(part), vocab::kPartNames[part]);
    EXPECT_EQ(physics::partNamed(vocab::kPartNames[part]), part);
  }
}

}  // namespace
}  // namespace crumple
