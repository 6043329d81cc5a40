// The markers YAML: the package's file reads as the tracker's defaults; new colour ranges go
// in with every other line kept, and read back.
#include <gtest/gtest.h>

#include "omni_vision/markers_yaml.hpp"

using namespace omni_vision;

TEST(MarkersYaml, ThePackagesFileIsTheDefaults) {
  const TrackerConfig c = trackerConfigFromYaml(readTextFile(MARKERS_YAML_PATH), "markers.yaml");
  const TrackerConfig d;
  EXPECT_DOUBLE_EQ(c.blue.hue_min, d.blue.hue_min);
  EXPECT_DOUBLE_EQ(c.green.hue_max, d.green.hue_max);
  EXPECT_EQ(c.blue.sat_min, d.blue.sat_min);
  EXPECT_EQ(c.green.val_min, d.green.val_min);
  EXPECT_EQ(c.min_area, d.min_area);
  EXPECT_DOUBLE_EQ(c.pair_tolerance, d.pair_tolerance);
  EXPECT_DOUBLE_EQ(c.size_tolerance, d.size_tolerance);
  EXPECT_EQ(c.use_roi, d.use_roi);
}

TEST(MarkersYaml, NewRangesKeepEveryOtherLine) {
  const std::string base = readTextFile(MARKERS_YAML_PATH);
  TrackerConfig fitted;
  fitted.blue = HsvRange{187.5, 209.25, 180, 255, 47, 255};
  fitted.green = HsvRange{350.0, 12.0, 150, 250, 30, 255};
  const std::string out = withColourRanges(base, fitted, "fitted here\nand checked");
  EXPECT_EQ(out.rfind("# calibrate_colours: fitted here\n# calibrate_colours: and checked\n", 0), 0u);
  EXPECT_NE(out.find("blue_hue_min: 187.5\n"), std::string::npos);
  EXPECT_NE(out.find("blue_hue_max: 209.2"), std::string::npos);
  EXPECT_NE(out.find("green_sat_max: 250\n"), std::string::npos);
  EXPECT_NE(out.find("green_hue_min: 350.0\n"), std::string::npos);  // a double for dynamic_reconfigure
  // Every line of the base that is not a colour key, as it was.
  std::istringstream lines(base);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("blue_", 0) != 0 && line.rfind("green_", 0) != 0) {
      EXPECT_NE(out.find(line + "\n"), std::string::npos) << line;
    }
  const TrackerConfig back = trackerConfigFromYaml(out, "out");
  EXPECT_DOUBLE_EQ(back.blue.hue_min, 187.5);
  EXPECT_EQ(back.blue.sat_min, 180);
  EXPECT_DOUBLE_EQ(back.green.hue_min, 350.0);
  EXPECT_EQ(back.green.sat_max, 250);
  EXPECT_DOUBLE_EQ(back.min_fill, 0.45);
  // Again over its own output: one note, no key twice.
  const std::string again = withColourRanges(out, fitted, "second");
  EXPECT_EQ(again.find("fitted here"), std::string::npos);
  EXPECT_EQ(again.find("blue_hue_min"), again.rfind("blue_hue_min"));
}

TEST(MarkersYaml, MissingKeysAreAddedAndBadFilesRefused) {
  TrackerConfig fitted;
  fitted.blue.hue_min = 190.0;
  const std::string out = withColourRanges("min_area: 5   # px\n", fitted, "");
  EXPECT_EQ(out.rfind("min_area: 5   # px\n", 0), 0u);
  EXPECT_NE(out.find("blue_hue_min: 190.0\n"), std::string::npos);
  EXPECT_NE(out.find("green_val_max: 255\n"), std::string::npos);
  EXPECT_EQ(trackerConfigFromYaml(out, "out").min_area, 5);
  EXPECT_THROW(trackerConfigFromYaml("min_area: [1, 2\n", "broken"), std::runtime_error);
  EXPECT_THROW(trackerConfigFromYaml("min_area: many\n", "words"), std::runtime_error);
  EXPECT_THROW(readTextFile("/nonexistent/markers.yaml"), std::runtime_error);
  EXPECT_THROW(writeTextFile("/nonexistent/dir/markers.yaml", "x"), std::runtime_error);
}
