// The plant's sensor-side outputs: a gyro sees body rates, an accelerometer the specific force,
// which for thrust along body z with no drag is [0 0 U4] in body axes at any attitude.
#include <gtest/gtest.h>

#include <cmath>

#include "qc/core/params.hpp"
#include "qc/sim/plant.hpp"

TEST(Plant, SpecificForceIsThrustAlongBodyZ) {
  qc::sim::Plant plant(qc::luukkonen_airframe<double>(), qc::sim::ActuatorMode::Ideal);
  plant.mutable_state().euler = {0.3, -0.2, 1.0};
  plant.set_command({0, 0, 0, 12.0}, {0, 0, 0, 0});
  plant.step(0.0, 1e-4, [](double) { return qc::sim::Disturbance{}; });
  plant.mutable_state().euler = {0.3, -0.2, 1.0};  // the force was taken at the step's start
  const auto f = plant.specific_force();
  EXPECT_NEAR(f[0], 0.0, 1e-9);
  EXPECT_NEAR(f[1], 0.0, 1e-9);
  EXPECT_NEAR(f[2], 12.0, 1e-9);
}

TEST(Plant, BodyRatesOfAPureYawRate) {
  qc::sim::Plant plant(qc::luukkonen_airframe<double>(), qc::sim::ActuatorMode::Ideal);
  plant.mutable_state().euler = {0.0, 0.4, 0.0};
  plant.mutable_state().rate = {0.0, 0.0, 2.0};
  const auto pqr = plant.body_rates();
  EXPECT_NEAR(pqr[0], -std::sin(0.4) * 2.0, 1e-12);
  EXPECT_NEAR(pqr[1], 0.0, 1e-12);
  EXPECT_NEAR(pqr[2], std::cos(0.4) * 2.0, 1e-12);
}
