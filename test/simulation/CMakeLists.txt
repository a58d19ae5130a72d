# Suites of the simulation module: the range scanner and the Kinect sensor model.
pcl_sq_add_gtest(test_range_scanner LIBS pcl_superquadric_simulation pcl_superquadric_segmentation)
pcl_sq_add_gtest(test_kinect_sensor LIBS pcl_superquadric_simulation pcl_superquadric_segmentation pcl_io)
