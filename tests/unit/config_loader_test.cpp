// The configuration file: defaults, the contract's keys, and refusals that name the key.
#include "vergence/build_paths.hpp"
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "vergence/config/config_loader.hpp"

using namespace vergence;
using nlohmann::json;

namespace {
std::string refusal(const json& document) {
  try {
    configFromJson(document);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST(Config, DefaultsAreTheSimulatedSeedRig) {
  const Config c = configFromJson(json::object());
  EXPECT_EQ(c.http.bind, "127.0.0.1");
  EXPECT_EQ(c.http.port, 8080);
  EXPECT_EQ(c.cameras.left, "sim");
  EXPECT_EQ(c.servos.device, "sim");
  EXPECT_EQ(c.control.mode, "geometric");
  EXPECT_EQ(c.servos.joint(Joint::Left).direction, -1);
  EXPECT_EQ(c.servos.joint(Joint::Right).direction, 1);
  EXPECT_EQ(c.servos.joint(Joint::Right).channel, 3);
  EXPECT_EQ(c.servos.on_exit, OnExit::Off);
  EXPECT_DOUBLE_EQ(c.servos.joint(Joint::Tilt).qus_per_degree, 44.8);
}

TEST(Config, TheContractsExampleLoads) {
  const json doc = json::parse(R"({
    "http":    { "bind": "127.0.0.1", "port": 8080 },
    "cameras": { "left": "sim", "right": "sim", "width": 640, "height": 480, "fps": 30, "hfov_deg": 75.0 },
    "servos":  { "device": "sim",
                 "joints": { "pan":   { "channel": 0, "neutral_qus": 5984, "min_qus": 3968, "max_qus": 8000, "qus_per_degree": 44.8, "direction": 1 },
                             "tilt":  { "channel": 1 },
                             "left":  { "channel": 2, "direction": -1 },
                             "right": { "channel": 3 } } },
    "rig":     { "baseline_mm": 100.0 },
    "control": { "mode": "geometric" }
  })");
  const Config c = configFromJson(doc);
  EXPECT_EQ(c.servos.joint(Joint::Pan).max_qus, 8000);
  EXPECT_EQ(c.rig.baseline_mm, 100.0);
}

TEST(Config, RefusalsNameTheKey) {
  EXPECT_EQ(refusal(json::parse(R"({"servos":{"joints":{"left":{"min_qus":9000}}}})")),
            "servos.joints.left.min_qus: 9000 is above max_qus 8000");
  EXPECT_EQ(refusal(json::parse(R"({"cameras":{"fov":70}})")), "cameras.fov: unknown key");
  EXPECT_EQ(refusal(json::parse(R"({"colour":1})")), "colour: unknown key");
  EXPECT_EQ(refusal(json::parse(R"({"control":{"mode":"fast"}})")),
            "control.mode: \"fast\" is not one of gradual, geometric, fuzzy, pursuit, manual");
  EXPECT_EQ(configFromJson(json::parse(R"({"control":{"mode":"fuzzy"}})")).control.mode, "fuzzy");
  EXPECT_EQ(configFromJson(json::parse(R"({"control":{"mode":"pursuit"}})")).control.mode, "pursuit");
  EXPECT_EQ(refusal(json::parse(R"({"http":{"port":70000}})")), "http.port: 70000 is outside 0..65535");
  EXPECT_EQ(refusal(json::parse(R"({"rig":{"baseline_mm":"wide"}})")), "rig.baseline_mm: \"wide\" is not a number");
  EXPECT_EQ(refusal(json::parse(R"({"servos":{"joints":{"pan":{"direction":0}}}})")),
            "servos.joints.pan.direction: 0 is neither 1 nor -1");
  EXPECT_EQ(refusal(json::parse(R"({"servos":{"joints":{"tilt":{"channel":0}}}})")),
            "servos.joints.tilt.channel: 0 is already the channel of pan");
  EXPECT_EQ(refusal(json::parse(R"({"servos":{"joints":{"tilt":{"neutral_qus":3000}}}})")),
            "servos.joints.tilt.neutral_qus: 3000 is outside min_qus..max_qus 3968..8000");
  EXPECT_EQ(refusal(json::parse(R"({"servos":{"on_exit":"explode"}})")),
            "servos.on_exit: \"explode\" is not one of off, neutral, hold");
  EXPECT_EQ(refusal(json::parse(R"({"servos":{"joints":{"pan":{"channel":7}}}})")),
            "servos.joints.pan.channel: 7 is not a channel of a Maestro with 6");
  EXPECT_EQ(refusal(json::parse(R"({"http":{"max_queued_connections":-1}})")),
            "http.max_queued_connections: -1 is outside 0..100000");
  EXPECT_EQ(refusal(json::parse(R"({"http":{"idle_timeout_s":0}})")), "http.idle_timeout_s: 0 is outside 1..3600");
}

TEST(Config, MixingSourcesIsCheckedBothWays) {
  EXPECT_NE(refusal(json::parse(R"({"servos":{"device":"/dev/ttyACM0"}})")).find("servos.device"),
            std::string::npos);
  EXPECT_NE(refusal(json::parse(R"({"cameras":{"left":"0"}})")).find("cameras.right"), std::string::npos);
  // Real cameras with simulated servos is a dry run, allowed.
  const Config c = configFromJson(json::parse(R"({"cameras":{"left":"0","right":"1"}})"));
  EXPECT_TRUE(c.simulatedServos());
  EXPECT_FALSE(c.simulatedCameras());
}

TEST(Config, CameraLatencyIsOneNumberOrOnePerEye) {
  Config c = configFromJson(json::parse(R"({"cameras":{"latency_ms":120}})"));
  EXPECT_EQ(c.cameras.left_latency_ms, 120.0);
  EXPECT_EQ(c.cameras.right_latency_ms, 120.0);
  c = configFromJson(json::parse(R"({"cameras":{"latency_ms":{"left":80,"right":null}}})"));
  EXPECT_EQ(c.cameras.left_latency_ms, 80.0);
  EXPECT_FALSE(c.cameras.right_latency_ms);
  EXPECT_FALSE(configFromJson(json::object()).cameras.left_latency_ms);
  // Echoed per eye, null when unknown, and read back the same.
  const json echoed = configToJson(c)["cameras"]["latency_ms"];
  EXPECT_EQ(echoed, json::parse(R"({"left":80.0,"right":null})"));
  EXPECT_EQ(configFromJson(configToJson(c)).cameras.left_latency_ms, 80.0);

  EXPECT_EQ(refusal(json::parse(R"({"cameras":{"latency_ms":-5}})")), "cameras.latency_ms: -5 is outside 0..10000");
  EXPECT_EQ(refusal(json::parse(R"({"cameras":{"latency_ms":"100ms"}})")),
            "cameras.latency_ms: \"100ms\" is not a number of milliseconds (or null)");
  EXPECT_EQ(refusal(json::parse(R"({"cameras":{"latency_ms":{"left":20000}}})")),
            "cameras.latency_ms.left: 20000 is outside 0..10000");
  EXPECT_EQ(refusal(json::parse(R"({"cameras":{"latency_ms":{"centre":10}}})")),
            "cameras.latency_ms.centre: unknown key");
}

TEST(Config, SimulatedCamerasHaveATrueLatencyAndAStampingMode) {
  const Config c = configFromJson(json::parse(R"({"sim":{"latency_ms":150,"timestamps":"arrival"}})"));
  EXPECT_EQ(c.sim.latency_ms, 150.0);
  EXPECT_FALSE(c.sim.stamp_exposure);
  EXPECT_TRUE(configFromJson(json::object()).sim.stamp_exposure);
  EXPECT_EQ(configToJson(c)["sim"]["timestamps"], "arrival");
  EXPECT_EQ(refusal(json::parse(R"({"sim":{"timestamps":"driver"}})")),
            "sim.timestamps: \"driver\" is not one of exposure, arrival");
}

TEST(Config, EffectiveConfigRoundTrips) {
  Config c = configFromJson(json::parse(R"({"rig":{"baseline_mm":250},"servos":{"on_exit":"neutral"},
      "sim":{"profile":"seed-like","noise_sigma":2,"target":{"motion":"figure_eight"}}})"));
  const Config again = configFromJson(configToJson(c));
  EXPECT_EQ(again.rig.baseline_mm, 250);
  EXPECT_EQ(again.servos.on_exit, OnExit::Neutral);
  EXPECT_EQ(again.sim.profile, "seed-like");
  EXPECT_EQ(again.sim.target.motion, SimMotion::FigureEight);
  EXPECT_EQ(configToJson(again), configToJson(c));
}

TEST(Config, ShippedConfigFilesLoad) {
  for (const char* name : {"default.json", "seed-100mm.json", "seed-250mm.json", "hardware.example.json"}) {
    const std::string path = std::string(VERGENCE_SOURCE_DIR) + "/config/" + name;
    EXPECT_NO_THROW(loadConfigFile(path)) << path;
  }
  const Config seed = loadConfigFile(std::string(VERGENCE_SOURCE_DIR) + "/config/seed-250mm.json");
  EXPECT_EQ(seed.rig.baseline_mm, 250);
  EXPECT_EQ(seed.servos.joint(Joint::Left).direction, -1);
  EXPECT_EQ(seed.servos.joint(Joint::Left).min_qus, 3968);
}

TEST(Config, UnreadableAndMalformedFilesAreRefused) {
  EXPECT_THROW(loadConfigFile("/nonexistent/vergence.json"), ConfigError);
  const std::string path = testing::TempDir() + "/bad.json";
  std::ofstream(path) << "{ \"http\": ";
  EXPECT_THROW(loadConfigFile(path), ConfigError);
}

// The access keys (CONTRACT.md "Access"): loaded, echoed with the token hidden, and refused
// naming the key without ever quoting a token.
TEST(Config, AccessKeysLoadAndTheTokenIsEchoedHidden) {
  const Config c = configFromJson(json::parse(R"({"http": {"token": "s3cret-t0ken", "protect_viewing": true,
      "allowed_hosts": ["head.example", "cam.example:8080"], "allowed_origins": ["https://proxy.example", "tool.example:9000"],
      "cors_origins": ["http://app.example:3000"], "rate_limit_per_s": 50, "rate_limit_burst": 10}})"));
  EXPECT_EQ(c.http.token, "s3cret-t0ken");
  EXPECT_TRUE(c.http.protect_viewing);
  EXPECT_EQ(c.http.allowed_origins.size(), 2u);
  const json echo = configToJson(c);
  EXPECT_EQ(echo["http"]["token"], "(set)");
  EXPECT_EQ(echo.dump().find("s3cret-t0ken"), std::string::npos);
  EXPECT_EQ(echo["http"]["rate_limit_per_s"], 50.0);
  EXPECT_EQ(configToJson(configFromJson(json::object()))["http"]["token"], "");
}

TEST(Config, AccessKeysAreRefusedByNameNeverQuotingTheToken) {
  const std::string spaced = refusal(json::parse(R"({"http": {"token": "two words"}})"));
  EXPECT_EQ(spaced.rfind("http.token: ", 0), 0u) << spaced;
  EXPECT_EQ(spaced.find("two words"), std::string::npos) << spaced;
  EXPECT_EQ(refusal(json::parse(R"({"http": {"token": 42}})")).rfind("http.token: ", 0), 0u);
  EXPECT_EQ(refusal(json::parse(R"j({"http": {"token": "(set)"}})j")).rfind("http.token: ", 0), 0u);
  EXPECT_EQ(refusal(json::parse(R"({"http": {"token": "a", "token_file": "f"}})")).rfind("http.token_file: ", 0), 0u);
  EXPECT_EQ(refusal(json::parse(R"({"http": {"generate_token": true}})")).rfind("http.generate_token: ", 0), 0u);
  EXPECT_EQ(refusal(json::parse(R"({"http": {"allowed_hosts": ["a b"]}})")).rfind("http.allowed_hosts: ", 0), 0u);
  EXPECT_EQ(refusal(json::parse(R"({"http": {"allowed_origins": ["http://a/b"]}})")).rfind("http.allowed_origins: ", 0), 0u);
  EXPECT_EQ(refusal(json::parse(R"({"http": {"cors_origins": [3]}})")).rfind("http.cors_origins: ", 0), 0u);
  EXPECT_EQ(refusal(json::parse(R"({"http": {"rate_limit_per_s": -1}})")).rfind("http.rate_limit_per_s: ", 0), 0u);
}

// A name as long as DNS allows loads; one of tens of kilobytes is refused by its length, before
// the pattern (whose recursion overflowed the stack on it: tests/fuzz/corpus/config).
TEST(Config, OverlongHostNamesAreRefusedNotMatched) {
  std::string longest_name;
  while (longest_name.size() + 4 <= 253) longest_name += "abc.";
  longest_name += "x";
  const Config c = configFromJson(json{{"http", {{"allowed_hosts", {longest_name}}}}});
  EXPECT_EQ(c.http.allowed_hosts, std::vector<std::string>{longest_name});
  std::string huge;
  for (int i = 0; i < 20000; ++i) huge += "a.";
  huge += "b";
  EXPECT_EQ(refusal(json{{"http", {{"allowed_hosts", {huge}}}}}).rfind("http.allowed_hosts: element 0 is over", 0), 0u);
  EXPECT_EQ(refusal(json{{"http", {{"cors_origins", {"http://" + huge}}}}}).rfind("http.cors_origins: ", 0), 0u);
}
