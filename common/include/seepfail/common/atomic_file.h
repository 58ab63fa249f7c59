/**
 * @file atomic_file.h
 * @brief Crash-safe file output: write to a temporary, then rename.
 *
 * Every result file of a run (CSV, JSON, VTU, HDF5) goes through this, so
 * that a crash or a kill in the middle of a write leaves the previous version
 * of the file intact instead of a truncated one.  POSIX rename(2) within one
 * directory is atomic.
 */
#ifndef SEEPFAIL_COMMON_ATOMIC_FILE_H
#define SEEPFAIL_COMMON_ATOMIC_FILE_H

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <unistd.h>

namespace seepfail
{
  /**
   * @brief Name of the temporary sibling of @p target used while writing.
   *
   * The process id is part of the name so that two runs writing into the same
   * folder never share a temporary.
   */
  inline std::filesystem::path
  temporary_sibling(const std::filesystem::path &target)
  {
    return target.parent_path() /
           ("." + target.filename().string() + ".tmp" +
            std::to_string(static_cast<long>(::getpid())));
  }

  /**
   * @brief Move a finished temporary onto @p target atomically.
   * @throws std::runtime_error naming both paths and the system error.
   */
  inline void
  commit_temporary(const std::filesystem::path &temporary,
                   const std::filesystem::path &target)
  {
    if (std::rename(temporary.c_str(), target.c_str()) != 0)
      {
        const std::string why = std::strerror(errno);
        std::error_code   ignored;
        std::filesystem::remove(temporary, ignored);
        throw std::runtime_error("cannot move '" + temporary.string() +
                                 "' onto '" + target.string() + "': " + why);
      }
  }

  /**
   * @brief Write @p target through @p write_body, atomically.
   *
   * @p write_body receives an open stream on a temporary file; when it returns
   * and the stream is still good, the temporary replaces @p target.  If it
   * throws, or the stream failed (disk full), @p target is left untouched and
   * the temporary is removed.
   */
  inline void
  write_file_atomically(const std::filesystem::path               &target,
                        const std::function<void(std::ostream &)> &write_body)
  {
    const auto temporary = temporary_sibling(target);
    try
      {
        std::ofstream out(temporary, std::ios::out | std::ios::trunc);
        if (!out)
          throw std::runtime_error("cannot open '" + temporary.string() +
                                   "' for writing: " + std::strerror(errno));
        write_body(out);
        out.flush();
        if (!out)
          throw std::runtime_error("writing '" + target.string() +
                                   "' failed (disk full?)");
      }
    catch (...)
      {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw;
      }
    commit_temporary(temporary, target);
  }

  /**
   * @brief Convenience overload: write a whole string atomically.
   */
  inline void
  write_file_atomically(const std::filesystem::path &target,
                        const std::string           &content)
  {
    write_file_atomically(target, [&](std::ostream &out) { out << content; });
  }
} // namespace seepfail

#endif
