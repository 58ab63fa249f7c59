/**
 * @file run_directory.h
 * @brief The output-folder contract of every seepfail run.
 *
 * A run writes into one folder:
 *  - `summary.json`: case, version, parameters, wall time, status
 *    ("running", "finished" or "failed"), key results, list of files;
 *  - time series as CSV, FEM fields as VTU/PVD, particles as HDF5 + XDMF,
 *    figures as PNG.
 *
 * `summary.json` is written as "running" before any computation and only
 * says "finished" after every result has been written; all writes are atomic
 * (see atomic_file.h), so a folder is never left looking complete after a
 * failed or killed run.
 */
#ifndef SEEPFAIL_COMMON_RUN_DIRECTORY_H
#define SEEPFAIL_COMMON_RUN_DIRECTORY_H

#include <seepfail/common/atomic_file.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <string>

namespace seepfail
{
  /** @brief Current UTC time as ISO 8601, e.g. "2026-12-13T08:27:24Z". */
  inline std::string
  utc_timestamp()
  {
    const std::time_t now = std::time(nullptr);
    std::tm           tm{};
    gmtime_r(&now, &tm);
    char buf[32];
    std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buf;
  }

  /**
   * @brief An output folder and its `summary.json`.
   *
   * Only one process (MPI rank 0) should own a RunDirectory that writes; the
   * other ranks construct it with @p writer = false and every call is a no-op
   * for them except path().
   */
  class RunDirectory
  {
  public:
    /**
     * @brief Create (or reuse) @p directory and mark the run as started.
     * @param directory output folder; created with its parents if missing
     * @param case_file the case file this run reads
     * @param version   program version string (with git revision)
     * @param writer    whether this process writes (MPI rank 0)
     */
    RunDirectory(std::filesystem::path directory,
                 const std::string    &case_file,
                 const std::string    &version,
                 bool                  writer = true)
        : directory(std::move(directory))
        , writer(writer)
        , start(std::chrono::steady_clock::now())
    {
      summary["case"]    = case_file;
      summary["version"] = version;
      summary["status"]  = "running";
      summary["started"] = utc_timestamp();
      summary["results"] = nlohmann::json::object();
      summary["files"]   = nlohmann::json::array();
      if (writer)
        {
          std::filesystem::create_directories(this->directory);
          write_summary();
        }
    }

    /** @brief The folder itself. */
    const std::filesystem::path &
    path() const
    {
      return directory;
    }

    /** @brief Path of a result file @p name inside the folder. */
    std::filesystem::path
    file(const std::string &name) const
    {
      return directory / name;
    }

    /** @brief Whether this process writes results. */
    bool
    is_writer() const
    {
      return writer;
    }

    /** @brief Record the full parameter set (any JSON value). */
    void
    set_parameters(const nlohmann::json &parameters)
    {
      std::lock_guard<std::mutex> lock(mutex);
      summary["parameters"] = parameters;
    }

    /** @brief Record a key result, e.g. ("dH_failure_m", 0.142). */
    void
    set_result(const std::string &key, const nlohmann::json &value)
    {
      std::lock_guard<std::mutex> lock(mutex);
      summary["results"][key] = value;
    }

    /** @brief Key results recorded so far. */
    nlohmann::json
    results() const
    {
      std::lock_guard<std::mutex> lock(mutex);
      return summary["results"];
    }

    /** @brief List a written file (relative name) in the summary. */
    void
    add_file(const std::string &name, const std::string &description)
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto &f : summary["files"])
        if (f["name"] == name)
          return;
      summary["files"].push_back({{"name", name}, {"what", description}});
    }

    /** @brief Write the summary as it stands (still "running"). */
    void
    checkpoint()
    {
      std::lock_guard<std::mutex> lock(mutex);
      write_summary();
    }

    /** @brief Mark the run finished; call after every result is written. */
    void
    finish()
    {
      std::lock_guard<std::mutex> lock(mutex);
      close("finished", "");
    }

    /** @brief Mark the run failed with @p message. */
    void
    fail(const std::string &message)
    {
      std::lock_guard<std::mutex> lock(mutex);
      close("failed", message);
    }

  private:
    void
    close(const std::string &status, const std::string &message)
    {
      summary["status"]   = status;
      summary["finished"] = utc_timestamp();
      summary["wall_time_s"] =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start)
          .count();
      if (!message.empty())
        summary["error"] = message;
      write_summary();
    }

    void
    write_summary() const
    {
      if (writer)
        write_file_atomically(directory / "summary.json",
                              summary.dump(2) + "\n");
    }

    const std::filesystem::path                 directory;
    const bool                                  writer;
    const std::chrono::steady_clock::time_point start;
    nlohmann::json                              summary;
    mutable std::mutex                          mutex;
  };
} // namespace seepfail

#endif
