// stereotoon: the one executable. All logic is in the st_cli object library (tools/cli.h),
// which the tests link too.
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) { return st::cli::Main(argc, argv, std::cout, std::cerr); }
