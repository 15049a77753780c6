#include "sensor_core/sensor_profile.h"

#include <gtest/gtest.h>

#include <string>

#include "sensor_core/sensor_profiles.h"
#include "sensor_core/soil_ph.h"
#include "sensor_core/teros12.h"

namespace bionic::firmware {
namespace {

TEST(SoilPhProfile, PassesValuesWithinTheCalibratedSpan) {
  const SoilPhProfile profile{SoilPhOptions{}};
  ASSERT_TRUE(profile.Validate().ok());
  EXPECT_EQ(profile.value_count(), 2);
  EXPECT_STREQ(profile.channel(0).name, "ph");
  EXPECT_STREQ(profile.channel(0).unit, "pH");
  const Sdi12Value values[] = {{6.52, 2}, {18.4, 1}};
  const ProfileReading r = profile.Convert(values);
  ASSERT_EQ(r.channel_count, 2u);
  EXPECT_EQ(r.channels[0].status, ChannelStatus::kOk);
  EXPECT_DOUBLE_EQ(r.channels[0].value, 6.52);
  EXPECT_EQ(r.channels[1].status, ChannelStatus::kOk);
  EXPECT_DOUBLE_EQ(r.channels[1].value, 18.4);
  ASSERT_EQ(r.raw_count, 2u);
  EXPECT_EQ(r.raw[0].decimals, 2);
}

TEST(SoilPhProfile, ChecksEachChannelAgainstItsOwnRange) {
  const SoilPhProfile profile{SoilPhOptions{}};
  for (double ph : {2.0, 12.0}) {
    const Sdi12Value at_limit[] = {{ph, 2}, {18.4, 1}};
    EXPECT_EQ(profile.Convert(at_limit).channels[0].status, ChannelStatus::kOk) << ph;
  }
  const Sdi12Value alkaline[] = {{12.01, 2}, {18.4, 1}};
  ProfileReading r = profile.Convert(alkaline);
  EXPECT_EQ(r.channels[0].status, ChannelStatus::kOutOfRange);
  EXPECT_EQ(r.channels[1].status, ChannelStatus::kOk);
  const Sdi12Value hot[] = {{6.5, 2}, {60.1, 1}};
  r = profile.Convert(hot);
  EXPECT_EQ(r.channels[0].status, ChannelStatus::kOk);
  EXPECT_EQ(r.channels[1].status, ChannelStatus::kOutOfRange);
}

TEST(SoilPhProfile, NoMeasurementInEitherValueFailsBothChannels) {
  const SoilPhProfile profile{SoilPhOptions{}};
  const Sdi12Value no_temperature[] = {{6.5, 2}, {-9999, 0}};
  const ProfileReading r = profile.Convert(no_temperature);
  EXPECT_EQ(r.channels[0].status, ChannelStatus::kSensorError);
  EXPECT_EQ(r.channels[1].status, ChannelStatus::kSensorError);
  EXPECT_DOUBLE_EQ(r.raw[1].value, -9999);
}

TEST(Teros12Profile, HasTheThreeChannelsOfTheConversion) {
  const Teros12Profile profile{Teros12Options{}};
  ASSERT_TRUE(profile.Validate().ok());
  ASSERT_EQ(profile.channel_count(), 3u);
  EXPECT_STREQ(profile.channel(0).name, "vwc");
  EXPECT_STREQ(profile.channel(1).unit, "degC");
  EXPECT_DOUBLE_EQ(profile.channel(2).max, 20000.0);
  const Sdi12Value values[] = {{1700.0, 2}, {22.3, 1}, {-9992, 0}};
  const ProfileReading r = profile.Convert(values);
  const Teros12Reading teros = ConvertTeros12(values[0], values[1], values[2], Teros12Options{});
  EXPECT_EQ(r.channels[0].status, teros.vwc_m3m3.status);
  EXPECT_EQ(r.channels[1].status, ChannelStatus::kOk);
  EXPECT_DOUBLE_EQ(r.channels[1].value, teros.temperature_c.value);
  EXPECT_EQ(r.channels[2].status, ChannelStatus::kSensorError);
  EXPECT_DOUBLE_EQ(r.raw[0].value, 1700.0);
}

// A profile whose specs a test sets, to hold Validate to each rule.
class SpecProfile : public SensorProfile {
 public:
  const char* name() const override { return "spec"; }
  uint8_t value_count() const override { return values; }
  size_t channel_count() const override { return count; }
  const ChannelSpec& channel(size_t index) const override { return specs[index]; }
  const char* raw_name(size_t) const override { return "x"; }
  ProfileReading Convert(const Sdi12Value*) const override { return {}; }

  uint8_t values = 1;
  size_t count = 2;
  ChannelSpec specs[kMaxChannels + 1] = {{"moisture", "m3/m3", 3, 0.0, 1.0},
                                         {"redox_mv", "mV", 0, -500.0, 900.0}};
};

TEST(SensorProfile, ValidateNamesTheFirstBrokenRule) {
  SpecProfile profile;
  EXPECT_TRUE(profile.Validate().ok());
  const auto message = [&] { return profile.Validate().message(); };
  const auto has = [&](const std::string& text) {
    return message().find(text) != std::string::npos;
  };

  profile.specs[1].name = "Redox";
  EXPECT_TRUE(has("channel name 'Redox'")) << message();
  profile.specs[1].name = "moisture";
  EXPECT_TRUE(has("'moisture' appears twice")) << message();
  profile.specs[1].name = "redox_mv";
  profile.specs[1].unit = "\xC2\xB0";
  EXPECT_TRUE(has("the unit of 'redox_mv'")) << message();
  profile.specs[1].unit = "";
  EXPECT_TRUE(has("the unit of 'redox_mv'")) << message();
  profile.specs[1].unit = "mV";
  profile.specs[1].min = 900.0;
  EXPECT_TRUE(has("the range of 'redox_mv'")) << message();
  profile.specs[1].min = -500.0;
  profile.count = kMaxChannels + 1;
  EXPECT_TRUE(has("1 to 8 channels")) << message();
  profile.count = 2;
  profile.values = 10;
  EXPECT_TRUE(has("1 to 9 values")) << message();
}

TEST(SensorProfiles, EveryListedNameMakesAValidProfileOfThatName) {
  for (const char* name : kSensorProfileNames) {
    SensorProfileOptions options;
    options.name = name;
    ASSERT_TRUE(options.Validate().ok()) << name;
    const auto profile = MakeSensorProfile(options);
    ASSERT_NE(profile, nullptr) << name;
    EXPECT_STREQ(profile->name(), name);
  }
  SensorProfileOptions unknown;
  unknown.name = "TEROS12";
  EXPECT_EQ(MakeSensorProfile(unknown), nullptr);
  EXPECT_FALSE(unknown.Validate().ok());
}

}  // namespace
}  // namespace bionic::firmware
