// main() of the MPI test binaries: initialises MPI (through deal.II, which
// also sets up PETSc and p4est) and lets only rank 0 print, so that test
// discovery under mpirun lists every test once.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cstdio>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    {
      if (std::freopen("/dev/null", "w", stdout) == nullptr)
        return 1;
      delete ::testing::UnitTest::GetInstance()->listeners().Release(
        ::testing::UnitTest::GetInstance()
          ->listeners()
          .default_result_printer());
    }
  const int result = RUN_ALL_TESTS();
  // Every rank must agree: a failure on rank 1 fails the test.
  const int worst = dealii::Utilities::MPI::max(result, MPI_COMM_WORLD);
  return worst;
}
