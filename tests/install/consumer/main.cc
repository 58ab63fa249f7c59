// Links every seepfail library through the installed CMake package.
#include <seepfail/common/version.h>
#include <seepfail/coupling/case_file.h>

#include <iostream>

int
main()
{
  std::cout << seepfail::version_string << " "
            << seepfail::coupling::to_string(
                 seepfail::coupling::AnalysisKind::fem)
            << "\n";
  return 0;
}
