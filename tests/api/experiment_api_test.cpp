// /api/experiments: a short depth experiment run by the server beside its live loop (the loop
// keeps its own thread; the experiment only watches), 409 while one runs, its progress, results
// and figures; bad options answer 400 naming them; DELETE stops one; on hardware it prompts
// the operator before each placement and waits for Next.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "api/api_fixture.hpp"
#include "api/test_rigs.hpp"

namespace vergence::testing {
namespace {

using nlohmann::json;

// Polls the experiment until `done` holds (bounded: 120 s of 100 ms polls).
json waitForExperiment(int port, const std::string& id,
                       const std::function<bool(const json&)>& done) {
  json last;
  for (int i = 0; i < 1200; ++i) {
    const JsonReply reply = request(port, "GET", "/api/experiments/" + id);
    EXPECT_EQ(reply.status, 200);
    last = reply.body;
    if (done(last)) return last;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ADD_FAILURE() << "experiment " << id << " never got there: " << last.dump();
  return last;
}

const json kShort = {{"mode", "geometric"}, {"samples", 1}, {"distances_cm", {40, 80}}};

class ExperimentApi : public SharedServerTest {};

TEST_F(ExperimentApi, BadOptionsAnswer400NamingThem) {
  const auto post = [](const json& body) {
    return request(port(), "POST", "/api/experiments", body);
  };
  JsonReply r = post({{"colour", "red"}});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body["detail"].get<std::string>().find("colour"), std::string::npos);
  r = post({{"samples", 0}});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body["detail"].get<std::string>().find("samples"), std::string::npos);
  r = post({{"mode", "manual"}});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body["detail"].get<std::string>().find("not an automatic mode"), std::string::npos);
  r = post({{"distances_cm", {2}}});
  EXPECT_EQ(r.status, 400);
  EXPECT_NE(r.body["detail"].get<std::string>().find("distances_cm"), std::string::npos);
  r = request(port(), "POST", "/api/experiments", std::optional<std::string>("not json"));
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(request(port(), "GET", "/api/experiments/999").status, 404);
  EXPECT_EQ(request(port(), "DELETE", "/api/experiments/999").status, 404);
  EXPECT_EQ(request(port(), "GET", "/api/experiments").body["running"], nullptr);
}

TEST_F(ExperimentApi, RunsBesideTheLiveLoopWithProgressResultsAndFigures) {
  ASSERT_EQ(request(port(), "PUT", "/api/mode", json{{"mode", "gradual"}}).status, 200);
  const std::uint64_t frame_before = request(port(), "GET", "/api/status").body["frame"];
  const JsonReply started = request(port(), "POST", "/api/experiments", kShort);
  ASSERT_EQ(started.status, 201) << started.raw;
  const std::string id = started.body["id"];
  EXPECT_EQ(started.body["state"], "running");
  EXPECT_EQ(started.body["progress"]["trials_total"], 2);
  EXPECT_EQ(started.body["prompt"], nullptr);  // the simulated rig places the target itself
  EXPECT_EQ(request(port(), "POST", "/api/experiments", kShort).status, 409);
  EXPECT_EQ(request(port(), "GET", "/api/experiments").body["running"], id);
  EXPECT_EQ(request(port(), "POST", "/api/experiments/" + id + "/next").status, 409);

  const json done =
      waitForExperiment(port(), id, [](const json& e) { return e["state"] != "running"; });
  ASSERT_EQ(done["state"], "done") << done["error"];
  ASSERT_EQ(done["trials"].size(), 2u);
  for (const json& t : done["trials"]) {
    const double truth = t["true_mm"];
    ASSERT_TRUE(t["result"]["depth_mm"].is_number()) << t.dump();
    EXPECT_NEAR(t["result"]["depth_mm"].get<double>(), truth, 0.03 * truth);
    EXPECT_GE(t["result"]["fixations"].get<int>(), 1);  // geometric: read after its fixation
  }
  EXPECT_EQ(done["progress"]["fraction"], 1.0);
  EXPECT_EQ(done["summary"]["failures"], 0);
  EXPECT_TRUE(done["summary"]["seed_equation_5_1_cm"].is_number());
  EXPECT_NE(done["table"].get<std::string>().find("equation 5.1: ours"), std::string::npos);
  // The loop ran on its own all along, and has its mode back.
  const json status = request(port(), "GET", "/api/status").body;
  EXPECT_GT(status["frame"].get<std::uint64_t>(), frame_before);
  EXPECT_EQ(status["mode"], "gradual");

  const JsonReply svg = request(port(), "GET", done["figures"]["figure_4_2"].get<std::string>());
  EXPECT_EQ(svg.status, 200);
  EXPECT_EQ(svg.headers.find("Content-Type")->second, "image/svg+xml");
  EXPECT_EQ(svg.raw.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.raw.find("<circle"), std::string::npos);
  EXPECT_EQ(request(port(), "GET", "/api/experiments/" + id + "/figure_5_1.svg").status, 200);
  EXPECT_EQ(request(port(), "GET", "/api/experiments/" + id + "/figure_9.svg").status, 404);

  const JsonReply listed = request(port(), "GET", "/api/experiments");
  ASSERT_FALSE(listed.body["experiments"].empty());
  EXPECT_EQ(listed.body["experiments"].back()["id"], id);
  EXPECT_EQ(listed.body["running"], nullptr);
  const JsonReply forgotten = request(port(), "DELETE", "/api/experiments/" + id);
  EXPECT_EQ(forgotten.status, 200);
  EXPECT_EQ(forgotten.body["state"], "deleted");
  EXPECT_EQ(request(port(), "GET", "/api/experiments/" + id).status, 404);
}

TEST_F(ExperimentApi, DeleteStopsARunningOne) {
  const JsonReply started = request(port(), "POST", "/api/experiments", json{{"samples", 5}});
  ASSERT_EQ(started.status, 201);
  const std::string id = started.body["id"];
  const JsonReply stopped = request(port(), "DELETE", "/api/experiments/" + id);
  EXPECT_EQ(stopped.status, 200);
  EXPECT_EQ(stopped.body["state"], "stopped");
  EXPECT_EQ(stopped.body["error"], "stopped");
  EXPECT_EQ(request(port(), "GET", "/api/experiments").body["running"], nullptr);
  // A new one may start at once.
  const JsonReply again = request(port(), "POST", "/api/experiments", kShort);
  EXPECT_EQ(again.status, 201);
  EXPECT_EQ(
      request(port(), "DELETE", "/api/experiments/" + again.body["id"].get<std::string>()).status,
      200);
}

TEST(ExperimentApiHardware, PromptsTheOperatorBeforeEachPlacementAndWaitsForNext) {
  Config config = apiTestConfig();
  auto rig = std::make_unique<HardwareLookingRig>(config);
  rig::SimulationControl& hand = rig->hiddenSimulation();
  auto app = startApp(config, std::move(rig));
  const JsonReply started = request(app->port(), "POST", "/api/experiments",
                                    json{{"samples", 1}, {"distances_cm", {50}}});
  ASSERT_EQ(started.status, 201);
  const std::string id = started.body["id"];
  const json asked =
      waitForExperiment(app->port(), id, [](const json& e) { return e["prompt"].is_string(); });
  EXPECT_EQ(asked["prompt"], "put the face 50 cm straight ahead, then press Next");
  EXPECT_EQ(asked["progress"]["phase"], "waiting for the operator");
  // Nothing moves until the operator says so: the prompt stays.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_EQ(request(app->port(), "GET", "/api/experiments/" + id).body["prompt"], asked["prompt"]);
  hand.placeTarget({0, 0, 500});
  ASSERT_EQ(request(app->port(), "POST", "/api/experiments/" + id + "/next").status, 200);
  const json done =
      waitForExperiment(app->port(), id, [](const json& e) { return e["state"] != "running"; });
  ASSERT_EQ(done["state"], "done") << done["error"];
  ASSERT_EQ(done["trials"].size(), 1u);
  EXPECT_NEAR(done["trials"][0]["result"]["depth_mm"].get<double>(), 500, 15);
  EXPECT_EQ(request(app->port(), "POST", "/api/experiments/" + id + "/next").status, 409);
}

}  // namespace
}  // namespace vergence::testing
