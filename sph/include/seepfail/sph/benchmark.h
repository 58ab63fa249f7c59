/**
 * @file benchmark.h
 * @brief `seepfail bench sph`: speed and memory of the SPH solver on a 2D
 *        dam break (~100 000 particles) and the 3D dam break with an
 *        obstacle that a well-known open CPU SPH code ships as its standard
 *        example (tank 1.6 x 0.67 x 0.4 m, dp = 0.0085 m, h = sqrt(3) dp,
 *        c0 = 33.7 m/s, CFL 0.2, 0.02 s of flow), and a saturated soil
 *        block with upward seepage (soil and water layers, ~100 000
 *        particles in all) timed against the 2D dam break.
 */
#ifndef SEEPFAIL_SPH_BENCHMARK_H
#define SEEPFAIL_SPH_BENCHMARK_H

#include <ostream>
#include <string>
#include <vector>

namespace seepfail::sph
{
  /** @brief What `seepfail bench sph` runs. */
  struct SphBenchmarkOptions
  {
    unsigned int threads      = 2;     ///< OpenMP threads
    bool         run_2d       = true;  ///< the 2D dam break
    bool         run_3d       = true;  ///< the 3D dam break with obstacle
    double       particles_2d = 1.0e5; ///< water particles of the 2D case
    bool         run_soil     = true; ///< the 2D soil-water block (with run_2d)
    double particles_soil     = 1.0e5; ///< soil + water particles of that block
    unsigned int steps_2d     = 200;   ///< timed steps of the 2D case
    double       dp_3d        = 0.0085; ///< spacing of the 3D case [m]
    double       flow_time_3d = 0.02;   ///< simulated time of the 3D case [s]
  };

  /** @brief Numbers of one benchmark case. */
  struct SphBenchmarkResult
  {
    std::string   name;                ///< case
    std::size_t   fluid_particles = 0; ///< moving particles
    std::size_t   wall_particles  = 0; ///< dummy particles
    unsigned long steps           = 0; ///< timed steps
    double        wall_s          = 0; ///< wall time of the timed steps [s]
    double        particle_steps_per_s = 0; ///< fluid particles x steps / s
    double        pairs_per_s          = 0; ///< force-loop pairs / s
    double        median_step_ms       = 0; ///< median wall time of a step
    double        neighbour_search_ms  = 0; ///< per step [ms]
    double        density_ms           = 0; ///< per step [ms]
    double        forces_ms            = 0; ///< per step [ms]
    double        integration_ms       = 0; ///< per step [ms]
    double        bytes_per_particle   = 0; ///< all particles, all arrays
    double        max_step_ms          = 0; ///< slowest step [ms]
    double        first_step_ms        = 0; ///< first timed step [ms]
    /** Medians of the parts of a step (search, density, forces,
     *  integration) [ms]: robust where other programs share the cores. */
    double median_part_ms[4] = {0, 0, 0, 0};
  };

  /** @brief Run the benchmark cases, print a table on @p out. */
  std::vector<SphBenchmarkResult>
  run_sph_benchmark(const SphBenchmarkOptions &options, std::ostream &out);
} // namespace seepfail::sph

#endif
