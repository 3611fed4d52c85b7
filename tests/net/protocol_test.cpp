// The message formats: what goes in comes out (within the stated quantisation), and anything else a
// network can deliver — short, long, foreign, from another version, out of range — is refused with
// a reason instead of being half-applied.
#include "crumple/net/host.hpp"
#include "crumple/net/protocol.hpp"
#include "crumple/physics/glass.hpp"
#include "crumple/vocab.hpp"

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace crumple;
using net::decode;
using net::encode;

template <typename T>
T roundTrip(const T& message) {
  const net::Decoded d = decode(encode(message));
  EXPECT_TRUE(d.ok()) << d.error;
  return std::get<T>(std::get<net::Message>(d.message));
}

physics::DamageState sampleDamage() {
  physics::DamageState s;
  for (int z = 0; z < physics::kZones; ++z) {
    s.zones[size_t(z)].spanLow = -0.9;
    s.zones[size_t(z)].spanHigh = 0.9;
  }
  s.zone(physics::Zone::Front).depth[10] = 0.123456789;  // not a float: must arrive as float(0.123456789)
  s.zone(physics::Zone::Front).depth[11] = 0.2;
  s.zone(physics::Zone::Left).depth[3] = 0.05;
  s.zone(physics::Zone::Front).hitLow = 0.3;
  s.zone(physics::Zone::Front).hitHigh = 0.7;
  s.wheels[0] = {0.05, 0.1, 0.2, false};
  s.wheels[3].detached = true;
  s.engineLoss = 0.3;
  s.detachedPartMask = physics::partBit(physics::PartKind::FrontBumper) | physics::partBit(physics::PartKind::Bonnet);
  s.detachedParts = 2;
  s.hangingPartMask = physics::partBit(physics::PartKind::Boot);
  s.crackedPanes = physics::paneBit(physics::Pane::Windscreen) | physics::paneBit(physics::Pane::HeadlightLeft);
  s.brokenPanes = physics::paneBit(physics::Pane::HeadlightLeft);
  s.scrapedArea = 0.123456789;  // a double: the report's scraped_m2 must match the server's to the bit
  s.strokes[0] = {physics::Zone::Left, {0.9, 0.45, -1.2}, {0.88, 0.5, 1.123456789}, 0.08};
  s.strokes[1] = {physics::Zone::Front, {-0.7, 0.4, 2.1}, {-0.2, 0.42, 2.1}, 0.16};
  s.strokeCount = 2;
  s.revision = 7;
  return s;
}

// Why a Damage of sampleDamage() with `change` made to it is refused ("" when it is not).
template <typename Change>
std::string refusal(Change change) {
  physics::DamageState s = sampleDamage();
  change(s);
  net::Damage d;
  d.cars.push_back({1, s});
  return decode(encode(d)).error;
}

net::Snapshot sampleSnapshot(int cars) {
  net::Snapshot s;
  s.step = 1234;
  for (int i = 0; i < cars; ++i) {
    net::CarSnapshot c;
    c.chassis.position = {12.3456 + i, 0.7502, -33.2101};
    c.chassis.rotation = glm::angleAxis(0.4 + 0.1 * i, glm::normalize(glm::dvec3(0.1, 1.0, 0.05)));
    for (size_t w = 0; w < 4; ++w) {
      c.wheels[w].position = {w % 2 ? -0.8 : 0.8, -0.31, w < 2 ? 1.3 : -1.25};
      c.wheels[w].rotation = glm::angleAxis(2.0 + double(w), glm::dvec3(1.0, 0.0, 0.0));
    }
    c.velocity = {14.237, -0.5, 3.001};
    c.gear = 3;
    c.rpm = 4321.4;
    c.steerAngle = -0.21;
    s.cars.push_back(c);
  }
  return s;
}

// Angle between two rotations, rad.
double angleBetween(const glm::dquat& a, const glm::dquat& b) { return 2.0 * std::acos(std::min(1.0, std::abs(glm::dot(a, b)))); }

TEST(Protocol, SnapshotRoundTripsWithinTheQuantisation) {
  net::Snapshot sent = sampleSnapshot(8);
  sent.remoteCars = 0b10000101;
  const std::vector<uint8_t> bytes = encode(sent);
  // Header 7 + step 4 + count 1 + drivers 4 + inflated size 4, then the cars' 67 bytes each, compressed.
  EXPECT_LT(bytes.size(), 7u + 4u + 1u + 4u + 4u + 8u * 67u);
  const net::Snapshot got = roundTrip(sent);
  ASSERT_EQ(got.cars.size(), 8u);
  EXPECT_EQ(got.step, 1234u);
  EXPECT_EQ(got.remoteCars, 0b10000101u);
  for (size_t i = 0; i < 8; ++i) {
    const net::CarSnapshot &a = sent.cars[i], &b = got.cars[i];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a.chassis.position[k], b.chassis.position[k], 0.0005);  // half a mm step
      EXPECT_NEAR(a.velocity[k], b.velocity[k], 0.005);                   // half a cm/s step
    }
    // Three components of ±1/√2 in 10 bits: steps of 0.0014, an angle error of at most ~0.004 rad.
    EXPECT_LT(angleBetween(a.chassis.rotation, b.chassis.rotation), 0.004);
    for (size_t w = 0; w < 4; ++w) {
      EXPECT_LT(angleBetween(a.wheels[w].rotation, b.wheels[w].rotation), 0.004);
      EXPECT_NEAR(a.wheels[w].position.z, b.wheels[w].position.z, 0.0005);
    }
    EXPECT_EQ(b.gear, 3);
    EXPECT_NEAR(b.rpm, 4321.0, 0.5);
    EXPECT_NEAR(b.steerAngle, -0.21, 5e-5);
  }
}

TEST(Protocol, WheelPosesGoChassisLocalAndComeBackInTheWorld) {
  physics::VehicleState state;
  state.chassis.position = {5.0, 0.75, -2.0};
  state.chassis.rotation = glm::angleAxis(M_PI / 2.0, glm::dvec3(0.0, 1.0, 0.0));  // facing world +X
  // The front-left wheel 1.3 m ahead and 0.8 m to the left (+X local) of the centre: a quarter turn
  // about +Y maps local +Z to world +X and local +X to world -Z.
  state.wheels[0].position = state.chassis.position + glm::dvec3(1.3, -0.4, -0.8);
  state.wheels[0].rotation = state.chassis.rotation;
  state.velocity = {20.0, 0.0, 0.0};
  const net::CarSnapshot snap = net::snapshotOf(state);
  EXPECT_NEAR(snap.wheels[0].position.x, 0.8, 1e-12);
  EXPECT_NEAR(snap.wheels[0].position.y, -0.4, 1e-12);
  EXPECT_NEAR(snap.wheels[0].position.z, 1.3, 1e-12);
  const physics::VehicleState back = net::vehicleStateOf(snap);
  EXPECT_NEAR(glm::distance(back.wheels[0].position, state.wheels[0].position), 0.0, 1e-12);
  EXPECT_NEAR(back.speed, 20.0, 1e-9);  // forward speed from the velocity along local +Z
}

TEST(Protocol, InterpolationIsLinearInPositionAndSlerpsRotation) {
  net::CarSnapshot a, b;
  a.chassis.position = {0.0, 1.0, 0.0};
  b.chassis.position = {10.0, 1.0, -4.0};
  b.chassis.rotation = glm::angleAxis(1.0, glm::dvec3(0.0, 1.0, 0.0));
  const net::CarSnapshot mid = net::interpolate(a, b, 0.25);
  EXPECT_NEAR(mid.chassis.position.x, 2.5, 1e-12);
  EXPECT_NEAR(mid.chassis.position.z, -1.0, 1e-12);
  EXPECT_NEAR(angleBetween(mid.chassis.rotation, glm::angleAxis(0.25, glm::dvec3(0.0, 1.0, 0.0))), 0.0, 1e-6);
}

TEST(Protocol, DamageArrivesAsTheFloatsTheWarpDraws) {
  net::Damage sent;
  sent.sequence = 42;
  sent.step = 999;
  sent.cars.push_back({3, net::roundedForWire(sampleDamage())});
  const net::Damage got = roundTrip(sent);
  EXPECT_EQ(got.sequence, 42u);
  EXPECT_EQ(got.step, 999u);
  EXPECT_FALSE(got.full);
  ASSERT_EQ(got.cars.size(), 1u);
  EXPECT_EQ(got.cars[0].car, 3);
  EXPECT_EQ(got.cars[0].state.revision, 7u);
  const physics::ZoneCrush& front = got.cars[0].state.zone(physics::Zone::Front);
  EXPECT_EQ(front.depth[10], double(float(0.123456789)));  // bit for bit
  EXPECT_NE(front.depth[10], 0.123456789);
  EXPECT_EQ(front.depth[11], double(0.2f));
  EXPECT_EQ(front.hitHigh, double(0.7f));
  EXPECT_EQ(got.cars[0].state.zone(physics::Zone::Left).depth[3], double(0.05f));
  const physics::DamageState& state = got.cars[0].state;
  EXPECT_EQ(state.wheels[0].toe, double(0.05f));
  EXPECT_EQ(state.wheels[0].camber, double(0.1f));
  EXPECT_EQ(state.wheels[0].setback, double(0.2f));
  EXPECT_FALSE(state.wheels[0].detached);
  EXPECT_TRUE(state.wheels[3].detached);
  EXPECT_EQ(state.engineLoss, double(0.3f));
  EXPECT_EQ(state.detachedPartMask, sampleDamage().detachedPartMask);
  EXPECT_EQ(state.detachedParts, 2);
  EXPECT_EQ(state.hangingPartMask, sampleDamage().hangingPartMask);
  EXPECT_EQ(state.crackedPanes, sampleDamage().crackedPanes);
  EXPECT_EQ(state.brokenPanes, sampleDamage().brokenPanes);
  EXPECT_EQ(state.scrapedArea, 0.123456789);
  ASSERT_EQ(state.strokeCount, 2);
  EXPECT_EQ(state.strokes[0].zone, physics::Zone::Left);
  EXPECT_EQ(state.strokes[0].to[2], double(float(1.123456789)));  // drawn from floats, as the crush
  EXPECT_EQ(state.strokes[0].width, double(0.08f));
  EXPECT_EQ(state.strokes[1], net::roundedForWire(sampleDamage()).strokes[1]);
  EXPECT_EQ(state.strokes[2], physics::ScrapeStroke{});
}

// Every car at its most (every zone, every stroke, none repeating another) still fits a packet.
TEST(Protocol, AFullDamageStateWithEveryStrokeFitsAPacket) {
  net::Damage full;
  full.full = true;
  for (int car = 0; car < net::kMaxCars; ++car) {
    physics::DamageState s = sampleDamage();
    for (int i = 0; i < physics::kMaxScrapeStrokes; ++i) {
      const double u = 0.001 * (car * 97 + i * 13 + 1);
      s.strokes[size_t(i)] = {physics::Zone(i % physics::kZones), {u, 0.3 + u, -1.0 - u}, {u * 3, 0.5 - u, 1.0 + u}, 0.05 + u};
    }
    s.strokeCount = physics::kMaxScrapeStrokes;
    full.cars.push_back({car, s});
  }
  const std::vector<uint8_t> bytes = encode(full);
  EXPECT_LT(bytes.size(), net::kMaxPacketBytes);
  const net::Damage got = roundTrip(full);
  ASSERT_EQ(got.cars.size(), size_t(net::kMaxCars));
  EXPECT_EQ(got.cars[5].state.strokeCount, physics::kMaxScrapeStrokes);
  // Every stroke of every car arrives as roundedForWire makes it (GCC 12 once left the last one's ends partly unrounded).
  for (int car = 0; car < net::kMaxCars; ++car)
    for (int i = 0; i < physics::kMaxScrapeStrokes; ++i)
      EXPECT_EQ(got.cars[size_t(car)].state.strokes[size_t(i)], net::roundedForWire(full.cars[size_t(car)].state).strokes[size_t(i)]) << car << " " << i;
}

TEST(Protocol, DamageWithAMalformedScrapeStrokeIsRefusedWithAReason) {
  EXPECT_EQ(refusal([](physics::DamageState& s) { s.strokeCount = physics::kMaxScrapeStrokes + 1; }),
            "scrape stroke count out of range in Damage");
  EXPECT_EQ(refusal([](physics::DamageState& s) { s.strokes[1].zone = physics::Zone(physics::kZones); }),
            "unknown scrape stroke zone in Damage");
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 5000.0}) {
    EXPECT_EQ(refusal([bad](physics::DamageState& s) { s.strokes[0].from[1] = bad; }), "scrape stroke out of range in Damage") << bad;
    EXPECT_EQ(refusal([bad](physics::DamageState& s) { s.strokes[1].to[0] = bad; }), "scrape stroke out of range in Damage") << bad;
    EXPECT_EQ(refusal([bad](physics::DamageState& s) { s.strokes[0].width = bad; }), "scrape stroke width out of range in Damage") << bad;
  }
  for (double bad : {0.0, -0.1})
    EXPECT_EQ(refusal([bad](physics::DamageState& s) { s.strokes[1].width = bad; }), "scrape stroke width out of range in Damage") << bad;
}

// A change carries only the zones whose crush changed: the rest stay as the receiver has them.
TEST(Protocol, DamageChangesCarryOnlyTheirZones) {
  net::Damage whole, front;
  whole.cars.push_back({2, net::roundedForWire(sampleDamage())});
  front.cars.push_back({2, net::roundedForWire(sampleDamage()), uint8_t(1u << int(physics::Zone::Front))});
  const std::vector<uint8_t> wholeBytes = encode(whole), frontBytes = encode(front);
  const net::Damage got = roundTrip(front);
  ASSERT_EQ(got.cars.size(), 1u);
  EXPECT_EQ(got.cars[0].zones, 1u << int(physics::Zone::Front));
  EXPECT_EQ(got.cars[0].state.zone(physics::Zone::Front).depth[11], double(0.2f));
  EXPECT_EQ(got.cars[0].state.zone(physics::Zone::Left).depth[3], 0.0);  // not sent
  EXPECT_EQ(got.cars[0].state.engineLoss, double(0.3f));                // running gear always is
  EXPECT_LT(frontBytes.size(), wholeBytes.size());
  // Zone bits that do not exist, and a full state that leaves zones out, are refused.
  net::Damage unknown = front;
  unknown.cars[0].zones = 0x20;
  EXPECT_NE(decode(encode(unknown)).error.find("unknown zone bits"), std::string::npos);
  net::Damage partialFull = front;
  partialFull.full = true;
  EXPECT_NE(decode(encode(partialFull)).error.find("without every zone"), std::string::npos);
}

TEST(Protocol, AFullDamageStateIsCompressed) {
  // A late join gets every car's state: 16 cars x (5 zones x 28 floats, 4 wheels x 13 bytes, engine,
  // parts, car, revision, zone bits) = 9984 bytes raw; mostly zeros and repeated spans, so deflate
  // must take it far below that.
  net::Damage full;
  full.full = true;
  for (int car = 0; car < net::kMaxCars; ++car) full.cars.push_back({car, net::roundedForWire(sampleDamage())});
  const std::vector<uint8_t> bytes = encode(full);
  EXPECT_LT(bytes.size(), 9984u / 4u);
  const net::Damage got = roundTrip(full);
  EXPECT_TRUE(got.full);
  EXPECT_EQ(got.cars.size(), size_t(net::kMaxCars));
}

TEST(Protocol, OtherMessagesRoundTrip) {
  const net::Hello hello = roundTrip(net::Hello{0x0123456789abcdefull, 60000, true});
  EXPECT_EQ(hello.meshHash, 0x0123456789abcdefull);
  EXPECT_EQ(hello.vertices, 60000u);
  EXPECT_TRUE(hello.unattended);
  net::Welcome w;
  w.car = 5;
  w.cars = 8;
  w.scenario = game::ScenarioKind::Pileup;
  w.seed = 77;
  const net::Welcome gw = roundTrip(w);
  EXPECT_EQ(gw.car, 5);
  EXPECT_EQ(gw.cars, 8);
  EXPECT_EQ(gw.scenario, game::ScenarioKind::Pileup);
  EXPECT_EQ(gw.seed, 77u);
  EXPECT_TRUE(gw.deform);
  EXPECT_FALSE(gw.naiveWarp);
  net::Input in;
  in.sequence = 9;
  in.input = {1.0, 0.0, -1.0, true};
  in.reset = true;
  const net::Input gi = roundTrip(in);
  EXPECT_EQ(gi.sequence, 9u);
  EXPECT_EQ(gi.input.throttle, 1.0);
  EXPECT_EQ(gi.input.steer, -1.0);
  EXPECT_TRUE(gi.input.handbrake);
  EXPECT_TRUE(gi.reset);
  EXPECT_EQ(roundTrip(net::End{600, std::nullopt}).step, 600u);
}

// How the server draws the bodies reaches its players: every combination, and nothing else.
TEST(Protocol, WelcomeCarriesHowTheBodiesAreDrawn) {
  for (const bool deform : {false, true})
    for (const bool naive : {false, true}) {
      net::Welcome w;
      w.deform = deform;
      w.naiveWarp = naive;
      const net::Welcome got = roundTrip(w);
      EXPECT_EQ(got.deform, deform);
      EXPECT_EQ(got.naiveWarp, naive);
    }
  std::vector<uint8_t> bytes = encode(net::Welcome{});
  bytes.back() |= 4;
  EXPECT_EQ(decode(bytes).error, "unknown drawing bits in Welcome");
}

// The pull test may be served standing (--speed 0): a player must not drop its Welcome.
TEST(Protocol, WelcomeCarriesASpeedOfZero) {
  net::Welcome w;
  w.scenario = game::ScenarioKind::Pull;
  w.speed = 0.0;
  EXPECT_EQ(roundTrip(w).speed, 0.0);
  w.speed = -1.0;
  EXPECT_EQ(decode(encode(w)).error, "setting out of range in Welcome");
}

// Every scenario the game can run crosses the wire: the enum's values from Race to its last one
// (the first value with no name), including pull and arena, and the value past the last is refused.
TEST(Protocol, WelcomeCarriesEveryScenario) {
  int kinds = 0;
  for (; kinds < 256; ++kinds) {
    const auto kind = game::ScenarioKind(kinds);
    const std::string name = game::scenarioName(kind);
    if (name == "?") break;
    ASSERT_EQ(game::parseScenarioKind(name), kind) << name;
    net::Welcome w;
    w.cars = 12;
    w.scenario = kind;
    EXPECT_EQ(roundTrip(w).scenario, kind) << name;
  }
  for (const char* name : {"race", "headon", "pileup", "wall", "tbone", "rear", "pull", "arena"}) {
    const std::optional<game::ScenarioKind> kind = game::parseScenarioKind(name);
    ASSERT_TRUE(kind) << name;
    EXPECT_LT(int(*kind), kinds) << name << " is not sent";
  }
  net::Welcome past;
  past.scenario = game::ScenarioKind(kinds);
  EXPECT_EQ(decode(encode(past)).error, "unknown scenario " + std::to_string(kinds) + " in Welcome");
}

// Every scenario of the vocabulary, by the enum value, survives encode and decode with the rest of
// the Welcome intact; the first number past the table is refused.
TEST(Protocol, WelcomeRoundTripsEveryScenarioOfTheVocabulary) {
  ASSERT_EQ(vocab::kScenarioNames.size(), 10u);
  for (const vocab::ScenarioKind kind : vocab::kScenarioNames.all()) {
    net::Welcome sent;
    sent.car = 1;
    sent.cars = 3;
    sent.scenario = kind;
    sent.speed = kind == vocab::ScenarioKind::Pull ? 0.0 : 17.5;
    sent.laps = 4;
    sent.seed = 77;
    const net::Decoded decoded = decode(encode(sent));
    ASSERT_TRUE(decoded.ok()) << vocab::kScenarioNames[kind] << ": " << decoded.error;
    const net::Welcome got = std::get<net::Welcome>(std::get<net::Message>(decoded.message));
    EXPECT_EQ(got.scenario, kind) << vocab::kScenarioNames[kind];
    EXPECT_EQ(got.car, sent.car);
    EXPECT_EQ(got.cars, sent.cars);
    EXPECT_EQ(got.speed, sent.speed);
    EXPECT_EQ(got.laps, sent.laps);
    EXPECT_EQ(got.seed, sent.seed);
  }
  net::Welcome past;
  past.scenario = vocab::ScenarioKind(vocab::kScenarioNames.size());
  EXPECT_EQ(decode(encode(past)).error, "unknown scenario 10 in Welcome");
}

TEST(Protocol, EveryTruncationIsRefused) {
  net::Damage damage;
  damage.cars.push_back({0, sampleDamage()});
  for (const net::Message& m : {net::Message(sampleSnapshot(3)), net::Message(damage), net::Message(net::Hello{1, 2, false}),
                                net::Message(net::Input{})}) {
    const std::vector<uint8_t> bytes = encode(m);
    for (size_t n = 0; n < bytes.size(); ++n) {
      const net::Decoded d = decode(std::span(bytes).first(n));
      EXPECT_FALSE(d.ok()) << "accepted " << n << " of " << bytes.size() << " bytes";
    }
    std::vector<uint8_t> longer = bytes;
    longer.push_back(0);
    EXPECT_FALSE(decode(longer).ok()) << "accepted a stray byte";
  }
}

TEST(Protocol, ForeignVersionsOversizedAndOutOfRangeAreRefusedWithAReason) {
  std::vector<uint8_t> bytes = encode(net::End{1, std::nullopt});
  bytes[4] = uint8_t(net::kProtocolVersion + 1);
  const std::string foreign = "wrong protocol version " + std::to_string(net::kProtocolVersion + 1);
  EXPECT_NE(decode(bytes).error.find(foreign), std::string::npos) << decode(bytes).error;
  bytes = encode(net::End{1, std::nullopt});
  bytes[0] = 'X';
  EXPECT_EQ(decode(bytes).error, "not a Crumple packet");
  bytes = encode(net::End{1, std::nullopt});
  bytes[6] = 99;
  EXPECT_EQ(decode(bytes).error, "unknown message type 99");
  EXPECT_NE(decode(std::vector<uint8_t>(net::kMaxPacketBytes + 1, 0)).error.find("oversized"), std::string::npos);

  // A snapshot whose car count says 9 but carries 8 cars.
  bytes = encode(sampleSnapshot(8));
  bytes[11] = 9;
  EXPECT_FALSE(decode(bytes).ok());
  // A player's car beyond the grid.
  net::Snapshot three = sampleSnapshot(3);
  three.remoteCars = 1u << 3;
  EXPECT_NE(decode(encode(three)).error.find("remote car beyond the grid"), std::string::npos);
  // A gear that does not exist.
  net::Snapshot neutral = sampleSnapshot(1);
  neutral.cars[0].gear = 0;
  EXPECT_NE(decode(encode(neutral)).error.find("gear"), std::string::npos);
  // Compressed cars that inflate to other than the car count's size, or not at all.
  bytes = encode(sampleSnapshot(2));
  bytes[7 + 4 + 1 + 4] ^= 1;
  EXPECT_NE(decode(bytes).error.find("inflated size"), std::string::npos);
  bytes = encode(sampleSnapshot(2));
  bytes.back() ^= 0xff;
  EXPECT_NE(decode(bytes).error.find("corrupt compressed data in Snapshot"), std::string::npos);
  // Welcome giving a car beyond the grid.
  net::Welcome w;
  w.car = 3;
  w.cars = 2;
  EXPECT_FALSE(decode(encode(w)).ok());
}

TEST(Protocol, DamageWithNonFiniteOrNegativeCrushOrACorruptStreamIsRefused) {
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), -0.1, 1e6}) {
    physics::DamageState s = sampleDamage();
    s.zone(physics::Zone::Rear).depth[5] = bad;
    net::Damage d;
    d.cars.push_back({1, s});
    EXPECT_FALSE(decode(encode(d)).ok()) << "accepted a crush of " << bad;
  }
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), -0.1, 1.5}) {
    physics::DamageState s = sampleDamage();
    s.engineLoss = bad;
    net::Damage d;
    d.cars.push_back({1, s});
    EXPECT_FALSE(decode(encode(d)).ok()) << "accepted an engine loss of " << bad;
  }
  physics::DamageState bentTooFar = sampleDamage();
  bentTooFar.wheels[2].toe = 10.0;
  net::Damage bent;
  bent.cars.push_back({1, bentTooFar});
  EXPECT_FALSE(decode(encode(bent)).ok());
  physics::DamageState unknownPart = sampleDamage();
  unknownPart.detachedPartMask = 1u << physics::kPartKinds;
  net::Damage unknown;
  unknown.cars.push_back({1, unknownPart});
  EXPECT_EQ(decode(encode(unknown)).error, "unknown part bits in Damage");
  EXPECT_EQ(refusal([](physics::DamageState& s) { s.hangingPartMask = 1u << physics::kPartKinds; }), "unknown hanging part bits in Damage");
  EXPECT_EQ(refusal([](physics::DamageState& s) { s.hangingPartMask = s.detachedPartMask; }), "a part both hanging and off in Damage");
  EXPECT_EQ(refusal([](physics::DamageState& s) { s.brokenPanes = physics::paneBit(physics::Pane::RearWindow); }), "a broken pane not cracked in Damage");
  for (double bad : {std::numeric_limits<double>::quiet_NaN(), -0.1, 1e9})
    EXPECT_EQ(refusal([bad](physics::DamageState& s) { s.scrapedArea = bad; }), "scraped area out of range in Damage") << bad;
  net::Damage twice;
  twice.cars.push_back({1, sampleDamage()});
  twice.cars.push_back({1, sampleDamage()});
  EXPECT_FALSE(decode(encode(twice)).ok());
  net::Damage d;
  d.cars.push_back({1, sampleDamage()});
  std::vector<uint8_t> bytes = encode(d);
  bytes[bytes.size() - 5] ^= 0x5a;  // inside the deflate stream (its adler32 check catches it)
  EXPECT_EQ(decode(bytes).error, "corrupt compressed data in Damage");
}

TEST(Endpoint, ParsesHostAndPortAndNamesWhatIsWrong) {
  std::string error;
  const auto e = net::parseEndpoint("127.0.0.1:4000", error);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->host, "127.0.0.1");
  EXPECT_EQ(e->port, 4000);
  for (const char* bad : {"127.0.0.1", ":4000", "host:", "host:0", "host:65536", "host:12ab"}) {
    error.clear();
    EXPECT_FALSE(net::parseEndpoint(bad, error)) << bad;
    EXPECT_FALSE(error.empty());
  }
}

}  // namespace

namespace {

TEST(Protocol, AnEndCarriesTheDerbyWhole) {
  net::End end{900, game::DerbyResult{2, {0, 1}, 7.5, {}}};
  end.derby->cars.resize(3);
  end.derby->cars[0] = {true, 3.25, 41000.0, 3.25, 44.25};
  end.derby->cars[1] = {true, 7.5, 0.0, 7.5, 7.5};
  end.derby->cars[2] = {false, 0.0, 12500.5, 7.5, 20.0005};
  const net::End got = roundTrip(end);
  ASSERT_TRUE(got.derby);
  EXPECT_EQ(got.derby->winner, 2);
  EXPECT_EQ(got.derby->order, (std::vector<int>{0, 1}));
  EXPECT_EQ(got.derby->duration, 7.5);
  ASSERT_EQ(got.derby->cars.size(), 3u);
  EXPECT_TRUE(got.derby->cars[0].wrecked);
  EXPECT_EQ(got.derby->cars[0].damageDealt, 41000.0);
  EXPECT_EQ(got.derby->cars[2].score, 20.0005);
  EXPECT_FALSE(roundTrip(net::End{1, std::nullopt}).derby.has_value());
  // Truncated anywhere, or naming a car beyond the field: refused.
  const std::vector<uint8_t> bytes = net::encode(end);
  for (size_t n = 0; n < bytes.size(); ++n) EXPECT_FALSE(net::decode(std::span(bytes).first(n)).ok()) << n;
  end.derby->order = {0, 5};
  EXPECT_FALSE(net::decode(net::encode(end)).ok());
}

}  // namespace
