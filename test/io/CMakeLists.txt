# Suites of the io module: superquadric PCD files and PCD validation.
pcl_sq_add_gtest(test_io LIBS pcl_superquadric_io)
pcl_sq_add_gtest(test_pcd_validation LIBS pcl_superquadric_io)
