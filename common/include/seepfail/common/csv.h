/**
 * @file csv.h
 * @brief Time-series CSV tables, rewritten atomically at every flush.
 */
#ifndef SEEPFAIL_COMMON_CSV_H
#define SEEPFAIL_COMMON_CSV_H

#include <seepfail/common/atomic_file.h>

#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace seepfail
{
  /**
   * @brief A CSV table of numbers with a header, kept in memory and written
   *        whole (atomically) by flush(), so that a reader or a crash never
   *        sees a half-written row.
   */
  class CsvTable
  {
  public:
    /**
     * @param file    target path
     * @param columns column names, with units, e.g. "time_s"
     * @param comment optional leading comment lines (without '#')
     */
    CsvTable(std::filesystem::path           file,
             std::vector<std::string>        columns,
             const std::vector<std::string> &comment = {})
        : target(std::move(file))
        , columns(std::move(columns))
    {
      for (const auto &c : comment)
        header += "# " + c + "\n";
      for (std::size_t i = 0; i < this->columns.size(); ++i)
        header += (i ? "," : "") + this->columns[i];
      header += "\n";
    }

    /** @brief Append one row; its length must match the header. */
    void
    add_row(const std::vector<double> &values)
    {
      if (values.size() != columns.size())
        throw std::logic_error("CSV row for '" + target.string() + "' has " +
                               std::to_string(values.size()) +
                               " values, header has " +
                               std::to_string(columns.size()));
      std::ostringstream s;
      s << std::setprecision(std::numeric_limits<double>::max_digits10);
      for (std::size_t i = 0; i < values.size(); ++i)
        s << (i ? "," : "") << values[i];
      body += s.str() + "\n";
      ++rows;
    }

    /** @brief Number of rows added. */
    std::size_t
    n_rows() const
    {
      return rows;
    }

    /** @brief Write the whole table to disk atomically. */
    void
    flush() const
    {
      write_file_atomically(target, header + body);
    }

    /** @brief Target path. */
    const std::filesystem::path &
    path() const
    {
      return target;
    }

  private:
    std::filesystem::path    target;
    std::vector<std::string> columns;
    std::string              header;
    std::string              body;
    std::size_t              rows = 0;
  };
} // namespace seepfail

#endif
