// main() of the serial FEM test binaries: deal.II's MPI_InitFinalize sets up
// MPI, PETSc and p4est, which every FEM object needs even on one rank.
// (It replaces GTest::gtest_main's main: a static archive member is only
// pulled in for undefined symbols.)
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
