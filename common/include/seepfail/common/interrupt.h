/**
 * @file interrupt.h
 * @brief Interruption of a running analysis by SIGINT (Ctrl-C) or SIGTERM:
 *        the solvers stop after the step they are in and the run ends as a
 *        failure that says so, instead of dying with a summary.json that
 *        still says "running".
 */
#ifndef SEEPFAIL_COMMON_INTERRUPT_H
#define SEEPFAIL_COMMON_INTERRUPT_H

#include <csignal>
#include <stdexcept>
#include <string>

namespace seepfail
{
  /** @brief The signal received (0: none); set by the handler only. */
  inline volatile std::sig_atomic_t &
  interrupt_signal()
  {
    static volatile std::sig_atomic_t received = 0;
    return received;
  }

  namespace detail
  {
    /** Records the signal; a second one ends the process at once. */
    inline void
    on_interrupt(const int signal)
    {
      interrupt_signal() = signal;
      std::signal(signal, SIG_DFL);
    }
  } // namespace detail

  /** @brief Let SIGINT and SIGTERM ask the running analysis to stop after
   *         its current step (`seepfail run`; a second signal kills). */
  inline void
  install_interrupt_handlers()
  {
    std::signal(SIGINT, detail::on_interrupt);
    std::signal(SIGTERM, detail::on_interrupt);
  }

  /** @brief Whether a stop was asked for. */
  inline bool
  interrupt_requested()
  {
    return interrupt_signal() != 0;
  }

  /** @brief The failure of a run stopped by a signal. */
  class Interrupted : public std::runtime_error
  {
  public:
    /** @p where: what was running and how far it got. */
    explicit Interrupted(const std::string &where)
        : std::runtime_error(
            "interrupted by " +
            std::string(interrupt_signal() == SIGTERM ? "SIGTERM" : "SIGINT") +
            " " + where +
            "; the results written so far are kept, the run "
            "is not complete")
    {}
  };
} // namespace seepfail

#endif
