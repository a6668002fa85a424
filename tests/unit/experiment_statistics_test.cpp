// The experiment's statistics on the seed's own tables as fixtures: its printed means and
// standard deviations, its figure 5.1 (equation 5.1) and its relative errors; the
// pre-position rule, the distance list and the quantisation floor.
#include <gtest/gtest.h>

#include <cmath>

#include "vergence/experiment/protocol.hpp"
#include "vergence/experiment/quantisation_floor.hpp"
#include "vergence/experiment/seed_results.hpp"
#include "vergence/experiment/statistics.hpp"

namespace vergence::experiment {
namespace {

double roundTo(double value, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(value * scale) / scale;
}

std::vector<DistanceReadings> readingsOf(const SeedTable& table) {
  std::vector<DistanceReadings> out;
  for (const SeedRow& row : table.rows)
    out.push_back({row.distance_cm, {row.samples_cm.begin(), row.samples_cm.end()}});
  return out;
}

TEST(ExperimentStatistics, ReproducesEveryMeanAndStdTheSeedPrinted) {
  ASSERT_EQ(seedTables().size(), 4u);
  for (const SeedTable& table : seedTables()) {
    for (const SeedRow& row : table.rows) {
      const SampleStats s = sampleStats({row.samples_cm.begin(), row.samples_cm.end()});
      EXPECT_EQ(s.n, 5u);
      // Printed to one decimal; the sample (n - 1) deviation is the one that matches them all.
      EXPECT_DOUBLE_EQ(roundTo(s.mean, 1), row.printed_mean_cm)
          << table.table << " " << row.distance_cm;
      EXPECT_DOUBLE_EQ(roundTo(s.std, 1), row.printed_std_cm)
          << table.table << " " << row.distance_cm;
    }
  }
}

TEST(ExperimentStatistics, PopulationStdWouldNotMatchTheSeed) {
  // Table 4.1 at 90 cm: sample std 12.546 (printed 12.5); the population std would be 11.2.
  const auto table = seedTableFor("gradual", 100);
  ASSERT_TRUE(table);
  const SeedRow& row = table->rows[11];
  ASSERT_EQ(row.distance_cm, 90);
  const SampleStats s = sampleStats({row.samples_cm.begin(), row.samples_cm.end()});
  EXPECT_NEAR(s.std, 12.546, 0.001);
  EXPECT_NEAR(s.std * std::sqrt(4.0 / 5.0), 11.221, 0.001);
}

TEST(ExperimentStatistics, Equation51FromTheSeedsSamplesGivesItsFigure51) {
  const struct {
    const char* mode;
    double baseline;
    double unrounded;  // computed from the five samples
    double figure;     // its figure 5.1
  } expected[] = {{"geometric", 100, 2.9968, 3.00},
                  {"geometric", 250, 1.4958, 1.50},
                  {"gradual", 100, 10.4472, 10.45},
                  {"gradual", 250, 1.0406, 1.04}};
  for (const auto& e : expected) {
    const auto table = seedTableFor(e.mode, e.baseline);
    ASSERT_TRUE(table) << e.mode << " " << e.baseline;
    const double eq51 = equation51(readingsOf(*table));
    EXPECT_NEAR(eq51, e.unrounded, 5e-5) << e.mode << " " << e.baseline;
    EXPECT_DOUBLE_EQ(roundTo(eq51, 2), e.figure) << e.mode << " " << e.baseline;
    EXPECT_DOUBLE_EQ(table->figure_5_1_cm, e.figure);
  }
}

TEST(ExperimentStatistics, Equation51FromThePrintedMeansDiffersByTheirRounding) {
  // The seed computed equation 5.1 from unrounded means: from its one-decimal column the
  // figures would be 10.43, 1.03, 2.99 and 1.49 (each off by less than 0.05 cm, the rounding).
  const struct {
    const char* mode;
    double baseline;
    double from_printed;
  } expected[] = {{"gradual", 100, 10.4333},
                  {"gradual", 250, 1.0278},
                  {"geometric", 100, 2.9889},
                  {"geometric", 250, 1.4944}};
  for (const auto& e : expected) {
    const auto table = seedTableFor(e.mode, e.baseline);
    std::vector<DistanceReadings> printed;
    for (const SeedRow& row : table->rows)
      printed.push_back({row.distance_cm, {row.printed_mean_cm}});
    const double from_printed = equation51(printed);
    EXPECT_NEAR(from_printed, e.from_printed, 5e-5);
    EXPECT_LT(std::abs(from_printed - equation51(readingsOf(*table))), 0.05);
    EXPECT_NE(roundTo(from_printed, 2), table->figure_5_1_cm);
  }
}

TEST(ExperimentStatistics, MeanRelativeErrorsAreTheIssuesSeedFigures) {
  // Issue 9's table: 6.9 % and 3.5 % geometric, 11.3 % and 2.8 % gradual.
  EXPECT_NEAR(100 * meanRelativeError(readingsOf(*seedTableFor("geometric", 100))), 6.86, 0.005);
  EXPECT_NEAR(100 * meanRelativeError(readingsOf(*seedTableFor("geometric", 250))), 3.53, 0.005);
  EXPECT_NEAR(100 * meanRelativeError(readingsOf(*seedTableFor("gradual", 100))), 11.28, 0.005);
  EXPECT_NEAR(100 * meanRelativeError(readingsOf(*seedTableFor("gradual", 250))), 2.78, 0.005);
}

TEST(ExperimentStatistics, ADistanceWithoutReadingsCountsAsWhollyWrong) {
  EXPECT_DOUBLE_EQ(equation51({{100, {101, 99}}, {200, {}}}), (0 + 200) / 2.0);
  EXPECT_DOUBLE_EQ(meanRelativeError({{100, {110}}, {200, {}}}), 0.1);
  EXPECT_EQ(sampleStats({5}).std, 0);
  EXPECT_EQ(sampleStats({}).n, 0u);
}

TEST(ExperimentProtocol, TheSeedsEighteenDistances) {
  const auto d = seedDistancesMm();
  ASSERT_EQ(d.size(), 18u);
  EXPECT_EQ(d.front(), 150);
  EXPECT_EQ(d[7], 500);
  EXPECT_EQ(d[8], 600);
  EXPECT_EQ(d.back(), 1500);
  for (std::size_t i = 0; i < d.size(); ++i)
    EXPECT_EQ(d[i], seedTables()[0].rows[i].distance_cm * 10);
}

TEST(ExperimentProtocol, PrePositionIsTheReversedListOrItsFarEndWhenCloserThan30cm) {
  const auto d = seedDistancesMm();
  EXPECT_EQ(prePositionMm(d, 0), 1500.0);   // 15 cm from 150 cm
  EXPECT_EQ(prePositionMm(d, 8), 700.0);    // 60 cm from 70 cm
  EXPECT_EQ(prePositionMm(d, 9), 600.0);    // 70 cm from 60 cm
  EXPECT_EQ(prePositionMm(d, 14), 300.0);   // 120 cm from 30 cm: not closer than 30 cm
  EXPECT_EQ(prePositionMm(d, 15), 1500.0);  // 130 cm: 25 cm would be closer, so 150 cm
  EXPECT_EQ(prePositionMm(d, 16), 1500.0);  // 140 cm: 20 cm likewise
  // 150 cm: the far end is the test distance itself; reached from the sample before.
  EXPECT_EQ(prePositionMm(d, 17), std::nullopt);
  EXPECT_EQ(prePositionMm({400, 800, 1200}, 1), std::nullopt);  // the middle of an odd list
  EXPECT_EQ(prePositionMm({250, 400}, 0), 400.0);
  EXPECT_EQ(prePositionMm({250, 400}, 1), std::nullopt);  // 25 cm is too close; 40 cm is the test
  EXPECT_EQ(prePositionMm(d, 18), std::nullopt);
}

TEST(ExperimentProtocol, DistanceListsParseAndAreChecked) {
  EXPECT_EQ(parseDistancesCm("15, 22.5,110"), (std::vector<double>{150, 225, 1100}));
  EXPECT_EQ(parseDistancesCm("seed"), seedDistancesMm());
  EXPECT_THROW(parseDistancesCm("15,abc"), std::invalid_argument);
  EXPECT_THROW(parseDistancesCm("15,,20"), std::invalid_argument);
  EXPECT_THROW(parseDistancesCm("15cm"), std::invalid_argument);
  EXPECT_EQ(distancesProblem(seedDistancesMm()), "");
  EXPECT_NE(distancesProblem({}), "");
  EXPECT_NE(distancesProblem({40}).find("outside"), std::string::npos);
  EXPECT_NE(distancesProblem({150, NAN}), "");
}

TEST(ExperimentFloor, PixelAndServoQuantaThroughTheCameraModel) {
  Config config;  // 640 px, 75 degrees, 44.8 qus per degree, 100 mm
  const double fx = 320 / std::tan(37.5 * M_PI / 180);
  const QuantisationFloor at1m = quantisationFloor(config, 1000);
  // Z^2 / b * sqrt(2) * (quantum / sqrt(12)) per source.
  const double sensitivity = 1000.0 * 1000.0 / 100.0 * std::sqrt(2.0) / std::sqrt(12.0);
  EXPECT_NEAR(at1m.pixel_mm, sensitivity / fx, 1e-6);
  EXPECT_NEAR(at1m.servo_mm, sensitivity * (M_PI / 180) / 44.8, 1e-6);
  EXPECT_NEAR(at1m.total_mm, std::hypot(at1m.pixel_mm, at1m.servo_mm), 1e-9);
  // Quadratic in the distance, inverse in the baseline.
  EXPECT_NEAR(quantisationFloor(config, 1500).total_mm / quantisationFloor(config, 150).total_mm,
              100, 1e-6);
  config.rig.baseline_mm = 250;
  EXPECT_NEAR(quantisationFloor(config, 1000).total_mm, at1m.total_mm * 100 / 250, 1e-9);
}

}  // namespace
}  // namespace vergence::experiment
