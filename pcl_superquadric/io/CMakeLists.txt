# io: superquadric PCD files (load, validate, save atomically).
pcl_sq_add_module(io
  SOURCES
  src/atomic_file.cpp
  src/pcd_validation.cpp
  src/superquadric_io.cpp
  PUBLIC pcl_superquadric_common pcl_io)
