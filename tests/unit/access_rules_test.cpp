// The pure access rules: Host and Origin parsing and matching, JSON content types, Bearer
// tokens, the constant-time comparison, the rate limiter's arithmetic, token resolution and the
// loopback rule.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "vergence/api/access_rules.hpp"
#include "vergence/api/rate_limiter.hpp"
#include "vergence/config/access_token.hpp"
#include "vergence/config/config_loader.hpp"

namespace vergence::api::access {
namespace {

TEST(AccessHost, IpLiteralsPassWithOrWithoutPortAndIpv6InBrackets) {
  const auto names = allowedHostNames("", {});
  for (const char* host : {"127.0.0.1", "127.0.0.1:8080", "192.168.1.20:80", "[::1]", "[::1]:8080",
                           "[fe80::1]:9000", "10.0.0.7"}) {
    const auto parsed = parseAuthority(host);
    ASSERT_TRUE(parsed) << host;
    EXPECT_TRUE(parsed->ip_literal) << host;
    EXPECT_TRUE(hostAllowed(*parsed, names)) << host;
  }
  EXPECT_EQ(parseAuthority("[::1]:8080")->host, "::1");
  EXPECT_EQ(parseAuthority("[::1]:8080")->port, 8080);
}

TEST(AccessHost, NamesPassOnlyWhenTheyAreOurs) {
  const auto names = allowedHostNames("HeadBox.lab.example", {"head.example.org", "Cam.Example.:8080"});
  for (const char* host : {"localhost", "localhost:8080", "LOCALHOST.", "headbox.lab.example", "headbox:8080",
                           "headbox.local", "head.example.org:443", "app.localhost", "cam.example", "cam.example:1"}) {
    const auto parsed = parseAuthority(host);
    ASSERT_TRUE(parsed) << host;
    EXPECT_FALSE(parsed->ip_literal) << host;
    EXPECT_TRUE(hostAllowed(*parsed, names)) << host;
  }
  for (const char* host : {"evil.example", "evil.example:8080", "127.0.0.1.nip.io", "headbox.evil.example",
                           "localhost.evil.example", "2130706433"}) {
    const auto parsed = parseAuthority(host);
    ASSERT_TRUE(parsed) << host;
    EXPECT_FALSE(hostAllowed(*parsed, names)) << host;
  }
}

TEST(AccessHost, MalformedHostsDoNotParse) {
  for (const char* host : {"", "a b", "host:port", "host:99999", "[::1", "[::1]x", "[zz::]:80", "ex\xc3\xa9.com",
                           "a/b", "user@host"}) {
    EXPECT_FALSE(parseAuthority(host)) << host;
  }
}

TEST(AccessOrigin, SameOriginNeedsTheSameHostAndPort) {
  const auto host = *parseAuthority("127.0.0.1:8080");
  EXPECT_TRUE(sameOrigin(*parseOrigin("http://127.0.0.1:8080"), host));
  EXPECT_FALSE(sameOrigin(*parseOrigin("http://127.0.0.1:8081"), host));
  EXPECT_FALSE(sameOrigin(*parseOrigin("http://localhost:8080"), host));
  EXPECT_FALSE(sameOrigin(*parseOrigin("http://evil.example"), host));
  // A Host without a port is the scheme's default port.
  const auto bare = *parseAuthority("head.example");
  EXPECT_TRUE(sameOrigin(*parseOrigin("http://head.example"), bare));
  EXPECT_TRUE(sameOrigin(*parseOrigin("https://head.example"), bare));
  EXPECT_FALSE(sameOrigin(*parseOrigin("http://head.example:8080"), bare));
  EXPECT_TRUE(sameOrigin(*parseOrigin("http://[::1]:8080"), *parseAuthority("[::1]:8080")));
  EXPECT_TRUE(sameOrigin(*parseOrigin("HTTP://LocalHost:8080"), *parseAuthority("localhost:8080")));
}

TEST(AccessOrigin, NullAndGarbageAreForeignAndCanonicalFormsCompare) {
  for (const char* origin : {"null", "", "evil.example", "http://", "http://a/b", "file://", "http://u@h"}) {
    EXPECT_FALSE(parseOrigin(origin)) << origin;
  }
  EXPECT_EQ(canonicalOrigin(*parseOrigin("https://App.Example")), "https://app.example:443");
  EXPECT_EQ(canonicalOrigin(*parseOrigin("http://app.example:80/")), "http://app.example:80");
  EXPECT_EQ(canonicalOrigin(*parseOrigin("http://[::1]:9")), "http://[::1]:9");
}

TEST(AccessContentType, OnlyJsonWithOrWithoutParameters) {
  for (const char* type : {"application/json", "application/json; charset=utf-8", "Application/JSON;charset=UTF-8",
                           " application/json "}) {
    EXPECT_TRUE(isJsonContentType(type)) << type;
  }
  for (const char* type : {"text/plain", "text/plain;charset=UTF-8", "application/x-www-form-urlencoded",
                           "multipart/form-data; boundary=x", "application/jsonx", "application/merge-patch+json"}) {
    EXPECT_FALSE(isJsonContentType(type)) << type;
  }
}

TEST(AccessToken, BearerIsTakenOthersAreNot) {
  EXPECT_EQ(bearerToken("Bearer abc123"), "abc123");
  EXPECT_EQ(bearerToken("bearer   abc123 "), "abc123");
  EXPECT_FALSE(bearerToken("Basic dXNlcjpwYXNz"));
  EXPECT_FALSE(bearerToken("Bearer"));
  EXPECT_FALSE(bearerToken("Bearer "));
  EXPECT_FALSE(bearerToken("abc123"));
}

TEST(AccessToken, ConstantTimeEqualsIsEquality) {
  EXPECT_TRUE(constantTimeEquals("s3cret-token", "s3cret-token"));
  EXPECT_FALSE(constantTimeEquals("s3cret-token", "s3cret-tokem"));
  EXPECT_FALSE(constantTimeEquals("s3cret-token", "s3cret-toke"));
  EXPECT_FALSE(constantTimeEquals("s3cret-token", "s3cret-token-and-more"));
  EXPECT_FALSE(constantTimeEquals("", "x"));
  EXPECT_TRUE(constantTimeEquals("", ""));
  EXPECT_FALSE(constantTimeEquals(std::string("a\0b", 3), std::string("a\0c", 3)));
}

}  // namespace
}  // namespace vergence::api::access

namespace vergence::api {
namespace {

TEST(RateLimiter, BurstThenTheSteadyRateThenRefusedWithTheWait) {
  RateLimiter limiter(10, 5);
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(limiter.take("a", 100.0).allowed) << i;
  const auto refused = limiter.take("a", 100.0);
  EXPECT_FALSE(refused.allowed);
  EXPECT_NEAR(refused.retry_after_s, 0.1, 1e-9);
  EXPECT_TRUE(limiter.take("b", 100.0).allowed) << "another client has its own bucket";
  EXPECT_TRUE(limiter.take("a", 100.1).allowed) << "a tenth of a second later, one more";
  EXPECT_FALSE(limiter.take("a", 100.1).allowed);
  EXPECT_TRUE(limiter.take("a", 101.0).allowed);
  // A long pause refills to the burst, not beyond.
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(limiter.take("a", 1000.0).allowed) << i;
  EXPECT_FALSE(limiter.take("a", 1000.0).allowed);
}

TEST(RateLimiter, ZeroIsOffAndManyClientsStayBounded) {
  RateLimiter off(0, 10);
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(off.take("a", 0).allowed);
  RateLimiter limiter(1, 1);
  for (std::size_t i = 0; i < RateLimiter::kMaxClients + 10; ++i) limiter.take("client" + std::to_string(i), 0);
  // Beyond the bound the newcomers share one bucket; the first client keeps its own.
  EXPECT_FALSE(limiter.take("client0", 0).allowed);
  EXPECT_TRUE(limiter.take("client0", 1.0).allowed);
}

}  // namespace
}  // namespace vergence::api

namespace vergence {
namespace {

class TokenFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("vergence-token-" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(TokenFiles, TheEnvironmentOverridesTheConfigAndTheFile) {
  Config config;
  config.http.token = "from-config";
  EXPECT_EQ(resolveAccessToken(config, "from-env", true).kind, TokenOrigin::Kind::Environment);
  EXPECT_EQ(config.http.token, "from-env");
  Config empty_env;
  empty_env.http.token = "from-config";
  EXPECT_EQ(resolveAccessToken(empty_env, "", true).kind, TokenOrigin::Kind::Config);
  EXPECT_EQ(empty_env.http.token, "from-config");
  Config bad;
  try {
    resolveAccessToken(bad, "two words", true);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("VERGENCE_TOKEN"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).find("two words"), std::string::npos) << "the value is never quoted";
  }
}

TEST_F(TokenFiles, TheFilesFirstLineIsTheToken) {
  const auto path = dir_ / "token";
  std::ofstream(path) << "  file-token-123\r\nsecond line\n";
  Config http;
  http.http.token_file = path.string();
  EXPECT_EQ(resolveAccessToken(http, nullptr, true).kind, TokenOrigin::Kind::File);
  EXPECT_EQ(http.http.token, "file-token-123");
  std::ofstream(path) << "\nlater\n";
  Config blank;
  blank.http.token_file = path.string();
  EXPECT_THROW(resolveAccessToken(blank, nullptr, true), ConfigError);
  Config missing;
  missing.http.token_file = (dir_ / "absent").string();
  try {
    resolveAccessToken(missing, nullptr, true);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("http.token_file: ", 0), 0u) << e.what();
  }
}

TEST_F(TokenFiles, AMissingFileIsGeneratedOnceWithMode0600) {
  const auto path = dir_ / "state" / "token";
  Config http;
  http.http.token_file = path.string();
  http.http.generate_token = true;
  Config checking = http;
  EXPECT_EQ(resolveAccessToken(checking, nullptr, false).kind, TokenOrigin::Kind::Generated);
  EXPECT_FALSE(std::filesystem::exists(path)) << "--check-config writes nothing";
  EXPECT_EQ(resolveAccessToken(http, nullptr, true).kind, TokenOrigin::Kind::Generated);
  EXPECT_EQ(http.http.token.size(), 48u);
  EXPECT_TRUE(isValidToken(http.http.token));
  struct stat info {};
  ASSERT_EQ(::stat(path.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  Config again;
  again.http.token_file = path.string();
  again.http.generate_token = true;
  EXPECT_EQ(resolveAccessToken(again, nullptr, true).kind, TokenOrigin::Kind::File) << "the next start reads it";
  EXPECT_EQ(again.http.token, http.http.token);
  EXPECT_NE(generateToken(), generateToken());
}

TEST_F(TokenFiles, ARelativeTokenFileLivesUnderTheStateFolder) {
  Config config;
  config.state.dir = (dir_ / "state").string();
  config.http.token_file = "token";
  config.http.generate_token = true;
  EXPECT_EQ(tokenFilePath(config), (dir_ / "state" / "token").string());
  const TokenOrigin origin = resolveAccessToken(config, nullptr, true);
  EXPECT_EQ(origin.file, (dir_ / "state" / "token").string());
  EXPECT_TRUE(std::filesystem::exists(dir_ / "state" / "token"));
  config.http.token_file = "/etc/vergence/token";
  EXPECT_EQ(tokenFilePath(config), "/etc/vergence/token");
}

TEST(LoopbackRule, OnlyLoopbackBindsStartWithoutAToken) {
  for (const char* bind : {"127.0.0.1", "127.1.2.3", "::1", "[::1]", "localhost", "::ffff:127.0.0.1"}) {
    EXPECT_TRUE(isLoopbackBind(bind)) << bind;
  }
  for (const char* bind : {"0.0.0.0", "::", "192.168.1.20", "10.0.0.1", "head.example", "128.0.0.1", ""}) {
    EXPECT_FALSE(isLoopbackBind(bind)) << bind;
  }
  HttpConfig http;
  http.bind = "0.0.0.0";
  try {
    requireTokenForNonLoopback(http, false);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("http.token: ", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(requireTokenForNonLoopback(http, true));
  http.token = "t0ken";
  EXPECT_NO_THROW(requireTokenForNonLoopback(http, false));
  HttpConfig generated;
  generated.bind = "0.0.0.0";
  generated.token_file = "/var/lib/vergence/token";
  generated.generate_token = true;
  EXPECT_NO_THROW(requireTokenForNonLoopback(generated, false));
}

}  // namespace
}  // namespace vergence
