# segmentation: recover-and-select (SuperquadricSegmentation), part model families, evaluation.
pcl_sq_add_module(segmentation
  SOURCES
  src/depth_quantisation.cpp
  src/description_fitting.cpp
  src/description_merging.cpp
  src/description_selection.cpp
  src/noise_estimation.cpp
  src/part_model_families.cpp
  src/part_seam.cpp
  src/part_shape_evaluation.cpp
  src/recover_and_select.cpp
  src/region_growth.cpp
  src/seeding.cpp
  src/segmentation_evaluation.cpp
  src/superquadric_segmentation.cpp
  PUBLIC pcl_superquadric_fitting OpenMP::OpenMP_CXX)
