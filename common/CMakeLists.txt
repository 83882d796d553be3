# heliguard::common: what every layer and program may use and none owns: output directories
# written all or nothing, with gnuplot figures. Header-only; depends on nothing of heliguard.
heliguard_library(common)
