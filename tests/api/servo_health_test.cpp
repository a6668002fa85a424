// What the servo side reports through the API on the simulated rig in real time: the Maestro's
// Get Errors bits and a channel limit stored in the Maestro narrower than the configuration
// (both in /api/status and, named, in /api/health), the watchdog when the loop hangs (health
// down, status says so, and both recover), and the loop's bounded command queue (503 JSON).
#include <gtest/gtest.h>

#include "api/api_fixture.hpp"
#include "component/faulty_rigs.hpp"
#include "vergence/maestro/error_bits.hpp"

namespace vergence::testing {
namespace {

bool anyReasonContains(const nlohmann::json& health, const std::string& text) {
  for (const auto& reason : health["reasons"]) {
    if (reason.get<std::string>().find(text) != std::string::npos) return true;
  }
  return false;
}

// Polls /api/health (bounded) until `predicate` holds; the last answer in `last`.
bool waitForHealth(int port, const std::function<bool(const JsonReply&)>& predicate,
                   JsonReply& last, const std::function<void()>& each = {}) {
  for (int i = 0; i < 300; ++i) {
    if (each) each();
    last = request(port, "GET", "/api/health");
    if (predicate(last)) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(ServoHealth, ErrorBitsAndAStoredLimitAreNamedInStatusAndHealth) {
  Config config = apiTestConfig();
  config.sim.target.position_mm = {0, 0, 250};
  config.sim.maestro_limits[static_cast<int>(Joint::Left)] = {5700, 8000};
  auto app = startApp(config);
  auto& maestro = dynamic_cast<sim::SimulatedRig&>(app->rig()).simulatedServos().maestro();
  const std::uint16_t bits = maestro::errorMask(maestro::ErrorBit::SerialOverrun);
  JsonReply health;
  // The fault goes on (each Get Errors clears the bits, so they are raised again and again).
  ASSERT_TRUE(waitForHealth(
      app->port(),
      [](const JsonReply& h) {
        return anyReasonContains(h.body, "serial_overrun") &&
               anyReasonContains(h.body, "the Maestro clamps left (channel 2) at 5700 qus");
      },
      health, [&] { maestro.raiseErrors(bits); }))
      << health.raw;
  EXPECT_EQ(health.status, 200);
  EXPECT_EQ(health.body["state"], "degraded");
  EXPECT_EQ(health.body["checks"]["servos"]["state"], "degraded");
  EXPECT_TRUE(anyReasonContains(health.body, "servos.joints.left.min_qus is 3968")) << health.raw;

  const JsonReply status = request(app->port(), "GET", "/api/status");
  ASSERT_EQ(status.status, 200);
  const auto& servo = status.body["servo_controller"];
  EXPECT_EQ(servo["errors_seen_bits"], bits);
  ASSERT_EQ(servo["stored_limits"].size(), 1u) << status.raw;
  EXPECT_EQ(servo["stored_limits"][0]["joint"], "left");
  EXPECT_EQ(servo["stored_limits"][0]["channel"], 2);
  EXPECT_EQ(servo["stored_limits"][0]["side"], "min");
  EXPECT_EQ(servo["stored_limits"][0]["limit_qus"], 5700);
  EXPECT_EQ(status.body["servos"]["left"]["position_qus"], 5700);
}

TEST(ServoHealth, AHungLoopIsDownHoldsTheHeadFillsTheQueueAndRecovers) {
  auto owned = std::make_unique<FaultySimRig>(apiTestConfig());
  FaultySimRig& rig = *owned;
  auto app = startApp(apiTestConfig(), std::move(owned));
  struct Release {
    FaultySimRig& rig;
    ~Release() { rig.faults().release(); }  // before the app stops: its loop must not hang
  } release{rig};
  // A cycle slower than 0.5 s trips the watchdog too (a shared machine under load): count from
  // here.
  const auto trips_before =
      request(app->port(), "GET", "/api/status").body["watchdog"]["trips"].get<int>();
  rig.faults().blockAfter(0);
  ASSERT_TRUE(rig.faults().waitBlocked());

  JsonReply health;
  ASSERT_TRUE(waitForHealth(
      app->port(), [](const JsonReply& h) { return h.status == 503; }, health))
      << health.raw;
  EXPECT_EQ(health.body["state"], "down");
  EXPECT_TRUE(anyReasonContains(health.body, "watchdog limit 0.5 s")) << health.raw;
  const JsonReply status = request(app->port(), "GET", "/api/status");
  EXPECT_TRUE(status.body["watchdog"]["tripped"].get<bool>()) << status.raw;
  EXPECT_GE(status.body["watchdog"]["loop_silent_s"].get<double>(), 0.5);

  // Nothing drains the queue now: it takes 64 commands, then answers 503 JSON.
  for (int i = 0; i < 64; ++i)
    ASSERT_EQ(request(app->port(), "POST", "/api/recenter").status, 200) << i;
  const JsonReply full = request(app->port(), "POST", "/api/recenter");
  EXPECT_EQ(full.status, 503);
  EXPECT_EQ(full.body["error"], "control loop busy") << full.raw;

  rig.faults().release();
  ASSERT_TRUE(waitForHealth(
      app->port(),
      [](const JsonReply& h) { return h.status == 200 && !anyReasonContains(h.body, "watchdog"); },
      health))
      << health.raw;
  const JsonReply after = request(app->port(), "GET", "/api/status");
  EXPECT_FALSE(after.body["watchdog"]["tripped"].get<bool>());
  EXPECT_GT(after.body["watchdog"]["trips"].get<int>(), trips_before);
  EXPECT_EQ(request(app->port(), "POST", "/api/recenter").status, 200);  // drained again
}

}  // namespace
}  // namespace vergence::testing
