/**
 * @file air_bubble_parameters.h
 * @brief Case-file binding of the air-bubble model (subsection
 *        `Air bubbles`) and of the seed's holding test (subsection
 *        `Holding test`, `set Analysis = holding test`).
 */
#ifndef SEEPFAIL_FEM_AIR_BUBBLE_PARAMETERS_H
#define SEEPFAIL_FEM_AIR_BUBBLE_PARAMETERS_H

#include <seepfail/common/run_directory.h>
#include <seepfail/fem/air_bubble_model.h>
#include <seepfail/fem/bubble_field_settings.h>
#include <seepfail/fem/holding_test.h>

#include <deal.II/base/parameter_handler.h>

#include <string>

namespace seepfail::fem
{
  /** @brief Declare subsection `Air bubbles` (units in every doc string). */
  void
  declare_air_bubble_parameters(dealii::ParameterHandler &prm);

  /** @brief Read subsection `Air bubbles`; throws std::invalid_argument
   *         naming the entry for inconsistent values. */
  AirBubbleParameters
  parse_air_bubble_parameters(dealii::ParameterHandler &prm);

  /** @brief Read the FEM-coupling entries of subsection `Air bubbles`. */
  BubbleFieldSettings
  parse_bubble_field_settings(dealii::ParameterHandler &prm);

  /** @brief A holding test as a case file describes it. */
  struct HoldingTestParameters
  {
    /** @brief Case label, e.g. "L-2". */
    std::string name;
    /** @brief Ground and apparatus. */
    SheetPileGround ground;
    /** @brief Held water-level difference [m]. */
    double head = 0.12;
    /** @brief Holding time [s]. */
    double duration = 114 * 3600.0;
    /** @brief Output interval (also the coupling step) [s]. */
    double output_interval = 900.0;
    /** @brief The seed's observation, for the report: failed? */
    bool observed_failure = false;
    /** @brief The seed's holding time to failure [h] (0: none). */
    double observed_failure_time = 0;

    /** @brief Declare subsection `Holding test`. */
    static void
    declare_parameters(dealii::ParameterHandler &prm);

    /** @brief Read it. */
    void
    parse_parameters(dealii::ParameterHandler &prm);
  };

  /**
   * @brief Run a holding test into @p run: `holding_test.csv` (air volume,
   *        void ratio, i_cr, i, FS, seepage length, heave over time, as
   *        P1 Fig. 6.1.1) and the key results (failure, time, re-raising
   *        head ratio, gas balance) in summary.json.
   */
  void
  run_holding_test_case(const HoldingTestParameters &test,
                        const AirBubbleParameters   &bubbles,
                        RunDirectory                &run);
} // namespace seepfail::fem

#endif
