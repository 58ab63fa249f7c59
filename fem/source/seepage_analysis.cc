// Driver of the FEM seepage analysis: builds the solver of the case's
// dimension, marches it and writes the postprocessed results.
#include <seepfail/common/progress.h>
#include <seepfail/fem/bubble_field.h>
#include <seepfail/fem/richards_problem.h>
#include <seepfail/fem/seepage_analysis.h>
#include <seepfail/fem/seepage_output.h>

#include <iostream>
#include <memory>
#include <sstream>

namespace seepfail::fem
{
  namespace
  {
    template <int dim>
    void
    run_dim(const SeepageParameters   &parameters,
            const AirBubbleParameters *bubbles,
            const BubbleFieldSettings &settings,
            RunDirectory              &run,
            MPI_Comm                   comm)
    {
      RichardsProblem<dim> problem(parameters, comm);
      problem.setup();
      SeepageOutput<dim>                output(problem, run);
      std::unique_ptr<BubbleField<dim>> field;
      if (bubbles && settings.enabled)
        field = std::make_unique<BubbleField<dim>>(problem,
                                                   *bubbles,
                                                   settings,
                                                   run,
                                                   output);
      const bool       steady = parameters.time.mode == "steady";
      ProgressReporter progress(std::cerr,
                                ProgressReporter::stderr_is_terminal(),
                                "fem",
                                steady ? 0.0 : parameters.time.end_time);
      problem.run([&]() {
        if (field)
          field->write(); // first: the VTU shows its cell fields
        output.write();
        if (run.is_writer())
          {
            std::ostringstream note;
            note << "dt = " << problem.last_step_size << " s, "
                 << problem.total_nonlinear << " Picard its";
            progress.update(problem.time(), problem.n_steps, note.str());
            run.checkpoint();
          }
      });
      if (run.is_writer())
        progress.finish();
      output.finish();
      if (field)
        field->finish();
    }
  } // namespace

  void
  run_seepage_analysis(const SeepageParameters &parameters,
                       RunDirectory            &run,
                       MPI_Comm                 communicator)
  {
    run_seepage_analysis(parameters,
                         AirBubbleParameters{},
                         BubbleFieldSettings{},
                         run,
                         communicator);
  }

  void
  run_seepage_analysis(const SeepageParameters   &parameters,
                       const AirBubbleParameters &bubbles,
                       const BubbleFieldSettings &settings,
                       RunDirectory              &run,
                       MPI_Comm                   communicator)
  {
    parameters.validate();
    if (parameters.dim == 2)
      run_dim<2>(parameters, &bubbles, settings, run, communicator);
    else
      run_dim<3>(parameters, &bubbles, settings, run, communicator);
  }
} // namespace seepfail::fem
