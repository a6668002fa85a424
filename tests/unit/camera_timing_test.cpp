// A camera's latency and the exposure estimate made from it: the configured value, replaced at
// run time and restored; an unknown latency leaves the stamp with an uncertainty that says so.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "vergence/rig/camera_timing.hpp"

using namespace vergence;
using namespace vergence::rig;

TEST(CameraTiming, AKnownLatencyIsSubtractedFromTheStamp) {
  const CameraLatency latency(0.1);
  EXPECT_EQ(latency.origin(), LatencyOrigin::Configured);
  const ExposureEstimate e = latency.exposure(TimestampSource::Arrival, 10.0);
  EXPECT_DOUBLE_EQ(e.timestamp_s, 9.9);
  EXPECT_DOUBLE_EQ(e.uncertainty_s, kKnownLatencyUncertaintyS);
  // The stamp's own uncertainty (a learnt clock offset) adds to it.
  EXPECT_DOUBLE_EQ(latency.exposure(TimestampSource::PartHeader, 10.0, 0.02).uncertainty_s,
                   0.02 + kKnownLatencyUncertaintyS);
}

TEST(CameraTiming, AnUnknownLatencyKeepsTheStampAndSaysHowUnsureItIs) {
  const CameraLatency latency;
  EXPECT_EQ(latency.origin(), LatencyOrigin::Unknown);
  EXPECT_FALSE(latency.latencyS());
  for (TimestampSource source : {TimestampSource::Simulated, TimestampSource::Driver,
                                 TimestampSource::PartHeader, TimestampSource::Arrival}) {
    EXPECT_DOUBLE_EQ(latency.exposure(source, 5.0).timestamp_s, 5.0) << timestampSourceName(source);
  }
  // The simulator's stamp is the exposure; the others hide more and more of the path.
  EXPECT_EQ(latency.exposure(TimestampSource::Simulated, 5.0).uncertainty_s, 0);
  const double driver = latency.exposure(TimestampSource::Driver, 5.0).uncertainty_s;
  const double header = latency.exposure(TimestampSource::PartHeader, 5.0).uncertainty_s;
  const double arrival = latency.exposure(TimestampSource::Arrival, 5.0).uncertainty_s;
  EXPECT_GT(driver, kKnownLatencyUncertaintyS);
  EXPECT_GT(header, driver);
  EXPECT_GT(arrival, header);
}

TEST(CameraTiming, AMeasuredLatencyReplacesTheConfiguredOneUntilForgotten) {
  CameraLatency latency(0.05);
  latency.set(0.12);
  EXPECT_EQ(latency.origin(), LatencyOrigin::Measured);
  EXPECT_DOUBLE_EQ(*latency.latencyS(), 0.12);
  EXPECT_DOUBLE_EQ(latency.exposure(TimestampSource::Arrival, 1.0).timestamp_s, 0.88);
  latency.set(std::nullopt);
  EXPECT_EQ(latency.origin(), LatencyOrigin::Configured);
  EXPECT_DOUBLE_EQ(*latency.latencyS(), 0.05);

  CameraLatency none;
  none.set(0.0);  // measured as nothing: known, not unknown
  EXPECT_EQ(none.origin(), LatencyOrigin::Measured);
  EXPECT_DOUBLE_EQ(none.exposure(TimestampSource::Arrival, 1.0).uncertainty_s, kKnownLatencyUncertaintyS);
  none.set(std::nullopt);
  EXPECT_EQ(none.origin(), LatencyOrigin::Unknown);
}

TEST(CameraTiming, BadLatenciesAndEyesAreRefused) {
  CameraLatency latency;
  EXPECT_THROW(latency.set(-0.01), std::invalid_argument);
  EXPECT_THROW(latency.set(std::nan("")), std::invalid_argument);
  EXPECT_THROW(CameraLatency(-1.0), std::invalid_argument);
  EXPECT_FALSE(latency.latencyS());
  EXPECT_THROW(checkEye(2), std::out_of_range);
  EXPECT_THROW(checkEye(-1), std::out_of_range);
  EXPECT_NO_THROW(checkEye(1));
}

TEST(CameraTiming, TheConfiguredLatencyIsReadPerEyeInSeconds) {
  CamerasConfig cameras;
  cameras.left_latency_ms = 80;
  EXPECT_DOUBLE_EQ(*configuredLatencyS(cameras, 0), 0.08);
  EXPECT_FALSE(configuredLatencyS(cameras, 1));
  EXPECT_STREQ(timestampSourceName(TimestampSource::PartHeader), "part_header");
  EXPECT_STREQ(latencyOriginName(LatencyOrigin::Measured), "measured");
}
