/**
 * @file bubble_field_settings.h
 * @brief How the air-bubble model is coupled to an FEM seepage analysis
 *        (entries of subsection `Air bubbles`; the field is bubble_field.h).
 */
#ifndef SEEPFAIL_FEM_BUBBLE_FIELD_SETTINGS_H
#define SEEPFAIL_FEM_BUBBLE_FIELD_SETTINGS_H

namespace seepfail::fem
{
  /** @brief How the bubble field is coupled to the FEM analysis. */
  struct BubbleFieldSettings
  {
    /** @brief Run the bubble model with an `Analysis = fem` case. */
    bool enabled = false;
    /** @brief Apply \f$ S_w^3 \f$ to the conductivity of each cell. */
    bool permeability_feedback = true;
    /** @brief The square fails when its FS = i_cr / i falls to this [-]
     *         (the seed: failure as i_cr / i nears 1.0-1.1, P1 6.1). */
    double failure_safety_factor = 1.0;
  };
} // namespace seepfail::fem

#endif
