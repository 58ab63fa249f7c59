// The progress line: content and plain-log behaviour off a terminal.
#include <seepfail/common/progress.h>

#include <gtest/gtest.h>

#include <sstream>

TEST(ProgressReporter, LineShowsTimeStepsWallAndEta)
{
  std::ostringstream         out;
  seepfail::ProgressReporter p(out, false, "fem", 100.0);
  const std::string          line = p.format(25.0, 40, 10.0, "dt = 1 s");
  EXPECT_NE(line.find("[fem] t = 25 / 100 s"), std::string::npos);
  EXPECT_NE(line.find("step 40"), std::string::npos);
  // 10 s of wall for a quarter of the run: 30 s to go.
  EXPECT_NE(line.find("ETA 30s"), std::string::npos);
  EXPECT_NE(line.find("dt = 1 s"), std::string::npos);
}

TEST(ProgressReporter, PlainLogLinesWhenNotATerminal)
{
  std::ostringstream         out;
  seepfail::ProgressReporter p(out, false, "sph", 1.0, 1e9);
  p.update(0.1, 1);  // first update always prints
  p.update(0.2, 2);  // within the log interval: silent
  p.update(1.0, 10); // the end always prints
  p.finish();
  const std::string text = out.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 2);
  EXPECT_EQ(text.find('\r'), std::string::npos);
}

TEST(ProgressReporter, HumanDurations)
{
  EXPECT_EQ(seepfail::ProgressReporter::human_duration(75), "1m15s");
  EXPECT_EQ(seepfail::ProgressReporter::human_duration(3700), "1h01m");
  EXPECT_EQ(seepfail::ProgressReporter::human_duration(2.5), "2.5s");
}
