# fitting: recovering one superquadric (SuperquadricFitter) and the sample-consensus model.
pcl_sq_add_module(fitting
  SOURCES
  src/depth_prior.cpp
  src/fitting_costs.cpp
  src/initial_estimates.cpp
  src/levenberg_marquardt.cpp
  src/robust_fitting.cpp
  src/sample_consensus_model_superquadric.cpp
  src/superquadric_fitting.cpp
  PUBLIC pcl_superquadric_common pcl_sample_consensus)
