// The vehicle's settings structs: their defaults are valid, each validate() names the field that
// makes no sense, a car with a bad part is refused, and the steering limit follows its settings.
#include "crumple/physics/vehicle_settings.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace crumple::physics {
namespace {

// The message of the invalid_argument that validate throws, or "" when it accepts.
template <typename Settings>
std::string refusal(const Settings& settings) {
  try {
    validate(settings);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleSettings, DefaultsAreValid) {
  EXPECT_EQ(refusal(EngineSettings{}), "");
  EXPECT_EQ(refusal(GearboxSettings{}), "");
  EXPECT_EQ(refusal(BrakeSettings{}), "");
  EXPECT_EQ(refusal(TyreSettings{}), "");
  EXPECT_EQ(refusal(SuspensionSettings{}), "");
  EXPECT_EQ(refusal(SteeringSettings{}), "");
  EXPECT_EQ(refusal(VehicleSettings{}), "");
}

TEST(VehicleSettings, EachValidateNamesItsBadField) {
  EngineSettings engine;
  engine.torqueCurve = {{3000, 300}, {2000, 250}};
  EXPECT_NE(refusal(engine).find("engine.torqueCurve rpm must increase"), std::string::npos) << refusal(engine);
  engine = {};
  engine.idleRpm = 0.0;
  EXPECT_NE(refusal(engine).find("engine.idleRpm"), std::string::npos) << refusal(engine);

  GearboxSettings gearbox;
  gearbox.shiftUpRpm = gearbox.shiftDownRpm;
  EXPECT_NE(refusal(gearbox).find("gearbox.shiftUpRpm"), std::string::npos) << refusal(gearbox);
  gearbox = {};
  gearbox.ratios = {3.0, -1.0};
  EXPECT_NE(refusal(gearbox).find("gearbox.ratios"), std::string::npos) << refusal(gearbox);

  BrakeSettings brakes;
  brakes.handbrakeTorque = -1.0;
  EXPECT_NE(refusal(brakes).find("brakes.handbrakeTorque"), std::string::npos) << refusal(brakes);

  TyreSettings tyres;
  tyres.stiffness = 0.0;
  EXPECT_NE(refusal(tyres).find("tyres.stiffness"), std::string::npos) << refusal(tyres);
  tyres = {};
  tyres.rollingResistanceTorque = std::nan("");
  EXPECT_NE(refusal(tyres).find("tyres.rollingResistanceTorque"), std::string::npos) << refusal(tyres);

  SuspensionSettings suspension;
  suspension.antiRollStiffness = -5.0;
  EXPECT_NE(refusal(suspension).find("suspension.antiRollStiffness"), std::string::npos) << refusal(suspension);

  SteeringSettings steering;
  steering.rate = 0.0;
  EXPECT_NE(refusal(steering).find("steering.rate"), std::string::npos) << refusal(steering);
}

TEST(VehicleSettings, ACarWithABadPartIsRefused) {
  VehicleSettings car;
  car.suspension.stiffness = 0.0;
  EXPECT_NE(refusal(car).find("suspension.stiffness"), std::string::npos) << refusal(car);
  car = {};
  car.gearbox.finalDrive = std::nan("");
  EXPECT_NE(refusal(car).find("gearbox.finalDrive"), std::string::npos) << refusal(car);
  car = {};
  car.aeroDrag = -0.1;
  EXPECT_NE(refusal(car).find("aeroDrag"), std::string::npos) << refusal(car);
}

TEST(VehicleSettings, SteerLimitShrinksLinearlyToItsHighSpeedValue) {
  VehicleSettings car;
  car.steering.maxAngle = 0.6;
  car.steering.angleAtSpeed = 0.1;
  car.steering.highSpeed = 40.0;
  EXPECT_DOUBLE_EQ(steerLimit(car, 0.0), 0.6);
  EXPECT_DOUBLE_EQ(steerLimit(car, 20.0), 0.35);
  EXPECT_DOUBLE_EQ(steerLimit(car, -20.0), 0.35);  // reversing limits as driving forward
  EXPECT_DOUBLE_EQ(steerLimit(car, 40.0), 0.1);
  EXPECT_DOUBLE_EQ(steerLimit(car, 90.0), 0.1);
}

}  // namespace
}  // namespace crumple::physics
