// Output files of the example programs: heliguard::common's output directory and gnuplot.
#pragma once

#include <heliguard/common/output_dir.h>

namespace heliguard::examples {

using common::GnuplotEscape;
using common::OutputDir;
using common::RunGnuplot;

}  // namespace heliguard::examples
