/**
 * @file particles.h
 * @brief Particle storage: structure of arrays, one array per field.
 */
#ifndef SEEPFAIL_SPH_PARTICLES_H
#define SEEPFAIL_SPH_PARTICLES_H

#include <seepfail/sph/soil_model.h>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace seepfail::sph
{
  /** @brief A point or vector in dim dimensions [m, m/s, ...]. */
  template <int dim>
  using Vec = Eigen::Matrix<double, dim, 1>;

  /** @brief What a particle is, independent of its phase. */
  enum class ParticleKind : std::uint8_t
  {
    /** Moves, carries a phase: water, air, or soil.  Soil is a phase (its
     *  PhaseProperties say PhaseModel::soil), not a kind, so that the
     *  kicks, drift, checks, per-phase mass and output treat it like any
     *  moving particle; the pair loops tell the layers apart by phase. */
    fluid    = 0,
    wall     = 1, ///< fixed dummy particle (P3 2.7)
    pressure = 2  ///< fixed particle of an open pressure boundary
  };

  /** @brief Phase index of particles without a phase (walls). */
  constexpr std::uint8_t no_phase = 255;

  /**
   * @brief All particles of a simulation as a structure of arrays.
   *
   * Every array has size(); the solver reorders all of them together by
   * cell (resort()).  Walls keep the normal towards the fluid and their depth
   * behind the wall surface for the Morris/Takeda extrapolation (P3 2.7.1).
   * Everything that has to move with a particle must be listed in
   * for_each_array().  The soil arrays (stress, porosity, permeability) are
   * empty unless enable_soil_fields() was called (a case with a soil
   * phase), so that water and air runs neither store nor sort them.
   */
  template <int dim>
  struct ParticleSet
  {
    std::vector<Vec<dim>>      x;      ///< position [m]
    std::vector<Vec<dim>>      v;      ///< velocity [m/s]
    std::vector<Vec<dim>>      a;      ///< acceleration [m/s^2]
    std::vector<Vec<dim>>      v_xsph; ///< XSPH velocity correction [m/s]
    std::vector<Vec<dim>>      normal; ///< wall: unit normal into the fluid
    std::vector<double>        rho;    ///< density [kg/m^3]
    std::vector<double>        drho;   ///< d rho/dt [kg/(m^3 s)]
    std::vector<double>        p;      ///< pressure [Pa]
    std::vector<double>        m;      ///< mass [kg]
    std::vector<double>        h;      ///< smoothing length [m]
    std::vector<double>        h0;     ///< smoothing length at rho0 [m]
    std::vector<double>        depth;  ///< wall: distance behind surface [m]
    std::vector<std::uint32_t> id;     ///< permanent particle number
    std::vector<std::uint8_t>  phase;  ///< index into the phase table
    std::vector<ParticleKind>  kind;   ///< fluid, wall, pressure
    /** Soil: effective stress \f$ \sigma' \f$ (tension positive, full 3x3
     *  also in 2D) [Pa]; others zero. */
    std::vector<Tensor3> stress;
    /** Soil: porosity n [-]; fluid: the volume fraction n of the pores it
     *  fills (1 outside soil), so that its density is the partial density
     *  \f$ n\rho_w \f$ (P3 Fig. 2.5.1); walls: 1. */
    std::vector<double> porosity;
    /** Soil: hydraulic conductivity k [m/s] (P3 eq. 2.5.1); others 0. */
    std::vector<double> permeability;

    /** @brief Whether the soil arrays are in use. */
    bool
    has_soil_fields() const
    {
      return soil_enabled;
    }

    /** @brief Size the soil arrays (stress 0, porosity 1, k 0). */
    void
    enable_soil_fields()
    {
      soil_enabled = true;
      stress.resize(size(), Tensor3::Zero());
      porosity.resize(size(), 1.0);
      permeability.resize(size(), 0.0);
    }

    /** @brief Number of particles. */
    std::size_t
    size() const
    {
      return x.size();
    }

    /** @brief Call @p f on every per-particle array. */
    template <typename F>
    void
    for_each_array(F &&f)
    {
      f(x);
      f(v);
      f(a);
      f(v_xsph);
      f(normal);
      f(rho);
      f(drho);
      f(p);
      f(m);
      f(h);
      f(h0);
      f(depth);
      f(id);
      f(phase);
      f(kind);
      f(stress);
      f(porosity);
      f(permeability);
    }

    /** @brief Append one particle at rest. */
    void
    add(const Vec<dim>    &position,
        const ParticleKind particle_kind,
        const std::uint8_t particle_phase,
        const double       mass,
        const double       density,
        const double       smoothing_length)
    {
      x.push_back(position);
      v.push_back(Vec<dim>::Zero());
      a.push_back(Vec<dim>::Zero());
      v_xsph.push_back(Vec<dim>::Zero());
      normal.push_back(Vec<dim>::Zero());
      rho.push_back(density);
      drho.push_back(0.0);
      p.push_back(0.0);
      m.push_back(mass);
      h.push_back(smoothing_length);
      h0.push_back(smoothing_length);
      depth.push_back(0.0);
      id.push_back(static_cast<std::uint32_t>(id.size()));
      phase.push_back(particle_phase);
      kind.push_back(particle_kind);
      if (soil_enabled)
        {
          stress.push_back(Tensor3::Zero());
          porosity.push_back(1.0);
          permeability.push_back(0.0);
        }
    }

    /** @brief Bytes held per particle by the arrays (capacity). */
    double
    bytes_per_particle() const
    {
      const double n = static_cast<double>(size());
      if (n == 0)
        return 0;
      const double b =
        (x.capacity() + v.capacity() + a.capacity() + v_xsph.capacity() +
         normal.capacity()) *
          sizeof(Vec<dim>) +
        (rho.capacity() + drho.capacity() + p.capacity() + m.capacity() +
         h.capacity() + h0.capacity() + depth.capacity()) *
          sizeof(double) +
        id.capacity() * 4 + phase.capacity() + kind.capacity() +
        stress.capacity() * sizeof(Tensor3) +
        (porosity.capacity() + permeability.capacity()) * sizeof(double);
      return b / n;
    }

    /** True once enable_soil_fields() was called (add() extends them). */
    bool soil_enabled = false;
  };
} // namespace seepfail::sph

#endif
