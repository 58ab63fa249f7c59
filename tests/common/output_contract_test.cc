// The output-folder contract: atomic writes, summary.json status, CSV.
#include <seepfail/common/atomic_file.h>
#include <seepfail/common/csv.h>
#include <seepfail/common/run_directory.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace
{
  namespace fs = std::filesystem;

  std::string
  read(const fs::path &p)
  {
    std::ifstream     in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  fs::path
  fresh_folder(const std::string &name)
  {
    const fs::path p =
      fs::temp_directory_path() /
      ("seepfail_test_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }

  nlohmann::json
  summary_of(const fs::path &folder)
  {
    return nlohmann::json::parse(read(folder / "summary.json"));
  }
} // namespace

TEST(AtomicFile, FailedWriteKeepsPreviousContent)
{
  const auto dir    = fresh_folder("atomic");
  const auto target = dir / "result.csv";
  seepfail::write_file_atomically(target, "old,complete\n");
  EXPECT_THROW(seepfail::write_file_atomically(target,
                                               [](std::ostream &out) {
                                                 out << "half-writ";
                                                 throw std::runtime_error(
                                                   "crash mid-write");
                                               }),
               std::runtime_error);
  EXPECT_EQ(read(target), "old,complete\n");
  // No temporary is left behind.
  std::size_t n_files = 0;
  for (const auto &entry : fs::directory_iterator(dir))
    {
      (void)entry;
      ++n_files;
    }
  EXPECT_EQ(n_files, 1u);
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableTargetNamesThePath)
{
  try
    {
      seepfail::write_file_atomically("/nonexistent-folder/x.csv", "x");
      FAIL() << "expected an exception";
    }
  catch (const std::runtime_error &e)
    {
      EXPECT_NE(std::string(e.what()).find("nonexistent-folder"),
                std::string::npos);
    }
}

TEST(RunDirectory, SummarySaysRunningUntilFinished)
{
  const auto dir = fresh_folder("run");
  {
    seepfail::RunDirectory run(dir, "case.prm", "seepfail test");
    EXPECT_EQ(summary_of(dir)["status"], "running");
    run.set_result("dH_failure_m", 0.142);
    run.add_file("series.csv", "time series");
    run.checkpoint();
    EXPECT_EQ(summary_of(dir)["status"], "running");
    run.finish();
  }
  const auto s = summary_of(dir);
  EXPECT_EQ(s["status"], "finished");
  EXPECT_DOUBLE_EQ(s["results"]["dH_failure_m"].get<double>(), 0.142);
  EXPECT_EQ(s["files"][0]["name"], "series.csv");
  EXPECT_TRUE(s.contains("wall_time_s"));
  fs::remove_all(dir);
}

TEST(RunDirectory, RerunIntoFinishedFolderNoLongerLooksComplete)
{
  const auto dir = fresh_folder("rerun");
  {
    seepfail::RunDirectory first(dir, "case.prm", "v");
    first.finish();
  }
  seepfail::RunDirectory second(dir, "case.prm", "v");
  EXPECT_EQ(summary_of(dir)["status"], "running");
  second.fail("time step collapsed at step 12");
  const auto s = summary_of(dir);
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["error"], "time step collapsed at step 12");
  fs::remove_all(dir);
}

TEST(RunDirectory, NonWriterRankWritesNothing)
{
  const auto             dir = fresh_folder("nonwriter") / "sub";
  seepfail::RunDirectory run(dir, "case.prm", "v", false);
  run.finish();
  EXPECT_FALSE(fs::exists(dir / "summary.json"));
}

TEST(CsvTable, WritesHeaderCommentsAndRows)
{
  const auto         dir = fresh_folder("csv");
  seepfail::CsvTable t(dir / "t.csv", {"time_s", "head_m"}, {"a comment"});
  t.add_row({0.0, 1.5});
  t.add_row({60.0, 1.25});
  t.flush();
  EXPECT_EQ(read(dir / "t.csv"),
            "# a comment\ntime_s,head_m\n0,1.5\n60,1.25\n");
  EXPECT_THROW(t.add_row({1.0}), std::logic_error);
  EXPECT_EQ(t.n_rows(), 2u);
  fs::remove_all(dir);
}
