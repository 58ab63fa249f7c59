/**
 * @file progress.h
 * @brief Progress reporting of long runs: a live line on a terminal, plain
 *        log lines otherwise.
 */
#ifndef SEEPFAIL_COMMON_PROGRESS_H
#define SEEPFAIL_COMMON_PROGRESS_H

#include <chrono>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>
#include <string>
#include <unistd.h>

namespace seepfail
{
  /**
   * @brief Reports simulated time, steps, wall time and an ETA.
   *
   * On a terminal the line is redrawn in place (carriage return) at most
   * ten times a second; when the stream is a file or a pipe (CI, batch jobs)
   * a plain line is written every @p log_interval_s seconds of wall time.
   * The ETA assumes the simulated time advances at the mean rate so far.
   */
  class ProgressReporter
  {
  public:
    /**
     * @param out           stream to report on (usually std::cerr)
     * @param is_terminal   whether @p out is attached to a terminal
     * @param label         what is running, e.g. "fem" or "sph"
     * @param end_time      simulated end time [s]
     * @param log_interval_s wall seconds between plain log lines
     */
    ProgressReporter(std::ostream &out,
                     bool          is_terminal,
                     std::string   label,
                     double        end_time,
                     double        log_interval_s = 10.0)
        : out(out)
        , is_terminal(is_terminal)
        , label(std::move(label))
        , end_time(end_time)
        , log_interval(log_interval_s)
        , start(Clock::now())
        , last_print(start)
    {}

    /** @brief Whether standard error is a terminal. */
    static bool
    stderr_is_terminal()
    {
      return ::isatty(::fileno(stderr)) != 0;
    }

    /**
     * @brief Report the state after a step.
     * @param time  simulated time reached [s]
     * @param steps number of steps taken so far
     * @param note  optional short text (e.g. the time step)
     */
    void
    update(double time, unsigned long steps, const std::string &note = "")
    {
      const auto   now    = Clock::now();
      const double since  = seconds(now - last_print);
      const double period = is_terminal ? 0.1 : log_interval;
      if (printed_once && since < period && time < end_time)
        return;
      printed_once           = true;
      last_print             = now;
      const std::string line = format(time, steps, seconds(now - start), note);
      if (is_terminal)
        out << '\r' << line << "\033[K" << std::flush;
      else
        out << line << '\n' << std::flush;
      printed_live = is_terminal;
    }

    /** @brief End the live line (if any) so that later output starts clean. */
    void
    finish()
    {
      if (printed_live)
        out << '\n' << std::flush;
      printed_live = false;
    }

    /** @brief The text of one progress line (exposed for tests). */
    std::string
    format(double             time,
           unsigned long      steps,
           double             wall,
           const std::string &note) const
    {
      std::ostringstream s;
      s << "[" << label << "] t = " << std::setprecision(4) << time << " / "
        << end_time << " s, step " << steps << ", wall "
        << human_duration(wall);
      if (time > 0 && end_time > time)
        s << ", ETA " << human_duration(wall * (end_time - time) / time);
      if (!note.empty())
        s << ", " << note;
      return s.str();
    }

    /** @brief 75 s -> "1m15s", 3700 s -> "1h01m". */
    static std::string
    human_duration(double s)
    {
      std::ostringstream o;
      const long         total = static_cast<long>(s + 0.5);
      if (total < 60)
        o << std::fixed << std::setprecision(s < 10 ? 1 : 0) << s << "s";
      else if (total < 3600)
        o << total / 60 << "m" << std::setw(2) << std::setfill('0')
          << total % 60 << "s";
      else
        o << total / 3600 << "h" << std::setw(2) << std::setfill('0')
          << (total % 3600) / 60 << "m";
      return o.str();
    }

  private:
    using Clock = std::chrono::steady_clock;
    static double
    seconds(Clock::duration d)
    {
      return std::chrono::duration<double>(d).count();
    }

    std::ostream     &out;
    const bool        is_terminal;
    const std::string label;
    const double      end_time;
    const double      log_interval;
    Clock::time_point start;
    Clock::time_point last_print;
    bool              printed_live = false;
    bool              printed_once = false;
  };
} // namespace seepfail

#endif
